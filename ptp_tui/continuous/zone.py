"""Zone blending: corner rounding within a tolerance, the way industrial controllers blend moves.

Every segment is a rest-to-rest motion (the faster of the paper's point-to-point one and
ruckig's synchronised one). The next segment starts before the previous one ends, by an
overlap chosen per corner, and the motion is the sum of the two while both run, so
position, velocity and acceleration stay continuous. At each corner the largest overlap
is kept, out of a fixed ladder of `LEVELS` steps up to half the shorter of its two
segments, for which the summed motion keeps every limit (exact extremes of the
piecewise constant-jerk sum) and passes within the tolerance of the waypoint (closest
of `SAMPLES` fixed instants). Half a segment at most means no three segments ever run at
once, so corners are independent; and since the ladder and the instants do not depend
on the tolerance, a larger tolerance can only allow more overlap: never a slower motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ptp_tui.continuous.motion import ContinuousTrajectory, Motions, peaks
from ptp_tui.continuous.through import PassingSearch, SegmentSolver
from ptp_tui.continuous.usage import Usage, approved
from ptp_tui.errors import PtpError
from ptp_tui.planner import SegmentLimits, State, Trajectory

LEVELS = 64  # overlap steps per corner, each 1/LEVELS of half the shorter segment
SAMPLES = 65  # instants across the overlap where the closest approach is looked for
COINCIDE = 1e-8  # s: phase boundaries of two blended motions closer than this count as simultaneous


@dataclass(frozen=True)
class Zone:
    """The deviation allowed at every intermediate waypoint: per joint in rad, or a fraction of the segment.

    A fraction f allows, at every joint, f times the larger joint displacement of the
    shorter of the corner's two segments (f = 0.1: a tenth of the way).
    """

    radians: tuple[float, ...] | None = None  # one per joint (or one for all)
    fraction: float | None = None

    def __post_init__(self) -> None:
        if (self.radians is None) == (self.fraction is None):
            raise PtpError("a zone is either radians per joint or a fraction of the segment")
        values = self.radians if self.radians is not None else (self.fraction,)
        if not all(np.isfinite(x) and x >= 0.0 for x in values):
            raise PtpError(f"zone tolerance must be finite and at least 0, got {', '.join(map(str, values))}")

    def allowed(self, waypoints: np.ndarray) -> np.ndarray:
        """Allowed deviation at every waypoint and joint, (n_points, n_joints); zero at both ends."""
        n_points, n_j = waypoints.shape
        out = np.zeros((n_points, n_j))
        if n_points < 3:
            return out
        if self.radians is not None:
            if len(self.radians) not in (1, n_j):
                raise PtpError(f"zone tolerance: give one value or one per joint ({n_j}), got {len(self.radians)}")
            out[1:-1] = np.broadcast_to(np.array(self.radians, float), (n_points - 2, n_j))
            return out
        size = np.abs(np.diff(waypoints, axis=0)).max(axis=1)
        out[1:-1] = (self.fraction * np.minimum(size[:-1], size[1:]))[:, None]
        return out

    def describe(self) -> str:
        if self.fraction is not None:
            return f"{self.fraction:.4g} of the segment"
        return ", ".join(f"{x:.4g}" for x in self.radians) + " rad"


def parse_zone(text: str) -> Zone:
    """A zone from the command line: `0.01` (rad, every joint), `0.01,0.02,...` (per joint) or `10%` (of the segment)."""
    text = text.strip()
    try:
        if text.endswith("%"):
            return Zone(fraction=float(text[:-1]) / 100.0)
        return Zone(radians=tuple(float(x) for x in text.split(",")))
    except ValueError:
        raise PtpError(
            f"zone tolerance {text!r}: give rad for every joint (0.01), one per joint (0.01,0.02,...) "
            "or a percentage of the segment (10%)"
        ) from None


def plan_zone(
    base: Trajectory,
    limits: SegmentLimits,
    position_limits: tuple[np.ndarray, np.ndarray],
    zone: Zone,
    usage: Usage | None = None,
) -> ContinuousTrajectory:
    """Blend the corners of `base`'s waypoints within `zone`, each segment rest-to-rest, the overlaps summed."""
    waypoints = base.waypoints
    allowed = zone.allowed(waypoints)
    rest = PassingSearch(SegmentSolver(waypoints, limits, position_limits, usage), base).motions()
    overlap, passing = np.zeros(base.n_segments + 1), np.zeros(base.n_segments + 1)
    for k in range(1, base.n_segments):
        overlap[k], passing[k] = corner(rest, k, limits, position_limits, allowed[k], usage)
    starts = np.concatenate([[0.0], np.cumsum(rest.duration[:-1] - overlap[1:-1])]) if base.n_segments else np.zeros(0)
    motions = Motions(starts, rest.duration, rest.p0, rest.v0, rest.a0, rest.t, rest.j)
    times = np.concatenate([[0.0], starts[1:] + passing[1:-1], motions.end[-1:]]) if base.n_segments else np.zeros(1)
    return ContinuousTrajectory(
        joint_names=base.joint_names,
        waypoints=waypoints,
        limits=limits,
        blend="zone",
        motions=motions,
        waypoint_times=times,
        tolerance=allowed,
    )


