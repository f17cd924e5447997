"""The paper's point-to-point planner (Sections V-VII): scale factors and synchronised segments.

For each pair of consecutive waypoints the joint with the largest displacement is
planned as a double-S profile on its own limits, scaled down by the operational
velocity, acceleration and jerk scale factors (eqs. 18-21) so no other joint exceeds
its limits; every joint then moves proportionally to it, so all joints start and stop
together on a straight line in joint space. The reference method (Section VII) plans
every segment on the smallest limits of all joints.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.profile import Profiles, evaluate, plan_profiles, plan_uneven_profiles

METHODS = ("proposed", "reference")
# Inside these ranges no intermediate of the planner or of the profiles can overflow or underflow
# (durations stay below MAX_STEP / LIMIT_RANGE[0] = 1e20 s); they are far wider than any robot's.
MAX_STEP = 1e10  # rad (or m): the largest step between consecutive waypoints
LIMIT_RANGE = (1e-10, 1e10)  # velocity, acceleration and jerk limits, rad/s, rad/s^2, rad/s^3 (or m/...)
ROW_LOOP = 256  # rows from which row_reduce loops over columns instead of reducing each row


@dataclass(frozen=True)
class SegmentLimits:
    """Per-segment joint limits used for planning, each of shape (n_segments, n_joints).

    Per-joint vectors (n_joints,) or one number for every joint are accepted too: the planners
    apply them to every segment (`per_segment`)."""

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray

    def per_segment(self, n_segments: int, n_joints: int) -> SegmentLimits:
        """These limits as (n_segments, n_joints) arrays; a shape that does not fit is a PtpError naming it."""
        shape = (n_segments, n_joints)
        v, a, j = (getattr(x, "shape", None) for x in self.quantities())
        if v == a == j == shape:
            return self  # already per segment: no copy
        return SegmentLimits(*(_per_segment(q, x, shape) for q, x in zip(QUANTITIES, self.quantities())))

    def smallest(self) -> SegmentLimits:
        """Every joint given the smallest limit of all joints in its segment (the reference method)."""
        return SegmentLimits(*(np.broadcast_to(x.min(axis=1, keepdims=True), x.shape).copy() for x in self.quantities()))

    def quantities(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.velocity, self.acceleration, self.jerk


QUANTITIES = ("velocity", "acceleration", "jerk")


def _per_segment(quantity: str, value: Any, shape: tuple[int, int]) -> np.ndarray:
    """One limit quantity broadcast from (), (n_joints,) or (n_segments, n_joints) to `shape`."""
    try:
        x = np.asarray(value, float)
    except (TypeError, ValueError):
        raise PtpError(f"SegmentLimits.{quantity}: not an array of numbers ({type(value).__name__})") from None
    if x.shape not in ((), shape[1:], shape):
        raise PtpError(
            f"SegmentLimits.{quantity} has shape {x.shape}; expected ({shape[1]},), one limit per joint for every "
            f"segment, or {shape}, per segment and joint"
        )
    return np.broadcast_to(x, shape).copy()


@dataclass(frozen=True)
class State:
    """Joint positions and derivatives at sample times, each of shape (n_times, n_joints)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    qddd: np.ndarray

    @classmethod
    def rest(cls, q: np.ndarray, n_times: int) -> State:
        """Standing still at `q` (n_joints,) at each of `n_times` times."""
        q = np.broadcast_to(q, (n_times, len(q))).copy()
        return cls(q, np.zeros_like(q), np.zeros_like(q), np.zeros_like(q))


