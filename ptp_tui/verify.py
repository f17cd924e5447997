"""Verification: every limit and every joint torque checked along the whole motion.

The paper checks its limits only at the start of each segment and leaves a fixed
torque margin for the dynamics it does not compute. Here the motion is sampled
densely (a fixed number of points inside every phase, a global rate, and both sides
of every phase boundary) and checked against position, velocity, acceleration and
jerk limits, continuity across phase boundaries and segment joins, waypoint reach,
and, for robots with a dynamic model, the full inverse-dynamics torque (pinocchio
RNEA with velocity and acceleration, plus the drive sheet's friction) against rated
and peak torque. Only the common trajectory protocol is used (evaluate, phase_times,
waypoint_times, segment_at, sample_times, waypoints, joint_names, method), so every
kind of trajectory is verified by the same code.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, is_dataclass, replace
from typing import Any

import numpy as np

from ptp_tui.dynamics import joint_torques
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits, velocity_limits
from ptp_tui.motion import Motion
from ptp_tui.planner import SegmentLimits, State
from ptp_tui.robot import Robot
from ptp_tui.verify_chunks import Chunk, chunks

TOLERANCE = 1e-9  # relative slack on every limit
WAYPOINT_TOLERANCE = 1e-9  # rad: how close the motion must come to each waypoint
CONTINUITY_TOLERANCE = 1e-9  # largest jump of q, qd or qdd at a boundary, relative to 1 + |value|
PER_PHASE = 32  # samples inside every phase, however short
EDGE = 1e-9  # s: distance of the samples taken on both sides of a phase boundary
RATE = 1000.0  # Hz: global sample grid, on top of the per-phase samples
CHUNK = 65_536  # samples scored at once when searching for peaks (about 20 MB with torques)
MAX_CHECK_ROWS = 30_000_000  # sample times x joints one check may hold (about 3.5 GB): more is refused, not a crash

LIMITS = ("position", "velocity", "acceleration", "jerk")
BRAKING = ("braking_acceleration", "braking_jerk")  # uneven profiles: each segment's braking half, on its own bounds
CONTINUITY = ("continuity_position", "continuity_velocity", "continuity_acceleration")
TORQUES = ("torque", "peak_torque")
QUANTITIES = (*LIMITS, *TORQUES, *CONTINUITY, "waypoint")  # plans on uneven profiles add BRAKING after LIMITS
UNITS = {
    "position": "rad", "velocity": "rad/s", "acceleration": "rad/s^2", "jerk": "rad/s^3",
    "braking_acceleration": "rad/s^2", "braking_jerk": "rad/s^3", "torque": "N m", "peak_torque": "N m", "continuity_position": "rad",
    "continuity_velocity": "rad/s", "continuity_acceleration": "rad/s^2", "waypoint": "rad",
}


@dataclass(frozen=True)
class Finding:
    """One check of one joint in one segment: the worst value, its limit, how much of it is used, where, pass."""

    joint: str
    quantity: str
    segment: int
    time: float
    value: float
    limit: float
    utilisation: float
    passed: bool


@dataclass(frozen=True)
class VerifyReport:
    """Worst case per quantity, segment and joint; every array has shape (n_quantities, n_segments, n_joints).

    `value` is the quantity at its worst sample (signed; for continuity the jump, for
    waypoints the distance), `limit` what it is checked against there, `utilisation`
    how much of the limit it uses (above 1 + tolerance fails; NaN fails), `time` where
    it is. A trajectory with no segments is reported as one segment at rest.
    """

    joint_names: tuple[str, ...]
    method: str
    quantities: tuple[str, ...]
    value: np.ndarray
    limit: np.ndarray
    utilisation: np.ndarray
    time: np.ndarray
    tolerance: float
    n_samples: int

    @property
    def n_segments(self) -> int:
        return int(self.value.shape[1])

    @property
    def passed(self) -> np.ndarray:
        """Pass or fail per quantity, segment and joint."""
        return self.utilisation <= 1.0 + self.tolerance

    @property
    def ok(self) -> bool:
        return bool(self.passed.all())

    def row(self, quantity: str) -> int:
        return self.quantities.index(quantity)

    def violations(self) -> list[Finding]:
        """Every failed (quantity, segment, joint), worst first."""
        return sorted((self.finding(*i) for i in zip(*np.nonzero(~self.passed))), key=_badness)

    def peaks(self) -> list[Finding]:
        """Per quantity and joint, the finding of the segment where utilisation peaks (quantity-major order)."""
        worst = self._score().argmax(axis=1)
        return [self.finding(q, worst[q, j], j) for q in range(len(self.quantities)) for j in range(len(self.joint_names))]

    def worst(self, quantity: str) -> Finding:
        """The finding of highest utilisation over all joints and segments for one quantity."""
        q = self.row(quantity)
        k, j = np.unravel_index(self._score()[q].argmax(), self.value.shape[1:])
        return self.finding(q, k, j)

    def finding(self, q: int, k: int, j: int) -> Finding:
        return Finding(
            joint=self.joint_names[j], quantity=self.quantities[q], segment=int(k), time=float(self.time[q, k, j]),
            value=float(self.value[q, k, j]), limit=float(self.limit[q, k, j]),
            utilisation=float(self.utilisation[q, k, j]), passed=bool(self.passed[q, k, j]),
        )

    def _score(self) -> np.ndarray:
        return np.nan_to_num(self.utilisation, nan=np.inf)


def _badness(f: Finding) -> float:
    return -np.inf if np.isnan(f.utilisation) else -f.utilisation


def verify(
    traj: Motion,
    robot: Robot,
    limits: SegmentLimits,
    rate: float = RATE,
    tolerance: float = TOLERANCE,
    waypoint_tolerance: float = WAYPOINT_TOLERANCE,
    times: np.ndarray | None = None,
    braking: SegmentLimits | None = None,
) -> VerifyReport:
    """Check `traj` on `robot` against the joints' own per-segment `limits` (not reduced ones); with `braking`,
    each segment's braking half against those acceleration and jerk limits (`BRAKING`), the rest against `limits`.

    Samples are `check_times` at RATE and `rate` plus any given `times`, evaluated chunk by chunk of whole
    segments (verify_chunks) so that memory stays bounded. Torque is checked only where the robot has a
    dynamic model and rated torques.
    """
    n_seg = max(traj.n_segments, 1)
    limits = limits.per_segment(traj.n_segments, len(traj.joint_names))
    vel, acc, jerk = (_padded(x, n_seg, len(traj.joint_names)) for x in limits.quantities())
    rated, peak = _torque_limit(robot, "rated_torque"), _torque_limit(robot, "peak_torque")
    n_j = len(traj.joint_names)
    down = None if braking is None else tuple(
        _padded(x, n_seg, n_j) for x in braking.per_segment(traj.n_segments, n_j).quantities()[1:]
    )
    checked = [*LIMITS, *(BRAKING if down is not None else ()), *TORQUES[: 0 if rated is None else 1 + (peak is not None)]]
    parts, runs, n_samples = [], [], 0
    for chunk in chunks(traj, (RATE, rate), PER_PHASE, EDGE, times):
        part = slice(chunk.first, chunk.end)
        halves = None if down is None else tuple(x[part] for x in down)
        parts.append(_chunk_peaks(traj, robot, chunk, (vel[part], acc[part], jerk[part]), halves, rated, peak))
        runs.append((chunk.first, chunk.end))
        n_samples += chunk.times.size
    worst = {name: tuple(np.concatenate([p[name][i] for p in parts]) for i in range(4)) for name in checked}
    worst.update(_continuity(traj, CONTINUITY_TOLERANCE, runs))
    checked += [*CONTINUITY, "waypoint"]
    worst["waypoint"] = _waypoints(traj, waypoint_tolerance, n_seg)
    stacked = [np.stack([worst[name][i] for name in checked]) for i in range(4)]
    return VerifyReport(tuple(traj.joint_names), traj.method, tuple(checked), *stacked, tolerance, n_samples)


def _chunk_peaks(
    traj: Motion, robot: Robot, chunk: Chunk, limits: tuple[np.ndarray, ...], braking: tuple[np.ndarray, ...] | None,
    rated: np.ndarray | None, peak: np.ndarray | None,
) -> dict[str, tuple[np.ndarray, ...]]:
    """The worst samples of one chunk's segments (`limits` velocity, acceleration and jerk are theirs, `braking`
    their braking halves' acceleration and jerk, if the plan has them)."""
    t, n = chunk.times, chunk.end - chunk.first
    state = traj.evaluate(t)
    seg = traj.segment_at(t)
    samples = {name: (x, limit) for name, x, limit in zip(LIMITS[1:], (state.qd, state.qdd, state.qddd), limits)}
    if braking is not None:
        samples.update(_halves(traj, t, seg, state, limits[1:], braking))
    seg = seg - chunk.first
    if rated is not None:
        tau = joint_torques(robot, state)
        samples["torque"] = (tau, np.broadcast_to(rated, (n, rated.size)))
        if peak is not None:
            samples["peak_torque"] = (tau, np.broadcast_to(peak, (n, peak.size)))
    return _sample_peaks(state.q, robot.position_limits, samples, t, seg, n)


