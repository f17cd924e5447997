"""The one planning sequence for a waypoint file: plan every method -> make torque-safe or fastest -> verify.

`ptp plan` and the Python API call `plan_file`; the batch runner and the TUI are to call it too,
so that a plan means the same wherever it is made.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ptp_tui.limits import segment_limits
from ptp_tui.motion import Motion
from ptp_tui.options import PlanOptions
from ptp_tui.planner import METHODS as POINT_TO_POINT
from ptp_tui.planner import plan
from ptp_tui.robot import Robot

if TYPE_CHECKING:
    from ptp_tui.torque_fastest import FastestPlan
    from ptp_tui.torque_safe import TorqueSafePlan
    from ptp_tui.verify import VerifyReport
    from ptp_tui.continuous import Zone

METHODS = (*POINT_TO_POINT, "continuous")  # every method plan_robot plans with


@dataclass(frozen=True)
class PlannedRun:
    """One method's result: the trajectory, what made it torque-safe or fastest within torque, its verification report."""

    trajectory: Motion
    report: VerifyReport | None  # None without verify
    torque_safe: TorqueSafePlan | None  # None without torque_safe
    fastest: FastestPlan | None = None  # None without torque_fastest (and for continuous trajectories)

    @property
    def ok(self) -> bool:
        """True when the trajectory was verified and passed every check."""
        return self.report is not None and self.report.ok


@dataclass(frozen=True)
class PlannedRuns:
    """Every method's run on one waypoint file, in the order of the options' methods."""

    runs: tuple[PlannedRun, ...]

    @property
    def trajectories(self) -> list[Motion]:
        return [r.trajectory for r in self.runs]

    @property
    def reports(self) -> list[VerifyReport]:
        """The verification reports (empty without verify)."""
        return [r.report for r in self.runs if r.report is not None]

    @property
    def torque_safe(self) -> list[TorqueSafePlan]:
        """What made each run torque-safe (empty without torque_safe)."""
        return [r.torque_safe for r in self.runs if r.torque_safe is not None]

    @property
    def fastest(self) -> list[FastestPlan]:
        """What torque_fastest made of each point-to-point run (empty without torque_fastest)."""
        return [r.fastest for r in self.runs if r.fastest is not None]


def plan_robot(
    robot: Robot,
    positions: np.ndarray,
    method: str = "proposed",
    config: str | None = None,
    accel: str = "paper",
    blend: str = "through",
    zone: Zone | None = None,
) -> Motion:
    """Plan `positions` (n_points, n_joints, rad) on `robot` with its limits per segment.

    The continuous method passes intermediate waypoints in motion: exactly (`blend`
    "through") or within `zone` ("zone"), see `ptp_tui.continuous`.
    """
    limits = segment_limits(robot, positions, config, accel)
    if method == "continuous":
        from ptp_tui.torque_safe import plan_on_robot

        return plan_on_robot(robot, np.asarray(positions, float), limits, blend, zone)
    return plan(positions, limits, robot.joint_names, method)


def plan_file(
    robot: Robot,
    positions: np.ndarray,
    options: PlanOptions,
    step: Callable[[Any], Any] = lambda done: done,
    before_verify: Callable[[Sequence[Motion]], None] | None = None,
) -> PlannedRuns:
    """Plan `positions` with every method of checked `options`, make them torque-safe and verify them, as asked.

    `step` sees each stage's result as it is done (a progress bar); `before_verify` may refuse the
    trajectories before verification runs (a rate too high to write fails early). Raises PtpError.
    """
    o = options
    zone = o.zone
    trajs = [step(plan_robot(robot, positions, m, o.config, o.accel, o.blend, zone)) for m in o.methods]
    safe: list[TorqueSafePlan | None] = [None] * len(trajs)
    if o.torque_safe:
        safe = step(make_torque_safe(robot, trajs, o))
        trajs = [s.trajectory for s in safe]
    fast: list[FastestPlan | None] = [None] * len(trajs)
    if o.torque_fastest:
        fast = step(make_fastest(robot, trajs, o))
        trajs = [t if f is None else f.trajectory for t, f in zip(trajs, fast)]
    if before_verify is not None:
        before_verify(trajs)
    reports: list[VerifyReport | None] = [None] * len(trajs)
    if o.verify:
        reports = step(verify_runs(robot, trajs, o))
    return PlannedRuns(tuple(PlannedRun(*run) for run in zip(trajs, reports, safe, fast)))


def make_torque_safe(robot: Robot, trajs: Sequence[Motion], options: PlanOptions) -> list[TorqueSafePlan]:
    """Every trajectory slowed where it would exceed rated torque, checked at the options' rate."""
    from ptp_tui.torque_safe import torque_safe_plans

    return torque_safe_plans(robot, list(trajs), options.config, options.accel, options.rate)


def make_fastest(robot: Robot, trajs: Sequence[Motion], options: PlanOptions) -> list[FastestPlan | None]:
    """Every point-to-point trajectory re-planned as fast as rated torque allows, confirmed at the options' rate."""
    from ptp_tui.torque_fastest import torque_fastest_plans

    return torque_fastest_plans(robot, list(trajs), options.accel, options.rate)


def verify_runs(robot: Robot, trajs: Sequence[Motion], options: PlanOptions) -> list[VerifyReport]:
    """Every trajectory checked against the robot's limits and torques, also at the options' sample times."""
    from ptp_tui.verify import verify_plans

    return verify_plans(robot, list(trajs), options.config, options.accel, options.rate)
