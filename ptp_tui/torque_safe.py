"""Torque-safe planning: slow down exactly the segments whose verified torque exceeds rated torque.

A failing segment is re-planned (through `planner.plan`) with its velocity,
acceleration and jerk limits scaled down by factors found per segment and per
quantity. Three ways of slowing it by one number f are bisected (all failing
segments at once) to a relative `precision`: a pure time scaling (f, f^2, f^3: the
same path 1/f times slower, so inertial, Coriolis and centrifugal torques shrink by
f^2, viscous friction by f, and gravity stays); acceleration and jerk alone (1, f^2,
f^3); and the acceleration alone (1, f, 1), since the jerk enters the torque only
through the acceleration it builds. The fastest that passes is kept, then each of
its factors is raised back towards 1 as far as torque allows with the others held
(`_raise`), and the whole result is verified again. Every segment starts and ends at
rest, so segments are independent. A segment that still fails as f approaches 0
needs more than rated torque to hold its path against gravity and friction, and is
reported as an error.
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
from ptp_tui.summaries import SlowedSegment, TorqueSafeSummary
from ptp_tui.verify import EDGE, PER_PHASE, RATE, TOLERANCE, check_times, joint_torques

PRECISION = 1e-3  # relative width of the bracket on each segment's time scale
SMALLEST = 1e-2  # below this time scale (100 times slower) a segment is declared impossible
CONFIRMS = 20  # rounds of confirming the whole result and nudging segments that fail by rounding
CHUNK = 65536  # samples evaluated at once when checking torque
# Ways of slowing a segment by one number f: (c, powers) multiplies its (v, a, j) limits by (c f^p_v, f^p_a, f^p_j).
# A time scaling; acceleration and jerk alone (the velocity kept); and the acceleration alone (the jerk kept) at a
# few velocity factors c, since friction and Coriolis torques fall with the speed and leave more for accelerating.
Way = tuple[float, tuple[int, int, int]]
SPEEDS = (1.0, 0.85, 0.7)
WAYS: tuple[Way, ...] = ((1.0, (1, 2, 3)), (1.0, (0, 2, 3)), *((c, (0, 1, 0)) for c in SPEEDS))
RAISE_ORDER = (2, 0, 1)  # jerk, velocity, acceleration: the order `_raise` frees the factors in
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

    The ways of slowing a segment (`WAYS`) are searched and the fastest that passes is
    kept: a time scaling helps wherever the excess is; keeping the velocity (and the
    jerk) is faster when it is in the acceleration phases, but cannot help when
    cruising alone exceeds rated torque. Its factors are then raised one by one.
    """
    if not robot.has_dynamics or any(j.rated_torque is None for j in robot.joints):
        raise PtpError(f"robot {robot.name}: --torque-safe needs a dynamic model (a URDF) and rated torques")
    if traj.method not in METHODS:
        raise PtpError(f"--torque-safe re-plans point-to-point trajectories ({', '.join(METHODS)}), not {traj.method}")
    limits = limits.per_segment(traj.n_segments, len(traj.joint_names))
    rated = np.array([j.rated_torque for j in robot.joints])
    failing = rated_use(robot, traj, rated, rate) > 1.0 + TOLERANCE
    if not failing.any():
        return TorqueSafePlan(traj, np.ones((traj.n_segments, 3)), traj.total_time)
    options = np.stack([_search(robot, traj, limits, failing, way, rated, precision) for way in WAYS])
    durations = np.stack([_durations(traj, limits, f) for f in options])
    _check_possible(robot, traj, limits, failing & np.isinf(durations).all(axis=0), rated)
    fastest = options[np.argmin(durations, axis=0), np.arange(traj.n_segments)]
    factors = np.where(failing[:, None], fastest, 1.0)
    factors = _raise(robot, traj, limits, failing, factors, rated, precision)
    for _ in range(CONFIRMS):  # the rate grid moves with the start times: confirm on the whole result
        result = _replan(traj, limits, factors)
        still = rated_use(robot, result, rated, rate) > 1.0 + TOLERANCE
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


def torque_safe_summary(result: TorqueSafePlan) -> TorqueSafeSummary:
    """For --json: the time before and after, and the factors of every slowed segment."""
    slowed = tuple(
        SlowedSegment(int(k) + 1, float(v), float(a), float(j))
        for k, (v, a, j) in zip(result.slowed, result.factors[result.slowed])
    )
    return TorqueSafeSummary(result.trajectory.method, result.time_before, result.trajectory.total_time, result.time_cost, slowed)


