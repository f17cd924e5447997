"""Through blending: the motion passes exactly through every waypoint with a chosen velocity and acceleration.

A joint passes at rest where it stands still on either side, at zero velocity but a free
turnaround acceleration where it reverses, and with both free where it carries on. A
segment between two passing states is the time-optimal, time-synchronised jerk-limited
motion that ruckig computes; one at rest at both ends is `rest_motions`. The passing
states are chosen by a deterministic local search that starts from the paper's
point-to-point trajectory and accepts only changes that shorten the total time, so it is
never slower than point-to-point.

ruckig plans against limits shrunk by `MARGIN`; its result is then corrected (the jerks
by a minimum-norm change) so that each segment ends exactly on its waypoint and state,
and every candidate segment is checked against the real limits and the position limits
in closed form before it is accepted.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ptp_tui.continuous.motion import ContinuousTrajectory, Motions, integrate, point_to_point_motions, rest_motions
from ptp_tui.continuous.usage import Usage, approved, segment_samples
from ptp_tui.planner import SegmentLimits, Trajectory

MARGIN = 1e-8  # relative: ruckig plans inside the limits by this much, room for the exactness correction
EPS = 1e-12  # s: smallest change of time the search counts as a gain
SLIVER = 1e-9  # s: a ruckig phase shorter than this is folded into the joint's longest phase
GRID = 9  # candidates per line search, before refinement
REFINE = 4  # refinement rounds around the best candidate of a line search
SWEEPS = 12  # most passes of the search over all waypoints
SLACK = 1e-6  # relative: a joint's own minimum time, as a lower bound on a segment, is taken this much smaller

PassingState = tuple[list[float], list[float], list[float]]  # position, velocity, acceleration per joint (ruckig's input)
Segment = tuple[int, PassingState, PassingState]  # a segment's index and the states it runs between


@dataclass(frozen=True)
class Piece:
    """One segment's exact motion from its start state: a `Motions` of one segment, starting at 0."""

    motion: Motions

    @classmethod
    def of(cls, motions: Motions, k: int) -> Piece:
        """Segment k of `motions`, on its own."""
        one = slice(k, k + 1)
        m = motions
        return cls(Motions(np.zeros(1), m.duration[one], m.p0[one], m.v0[one], m.a0[one], m.t[one], m.j[one]))

    @property
    def duration(self) -> float:
        return float(self.motion.duration[0])


class SegmentSolver:
    """Time-optimal synchronised jerk-limited motions of single segments between passing states (ruckig).

    `duration` is cheap and used by the search; `pieces` also corrects the motions to end
    exactly on their targets and checks them against the real limits, the position limits and `usage`.
    """

    def __init__(
        self,
        waypoints: np.ndarray,
        limits: SegmentLimits,
        position_limits: tuple[np.ndarray, np.ndarray],
        usage: Usage | None = None,
    ):
        import ruckig

        self.ruckig = ruckig
        self.limits = limits
        self.low, self.high = position_limits
        self.usage = usage
        n_j = waypoints.shape[1]
        self.otg, self.out = ruckig.Ruckig(n_j), ruckig.Trajectory(n_j)
        self.inputs = [ruckig.InputParameter(n_j) for _ in range(2)]  # even and odd segments: a search alternates them
        self.limited = [-1, -1]  # the segment whose limits each input holds
        self.planning_limits = tuple(x * (1.0 - MARGIN) for x in limits.quantities())
        self.planning = [x.tolist() for x in self.planning_limits]

    def solve(self, k: int, start: PassingState, end: PassingState) -> bool:
        """Run ruckig on segment k between the states; False where it finds no motion without braking."""
        inp = self.inputs[k % 2]
        inp.current_position, inp.current_velocity, inp.current_acceleration = start
        inp.target_position, inp.target_velocity, inp.target_acceleration = end
        if self.limited[k % 2] != k:  # the limits are set once for the many trials of a segment
            inp.max_velocity, inp.max_acceleration, inp.max_jerk = (x[k] for x in self.planning)
            self.limited[k % 2] = k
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

    def pieces(self, segments: list[Segment]) -> tuple[Motions, np.ndarray] | None:
        """The exact, checked motions of the segments (one `Motions`, each from 0) and their joints' own
        minimum durations (n, n_joints); None if any breaks a limit or fails the usage check.

        All are checked at once, each on its own motion: one look costs about what one segment's does.
        """
        solved = []
        for k, start, end in segments:
            if not self.solve(k, start, end):
                return None
            profiles = self.out.profiles[0]
            phases = [np.array([p.t for p in profiles]), np.array([p.j for p in profiles])]
            solved.append((self.out.duration, *phases, self.own_durations()))
        duration, t, j, own = (np.array(x) for x in zip(*solved))
        t = without_slivers(t.reshape(-1, t.shape[-1])).reshape(t.shape)
        start, end = (tuple(np.array(x) for x in zip(*states)) for states in zip(*(s[1:] for s in segments)))
        motions = exact_motion(start, duration, t, j, end)
        if motions is None:
            return None
        rows = np.array([k for k, _, _ in segments])
        if not motions.peaks().within(tuple(x[rows] for x in self.limits.quantities()), self.low, self.high).all():
            return None
        checked = approved(self.usage, lambda count, which: segment_samples(motions, count, which), len(rows))
        return (motions, own) if checked.all() else None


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


