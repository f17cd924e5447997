"""The paper's planner: scale factors, synchronised segments, the reference method."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from ptp_tui.planner import SegmentLimits, plan
from ptp_tui.profile import plan_profiles

NAMES = tuple(f"j{i + 1}" for i in range(6))


def limits_for(n_seg: int, v, a, j) -> SegmentLimits:
    return SegmentLimits(*(np.tile(np.asarray(x, float), (n_seg, 1)) for x in (v, a, j)))


@st.composite
def problems(draw, max_joints: int = 6):
    n_j = draw(st.integers(1, max_joints))
    n_p = draw(st.integers(2, 6))
    wp = draw(hnp.arrays(float, (n_p, n_j), elements=st.floats(-3, 3)))
    if draw(st.booleans()):  # a repeated waypoint
        k = draw(st.integers(0, n_p - 1))
        wp = np.insert(wp, k, wp[k], axis=0)
    lim = [draw(hnp.arrays(float, n_j, elements=st.floats(1e-2, 1e4))) for _ in range(3)]
    return wp, limits_for(len(wp) - 1, *lim)


def dense_times(traj, per_segment: int = 400) -> np.ndarray:
    """Times across every segment plus every phase boundary, approached from both sides."""
    ends = traj.phase_times()
    grid = [np.linspace(s, s + d, per_segment) for s, d in zip(traj.start_times, traj.durations)]
    return np.unique(np.concatenate([*grid, ends, np.maximum(ends - 1e-12 * np.abs(ends), 0.0)]))


@given(problems())
def test_waypoints_are_reached_exactly_at_rest(problem):
    wp, lim = problem
    traj = plan(wp, lim, NAMES[: wp.shape[1]])
    s = traj.evaluate(traj.waypoint_times)
    np.testing.assert_allclose(s.q, wp, rtol=0, atol=1e-12)
    assert np.all(s.qd == 0) and np.all(s.qdd == 0)


@given(problems())
def test_no_joint_exceeds_its_limits(problem):
    wp, lim = problem
    traj = plan(wp, lim, NAMES[: wp.shape[1]])
    t = dense_times(traj)
    s = traj.evaluate(t)
    k = traj.segment_at(t)
    slack = 1 + 1e-9
    assert np.all(np.abs(s.qd) <= lim.velocity[k] * slack)
    assert np.all(np.abs(s.qdd) <= lim.acceleration[k] * slack)
    assert np.all(np.abs(s.qddd) <= lim.jerk[k] * slack)


@given(problems())
def test_every_joint_moves_in_proportion_to_the_max_joint(problem):
    wp, lim = problem
    traj = plan(wp, lim, NAMES[: wp.shape[1]])
    t = dense_times(traj, 50)
    s = traj.evaluate(t)
    k = traj.segment_at(t)
    m = np.maximum(traj.max_joint[k], 0)
    rows = np.arange(t.size)
    progress = (s.q[rows, m] - wp[k, m]) / np.where(traj.max_joint[k] >= 0, wp[k + 1, m] - wp[k, m], 1.0)
    expected = wp[k] + progress[:, None] * (wp[k + 1] - wp[k])
    np.testing.assert_allclose(s.q, expected, rtol=0, atol=1e-9 * (1 + np.abs(wp).max()))


@given(problems())
def test_proposed_is_never_slower_than_reference(problem):
    wp, lim = problem
    proposed = plan(wp, lim, NAMES[: wp.shape[1]], "proposed")
    reference = plan(wp, lim, NAMES[: wp.shape[1]], "reference")
    assert np.all(proposed.durations <= reference.durations * (1 + 1e-12))


@given(problems())
def test_proposed_equals_the_straight_line_optimum(problem):
    """On the path s in [0, 1], s' <= min v_i / |dq_i| etc.: the 1-D optimum there is the paper's plan."""
    wp, lim = problem
    traj = plan(wp, lim, NAMES[: wp.shape[1]])
    size = np.abs(np.diff(wp, axis=0))
    moving = size.max(axis=1) > 0
    with np.errstate(divide="ignore", over="ignore"):
        path = [np.min(x / size, axis=1) for x in lim.quantities()]
    usable = moving & np.all(np.isfinite(path), axis=0)  # a displacement of 1e-320 overflows the path limits
    optimum = plan_profiles(np.ones(usable.sum()), *(p[usable] for p in path)).duration
    np.testing.assert_allclose(traj.durations[usable], optimum, rtol=1e-9)
    assert np.all(traj.durations[~moving] == 0)


def test_scale_factors_by_hand_on_table6_segment1(paper6):
    """Segment 1 of Table 6 in configuration C: J5 moves most (3.14 rad), J2 limits acceleration."""
    c = paper6.config("C")
    wp = np.array([[0, 1.57, 0, 0, -1.57, 0], [0, -0.52, 1.04, 0, 1.57, 0]])
    traj = plan(wp, limits_for(1, c.velocity, c.acceleration, c.jerk), paper6.joint_names)
    assert traj.max_joint[0] == 4
    dsf = np.array([0, -2.09, 1.04, 0, 3.14, 0]) / 3.14
    np.testing.assert_allclose(traj.dsf[0], dsf, rtol=1e-12)
    asf_j2 = 5.69 / (655.73 * 2.09 / 3.14)
    assert traj.asf[0, 1] == pytest.approx(asf_j2, rel=1e-12)
    assert traj.operational_factors[0, 1] == pytest.approx(asf_j2, rel=1e-12)
    assert traj.vsf[0, 1] == 1.0  # 3.14 * 0.666 < 3.14: no velocity scaling
    assert traj.planned.acceleration[0, 0] == pytest.approx(655.73 * asf_j2, rel=1e-12)
    assert traj.planned.jerk[0, 0] == pytest.approx(6557.30 * 56.90 / (6557.30 * 2.09 / 3.14), rel=1e-12)
    assert tuple(traj.limiting_joints[0]) == (4, 1, 1)  # J5 on its own velocity limit, J2 on a and j


def test_reference_plans_on_the_smallest_limits(paper6):
    c = paper6.config("C")
    wp = np.array([[0, 1.57, 0, 0, -1.57, 0], [0, -0.52, 1.04, 0, 1.57, 0]])
    traj = plan(wp, limits_for(1, c.velocity, c.acceleration, c.jerk), paper6.joint_names, "reference")
    assert traj.planned.velocity[0, 0] == 3.14
    assert traj.planned.acceleration[0, 0] == 5.69
    assert traj.planned.jerk[0, 0] == 56.90
    assert traj.durations[0] == pytest.approx(plan_profiles([3.14], [3.14], [5.69], [56.9]).duration[0], rel=1e-15)


def test_single_waypoint_has_no_segments():
    traj = plan(np.array([[1.0, 2.0]]), limits_for(0, [1, 1], [1, 1], [1, 1]), ("a", "b"))
    assert traj.n_segments == 0 and traj.total_time == 0.0
    s = traj.evaluate(np.array([0.0, 1.0]))
    np.testing.assert_array_equal(s.q, [[1.0, 2.0], [1.0, 2.0]])


def test_repeated_waypoints_give_zero_length_segments():
    wp = np.array([[0.0, 0.0], [1.0, 0.5], [1.0, 0.5], [0.0, 0.0]])
    traj = plan(wp, limits_for(3, [1, 1], [2, 2], [10, 10]), ("a", "b"))
    assert traj.durations[1] == 0.0 and traj.max_joint[1] == -1
    assert np.all(traj.dsf[1] == 0) and np.all(traj.operational_factors[1] == 1)
    np.testing.assert_array_equal(traj.evaluate(traj.waypoint_times).q, wp)
    assert traj.durations[0] == pytest.approx(traj.durations[2], rel=1e-15)


def test_unknown_method_is_rejected():
    with pytest.raises(ValueError, match="unknown method"):
        plan(np.zeros((2, 1)), limits_for(1, [1], [1], [1]), ("a",), "fastest")


def test_sample_times_hold_the_grid_and_every_boundary(paper6):
    c = paper6.config("C")
    wp = np.array([[0, 0, 0, 0, 0, 0], [0.3, 0.1, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]], float)
    traj = plan(wp, limits_for(2, c.velocity, c.acceleration, c.jerk), paper6.joint_names)
    t = traj.sample_times(1000.0)
    assert set(traj.phase_times()) <= set(t)
    assert t[0] == 0 and t[-1] == traj.total_time
    grid = np.arange(int(traj.total_time * 1000) + 1) / 1000.0
    assert np.all(np.isin(grid, t))


def test_rest_before_and_after_the_motion(paper6):
    c = paper6.config("C")
    wp = np.array([[0, 0, 0, 0, 0, 0], [0.3, 0.1, 0, 0, 0, 0]], float)
    traj = plan(wp, limits_for(1, c.velocity, c.acceleration, c.jerk), paper6.joint_names)
    s = traj.evaluate(np.array([-1.0, traj.total_time + 1.0]))
    np.testing.assert_array_equal(s.q, wp)
    assert np.all(s.qd == 0) and np.all(s.qdd == 0) and np.all(s.qddd == 0)


def test_phase_times_have_no_near_duplicates(paper6):
    c = paper6.config("C")
    rng = np.random.default_rng(3)
    wp = rng.uniform(-1, 1, (30, 6))
    traj = plan(wp, limits_for(29, c.velocity, c.acceleration, c.jerk), paper6.joint_names)
    t = traj.phase_times()
    assert np.all(np.diff(t) > 1e-12) and set(traj.waypoint_times) <= set(t)