def _search(
    robot: Robot, traj: Trajectory, limits: SegmentLimits, failing: np.ndarray, way: Way,
    rated: np.ndarray, precision: float,
) -> np.ndarray:
    """Bisection on f for every failing segment at once; the (n_segments, 3) factors of the largest passing f.

    It samples only inside and around the phases (no rate grid), which scale with f, so
    a segment 100 times slower costs no more to check. A segment for which no f down
    to SMALLEST passes gets an acceleration factor of zero.
    """
    def passes(f: np.ndarray, active: np.ndarray) -> np.ndarray:
        return _passes(robot, traj, limits, _factors(f, way, active), rated, active)

    f = bisect_largest(passes, np.zeros(traj.n_segments), np.ones(traj.n_segments), failing, precision, SMALLEST)
    return _factors(f, way, failing)


def _raise(
    robot: Robot, traj: Trajectory, limits: SegmentLimits, failing: np.ndarray, factors: np.ndarray,
    rated: np.ndarray, precision: float,
) -> np.ndarray:
    """Each factor of every slowed segment raised back towards 1 as far as torque allows, the others held.

    A time scaling slows every quantity alike; the excess torque is usually in one of
    them (inertia in the acceleration phases, or Coriolis and friction at cruise speed),
    and the jerk enters the torque only through the acceleration it builds. So the
    jerk, then the velocity, then the acceleration factor is bisected between its
    value and 1 (one round of each); every step passes, and raising a limit never
    lengthens the minimum-time profile, so the segment only gets faster.
    """
    for i in RAISE_ORDER:
        factors = _raise_one(robot, traj, limits, failing & (factors[:, i] > 0.0) & (factors[:, i] < 1.0), factors, i,
                             rated, precision)
    return factors


def _raise_one(
    robot: Robot, traj: Trajectory, limits: SegmentLimits, slowed: np.ndarray, factors: np.ndarray, i: int,
    rated: np.ndarray, precision: float,
) -> np.ndarray:
    """`factors` with column i of the `slowed` segments raised: to 1 if that passes, else bisected up to it."""
    if not slowed.any():
        return factors

    def passes(x: np.ndarray, active: np.ndarray) -> np.ndarray:
        trial = factors.copy()
        trial[:, i] = np.where(active, x, factors[:, i])
        return _passes(robot, traj, limits, trial, rated, active)

    top = np.ones(traj.n_segments)
    at_top = slowed & passes(top, slowed)
    raised = factors.copy()
    raised[:, i] = np.where(at_top, 1.0, bisect_largest(passes, factors[:, i], top, slowed & ~at_top, precision))
    return raised


def bisect_largest(
    passes: Callable[[np.ndarray, np.ndarray], np.ndarray], low: np.ndarray, high: np.ndarray, active: np.ndarray,
    precision: float, smallest: float = 0.0,
) -> np.ndarray:
    """Per active entry, the largest tried value in [low, high] that `passes`, to a relative `precision`.

    `passes(x, active)` checks every active entry at once; `low` is taken to pass, and
    entries whose bracket falls below `smallest` stop there.
    """
    while (todo := active & (high - low > precision * high) & (high > smallest)).any():
        middle = 0.5 * (low + high)
        ok = passes(np.where(todo, middle, low), todo)
        low = np.where(todo & ok, middle, low)
        high = np.where(todo & ~ok, middle, high)
    return low


def _passes(
    robot: Robot, traj: Trajectory, limits: SegmentLimits, factors: np.ndarray, rated: np.ndarray, active: np.ndarray
) -> np.ndarray:
    """Whether each active segment, re-planned under `factors`, stays within rated torque (the quick estimate)."""
    candidate = _replan(traj, limits, factors)
    return torque_use(robot, candidate, rated, (), np.flatnonzero(active)) <= 1.0 + TOLERANCE


def _factors(f: np.ndarray, way: Way, slowed: np.ndarray) -> np.ndarray:
    """Multipliers on v, a, j of the `slowed` segments for slow-down f along one of the WAYS; 1 elsewhere."""
    speed, powers = way
    return np.where(slowed[:, None], f[:, None] ** np.array(powers, float) * [speed, 1.0, 1.0], 1.0)


def torque_use(
    robot: Robot, traj: Trajectory, rated: np.ndarray, rates: tuple[float, ...] = (RATE,),
    segments: np.ndarray | None = None,
) -> np.ndarray:
    """Per segment, the largest |torque| / rated torque of any joint at the verification samples, (n_segments,).

    `rates` are the sample grids besides the per-phase samples (none: the search's quick estimate);
    with `segments`, only their samples are computed (the others report 0).
    """
    t, seg = segment_samples(traj, rates, segments)
    return peak_use(robot, traj, rated, t, seg, traj.n_segments)


