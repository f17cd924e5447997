"""planner.plan_many: many waypoint arrays planned in one vectorised pass give exactly what plan gives for each."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from ptp_tui.errors import PtpError
from ptp_tui.planner import METHODS, SegmentLimits, Trajectory, plan, plan_many
from ptp_tui.profile import Profiles

NAMES = tuple(f"j{i + 1}" for i in range(6))


@st.composite
def batches(draw):
    """Several paths of 1 to 6 waypoints on the same joints, each with its own per-segment limits."""
    n_j = draw(st.integers(1, 6))
    paths, limits = [], []
    for _ in range(draw(st.integers(1, 6))):
        n_p = draw(st.integers(1, 6))
        wp = draw(hnp.arrays(float, (n_p, n_j), elements=st.floats(-3, 3)))
        if n_p > 1 and draw(st.booleans()):  # a repeated waypoint: a segment where nothing moves
            wp[1] = wp[0]
        lim = [draw(hnp.arrays(float, (n_p - 1, n_j), elements=st.floats(1e-2, 1e4))) for _ in range(3)]
        paths.append(wp)
        limits.append(SegmentLimits(*lim))
    return paths, limits, NAMES[:n_j]


def fields(traj: Trajectory) -> dict:
    """Every array of a trajectory by name (SegmentLimits and Profiles opened up)."""
    out = {}
    for f in dataclasses.fields(traj):
        value = getattr(traj, f.name)
        if isinstance(value, (SegmentLimits, Profiles)):
            out.update({f"{f.name}.{g.name}": getattr(value, g.name) for g in dataclasses.fields(value)})
        else:
            out[f.name] = value
    return out


@pytest.mark.parametrize("method", METHODS)
@given(batch=batches())
def test_every_result_is_exactly_what_plan_gives(method, batch):
    paths, limits, names = batch
    many = plan_many(paths, limits, names, method)
    assert len(many) == len(paths)
    for got, wp, lim in zip(many, paths, limits):
        want = fields(plan(wp, lim, names, method))
        have = fields(got)
        assert have.keys() == want.keys()
        for name, value in want.items():
            if isinstance(value, np.ndarray):
                np.testing.assert_array_equal(have[name], value, err_msg=name)
            else:
                assert have[name] == value, name


def test_an_out_of_range_step_names_the_input_and_what_plan_says():
    ok = np.zeros((3, 2))
    bad = np.array([[0.0, 0.0], [0.0, 1e11]])
    lim = lambda n: SegmentLimits(*(np.ones((n, 2)) for _ in range(3)))  # noqa: E731
    with pytest.raises(PtpError) as alone:
        plan(bad, lim(1), NAMES[:2])
    with pytest.raises(PtpError) as together:
        plan_many([ok, bad, ok], [lim(2), lim(1), lim(2)], NAMES[:2])
    assert str(together.value) == f"input 2: {alone.value}"


def test_no_paths_and_mismatched_limits():
    assert len(plan_many([], [], NAMES)) == 0 and list(plan_many([], [], NAMES)) == []
    with pytest.raises(ValueError, match="2 waypoint arrays but 1 limits"):
        plan_many([np.zeros((2, 6))] * 2, [SegmentLimits(*(np.ones((1, 6)),) * 3)], NAMES)
    with pytest.raises(ValueError, match="unknown method"):
        plan_many([np.zeros((2, 6))], [SegmentLimits(*(np.ones((1, 6)),) * 3)], NAMES, "fastest")


def test_a_large_batch_matches_plan_exactly():
    """Thousands of segments at once go through numpy's vector loops, not just their tails."""
    rng = np.random.default_rng(4)
    paths = [rng.uniform(-3, 3, (int(rng.integers(1, 30)), 6)) for _ in range(300)]
    limits = [SegmentLimits(*(rng.uniform(0.1, 100, (len(w) - 1, 6)) for _ in range(3))) for w in paths]
    for method in METHODS:
        for got, wp, lim in zip(plan_many(paths, limits, NAMES, method), paths, limits):
            want = plan(wp, lim, NAMES, method)
            for name, value in fields(want).items():
                if isinstance(value, np.ndarray):
                    np.testing.assert_array_equal(fields(got)[name], value, err_msg=name)
