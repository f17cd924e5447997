"""Per-joint limits for planning (paper Section IV): velocity, acceleration and jerk.

Tabulated robots give their limits per named configuration; the same limits then
apply to every segment.
"""

from __future__ import annotations

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.planner import SegmentLimits
from ptp_tui.robot import Robot

ACCEL_MODES = ("paper", "coupled")


def tabulated_limits(robot: Robot, config: str | None, n_segments: int) -> SegmentLimits:
    """The configuration's tabulated limits, repeated for every segment."""
    table = robot.config(config)
    rows = max(n_segments, 0)
    return SegmentLimits(*(np.tile(x, (rows, 1)) for x in (table.velocity, table.acceleration, table.jerk)))


def segment_limits(
    robot: Robot, waypoints: np.ndarray, config: str | None = None, accel: str = "paper"
) -> SegmentLimits:
    """Limits for every segment between consecutive waypoints (n_points, n_joints)."""
    if accel not in ACCEL_MODES:
        raise PtpError(f"unknown acceleration mode {accel!r}; expected one of {', '.join(ACCEL_MODES)}")
    n_segments = len(waypoints) - 1
    if not robot.has_dynamics:
        return tabulated_limits(robot, config, n_segments)
    if config is not None:
        raise PtpError(f"robot {robot.name} derives its limits from its model; --config applies to tabulated robots")
    raise PtpError(f"robot {robot.name}: limits from dynamics are not available in this version")