def _halves(
    traj: Motion, t: np.ndarray, seg: np.ndarray, state: State, speeding: tuple[np.ndarray, ...],
    braking: tuple[np.ndarray, ...],
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The acceleration and jerk samples before each segment's braking half (against `speeding`) and in it (against
    `braking`), each 0 in the other's; a sample is in the braking half where `profile.evaluate` puts it (`seg`:
    the segment of each sample in the whole plan)."""
    p = traj.profiles
    late = (t - traj.start_times[seg] > p.t_acc[seg] + p.t_cruise[seg])[:, None] if traj.n_segments else False
    values = (state.qdd, state.qddd)
    return {
        **{name: (np.where(late, 0.0, x), up) for name, x, up in zip(LIMITS[2:], values, speeding)},
        **{name: (np.where(late, x, 0.0), lim) for name, x, lim in zip(BRAKING, values, braking)},
    }


def verify_plan(
    robot: Robot, traj: Motion, config: str | None = None, accel: str = "paper", rate: float = RATE,
    times: np.ndarray | None = None,
) -> VerifyReport:
    """Verify `traj` against `robot`'s own limits at the trajectory's waypoints (what `ptp plan` checks); a plan on
    uneven profiles (`torque_fastest`) against the bounds of each half it was planned under, its velocity against
    the drive's limit: its bounds follow the verified torque, which is checked as for every plan."""
    braking = getattr(traj, "braking", None)
    if braking is None:
        return verify(traj, robot, segment_limits(robot, traj.waypoints, config, accel), rate, times=times)
    drive = np.broadcast_to(velocity_limits(robot), traj.limits.velocity.shape)
    speeding = SegmentLimits(drive, traj.limits.acceleration, traj.limits.jerk)
    return verify(traj, robot, speeding, rate, times=times, braking=SegmentLimits(drive, braking.acceleration, braking.jerk))


