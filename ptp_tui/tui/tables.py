"""The data tables of the TUI: runs, segments of a run, joints of a segment, method comparison, what-if.

Each table only formats what a `Run` (or the library's summaries) already holds. A
point-to-point run shows its scale factors; a continuous run, which has none, shows
how it passes each waypoint (velocity, acceleration, deviation) instead.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from rich.text import Text
from textual.message import Message
from textual.widgets import DataTable

from ptp_tui.api import segment_summary, trajectory_summary
from ptp_tui.report import time_ratios
from ptp_tui.summaries import ContinuousSegmentRow, SegmentRow
from ptp_tui.tui.session import Run
from ptp_tui.verify import VerifyReport

BOUND = "bold yellow"  # a scale factor below 1: this joint's limit shapes the segment
MAX_JOINT = "bold cyan"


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
        return self.total == total and self.first <= index < self.first + self.row_count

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


class RunsTable(PagedTable):
    """Every trajectory on screen, a page of PAGE rows at a time: source, method, segments, total time, robot;
    "was" marks a what-if change."""

    PAGE = 200  # 20,000 runs in one table would cost every key

    def __init__(self) -> None:
        super().__init__("#", "source", "method", "seg", "total s", "robot", "what-if", id="runs")

    def show(self, runs: list[Run], current: int) -> None:
        """Show the page that holds run `current`, the cursor on it."""
        self.page(len(runs), current, lambda a, b: [_run_row(i, runs[i]) for i in range(a, b)])

    def go(self, runs: list[Run], current: int) -> None:
        """Put the cursor on run `current`, turning the page only when it lies on another one."""
        if self.on_page(current, len(runs)):
            self.move_to(current - self.first)
        else:
            self.show(runs, current)

    def grow(self, runs: list[Run]) -> None:
        """Take in the runs added at the end of `runs`: only those that land on the page shown are drawn."""
        for i in range(self.total, min(len(runs), self.first + self.PAGE)):
            self.add_row(*_run_row(i, runs[i]))
        self.total = len(runs)


def _run_row(i: int, run: Run) -> list:
    robot = run.robot.name + (f" {run.config}" if run.config else "") if run.robot else "?"
    method = run.method + (f" ({run.blend})" if run.continuous else "") + (" safe" if run.torque_safe else "")
    changed = f"was {run.original.total_time:.4f}" if run.original else ""
    return [i + 1, short_source(run.source), method, run.n_segments, number(run.total_time), robot, changed]


class SegmentsTable(PagedTable):
    """One row per segment, a page at a time: timing and either the max-displacement joint, operational scale
    factors and limiting joints (point-to-point), or the fastest joint and largest deviation where it ends
    (continuous)."""

    PAGE = 50  # Textual fills 500 rows in ~150 ms: a page keeps a change of trajectory or page cheap

    POINT_TO_POINT = (
        "seg", "start s", "time s", "max", "disp rad", "VSF_o", "ASF_o", "JSF_o", "limited by",
        "v rad/s", "a rad/s²", "j rad/s³",
    )
    CONTINUOUS = ("seg", "start s", "time s", "disp rad", "end |q'| rad/s", "joint", "end |dev| rad")

    def __init__(self) -> None:
        super().__init__(*self.POINT_TO_POINT, id="segments")
        self.run: Run | None = None

    def show(self, run: Run, current: int) -> None:
        """Show the page of `run`'s segments that holds segment `current`, the cursor on it."""
        self.run = run
        self.set_columns(self.CONTINUOUS if run.continuous else self.POINT_TO_POINT)
        row = _continuous_segment if run.continuous else _segment

        def rows(start: int, stop: int) -> list[list]:
            return [row(s) for s in segment_summary(run.trajectory, np.arange(start, stop))]

        self.page(run.n_segments, current, rows)

    def go(self, segment: int) -> None:
        """Put the cursor on `segment` of the run shown, turning the page only when it lies on another one."""
        if self.run is not None and not self.on_page(segment, self.run.n_segments):
            self.show(self.run, segment)
        else:
            self.move_to(segment - self.first)


def _segment(s: SegmentRow) -> list:
    limited = " ".join(f"{q}:{j}" for q, j in s.limited_by.items()) or "-"
    return [
        s.segment, number(s.start_time, 3), number(s.duration), s.max_joint or "-",
        number(s.displacement), factor(s.vsf_o), factor(s.asf_o), factor(s.jsf_o), limited,
        number(s.planned_velocity, 3), number(s.planned_acceleration, 3), number(s.planned_jerk, 2),
    ]


def _continuous_segment(s: ContinuousSegmentRow) -> list:
    speeds = s.end_velocity
    fastest = max(speeds, key=lambda j: abs(speeds[j]))
    deviation = max(abs(d) for d in s.end_deviation.values())
    return [
        s.segment, number(s.start_time, 3), number(s.duration), number(s.displacement),
        number(abs(speeds[fastest]), 3), fastest if round(speeds[fastest], 3) else "-", number(deviation, 6),
    ]


