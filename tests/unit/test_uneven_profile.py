"""Uneven double-S profiles (own acceleration and jerk for braking): ruckig, closed forms, limits, the planner."""

import numpy as np
import pytest
import ruckig
from hypothesis import given
from hypothesis import strategies as st

from ptp_tui.planner import SegmentLimits, plan, plan_uneven
from ptp_tui.profile import evaluate, plan_profiles, plan_uneven_profiles
from test_profile import dense, random_problems


def ruckig_uneven(d: float, v: float, a_up: float, a_down: float, j: float) -> float:
    """Time-optimal rest-to-rest duration of one DOF under max_acceleration a_up and min_acceleration -a_down."""
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [d]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a_up], [j]
    inp.min_acceleration = [-a_down]
    out = ruckig.Trajectory(1)
    assert ruckig.Ruckig(1).calculate(inp, out) == ruckig.Result.Working
    return out.duration


def test_durations_match_ruckig_with_its_own_braking_acceleration():
    """ruckig's asymmetric acceleration limits (one jerk limit) are the same problem for a positive distance."""
    d, v, a, j = random_problems(2000, seed=3)
    d = np.abs(d)
    down = a * 10 ** np.random.default_rng(4).uniform(-1.5, 1.5, d.size)
    p = plan_uneven_profiles(d, v, (a, j), (down, j))
    expected = np.array([ruckig_uneven(*args) for args in zip(d, v, a, down, j)])
    np.testing.assert_allclose(p.duration, expected, rtol=1e-9)


def test_even_halves_are_the_paper_profile():
    d, v, a, j = random_problems(2000, seed=5)
    even, paper = plan_uneven_profiles(d, v, (a, j), (a, j)), plan_profiles(d, v, a, j)
    np.testing.assert_allclose(even.duration, paper.duration, rtol=1e-12)
    np.testing.assert_allclose(even.peak_velocity, paper.peak_velocity, rtol=1e-12)


@pytest.mark.parametrize(
    "d,v,up,down,expected",
    [
        # cruise, both halves at their acceleration limit: T = d/v + (a1/j1 + v/a1 + a2/j2 + v/a2) / 2
        (3.0, 1.0, (2.0, 20.0), (8.0, 80.0), 3.0 + 0.5 * (0.1 + 0.5 + 0.1 + 0.125)),
        # no cruise, both at their limit: w solves w^2 (1/a1 + 1/a2) / 2 + w (a1/j1 + a2/j2) / 2 = d
        (0.5, 10.0, (1.0, 10.0), (4.0, 40.0), None),
        # no cruise, neither at its limit: w = (d / (1/sqrt(j1) + 1/sqrt(j2)))^(2/3), T = 2 sqrt(w) (1/sqrt(j1) + 1/sqrt(j2))
        (1e-3, 10.0, (10.0, 1.0), (10.0, 4.0), 2.0 * (1e-3 / 1.5) ** (1 / 3) * 1.5),
    ],
)
def test_closed_forms(d, v, up, down, expected):
    if expected is None:
        (a1, j1), (a2, j2) = up, down
        c2, c1 = 0.5 * (1 / a1 + 1 / a2), 0.5 * (a1 / j1 + a2 / j2)
        w = (-c1 + np.sqrt(c1**2 + 4 * c2 * d)) / (2 * c2)
        expected = a1 / j1 + w / a1 + a2 / j2 + w / a2
    p = plan_uneven_profiles([d], [v], up, down)
    assert p.duration[0] == pytest.approx(expected, rel=1e-12)


limits = st.floats(1e-2, 1e4)


@given(st.floats(-100, 100), limits, limits, limits, limits, limits)
def test_motion_respects_each_halfs_limits_and_ends_at_rest(d, v, a1, j1, a2, j2):
    p = plan_uneven_profiles([d], [v], (a1, j1), (a2, j2))
    t, rep = dense(p, 0)
    x, vel, acc, jerk = evaluate(rep, t)
    slack = 1 + 1e-9
    braking = t > p.t_acc[0] + p.t_cruise[0]
    assert np.all(np.abs(vel) <= v * slack)
    assert np.all(np.abs(acc) <= np.where(braking, a2, a1) * slack)
    assert np.all(np.abs(jerk) <= np.where(braking, j2, j1) * slack)
    assert x[0] == 0.0 and vel[0] == 0.0 and acc[0] == 0.0
    assert x[-1] == d and vel[-1] == 0.0 and acc[-1] == 0.0
    assert np.all(np.diff(x) * np.sign(d) >= -1e-12 * max(abs(d), 1e-300))
    assert np.all(np.isfinite(x))
    # continuous at every phase boundary (the two halves meet the cruise at the same position)
    ends = p.phase_ends[0]
    before, after = evaluate(p.take(np.zeros(ends.size, int)), ends - 1e-12 * max(ends[-1], 1e-300)), evaluate(
        p.take(np.zeros(ends.size, int)), ends)
    np.testing.assert_allclose(before[0], after[0], atol=1e-9 * max(abs(d), 1.0))


def test_planner_keeps_every_joint_on_the_line_and_equals_plan_for_equal_halves():
    rng = np.random.default_rng(6)
    names = tuple(f"j{i}" for i in range(4))
    points = rng.uniform(-2, 2, (6, 4))
    up = SegmentLimits(rng.uniform(1, 3, (5, 4)), rng.uniform(2, 9, (5, 4)), rng.uniform(20, 90, (5, 4)))
    down = SegmentLimits(up.velocity, up.acceleration * rng.uniform(0.3, 3, (5, 4)), up.jerk * rng.uniform(0.3, 3, (5, 4)))
    for method in ("proposed", "reference"):
        same, paper = plan_uneven(points, up, up, names, method), plan(points, up, names, method)
        np.testing.assert_allclose(same.durations, paper.durations, rtol=1e-12)
        traj = plan_uneven(points, up, down, names, method)
        t = traj.sample_times(2000.0)
        state, k = traj.evaluate(t), traj.segment_at(t)
        s = (state.q - points[k]) / traj.displacement[k]
        np.testing.assert_allclose(s, s[:, :1] * np.ones((1, 4)), atol=1e-9)  # one shape for every joint
        braking = t - traj.start_times[k] > traj.profiles.t_acc[k] + traj.profiles.t_cruise[k]
        for x, name in ((state.qdd, "acceleration"), (state.qddd, "jerk")):
            bound = np.where(braking[:, None], getattr(down.smallest() if method == "reference" else down, name)[k],
                             getattr(up.smallest() if method == "reference" else up, name)[k])
            assert np.all(np.abs(x) <= bound * (1 + 1e-9))
        np.testing.assert_array_equal(traj.evaluate(traj.waypoint_times).q, points)