def verify_plans(
    robot: Robot, trajs: list[Motion], config: str | None = None, accel: str = "paper", rate: float = RATE
) -> list[VerifyReport]:
    """`verify_plan` of every trajectory; one whose motion equals an earlier one's (two methods that plan the
    same, as every segment does under coupled limits) takes that report, under its own method's name."""
    reports: list[VerifyReport] = []
    for traj in trajs:
        same = next((r for t, r in zip(trajs, reports) if same_motion(t, traj)), None)
        reports.append(replace(same, method=traj.method) if same else verify_plan(robot, traj, config, accel, rate))
    return reports


def same_motion(a: Any, b: Any) -> bool:
    """Two trajectories equal in every field but the method's name, so every check sees the same motion."""
    return type(a) is type(b) and is_dataclass(a) and all(
        _equal(getattr(a, f.name), getattr(b, f.name)) for f in fields(a) if f.name != "method"
    )


def _equal(x: Any, y: Any) -> bool:
    """Exact equality of plain values, arrays and dataclasses of them."""
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        return np.shape(x) == np.shape(y) and bool(np.array_equal(x, y, equal_nan=True))
    if is_dataclass(x) and not isinstance(x, type):
        return type(x) is type(y) and all(_equal(getattr(x, f.name), getattr(y, f.name)) for f in fields(x))
    return bool(x == y)


