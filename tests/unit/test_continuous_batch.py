"""Candidate segments checked together decide each on its own, to the bit (issues 12 and 15).

The through search builds the two segments a passing state touches in one go, and the rest
motions' torque look sees all segments at once: the exactness correction, the limit peaks and
the usage check run on the stack. Held here: each segment's motion and verdict are those it
gets when checked alone.
"""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui.continuous import Motions
from ptp_tui.continuous.through import SegmentSolver
from ptp_tui.continuous.usage import approved, segment_samples
from ptp_tui.limits import segment_limits
from ptp_tui.planner import State
from test_through_optimum import EXAMPLES, ROBOTS, config_of, mixed_paths

UR5E = ROBOTS["ur5e"]


def acceleration_usage(limit: np.ndarray, share: float):
    """A usage that a motion's acceleration decides: its largest |qdd| over `share` of `limit`, per sample."""

    def usage(state: State) -> np.ndarray:
        return (np.abs(state.qdd) / (share * limit)).max(axis=1)

    return usage


def passing_states(rng: np.random.Generator, waypoints: np.ndarray, limits) -> list[tuple]:
    """Random passing states (within 5 % of the limits) at each waypoint, at rest at both ends."""
    v, a, _ = (x[0] for x in limits.quantities())
    states = []
    for k, q in enumerate(waypoints):
        moving = 0 < k < len(waypoints) - 1
        states.append((q, rng.uniform(-0.05, 0.05, q.shape) * v * moving, rng.uniform(-0.05, 0.05, q.shape) * a * moving))
    return states


def arrays(m: Motions) -> list[np.ndarray]:
    return [m.duration, m.p0, m.v0, m.a0, m.t, m.j]


@settings(max_examples=max(5, EXAMPLES // 5), deadline=None)
@given(data=st.data(), seed=st.integers(0, 2**32 - 1), share=st.sampled_from([2.0, 1.01, 0.9]))
def test_segments_checked_together_are_the_segments_checked_alone(data, seed, share):
    """Both segments around each waypoint, as the search builds them: the pair passes where each passes, with the
    bits each gets alone."""
    waypoints = data.draw(mixed_paths(UR5E, 6))
    limits = segment_limits(UR5E, waypoints, config_of(UR5E)).per_segment(len(waypoints) - 1, UR5E.n_joints)
    states = passing_states(np.random.default_rng(seed), waypoints, limits)
    solver = SegmentSolver(waypoints, limits, UR5E.position_limits, acceleration_usage(limits.quantities()[1][0], share))
    segments = [(k, states[k], states[k + 1]) for k in range(len(waypoints) - 1)]
    alone = [solver.pieces([s]) for s in segments]
    for k in range(1, len(segments)):
        together = solver.pieces(segments[k - 1 : k + 1])
        assert (together is not None) == (alone[k - 1] is not None and alone[k] is not None)
        if together is not None:
            for n, (motions, own) in enumerate(alone[k - 1 : k + 1]):
                assert np.array_equal(own[0], together[1][n])
                assert all(np.array_equal(x[0], y[n]) for x, y in zip(arrays(motions), arrays(together[0])))


@settings(max_examples=max(5, EXAMPLES // 5), deadline=None)
@given(seed=st.integers(0, 2**32 - 1), clear=st.floats(0.5, 1.5))
def test_the_usage_check_of_many_motions_is_each_ones_alone(seed, clear):
    rng = np.random.default_rng(seed)
    n = 5
    t = rng.random((n, 3, 7)) * 0.1
    zero = np.zeros((n, 3))
    motions = Motions(np.zeros(n), t.sum(axis=2).max(axis=1), zero, zero, zero, t, rng.normal(size=(n, 3, 7)))
    usage = acceleration_usage(np.full(3, float(np.abs(motions.j).max()) * 0.05), clear)
    together = approved(usage, lambda count, which: segment_samples(motions, count, which), n)
    alone = [approved(usage, lambda count, which, k=k: segment_samples(motions, count, which + k))[0] for k in range(n)]
    assert together.tolist() == alone


def test_a_look_at_more_motions_than_fit_at_once_decides_each_as_alone(monkeypatch):
    """Motions beyond `LOOK` are seen in further looks: the verdicts do not depend on how many are seen at once."""
    import ptp_tui.continuous.usage as usage_module

    rng = np.random.default_rng(3)
    n = 7
    t = rng.random((n, 3, 7)) * 0.1
    zero = np.zeros((n, 3))
    motions = Motions(np.zeros(n), t.sum(axis=2).max(axis=1), zero, zero, zero, t, rng.normal(size=(n, 3, 7)))
    usage = acceleration_usage(np.full(3, float(np.abs(motions.j).max()) * 0.05), 1.0)
    together = approved(usage, lambda count, which: segment_samples(motions, count, which), n)
    monkeypatch.setattr(usage_module, "LOOK", 3)
    assert approved(usage, lambda count, which: segment_samples(motions, count, which), n).tolist() == together.tolist()
