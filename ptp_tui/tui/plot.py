"""The plot panel: one quantity of one joint or all joints against time, with limit lines.

`curves`, `limit_lines` and `clip` prepare plain arrays from a run (tested
without a terminal); `TrajectoryPlot` draws them with plotext through textual-plotext,
with as many points as the canvas can show (plotext's cost grows with them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Hashable

import numpy as np
from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.geometry import Size
from textual.widgets import Static

from ptp_tui.planner import limit_envelope
from ptp_tui.tui.session import Run
from ptp_tui.tui.view import Chosen, View

if TYPE_CHECKING:
    from ptp_tui.tui.canvas import Curves

QUANTITIES = ("position", "velocity", "acceleration", "jerk")
UNITS = {"position": "rad", "velocity": "rad/s", "acceleration": "rad/s²", "jerk": "rad/s³", "torque": "N m"}
# Six colours told apart on dark terminals and by colour-blind readers (Okabe and Ito's palette, RGB).
COLORS = ((86, 180, 233), (230, 159, 0), (0, 158, 115), (240, 228, 66), (213, 94, 0), (204, 121, 167))
HIGHLIGHT = "white"
SAMPLES = 400  # points across the plotted time, on top of the phase boundaries (the app: 2 per canvas column)
STEPS = 100  # segments up to which limit lines are drawn as exact steps; beyond, sampled at SAMPLES times


def quantities(run: Run) -> tuple[str, ...]:
    """What the plot can show for `run`: torque needs a robot with a dynamic model."""
    return (*QUANTITIES, "torque") if run.has_torque else QUANTITIES


def curves(
    run: Run, quantity: str, samples: int = SAMPLES, window: tuple[float, float] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Times (n_t,) across `window` (default: the whole motion) and the quantity of every joint there
    (n_t, n_joints): `samples` even steps plus the phase boundaries, unless these are more than the
    screen can tell apart (a long motion), so a plot costs the same at 10 or 10,000 segments."""
    traj = run.trajectory
    start, end = window or (0.0, float(traj.waypoint_times[-1]))
    bounds = traj.phase_times()
    bounds = bounds[(bounds >= start) & (bounds <= end)]
    t = np.unique(np.concatenate([np.linspace(start, end, samples), bounds if len(bounds) <= samples else []]))
    state = traj.evaluate(t)
    if quantity == "torque":
        from ptp_tui.verify import joint_torques

        return t, joint_torques(run.robot, state)
    values = {"position": state.q, "velocity": state.qd, "acceleration": state.qdd, "jerk": state.qddd}
    return t, values[quantity]


def clip(t: np.ndarray, v: np.ndarray, start: float, end: float) -> tuple[np.ndarray, np.ndarray]:
    """The polyline (t, v) within [start, end], its ends taken just inside (a step line's value there)."""
    inset = 1e-9 * (end - start)
    inside = (t > start) & (t < end)
    ends = np.interp([start + inset, end - inset], t, v)
    return np.concatenate([[start], t[inside], [end]]), np.concatenate([ends[:1], v[inside], ends[1:]])


def limit_lines(run: Run, quantity: str, joint: int, samples: int = SAMPLES) -> list[tuple[np.ndarray, np.ndarray]]:
    """The (t, value) polylines of `joint`'s limits: per-segment steps at ± the limit (beyond STEPS segments,
    its value at `samples` even times), position bounds, or ± rated torque."""
    traj = run.trajectory
    ends = traj.waypoint_times
    if quantity == "torque":
        rated = run.robot.joints[joint].rated_torque
        edge = np.array([ends[0], ends[-1]])
        return [(edge, np.full(2, rated)), (edge, np.full(2, -rated))]
    if quantity == "position":
        if run.robot is None:
            return []
        low, high = run.robot.position_limits
        edge = np.array([ends[0], ends[-1]])
        return [(edge, np.full(2, bound[joint])) for bound in (low, high) if np.isfinite(bound[joint])]
    bounds = limit_envelope(traj)  # on uneven profiles (--torque-fastest) the larger half's
    limit = {"velocity": bounds.velocity, "acceleration": bounds.acceleration, "jerk": bounds.jerk}
    levels = limit[quantity][:, joint]
    if len(levels) > STEPS:  # more steps than the screen can show: the limit at evenly spaced times
        t = np.linspace(ends[0], ends[-1], samples)
        level = levels[np.clip(np.searchsorted(ends, t, side="right") - 1, 0, len(levels) - 1)]
    else:
        level, t = np.repeat(levels, 2), np.repeat(ends, 2)[1:-1]
    t, level = corners(t, level)
    return [(t, level), (t, -level)]


