"""The plot panel: one quantity of one joint or all joints against time, with limit lines.

`curves` and `limit_lines` prepare plain arrays from a run (tested without a
terminal); `TrajectoryPlot` draws them with plotext through textual-plotext.
"""

from __future__ import annotations

import numpy as np
from textual_plotext import PlotextPlot

from ptp_tui.tui.session import Run

QUANTITIES = ("position", "velocity", "acceleration", "jerk")
UNITS = {"position": "rad", "velocity": "rad/s", "acceleration": "rad/s²", "jerk": "rad/s³", "torque": "N m"}
COLORS = ("blue", "green", "red", "cyan", "magenta", "yellow", "orange", "gray")
HIGHLIGHT = "white"
SAMPLES = 800  # points across the whole trajectory, on top of every phase boundary


def quantities(run: Run) -> tuple[str, ...]:
    """What the plot can show for `run`: torque needs a robot with a dynamic model."""
    return (*QUANTITIES, "torque") if run.has_torque else QUANTITIES


def curves(run: Run, quantity: str, samples: int = SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """Times (n_t,) and the quantity of every joint there (n_t, n_joints), phase boundaries included."""
    traj = run.trajectory
    t = traj.sample_times(samples / traj.total_time if traj.total_time > 0 else 0.0)
    state = traj.evaluate(t)
    if quantity == "torque":
        from ptp_tui.verify import joint_torques

        return t, joint_torques(run.robot, state)
    values = {"position": state.q, "velocity": state.qd, "acceleration": state.qdd, "jerk": state.qddd}
    return t, values[quantity]


def limit_lines(run: Run, quantity: str, joint: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """The (t, value) polylines of `joint`'s limits: per-segment steps at ± the limit, position bounds,
    or ± rated torque."""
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
    limit = {"velocity": traj.limits.velocity, "acceleration": traj.limits.acceleration, "jerk": traj.limits.jerk}
    level = np.repeat(limit[quantity][:, joint], 2)
    t = np.repeat(ends, 2)[1:-1]
    return [(t, level), (t, -level)]


class TrajectoryPlot(PlotextPlot):
    """One quantity against time; the chosen segment between two vertical lines; limits as dotted lines."""

    can_focus = True

    def draw(self, run: Run, segment: int, quantity: str, joint: int | None) -> None:
        """Plot `quantity` of `joint` (None: every joint) along the whole run, highlighting `segment`."""
        traj = run.trajectory
        plt = self.plt
        plt.clear_figure()
        t, values = curves(run, quantity)
        joints = range(len(traj.joint_names)) if joint is None else [joint]
        for i in joints:
            color = COLORS[i % len(COLORS)]
            plt.plot(t, values[:, i], marker="braille", color=color, label=traj.joint_names[i])
            for lt, lv in limit_lines(run, quantity, i):
                plt.plot(lt, lv, marker="dot", color=color if joint is None else "red")
        start, end = traj.waypoint_times[segment], traj.waypoint_times[segment + 1]
        plt.vline(start, HIGHLIGHT)
        plt.vline(end, HIGHLIGHT)
        shown = values[:, list(joints)]
        if joint is None:  # the curves set the scale; far-away limits of other joints fall outside
            low, high = float(shown.min()), float(shown.max())
            pad = 0.05 * max(high - low, 1e-12)
            plt.ylim(low - pad, high + pad)
        plt.xlim(0.0, traj.total_time)
        who = "all joints" if joint is None else traj.joint_names[joint]
        plt.title(f"{quantity} {UNITS[quantity]} of {who}; segment {segment + 1}: {start:.3f} to {end:.3f} s")
        plt.xlabel("t s")
        self.refresh()
