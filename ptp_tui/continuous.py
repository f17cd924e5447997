"""Continuous motion: trajectories that do not stop at intermediate waypoints (the paper's Fig. 4).

Every segment is a motion of 7 constant-jerk phases per joint from a start state
(position, velocity, acceleration), which is exact plain data like a profile. Two blends:

- ``through``: the motion passes exactly through every waypoint with a chosen velocity
  and acceleration per joint (at rest where a joint stands still on either side; at
  zero velocity but a free turnaround acceleration where it reverses; both free where it
  carries on). A segment between two passing states is the time-optimal,
  time-synchronised jerk-limited motion that ruckig computes; one at rest at both ends
  is `rest_motions`. The passing states are chosen by a deterministic local search that
  starts from the paper's point-to-point trajectory and accepts only changes that
  shorten the total time, so it is never slower than point-to-point.
- ``zone``: corner rounding within a tolerance, see `ptp_tui.zone`.

ruckig plans against limits shrunk by `MARGIN`; its result is then corrected (the jerks
by a minimum-norm change) so that each segment ends exactly on its waypoint and state,
and every candidate segment is checked against the real limits and the position limits
in closed form before it is accepted. `ptp_tui.verify` re-checks the result by sampling.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Callable

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.planner import SegmentLimits, State, Trajectory, check_waypoints, plan
from ptp_tui.profile import plan_profiles
from ptp_tui.robot import Robot
from ptp_tui.verify import TOLERANCE

if TYPE_CHECKING:
    from ptp_tui.zone import Zone

PHASES = 7
BLENDS = ("through", "zone")
MARGIN = 1e-8  # relative: ruckig plans inside the limits by this much, room for the exactness correction
EPS = 1e-12  # s: smallest change of time the search counts as a gain
SNAP = 1e-14  # relative to the absolute time: closer than this to a phase boundary is on it
SLIVER = 1e-9  # s: a ruckig phase shorter than this is folded into the joint's longest phase
GRID = 9  # candidates per line search, before refinement
REFINE = 4  # refinement rounds around the best candidate of a line search
SWEEPS = 12  # most passes of the search over all waypoints
SAMPLES = 257  # instants per segment at which an `accept` check (torque) sees a candidate motion
TORQUE_SHARES = (1.0 - 1e-3, 0.99)  # of rated torque: what candidate segments may use, leaving room between samples

PassingState = tuple[np.ndarray, np.ndarray, np.ndarray]  # position, velocity, acceleration per joint
SLOWEST = 1e-3  # a joint of a rest-to-rest segment is slowed to at most this fraction of its own speed
JERK_SIGNS = np.array([1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0])  # of a double-S profile's 7 phases


@dataclass(frozen=True)
class Motions:
    """Per segment and joint: a start state and 7 phases of constant jerk, starting at `start` (absolute)."""

    start: np.ndarray  # (n_seg,) s
    duration: np.ndarray  # (n_seg,) s, the same for every joint of a segment
    p0: np.ndarray  # (n_seg, n_joints) rad
    v0: np.ndarray  # (n_seg, n_joints) rad/s
    a0: np.ndarray  # (n_seg, n_joints) rad/s^2
    t: np.ndarray  # (n_seg, n_joints, 7) phase durations, s
    j: np.ndarray  # (n_seg, n_joints, 7) jerk of each phase, rad/s^3

    @cached_property
    def phase_states(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Start time, position, velocity and acceleration of every phase and of the end, each (n_seg, n_joints, 8)."""
        return integrate(self.p0, self.v0, self.a0, self.t, self.j)

    @property
    def end(self) -> np.ndarray:
        """Absolute end time of each segment's motion."""
        return self.start + self.duration

    @cached_property
    def padded(self) -> tuple[np.ndarray, np.ndarray]:
        """Phase durations and jerks with an 8th phase after the last: endless, at zero jerk."""
        pad = self.t.shape[:-1] + (1,)
        return np.concatenate([self.t, np.full(pad, np.inf)], axis=-1), np.concatenate([self.j, np.zeros(pad)], axis=-1)

    def at(self, k: int | np.ndarray, tau: np.ndarray, left: bool = False) -> tuple[np.ndarray, ...]:
        """q, qd, qdd, qddd of motion k (one, or one per time) at local times tau[n] (or tau[n, joint]).

        Times are clamped to the motion. At a phase boundary (within rounding, `SNAP`) the
        jerk is the one after it, or with `left` the one before it, so that blended motions
        are summed on one side. A joint whose phases end before the motion does holds its
        end state (jerk 0). The time within the picked phase is clamped to it, so a limit
        held in one phase is never exceeded by extrapolating a neighbouring phase across rounding.
        """
        tau = np.asarray(tau, float)
        tau = tau if tau.ndim == 2 else tau[:, None]
        one = np.ndim(k) == 0
        index = int(k) if one else np.asarray(k, int)

        def rows(x: np.ndarray) -> np.ndarray:
            """Motion k's values, (n or 1, n_joints, ...)."""
            return x[index][None] if one else x[index]

        tau = np.clip(tau, 0.0, rows(self.duration)[:, None])
        starts = rows(self.phase_states[0])
        snap = (SNAP * (1.0 + np.abs(rows(self.end))))[:, None, None]
        bounds = starts[..., 1:]
        after = tau[..., None] > bounds + snap if left else tau[..., None] >= bounds - snap
        pick = after.sum(axis=-1)[..., None]  # 0..6 inside a phase, 7 after the joint's last one

        def take(x: np.ndarray) -> np.ndarray:
            values = rows(x)
            return np.take_along_axis(np.broadcast_to(values, pick.shape[:-1] + values.shape[-1:]), pick, axis=-1)[..., 0]

        t, j = self.padded
        dt = np.clip(tau - take(self.phase_states[0]), 0.0, take(t))
        jerk, acc, vel = take(j), take(self.phase_states[3]), take(self.phase_states[2])
        q = take(self.phase_states[1]) + dt * (vel + dt * (acc / 2.0 + dt * jerk / 6.0))
        return q, vel + dt * (acc + dt * jerk / 2.0), acc + dt * jerk, jerk


