"""Double-S profiles: durations against ruckig, and the motion they evaluate to."""

import numpy as np
import pytest
import ruckig
from hypothesis import example, given
from hypothesis import strategies as st

from ptp_tui.profile import Profiles, evaluate, plan_profiles


def ruckig_duration(d: float, v: float, a: float, j: float) -> float:
    """Time-optimal rest-to-rest duration of one DOF according to ruckig."""
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [d]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    out = ruckig.Trajectory(1)
    result = ruckig.Ruckig(1).calculate(inp, out)
    assert result == ruckig.Result.Working
    return out.duration


def random_problems(n: int, seed: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    d = rng.choice([-1.0, 1.0], n) * 10 ** rng.uniform(-6, 2, n)
    v, a, j = (10 ** rng.uniform(-3, 3, n) for _ in range(3))
    return d, v, a, j


def test_durations_match_ruckig_over_thousands_of_cases():
    d, v, a, j = random_problems(3000, seed=1)
    p = plan_profiles(d, v, a, j)
    # every case occurs: (cruise?, a_max held?) in all four combinations
    cases = set(zip(p.reaches_velocity.tolist(), p.reaches_acceleration.tolist()))
    assert cases == {(False, False), (False, True), (True, False), (True, True)}
    expected = np.array([ruckig_duration(*args) for args in zip(d, v, a, j)])
    np.testing.assert_allclose(p.duration, expected, rtol=1e-9)


@pytest.mark.parametrize(
    "d,v,a,j",
    [
        (1e-12, 1.0, 1.0, 1.0),
        (-1e-12, 3.0, 5.0, 50.0),
        (100.0, 3.14, 5.69, 56.9),
        (-100.0, 1e6, 1e-3, 1e6),
        (1.0, 1e-3, 1e6, 1e6),
        (1.0, 1e6, 1e6, 1e-3),
        (0.5, 1e-3, 1e-3, 1e-3),
        (3.0, 1e6, 1e6, 1e6),
    ],
)
def test_edge_cases_match_ruckig(d, v, a, j):
    p = plan_profiles(d, v, a, j)
    assert p.duration[0] == pytest.approx(ruckig_duration(d, v, a, j), rel=1e-9)
    x, vel, _, _ = evaluate(p, p.duration)
    assert x[0] == d and vel[0] == 0.0


def test_zero_distance_is_an_empty_motion():
    p = plan_profiles([0.0], [1.0], [2.0], [3.0])
    assert p.duration[0] == 0.0
    assert all(np.all(np.asarray(x) == 0.0) for x in evaluate(p, np.array([0.0])))


def test_non_positive_limits_are_rejected():
    with pytest.raises(ValueError):
        plan_profiles([1.0], [0.0], [1.0], [1.0])


def dense(p: Profiles, k: int, n: int = 4001) -> tuple[np.ndarray, Profiles]:
    """Times across profile k, including just before and at every phase boundary."""
    ends = p.phase_ends[k]
    t = np.unique(np.concatenate([np.linspace(0, p.duration[k], n), ends, np.maximum(ends - 1e-12 * ends, 0)]))
    return t, p.take(np.full(t.size, k))


limits = st.floats(1e-3, 1e6)
distance = st.one_of(st.floats(-100, 100), st.sampled_from([1e-12, -1e-12, 100.0, -100.0]))


@given(distance, limits, limits, limits)
@example(5e-324, 1.0, 1.0, 1.0)  # the smallest subnormal distance: d / (2 j) underflows to 0
def test_motion_respects_limits_and_ends_at_rest(d, v, a, j):
    p = plan_profiles([d], [v], [a], [j])
    t, rep = dense(p, 0)
    x, vel, acc, jerk = evaluate(rep, t)
    slack = 1 + 1e-9
    assert np.all(np.abs(vel) <= v * slack)
    assert np.all(np.abs(acc) <= a * slack)
    assert np.all(np.abs(jerk) <= j * slack)
    assert x[0] == 0.0 and vel[0] == 0.0 and acc[0] == 0.0
    assert x[-1] == d and vel[-1] == 0.0 and acc[-1] == 0.0
    # monotone towards the target, never past it
    assert np.all(np.diff(x) * np.sign(d) >= -1e-12 * max(abs(d), 1e-300))
    assert np.all(np.abs(x) <= abs(d) * slack)


@given(st.floats(0.01, 10), st.floats(0.1, 10), st.floats(0.1, 10), st.floats(0.1, 100))
def test_derivatives_are_consistent(d, v, a, j):
    """Velocity integrates to position, acceleration to velocity (trapezoid rule on a fine grid)."""
    p = plan_profiles([d], [v], [a], [j])
    t, rep = dense(p, 0, n=20001)
    x, vel, acc, _ = evaluate(rep, t)
    dt = np.diff(t)
    np.testing.assert_allclose(np.cumsum(0.5 * (vel[1:] + vel[:-1]) * dt), x[1:], atol=1e-6 * max(d, 1))
    np.testing.assert_allclose(np.cumsum(0.5 * (acc[1:] + acc[:-1]) * dt), vel[1:], atol=1e-6 * max(v, 1))


def test_phase_durations_add_up_and_are_non_negative():
    d, v, a, j = random_problems(500, seed=2)
    p = plan_profiles(d, v, a, j)
    assert np.all(p.phase_durations >= 0)
    np.testing.assert_allclose(p.phase_durations.sum(axis=1), p.duration, rtol=1e-12)
    np.testing.assert_allclose(p.phase_ends[:, -1], p.duration, rtol=1e-12)
