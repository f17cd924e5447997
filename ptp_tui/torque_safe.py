"""Torque-safe planning: slow down exactly the segments whose verified torque exceeds rated torque.

A failing segment is re-planned (through `planner.plan`) with its velocity,
acceleration and jerk limits scaled by f, f^2 and f^3. That is a pure time scaling
of the same motion: the path in joint space is unchanged and runs 1/f times slower,
so inertial, Coriolis and centrifugal torques shrink by f^2, viscous friction by f,
and gravity stays. Scaling only acceleration and jerk (f^2, f^3, velocity kept) is
tried as well, and the faster of the two that passes is kept. Every segment starts
and ends at rest, so segments are independent and each failing one gets its own f,
found by bisection (all failing segments at once) to a relative `precision`, then
confirmed by verifying the whole result. A segment that still fails as f
approaches 0 needs more than rated torque to hold its path against gravity and
friction, and is reported as an error.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ptp_tui.continuous import CLEAR, ContinuousTrajectory, Zone, plan_continuous
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits
from ptp_tui.planner import METHODS, SegmentLimits, State, Trajectory, plan
from ptp_tui.robot import Robot
from ptp_tui.verify import EDGE, RATE, TOLERANCE, check_times, joint_torques

PRECISION = 1e-3  # relative width of the bracket on each segment's time scale
SMALLEST = 1e-2  # below this time scale (100 times slower) a segment is declared impossible
CONFIRMS = 20  # rounds of confirming the whole result and nudging segments that fail by rounding
CHUNK = 65536  # samples evaluated at once when checking torque
TORQUE_SHARES = (1.0 - 1e-3, 0.99)  # of rated torque: what candidate segments may use, leaving room between samples


@dataclass(frozen=True)
class TorqueSafePlan:
    """A trajectory within rated torque and what it cost: per segment, the factors on its v, a and j limits."""

    trajectory: Trajectory
    factors: np.ndarray  # (n_segments, 3) multipliers on the velocity, acceleration and jerk limits; 1 = untouched
    time_before: float  # s, total time of the plan before any segment was slowed

    @property
    def slowed(self) -> np.ndarray:
        """Indices of the segments that were slowed down."""
        return np.flatnonzero((self.factors < 1.0).any(axis=1))

    @property
    def time_cost(self) -> float:
        """Seconds added to the total time."""
        return self.trajectory.total_time - self.time_before


def torque_safe(
    robot: Robot, traj: Trajectory, limits: SegmentLimits, rate: float = RATE, precision: float = PRECISION
) -> TorqueSafePlan:
    """Re-plan `traj` (planned under `limits`) so that no joint exceeds its rated torque anywhere.

    Two ways of slowing a segment are searched, and the faster that passes is kept:
    a time scaling (v, a, j times f, f^2, f^3) and the same on acceleration and jerk
    only (v kept), which is faster when the excess torque is in the acceleration
    phases but cannot help when cruising alone exceeds rated torque.
    """
    if not robot.has_dynamics or any(j.rated_torque is None for j in robot.joints):
        raise PtpError(f"robot {robot.name}: --torque-safe needs a dynamic model (a URDF) and rated torques")
    if traj.method not in METHODS:
        raise PtpError(f"--torque-safe re-plans point-to-point trajectories ({', '.join(METHODS)}), not {traj.method}")
    limits = limits.per_segment(traj.n_segments, len(traj.joint_names))
    rated = np.array([j.rated_torque for j in robot.joints])
    failing = torque_use(robot, traj, rated, (RATE, rate)) > 1.0 + TOLERANCE
    if not failing.any():
        return TorqueSafePlan(traj, np.ones((traj.n_segments, 3)), traj.total_time)
    options = [_search(robot, traj, limits, failing, keep, rated, precision) for keep in (False, True)]
    durations = np.stack([_durations(traj, limits, f) for f in options])
    _check_possible(robot, traj, limits, failing & np.isinf(durations).all(axis=0), rated)
    factors = np.where(failing[:, None], np.where((durations[1] < durations[0])[:, None], options[1], options[0]), 1.0)
    for _ in range(CONFIRMS):  # the rate grid moves with the start times: confirm on the whole result
        result = _replan(traj, limits, factors)
        still = torque_use(robot, result, rated, (RATE, rate)) > 1.0 + TOLERANCE
        if not still.any():
            return TorqueSafePlan(result, factors, traj.total_time)
        factors = np.where(still[:, None], factors * (1.0 - precision) ** np.array([1.0, 2.0, 3.0]), factors)
    raise PtpError(f"segments {', '.join(str(k + 1) for k in np.flatnonzero(still))}: could not be brought within rated torque")


def torque_safe_plan(
    robot: Robot, traj: Trajectory, config: str | None = None, accel: str = "paper", rate: float = RATE
) -> TorqueSafePlan:
    """`torque_safe` under the robot's own limits at the trajectory's waypoints (what `ptp plan --torque-safe` does)."""
    return torque_safe(robot, traj, segment_limits(robot, traj.waypoints, config, accel), rate)


def torque_safe_plans(robot: Robot, trajs: list[Any], config: str | None, accel: str, rate: float = RATE) -> list[TorqueSafePlan]:
    """Every trajectory within rated torque; continuous ones are planned within it already (`plan_on_robot`)."""

    def safe(t: Any) -> TorqueSafePlan:
        if t.method not in METHODS:
            return TorqueSafePlan(t, np.ones((t.n_segments, 3)), t.total_time)
        return torque_safe_plan(robot, t, config, accel, rate)

    return [safe(t) for t in trajs]


def torque_safe_summary(result: TorqueSafePlan) -> dict[str, Any]:
    """Plain data for --json: the time before and after, and the factors of every slowed segment."""
    return {
        "method": result.trajectory.method, "time_before": result.time_before,
        "time_after": result.trajectory.total_time, "time_cost": result.time_cost,
        "slowed": [
            {"segment": int(k) + 1, "velocity_factor": float(v), "acceleration_factor": float(a), "jerk_factor": float(j)}
            for k, (v, a, j) in zip(result.slowed, result.factors[result.slowed])
        ],
    }


def _search(
    robot: Robot, traj: Trajectory, limits: SegmentLimits, failing: np.ndarray, keep_velocity: bool,
    rated: np.ndarray, precision: float,
) -> np.ndarray:
    """Bisection on f for every failing segment at once; the (n_segments, 3) factors of the largest passing f.

    It samples only inside and around the phases (no rate grid), which scale with f, so
    a segment 100 times slower costs no more to check. A segment for which no f down
    to SMALLEST passes gets factors of zero.
    """
    low, high = np.zeros(traj.n_segments), np.ones(traj.n_segments)
    while (active := failing & (high - low > precision * high) & (high > SMALLEST)).any():
        middle = 0.5 * (low + high)
        candidate = _replan(traj, limits, _factors(np.where(active, middle, 1.0), keep_velocity))
        passes = torque_use(robot, candidate, rated, (), np.flatnonzero(active)) <= 1.0 + TOLERANCE
        low = np.where(active & passes, middle, low)
        high = np.where(active & ~passes, middle, high)
    return _factors(np.where(failing, low, 1.0), keep_velocity)


def _factors(f: np.ndarray, keep_velocity: bool) -> np.ndarray:
    """Multipliers on v, a, j for time scale f: (f, f^2, f^3), or (1, f^2, f^3) keeping the velocity limit."""
    velocity = np.where(f > 0.0, 1.0, 0.0) if keep_velocity else f
    return np.stack([velocity, f**2, f**3], axis=1)


def torque_use(
    robot: Robot, traj: Trajectory, rated: np.ndarray, rates: tuple[float, ...] = (RATE,),
    segments: np.ndarray | None = None,
) -> np.ndarray:
    """Per segment, the largest |torque| / rated torque of any joint at the verification samples, (n_segments,).

    `rates` are the sample grids besides the per-phase samples (none: the search's quick estimate);
    with `segments`, only their samples are computed (the others report 0).
    """
    t = check_times(traj, rates)
    seg = traj.segment_at(t)
    if segments is not None:
        keep = np.isin(seg, segments)
        t, seg = t[keep], seg[keep]
    use = np.zeros(traj.n_segments)
    for start in range(0, t.size, CHUNK):  # in chunks: a long motion's samples need not all be in memory at once
        part = slice(start, start + CHUNK)
        np.maximum.at(use, seg[part], (np.abs(joint_torques(robot, traj.evaluate(t[part]))) / rated).max(axis=1))
    return use


def _durations(traj: Trajectory, limits: SegmentLimits, factors: np.ndarray) -> np.ndarray:
    """Segment durations under `factors`; inf where a segment's factors are zero (no passing slow-down found)."""
    found = factors[:, 1] > 0.0
    return np.where(found, _replan(traj, limits, np.where(found[:, None], factors, 1.0)).durations, np.inf)


def _replan(traj: Trajectory, limits: SegmentLimits, factors: np.ndarray) -> Trajectory:
    """`traj` re-planned with segment k's v, a and j limits multiplied by factors[k] (n_segments, 3)."""
    scaled = SegmentLimits(*(x * factors[:, i : i + 1] for i, x in enumerate(limits.quantities())))
    return plan(traj.waypoints, scaled, traj.joint_names, traj.method)


def _check_possible(
    robot: Robot, traj: Trajectory, limits: SegmentLimits, hopeless: np.ndarray, rated: np.ndarray
) -> None:
    """Raise for the first segment that exceeds rated torque even when slowed to a crawl."""
    if not hopeless.any():
        return
    k = int(np.flatnonzero(hopeless)[0])
    crawl = _replan(traj, limits, np.where(hopeless[:, None], _factors(np.full(traj.n_segments, SMALLEST), False), 1.0))
    t = check_times(crawl, ())
    t = t[crawl.segment_at(t) == k]
    use = np.abs(joint_torques(robot, crawl.evaluate(t))) / rated
    i, j = np.unravel_index(np.argmax(use), use.shape)
    raise PtpError(
        f"segment {k + 1}: joint {robot.joint_names[j]} needs {use[i, j] * rated[j]:.4g} N m even "
        f"{1 / SMALLEST:.0f} times slower, beyond its rated {rated[j]:.4g} N m (gravity and friction alone); "
        "move the waypoints or check the drive sheet"
    )


def plan_on_robot(robot: Robot, positions: np.ndarray, limits: SegmentLimits, blend: str, zone: Zone | None) -> ContinuousTrajectory:
    """A continuous trajectory on `robot`: inside its position limits and, if it has a model, its rated torque.

    With a dynamic model the search starts from the torque-safe point-to-point
    trajectory, plans each segment under the limits that one slowed it to, and accepts
    only segments within a share (`TORQUE_SHARES`) of rated torque. The result is then
    confirmed with verification's own samples and torque model (`within_rated`):
    if any sample exceeds rated torque the search runs again at the next, smaller share, and
    if none passes, the torque-safe point-to-point motion (which passed that check) is kept.
    """
    base = plan(positions, limits, robot.joint_names, "proposed")
    if not (robot.has_dynamics and all(j.rated_torque is not None for j in robot.joints)):
        return plan_continuous(positions, limits, robot.joint_names, robot.position_limits, blend, zone, base)
    safe = torque_safe(robot, base, limits)
    limits = SegmentLimits(*(x * safe.factors[:, i : i + 1] for i, x in enumerate(limits.quantities())))
    rated = np.array([j.rated_torque for j in robot.joints])
    for share in TORQUE_SHARES:
        traj = plan_continuous(positions, limits, robot.joint_names, robot.position_limits, blend, zone, safe.trajectory,
                               torque_usage(robot, share))
        if within_rated(robot, traj, rated):
            return traj
    return plan_continuous(positions, limits, robot.joint_names, robot.position_limits, blend, zone, safe.trajectory,
                           lambda state: np.inf)


QUICK = 65  # instants per segment at which a continuous plan's torque is confirmed first (`within_rated`)


def within_rated(robot: Robot, traj: ContinuousTrajectory, rated: np.ndarray) -> bool:
    """Whether `traj` stays within rated torque at verification's samples (`torque_use`).

    Quickly first (`quick_torque_use`); verification's samples are then looked at only in the
    segments that come within 1 - `CLEAR` of rated torque there: between the quick samples torque
    rose at most 0.11 % of rated on a 500-waypoint UR5e plan (`tests/test_continuous_speed.py`).
    """
    quick = quick_torque_use(robot, traj, rated)
    close = np.flatnonzero(quick > CLEAR)
    return bool(np.all(quick <= 1.0 + TOLERANCE)) and (
        not close.size or bool(np.all(torque_use(robot, traj, rated, (RATE,), close) <= 1.0 + TOLERANCE))
    )


def quick_torque_use(robot: Robot, traj: ContinuousTrajectory, rated: np.ndarray) -> np.ndarray:
    """Per segment, the largest |torque| / rated at `QUICK` instants across it and both sides of every phase
    boundary and of every velocity zero (Coulomb friction changes sign at both), (n_segments,)."""
    edges = np.concatenate([traj.phase_times(), traj.velocity_zero_times()])
    grid = traj.start_times[:, None] + traj.durations[:, None] * np.linspace(0.0, 1.0, QUICK)
    t = np.unique(np.clip(np.concatenate([grid.ravel(), edges - EDGE, edges + EDGE]), 0.0, traj.total_time))
    use = np.zeros(traj.n_segments)
    for part in np.array_split(t, -(-t.size // CHUNK)):  # in chunks, as in torque_use
        np.maximum.at(use, traj.segment_at(part), (np.abs(joint_torques(robot, traj.evaluate(part))) / rated).max(axis=1))
    return use


def torque_usage(robot: Robot, share: float) -> Callable[[State], float]:
    """The largest share of `share` x rated torque any joint's inverse-dynamics torque (with friction) uses."""
    allowed = share * np.array([j.rated_torque for j in robot.joints])

    def usage(state: State) -> float:
        return float(np.max(np.abs(joint_torques(robot, state)) / allowed, initial=0.0))

    return usage
