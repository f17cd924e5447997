"""The torque-safe plan's quick torque check decides as verification's samples would (issues 12 and 15).

`rated_use` looks at every segment at a quick set of samples and at verification's own only in
segments near rated torque; `near_times` are verification's samples of a few segments without
those of the whole motion. Held here on point-to-point plans (the continuous ones are in
test_continuous_speed.py): torque between the quick samples rises far less than the margin,
and the few segments' samples are exactly the whole motion's samples in them.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui.continuous import CLEAR
from ptp_tui.limits import segment_limits
from ptp_tui.planner import plan
from ptp_tui.torque_safe import near_times, quick_torque_use, rated_use, torque_safe, torque_use
from ptp_tui.verify import RATE, TOLERANCE, check_times
from test_through_optimum import EXAMPLES, ROBOTS, mixed_paths

DYNAMIC = sorted(name for name, robot in ROBOTS.items() if robot.has_dynamics)


def rated_of(robot) -> np.ndarray:
    return np.array([j.rated_torque for j in robot.joints])


def planned(robot, waypoints):
    limits = segment_limits(robot, waypoints)
    return plan(waypoints, limits, robot.joint_names), limits


@pytest.mark.parametrize("name", DYNAMIC)
@settings(max_examples=max(3, EXAMPLES // 10), deadline=None)
@given(data=st.data())
def test_quick_samples_of_point_to_point_plans_miss_far_less_than_the_margin(name, data):
    robot = ROBOTS[name]
    traj, limits = planned(robot, data.draw(mixed_paths(robot, 6)))
    for motion in (traj, torque_safe(robot, traj, limits).trajectory):
        rated = rated_of(robot)
        full, quick = torque_use(robot, motion, rated, (RATE, 50.0)), quick_torque_use(robot, motion, rated)
        assert np.all(full - quick <= 0.1 * (1.0 - CLEAR))
        use = rated_use(robot, motion, rated, 50.0)
        assert np.array_equal(use > 1.0 + TOLERANCE, np.maximum(full, quick) > 1.0 + TOLERANCE)


@pytest.mark.parametrize("name", DYNAMIC)
@settings(max_examples=max(3, EXAMPLES // 10), deadline=None)
@given(data=st.data())
def test_the_samples_of_a_few_segments_are_the_whole_motions_samples_in_them(name, data):
    robot = ROBOTS[name]
    traj, _ = planned(robot, data.draw(mixed_paths(robot, 7)))
    segments = np.array(sorted(data.draw(st.sets(st.integers(0, traj.n_segments - 1), min_size=1))))
    for rates in ((), (RATE,), (RATE, 50.0)):
        whole, near = check_times(traj, rates), near_times(traj, rates, segments)
        assert np.array_equal(whole[np.isin(traj.segment_at(whole), segments)], near[np.isin(traj.segment_at(near), segments)])
