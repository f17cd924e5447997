"""The plot's canvas: plotext through textual-plotext, imported only once a plot is mounted (after the first
screen), since plotext takes a tenth of a second to import."""

from __future__ import annotations

from typing import Hashable

from textual.app import RenderResult
from textual.content import Content
from textual_plotext import PlotextPlot


class Curves(PlotextPlot):
    """The plotext canvas of a `TrajectoryPlot`: its figure is built once per drawing and size, not again on
    every repaint of the screen."""

    def __init__(self) -> None:
        super().__init__()
        self.figure = 0  # counts the drawings
        self.built: tuple[Hashable, RenderResult] | None = None

    def changed(self) -> None:
        """The figure was drawn anew: build it at the next repaint."""
        self.figure += 1
        self.refresh()

    def render(self) -> RenderResult:
        if not self.figure:  # laid out but not drawn yet (its size sets the drawing): plotext would build an empty one
            return ""
        key = (self.figure, self.size, self.app.theme)
        if self.built is None or self.built[0] != key:
            self.built = (key, Content.from_rich_text(super().render()))  # converted once, not at every repaint
        return self.built[1]
