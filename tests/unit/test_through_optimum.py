"""Continuous motion near the optimum of its formulation (issue 15): the paper's Table 6 figure, and on random
paths of mixed reversals and one-directional runs, on bundled robots and the 7-joint test arm: every limit
held (verification), every waypoint passed exactly, same bits on a second run, never slower than
point-to-point, zone never slower than through."""

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from conftest import ROOT
from ptp_tui.api import plan_robot
from ptp_tui.continuous import Zone, plan_continuous
from ptp_tui.limits import segment_limits
from ptp_tui.planner import SegmentLimits, plan
from ptp_tui.robot import load_robot
from ptp_tui.torque_safe import torque_safe
from ptp_tui.verify import verify

ARM7 = ROOT / "tests" / "data" / "robots" / "arm7"
ROBOTS = {name: load_robot(name) for name in ("paper6", "ur5e")} | {"arm7": load_robot(ARM7)}
EXAMPLES = settings.default.max_examples


def config_of(robot) -> str | None:
    return None if robot.has_dynamics else "C"


@st.composite
def mixed_paths(draw, robot, max_points: int = 7):
    """3 to `max_points` waypoints inside the robot's position limits (±2 rad where it has none): each joint
    steps on from the middle of its range, keeping its direction or reversing, sometimes standing still."""
    n = draw(st.integers(3, max_points))
    low, high = robot.position_limits
    low, high = np.where(np.isfinite(low), low, -2.0), np.where(np.isfinite(high), high, 2.0)
    span = high - low
    keep = draw(hnp.arrays(bool, (n - 1, robot.n_joints)))
    size = draw(hnp.arrays(float, (n - 1, robot.n_joints), elements=st.sampled_from([0.0, 0.05, 0.1, 0.2])))
    sign = np.cumprod(np.where(keep, 1.0, -1.0), axis=0)
    steps = sign * size * span
    return np.clip(low + 0.5 * span + np.vstack([np.zeros(robot.n_joints), np.cumsum(steps, axis=0)]),
                   low + 0.02 * span, high - 0.02 * span)


def point_to_point_time(robot, waypoints: np.ndarray) -> float:
    limits = segment_limits(robot, waypoints, config_of(robot))
    traj = plan(waypoints, limits, robot.joint_names)
    return (torque_safe(robot, traj, limits).trajectory if robot.has_dynamics else traj).total_time


def test_table6_through_is_within_two_percent_of_the_independent_optimum(paper6, table6):
    """An independent Powell search over every passing velocity and acceleration found 3.308 s (issue 15:
    3.33 s); the goal is at most 3.40 s, and the plan verifies and passes every waypoint exactly."""
    traj = plan_robot(paper6, table6, "continuous", "C")
    assert traj.total_time <= 3.40
    assert traj.total_time <= 1.02 * 3.308
    assert verify(traj, paper6, segment_limits(paper6, table6, "C")).ok
    assert np.abs(traj.deviation).max() <= 1e-9


def test_table6_zone_is_never_slower_than_through_and_gains_with_the_tolerance(paper6, table6):
    through = plan_robot(paper6, table6, "continuous", "C").total_time
    times = [plan_robot(paper6, table6, "continuous", "C", blend="zone", zone=Zone(radians=(r,))).total_time
             for r in (0.0, 0.01, 0.1)]
    assert times[0] == through and times[1] < through and times[2] < times[1]


@settings(max_examples=max(6, EXAMPLES // 6))
@given(data=st.data())
def test_random_paths_keep_every_limit_pass_every_waypoint_and_repeat_bit_for_bit(data):
    name = data.draw(st.sampled_from(sorted(ROBOTS)))
    robot = ROBOTS[name]
    waypoints = data.draw(mixed_paths(robot))
    traj = plan_robot(robot, waypoints, "continuous", config_of(robot))
    report = verify(traj, robot, segment_limits(robot, waypoints, config_of(robot)))
    assert report.ok, [(v.quantity, v.joint, v.segment, v.utilisation) for v in report.violations()[:5]]
    assert np.abs(traj.deviation).max() <= 1e-9 * (1.0 + np.abs(waypoints).max())
    assert traj.total_time <= point_to_point_time(robot, waypoints)
    again = plan_robot(robot, waypoints, "continuous", config_of(robot))
    for field in ("start", "duration", "p0", "v0", "a0", "t", "j"):
        assert np.array_equal(getattr(traj.motions, field), getattr(again.motions, field))


@settings(max_examples=max(6, EXAMPLES // 6))
@given(data=st.data())
def test_zone_on_random_paths_is_never_slower_than_through_and_stays_within_its_tolerance(paper6, data):
    waypoints = data.draw(mixed_paths(paper6))
    limits = segment_limits(paper6, waypoints, "C")
    tolerance = data.draw(st.sampled_from([0.001, 0.01, 0.05]))
    through = plan_continuous(waypoints, limits, paper6.joint_names, paper6.position_limits)
    zone = plan_continuous(waypoints, limits, paper6.joint_names, paper6.position_limits, "zone",
                           Zone(radians=(tolerance,)))
    assert zone.total_time <= through.total_time
    assert np.all(np.abs(zone.deviation) <= zone.tolerance + 1e-12)
    assert verify(zone, paper6, limits).ok


def test_a_long_path_is_planned_in_linear_work():
    """The search touches each waypoint a bounded number of times: 400 waypoints cost at most about 8 times
    50 (counted in ruckig calls, not timed), so it is linear, not quadratic, in the path."""
    import ptp_tui.continuous.through as continuous

    rng = np.random.default_rng(3)
    counts = []
    for n in (50, 400):
        waypoints = np.cumsum(rng.uniform(-0.5, 0.5, (n, 3)), axis=0)
        limits = SegmentLimits(*(np.full((n - 1, 3), x) for x in (1.0, 5.0, 50.0)))
        calls = 0
        original = continuous.SegmentSolver.solve

        def counted(self, *args, _original=original):
            nonlocal calls
            calls += 1
            return _original(self, *args)

        continuous.SegmentSolver.solve = counted
        try:
            plan_continuous(waypoints, limits, ("a", "b", "c"))
        finally:
            continuous.SegmentSolver.solve = original
        counts.append(calls)
    assert counts[1] <= 8 * 1.5 * counts[0]
