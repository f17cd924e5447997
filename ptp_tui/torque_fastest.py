"""Fastest within rated torque: uneven profiles whose bounds follow the verified torque, no margin held back.

The paper plans every segment on one acceleration bound, the smaller of its two ends,
with 20 % of rated torque kept back for what it does not compute. This mode plans each
segment's accelerating half on the torque at its start and its braking half on the
torque at its end (`limits.half_limits` at margin 0, `planner.plan_uneven`), then fits
three factors per segment to the torque verified with the full inverse dynamics and
friction: on the accelerating half's acceleration bound, on the braking half's, and on
the velocity limit (at most 1: the drive's). Each is the largest in (0, `HIGHEST`] whose
own part of the segment (accelerating, cruising, braking) stays within rated torque,
bisected, in a few rounds since the parts share the peak velocity; the whole result is
then verified and a segment failing between samples is nudged down. The jerk limit
follows IV.C from the segment's acceleration limit, the larger of its two halves'
bounds: jerk = that / accel_time in both halves, so no jerk phase at full acceleration
is shorter than accel_time. Every segment starts and ends at rest, so segments are
independent.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.limits import half_limits
from ptp_tui.planner import METHODS, SegmentLimits, Trajectory, plan_uneven
from ptp_tui.robot import Robot
from ptp_tui.summaries import FastSegment, TorqueFastestSummary
from ptp_tui.torque_safe import PRECISION, bisect_largest, peak_use, segment_samples
from ptp_tui.verify import PER_PHASE, RATE, TOLERANCE

HIGHEST = 8.0  # largest factor tried on a half's margin-free bounds: their torque is at rest, at the segment's ends
SMALLEST = 1e-2  # below this factor a part of a segment is declared impossible, as in torque_safe
ROUNDS = 4  # rounds at most of fitting the three factors one after the other
CONFIRMS = 20  # rounds of confirming the whole result and nudging segments that fail between samples
PARTS = ("accelerating", "cruising", "braking")
SEARCH_PER_PHASE = 8  # samples inside every phase while fitting (verification's 32 confirm the result): the same
# times to 4 digits on bench_toppra's 400 moves, in half the CPU
FITS = ((1, 0), (2, 2), (0, 1))  # (factor, part it is fitted to): speeding bounds, braking bounds, velocity


@dataclass(frozen=True)
class FastestPlan:
    """A trajectory within rated torque on uneven profiles, and per segment its factors on the margin-free
    bounds: velocity, accelerating half, braking half, (n_segments, 3)."""

    trajectory: Trajectory
    speeding: SegmentLimits  # the accelerating halves' bounds planned, factors applied
    braking: SegmentLimits  # the braking halves' bounds planned, factors applied
    factors: np.ndarray
    time_before: float  # s, the paper's plan under the robot's own limits


def torque_fastest(
    robot: Robot, traj: Trajectory, accel: str = "paper", rate: float = RATE, precision: float = PRECISION
) -> FastestPlan:
    """`traj`'s waypoints planned as fast as rated torque allows along the whole verified motion, jerk-limited."""
    if not robot.has_dynamics or any(j.rated_torque is None for j in robot.joints):
        raise PtpError(f"robot {robot.name}: --torque-fastest (planning up to rated torque) needs a dynamic model "
                       "(a URDF) and rated torques")
    if traj.method not in METHODS:
        raise PtpError(f"torque_fastest plans point-to-point trajectories ({', '.join(METHODS)}), not {traj.method}")
    free = dataclasses.replace(robot, torque_margin=0.0)
    up, down = half_limits(free, traj.waypoints, accel)
    rated = np.array([j.rated_torque for j in robot.joints])
    fit = _Fit(robot, traj, up, down, rated)
    factors = np.ones((traj.n_segments, 3))
    moving = traj.max_joint >= 0
    for _ in range(ROUNDS):  # until a round leaves every part within rated torque (the second, as a rule)
        for i, part in FITS:
            factors = fit.raise_factor(factors, i, part, moving, precision)
        if np.all(part_use(robot, fit.plan(factors), rated, (), None, SEARCH_PER_PHASE) <= 1.0 + TOLERANCE):
            break
    for _ in range(CONFIRMS):  # the rate grid moves with the start times: confirm on the whole result
        result = fit.plan(factors)
        still = part_use(robot, result, rated, (RATE, rate)).max(axis=1) > 1.0 + TOLERANCE
        if not still.any():
            speeding, braking = fit.bounds(factors)
            return FastestPlan(result, speeding, braking, factors, traj.total_time)
        factors = np.where(still[:, None], factors * (1.0 - precision), factors)
    raise PtpError(f"segments {', '.join(str(k + 1) for k in np.flatnonzero(still))}: could not be brought within rated torque")


