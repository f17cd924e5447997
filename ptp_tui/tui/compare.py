"""The Compare view's table: the chosen run's waypoints with every method, per segment and in total."""

from __future__ import annotations

from typing import Hashable

import numpy as np
from rich.text import Text

from ptp_tui.tui.tables import PagedTable, number
from ptp_tui.tui.view import Chosen, View


class CompareTable(View, PagedTable):
    """Time per segment and in total of every method, and each one's ratio to the first (proposed), a page of
    segments at a time with the total as the last row of every page."""

    PAGE = 50

    def __init__(self) -> None:
        super().__init__(id="compare")  # columns depend on the methods compared: set in `draw`
        self.runs: tuple | None = None  # the comparison shown

    def key(self, chosen: Chosen) -> Hashable:
        return chosen.compared, chosen.segment

    def draw(self, chosen: Chosen) -> None:
        runs = chosen.compared
        if runs is None:  # being planned: the app's worker posts it
            self.runs = None
            self.clear()
            return
        if runs is not self.runs:
            self.runs, self.total = runs, -1
            methods = [r.method for r in runs]
            self.set_columns(("seg", *(f"{m} s" for m in methods), *(f"{m}/{methods[0]}" for m in methods[1:])))
        times = np.stack([r.trajectory.durations for r in runs], axis=1)  # (n_segments, n_methods)
        totals = np.array([r.total_time for r in runs])

        def rows(start: int, stop: int) -> list[list]:
            page = [_row(k + 1, times[k]) for k in range(start, stop)]
            return [*page, _row(Text("total", style="bold"), totals)]

        self.turn(len(times), chosen.segment, rows)


    def index_at(self, row: int) -> int:
        """The segment on `row`; the total row (the last) stands for none: the number of segments."""
        return self.first + row if row < self.row_count - 1 else self.total


def _row(label: object, times: np.ndarray) -> list:
    """The label, each method's time, and each other method's time over the first's ("-" if that is 0)."""
    ratios = [Text("-" if times[0] <= 0 else f"{t / times[0]:.3f}", justify="right") for t in times[1:]]
    return [label, *(number(t) for t in times), *ratios]
