"""torque_fastest.py: uneven profiles fitted to rated torque, checked sample by sample with pinocchio's own RNEA;
jerk-limited, exactly at rest at every waypoint, deterministic, never slower than torque_safe; the paper's plans
keep their bits."""

from __future__ import annotations

import hashlib
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from helpers import ROBOTS as FIXTURES

from ptp_tui.errors import PtpError
from ptp_tui.limits import half_limits, segment_limits, tabulated_limits, velocity_limits
from ptp_tui.planner import plan
from ptp_tui.robot import load_robot
from ptp_tui.torque_fastest import torque_fastest
from ptp_tui.torque_safe import torque_safe
from ptp_tui.verify import check_times, verify
from test_torque_safe import EXAMPLES, rnea_torques, waypoints

ROBOTS = ("puma560", "ur5e")
SLACK = 1 + 1e-9


@pytest.fixture(scope="module")
def robots():
    return {name: load_robot(name) for name in ROBOTS}


def fastest(robot, points, accel="coupled", method="proposed"):
    return torque_fastest(robot, plan(points, segment_limits(robot, points, None, accel), robot.joint_names, method), accel)


@settings(max_examples=EXAMPLES)
@given(unit=arrays(float, st.tuples(st.integers(2, 4), st.just(6)), elements=st.floats(0, 1)),
       name=st.sampled_from(ROBOTS), accel=st.sampled_from(["paper", "coupled"]),
       method=st.sampled_from(["proposed", "reference"]))
def test_within_rated_torque_by_pinocchio_and_within_every_limit(robots, unit, name, accel, method):
    robot = robots[name]
    points = waypoints(robot, unit)
    result = fastest(robot, points, accel, method)
    traj = result.trajectory
    t = check_times(traj, (1000.0,))
    s, k = traj.evaluate(t), traj.segment_at(t)
    rated = np.array([j.rated_torque for j in robot.joints])
    assert np.all(np.abs(rnea_torques(robot, s.q, s.qd, s.qdd)) <= rated * SLACK)  # every verification sample
    between = traj.evaluate(np.linspace(0.0, traj.total_time, 5001))  # and anywhere between them
    assert np.all(np.abs(rnea_torques(robot, between.q, between.qd, between.qdd)) <= rated * (1 + 1e-6))
    assert np.all(np.abs(s.qd) <= velocity_limits(robot) * SLACK)
    braking = t - traj.start_times[k] > traj.profiles.t_acc[k] + traj.profiles.t_cruise[k]
    half = np.where(braking[:, None], 1, 0)
    for quantity, value in (("acceleration", s.qdd), ("jerk", s.qddd)):
        bound = np.where(half, getattr(result.braking, quantity)[k], getattr(result.speeding, quantity)[k])
        if method == "reference":
            bound = np.where(half, getattr(result.braking.smallest(), quantity)[k],
                             getattr(result.speeding.smallest(), quantity)[k])
        assert np.all(np.abs(value) <= bound * SLACK)
    # the jerk limit of IV.C: the segment's larger acceleration bound / accel_time, in both halves
    np.testing.assert_allclose(result.speeding.jerk, np.maximum(result.speeding.acceleration, result.braking.acceleration)
                               / robot.accel_time, rtol=1e-12)
    at = traj.evaluate(traj.waypoint_times)
    np.testing.assert_array_equal(at.q, points)
    assert np.all(at.qd == 0.0) and np.all(at.qdd == 0.0)


def test_deterministic_and_never_slower_than_torque_safe(robots):
    robot = robots["ur5e"]
    points = waypoints(robot, np.random.default_rng(7).uniform(0, 1, (12, 6)))
    limits = segment_limits(robot, points, None, "coupled")
    base = plan(points, limits, robot.joint_names, "proposed")
    first, again = torque_fastest(robot, base, "coupled"), torque_fastest(robot, base, "coupled")
    np.testing.assert_array_equal(first.trajectory.durations, again.trajectory.durations)
    np.testing.assert_array_equal(first.factors, again.factors)
    assert np.all(first.trajectory.durations <= torque_safe(robot, base, limits).trajectory.durations)
    assert first.time_before == base.total_time
    # verification's every check (continuity, waypoints, torque, velocity) passes against the bounds it planned
    planned = first.trajectory.limits
    assert np.all(planned.velocity <= velocity_limits(robot))
    assert verify(first.trajectory, robot, planned, braking=first.trajectory.braking).ok
    np.testing.assert_array_equal(first.trajectory.limits.acceleration, first.speeding.acceleration)
    np.testing.assert_array_equal(first.trajectory.braking.acceleration, first.braking.acceleration)