def corner(
    rest: Motions,
    k: int,
    limits: SegmentLimits,
    position_limits: tuple[np.ndarray, np.ndarray],
    allowed: np.ndarray,
    usage: Usage | None,
) -> tuple[float, float]:
    """The overlap of segments k-1 and k, and the passing time after segment k's start.

    The largest overlap on the ladder whose summed motion keeps every limit, passes
    within `allowed` and (if given) passes `usage` (see `approved`); no overlap if none is.
    """
    half = 0.5 * min(rest.duration[k - 1], rest.duration[k])
    overlaps = half * np.arange(LEVELS, 0, -1) / LEVELS
    cap = tuple(np.minimum(x[k - 1], x[k]) for x in limits.quantities())
    fits = window_peaks(rest, k, overlaps).within(cap, *position_limits).all(axis=-1)
    overlaps = overlaps[fits & ~coincident(rest, k, overlaps)]
    if not overlaps.size:
        return 0.0, 0.0
    fractions = np.linspace(0.0, 1.0, SAMPLES)
    tau = overlaps[:, None] * fractions
    state = blend_state(rest, k, np.repeat(overlaps, SAMPLES), tau.ravel())
    miss = np.abs(state.q - rest.p0[k]).reshape(overlaps.size, SAMPLES, -1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = np.where(miss == 0.0, 0.0, miss / allowed).max(axis=2)
    closest = ratio.argmin(axis=1)
    for i in np.flatnonzero(ratio[np.arange(overlaps.size), closest] <= 1.0):
        o = overlaps[i]
        if approved(usage, lambda count, _: (blend_state(rest, k, np.full(count, o), np.linspace(0.0, o, count)), np.zeros(1, int)))[0]:
            return float(o), float(tau[i, closest[i]])
    return 0.0, 0.0


def blend_state(rest: Motions, k: int, overlap: np.ndarray, tau: np.ndarray) -> State:
    """State of the blend of segments k-1 and k overlapping by `overlap`, at `tau` after segment k's start."""
    before = rest.at(k - 1, rest.duration[k - 1] - overlap + tau)
    after = rest.at(k, tau)
    return State(before[0] + after[0] - rest.p0[k], *(b + a for b, a in zip(before[1:], after[1:])))


def coincident(rest: Motions, k: int, overlaps: np.ndarray) -> np.ndarray:
    """Per overlap, whether a joint that moves in both segments changes jerk in both at once (within `COINCIDE`).

    There two large jerks can cancel: the sum is then exact only to (jerk x rounding of
    the time), which nothing in the summed motion would show; such overlaps are skipped.
    """
    starts = rest.phase_states[0]
    shift = (rest.duration[k - 1] - overlaps)[:, None, None]
    tail = starts[k - 1] - shift  # motion k-1's boundaries in motion k's time, (n_o, n_j, 8)
    inside = (tail > -COINCIDE) & (tail < overlaps[:, None, None] + COINCIDE)
    close = np.abs(tail[..., :, None] - starts[k][None, :, None, :]).min(axis=-1) < COINCIDE
    moves = (np.abs(rest.j[k - 1]).max(axis=-1) > 0) & (np.abs(rest.j[k]).max(axis=-1) > 0)
    return (inside & close & moves[None, :, None]).any(axis=(1, 2))


def window_peaks(rest: Motions, k: int, overlaps: np.ndarray):
    """Exact extremes of the summed motion over each overlap, per overlap and joint.

    Inside an overlap the sum has constant jerk between the phase boundaries of both
    motions; those pieces are built per joint and handed to `peaks`.
    """
    starts = rest.phase_states[0]
    t0 = rest.duration[k - 1]
    n_o, n_j = overlaps.size, starts.shape[1]
    shift = np.broadcast_to(t0 - overlaps[:, None, None], (n_o, n_j, 1))  # motion k-1's time at motion k's start
    cuts = np.concatenate(
        [np.broadcast_to(starts[k - 1], (n_o, n_j, starts.shape[2])), shift + starts[k], shift, np.full_like(shift, t0)],
        axis=-1,
    )
    cuts = np.sort(np.clip(cuts, shift, t0), axis=-1)  # motion k-1's time, within the overlap
    left, width = cuts[..., :-1], np.diff(cuts, axis=-1)
    mid = left + 0.5 * width
    flat = n_o * (cuts.shape[-1] - 1)

    def summed(tau: np.ndarray) -> tuple[np.ndarray, ...]:
        """Sum of both motions at motion k-1 times tau (n_o, n_j, m), as arrays of that shape."""
        tau_t = tau.transpose(0, 2, 1).reshape(flat, n_j)
        shift_t = np.repeat(shift[:, 0, 0], tau.shape[-1])[:, None]
        one = rest.at(k - 1, tau_t)
        two = rest.at(k, tau_t - shift_t)
        out = [one[0] + two[0] - rest.p0[k], *(a + b for a, b in zip(one[1:], two[1:]))]
        return tuple(x.reshape(n_o, tau.shape[-1], n_j).transpose(0, 2, 1) for x in out)

    p, v, a, _ = summed(left)
    jerk = summed(mid)[3]
    return peaks(p, v, a, width, jerk)
