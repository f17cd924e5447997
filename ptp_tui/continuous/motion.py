"""Exact continuous motions: per segment and joint, a start state and 7 phases of constant jerk.

`Motions` holds them as plain arrays, `peaks` finds their exact extremes in closed form and
`ContinuousTrajectory` evaluates a planned sequence of them (segments in turn, or overlapping
in zone blending) at any time. Robot-free, like `ptp_tui.planner`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ptp_tui.planner import SegmentLimits, State, Trajectory
from ptp_tui.profile import plan_profiles

PHASES = 7
SNAP = 1e-14  # relative to the absolute time: closer than this to a phase boundary is on it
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
    def zeros(self) -> list[np.ndarray]:
        """`velocity_zeros` of every phase, each (n_seg, n_joints, 7): where a joint's velocity changes sign."""
        _, _, v, a = self.phase_states
        return velocity_zeros(v[..., :-1], a[..., :-1], self.t, self.j)

    def peaks(self) -> Peaks:
        """Exact extremes of every segment's motion, per segment and joint."""
        _, p, v, a = self.phase_states
        return peaks(p[..., :-1], v[..., :-1], a[..., :-1], self.t, self.j, self.zeros)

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

        rows = index if one else index[:, None]  # the motion of each time, against (n, n_joints)
        joints = np.arange(self.p0.shape[1])
        tau = np.clip(tau, 0.0, np.reshape(self.duration[index], (-1, 1)))
        bounds = self.phase_states[0][index][..., 1:]
        snap = np.reshape(SNAP * (1.0 + np.abs(self.end[index])), (-1, 1, 1))
        after = tau[..., None] > bounds + snap if left else tau[..., None] >= bounds - snap
        pick = after.sum(axis=-1)  # 0..6 inside a phase, 7 after the joint's last one, (n, n_joints)

        def take(x: np.ndarray) -> np.ndarray:
            return x[rows, joints, pick]

        t, j = self.padded
        dt = np.clip(tau - take(self.phase_states[0]), 0.0, take(t))
        jerk, acc, vel = take(j), take(self.phase_states[3]), take(self.phase_states[2])
        q = take(self.phase_states[1]) + dt * (vel + dt * (acc / 2.0 + dt * jerk / 6.0))
        return q, vel + dt * (acc + dt * jerk / 2.0), acc + dt * jerk, jerk


def integrate(p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, t: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, ...]:
    """Phase start times and states (…, m + 1) of constant-jerk phases `t`, `j` (…, m) from (p0, v0, a0).

    Each state is the previous one plus its phase's change, summed in phase order (a cumulative
    sum per quantity: the same rounding as stepping through the phases one by one).
    """

    def run(first: np.ndarray, steps: np.ndarray) -> np.ndarray:
        out = np.empty(steps.shape[:-1] + (steps.shape[-1] + 1,))
        out[..., 0], out[..., 1:] = first, steps
        return np.cumsum(out, axis=-1, out=out)

    times = run(np.zeros(t.shape[:-1]), t)
    a = run(a0, t * j)
    v = run(v0, t * (a[..., :-1] + t * j / 2.0))
    p = run(p0, t * (v[..., :-1] + t * (a[..., :-1] / 2.0 + t * j / 6.0)))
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


def peaks(
    p: np.ndarray, v: np.ndarray, a: np.ndarray, t: np.ndarray, j: np.ndarray, zeros: list[np.ndarray] | None = None
) -> Peaks:
    """Exact extremes over phases (…, m) given each phase's start state, duration and jerk.

    |a| peaks at phase ends; |v| also where a crosses zero inside a phase; q also where
    v crosses zero inside a phase (roots of a quadratic; `velocity_zeros` of these phases, if known).
    """
    live = t > 0.0

    def state(h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return p + h * (v + h * (a / 2.0 + h * j / 6.0)), v + h * (a + h * j / 2.0)

    q_end, v_end = state(t)
    a_end = a + j * t
    with np.errstate(divide="ignore", invalid="ignore"):
        turn = np.where(j != 0.0, -a / j, -1.0)
    inside = live & (turn > 0.0) & (turn < t)
    v_turn = np.where(inside, np.abs(state(np.where(inside, turn, 0.0))[1]), 0.0)
    qs = [p, np.where(live, q_end, p)]
    for r in velocity_zeros(v, a, t, j) if zeros is None else zeros:
        ok = ~np.isnan(r)
        qs.append(np.where(ok, state(np.where(ok, r, 0.0))[0], p))
    q_all = np.stack(qs, axis=-1)
    return Peaks(
        velocity=np.maximum.reduce([np.abs(v), np.where(live, np.abs(v_end), 0.0), v_turn]).max(axis=-1),
        acceleration=np.maximum(np.abs(a), np.where(live, np.abs(a_end), 0.0)).max(axis=-1),
        jerk=np.where(live, np.abs(j), 0.0).max(axis=-1),
        low=q_all.min(axis=(-1, -2)),
        high=q_all.max(axis=(-1, -2)),
    )


def velocity_zeros(v: np.ndarray, a: np.ndarray, t: np.ndarray, j: np.ndarray) -> list[np.ndarray]:
    """Both times inside each phase (0 < h < t) where its velocity v + a h + j h^2 / 2 is zero; nan where none.

    There the velocity's sign changes, and with it the sign of a joint's Coulomb friction. The roots are
    taken in the form without cancellation (q = -(a + sign(a) root) / 2, roots 2 q / j and v / q), so a
    jerk of rounding noise (1e-15) beside a real acceleration gives the linear root, not one 0.01 s off.
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # inf: a root far outside the phase
        disc = a * a - 2.0 * j * v
        root = np.sqrt(np.maximum(disc, 0.0))
        q = -0.5 * (a + np.where(a >= 0.0, root, -root))
        roots = [2.0 * q / j, v / q]  # inf or nan where j or q is zero: no root there
    return [np.where((t > 0.0) & (disc >= 0.0) & (r > 0.0) & (r < t), r, np.nan) for r in roots]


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

    def velocity_zero_times(self) -> np.ndarray:
        """Absolute times where some joint's velocity passes zero between phase boundaries, sorted, unique.

        Between consecutive `phase_times` every joint's motion (a sum of motions while they
        overlap) has constant jerk, so its velocity is a quadratic in time, solved from its middle.
        """
        bounds = self.phase_times()
        width = np.diff(bounds)
        mid = self.evaluate(bounds[:-1] + 0.5 * width)
        half = (0.5 * width)[:, None]
        v0 = mid.qd - half * (mid.qdd - half * mid.qddd / 2.0)  # back from the middle to the interval's start
        zeros = velocity_zeros(v0, mid.qdd - half * mid.qddd, np.broadcast_to(2.0 * half, v0.shape), mid.qddd)
        times = np.concatenate([(bounds[:-1, None] + r)[~np.isnan(r)] for r in zeros])
        return np.unique(times)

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
