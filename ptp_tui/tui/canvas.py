"""The plot's canvas: plotext through textual-plotext, imported only once a plot is mounted (after the first
screen), since plotext takes a tenth of a second to import."""

from __future__ import annotations

from typing import Hashable

from rich.text import Text
from textual.app import RenderResult
from textual.content import Content
from textual.geometry import Size
from textual_plotext import PlotextPlot


class Curves(PlotextPlot):
    """The plotext canvas of a `TrajectoryPlot`: its figure is built once per drawing and size, not again on
    every repaint of the screen."""

    def __init__(self) -> None:
        super().__init__()
        self.figure = 0  # counts the drawings
        self.built: tuple[Hashable, Content] | None = None

    def changed(self) -> None:
        """The figure was drawn anew: build it at the next repaint."""
        self.figure += 1
        self.refresh()

    def built_at(self, size: Size) -> Content:
        """The figure at `size`, built once per drawing, size and theme (as PlotextPlot.render builds it, which
        takes the widget's size: the Plot view's first figure is built hidden, at the size it will get)."""
        key = (self.figure, size, self.app.theme)
        if self.built is None or self.built[0] != key:
            self.plt.plotsize(size.width, size.height)
            self.plt._set_size(size.width, size.height)
            self.plt.theme(self._get_plotext_theme_name(self.app.theme))
            self.built = (key, Content.from_rich_text(Text.from_ansi(self.plt.build())))  # converted once
        return self.built[1]

    def render(self) -> RenderResult:
        return self.built_at(self.size) if self.figure else ""  # nothing drawn yet: no empty figure built
