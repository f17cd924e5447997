"""Plain-text tables of plan summaries for the terminal (and the ratios between methods)."""

from __future__ import annotations

import math
from typing import Iterator, TypeVar

import numpy as np

from ptp_tui.summaries import (
    Comparison, ContinuousSegmentRow, DynamicConfiguration, FastSegment, LimitsSummary, SegmentRow, SegmentTimes,
    TabulatedConfiguration, TorqueFastestSummary, TrajectorySummary,
)

LONG = 60  # a table of more segments than this shows its first HEAD and last TAIL rows (--json has all)
HEAD, TAIL = 40, 10
Row = TypeVar("Row", SegmentRow, ContinuousSegmentRow, SegmentTimes, FastSegment)


def time_ratios(summaries: list[TrajectorySummary]) -> Comparison:
    """Time of every method per segment and in total, and each one's time over the first method's."""
    base = summaries[0]
    methods = tuple(s.method for s in summaries)

    def ratios(times: list[float]) -> dict[str, float | None]:
        return {m: (t / times[0] if times[0] > 0 else None) for m, t in zip(methods, times)}

    segments = []
    for k, seg in enumerate(base.segments):
        times = [s.segments[k].duration for s in summaries]
        segments.append(SegmentTimes(seg.segment, dict(zip(methods, times)), ratios(times)))
    totals = [s.total_time for s in summaries]
    return Comparison(methods, tuple(segments), dict(zip(methods, totals)), ratios(totals))


def format_plan(summary: TrajectorySummary, robot: str, config: str | None) -> str:
    """One method's plan: a row per segment, then the total."""
    where = f"{robot}" + (f", configuration {config}" if config else "")
    if summary.method == "continuous":
        return format_continuous(summary, where)
    w = max([9, *(len(s.max_joint or "-") for s in summary.segments)])
    lines = [
        f"{summary.method} method on {where}: {summary.source}",
        f"{'seg':>3} {'start s':>8} {'time s':>8} {'max joint':>{w}} {'disp rad':>9} "
        f"{'VSF_o':>6} {'ASF_o':>6} {'JSF_o':>6} {'v rad/s':>8} {'a rad/s2':>9} {'j rad/s3':>9}  limited by",
    ]
    for s in shown(summary.segments, lines):
        limited = " ".join(f"{q}:{j}" for q, j in s.limited_by.items()) or "-"
        lines.append(
            f"{s.segment:>3} {s.start_time:>8.3f} {s.duration:>8.4f} {s.max_joint or '-':>{w}} "
            f"{s.displacement:>9.4f} {s.vsf_o:>6.3f} {s.asf_o:>6.3f} {s.jsf_o:>6.3f} "
            f"{s.planned_velocity:>8.3f} {s.planned_acceleration:>9.3f} {s.planned_jerk:>9.2f}  {limited}"
        )
    lines.append(f"total {summary.total_time:.4f} s over {summary.n_segments} segments")
    return "\n".join(lines) + "\n"


def format_fastest(summary: TorqueFastestSummary, source: str) -> str:
    """What --torque-fastest planned per segment: its factors on the margin-free bounds (velocity, accelerating
    and braking half) and the max-displacement joint's bounds, then the time before and after."""
    w = max([9, *(len(s.joint or "-") for s in summary.segments)])
    lines = [
        f"torque-fastest: {summary.method} on {source}: as fast as rated torque allows, on uneven profiles",
        f"{'seg':>3} {'joint':>{w}} {'v x':>6} {'acc x':>6} {'brake x':>7} {'v rad/s':>8} {'a rad/s2':>9} "
        f"{'brake rad/s2':>12} {'j rad/s3':>9}",
    ]
    for s in shown(summary.segments, lines):
        lines.append(
            f"{s.segment:>3} {s.joint or '-':>{w}} {s.velocity_factor:>6.3f} {s.speeding_factor:>6.3f} "
            f"{s.braking_factor:>7.3f} {s.velocity:>8.3f} {s.speeding_acceleration:>9.3f} "
            f"{s.braking_acceleration:>12.3f} {s.jerk:>9.2f}"
        )
    before, after = summary.time_before, summary.time_after
    change = f" ({100 * (after - before) / before:+.2f} %)" if before > 0 else ""
    lines.append(f"torque-fastest: total {before:.4f} s (the method's plan) -> {after:.4f} s{change}")
    return "\n".join(lines) + "\n"