def exact_motion(start: PassingState, duration: np.ndarray, t: np.ndarray, j: np.ndarray, target: PassingState) -> Motions | None:
    """The motions of phases `t` (n, n_joints, 7) from `start` (each (n, n_joints)) with jerks `j` changed as little
    as possible (least squares) so that each ends exactly on `target`, one after the other from 0.

    With the phase durations fixed, the end position, velocity and acceleration are
    linear in the jerks; the minimum-norm change that removes ruckig's residual (up to
    about 1e-8 rad) is solved per joint. None if no change of jerks reaches the target
    within 1e-12 of (1 + its size).
    """
    rows = t.reshape(-1, t.shape[-1])  # a row per segment and joint
    first, last = ([x.reshape(-1) for x in states] for states in (start, target))
    _, p, v, a = integrate(*first, rows, j.reshape(rows.shape))
    residual = np.stack([last[0] - p[:, -1], last[1] - v[:, -1], last[2] - a[:, -1]], axis=1)
    remaining = rows.sum(axis=1, keepdims=True) - np.cumsum(rows, axis=1)
    m = np.stack([rows**3 / 6.0 + rows**2 * remaining / 2.0 + rows * remaining**2 / 2.0, rows**2 / 2.0 + rows * remaining, rows],
                 axis=1)
    norm = np.linalg.norm(m, axis=2)
    norm = np.where(norm > 0.0, norm, 1.0)
    fixed = j.reshape(rows.shape) + np.einsum("nkr,nr->nk", np.linalg.pinv(m / norm[:, :, None]), residual / norm)
    motion = Motions(np.zeros(len(duration)), duration, *start, t, fixed.reshape(t.shape))
    _, p, v, a = motion.phase_states
    miss = np.abs(np.stack([target[0] - p[..., -1], target[1] - v[..., -1], target[2] - a[..., -1]], axis=-1))
    size = 1.0 + np.abs(np.stack(target, axis=-1))
    return motion if np.all(miss <= 1e-12 * size) else None


