"""The library in a few calls: load a robot, read waypoints, plan with it, summarise."""

from __future__ import annotations

from typing import Any

import numpy as np

from ptp_tui.limits import segment_limits
from ptp_tui.planner import Trajectory, plan
from ptp_tui.robot import Robot


def plan_robot(
    robot: Robot,
    positions: np.ndarray,
    method: str = "proposed",
    config: str | None = None,
    accel: str = "paper",
) -> Trajectory:
    """Plan `positions` (n_points, n_joints, rad) on `robot` with its limits per segment."""
    return plan(positions, segment_limits(robot, positions, config, accel), robot.joint_names, method)


def segment_summary(traj: Trajectory) -> list[dict[str, Any]]:
    """Per segment: duration, max-displacement joint, operational factors and limiting joints."""
    names = traj.joint_names
    factors = traj.operational_factors
    limiting = traj.limiting_joints
    rows = []
    for k in range(traj.n_segments):
        moving = traj.max_joint[k] >= 0
        active = _active_limits(traj, k) if moving else []
        rows.append(
            {
                "segment": k,
                "start_time": float(traj.start_times[k]),
                "duration": float(traj.durations[k]),
                "max_joint": names[traj.max_joint[k]] if moving else None,
                "displacement": float(traj.profiles.distance[k]),
                "vsf_o": float(factors[k, 0]),
                "asf_o": float(factors[k, 1]),
                "jsf_o": float(factors[k, 2]),
                "planned_velocity": float(traj.planned.velocity[k, 0]),
                "planned_acceleration": float(traj.planned.acceleration[k, 0]),
                "planned_jerk": float(traj.planned.jerk[k, 0]),
                "limited_by": {q: names[limiting[k, i]] for i, q in enumerate("vaj") if q in active},
            }
        )
    return rows


def _active_limits(traj: Trajectory, k: int) -> list[str]:
    """Which limits the segment's profile actually reaches: v if it cruises, a if it holds a_max, j always."""
    active = ["j"]
    if traj.profiles.reaches_acceleration[k]:
        active.insert(0, "a")
    if traj.profiles.reaches_velocity[k]:
        active.insert(0, "v")
    return active


def trajectory_summary(traj: Trajectory, source: str) -> dict[str, Any]:
    """The whole plan as plain data, the same as `ptp plan --json` prints."""
    return {
        "source": source,
        "method": traj.method,
        "total_time": traj.total_time,
        "n_segments": traj.n_segments,
        "segments": segment_summary(traj),
    }