def shown(rows: tuple[Row, ...], lines: list[str]) -> Iterator[Row]:
    """The rows a terminal table prints: all of a short table, else the first HEAD and the last TAIL; where
    segment numbers jump (also in rows already picked by `shown_segments`), a line in `lines` counts the rest."""
    if len(rows) > LONG:
        rows = rows[:HEAD] + rows[-TAIL:]
    previous = 0  # segments are numbered from 1
    for row in rows:
        if row.segment > previous + 1:
            lines.append(f"... {row.segment - previous - 1:,} segments not shown (--json and --out hold every one) ...")
        previous = row.segment
        yield row


def shown_segments(n_segments: int) -> np.ndarray | None:
    """The segments a terminal table of `n_segments` prints (None: all), to summarise only those."""
    if n_segments <= LONG:
        return None
    return np.r_[:HEAD, n_segments - TAIL : n_segments]


def format_continuous(summary: TrajectorySummary, where: str) -> str:
    """A continuous plan: a row per segment with the velocity, then the acceleration, each joint passes the
    segment's end waypoint with (and, in zone blending, the largest deviation left there), then the total."""
    zone = summary.blend == "zone"
    names = list(summary.segments[0].end_velocity) if summary.segments else []
    w = max([9, *(len(n) + 2 for n in names)])

    def cells(values: dict[str, float]) -> str:
        return " ".join(f"{round(values[n], 4) + 0.0:>{w}.4f}" for n in names)

    joints = " ".join(f"{n:>{w}}" for n in names)
    lines = [
        f"continuous method ({summary.blend} blending) on {where}: {summary.source}",
        f"{'seg':>3} {'start s':>8} {'time s':>8} {'disp rad':>9}  {joints}" + ("  max dev rad" if zone else ""),
        f"{'':>31}velocity at the segment's end waypoint, rad/s",
    ]
    for s in shown(summary.segments, lines):
        deviation = f"  {max(abs(x) for x in s.end_deviation.values()):>11.6f}" if zone else ""
        lines.append(
            f"{s.segment:>3} {s.start_time:>8.3f} {s.duration:>8.4f} {s.displacement:>9.4f}  "
            f"{cells(s.end_velocity)}{deviation}"
        )
    lines.append(f"{'':>31}acceleration there, rad/s^2")
    for s in shown(summary.segments, lines):
        lines.append(f"{s.segment:>3} {'':>28}{cells(s.end_acceleration)}")
    lines.append(f"total {summary.total_time:.4f} s over {summary.n_segments} segments")
    return "\n".join(lines) + "\n"


def format_comparison(summaries: list[TrajectorySummary]) -> str:
    """Segment times of every method side by side, with the improvement of the first over the others."""
    table = time_ratios(summaries)
    methods = table.methods
    first = methods[0]
    head = " ".join(f"{m + ' s':>12}" for m in methods)
    gains = " ".join(f"{m + '/' + first:>20}" for m in methods[1:])
    lines = [f"comparison: time per segment ({first} first)", f"{'seg':>5} {head} {gains}"]

    def row(label: str, times: dict[str, float]) -> str:
        cells = " ".join(f"{times[m]:>12.4f}" for m in methods)
        ratio = " ".join(f"{(times[m] / times[first] if times[first] > 0 else float('nan')):>20.3f}" for m in methods[1:])
        return f"{label:>5} {cells} {ratio}"

    for seg in shown(table.segments, lines):
        lines.append(row(str(seg.segment), seg.times))
    lines.append(row("total", table.total))
    return "\n".join(lines) + "\n"


URDF_KEYS = {"rated_torque": "rated = the URDF's <limit effort>", "max_speed": "v = the URDF's <limit velocity>"}