@dataclass(frozen=True)
class Trajectory:
    """A planned point-to-point trajectory: exact, evaluable at any time."""

    joint_names: tuple[str, ...]
    waypoints: np.ndarray  # (n_points, n_joints), rad
    method: str
    limits: SegmentLimits  # limits each segment was planned against
    max_joint: np.ndarray  # (n_seg,) index of the max-displacement joint, -1 if nothing moves
    dsf: np.ndarray  # (n_seg, n_joints) displacement scale factors, eq. 18 (signed)
    vsf: np.ndarray  # (n_seg, n_joints) eq. 19
    asf: np.ndarray  # (n_seg, n_joints) eq. 20
    jsf: np.ndarray  # (n_seg, n_joints) eq. 21
    planned: SegmentLimits  # (n_seg, 1): velocity, acceleration, jerk used for the max joint
    profiles: Profiles  # one per segment, of the max-displacement joint
    start_times: np.ndarray  # (n_seg,)
    braking: SegmentLimits | None = None  # plan_uneven: the braking halves' limits (`limits`: the accelerating halves')

    @property
    def blend(self) -> None:
        """None: every segment ends at rest on its waypoint (the continuous method's trajectories blend)."""
        return None

    @property
    def n_segments(self) -> int:
        return int(self.max_joint.shape[0])

    @property
    def durations(self) -> np.ndarray:
        return self.profiles.duration

    @property
    def total_time(self) -> float:
        return float(self.durations.sum())

    @property
    def waypoint_times(self) -> np.ndarray:
        """Time at which each waypoint is reached, shape (n_points,)."""
        return np.concatenate([[0.0], np.cumsum(self.durations)])

    @property
    def displacement(self) -> np.ndarray:
        return np.diff(self.waypoints, axis=0)

    @cached_property
    def operational_factors(self) -> np.ndarray:
        """VSF_o, ASF_o, JSF_o per segment, shape (n_seg, 3)."""
        return np.stack([row_reduce(np.minimum, f) for f in (self.vsf, self.asf, self.jsf)], axis=1)

    @cached_property
    def limiting_joints(self) -> np.ndarray:
        """Per segment, the joint whose velocity, acceleration and jerk limit bounds the plan, (n_seg, 3).

        Where no joint scales a quantity down (factor 1), the max-displacement joint's own limit binds.
        """
        lowest = np.stack([self.vsf.argmin(axis=1), self.asf.argmin(axis=1), self.jsf.argmin(axis=1)], axis=1)
        return np.where(self.operational_factors < 1.0, lowest, self.max_joint[:, None])

    def phase_times(self) -> np.ndarray:
        """Absolute times of every phase boundary of every segment, sorted, unique."""
        ends = self.start_times[:, None] + self.profiles.phase_ends
        ends[:, -1] = self.waypoint_times[1:]  # the same instant as the waypoint time, not one rounding apart
        return np.unique(np.concatenate([self.waypoint_times, ends.ravel()]))

    def segment_at(self, t: np.ndarray) -> np.ndarray:
        """Index of the segment that owns each time (a waypoint time belongs to the segment it ends)."""
        if self.n_segments == 0:
            return np.zeros(np.shape(t), int)
        k = np.searchsorted(self.waypoint_times[1:], t, side="left")
        return np.minimum(k, self.n_segments - 1)

    def evaluate(self, t: np.ndarray) -> State:
        """Exact joint state at the given absolute times."""
        t = np.atleast_1d(np.asarray(t, float))
        if self.n_segments == 0:
            return State.rest(self.waypoints[0], t.size)
        k = self.segment_at(t)
        ends = self.waypoint_times[1:][k]
        local = np.where(t >= ends, self.durations[k], t - self.start_times[k])  # exact rest at waypoints
        x, v, a, j = evaluate(self.profiles.take(k), local)
        dist = self.profiles.distance[k]
        moving = dist != 0.0
        s = np.where(moving, x / np.where(moving, dist, 1.0), 0.0)[:, None]
        q0, q1 = self.waypoints[k], self.waypoints[k + 1]
        delta = q1 - q0
        q = np.where(s >= 0.5, q1 - delta * (1.0 - s), q0 + delta * s)
        dsf = self.dsf[k]
        j = np.where((t < 0.0) | (t > self.total_time), 0.0, j)  # at rest outside the motion
        return State(q, dsf * v[:, None], dsf * a[:, None], dsf * j[:, None])

    def sample_times(self, rate: float) -> np.ndarray:
        """Times at `rate` Hz from 0 to the end, plus every phase boundary and waypoint time."""
        total = self.total_time
        grid = np.arange(int(np.floor(total * rate + 1e-9)) + 1) / rate if rate > 0 else np.empty(0)
        return np.unique(np.concatenate([grid[grid <= total], self.phase_times()]))


