"""The continuous plan's cheaper torque checks decide as the full ones would (issues 12 and 15).

The search looks at a candidate at 33 instants first and at 257 only near the limit, and the
finished plan is confirmed at a quick set of samples first and at verification's own samples
only in segments near rated torque. Held here: torque between the quick samples rises far less
than the margin that lets a segment skip the full look (so the quick confirmation says what the
full one says), the coarse instants are among the fine ones, and plans on random paths verify.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import ROOT
from ptp_tui.api import plan_robot
from ptp_tui.continuous import CLEAR, Motions, Zone
from ptp_tui.continuous.motion import velocity_zeros
from ptp_tui.continuous.usage import COARSE, SAMPLES, approved, segment_samples
from ptp_tui.limits import segment_limits
from ptp_tui.planner import State
from ptp_tui.robot import load_robot
from ptp_tui.torque_safe import quick_torque_use, torque_use, within_rated
from ptp_tui.verify import TOLERANCE, verify
from ptp_tui.waypoints import read_waypoints
from test_through_optimum import EXAMPLES, ROBOTS, mixed_paths

DYNAMIC = sorted(name for name, robot in ROBOTS.items() if robot.has_dynamics)


@pytest.fixture(scope="module")
def ur5e():
    return ROBOTS["ur5e"]


@pytest.fixture(scope="module")
def puma560():
    return load_robot("puma560")


@pytest.fixture(scope="module")
def ur5e_500(ur5e) -> np.ndarray:
    """The first 500 waypoints of jobs/generated/ur5e_*.csv in file order (as bench_continuous_scale.py plans)."""
    files = sorted((ROOT / "jobs" / "generated").glob("ur5e_*.csv"))
    points = [read_waypoints(f, ur5e.joint_names, ur5e.position_limits).positions for f in files]
    return np.vstack(points)[:500]


def rated_of(robot) -> np.ndarray:
    return np.array([j.rated_torque for j in robot.joints])


@pytest.mark.parametrize("name", DYNAMIC)
@settings(max_examples=max(3, EXAMPLES // 10), deadline=None)
@given(data=st.data())
def test_quick_torque_samples_miss_far_less_than_the_margin(name, data):
    robot = ROBOTS[name]
    waypoints = data.draw(mixed_paths(robot, 6))
    traj = plan_robot(robot, waypoints, "continuous")
    rated = rated_of(robot)
    full, quick = torque_use(robot, traj, rated), quick_torque_use(robot, traj, rated)
    assert np.all(full - quick <= 0.1 * (1.0 - CLEAR))
    assert within_rated(robot, traj, rated) == bool(np.all(full <= 1.0 + TOLERANCE))
    assert verify(traj, robot, segment_limits(robot, waypoints)).ok


def test_a_500_waypoint_plan_is_confirmed_like_the_full_check(ur5e, ur5e_500):
    """The figure quoted in `torque_safe.within_rated`: at most 0.11 % of rated torque between quick samples."""
    traj = plan_robot(ur5e, ur5e_500, "continuous")
    rated = rated_of(ur5e)
    full, quick = torque_use(ur5e, traj, rated), quick_torque_use(ur5e, traj, rated)
    assert (full - quick).max() <= 0.0012
    assert full.max() <= 1.0 + TOLERANCE and within_rated(ur5e, traj, rated)


def test_the_coarse_look_is_part_of_the_fine_one():
    """A coarse usage over the limit means the fine one is over it too: the coarse instants are fine instants."""
    rng = np.random.default_rng(5)
    t = rng.random((1, 3, 7)) * 0.1
    zero = np.zeros((1, 3))
    motions = Motions(np.zeros(1), t.sum(axis=2).max(axis=1), zero, zero, zero, t, rng.normal(size=(1, 3, 7)))
    one = np.arange(1)
    for coarse in (0.5, 0.99, 1.5):
        calls = []

        def usage(state: State) -> np.ndarray:
            calls.append(len(state.q))
            return np.full(len(state.q), coarse if len(calls) == 1 else 1.0)

        approved(usage, lambda count, which: segment_samples(motions, count, which))
        assert len(calls) == (1 if coarse <= CLEAR or coarse > 1.0 else 2)
    coarse_q, fine_q = (segment_samples(motions, n, one)[0].q for n in (COARSE, SAMPLES))
    assert all(np.any(np.all(fine_q == row, axis=1)) for row in coarse_q)


def test_a_velocity_zero_inside_a_phase_is_looked_at(puma560):
    """The PUMA 560's J1 has Coulomb friction of half its rated torque: where its velocity passes zero inside
    a phase, torque jumps by all of it. The quick samples take both sides of every such zero, so they see at
    least what verification's samples see, and the plan (a zone of 0 rad: through) verifies."""
    waypoints = np.array([[-1.5315, -1.0529, -1.2922, -2.5462, -0.9572, -2.5462],
                          [-2.5133, -1.0529, -1.2922, -2.5462, -0.9572, -2.5462],
                          [-1.5315, -1.0529, -1.2922, -2.5462, -0.9572, -2.5462],
                          [-1.5315, 1.2959, -1.2922, -2.5462, -0.9572, -2.5462],
                          [-1.5315, -1.0529, -1.2922, -2.5462, -0.9572, -2.5462]])
    traj = plan_robot(puma560, waypoints, "continuous", blend="zone", zone=Zone(radians=(0.0,)))
    rated = rated_of(puma560)
    assert np.all(quick_torque_use(puma560, traj, rated) >= torque_use(puma560, traj, rated) - 1e-3)
    assert verify(traj, puma560, segment_limits(puma560, waypoints)).ok
    zeros = traj.velocity_zero_times()
    before, after = traj.evaluate(zeros - 1e-6).qd, traj.evaluate(zeros + 1e-6).qd
    assert zeros.size and np.all(np.any(before * after < 0.0, axis=1))  # some joint's velocity changes sign at each


@pytest.mark.filterwarnings("error")  # a warning of numpy's would reach a command's stderr
@settings(max_examples=200)
@given(st.floats(-5.0, 5.0), st.floats(-50.0, 50.0), st.sampled_from([0.0, 1e-15, -5e-15, 1e-9, 3.0, -400.0]),
       st.floats(0.01, 1.0))
def test_velocity_zeros_are_zeros_even_with_a_jerk_of_rounding_noise(v, a, j, width):
    """Every root found is a zero of v + a h + j h^2 / 2 to rounding, and a linear velocity that crosses zero
    inside the phase is found (the roots' form has no cancellation when j is tiny beside a)."""
    found = [float(r[()]) for r in velocity_zeros(*map(np.array, (v, a, width, j))) if not np.isnan(r)]
    for h in found:
        assert abs(v + a * h + j * h * h / 2.0) <= 1e-9 * (1.0 + abs(v) + abs(a) * h)
    if abs(j) <= 1e-9 and a != 0.0 and 1e-6 < -v / a < width - 1e-6:
        assert any(abs(h + v / a) <= 1e-9 * (1.0 + abs(v / a)) for h in found)