class JointsTable(Table):
    """One row per joint of the chosen segment: displacement, the limits planned against, then DSF and the
    scale factors (point-to-point) or the passing velocity, acceleration and deviation at the segment's end
    (continuous), and the positions; with a dynamic model the peak torque over rated torque comes right after
    the joint, so it stays in sight on a narrow terminal."""

    POINT_TO_POINT = ("joint", "Δq rad", "DSF", "v lim", "a lim", "j lim", "VSF", "ASF", "JSF")
    CONTINUOUS = ("joint", "Δq rad", "v lim", "a lim", "j lim", "end q'", "end q''", "end dev")
    TORQUE = ("τ/rated",)
    POSITIONS = ("q0 rad", "q1 rad")

    def __init__(self, id: str, classes: str | None = None) -> None:
        super().__init__(*self.POINT_TO_POINT, *self.POSITIONS, id=id, classes=classes)

    def show(self, run: Run, segment: int) -> None:
        traj, k = run.trajectory, segment
        report = run.verification if run.is_checked else None  # verification runs in a worker
        torque = run.has_torque
        head = self.CONTINUOUS if run.continuous else self.POINT_TO_POINT
        self.set_columns((head[0], *(self.TORQUE if torque else ()), *head[1:], *self.POSITIONS))
        lim = traj.limits
        rows = []
        for i, name in enumerate(traj.joint_names):
            limits = [limit(lim.velocity[k, i]), limit(lim.acceleration[k, i]), limit(lim.jerk[k, i])]
            if run.continuous:
                end = traj.passing
                middle = [
                    number(traj.displacement[k, i]), *limits, number(end.qd[k + 1, i], 3),
                    number(end.qdd[k + 1, i], 2), number(traj.deviation[k + 1, i], 6),
                ]
                label = Text(name)
            else:
                middle = [
                    number(traj.displacement[k, i]), number(traj.dsf[k, i], 3), *limits,
                    factor(traj.vsf[k, i]), factor(traj.asf[k, i]), factor(traj.jsf[k, i]),
                ]
                label = Text(name, style=MAX_JOINT if i == traj.max_joint[k] else "")
            tau = [_torque_use(report, k, i)] if torque else []
            rows.append([label, *tau, *middle, number(traj.waypoints[k, i]), number(traj.waypoints[k + 1, i])])
        self.fill(rows, self.cursor_row)


def _torque_use(report: VerifyReport | None, segment: int, joint: int) -> Text:
    """The joint's peak torque over rated torque in the segment; "…" while verification runs."""
    if report is None or "torque" not in report.quantities:
        return Text("…", justify="right")
    return use(report.utilisation[report.row("torque"), segment, joint])


class CompareTable(Table):
    """Time per segment and in total of every method, and each one's ratio to the first (proposed)."""

    def __init__(self) -> None:
        super().__init__(id="compare")  # columns depend on the methods compared: set in `show`

    def show(self, runs: list[Run], segment: int) -> None:
        summaries = [trajectory_summary(r.trajectory, r.source) for r in runs]
        table = time_ratios(summaries)
        methods = table.methods
        first = methods[0]
        self.set_columns(("seg", *(f"{m} s" for m in methods), *(f"{m}/{first}" for m in methods[1:])))

        def row(label: object, times: dict[str, float], ratios: dict[str, float | None]) -> list:
            ratio_cells = [Text("-" if ratios[m] is None else f"{ratios[m]:.3f}", justify="right") for m in methods[1:]]
            return [label, *(number(times[m]) for m in methods), *ratio_cells]

        rows = [row(s.segment, s.times, s.ratios) for s in table.segments]
        rows.append(row(Text("total", style="bold"), table.total, table.total_ratio))
        self.fill(rows, segment)


class WhatIfTable(Table):
    """Per segment of a what-if run: its time against the run as opened, and its operational factors."""

    def __init__(self) -> None:
        super().__init__("seg", "time s", "was s", "change", "VSF_o", "ASF_o", "JSF_o", id="whatif-segments")

    def show(self, run: Run) -> None:
        before = (run.original or run).trajectory.durations
        rows = []
        for s in segment_summary(run.trajectory):
            k = s.segment - 1
            change = (s.duration / before[k] - 1.0) * 100.0 if before[k] > 0 else 0.0
            rows.append([
                k + 1, number(s.duration), number(before[k]), Text(f"{change:+.2f} %", justify="right"),
                *(factor(getattr(s, key, None)) for key in ("vsf_o", "asf_o", "jsf_o")),  # none for continuous
            ])
        self.fill(rows, self.cursor_row)