def test_uses_the_margin_and_the_braking_torque(robots):
    """A long move of the UR5e's shoulder against gravity: it speeds up on less than it may brake with."""
    robot = robots["ur5e"]
    points = np.array([[0.0, -0.3, 0.0, -1.57, 0.0, 0.0], [0.0, -2.8, 0.0, -1.57, 0.0, 0.0]])
    result = fastest(robot, points)
    limits = segment_limits(robot, points, None, "coupled")
    paper = plan(points, limits, robot.joint_names, "proposed")
    assert result.trajectory.total_time < paper.total_time
    assert result.speeding.acceleration[0, 1] != result.braking.acceleration[0, 1]
    assert result.speeding.acceleration.max() > limits.acceleration.max()  # into the margin


def test_robots_without_dynamics_are_refused(paper6, table6):
    traj = plan(table6, tabulated_limits(paper6, "C", len(table6) - 1), paper6.joint_names)
    with pytest.raises(PtpError, match="dynamic model"):
        torque_fastest(paper6, traj)


def test_a_segment_beyond_rated_torque_on_the_way_is_an_error():
    """Through the horizontal, where gravity peaks, from two raised configurations that rated torque holds."""
    robot = load_robot(FIXTURES / "planar2")
    data = robot.model.createData()
    ends = np.array([[1.2, 0.0], [-1.2, 0.0]])
    rated = 0.9 * abs(pin.computeGeneralizedGravity(robot.model, data, np.zeros(2))[0])
    weak = replace(robot, joints=(replace(robot.joints[0], rated_torque=rated), *robot.joints[1:]))
    traj = plan(ends, segment_limits(weak, ends), weak.joint_names)
    with pytest.raises(PtpError, match=r"^segment 1: its (accelerating|cruising|braking) part exceeds rated torque even at 1%"):
        torque_fastest(weak, traj)


@pytest.mark.parametrize("method,total,digest", [
    ("proposed", "0x1.15a1b68c43c79p+2", "05eeef3c128c9abb"),  # 4.3380 s
    ("reference", "0x1.b60d9eaa87e56p+2", "c2bdc5cfe3f05097"),  # 6.8446 s
])
def test_the_papers_table6_keeps_its_bits(paper6, table6, method, total, digest):
    """The paper's methods, without --torque-safe, exactly as before the uneven profiles existed."""
    traj = plan(table6, tabulated_limits(paper6, "C", len(table6) - 1), paper6.joint_names, method)
    s = traj.evaluate(traj.sample_times(1000.0))
    found = hashlib.sha256(b"".join(x.tobytes() for x in (s.q, s.qd, s.qdd, s.qddd, traj.durations))).hexdigest()
    assert traj.total_time.hex() == total and found[:16] == digest


def test_standing_still_and_no_segment_are_left_at_rest(robots):
    robot = robots["ur5e"]
    home = np.array([0.0, -1.5, 0.0, -1.5, 0.0, 0.0])
    for points in (home[None], np.array([home, home, home + 0.5])):
        result = fastest(robot, points)
        assert len(result.trajectory.durations) == len(points) - 1
        assert np.all(result.trajectory.durations[: len(points) - 2] == 0.0)
        np.testing.assert_array_equal(result.trajectory.evaluate(result.trajectory.waypoint_times).q, points)


@pytest.mark.parametrize("accel", ["paper", "coupled"])
def test_the_halves_bounds_are_the_two_ends_of_the_papers_limits(robots, accel):
    """limits.half_limits: the smaller of the two halves' bounds is segment_limits' bound, bit for bit."""
    robot = robots["puma560"]
    points = waypoints(robot, np.random.default_rng(8).uniform(0, 1, (9, 6)))
    up, down = half_limits(robot, points, accel)
    paper = segment_limits(robot, points, None, accel)
    np.testing.assert_array_equal(np.minimum(up.acceleration, down.acceleration), paper.acceleration)
    np.testing.assert_array_equal(up.velocity, paper.velocity)
    np.testing.assert_array_equal(up.jerk, up.acceleration / robot.accel_time)
