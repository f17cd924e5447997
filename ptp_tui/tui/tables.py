"""What every table of the TUI shares: the cell formats, the verdict words, and the (paged) row-cursor table.

The tables of each view live with their view (browse, joints, compare, whatif); each
only formats what a `Run` (or the library's summaries) already holds.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Hashable

import numpy as np
from rich.text import Text
from textual import events
from textual.geometry import Size
from textual.message import Message
from textual.widget import Widget
from textual.widgets import DataTable

from ptp_tui.tui.session import Run
from ptp_tui.tui.view import Chosen, View

BOUND = "bold yellow"  # a scale factor below 1: this joint's limit shapes the segment


def short_source(source: str) -> str:
    """A source path relative to the working folder when it lies inside it."""
    path = Path(source)
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve())) if path.is_absolute() else source
    except ValueError:
        return source


def number(value: float, digits: int = 4) -> Text:
    """A right-aligned number with `digits` decimals."""
    return Text(f"{round(value, digits) + 0.0:.{digits}f}", justify="right")  # + 0.0: no "-0.0000"


def factor(value: float | None) -> Text:
    """A scale factor, highlighted when it is below 1 (the joint limits the plan); "-" where there is none."""
    if value is None:
        return Text("-", justify="right")
    return Text(f"{value:.3f}", style=BOUND if value < 1.0 else "", justify="right")


def limit(value: float) -> Text:
    """A limit with five significant digits (5.69, 4590, 45900), right-aligned."""
    return Text(f"{value:.5g}", justify="right")


def use(ratio: float) -> Text:
    """A utilisation as a percentage, red above 100 %."""
    return Text(f"{ratio:.0%}", style="bold red" if ratio > 1.0 else "", justify="right")


def verdict(run: Run) -> tuple[tuple[str, str] | str, ...]:
    """The verification of `run` in a few words: every limit holds, or the worst failure (nothing without a robot)."""
    if not run.is_checked:
        return (("verifying…", "italic"), " · ") if run.robot else ()
    report = run.verification
    if report is None:
        return ((f"not verified: {run.verification_error}", "bold red"), " · ") if run.verification_error else ()
    if report.ok:
        return (("verified", "green"), " · ")
    worst = report.violations()[0]
    text = f"FAILS {worst.quantity} {worst.joint} {worst.utilisation:.0%} in segment {worst.segment + 1}"
    return ((text, "bold red"), " · ")


class Table(DataTable):
    """A row-cursor table filled from plain rows; programmatic cursor moves post no messages."""

    def __init__(self, *columns: str, id: str, classes: str | None = None) -> None:
        super().__init__(id=id, classes=classes, cursor_type="row", zebra_stripes=True)
        self.add_columns(*columns)
        self.sized = Size(0, 0)  # the size of the last resize

    def _on_resize(self, event: events.Resize) -> None:
        """Keep the rendered cells when a view is shown again at the size it had: DataTable renders every
        visible cell anew after any resize, though a cell depends on its column's width only."""
        if event.size == self.sized:
            event.prevent_default()  # DataTable's handler, the only one after this class
        self.sized = event.size

    def notify_style_update(self) -> None:
        """Drop the cached styles, not the rendered cells and lines: each is keyed by its style and the table's
        pseudo-classes already, so a focus moving in and out (every change of view) finds its own again."""
        Widget.notify_style_update(self)
        self._styles_cache.clear()
        self._get_styles_to_render_cell.cache_clear()
        self.refresh()

    def set_columns(self, columns: tuple[str, ...]) -> None:
        """Use these columns (rebuilt only when they differ from the present ones)."""
        if tuple(str(c.label) for c in self.columns.values()) != columns:
            self.clear(columns=True)
            self.add_columns(*columns)

    def fill(self, rows: list[list], row: int = 0) -> None:
        """Replace every row and put the cursor on `row`, without posting highlight messages."""
        with self.prevent(DataTable.RowHighlighted):
            self.clear()
            self.add_rows(rows)
        if rows:
            self.move_to(min(row, len(rows) - 1))

    def move_to(self, row: int) -> None:
        """Put the cursor on `row` without posting a highlight message."""
        with self.prevent(DataTable.RowHighlighted):
            self.move_cursor(row=row, animate=False)


class PagedTable(Table):
    """A table showing PAGE rows of a longer list at a time; moving past a page's edge asks for the next page.

    A DataTable's cost grows with its row count, so thousands of rows would slow every change of it.
    """

    PAGE = 200

    class Turn(Message):
        """The cursor of `table` tried to leave the page by `step` rows."""

        def __init__(self, table: PagedTable, step: int) -> None:
            super().__init__()
            self.table, self.step = table, step

        @property
        def control(self) -> PagedTable:
            return self.table

    def __init__(self, *columns: str, id: str) -> None:
        super().__init__(*columns, id=id)
        self.first = 0  # index of the item on the page's first row
        self.total = 0

    def page(self, total: int, current: int, rows: Callable[[int, int], list[list]]) -> None:
        """Show the page that holds item `current` of `total`, the cursor on it; `rows(start, stop)` formats items."""
        self.first, self.total = current - current % self.PAGE, total
        self.fill(rows(self.first, min(self.first + self.PAGE, total)), current - self.first)

    def on_page(self, index: int, total: int) -> bool:
        """Whether item `index` of `total` is on the page shown (then a cursor move is enough)."""
        return self.total == total and self.first <= index < min(self.first + self.PAGE, total)

    def turn(self, total: int, current: int, rows: Callable[[int, int], list[list]]) -> None:
        """Put the cursor on item `current`, showing its page first when it is not the one shown."""
        if self.on_page(current, total):
            self.move_to(current - self.first)
        else:
            self.page(total, current, rows)

    def index_at(self, row: int) -> int:
        return self.first + row

    def action_cursor_down(self) -> None:
        if self.cursor_row == self.row_count - 1 and self.first + self.row_count < self.total:
            self.post_message(self.Turn(self, 1))
        else:
            super().action_cursor_down()

    def action_cursor_up(self) -> None:
        if self.cursor_row == 0 and self.first > 0:
            self.post_message(self.Turn(self, -1))
        else:
            super().action_cursor_up()


class SegmentPages(View, PagedTable):
    """The chosen run's segments a page at a time, the cursor on the chosen segment."""

    PAGE = 50  # Textual fills 500 rows in ~150 ms: a page keeps a change of trajectory or page cheap
    run: Run | None = None  # the run whose segments are shown

    def key(self, chosen: Chosen) -> Hashable:
        return chosen.run, chosen.segment

    def draw(self, chosen: Chosen) -> None:
        """Put the cursor on the chosen segment, drawing its page first if another run or page is shown."""
        run = chosen.run
        if run is not self.run:
            self.run, self.total = run, -1  # no page of this run is shown yet
            self.columns_for(run)
        self.turn(run.n_segments, chosen.segment, lambda a, b: self.segment_rows(run, np.arange(a, b)))

    def columns_for(self, run: Run) -> None:
        """Set the columns `run` needs (the same for every run, unless a table says otherwise)."""

    def segment_rows(self, run: Run, take: np.ndarray) -> list[list]:
        """The rows of `run`'s segments at the indices `take`."""
        raise NotImplementedError