def report_summary(report: VerifyReport) -> dict[str, Any]:
    """The report as plain JSON-ready data: verdict, per joint and quantity peaks, and every violation."""

    def plain(f: Finding) -> dict[str, Any]:
        plain = {k: (v if not isinstance(v, float) or math.isfinite(v) else None) for k, v in asdict(f).items()}
        return {**plain, "segment": f.segment + 1}  # counted from 1, as in every output

    return {
        "method": report.method, "passed": report.ok, "n_samples": report.n_samples, "tolerance": report.tolerance,
        "peaks": [plain(f) for f in report.peaks()], "violations": [plain(f) for f in report.violations()],
    }


def check_times(
    traj: Motion, rates: tuple[float, ...] = (RATE,), per_phase: int = PER_PHASE, times: np.ndarray | None = None
) -> np.ndarray:
    """Sample times: the grid of each positive rate in `rates` (Hz), `per_phase` points inside every phase,
    both sides of every phase boundary, and any given `times` within the motion."""
    bounds = traj.phase_times()
    rows = (len(bounds) * per_phase + sum(traj.total_time * r for r in set(rates) if r > 0)) * len(traj.joint_names)
    if rows > MAX_CHECK_ROWS:
        raise PtpError(
            f"{traj.method}: checking {traj.total_time:.6g} s of motion takes {rows:.3g} sample rows, more than "
            f"{MAX_CHECK_ROWS:.0e}; plan it in shorter waypoint files, or skip verification (--no-verify)"
        )
    fractions = np.arange(1, per_phase) / per_phase
    inside = (bounds[:-1, None] + np.diff(bounds)[:, None] * fractions).ravel()
    edges = np.concatenate([bounds - EDGE, bounds + EDGE])
    edges = edges[(edges > 0.0) & (edges < traj.total_time)]
    grids = [traj.sample_times(r) for r in set(rates) if r > 0]
    given = np.empty(0) if times is None else np.clip(np.asarray(times, float), 0.0, traj.total_time)
    return np.unique(np.concatenate([*grids, inside, edges, given]))


def _torque_limit(robot: Robot, key: str) -> np.ndarray | None:
    """Rated (or peak) torque per joint where the robot has a model; inf for joints without a peak."""
    values = [getattr(j, key) for j in robot.joints]
    if not robot.has_dynamics or all(v is None for v in values):
        return None
    return np.array([np.inf if v is None else v for v in values])


def _padded(limit: np.ndarray, n_seg: int, n_j: int) -> np.ndarray:
    """Per-segment limits; a trajectory without segments rests, so nothing binds it."""
    return limit if limit.shape[0] == n_seg else np.full((n_seg, n_j), np.inf)


