"""The Browse view's tables: every trajectory on screen, and the segments of the chosen one.

A point-to-point run shows its scale factors per segment; a continuous run, which has
none, shows how it passes each waypoint (fastest joint, largest deviation) instead.
"""

from __future__ import annotations

import numpy as np

from ptp_tui.api import segment_summary
from ptp_tui.summaries import ContinuousSegmentRow, SegmentRow
from ptp_tui.tui.session import Run
from ptp_tui.tui.tables import PagedTable, SegmentPages, factor, number, short_source


class RunsTable(PagedTable):
    """Every trajectory on screen, a page of PAGE rows at a time: source, method, segments, total time, robot;
    "was" marks a what-if change."""

    PAGE = 200  # 20,000 runs in one table would cost every key

    def __init__(self) -> None:
        super().__init__("#", "source", "method", "seg", "total s", "robot", "what-if", id="runs")
        self.items: list[Run] = []  # the runs on the page shown

    def sync(self, runs: list[Run], current: int) -> None:
        """Show run `current` of `runs`: a cursor move, new rows for runs added at the end of the page, or the
        page drawn again when it is another page or one of its runs was replaced (a what-if change)."""
        first = current - current % self.PAGE
        if first != self.first or runs[first:first + len(self.items)] != self.items:
            self.page(len(runs), current, lambda a, b: [_run_row(i, runs[i]) for i in range(a, b)])
            self.items = runs[self.first:self.first + self.PAGE]
            return
        for i in range(first + len(self.items), min(len(runs), first + self.PAGE)):
            self.add_row(*_run_row(i, runs[i]))
            self.items.append(runs[i])
        self.total = len(runs)
        self.move_to(current - first)


def _run_row(i: int, run: Run) -> list:
    robot = run.robot.name + (f" {run.config}" if run.config else "") if run.robot else "?"
    mode = " safe" if run.torque_safe else " fastest" if run.torque_fastest else ""
    method = run.method + (f" ({run.blend})" if run.continuous else "") + mode
    changed = f"was {run.original.total_time:.4f}" if run.original else ""
    return [i + 1, short_source(run.source), method, run.n_segments, number(run.total_time), robot, changed]


class SegmentsTable(SegmentPages):
    """One row per segment, a page at a time: timing and either the max-displacement joint, operational scale
    factors and limiting joints (point-to-point), or the fastest joint and largest deviation where it ends
    (continuous)."""

    POINT_TO_POINT = (
        "seg", "start s", "time s", "max", "disp rad", "VSF_o", "ASF_o", "JSF_o", "limited by",
        "v rad/s", "a rad/s²", "j rad/s³",
    )
    CONTINUOUS = ("seg", "start s", "time s", "disp rad", "end |q'| rad/s", "joint", "end |dev| rad")

    def __init__(self) -> None:
        super().__init__(*self.POINT_TO_POINT, id="segments")

    def columns_for(self, run: Run) -> None:
        self.set_columns(self.CONTINUOUS if run.continuous else self.POINT_TO_POINT)

    def segment_rows(self, run: Run, take: np.ndarray) -> list[list]:
        row = _continuous_segment if run.continuous else _segment
        return [row(s) for s in segment_summary(run.trajectory, take)]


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
