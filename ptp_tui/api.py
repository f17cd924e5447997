"""The library in a few calls: load a robot, read waypoints, plan with it, summarise."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ptp_tui.continuous import ContinuousTrajectory, Zone
from ptp_tui.options import PlanOptions
from ptp_tui.pipeline import METHODS, plan_file, plan_robot  # noqa: F401  (METHODS, plan_robot: the API's names)
from ptp_tui.pipeline import PlannedRun as CheckedPlan
from ptp_tui.planner import Trajectory
from ptp_tui.robot import Robot


def plan_checked(
    robot: Robot,
    positions: np.ndarray,
    method: str = "proposed",
    config: str | None = None,
    accel: str = "paper",
    blend: str = "through",
    zone: Zone | None = None,
    *,
    torque_safe: bool = False,
    verify: bool = True,
    rate: float = 1000.0,
) -> CheckedPlan:
    """Plan, make torque-safe (if asked) and verify in one call, as `ptp plan [--torque-safe]` does (pipeline.py).

    `rate` (Hz) is the sample grid of the torque and limit checks, on top of every phase boundary.
    """
    options = PlanOptions((method,), config, accel, blend, zone, rate, torque_safe, verify)
    return plan_file(robot, positions, options).runs[0]


def segment_summary(traj: Trajectory | ContinuousTrajectory, take: np.ndarray | None = None) -> list[dict[str, Any]]:
    """Per segment (those at the indices `take`, default all): duration, max-displacement joint, operational
    factors and limiting joints.

    Every column is computed once over all segments, so the cost is linear in their number.
    """
    if isinstance(traj, ContinuousTrajectory):
        return continuous_summary(traj, take)
    pick = slice(None) if take is None else take
    names = np.array([*traj.joint_names, None], dtype=object)  # index -1: no joint
    moving = traj.max_joint >= 0
    factors = traj.operational_factors
    p = traj.profiles
    active = np.stack([p.reaches_velocity, p.reaches_acceleration, np.ones(traj.n_segments, bool)], axis=1) & moving[:, None]
    limiting = np.where(active, traj.limiting_joints, -1)
    columns = {
        "segment": np.arange(1, traj.n_segments + 1)[pick],
        "start_time": traj.start_times[pick],
        "duration": traj.durations[pick],
        "max_joint": names[traj.max_joint[pick]],
        "displacement": p.distance[pick],
        "vsf_o": factors[pick, 0], "asf_o": factors[pick, 1], "jsf_o": factors[pick, 2],
        "planned_velocity": traj.planned.velocity[pick, 0],
        "planned_acceleration": traj.planned.acceleration[pick, 0],
        "planned_jerk": traj.planned.jerk[pick, 0],
    }
    limited = [{q: j for q, j in zip("vaj", row) if j is not None} for row in names[limiting[pick]].tolist()]
    return _rows({**columns, "limited_by": limited})


def _rows(columns: dict[str, Any]) -> list[dict[str, Any]]:
    """One dict per row of equally long columns (arrays become plain Python numbers)."""
    values = [c.tolist() if isinstance(c, np.ndarray) else c for c in columns.values()]
    keys = tuple(columns)
    return [dict(zip(keys, row)) for row in zip(*values)]


def continuous_summary(traj: ContinuousTrajectory, take: np.ndarray | None = None) -> list[dict[str, Any]]:
    """Per segment of a continuous trajectory (those at `take`, default all): its times and, per joint, how it
    passes the waypoint it ends on."""
    names = traj.joint_names
    passing = traj.passing
    pick = slice(None) if take is None else take

    def per_joint(values: np.ndarray) -> list[dict[str, float]]:
        return [dict(zip(names, row)) for row in values[1:][pick].tolist()]

    return _rows({
        "segment": np.arange(1, traj.n_segments + 1)[pick],
        "start_time": traj.start_times[pick],
        "duration": traj.durations[pick],
        "displacement": np.abs(traj.displacement).max(axis=1, initial=0.0)[pick],
        "end_velocity": per_joint(passing.qd),
        "end_acceleration": per_joint(passing.qdd),
        "end_deviation": per_joint(traj.deviation),
    })


def trajectory_summary(
    traj: Trajectory | ContinuousTrajectory, source: str, take: np.ndarray | None = None
) -> dict[str, Any]:
    """The whole plan as plain data, the same as `ptp plan --json` prints (only the segments at `take`, if given)."""
    extra = {"blend": traj.blend} if isinstance(traj, ContinuousTrajectory) else {}
    return {
        "source": source,
        "method": traj.method,
        **extra,
        "total_time": traj.total_time,
        "n_segments": traj.n_segments,
        "segments": segment_summary(traj, take),
    }


def limits_summary(robot: Robot, configurations: list[np.ndarray] | None = None) -> dict[str, Any]:
    """Every joint's limits as plain data, as `ptp limits --json` prints them.

    Dynamic robots: at each configuration (default: home), the quantities of the paper's
    Tables 2 to 5. Tabulated robots: their named configurations (no q to evaluate at).
    """
    from ptp_tui.errors import PtpError
    from ptp_tui.limits import cannot_hold, configuration_limits

    head = {"robot": robot.name, "torque_margin": robot.torque_margin, "accel_time": robot.accel_time}
    if not robot.has_dynamics:
        if configurations:
            raise PtpError(
                f"robot {robot.name} has tabulated limits per named configuration ({', '.join(robot.configs)}); "
                "--at applies to robots with a URDF"
            )
        tables = [
            {"name": name, "joints": [
                {"name": j.name, "rated_torque": j.rated_torque, "max_velocity": float(t.velocity[i]),
                 "max_acceleration": float(t.acceleration[i]), "max_jerk": float(t.jerk[i])}
                for i, j in enumerate(robot.joints)
            ]}
            for name, t in robot.configs.items()
        ]
        return {**head, "kind": "tabulated", "configurations": tables}
    if not configurations:
        if robot.home is None:
            raise PtpError(f"robot {robot.name}: its sheet gives no home configuration; pass one with --at")
        named = [("home", robot.home)]
    else:
        named = [(f"--at {k + 1}", q) for k, q in enumerate(configurations)]
    out = []
    for name, q in named:
        c = configuration_limits(robot, q)
        out.append({"name": name, "q": c.q.tolist(), "joints": [
            {"name": j.name, "prismatic": j.prismatic, "inertia": float(c.inertia[i]), "gravity_torque": float(c.gravity[i]),
             "rated_torque": float(c.rated[i]), "margin_torque": float(c.margin[i]),
             "max_velocity": float(c.velocity[i]), "max_acceleration": _number(c.acceleration[i]),
             "max_acceleration_alone": _number(c.alone[i]), "max_jerk": _number(c.jerk[i]),
             "holds": bool(c.holds[i]), "from_urdf": list(j.from_urdf),
             "problem": None if c.holds[i] else cannot_hold(robot, i, c.q, c.gravity[i])}
            for i, j in enumerate(robot.joints)
        ]})
    return {**head, "kind": "dynamic", "configurations": out}


def _number(x: float) -> float | None:
    """A float for JSON, None where it is NaN (a limit that does not exist)."""
    return None if math.isnan(x) else float(x)