def at_rest(*states: list[float]) -> bool:
    """True where every given velocity and acceleration is zero."""
    return not any(any(x) for x in states)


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
        self.waypoints = base.waypoints.tolist()
        self.states = [(q.tolist(), v.tolist(), a.tolist()) for q, v, a in zip(self.q, self.v, self.a)]  # as ruckig takes them
        # the limits a passing state must respect: those of both segments it joins
        self.caps = [np.vstack([x[:1], np.minimum(x[:-1], x[1:]), x[-1:]]) for x in solver.planning_limits]
        rest, self.rest_own = rest_motions(base.waypoints, solver.limits)
        self.rest: list[tuple[float, Piece | None]] = [(float(base.durations[k]), None) for k in range(n_seg)]
        alone = Motions(np.zeros(n_seg), rest.duration, rest.p0, rest.v0, rest.a0, rest.t, rest.j)  # each from 0
        faster = np.flatnonzero(rest.duration < base.durations - EPS)
        passed = approved(solver.usage, lambda count, which: segment_samples(alone, count, faster[which]), faster.size)
        for k in faster[passed]:
            self.rest[k] = (float(rest.duration[k]), Piece.of(rest, k))
        self.time = np.array([time for time, _ in self.rest])
        self.pieces: list[Piece | None] = [piece for _, piece in self.rest]  # None: the point-to-point motion
        self.own = self.rest_own.copy()  # each joint's own minimum duration per segment
        self.changes = np.zeros(n_seg + 1, int)  # per waypoint, how often its passing state changed
        self.searched: dict[tuple[int, int, str], tuple[int, ...]] = {}  # per line, `changes` around it when searched

    def state(self, k: int) -> PassingState:
        """The state waypoint k is passed with."""
        return self.states[k]

    def at_rest(self, k: int, start: PassingState, end: PassingState) -> bool:
        """Whether segment k runs from rest at its waypoint to rest at the next (the rest or point-to-point motion)."""
        w = self.waypoints
        return at_rest(*start[1:], *end[1:]) and start[0] == w[k] and end[0] == w[k + 1]

    def estimate(self, k: int, start: PassingState, end: PassingState) -> float:
        """Duration of segment k between the states, as `build` makes it when every check passes."""
        return self.rest[k][0] if self.at_rest(k, start, end) else self.solver.duration(k, start, end)

    def build(self, segments: list[Segment]) -> list[tuple[float, Piece | None, np.ndarray]] | None:
        """Duration, exact motion (None: the point-to-point one) and joints' own minimum durations of each segment;
        None if a motion between (not all rest) states fails the checks. The moving ones are checked at once."""
        moving = [s for s in segments if not self.at_rest(*s)]
        solved = self.solver.pieces(moving) if moving else None
        if moving and solved is None:
            return None
        built, n = [], 0
        for k, start, end in segments:
            if self.at_rest(k, start, end):
                built.append((*self.rest[k], self.rest_own[k]))
            else:
                motions, own = solved
                built.append((float(motions.duration[n]), Piece.of(motions, n), own[n]))
                n += 1
        return built

    def run(self) -> None:
        """Sweep over every free (waypoint, joint) that bounds a segment next to it, until a sweep changes nothing.

        A line searched before (in this run or an earlier one) is searched again only once a
        state it depends on (at its waypoint or either neighbour) has changed, since it would
        find the same point.
        """
        free = [(int(k), int(i)) for k, i in np.argwhere(self.free)]
        changes, searched = self.changes, self.searched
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
        state = tuple(list(x) for x in self.state(k))
        state[0][i], state[1][i], state[2][i] = q, v, a
        return state

    def trial(
        self, k: int, i: int, q: float, v: float, a: float, beat: float = np.inf, floors: tuple[float, float] = (0.0, 0.0)
    ) -> float:
        """Time of the two segments around waypoint k with joint i passing it at (q, v, a); inf where it cannot beat `beat`.

        Segments k-1 and k take at least `floors` (see `floors`): the one with the lower floor is solved
        first, and if it with the other's floor already reaches `beat`, the other is not solved.
        """
        here = self.with_state(k, i, q, v, a)
        segments = ((k - 1, self.state(k - 1), here), (k, here, self.state(k + 1)))
        first = 1 if floors[0] > floors[1] else 0
        time = self.estimate(*segments[first])
        if time + floors[1 - first] >= beat:
            return np.inf
        return time + self.estimate(*segments[1 - first])

    def floors(self, k: int, i: int) -> tuple[float, float]:
        """Lower bounds on segments k-1 and k whatever joint i's state at waypoint k: every other joint's own minimum
        time, which that state does not change (less `SLACK`, for the rest motions' and ruckig's own rounding)."""
        return tuple(float(np.delete(self.own[s], i).max(initial=0.0)) * (1.0 - SLACK) for s in (k - 1, k))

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
        floors = self.floors(k, i)
        tried = {float(now)}  # where it is: the current time, which cannot gain

        def consider(x: float) -> None:
            nonlocal best_time, best_x
            x = float(min(max(x, low), high))
            if x not in tried:
                tried.add(x)
                time = self.trial(k, i, *point(x), best_time, floors)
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
        built = self.build([(k - 1, self.state(k - 1), here), (k, here, self.state(k + 1))])
        if built is None:
            return False
        (t0, p0, o0), (t1, p1, o1) = built
        if not t0 + t1 < current - EPS:
            return False
        self.q[k], self.v[k], self.a[k] = here
        self.states[k] = here
        self.time[k - 1], self.time[k] = t0, t1
        self.pieces[k - 1], self.pieces[k] = p0, p1
        self.own[k - 1], self.own[k] = o0, o1
        return True

    def motions(self) -> Motions:
        """The chosen segments as exact motions, one after the other."""
        rest = point_to_point_motions(self.base)
        t = np.array([rest.t[k] if p is None else p.motion.t[0] for k, p in enumerate(self.pieces)]).reshape(rest.t.shape)
        j = np.array([rest.j[k] if p is None else p.motion.j[0] for k, p in enumerate(self.pieces)]).reshape(rest.j.shape)
        start = np.concatenate([[0.0], np.cumsum(self.time)[:-1]]) if len(self.time) else np.zeros(0)
        return Motions(start, self.time.copy(), self.q[:-1].copy(), self.v[:-1], self.a[:-1], t, j)


def plan_through(
    base: Trajectory,
    limits: SegmentLimits,
    position_limits: tuple[np.ndarray, np.ndarray],
    usage: Usage | None = None,
    allowed: np.ndarray | None = None,
) -> ContinuousTrajectory:
    """The fastest motion the search finds that passes exactly through `base`'s waypoints, at rest at both ends.

    `base` is the point-to-point trajectory it starts from and is never slower than;
    `usage`, if given, must pass every segment motion (the torque check, see `approved`). With `allowed`
    (n_points, n_joints) rad, the search then also moves each passing position within it of its
    waypoint: a zone plan whose segments follow each other.
    """
    waypoints = base.waypoints
    search = PassingSearch(SegmentSolver(waypoints, limits, position_limits, usage), base)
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