def format_limits(summary: LimitsSummary) -> str:
    """`ptp limits`: a table per configuration of every joint's limit quantities (the paper's Tables 2 to 5)."""
    lines = [
        f"{summary.robot}: torque margin {summary.torque_margin:.0%} of rated torque, "
        f"{summary.accel_time:g} s to reach constant acceleration"
    ]
    table = tabulated_table if summary.kind == "tabulated" else dynamic_table
    for conf in summary.configurations:
        lines.append("")
        lines += table(conf, max(5, *(len(j.name) for j in conf.joints)))
    if summary.kind == "dynamic":
        lines += [
            "",
            "a: eq. 17 per joint, (rated - margin - |g|) / B_ii (--accel paper); j = a / accel time.",
            "a alone: the joint accelerating alone from rest, either way, with every joint's torque",
            "within rated - margin (what --accel coupled allows for a single-joint move).",
        ]
    return "\n".join(lines) + "\n"


def tabulated_table(conf: TabulatedConfiguration, w: int) -> list[str]:
    """The lines of one named configuration of a tabulated robot (joint names `w` wide)."""
    lines = [
        f"configuration {conf.name} (tabulated)",
        f"{'joint':<{w}} {'rated N m':>10} {'v rad/s':>9} {'a rad/s2':>10} {'j rad/s3':>11}",
    ]
    for j in conf.joints:
        rated = "-" if j.rated_torque is None else f"{j.rated_torque:.2f}"
        lines.append(f"{j.name:<{w}} {rated:>10} {j.max_velocity:>9.4f} {j.max_acceleration:>10.4f} {j.max_jerk:>11.3f}")
    return lines


def dynamic_table(conf: DynamicConfiguration, w: int) -> list[str]:
    """The lines of one configuration q of a dynamic robot, then what in it needs a word (joint names `w` wide)."""
    joints = conf.joints
    rad = ", ".join(f"{x:.6g}" + (" m" if j.prismatic else "") for j, x in zip(joints, conf.q))
    deg = ", ".join(f"{x:.6g} m" if j.prismatic else f"{math.degrees(x):.4g}" for j, x in zip(joints, conf.q))
    lines = [
        f"{conf.name}: q = ({rad}) rad = ({deg}) deg",
        f"{'joint':<{w}} {'B_ii kg m2':>11} {'g(q) N m':>10} {'rated N m':>10} {'margin N m':>11} "
        f"{'v rad/s':>8} {'a rad/s2':>10} {'a alone':>10} {'j rad/s3':>11}",
    ]
    for j in joints:
        lines.append(
            f"{j.name:<{w}} {_fixed(j.inertia, 11, 5)} {_fixed(j.gravity_torque, 10, 4)} "
            f"{_fixed(j.rated_torque, 10, 3)} {_fixed(j.margin_torque, 11, 3)} "
            f"{_fixed(j.max_velocity, 8, 4)} {_fixed(j.max_acceleration, 10, 4)} "
            f"{_fixed(j.max_acceleration_alone, 10, 4)} {_fixed(j.max_jerk, 11, 3)}"
            + ("" if j.holds else "  ! cannot hold itself")
        )
    lines += [f"! {j.problem}" for j in joints if not j.holds]
    for key, label in URDF_KEYS.items():
        taken = [j.name for j in joints if key in j.from_urdf]
        if taken:
            lines.append(f"{label} (the sheet gives none): {', '.join(taken)}")
    prismatic = [j.name for j in joints if j.prismatic]
    if prismatic:
        lines.append(f"prismatic ({', '.join(prismatic)}): q in m, then kg, N, m/s, m/s2, m/s3")
    return lines


def _fixed(x: float | None, width: int, digits: int) -> str:
    """x right-aligned with `digits` decimals, without a minus sign on a value that rounds to zero ("-" if None)."""
    if x is None:
        return f"{'-':>{width}}"
    return f"{round(x, digits) + 0.0:>{width}.{digits}f}"
