"""The usage check of candidate motions (the torque check, brought in from above): coarse first, fine near the limit.

Robot-free: a `Usage` maps motion samples to the share of its allowance each one uses.
Many candidate segments are seen at once, each decided on its own samples.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ptp_tui.continuous.motion import Motions
from ptp_tui.planner import State

COARSE = 33  # instants per segment at which a `usage` check (torque) first sees a candidate motion
SAMPLES = 257  # instants per segment at which it sees one whose coarse usage is not clear of the limit
AROUND = 1e-9  # s: the check's samples on both sides of a velocity zero
CLEAR = 0.98  # a coarse usage at most this passes without the fine look (see `approved`)
LOOK = 256  # motions seen at once: a look at every segment of a long path stays a few MB

Usage = Callable[[State], np.ndarray]  # per sample, the largest share of its allowance a motion uses; 1 or less passes
Samples = Callable[[int, np.ndarray], tuple[State, np.ndarray]]  # (count, which motions) -> their samples, each one's first


def approved(usage: Usage | None, samples: Samples, n: int = 1) -> np.ndarray:
    """Per motion (of `n`), whether `usage` passes it, seen at `samples(count, which)`: count instants across it, and more.

    First at `COARSE` instants; a usage clear of the limit (at most `CLEAR`) passes, one over it
    fails, and in between the motion is looked at again at `SAMPLES` instants, which include the
    coarse ones. What is kept is confirmed at verification's samples above this package.
    """
    if usage is None or n == 0:
        return np.ones(n, bool)
    coarse = largest(usage, samples, COARSE, np.arange(n))
    passed = coarse <= CLEAR
    near = np.flatnonzero((coarse > CLEAR) & (coarse <= 1.0))
    if near.size:
        passed[near] = largest(usage, samples, SAMPLES, near) <= 1.0
    return passed


def largest(usage: Usage, samples: Samples, count: int, which: np.ndarray) -> np.ndarray:
    """The largest usage of each motion in `which`, `LOOK` of them seen at once."""
    found = []
    for start in range(0, len(which), LOOK):
        state, first = samples(count, which[start : start + LOOK])
        found.append(np.maximum.reduceat(usage(state), first))
    return np.concatenate(found)


def segment_samples(motions: Motions, count: int, which: np.ndarray) -> tuple[State, np.ndarray]:
    """Segments `which` of `motions` (each starting at 0) at every phase boundary of every joint, both sides of
    every velocity zero (where Coulomb friction changes sign) and `count` instants between (as `np.linspace`
    puts them); and where each segment's samples begin. Each segment's instants are sorted and unique."""
    times = motions.phase_states[0][which]  # (n, n_joints, 8)
    duration = motions.duration[which]
    grid = np.arange(count) * (duration / (count - 1))[:, None]
    grid[:, -1] = duration
    zeros = np.concatenate([(times[..., :-1] + r[which])[~np.isnan(r[which])] for r in motions.zeros])
    owners = [np.nonzero(~np.isnan(r[which]))[0] for r in motions.zeros]
    tau = np.concatenate([grid.ravel(), times.ravel(), zeros - AROUND, zeros + AROUND])
    owner = np.concatenate([np.repeat(np.arange(len(which)), count), np.repeat(np.arange(len(which)), times[0].size),
                            *owners, *owners])
    order = np.lexsort((tau, owner))
    tau, owner = tau[order], owner[order]
    new = np.concatenate([[True], (tau[1:] != tau[:-1]) | (owner[1:] != owner[:-1])])
    tau, owner = np.clip(tau[new], 0.0, duration[owner[new]]), owner[new]
    first = np.flatnonzero(np.concatenate([[True], owner[1:] != owner[:-1]]))
    return State(*motions.at(which[owner], tau)), first