def segment_samples(
    traj: Any, rates: tuple[float, ...], segments: np.ndarray | None, per_phase: int = PER_PHASE
) -> tuple[np.ndarray, np.ndarray]:
    """Verification's sample times (`check_times` at `rates`) and the segment of each; only `segments`' if given."""
    t = check_times(traj, rates, per_phase) if segments is None else near_times(traj, rates, segments, per_phase)
    seg = traj.segment_at(t)
    if segments is None:
        return t, seg
    keep = np.isin(seg, segments)
    return t[keep], seg[keep]


def peak_use(robot: Robot, traj: Any, rated: np.ndarray, t: np.ndarray, bins: np.ndarray, n_bins: int) -> np.ndarray:
    """Per bin, the largest |torque| / rated torque of any joint at the times t that `bins` (ints < n_bins) puts in it."""
    use = np.zeros(n_bins)
    for start in range(0, t.size, CHUNK):  # in chunks: a long motion's samples need not all be in memory at once
        part = slice(start, start + CHUNK)
        np.maximum.at(use, bins[part], (np.abs(joint_torques(robot, traj.evaluate(t[part]))) / rated).max(axis=1))
    return use


def near_times(
    traj: Trajectory | ContinuousTrajectory, rates: tuple[float, ...], segments: np.ndarray, per_phase: int = PER_PHASE
) -> np.ndarray:
    """`check_times(traj, rates)` in and next to `segments`: each rate's grid only over their spans, not the
    whole motion's (a few segments of a long motion are checked in their own time)."""
    start = traj.start_times[segments]
    end = start + traj.durations[segments]
    spans = [np.arange(np.floor(s * r), np.ceil(e * r) + 1.0) / r for r in set(rates) if r > 0 for s, e in zip(start, end)]
    return check_times(traj, (), per_phase, times=np.concatenate([traj.phase_times(), *spans]) if spans else None)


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
    crawl = _replan(traj, limits, _factors(np.full(traj.n_segments, SMALLEST), WAYS[0], hopeless))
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
                           lambda state: np.full(len(state.q), np.inf))


QUICK = 65  # instants per segment at which a plan's torque is looked at first (`rated_use`)


def within_rated(robot: Robot, traj: ContinuousTrajectory, rated: np.ndarray) -> bool:
    """Whether `traj` stays within rated torque at verification's samples (`rated_use`)."""
    return bool(np.all(rated_use(robot, traj, rated) <= 1.0 + TOLERANCE))


def rated_use(robot: Robot, traj: Trajectory | ContinuousTrajectory, rated: np.ndarray, rate: float = RATE) -> np.ndarray:
    """Per segment, the largest |torque| / rated at the quick samples and, near rated torque, verification's own.

    Quickly first (`quick_torque_use`); verification's samples (`torque_use` at RATE and `rate`) are then
    looked at only in the segments that come within 1 - `CLEAR` of rated torque there, and the larger of
    both counts: between the quick samples torque rose at most 0.11 % of rated on a 500-waypoint UR5e
    plan (`tests/unit/test_continuous_speed.py`, `tests/unit/test_rated_use.py`).
    """
    use = quick_torque_use(robot, traj, rated)
    close = np.flatnonzero(use > CLEAR)
    if close.size:
        use[close] = np.maximum(use[close], torque_use(robot, traj, rated, (RATE, rate), close)[close])
    return use


def quick_torque_use(robot: Robot, traj: Trajectory | ContinuousTrajectory, rated: np.ndarray) -> np.ndarray:
    """Per segment, the largest |torque| / rated at `QUICK` instants across it and both sides of every phase
    boundary and of every velocity zero (Coulomb friction changes sign at both), (n_segments,).

    A point-to-point joint moves one way from rest to rest: its velocity is zero only at waypoints.
    """
    edges = traj.phase_times()
    if isinstance(traj, ContinuousTrajectory):
        edges = np.concatenate([edges, traj.velocity_zero_times()])
    grid = traj.start_times[:, None] + traj.durations[:, None] * np.linspace(0.0, 1.0, QUICK)
    t = np.unique(np.clip(np.concatenate([grid.ravel(), edges - EDGE, edges + EDGE]), 0.0, traj.total_time))
    use = np.zeros(traj.n_segments)
    for part in np.array_split(t, -(-t.size // CHUNK)):  # in chunks, as in torque_use
        np.maximum.at(use, traj.segment_at(part), (np.abs(joint_torques(robot, traj.evaluate(part))) / rated).max(axis=1))
    return use


def torque_usage(robot: Robot, share: float) -> Callable[[State], np.ndarray]:
    """Per sample, the largest share of `share` x rated torque any joint's inverse-dynamics torque (with friction) uses."""
    allowed = share * np.array([j.rated_torque for j in robot.joints])

    def usage(state: State) -> np.ndarray:
        return (np.abs(joint_torques(robot, state)) / allowed).max(axis=1)

    return usage