def integrate(p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, t: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, ...]:
    """Phase start times and states (…, m + 1) of constant-jerk phases `t`, `j` (…, m) from (p0, v0, a0)."""
    m = t.shape[-1]
    shape = t.shape[:-1] + (m + 1,)
    times, p, v, a = (np.zeros(shape) for _ in range(4))
    p[..., 0], v[..., 0], a[..., 0] = p0, v0, a0
    for i in range(m):
        h, jerk = t[..., i], j[..., i]
        times[..., i + 1] = times[..., i] + h
        p[..., i + 1] = p[..., i] + h * (v[..., i] + h * (a[..., i] / 2.0 + h * jerk / 6.0))
        v[..., i + 1] = v[..., i] + h * (a[..., i] + h * jerk / 2.0)
        a[..., i + 1] = a[..., i] + h * jerk
    return times, p, v, a


@dataclass(frozen=True)
class Peaks:
    """Extremes of a piecewise constant-jerk motion, per leading index: |v|, |a|, |j| and the range of q."""

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    low: np.ndarray
    high: np.ndarray

    def within(self, limits: tuple[np.ndarray, ...], low: np.ndarray, high: np.ndarray) -> np.ndarray:
        """True where every extreme is inside the (velocity, acceleration, jerk) limits and [low, high]."""
        vel, acc, jerk = limits
        return (
            (self.velocity <= vel) & (self.acceleration <= acc) & (self.jerk <= jerk)
            & (self.low >= low) & (self.high <= high)
        )