def limit_envelope(traj: Any) -> SegmentLimits:
    """Per segment and joint the largest limit anywhere in it: a trajectory's `limits`, or on uneven profiles
    (`plan_uneven`) the larger of its two halves' (what a plot draws as the segment's bound)."""
    braking = getattr(traj, "braking", None)
    if braking is None:
        return traj.limits
    return SegmentLimits(*map(np.maximum, traj.limits.quantities(), braking.quantities()))


def scale_factors(limit: np.ndarray, dsf: np.ndarray, max_joint: np.ndarray) -> np.ndarray:
    """Per-joint scale factor of eqs. 19-21: limit_i / (limit_j * |DSF_i|) where that exceeds limit_i, else 1."""
    rows = np.arange(limit.shape[0])
    lim_j = limit[rows, np.maximum(max_joint, 0)][:, None]
    demand = lim_j * np.abs(dsf)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # limit / demand >= 1 exactly where demand <= limit (division rounds correctly), inf where demand is 0
        return np.minimum(limit / demand, 1.0)


def check_waypoints(waypoints: Any, joint_names: Sequence[str]) -> np.ndarray:
    """`waypoints` as a float array (n_points >= 1, n_joints), or a PtpError naming the shape it has."""
    points = np.asarray(waypoints, float)
    if points.ndim != 2 or points.shape[0] < 1 or points.shape[1] != len(joint_names):
        raise PtpError(
            f"waypoints have shape {points.shape}; expected (n_points, {len(joint_names)}): a row per waypoint, "
            f"a column per joint ({', '.join(joint_names)})"
        )
    return points


def check_domain(delta: np.ndarray, limits: SegmentLimits, names: tuple[str, ...]) -> None:
    """Steps and limits outside the ranges where no step of the arithmetic can overflow are user errors, never NaN."""
    big = ~(np.abs(delta) <= MAX_STEP)
    if big.any():
        k, i = map(int, np.argwhere(big)[0])
        raise PtpError(
            f"segment {k + 1}, joint {names[i]}: a step of {delta[k, i]:.3g} is beyond {MAX_STEP:.0e} rad, "
            "the largest the planner computes with; check the waypoints' units"
        )
    low, high = LIMIT_RANGE
    for quantity, limit in zip(("velocity", "acceleration", "jerk"), limits.quantities()):
        bad = ~((limit >= low) & (limit <= high))
        if bad.any():
            k, i = map(int, np.argwhere(bad)[0])
            raise PtpError(
                f"segment {k + 1}, joint {names[i]}: {quantity} limit {limit[k, i]:.3g} is outside "
                f"[{low:.0e}, {high:.0e}], the range the planner computes with; check the robot's limits and units"
            )


def plan(
    waypoints: np.ndarray,
    limits: SegmentLimits,
    joint_names: tuple[str, ...],
    method: str = "proposed",
) -> Trajectory:
    """Plan the point-to-point trajectory through `waypoints` (n_points, n_joints) under `limits`.

    A segment where no joint moves gets duration zero and max_joint -1; a single
    waypoint gives a trajectory with no segments.
    """
    check_method(method)
    waypoints = check_waypoints(waypoints, joint_names)
    limits = limits.per_segment(len(waypoints) - 1, len(joint_names))
    planning = limits.smallest() if method == "reference" else limits
    with np.errstate(over="ignore", invalid="ignore"):  # reported by check_domain instead
        delta = np.diff(waypoints, axis=0)
    check_domain(delta, planning, tuple(joint_names))
    return assemble(waypoints, tuple(joint_names), method, plan_segments(delta, planning))