def corners(t: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The polyline (t, v) without the points inside its flat runs (the same line: plotext's cost grows with the
    points, and a limit is mostly flat)."""
    inner = np.zeros(len(v), bool)
    inner[1:-1] = (v[1:-1] == v[:-2]) & (v[1:-1] == v[2:])
    return t[~inner], v[~inner]


def segment_window(run: Run, segment: int) -> tuple[float, float]:
    """The time span of `segment`."""
    times = run.trajectory.waypoint_times
    return float(times[segment]), float(times[segment + 1])


def legend(names: tuple[str, ...], joints: list[int]) -> Text:
    """One coloured dash and name per plotted joint, drawn above the plot so it never hides a curve."""
    parts: list[str | tuple[str, str]] = []
    for i in joints:
        parts += [("━━ ", "rgb({},{},{})".format(*COLORS[i % len(COLORS)])), names[i], "  "]
    return Text.assemble(*parts, no_wrap=True, overflow="ellipsis")


class TrajectoryPlot(View, Vertical):
    """One quantity against time; the chosen segment between two vertical lines (or zoomed to); limits as
    dotted lines; the legend above the canvas."""

    can_focus = True
    expected = Size(0, 0)  # the canvas size it will get when first shown (see `expect`)

    def compose(self) -> ComposeResult:
        from ptp_tui.tui.canvas import Curves

        yield Static(classes="legend")
        yield Curves()

    @property
    def canvas(self) -> Curves:
        return self.query_one("Curves")

    def expect(self, pane: Size) -> None:
        """Shown in a pane of size `pane`, its canvas will get the pane less the legend line: draw at that size
        while hidden (a wrong guess costs a drawing when shown)."""
        self.expected = Size(pane.width, pane.height - 1)

    @property
    def canvas_size(self) -> Size:
        """The canvas' size, or while it is not laid out, the size expected."""
        return self.canvas.size if self.canvas.size.area else self.expected

    def sync(self, chosen: Chosen) -> None:
        if self.canvas_size.area:  # its width sets the points drawn (a resize syncs again)
            super().sync(chosen)

    def prepare(self, chosen: Chosen) -> None:
        """Draw `chosen` and build the figure (plotext's share of a drawing: the largest)."""
        super().prepare(chosen)
        self.canvas.built_at(self.canvas_size)

    def key(self, chosen: Chosen) -> Hashable:
        c = chosen
        return c.run, c.segment, c.quantity, c.joint, c.zoom, self.canvas_size

    def draw(self, chosen: Chosen) -> None:
        """Plot the chosen quantity and joint (None: every joint) along the whole run, highlighting (or zoomed
        to) the chosen segment, with two points per column of the canvas (its braille resolution)."""
        run, segment, quantity, joint, zoom = chosen.run, chosen.segment, chosen.quantity, chosen.joint, chosen.zoom
        traj = run.trajectory
        canvas = self.canvas
        samples = 2 * max(self.canvas_size.width, 20)
        plt = canvas.plt
        plt.clear_figure()
        start, end = segment_window(run, segment)
        window = (start, end) if zoom else (0.0, traj.total_time)
        t, values = curves(run, quantity, samples, window=window if zoom else None)
        joints = list(range(len(traj.joint_names))) if joint is None else [joint]
        for i in joints:
            color = COLORS[i % len(COLORS)]
            plt.plot(t, values[:, i], marker="braille", color=color)
            for lt, lv in limit_lines(run, quantity, i, samples // 2):  # clipped: plotext draws a whole line
                plt.plot(*clip(lt, lv, *window), marker="dot", color=color)
        if not zoom:
            plt.vline(start, HIGHLIGHT)
            plt.vline(end, HIGHLIGHT)
        if joint is None or zoom:  # the curves set the scale; far-away limits of other joints fall outside
            near = values[:, joints]
            low, high = float(near.min()), float(near.max())
            pad = 0.05 * max(high - low, 1e-12)
            plt.ylim(low - pad, high + pad)
        plt.xlim(*window)
        who = "all joints" if joint is None else traj.joint_names[joint]
        zoomed = " (zoom)" if zoom else ""
        plt.title(f"{quantity} {UNITS[quantity]} of {who}; segment {segment + 1}: {start:.3f} to {end:.3f} s{zoomed}")
        plt.xlabel("t s")
        self.query_one(Static).update(legend(traj.joint_names, joints))
        canvas.changed()
