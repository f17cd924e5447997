"""The library in a few calls: load a robot, read waypoints, plan with it, summarise."""

from __future__ import annotations

import math
from dataclasses import fields
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.limits import cannot_hold, configuration_limits
from ptp_tui.motion import Motion
from ptp_tui.options import PlanOptions, check_options
from ptp_tui.pipeline import METHODS, plan_file, plan_robot  # noqa: F401  (METHODS, plan_robot: the API's names)
from ptp_tui.pipeline import PlannedRun as CheckedPlan
from ptp_tui.robot import Robot
from ptp_tui.summaries import (
    ContinuousSegmentRow, DynamicConfiguration, JointLimits, LimitsSummary, SegmentRow, TabulatedConfiguration,
    TabulatedJointLimits, TrajectorySummary,
)

if TYPE_CHECKING:
    from ptp_tui.continuous import ContinuousTrajectory

Row = TypeVar("Row", SegmentRow, ContinuousSegmentRow)


def plan_checked(robot: Robot, positions: np.ndarray, options: PlanOptions = PlanOptions()) -> CheckedPlan:
    """Plan with the one method of `options`, make it torque-safe (if asked) and verify it (unless told not to),
    as `ptp plan [--torque-safe]` does (pipeline.plan_file); `options.rate` (Hz) is the sample grid of the torque
    and limit checks, on top of every phase boundary. Options that `ptp plan` would refuse raise PtpError."""
    checked = check_options(options, "plan_checked")
    if len(checked.methods) != 1:
        raise PtpError(f"plan_checked: plans one method, not {', '.join(checked.methods)}; pipeline.plan_file plans several")
    return plan_file(robot, positions, checked).runs[0]


def segment_summary(traj: Motion, take: np.ndarray | None = None) -> list[SegmentRow] | list[ContinuousSegmentRow]:
    """Per segment (those at the indices `take`, default all): duration, max-displacement joint, operational
    factors and limiting joints.

    Every column is computed once over all segments, so the cost is linear in their number.
    """
    if traj.blend is not None:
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
    return _rows(SegmentRow, {**columns, "limited_by": limited})


def _rows(row: type[Row], columns: dict[str, Any]) -> list[Row]:
    """One `row` per row of equally long columns, named and ordered as its fields (arrays become Python numbers)."""
    assert tuple(columns) == tuple(f.name for f in fields(row)), f"the columns of {row.__name__}"
    values = [c.tolist() if isinstance(c, np.ndarray) else c for c in columns.values()]
    return list(map(row, *values))


def continuous_summary(traj: ContinuousTrajectory, take: np.ndarray | None = None) -> list[ContinuousSegmentRow]:
    """Per segment of a continuous trajectory (those at `take`, default all): its times and, per joint, how it
    passes the waypoint it ends on."""
    names = traj.joint_names
    passing = traj.passing
    pick = slice(None) if take is None else take

    def per_joint(values: np.ndarray) -> list[dict[str, float]]:
        return [dict(zip(names, row)) for row in values[1:][pick].tolist()]

    return _rows(ContinuousSegmentRow, {
        "segment": np.arange(1, traj.n_segments + 1)[pick],
        "start_time": traj.start_times[pick],
        "duration": traj.durations[pick],
        "displacement": np.abs(traj.displacement).max(axis=1, initial=0.0)[pick],
        "end_velocity": per_joint(passing.qd),
        "end_acceleration": per_joint(passing.qdd),
        "end_deviation": per_joint(traj.deviation),
    })


def trajectory_summary(traj: Motion, source: str, take: np.ndarray | None = None) -> TrajectorySummary:
    """The whole plan, whose `json()` is what `ptp plan --json` prints (only the segments at `take`, if given)."""
    rows = tuple(segment_summary(traj, take))
    return TrajectorySummary(source, traj.method, traj.blend, traj.total_time, traj.n_segments, rows)


def limits_summary(robot: Robot, configurations: list[np.ndarray] | None = None) -> LimitsSummary:
    """Every joint's limits, as `ptp limits` shows them (`json()`: as `ptp limits --json` prints them).

    Dynamic robots: at each configuration (default: home), the quantities of the paper's
    Tables 2 to 5. Tabulated robots: their named configurations (no q to evaluate at).
    """
    head = (robot.name, robot.torque_margin, robot.accel_time)
    if not robot.has_dynamics:
        return LimitsSummary(*head, "tabulated", tabulated_limits(robot, configurations))
    if not configurations:
        if robot.home is None:
            raise PtpError(f"robot {robot.name}: its sheet gives no home configuration; pass one with --at")
        named = [("home", robot.home)]
    else:
        named = [(f"--at {k + 1}", q) for k, q in enumerate(configurations)]
    return LimitsSummary(*head, "dynamic", tuple(dynamic_limits(robot, name, q) for name, q in named))


def tabulated_limits(robot: Robot, configurations: list[np.ndarray] | None) -> tuple[TabulatedConfiguration, ...]:
    """A tabulated robot's named configurations (it has no q to evaluate at, so `configurations` is refused)."""
    if configurations:
        raise PtpError(
            f"robot {robot.name} has tabulated limits per named configuration ({', '.join(robot.configs)}); "
            "--at applies to robots with a URDF"
        )
    return tuple(
        TabulatedConfiguration(name, tuple(
            TabulatedJointLimits(j.name, j.rated_torque, float(t.velocity[i]), float(t.acceleration[i]), float(t.jerk[i]))
            for i, j in enumerate(robot.joints)
        ))
        for name, t in robot.configs.items()
    )


def dynamic_limits(robot: Robot, name: str, q: np.ndarray) -> DynamicConfiguration:
    """A dynamic robot's limits at configuration `q` (the paper's Tables 2 to 5)."""
    c = configuration_limits(robot, q)
    return DynamicConfiguration(name, tuple(c.q.tolist()), tuple(
        JointLimits(
            j.name, j.prismatic, float(c.inertia[i]), float(c.gravity[i]), float(c.rated[i]), float(c.margin[i]),
            float(c.velocity[i]), _number(c.acceleration[i]), _number(c.alone[i]), _number(c.jerk[i]),
            bool(c.holds[i]), j.from_urdf, None if c.holds[i] else cannot_hold(robot, i, c.q, c.gravity[i]),
        )
        for i, j in enumerate(robot.joints)
    ))


def _number(x: float) -> float | None:
    """A float for JSON, None where it is NaN (a limit that does not exist)."""
    return None if math.isnan(x) else float(x)
