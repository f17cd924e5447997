"""Continuous planning: the blend the user asked for, never slower than the point-to-point trajectory."""

from __future__ import annotations

import numpy as np

from ptp_tui.continuous.motion import ContinuousTrajectory
from ptp_tui.continuous.through import Usage, plan_through
from ptp_tui.continuous.zone import Zone, plan_zone
from ptp_tui.errors import PtpError
from ptp_tui.planner import SegmentLimits, Trajectory, check_waypoints, plan

BLENDS = ("through", "zone")


def plan_continuous(
    waypoints: np.ndarray,
    limits: SegmentLimits,
    joint_names: tuple[str, ...],
    position_limits: tuple[np.ndarray, np.ndarray] | None = None,
    blend: str = "through",
    zone: Zone | None = None,
    base: Trajectory | None = None,
    usage: Usage | None = None,
) -> ContinuousTrajectory:
    """A continuous trajectory through `waypoints` (n_points, n_joints) under per-segment `limits`.

    `blend` is "through" (exact passage) or "zone" (within `zone`: the faster of corners rounded
    rest-to-rest and the through search carried on with passing positions free within the zone); `base` defaults to
    the proposed point-to-point trajectory, which the result is never slower than.
    """
    if blend not in BLENDS:
        raise PtpError(f"unknown blend {blend!r}; expected one of {', '.join(BLENDS)}")
    waypoints = check_waypoints(waypoints, joint_names)
    n_j = waypoints.shape[1]
    limits = limits.per_segment(len(waypoints) - 1, n_j)
    bounds = position_limits or (np.full(n_j, -np.inf), np.full(n_j, np.inf))
    base = base if base is not None else plan(waypoints, limits, joint_names, "proposed")
    if blend == "zone" and zone is None:
        raise PtpError("zone blending needs a tolerance (rad per joint, or a fraction of the segment)")
    if blend == "through":
        return plan_through(base, limits, bounds, usage)
    shifted = plan_through(base, limits, bounds, usage, zone.allowed(waypoints))
    rounded = plan_zone(base, limits, bounds, zone, usage)
    return rounded if rounded.total_time < shifted.total_time else shifted