def _ratio(x: np.ndarray, limit: np.ndarray) -> tuple[np.ndarray, ...]:
    """Value, limit and utilisation |x| / limit of a symmetric limit."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        use = np.where(x == 0.0, 0.0, np.abs(x) / limit)
    return x, limit, use


def _use_by_joint(x: np.ndarray, limit: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The utilisation _ratio gives, each sample against its segment's `limit` row (`counts` samples a segment), laid
    out joint by joint (n_joints, n_samples), each joint's samples contiguous for a fast argmax: three passes over
    the samples, and a limit the same on every segment (rated torque) is not repeated for each."""
    use = np.abs(x.T, order="C")
    per_sample = limit[:1].T if (limit == limit[:1]).all() else np.repeat(limit.T, counts, axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        np.divide(use, per_sample, out=use)
    if not (limit > 0.0).all():  # 0 / 0 or 0 / NaN: a joint at rest uses none of any limit, as in _ratio
        use[x.T == 0.0] = 0.0
    return use


def _position_use(q: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Utilisation of the position range: 1 at a bound, above 1 beyond it (0 without bounds)."""
    finite = np.isfinite(low) & np.isfinite(high)
    with np.errstate(invalid="ignore"):
        centre = np.where(finite, 0.5 * low + 0.5 * high, 0.0)  # halves first: limits of +-1e308 do not overflow
        half = np.where(finite, 0.5 * high - 0.5 * low, 1.0)
    if finite.all():
        return np.abs(q - centre) / half
    outside = np.maximum(q - high, low - q)
    return np.where(finite, np.abs(q - centre) / half, np.where(outside > 0.0, 1.0 + outside, 0.0))


def _position_bound(q: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The bound nearest to each position: the upper one from the centre of the range up."""
    finite = np.isfinite(low) & np.isfinite(high)
    with np.errstate(invalid="ignore"):
        centre = np.where(finite, 0.5 * low + 0.5 * high, 0.0)  # halves first: limits of +-1e308 do not overflow
    return np.where(q >= centre, high, low)


def _sample_peaks(
    q: np.ndarray,
    bounds: tuple[np.ndarray, np.ndarray],
    samples: dict[str, tuple[np.ndarray, np.ndarray]],
    t: np.ndarray,
    seg: np.ndarray,
    n_seg: int,
) -> dict[str, tuple[np.ndarray, ...]]:
    """Per check, segment and joint: value, limit, utilisation and time at the first sample of highest utilisation.

    `samples` maps a check to its values (n_t, n_joints) and its limit per segment, (n_seg, n_joints).
    Samples are in time order, so a segment's samples are one block: consecutive segments of up to
    CHUNK samples together are scored at once (every check, each sample against its segment's limit)
    and each segment searched by one argmax, the first maximum, NaN first. A segment without samples
    reports zeros against an infinite limit.
    """
    n_j = q.shape[1]
    starts = np.searchsorted(seg, np.arange(n_seg + 1), side="left")
    best = np.full((1 + len(samples), n_seg, n_j), -1)
    for first, end in _chunks(starts, CHUNK):
        a, b = int(starts[first]), int(starts[end])
        counts = np.diff(starts[first : end + 1])
        scores = [np.ascontiguousarray(_position_use(q[a:b], *bounds).T)]
        scores += [_use_by_joint(x[a:b], limit[first:end], counts) for x, limit in samples.values()]
        for check, by_joint in enumerate(scores):
            for k in range(first, end):
                if starts[k + 1] > starts[k]:
                    best[check, k] = starts[k] + by_joint[:, starts[k] - a : starts[k + 1] - a].argmax(axis=1)
    best = np.concatenate(best, axis=1)
    found = best[:, :n_j] >= 0  # a segment has samples for every column or for none
    rows, cols = np.maximum(best, 0), np.arange(n_j)

    def picked(value: np.ndarray, limit: np.ndarray, use: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, ...]:
        return np.where(found, value, 0.0), np.where(found, limit, np.inf), np.where(found, use, 0.0), np.where(found, t[at], 0.0)

    at = rows[:, :n_j]
    q_at = q[at, cols]
    out = {"position": picked(q_at, _position_bound(q_at, *bounds), _position_use(q_at, *bounds), at)}
    for i, (name, (x, limit)) in enumerate(samples.items(), start=1):
        at = rows[:, n_j * i : n_j * (i + 1)]
        value = x[at, cols]
        out[name] = picked(value, limit, _ratio(value, limit)[2], at)
    return out


def _chunks(starts: np.ndarray, size: int) -> list[tuple[int, int]]:
    """Runs of consecutive segments [first, end) of at most `size` samples together (or one larger segment)."""
    runs, first = [], 0
    bounds = starts.tolist()
    for k in range(1, len(bounds)):
        if bounds[k] - bounds[first] > size and k - 1 > first:
            runs.append((first, k - 1))
            first = k - 1
    return [*runs, (first, len(bounds) - 1)] if len(bounds) > 1 else runs


def _worst(
    value: np.ndarray, limit: np.ndarray, use: np.ndarray, t: np.ndarray, seg: np.ndarray, n_seg: int
) -> tuple[np.ndarray, ...]:
    """Per segment and joint: value, limit, utilisation and time at the sample of highest utilisation.

    A segment without samples (nothing moves in it) reports zeros against an infinite limit.
    """
    if not value.shape[0]:
        zero = np.zeros((n_seg, value.shape[1]))
        return zero, np.full_like(zero, np.inf), zero, zero
    best = _group_argmax(np.nan_to_num(use, nan=np.inf), seg, n_seg)
    found = best >= 0
    index, cols = np.maximum(best, 0), np.arange(value.shape[1])
    return (
        np.where(found, value[index, cols], 0.0),
        np.where(found, np.broadcast_to(limit, value.shape)[index, cols], np.inf),
        np.where(found, use[index, cols], 0.0),
        np.where(found, t[index], 0.0),
    )


def _group_argmax(score: np.ndarray, seg: np.ndarray, n_seg: int) -> np.ndarray:
    """Row of the highest score per segment and joint, the earliest on ties; -1 where a segment has no rows.

    `seg` is non-decreasing (rows in time order), so each segment's rows are one block, searched by one
    argmax (the first maximum); every segment holds dozens of samples or more, so the loop is cheap.
    """
    starts = np.searchsorted(seg, np.arange(n_seg + 1), side="left")
    best = np.full((n_seg, score.shape[1]), -1)
    for k, (first, end) in enumerate(zip(starts[:-1].tolist(), starts[1:].tolist())):
        if end > first:
            best[k] = first + score[first:end].argmax(axis=0)
    return best


def _continuity(traj: Motion, tolerance: float, runs: list[tuple[int, int]]) -> dict[str, tuple[np.ndarray, ...]]:
    """Jumps of q, qd and qdd across every interior phase boundary, checked run by run of segments [first, end)
    (each boundary with the segment that owns it; both sides are evaluated wherever they fall)."""
    bounds = traj.phase_times()
    bounds = bounds[(bounds > EDGE) & (bounds < traj.total_time - EDGE)]  # the ends rest on one side
    seg = traj.segment_at(bounds)
    parts = []
    for first, end in runs:
        a, b = np.searchsorted(seg, (first, end))
        parts.append(_jumps(traj, tolerance, bounds[a:b], seg[a:b] - first, end - first))
    return {name: tuple(np.concatenate([p[name][i] for p in parts]) for i in range(4)) for name in CONTINUITY}


def _jumps(
    traj: Motion, tolerance: float, bounds: np.ndarray, seg: np.ndarray, n_seg: int
) -> dict[str, tuple[np.ndarray, ...]]:
    """Jumps of q, qd and qdd across the phase `bounds` owned by `n_seg` segments (`seg` of each, from 0).

    Each side is extrapolated to the boundary from EDGE away with its own derivatives
    (exact for the piecewise-cubic motion of a jerk-limited profile), so a continuous
    motion shows only rounding; the jump is checked against `tolerance` * (1 + |x|), plus
    what the rounding of the sample times themselves (a few ulp of t) makes of the next
    derivative: a 7e5 rad/s^3 jerk at t = 16 s moves qdd by 5e-9 rad/s^2 per 2 ulp. A trajectory that
    places its phase boundaries only to within `time_rounding` s (its sums of phase times) adds that.
    """
    left, right = traj.evaluate(bounds - EDGE), traj.evaluate(bounds + EDGE)
    out = {}
    for order, name in enumerate(CONTINUITY):
        jump = _extrapolate(right, order, -EDGE) - _extrapolate(left, order, EDGE)
        slope = np.maximum(np.abs((left.qd, left.qdd, left.qddd)[order]), np.abs((right.qd, right.qdd, right.qddd)[order]))
        rounding = 8.0 * np.finfo(float).eps * (1.0 + np.abs(bounds)) + getattr(traj, "time_rounding", 0.0)
        size = np.maximum(np.abs(_extrapolate(left, order, EDGE)), np.abs(_extrapolate(right, order, -EDGE)))
        allowed = tolerance * (1.0 + size) + rounding[:, None] * slope
        out[name] = _worst(jump, allowed, np.abs(jump) / allowed, bounds, seg, n_seg)
    return out


def _extrapolate(state: State, order: int, h: float) -> np.ndarray:
    """The `order`-th derivative of q at time + h, by its Taylor series up to the jerk."""
    terms = (state.q, state.qd, state.qdd, state.qddd)[order:]
    return sum(x * (h**k / math.factorial(k)) for k, x in enumerate(terms))


def _waypoints(traj: Motion, tolerance: float, n_seg: int) -> tuple[np.ndarray, ...]:
    """Distance from the motion to every waypoint at its time; waypoint i belongs to the segment it ends.

    A trajectory that rounds its corners (continuous zone blending) declares in its
    `tolerance` (n_points, n_joints) how far from each waypoint it may pass; that is added.
    """
    times = traj.waypoint_times
    miss = traj.evaluate(times).q - traj.waypoints
    owner = np.maximum(np.arange(times.size) - 1, 0)
    allowed = np.full_like(miss, tolerance) + getattr(traj, "tolerance", 0.0)
    return _worst(miss, allowed, np.abs(miss) / allowed, times, owner, n_seg)
