"""What the app shows (`Chosen`) and the views that draw it: each redraws only when it is on screen and what it
draws has changed, so a key costs what it changes and a hidden view costs nothing until it is shown."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Hashable

from textual.message import Message

from ptp_tui.tui.session import Run

if TYPE_CHECKING:
    from textual.dom import DOMNode


@dataclass(frozen=True)
class Chosen:
    """The app's reactive state as one value: the chosen run and segment, the plot's choices, and what the
    workers have found or are doing. Runs compare by identity, so equal means drawn the same."""

    run: Run
    segment: int
    quantity: str = "velocity"
    joint: int | None = None  # None: every joint
    zoom: bool = False  # the plot shows the chosen segment only
    checked: bool = False  # the run's verification is known (it runs in a child process)
    compared: tuple[Run, ...] | None = None  # the run and the other methods, once planned
    doing: tuple[str, ...] = ()  # what the workers are computing


class ViewStale(Message):
    """A view was mounted (the lazy ones after the first screen) or resized: it waits for a sync to be drawn."""


class View:
    """A widget drawn from `Chosen`: `sync` calls `draw` when it is shown and its `key` has changed. A mixin,
    first among the bases (`class JointsTable(View, Table)`): Textual takes styles from the widget base."""

    drawn: Hashable = None  # the key of what is drawn now
    ancestors_with_self: list[DOMNode]  # the widget's, up to the app
    post_message: Callable[[Message], bool]

    def on_mount(self) -> None:  # Textual calls these besides the widget's own handlers
        self.post_message(ViewStale())

    def on_resize(self) -> None:
        self.post_message(ViewStale())

    def key(self, chosen: Chosen) -> Hashable:
        """What of `chosen` this view shows (with anything else it depends on, such as its size)."""
        return chosen

    def draw(self, chosen: Chosen) -> None:
        """Draw `chosen`."""

    def sync(self, chosen: Chosen) -> None:
        """Draw `chosen` if it is on screen and differs from what is drawn."""
        if all(node.display for node in self.ancestors_with_self):  # hidden: drawn when its view is shown
            self.prepare(chosen)

    def prepare(self, chosen: Chosen) -> None:
        """Draw `chosen` if it differs from what is drawn, shown or not (the app's warm-up draws the hidden views
        before their first appearance, so that showing one only lays it out)."""
        key = self.key(chosen)
        if key != self.drawn:
            self.drawn = key
            self.draw(chosen)

    def redraw(self) -> None:
        """Forget what is drawn, so the next `sync` draws again (the data under the same run changed)."""
        self.drawn = None
