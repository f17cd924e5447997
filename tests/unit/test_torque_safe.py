"""torque_safe.py: no written trajectory of a bundled real robot exceeds rated torque anywhere; only
failing segments are slowed, and not by much more than needed; impossible segments are named."""

from __future__ import annotations

import os
from dataclasses import replace

import numpy as np
import pinocchio as pin
import polars as pl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from helpers import ROBOTS as FIXTURES
from typer.testing import CliRunner

from conftest import TABLE6
from ptp_tui.cli import app
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits
from ptp_tui.planner import plan
from ptp_tui.results import samples_frame
from ptp_tui.robot import load_robot
from ptp_tui.torque_safe import torque_safe, torque_safe_plan, torque_use
from ptp_tui.verify import joint_torques, verify_plan

ROBOTS = ("puma560", "ur5e")
EXAMPLES = max(10, int(os.environ.get("PTP_EXAMPLES", "60")) // 3)  # each example re-plans and verifies many times
runner = CliRunner()


@pytest.fixture(scope="module")
def robots():
    return {name: load_robot(name) for name in ROBOTS}


def waypoints(robot, unit: np.ndarray) -> np.ndarray:
    low, high = (np.clip(x, -3.0, 3.0) for x in robot.position_limits)
    return low + unit * (high - low)


def rnea_torques(robot, q, qd, qdd) -> np.ndarray:
    """Torques by pinocchio's RNEA, one sample at a time, plus the drive sheet's friction."""
    data = robot.model.createData()
    tau = np.array([pin.rnea(robot.model, data, *x) for x in zip(q, qd, qdd)])
    viscous = np.array([j.viscous_friction for j in robot.joints])
    coulomb = np.array([j.coulomb_friction for j in robot.joints])
    return tau + viscous * qd + coulomb * np.sign(qd)


@settings(max_examples=EXAMPLES)
@given(unit=arrays(float, st.tuples(st.integers(2, 4), st.just(6)), elements=st.floats(0, 1)),
       name=st.sampled_from(ROBOTS), accel=st.sampled_from(["paper", "coupled"]),
       method=st.sampled_from(["proposed", "reference"]))
def test_no_written_trajectory_exceeds_rated_torque_anywhere(robots, tmp_path_factory, unit, name, accel, method):
    robot = robots[name]
    wp = waypoints(robot, unit)
    limits = segment_limits(robot, wp, None, accel)
    result = torque_safe(robot, plan(wp, limits, robot.joint_names, method), limits)
    traj = result.trajectory
    rated = np.array([j.rated_torque for j in robot.joints])

    path = tmp_path_factory.mktemp("ts") / "samples.parquet"
    samples_frame(traj, 1000.0, "x").write_parquet(path)
    wide = {c: pl.read_parquet(path).pivot(on="joint", index="t", values=c).sort("t") for c in ("q", "qd", "qdd")}
    q, qd, qdd = (wide[c].select(list(robot.joint_names)).to_numpy() for c in ("q", "qd", "qdd"))
    assert np.all(np.abs(rnea_torques(robot, q, qd, qdd)) <= rated * (1 + 1e-9))  # every written sample

    dense = np.linspace(0.0, traj.total_time, 20001)  # and anywhere between them
    state = traj.evaluate(dense)
    assert np.all(np.abs(joint_torques(robot, state)) <= rated * (1 + 1e-6))
    assert verify_plan(robot, traj, None, accel).ok  # and every other limit still holds
    assert result.trajectory.total_time >= result.time_before


def test_only_failing_segments_are_slowed_and_just_enough(robots):
    robot = robots["puma560"]
    wp = waypoints(robot, np.random.default_rng(2).uniform(size=(6, 6)))
    limits = segment_limits(robot, wp)
    before = plan(wp, limits, robot.joint_names)
    rated = np.array([j.rated_torque for j in robot.joints])
    failing = torque_use(robot, before, rated) > 1 + 1e-9
    assert failing.any() and not failing.all()

    result = torque_safe(robot, before, limits)
    after = result.trajectory
    np.testing.assert_array_equal(result.slowed, np.flatnonzero(failing))
    np.testing.assert_array_equal(after.durations[~failing], before.durations[~failing])
    assert np.all(after.durations[failing] > before.durations[failing])
    assert result.time_cost == pytest.approx((after.durations - before.durations).sum(), rel=1e-12)
    assert np.all((result.factors > 0) & (result.factors <= 1))
    use = torque_use(robot, after, rated)
    assert np.all(use <= 1 + 1e-9)
    assert np.all(use[failing] > 0.99)  # slowed to within about 1 % of rated torque, not further


def test_a_plan_within_rated_torque_is_left_as_it_is(robots):
    robot = robots["ur5e"]
    wp = np.array([robot.home, robot.home + 0.3])
    before = plan(wp, segment_limits(robot, wp), robot.joint_names)
    result = torque_safe_plan(robot, before)
    assert result.trajectory is before and result.time_cost == 0.0 and not result.slowed.size


def test_a_segment_beyond_rated_torque_at_a_crawl_is_an_error():
    robot = load_robot(FIXTURES / "planar2")
    data = robot.model.createData()

    def gravity(q):
        return pin.computeGeneralizedGravity(robot.model, data, np.array(q, float))

    # Through the horizontal, where gravity peaks, from two raised configurations: rated torque holds the arm
    # at both ends (with the margin) but not on the way.
    ends = np.array([[1.2, 0.0], [-1.2, 0.0]])
    rated = 0.9 * abs(gravity([0.0, 0.0])[0])
    assert 0.8 * rated > max(abs(gravity(q)[0]) for q in ends)
    weak = replace(robot, joints=(replace(robot.joints[0], rated_torque=rated), *robot.joints[1:]))
    traj = plan(ends, segment_limits(weak, ends), weak.joint_names)
    with pytest.raises(PtpError, match=r"segment 1: joint shoulder needs .* N m even 100 times slower"):
        torque_safe_plan(weak, traj)


def test_robots_without_dynamics_are_refused(paper6):
    wp = np.zeros((2, 6)) + [[0], [0.5]]
    with pytest.raises(PtpError, match="needs a dynamic model"):
        torque_safe_plan(paper6, plan(wp, segment_limits(paper6, wp), paper6.joint_names))
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "--torque-safe"])
    assert result.exit_code == 2 and "needs a dynamic model" in result.output


def test_torque_safe_from_the_command_line(tmp_path):
    wp = tmp_path / "puma.csv"
    wp.write_text("j1,j2,j3,j4,j5,j6\n0,1.5,-1.5,0,0,0\n1,1,-1,1,1,1\n0,0.5,-0.5,0,0,0\n")
    out = tmp_path / "out"
    plain = runner.invoke(app, ["plan", str(wp), "-r", "puma560"])
    assert plain.exit_code == 1
    result = runner.invoke(app, ["plan", str(wp), "-r", "puma560", "--torque-safe", "-o", str(out)])
    assert result.exit_code == 0, result.output
    line = next(ln for ln in result.output.splitlines() if ln.startswith("torque-safe:"))
    assert "slowed segment 1" in line and "segment 2" in line and "(+0." in line
    assert pl.read_parquet(out / "verify.parquet")["passed"].all()
    assert runner.invoke(app, ["verify", str(out)]).exit_code == 0