def plan_uneven(
    waypoints: np.ndarray, speeding: SegmentLimits, braking: SegmentLimits, joint_names: tuple[str, ...],
    method: str = "proposed",
) -> Trajectory:
    """`plan` with each segment's accelerating half under `speeding` and its braking half under `braking`.

    Each half's scale factors come from its own limits; they scale one profile of the
    max-displacement joint (`UnevenProfiles`), so every joint still moves on the straight
    line. The trajectory's `limits`, `planned` and scale factors are the accelerating halves' (as the
    profiles' inherited fields), its `braking` the braking halves' limits.
    """
    check_method(method)
    waypoints = check_waypoints(waypoints, joint_names)
    names = tuple(joint_names)
    halves = [lim.per_segment(len(waypoints) - 1, len(names)) for lim in (speeding, braking)]
    halves = [h.smallest() for h in halves] if method == "reference" else halves
    with np.errstate(over="ignore", invalid="ignore"):  # reported by check_domain instead
        delta = np.diff(waypoints, axis=0)
    for h in halves:
        check_domain(delta, h, names)
    first, second = (plan_segments(delta, h) for h in halves)
    v1, a1, j1 = (x[:, 0] for x in first.planned.quantities())
    v2, a2, j2 = (x[:, 0] for x in second.planned.quantities())
    profiles = plan_uneven_profiles(first.profiles.distance, np.minimum(v1, v2), (a1, j1), (a2, j2))
    return replace(assemble(waypoints, names, method, replace(first, profiles=profiles)), braking=second.limits)


@dataclass(frozen=True)
class TrajectoryBatch:
    """Many independent trajectories planned together (`plan_many`): the per-segment arrays of all of them
    and each one's rows in them. Indexing or iterating gives each as a Trajectory of views, built on demand."""

    joint_names: tuple[str, ...]
    method: str
    waypoints: tuple[np.ndarray, ...]  # each path's (n_points, n_joints)
    rows: tuple[slice, ...]  # each path's segments in `segments`
    segments: SegmentPlan | None  # plan_segments of every segment of every path (None: no path)
    shifted: np.ndarray  # (n_segments,) durations moved one segment later, 0 at the start of every path

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self) -> Iterator[Trajectory]:
        return (self[i] for i in range(len(self)))

    def __getitem__(self, i: int) -> Trajectory:
        r, s = self.rows[i], self.segments
        assert s is not None  # rows exist only with segments
        lim, used = s.limits, s.planned
        return Trajectory(
            joint_names=self.joint_names, waypoints=self.waypoints[i], method=self.method,
            limits=SegmentLimits(lim.velocity[r], lim.acceleration[r], lim.jerk[r]), max_joint=s.max_joint[r],
            dsf=s.dsf[r], vsf=s.vsf[r], asf=s.asf[r], jsf=s.jsf[r],
            planned=SegmentLimits(used.velocity[r], used.acceleration[r], used.jerk[r]), profiles=s.profiles.take(r),
            start_times=np.add.accumulate(self.shifted[r]),  # the sums plan's cumsum makes, restarting at 0
        )


def plan_many(
    paths: Sequence[np.ndarray],
    limits: Sequence[SegmentLimits],
    joint_names: tuple[str, ...],
    method: str = "proposed",
) -> TrajectoryBatch:
    """Plan many independent waypoint arrays (a batch of files) at once; trajectory i is what `plan` gives for
    paths[i] under limits[i], bit for bit.

    The segments of all paths go through the arithmetic together, so a path costs a few
    slices instead of a planner call. A step or limit outside the planner's range raises
    the PtpError `plan` would, prefixed with the path's 1-based index.
    """
    check_method(method)
    names = tuple(joint_names)
    if len(paths) != len(limits):
        raise ValueError(f"{len(paths)} waypoint arrays but {len(limits)} limits")
    if not paths:
        return TrajectoryBatch(names, method, (), (), None, np.zeros(0))
    points = tuple(np.asarray(w, float) for w in paths)
    sizes = np.array([w.shape[0] for w in points])
    if (sizes < 1).any():
        raise ValueError("every path needs at least one waypoint")
    with np.errstate(over="ignore", invalid="ignore"):  # reported by check_domain instead
        delta = np.delete(np.diff(np.concatenate(points), axis=0), np.cumsum(sizes)[:-1] - 1, axis=0)
    planning = stacked_limits(limits, sizes - 1, len(names))
    planning = planning.smallest() if method == "reference" else planning
    ends = np.cumsum(sizes - 1)
    rows = tuple(slice(end - n + 1, end) for n, end in zip(sizes.tolist(), ends.tolist()))
    try:
        check_domain(delta, planning, names)
    except PtpError:
        for i, r in enumerate(rows):
            try:
                check_domain(delta[r], SegmentLimits(*(x[r] for x in planning.quantities())), names)
            except PtpError as exc:
                raise PtpError(f"input {i + 1}: {exc}") from None
        raise
    segments = plan_segments(delta, planning)
    shifted = np.concatenate([[0.0], segments.profiles.duration[:-1]])
    starts = ends[:-1]
    shifted[starts[starts < shifted.size]] = 0.0
    return TrajectoryBatch(names, method, points, rows, segments, shifted[: delta.shape[0]])