def torque_fastest_plans(robot: Robot, trajs: list[Any], accel: str, rate: float = RATE) -> list[FastestPlan | None]:
    """Every point-to-point trajectory planned as fast as rated torque allows (None for continuous ones: they
    are planned within it already, `torque_safe.plan_on_robot`)."""
    return [torque_fastest(robot, t, accel, rate) if t.method in METHODS else None for t in trajs]


def torque_fastest_summary(result: FastestPlan, take: np.ndarray | None = None) -> TorqueFastestSummary:
    """The times before and after and, per segment (those at `take`, or all), its factors and the bounds its
    halves were planned on (for the reference method the smallest of all joints', as segments.parquet has them)."""
    traj = result.trajectory
    up, down = traj.limits, traj.braking
    rows = np.arange(traj.n_segments) if take is None else take
    k, j = rows, np.maximum(traj.max_joint[rows], 0)
    columns = (result.factors[rows].T, up.velocity[k, j], up.acceleration[k, j], down.acceleration[k, j], up.jerk[k, j])
    segments = tuple(
        FastSegment(int(s) + 1, *map(float, f), traj.joint_names[m] if m >= 0 else None, *map(float, bounds))
        for s, m, f, *bounds in zip(rows, traj.max_joint[rows], columns[0].T, *columns[1:])
    )
    return TorqueFastestSummary(traj.method, result.time_before, traj.total_time, segments)


@dataclass(frozen=True)
class _Fit:
    """One segment set's margin-free half bounds, re-planned and checked under trial factors."""

    robot: Robot
    traj: Trajectory
    up: SegmentLimits
    down: SegmentLimits
    rated: np.ndarray

    def bounds(self, factors: np.ndarray) -> tuple[SegmentLimits, SegmentLimits]:
        """The two halves' limits under `factors`: the velocity factor on both, each acceleration factor on its
        half, and the jerk of the larger acceleration bound in both (IV.C)."""
        v, up, down = self.up.velocity * factors[:, :1], factors[:, 1:2], factors[:, 2:3]
        jerk = np.maximum(self.up.jerk * up, self.down.jerk * down)
        return SegmentLimits(v, self.up.acceleration * up, jerk), SegmentLimits(v, self.down.acceleration * down, jerk)

    def plan(self, factors: np.ndarray) -> Trajectory:
        return plan_uneven(self.traj.waypoints, *self.bounds(factors), self.traj.joint_names, self.traj.method)

    def raise_factor(self, factors: np.ndarray, i: int, part: int, active: np.ndarray, precision: float) -> np.ndarray:
        """Column i of `factors` set, per active segment, to the largest value in (0, top] whose `part` passes."""
        top = np.full(len(factors), 1.0 if i == 0 else HIGHEST)

        def passes(x: np.ndarray, todo: np.ndarray) -> np.ndarray:
            trial = factors.copy()
            trial[:, i] = np.where(todo, x, factors[:, i])
            use = part_use(self.robot, self.plan(trial), self.rated, (), np.flatnonzero(todo), SEARCH_PER_PHASE)
            return use[:, part] <= 1.0 + TOLERANCE

        at_top = active & passes(top, active)
        found = bisect_largest(passes, np.zeros(len(factors)), top, active & ~at_top, precision, SMALLEST)
        if (active & ~at_top & (found == 0.0)).any():
            k = int(np.flatnonzero(active & ~at_top & (found == 0.0))[0])
            bound = "velocity limit" if i == 0 else "margin-free acceleration bound"
            raise PtpError(f"segment {k + 1}: its {PARTS[part]} part exceeds rated torque even at {SMALLEST:.0%} of its "
                           f"{bound} (gravity and friction alone); move the waypoints or check the drive sheet")
        raised = factors.copy()
        raised[:, i] = np.where(at_top, top, np.where(active, found, factors[:, i]))
        return raised


def part_use(
    robot: Robot, traj: Trajectory, rated: np.ndarray, rates: tuple[float, ...] = (RATE,), segments: np.ndarray | None = None,
    per_phase: int = PER_PHASE,
) -> np.ndarray:
    """Per segment and part (`PARTS`), the largest |torque| / rated of any joint at the verification samples
    (`per_phase` inside every phase), (n_segments, 3); with `segments`, only theirs are computed (the others 0)."""
    if not traj.n_segments:
        return np.zeros((0, len(PARTS)))
    t, seg = segment_samples(traj, rates, segments, per_phase)
    p = traj.profiles
    local = t - traj.start_times[seg]
    part = (local > p.t_acc[seg]).astype(int) + (local > p.t_acc[seg] + p.t_cruise[seg])
    return peak_use(robot, traj, rated, t, seg * len(PARTS) + part, traj.n_segments * len(PARTS)).reshape(-1, len(PARTS))