def peaks(p: np.ndarray, v: np.ndarray, a: np.ndarray, t: np.ndarray, j: np.ndarray) -> Peaks:
    """Exact extremes over phases (…, m) given each phase's start state, duration and jerk.

    |a| peaks at phase ends; |v| also where a crosses zero inside a phase; q also where
    v crosses zero inside a phase (roots of a quadratic).
    """
    live = t > 0.0

    def state(h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return p + h * (v + h * (a / 2.0 + h * j / 6.0)), v + h * (a + h * j / 2.0)

    q_end, v_end = state(t)
    a_end = a + j * t
    with np.errstate(divide="ignore", invalid="ignore"):
        turn = np.where(j != 0.0, -a / j, -1.0)
        disc = a * a - 2.0 * j * v
        root = np.sqrt(np.maximum(disc, 0.0))
        roots = [np.where(j != 0.0, (-a + s * root) / j, np.where(a != 0.0, -v / a, -1.0)) for s in (1.0, -1.0)]
    inside = live & (turn > 0.0) & (turn < t)
    v_turn = np.where(inside, np.abs(state(np.where(inside, turn, 0.0))[1]), 0.0)
    qs = [p, np.where(live, q_end, p)]
    for r in roots:
        ok = live & (disc >= 0.0) & (r > 0.0) & (r < t)
        qs.append(np.where(ok, state(np.where(ok, r, 0.0))[0], p))
    q_all = np.stack(qs, axis=-1)
    return Peaks(
        velocity=np.maximum.reduce([np.abs(v), np.where(live, np.abs(v_end), 0.0), v_turn]).max(axis=-1),
        acceleration=np.maximum(np.abs(a), np.where(live, np.abs(a_end), 0.0)).max(axis=-1),
        jerk=np.where(live, np.abs(j), 0.0).max(axis=-1),
        low=q_all.min(axis=(-1, -2)),
        high=q_all.max(axis=(-1, -2)),
    )


@dataclass(frozen=True)
class ContinuousTrajectory:
    """A trajectory that passes its intermediate waypoints in motion; exact, evaluable at any time.

    In ``through`` blending the segments follow each other and reach every waypoint
    exactly. In ``zone`` blending each segment is a rest-to-rest motion that starts before
    the previous one ends and the motion is their sum; `waypoint_times` are then the
    times of closest approach and `deviation` what is left to each waypoint there.
    The protocol members (durations, start_times, segment_at) count a segment from
    passing one waypoint to passing the next.
    """

    joint_names: tuple[str, ...]
    waypoints: np.ndarray  # (n_points, n_joints), rad
    limits: SegmentLimits  # the joints' limits per segment, as planned against
    blend: str  # one of BLENDS
    motions: Motions
    waypoint_times: np.ndarray  # (n_points,) time each waypoint is passed (closest approach in zone blending)
    tolerance: np.ndarray  # (n_points, n_joints) rad allowed at each waypoint (zero in through blending)
    method: str = "continuous"

    @property
    def n_segments(self) -> int:
        return int(self.motions.start.shape[0])

    @property
    def durations(self) -> np.ndarray:
        return np.diff(self.waypoint_times)

    @property
    def total_time(self) -> float:
        return float(self.waypoint_times[-1])

    @property
    def time_rounding(self) -> float:
        """How far (s) a phase boundary may lie from where its sums of phase times put it: `SNAP` of the end."""
        return SNAP * (1.0 + self.total_time)

    @property
    def start_times(self) -> np.ndarray:
        return self.waypoint_times[:-1]

    @property
    def displacement(self) -> np.ndarray:
        return np.diff(self.waypoints, axis=0)

    @cached_property
    def overlapping(self) -> bool:
        """Whether a motion starts before the one before it ends (zone blending that rounds a corner)."""
        return bool(np.any(self.motions.start[1:] < self.motions.end[:-1]))

    @cached_property
    def passing(self) -> State:
        """The state at each waypoint's passing time: velocity and acceleration it passes with."""
        return self.evaluate(self.waypoint_times)

    @property
    def deviation(self) -> np.ndarray:
        """Position at each waypoint's passing time minus the waypoint, (n_points, n_joints)."""
        return self.passing.q - self.waypoints

    def phase_times(self) -> np.ndarray:
        """Absolute times of every phase boundary of every motion and every passing time, sorted, unique."""
        starts = self.motions.phase_states[0]
        ends = self.motions.start[:, None, None] + starts
        return np.unique(np.concatenate([self.waypoint_times, ends.ravel()]))

    def segment_at(self, t: np.ndarray) -> np.ndarray:
        """Index of the segment that owns each time (a passing time, within rounding, belongs to the segment it ends)."""
        if self.n_segments == 0:
            return np.zeros(np.shape(t), int)
        t = np.asarray(t, float)
        k = np.searchsorted(self.waypoint_times[1:], t - SNAP * (1.0 + np.abs(t)), side="left")
        return np.minimum(k, self.n_segments - 1)

    def evaluate(self, t: np.ndarray) -> State:
        """Exact joint state at the given absolute times."""
        t = np.atleast_1d(np.asarray(t, float))
        if self.n_segments == 0:
            return State.rest(self.waypoints[0], t.size)
        m = self.motions
        if not self.overlapping:  # the segment owning t: at a waypoint, the one it ends
            k = self.segment_at(t)
            return State(*m.at(k, t - m.start[k]))
        # the latest motion started before t, plus the end of the one before while it lasts;
        # at every boundary (within rounding) both are taken from before it, like segment_at
        snap = SNAP * (1.0 + np.abs(t))
        k = np.clip(np.searchsorted(m.start, t - snap, side="left") - 1, 0, self.n_segments - 1)
        state = list(m.at(k, t - m.start[k], left=True))
        rows = np.nonzero((k > 0) & (t <= m.end[np.maximum(k - 1, 0)] + snap))[0]
        tail = m.at(k[rows] - 1, t[rows] - m.start[k[rows] - 1], left=True)
        state[0][rows] += tail[0] - self.waypoints[k[rows]]
        for x, extra in zip(state[1:], tail[1:]):
            x[rows] += extra
        return State(*state)

    def sample_times(self, rate: float) -> np.ndarray:
        """Times at `rate` Hz from 0 to the end, plus every phase boundary and passing time."""
        total = self.total_time
        grid = np.arange(int(np.floor(total * rate + 1e-9)) + 1) / rate if rate > 0 else np.empty(0)
        return np.unique(np.concatenate([grid[grid <= total], self.phase_times()]))


def point_to_point_motions(traj: Trajectory) -> Motions:
    """The paper's point-to-point trajectory as per-joint constant-jerk motions (exactly the same motion)."""
    p = traj.profiles
    n_j = traj.waypoints.shape[1]
    jerk = np.sign(p.distance)[:, None, None] * p.jerk[:, None, None] * traj.dsf[:, :, None] * JERK_SIGNS
    t = np.repeat(p.phase_durations[:, None, :], n_j, axis=1)
    zero = np.zeros_like(traj.dsf)
    return Motions(traj.start_times, p.duration, traj.waypoints[:-1], zero, zero.copy(), t, jerk)


def rest_motions(waypoints: np.ndarray, limits: SegmentLimits) -> tuple[Motions, np.ndarray]:
    """Rest-to-rest segments as fast as the slowest joint allows, every other joint gently slowed to match.

    Joint i's own minimum time tau_i (a double-S profile on its own limits) bounds the
    segment at T = max tau_i; joint i then runs its own profile on limits (v f, a f^2,
    j f^3) with f = tau_i / T, which is the same motion slowed uniformly to end at T
    (a joint that needs under `SLOWEST` of T keeps f = SLOWEST and rests early). Its
    jerk, f^3 of the limit, is what lets corners blend. Returns the motions, one after
    the other, and each joint's own minimum time (n_seg, n_joints).
    """
    d = np.diff(waypoints, axis=0)
    v, a, j = limits.quantities()
    own = plan_profiles(d.ravel(), v.ravel(), a.ravel(), j.ravel()).duration.reshape(d.shape)
    segment = own.max(axis=1, initial=0.0)
    f = np.maximum(np.divide(own, segment[:, None], out=np.ones_like(own), where=segment[:, None] > 0), SLOWEST)
    p = plan_profiles(d.ravel(), (v * f).ravel(), (a * f**2).ravel(), (j * f**3).ravel())
    t = p.phase_durations.reshape(d.shape + (PHASES,))
    jerk = ((np.sign(p.distance) * p.jerk)[:, None] * JERK_SIGNS).reshape(d.shape + (PHASES,))
    zero = np.zeros_like(d)
    start = np.concatenate([[0.0], np.cumsum(segment)[:-1]]) if len(segment) else np.zeros(0)
    return Motions(start, segment, waypoints[:-1], zero, zero.copy(), t, jerk), own


@dataclass(frozen=True)
class Piece:
    """One segment's exact motion: its duration and per-joint phase durations and jerks (n_joints, 7)."""

    duration: float
    t: np.ndarray
    j: np.ndarray

    def samples(self, p0: np.ndarray, v0: np.ndarray, a0: np.ndarray) -> State:
        """The motion from (p0, v0, a0) at every phase boundary of every joint and `SAMPLES` instants between."""
        motion = Motions(np.zeros(1), np.array([self.duration]), p0[None], v0[None], a0[None], self.t[None], self.j[None])
        tau = np.unique(np.concatenate([np.linspace(0.0, self.duration, SAMPLES), motion.phase_states[0].ravel()]))
        return State(*motion.at(0, tau))


class SegmentSolver:
    """Time-optimal synchronised jerk-limited motions of single segments between passing states (ruckig).

    `duration` is cheap and used by the search; `piece` also corrects the motion to end
    exactly on its target and checks it against the real limits and the position limits.
    """

    def __init__(
        self,
        waypoints: np.ndarray,
        limits: SegmentLimits,
        position_limits: tuple[np.ndarray, np.ndarray],
        accept: Callable[[State], bool] | None = None,
    ):
        import ruckig

        self.ruckig = ruckig
        self.limits = limits
        self.low, self.high = position_limits
        self.accept = accept
        n_j = waypoints.shape[1]
        self.otg, self.inp, self.out = ruckig.Ruckig(n_j), ruckig.InputParameter(n_j), ruckig.Trajectory(n_j)
        self.planning_limits = tuple(x * (1.0 - MARGIN) for x in limits.quantities())
        self.planning = [x.tolist() for x in self.planning_limits]

    def solve(self, k: int, start: PassingState, end: PassingState) -> bool:
        """Run ruckig on segment k between the states; False where it finds no motion without braking."""
        inp = self.inp
        inp.current_position, inp.current_velocity, inp.current_acceleration = (x.tolist() for x in start)
        inp.target_position, inp.target_velocity, inp.target_acceleration = (x.tolist() for x in end)
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = (x[k] for x in self.planning)
        try:
            result = self.otg.calculate(inp, self.out)
        except (self.ruckig.RuckigError, ValueError):  # the binding raises ValueError for some error codes
            return False
        if result != self.ruckig.Result.Working:
            return False
        return all(p.brake.duration == 0.0 for p in self.out.profiles[0])

    def duration(self, k: int, start: PassingState, end: PassingState) -> float:
        """Synchronised duration of segment k between the states, inf where ruckig finds none."""
        return self.out.duration if self.solve(k, start, end) else np.inf

    def own_durations(self) -> np.ndarray:
        """Each joint's own minimum duration in the last solved segment (the largest bounds the segment)."""
        return np.array(self.out.independent_min_durations)

    def piece(self, k: int, start: PassingState, end: PassingState) -> Piece | None:
        """The exact, checked motion of segment k between the states, or None if it breaks a limit."""
        if not self.solve(k, start, end):
            return None
        profiles = self.out.profiles[0]
        t = without_slivers(np.array([p.t for p in profiles]))
        j = np.array([p.j for p in profiles])
        j = exact_jerks(*start, t, j, end)
        if j is None:
            return None
        _, p, v, a = integrate(*start, t, j)
        found = peaks(p[:, :-1], v[:, :-1], a[:, :-1], t, j)
        limits = tuple(x[k] for x in self.limits.quantities())
        if not found.within(limits, self.low, self.high).all():
            return None
        piece = Piece(self.out.duration, t, j)
        return piece if self.approves(piece, *start) else None

    def approves(self, piece: Piece, p0: np.ndarray, v0: np.ndarray, a0: np.ndarray) -> bool:
        """Whether the `accept` check (if any) approves the piece's motion from (p0, v0, a0)."""
        return self.accept is None or self.accept(piece.samples(p0, v0, a0))


def without_slivers(t: np.ndarray) -> np.ndarray:
    """Phase durations (n_joints, 7) with every phase shorter than `SLIVER` folded into the joint's longest one.

    ruckig leaves such slivers (4.8e-14 s at 1e6 rad/s^3) where rounding left a residue;
    no sampling resolves them, and `exact_jerks` makes the end state exact without them.
    """
    sliver = (t > 0.0) & (t < SLIVER)
    out = np.where(sliver, 0.0, t)
    longest = out.argmax(axis=1)
    out[np.arange(len(t)), longest] += np.where(sliver, t, 0.0).sum(axis=1)
    return out


def exact_jerks(p0, v0, a0, t: np.ndarray, j: np.ndarray, target: tuple[np.ndarray, ...]) -> np.ndarray | None:
    """Jerks changed as little as possible (least squares) so the phases end exactly on `target`.

    With the phase durations fixed, the end position, velocity and acceleration are
    linear in the jerks; the minimum-norm change that removes ruckig's residual (up to
    about 1e-8 rad) is solved per joint. None if no change of jerks reaches the target
    within 1e-12 of (1 + its size).
    """
    _, p, v, a = integrate(p0, v0, a0, t, j)
    residual = np.stack([target[0] - p[:, -1], target[1] - v[:, -1], target[2] - a[:, -1]], axis=1)
    remaining = t.sum(axis=1, keepdims=True) - np.cumsum(t, axis=1)
    m = np.stack([t**3 / 6.0 + t**2 * remaining / 2.0 + t * remaining**2 / 2.0, t**2 / 2.0 + t * remaining, t], axis=1)
    norm = np.linalg.norm(m, axis=2)
    norm = np.where(norm > 0.0, norm, 1.0)
    fixed = j + np.einsum("nkr,nr->nk", np.linalg.pinv(m / norm[:, :, None]), residual / norm)
    _, p, v, a = integrate(p0, v0, a0, t, fixed)
    miss = np.abs(np.stack([target[0] - p[:, -1], target[1] - v[:, -1], target[2] - a[:, -1]], axis=1))
    size = 1.0 + np.abs(np.stack(target, axis=1))
    return fixed if np.all(miss <= 1e-12 * size) else None


def at_rest(*states: np.ndarray) -> bool:
    """True where every given velocity and acceleration is zero."""
    return not any(x.any() for x in states)


def free_joints(waypoints: np.ndarray) -> np.ndarray:
    """Where a joint's passing state is free: at an intermediate waypoint it moves to or from (n_points, n_joints)."""
    moves = np.diff(waypoints, axis=0) != 0.0
    free = np.zeros(waypoints.shape, bool)
    free[1:-1] = moves[:-1] | moves[1:]
    return free


class PassingSearch:
    """Coordinate search over the state (velocity, acceleration; in zone blending also position) each joint
    passes each waypoint with.

    It starts at rest at every waypoint (each segment the faster of the paper's
    point-to-point motion and `rest_motions`) and, waypoint by waypoint and joint by
    joint, line-searches the velocity, the acceleration and, where `allowed` lets the
    joint pass off its waypoint, the position, keeping a change only if the two segments
    it touches get shorter. A joint that does not bound either segment's time is left as it is.
    """

    def __init__(self, solver: SegmentSolver, base: Trajectory):
        self.solver = solver
        self.base = base
        self.free = free_joints(base.waypoints)
        n_seg, n_j = base.n_segments, base.waypoints.shape[1]
        self.allowed = np.zeros((n_seg + 1, n_j))  # how far each joint may pass off each waypoint
        self.q = base.waypoints.copy()
        self.v = np.zeros((n_seg + 1, n_j))
        self.a = np.zeros((n_seg + 1, n_j))
        # the limits a passing state must respect: those of both segments it joins
        self.caps = [np.vstack([x[:1], np.minimum(x[:-1], x[1:]), x[-1:]]) for x in solver.planning_limits]
        rest, self.rest_own = rest_motions(base.waypoints, solver.limits)
        self.rest: list[tuple[float, Piece | None]] = [(float(base.durations[k]), None) for k in range(n_seg)]
        zero = np.zeros(n_j)
        for k in range(n_seg):
            piece = Piece(float(rest.duration[k]), rest.t[k], rest.j[k])
            if piece.duration < base.durations[k] - EPS and solver.approves(piece, base.waypoints[k], zero, zero):
                self.rest[k] = (piece.duration, piece)
        self.time = np.array([time for time, _ in self.rest])
        self.pieces: list[Piece | None] = [piece for _, piece in self.rest]  # None: the point-to-point motion
        self.own = self.rest_own.copy()  # each joint's own minimum duration per segment

    def state(self, k: int) -> PassingState:
        """The state waypoint k is passed with."""
        return self.q[k], self.v[k], self.a[k]

    def at_rest(self, k: int, start: PassingState, end: PassingState) -> bool:
        """Whether segment k runs from rest at its waypoint to rest at the next (the rest or point-to-point motion)."""
        w = self.base.waypoints
        return at_rest(*start[1:], *end[1:]) and np.array_equal(start[0], w[k]) and np.array_equal(end[0], w[k + 1])

    def estimate(self, k: int, start: PassingState, end: PassingState) -> float:
        """Duration of segment k between the states, as `build` makes it when every check passes."""
        return self.rest[k][0] if self.at_rest(k, start, end) else self.solver.duration(k, start, end)

    def build(self, k: int, start: PassingState, end: PassingState) -> tuple[float, Piece | None, np.ndarray]:
        """Duration, exact motion (None: the point-to-point one) and joints' own minimum durations of segment k.

        The duration is inf if no motion between these (not all rest) states passes the checks.
        """
        if self.at_rest(k, start, end):
            return (*self.rest[k], self.rest_own[k])
        piece = self.solver.piece(k, start, end)
        if piece is None:
            return np.inf, None, np.zeros(len(start[0]))
        return piece.duration, piece, self.solver.own_durations()

    def run(self) -> None:
        """Sweep over every free (waypoint, joint) that bounds a segment next to it, until a sweep changes nothing.

        A line searched before is searched again only once a state it depends on (at its
        waypoint or either neighbour) has changed, since it would find the same point.
        """
        free = [(int(k), int(i)) for k, i in np.argwhere(self.free)]
        changes = np.zeros(len(self.v), int)  # per waypoint, how often its passing state changed
        searched: dict[tuple[int, int, str], tuple[int, ...]] = {}
        for _ in range(SWEEPS):
            changed = False
            for k, i in free:
                if not self.bounds(k, i):
                    continue
                for line in ("v", "a", "q") if self.allowed[k, i] > 0.0 else ("v", "a"):
                    seen = tuple(changes[k - 1 : k + 2])
                    if searched.get((k, i, line)) == seen:
                        continue
                    searched[(k, i, line)] = seen
                    if self.improve(k, i, line):
                        changes[k] += 1
                        changed = True
            if not changed:
                break

    def bounds(self, k: int, i: int) -> bool:
        """Whether joint i may shorten a segment next to waypoint k: it is the slowest joint there (its own
        minimum duration is the segment's), or the segment is longer than every joint's own minimum (ruckig
        had to avoid a duration some joint cannot take), where any joint's passing state may matter."""
        for s in (k - 1, k):
            slowest = self.own[s].max()
            if self.time[s] > slowest * (1.0 + 1e-9) + EPS or self.own[s, i] >= slowest * (1.0 - 1e-9) - EPS:
                return True
        return False

    def with_state(self, k: int, i: int, q: float, v: float, a: float) -> PassingState:
        """The passing state at waypoint k with joint i's replaced."""
        state = tuple(x.copy() for x in self.state(k))
        state[0][i], state[1][i], state[2][i] = q, v, a
        return state

    def trial(self, k: int, i: int, q: float, v: float, a: float) -> float:
        """Time of the two segments around waypoint k with joint i passing it at (q, v, a)."""
        here = self.with_state(k, i, q, v, a)
        return self.estimate(k - 1, self.state(k - 1), here) + self.estimate(k, here, self.state(k + 1))

    def line(self, k: int, i: int, line: str) -> tuple[float, float, float, Callable[[float], tuple[float, ...]]]:
        """The interval of a line search, its parameter now and the map from its parameter to (q, v, a).

        A passing state must let both segments keep their limits: |a| <= a_max and
        |v| + a^2 / (2 j_max) <= v_max (the velocity it reaches when a returns to 0).
        Either sign is allowed: a joint may pass a waypoint it reverses at in motion, overshooting it.
        Its position stays within `allowed` of the waypoint (less `MARGIN`, room for rounding).
        """
        vel, acc, jerk = (c[k, i] for c in self.caps)
        q, v, a = (x[i] for x in self.state(k))
        if line == "q":
            w, off = self.base.waypoints[k, i], self.allowed[k, i] * (1.0 - MARGIN)  # inside, after rounding
            return w - off, w + off, q, lambda x: (x, v, a)
        if line == "v":
            reach = max(vel - a * a / (2.0 * jerk), 0.0)
            return -reach, reach, v, lambda x: (q, x, a)
        reach = min(acc, float(np.sqrt(2.0 * jerk * max(vel - abs(v), 0.0))))
        return -reach, reach, a, lambda x: (q, v, x)

    def improve(self, k: int, i: int, line: str) -> bool:
        """Line-search one coordinate (a grid, then refinement around its best point or, with none better,
        around where it is); keep a gain."""
        low, high, now, point = self.line(k, i, line)
        current = float(self.time[k - 1] + self.time[k])
        best_time, best_x = current - EPS, None
        tried: set[float] = set()

        def consider(x: float) -> None:
            nonlocal best_time, best_x
            x = float(min(max(x, low), high))
            if x not in tried:
                tried.add(x)
                time = self.trial(k, i, *point(x))
                if time < best_time:
                    best_time, best_x = time, x

        for x in np.linspace(low, high, GRID):
            consider(x)
        step = (high - low) / (GRID - 1)
        for _ in range(REFINE):
            step /= 3.0
            centre = now if best_x is None else best_x
            consider(centre - step)
            consider(centre + step)
        return best_x is not None and self.accept(k, i, *point(best_x), current)

    def accept(self, k: int, i: int, q: float, v: float, a: float, current: float) -> bool:
        """Rebuild the two segments around waypoint k with the new state; keep them if they are shorter."""
        here = self.with_state(k, i, q, v, a)
        t0, p0, o0 = self.build(k - 1, self.state(k - 1), here)
        t1, p1, o1 = self.build(k, here, self.state(k + 1))
        if not t0 + t1 < current - EPS:
            return False
        self.q[k], self.v[k], self.a[k] = here
        self.time[k - 1], self.time[k] = t0, t1
        self.pieces[k - 1], self.pieces[k] = p0, p1
        self.own[k - 1], self.own[k] = o0, o1
        return True

    def motions(self) -> Motions:
        """The chosen segments as exact motions, one after the other."""
        rest = point_to_point_motions(self.base)
        t = np.array([rest.t[k] if p is None else p.t for k, p in enumerate(self.pieces)]).reshape(rest.t.shape)
        j = np.array([rest.j[k] if p is None else p.j for k, p in enumerate(self.pieces)]).reshape(rest.j.shape)
        start = np.concatenate([[0.0], np.cumsum(self.time)[:-1]]) if len(self.time) else np.zeros(0)
        return Motions(start, self.time.copy(), self.q[:-1].copy(), self.v[:-1], self.a[:-1], t, j)


def plan_through(
    base: Trajectory,
    limits: SegmentLimits,
    position_limits: tuple[np.ndarray, np.ndarray],
    accept: Callable[[State], bool] | None = None,
    allowed: np.ndarray | None = None,
) -> ContinuousTrajectory:
    """The fastest motion the search finds that passes exactly through `base`'s waypoints, at rest at both ends.

    `base` is the point-to-point trajectory it starts from and is never slower than;
    `accept`, if given, must approve every segment motion (the torque check). With `allowed`
    (n_points, n_joints) rad, the search then also moves each passing position within it of its
    waypoint: a zone plan whose segments follow each other.
    """
    waypoints = base.waypoints
    search = PassingSearch(SegmentSolver(waypoints, limits, position_limits, accept), base)
    search.run()
    if allowed is not None:
        search.allowed = allowed
        search.run()
    motions = search.motions()
    return ContinuousTrajectory(
        joint_names=base.joint_names,
        waypoints=waypoints,
        limits=limits,
        blend="through" if allowed is None else "zone",
        motions=motions,
        waypoint_times=np.concatenate([[0.0], np.cumsum(motions.duration)]),
        tolerance=np.zeros_like(waypoints) if allowed is None else allowed,
    )


def plan_continuous(
    waypoints: np.ndarray,
    limits: SegmentLimits,
    joint_names: tuple[str, ...],
    position_limits: tuple[np.ndarray, np.ndarray] | None = None,
    blend: str = "through",
    zone: Zone | None = None,
    base: Trajectory | None = None,
    accept: Callable[[State], bool] | None = None,
) -> ContinuousTrajectory:
    """A continuous trajectory through `waypoints` (n_points, n_joints) under per-segment `limits`.

    `blend` is "through" (exact passage) or "zone" (within `zone`: the faster of corners rounded
    rest-to-rest and the through search carried on with passing positions free within the zone); `base` defaults to
    the proposed point-to-point trajectory, which the result is never slower than.
    """
    from ptp_tui.zone import plan_zone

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
        return plan_through(base, limits, bounds, accept)
    shifted = plan_through(base, limits, bounds, accept, zone.allowed(waypoints))
    rounded = plan_zone(base, limits, bounds, zone, accept)
    return rounded if rounded.total_time < shifted.total_time else shifted


def plan_on_robot(robot: Robot, positions: np.ndarray, limits: SegmentLimits, blend: str, zone: Zone | None) -> ContinuousTrajectory:
    """A continuous trajectory on `robot`: inside its position limits and, if it has a model, its rated torque.

    With a dynamic model the search starts from the torque-safe point-to-point
    trajectory, plans each segment under the limits that one slowed it to, and accepts
    only segments within a share (`TORQUE_SHARES`) of rated torque. The result is then
    confirmed with verification's own samples and torque model (`torque_safe.torque_use`):
    if any sample exceeds rated torque the search runs again at the next, smaller share, and
    if none passes, the torque-safe point-to-point motion (which passed that check) is kept.
    """
    base = plan(positions, limits, robot.joint_names, "proposed")
    if not (robot.has_dynamics and all(j.rated_torque is not None for j in robot.joints)):
        return plan_continuous(positions, limits, robot.joint_names, robot.position_limits, blend, zone, base)
    from ptp_tui.torque_safe import torque_safe, torque_use

    safe = torque_safe(robot, base, limits)
    limits = SegmentLimits(*(x * safe.factors[:, i : i + 1] for i, x in enumerate(limits.quantities())))
    rated = np.array([j.rated_torque for j in robot.joints])
    for share in TORQUE_SHARES:
        accept = torque_within(robot, share)
        traj = plan_continuous(positions, limits, robot.joint_names, robot.position_limits, blend, zone, safe.trajectory, accept)
        if np.all(torque_use(robot, traj, rated) <= 1.0 + TOLERANCE):
            return traj
    return plan_continuous(positions, limits, robot.joint_names, robot.position_limits, blend, zone, safe.trajectory,
                           lambda state: False)


def torque_within(robot: Robot, share: float) -> Callable[[State], bool]:
    """A check that every joint's inverse-dynamics torque (with friction) stays within `share` of rated torque."""
    from ptp_tui.verify import joint_torques

    allowed = share * np.array([j.rated_torque for j in robot.joints])

    def accept(state: State) -> bool:
        return bool(np.all(np.abs(joint_torques(robot, state)) <= allowed))

    return accept