def stacked_limits(limits: Sequence[SegmentLimits], segments: np.ndarray, n_joints: int) -> SegmentLimits:
    """Every path's limits one after the other, (sum of segments, n_joints); per-joint vectors are broadcast
    (only when the plain stack does not fit: a path then costs no shape check), a wrong shape names its path."""
    try:
        stacked = SegmentLimits(*(np.concatenate([getattr(lim, q) for lim in limits]) for q in QUANTITIES))
        if all(np.shape(x) == (segments.sum(), n_joints) for x in stacked.quantities()):
            return stacked
    except ValueError:  # a per-joint vector among full arrays
        pass
    broadcast = []
    for i, (lim, n) in enumerate(zip(limits, segments.tolist())):
        try:
            broadcast.append(lim.per_segment(n, n_joints))
        except PtpError as exc:
            raise PtpError(f"input {i + 1}: {exc}") from None
    return SegmentLimits(*(np.concatenate([getattr(lim, q) for lim in broadcast]) for q in QUANTITIES))


def check_method(method: str) -> None:
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}")


@dataclass(frozen=True)
class SegmentPlan:
    """The per-segment fields of a Trajectory (its fields of the same names), before the segments are put
    one after the other in time."""

    limits: SegmentLimits
    max_joint: np.ndarray
    dsf: np.ndarray
    vsf: np.ndarray
    asf: np.ndarray
    jsf: np.ndarray
    planned: SegmentLimits
    profiles: Profiles


def plan_segments(delta: np.ndarray, planning: SegmentLimits) -> SegmentPlan:
    """The per-segment fields of a Trajectory for displacements `delta` (n_seg, n_joints) under `planning`."""
    size = np.abs(delta)
    moving = row_reduce(np.maximum, size) > 0.0
    max_joint = np.where(moving, size.argmax(axis=1) if size.size else 0, -1)
    rows, index = np.arange(delta.shape[0]), np.maximum(max_joint, 0)
    d_max = delta[rows, index] if delta.size else np.zeros(0)
    dsf = np.where(moving[:, None], delta / np.where(moving, d_max, 1.0)[:, None], 0.0)

    factors = [scale_factors(lim, dsf, max_joint) for lim in planning.quantities()]
    used = [lim[rows, index] * row_reduce(np.minimum, f) for lim, f in zip(planning.quantities(), factors)]
    planned = SegmentLimits(*(u[:, None] for u in used))
    return SegmentPlan(planning, max_joint, dsf, *factors, planned, plan_profiles(d_max, *used))


def row_reduce(ufunc: np.ufunc, x: np.ndarray) -> np.ndarray:
    """ufunc.reduce over each row of x (n, n_joints): on many rows column by column, which gives the same
    values several times faster for the few columns of a robot (numpy reduces many short rows slowly)."""
    if not x.shape[1]:
        return np.zeros(x.shape[0])
    if x.shape[0] < ROW_LOOP:
        return ufunc.reduce(x, axis=1)
    out = x[:, 0].copy()
    for i in range(1, x.shape[1]):
        ufunc(out, x[:, i], out=out)
    return out


def assemble(waypoints: np.ndarray, joint_names: tuple[str, ...], method: str, p: SegmentPlan) -> Trajectory:
    """The Trajectory through `waypoints` from its per-segment fields, segments one after the other."""
    durations = p.profiles.duration
    starts = np.concatenate([[0.0], np.cumsum(durations)[:-1]]) if len(durations) else np.zeros(0)
    return Trajectory(joint_names, waypoints, method, p.limits, p.max_joint, p.dsf, p.vsf, p.asf, p.jsf, p.planned, p.profiles, starts)
