"""Verification's work split into chunks of whole segments, so a motion of any length is checked in bounded memory.

Each chunk gets exactly the sample times of `verify.check_times` whose owning segment (`segment_at`) it holds:
the times are made from the same expressions on slices of the phase boundaries and the rate grids, so their
union over the chunks is the whole motion's set, bit for bit.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.motion import Motion

CHUNK_TIMES = 50_000  # sample times one chunk aims at (about 20 MB of states, torques and scores for 6 joints)
MAX_SEGMENT_ROWS = 30_000_000  # sample times x joints of one segment, which cannot be split (about 3.5 GB)
PAD = 1e-3  # s: candidate times are made this far beyond a chunk's ends, then kept by their owning segment


@dataclass(frozen=True)
class Chunk:
    """Segments [first, end) of a motion and the check times they own, sorted and unique."""

    first: int
    end: int
    times: np.ndarray


def chunks(
    traj: Motion, rates: tuple[float, ...], per_phase: int, edge: float, times: np.ndarray | None = None,
    size: int | None = None,
) -> Iterator[Chunk]:
    """The check times of `traj` (grids at positive `rates`, `per_phase` points in every phase, both sides of
    every boundary `edge` away, and `times`) chunk by chunk of whole segments, about `size` times each."""
    bounds = traj.phase_times()
    rates = tuple(sorted({r for r in rates if r > 0}))
    given = np.empty(0) if times is None else np.sort(np.clip(np.asarray(times, float), 0.0, traj.total_time))
    wt = traj.waypoint_times
    for first, end in segment_runs(traj, bounds, rates, per_phase, size or CHUNK_TIMES):
        lo = -np.inf if first == 0 else wt[first] - PAD * (1.0 + abs(wt[first]))
        hi = np.inf if end == max(traj.n_segments, 1) else wt[end] + PAD * (1.0 + abs(wt[end]))
        t = _candidates(traj, bounds, rates, per_phase, edge, given, lo, hi)
        seg = traj.segment_at(t)
        yield Chunk(first, end, t[(seg >= first) & (seg < end)])


def segment_runs(
    traj: Motion, bounds: np.ndarray, rates: tuple[float, ...], per_phase: int, size: int
) -> list[tuple[int, int]]:
    """Consecutive segments [first, end) of about `size` check times together; a segment of more than
    MAX_SEGMENT_ROWS rows is refused (one segment is never split)."""
    n_seg = max(traj.n_segments, 1)
    wt = traj.waypoint_times
    phases = np.diff(np.searchsorted(bounds, wt[1:] if traj.n_segments else [traj.total_time], side="right"),
                     prepend=0)
    durations = np.diff(wt) if traj.n_segments else np.zeros(1)
    estimate = durations * sum(rates) + phases * (per_phase + 1) + 1
    rows = estimate * len(traj.joint_names)
    if rows.max() > MAX_SEGMENT_ROWS:
        k = int(rows.argmax())
        raise PtpError(
            f"{traj.method}: segment {k + 1} alone ({durations[k]:.6g} s) takes {rows[k]:.3g} sample rows to check, "
            f"more than {MAX_SEGMENT_ROWS:.0e}; put waypoints between its ends, or skip verification (--no-verify)"
        )
    cuts = np.searchsorted(np.cumsum(estimate), np.arange(size, estimate.sum(), size), side="right")
    edges = np.unique(np.concatenate([[0], np.clip(cuts, 1, n_seg), [n_seg]]))
    return list(zip(edges[:-1].tolist(), edges[1:].tolist()))


def _candidates(
    traj: Motion, bounds: np.ndarray, rates: tuple[float, ...], per_phase: int, edge: float, given: np.ndarray,
    lo: float, hi: float,
) -> np.ndarray:
    """Every check time within [lo, hi] (and some beyond), made exactly as `verify.check_times` makes it."""
    total = traj.total_time
    i0 = max(int(np.searchsorted(bounds, lo)) - 1, 0)
    i1 = min(int(np.searchsorted(bounds, hi, side="right")) + 1, bounds.size)
    b = bounds[i0:i1]
    fractions = np.arange(1, per_phase) / per_phase
    inside = (b[:-1, None] + np.diff(b)[:, None] * fractions).ravel()
    edges = np.concatenate([b - edge, b + edge])
    edges = edges[(edges > 0.0) & (edges < total)]
    grids = [_grid(total, rate, lo, hi) for rate in rates]
    near = given[np.searchsorted(given, lo) : np.searchsorted(given, hi, side="right")]
    phases = [b] if rates else []  # the grids of sample_times carry every boundary
    return np.unique(np.concatenate([*grids, *phases, inside, edges, near]))


def _grid(total: float, rate: float, lo: float, hi: float) -> np.ndarray:
    """The part of `sample_times`' grid at `rate` within [lo, hi]: the same quotients k / rate."""
    last = int(np.floor(total * rate + 1e-9))
    a = max(int(np.floor(lo * rate)) - 1, 0) if np.isfinite(lo) else 0
    b = min(int(np.ceil(hi * rate)) + 1, last) if np.isfinite(hi) else last
    grid = np.arange(a, b + 1) / rate
    return grid[grid <= total]
