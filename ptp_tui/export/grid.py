"""A trajectory on a uniform time grid, as controllers stream it: exact states, torques, units."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.export.written import Written
from ptp_tui.planner import State
from ptp_tui.results import MAX_SAMPLE_ROWS

END_GAP = 1e-6  # s: a grid time closer than this to the end is dropped, the end itself is the last sample
QUANTITIES = ("position", "velocity", "acceleration", "jerk")


@dataclass(frozen=True)
class GridSamples:
    """The exact state at every grid time, and for robots with a model the joint torques (N m)."""

    t: np.ndarray  # (n_t,) s
    state: State  # SI units: rad or m, per s, s^2, s^3
    torque: np.ndarray | None  # (n_t, n_joints)


def grid_times(total: float, rate: float) -> np.ndarray:
    """0, 1/rate, 2/rate, ... before the end, then the end itself exactly: the last step is at most 1/rate."""
    n = max(math.ceil((total - END_GAP) * rate), 0)
    t = np.arange(n) / rate
    return np.append(t[t < total - END_GAP], total)


def check_rate(rate: float, total: float, n_joints: int, what: str) -> None:
    """Refuse a grid beyond MAX_SAMPLE_ROWS values (a mistaken rate, not a reason to run out of memory)."""
    if (total * rate + 1) * n_joints > MAX_SAMPLE_ROWS:
        raise PtpError(f"{what}: {total:.6g} s at {rate:g} Hz is more than {MAX_SAMPLE_ROWS:.0e} values; lower --rate")


def sample_grid(written: Written, rate: float) -> GridSamples:
    """Evaluate `written` exactly at every time of its grid at `rate` Hz."""
    traj = written.trajectory
    check_rate(rate, traj.total_time, len(traj.joint_names), f"{written.source} ({written.method})")
    t = grid_times(traj.total_time, rate)
    return evaluate_at(written, t)


def evaluate_at(written: Written, t: np.ndarray) -> GridSamples:
    """The state, and where the robot has a model the joint torques, at times `t`."""
    exact = written.trajectory.evaluate(t)
    state = State(exact.q + 0.0, exact.qd + 0.0, exact.qdd + 0.0, exact.qddd + 0.0)  # -0.0 written as 0.0
    torque = None
    if written.robot.has_dynamics:
        from ptp_tui.verify import joint_torques

        torque = joint_torques(written.robot, state)
    return GridSamples(t, state, torque)


def unit_scale(prismatic: tuple[bool, ...], degrees: bool) -> np.ndarray:
    """Per joint, the factor from SI to the exported unit: 180/pi for revolute joints in degrees, else 1."""
    return np.array([1.0 if p or not degrees else 180.0 / math.pi for p in prismatic])


def unit(prismatic: bool, degrees: bool, order: int) -> str:
    """The unit of a joint's position derivative of `order` (0 position ... 3 jerk)."""
    base = "m" if prismatic else ("deg" if degrees else "rad")
    return base + ("", "/s", "/s^2", "/s^3")[order]
