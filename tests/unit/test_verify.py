"""verify.py: trajectories built to break exactly one limit find exactly that violation; clean plans
pass; torques match pinocchio's RNEA computed here on the written samples; verify.parquet and the CLI."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pinocchio as pin
import polars as pl
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from typer.testing import CliRunner

from conftest import TABLE6
from ptp_tui.cli import app
from ptp_tui.limits import segment_limits
from ptp_tui.planner import SegmentLimits, State, Trajectory, plan
from ptp_tui.results import VERIFY_SCHEMA, samples_frame, verify_frame
from ptp_tui.robot import load_robot
from ptp_tui.verify import QUANTITIES, check_times, joint_torques, verify, verify_plan

runner = CliRunner()
ROBOTS = ("puma560", "ur5e")


@pytest.fixture(scope="module")
def robots():
    return {name: load_robot(name) for name in ROBOTS}


def strong(robot):
    """The robot with rated and peak torques far above anything its motions need, so only kinematics can fail."""
    return replace(robot, joints=tuple(replace(j, rated_torque=1e6, peak_torque=1e6) for j in robot.joints))


def random_waypoints(robot, unit: np.ndarray) -> np.ndarray:
    """Waypoints from numbers in [0, 1], inside the position limits (and within +-3 rad)."""
    low, high = (np.clip(x, -3.0, 3.0) for x in robot.position_limits)
    return low + unit * (high - low)


def failing(report) -> set[tuple[str, int, str]]:
    return {(v.quantity, v.segment, v.joint) for v in report.violations()}


# --- clean plans pass --------------------------------------------------------------------------


@pytest.mark.parametrize("config", ["A", "B", "C"])
@pytest.mark.parametrize("method", ["proposed", "reference"])
def test_table6_plans_pass_every_check(paper6, table6, config, method):
    limits = segment_limits(paper6, table6, config)
    report = verify(plan(table6, limits, paper6.joint_names, method), paper6, limits)
    assert report.ok, report.violations()[:3]
    assert report.quantities == tuple(q for q in QUANTITIES if "torque" not in q)  # no model: no torque rows
    assert report.value.shape == (len(report.quantities), 8, 6)
    for q in ("velocity", "acceleration", "jerk") if method == "proposed" else ("velocity",):
        assert report.worst(q).utilisation == pytest.approx(1.0, abs=1e-12)  # the plan uses its limits fully


def test_reference_is_checked_against_the_joints_own_limits(paper6, table6):
    limits = segment_limits(paper6, table6, "C")
    traj = plan(table6, limits, paper6.joint_names, "reference")
    report = verify(traj, paper6, limits)
    row = report.row("acceleration")
    np.testing.assert_array_equal(report.limit[row], limits.acceleration)  # not traj.limits, the smallest
    assert not np.array_equal(traj.limits.acceleration, limits.acceleration)
    assert report.worst("acceleration").utilisation < 0.7


@given(unit=arrays(float, st.tuples(st.integers(2, 5), st.just(6)), elements=st.floats(0, 1)),
       method=st.sampled_from(["proposed", "reference"]), name=st.sampled_from(["paper6", *ROBOTS]))
def test_random_plans_pass_every_kinematic_check(robots, paper6, unit, method, name):
    robot = paper6 if name == "paper6" else robots[name]
    wp = random_waypoints(robot, unit)
    limits = segment_limits(robot, wp)
    report = verify(plan(wp, limits, robot.joint_names, method), strong(robot), limits)
    assert report.ok, report.violations()[:3]
    assert report.utilisation[report.row("waypoint")].max() == 0.0  # waypoints are reached exactly


# --- one broken limit, one violation ------------------------------------------------------------


def test_too_much_jerk_is_the_only_violation(paper6, table6):
    limits = segment_limits(paper6, table6, "C")
    hand_made = plan(table6, SegmentLimits(limits.velocity, limits.acceleration, 2.0 * limits.jerk), paper6.joint_names)
    report = verify(hand_made, paper6, limits)
    jerk = np.abs(hand_made.dsf) * hand_made.planned.jerk  # each joint's jerk in each segment
    expected = {("jerk", k, paper6.joint_names[j]) for k, j in zip(*np.nonzero(jerk > limits.jerk * (1 + 1e-9)))}
    assert expected and failing(report) == expected
    for v in report.violations():
        k, j = v.segment, paper6.joint_names.index(v.joint)
        assert abs(v.value) == pytest.approx(jerk[k, j], rel=1e-12)
        assert v.limit == limits.jerk[k, j]
        assert hand_made.start_times[k] <= v.time <= hand_made.start_times[k] + hand_made.durations[k]


def test_a_waypoint_past_its_position_limit_is_the_only_violation(robots):
    robot = strong(robots["puma560"])
    low, high = robot.position_limits
    wp = np.array([robot.home, robot.home, robot.home])
    wp[1, 2] = high[2] + 0.1  # joint j3, 0.1 rad past its upper limit
    limits = segment_limits(robots["puma560"], np.clip(wp, low, high))
    traj = plan(wp, limits, robot.joint_names)
    report = verify(traj, robot, limits)
    assert failing(report) == {("position", 0, "j3"), ("position", 1, "j3")}
    worst = report.worst("position")
    assert (worst.value, worst.limit, worst.segment) == (wp[1, 2], high[2], 0)
    assert worst.time == pytest.approx(traj.waypoint_times[1], abs=1e-8)  # at the waypoint (or 1 ns before, at rest)


def test_torque_beyond_rating_is_the_only_violation(robots):
    ur5e = robots["ur5e"]
    wp = random_waypoints(ur5e, np.random.default_rng(7).uniform(size=(4, 6)))
    limits = segment_limits(ur5e, wp)
    traj = plan(wp, limits, ur5e.joint_names)
    peaks = np.abs(joint_torques(ur5e, traj.evaluate(check_times(traj)))).max(axis=0)
    weak = strong(ur5e)
    weak = replace(weak, joints=tuple(replace(j, rated_torque=0.9 * peaks[1]) if i == 1 else j for i, j in enumerate(weak.joints)))
    report = verify(traj, weak, limits)
    assert {(q, j) for q, _, j in failing(report)} == {("torque", "shoulder_lift_joint")}
    worst = report.worst("torque")
    assert abs(worst.value) == pytest.approx(peaks[1], rel=1e-12) and worst.limit == 0.9 * peaks[1]
    assert worst.utilisation == pytest.approx(1 / 0.9, rel=1e-12)


@dataclass(frozen=True)
class Bumped:
    """A trajectory with a tent added to one joint's `order`-th derivative between t0 and t2 (peak at t1),
    integrated so that lower derivatives stay continuous; nothing changes outside [t0, t2]."""

    base: Trajectory
    joint: int
    order: int  # 0: a position step on [t0, t1), 1: a velocity jump, 2: an acceleration jump
    t: tuple[float, float, float]
    size: float

    def __getattr__(self, name: str) -> Any:
        return getattr(self.base, name)

    def phase_times(self) -> np.ndarray:
        return np.unique(np.concatenate([self.base.phase_times(), self.t]))

    def evaluate(self, t: np.ndarray) -> State:
        state = self.base.evaluate(t)
        t0, t1, t2 = self.t
        t = np.atleast_1d(t)
        if self.order == 0:
            bump = [np.where((t >= t0) & (t < t1), self.size, 0.0), 0 * t, 0 * t, 0 * t]
        else:  # a +size, -2 size, +size step in the order-th derivative: back to zero by t2 in all lower ones
            step = self.size * ((t >= t0) * 1.0 - 2.0 * (t >= t1) + (t >= t2))
            ramp = self.size * (np.clip(t, t0, t1) - t0 - (np.clip(t, t1, t2) - t1))
            bump = [ramp, step, 0 * t, 0 * t] if self.order == 1 else [0 * t, ramp, step, 0 * t]
            if self.order == 2:  # position stays continuous with the velocity ramp integrated
                bump[0] = self.size * (0.5 * (np.clip(t, t0, t1) - t0) ** 2 + (t1 - t0) * (np.clip(t, t1, t2) - t1)
                                       - 0.5 * (np.clip(t, t1, t2) - t1) ** 2)
        arrays = [getattr(state, f).copy() for f in ("q", "qd", "qdd", "qddd")]
        for x, b in zip(arrays, bump):
            x[:, self.joint] += b
        return State(*arrays)


@pytest.mark.parametrize("order", [0, 1])
def test_a_jump_is_found_as_a_discontinuity_and_nothing_else(paper6, table6, order):
    limits = segment_limits(paper6, table6, "C")
    traj = plan(table6, limits, paper6.joint_names)
    start = traj.start_times[1]
    times = (start + 0.1, start + 0.2, start + 0.3)  # inside segment 2, J4 never moves in table 6
    report = verify(Bumped(traj, 3, order, times, 1e-3), paper6, limits)
    name = ("continuity_position", "continuity_velocity")[order]
    assert {(q, k, j) for q, k, j in failing(report)} == {(name, 1, "J4")}
    assert abs(report.worst(name).value) == pytest.approx(1e-3 * (1, 2)[order], rel=1e-6)
    assert report.worst(name).time in times


@dataclass(frozen=True)
class Retargeted:
    """A trajectory that claims other waypoints than the ones its motion goes through."""

    base: Trajectory
    waypoints: np.ndarray

    def __getattr__(self, name: str) -> Any:
        return getattr(self.base, name)


def test_a_missed_waypoint_is_the_only_violation(paper6, table6):
    limits = segment_limits(paper6, table6, "C")
    traj = plan(table6, limits, paper6.joint_names)
    target = traj.waypoints.copy()
    target[3, 1] += 1e-6
    report = verify(Retargeted(traj, target), paper6, limits)  # the motion still goes to the old waypoint
    assert failing(report) == {("waypoint", 2, "J2")}
    miss = report.worst("waypoint")
    assert miss.value == pytest.approx(-1e-6, rel=1e-6) and miss.time == traj.waypoint_times[3]


# --- torque against an independent RNEA ----------------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_torques_match_rnea_on_the_written_samples(robots, tmp_path, name):
    robot = robots[name]
    wp = random_waypoints(robot, np.random.default_rng(3).uniform(size=(4, 6)))
    traj = plan(wp, segment_limits(robot, wp), robot.joint_names)
    samples_frame(traj, 1000.0, "x").write_parquet(tmp_path / "samples.parquet")
    back = pl.read_parquet(tmp_path / "samples.parquet")
    wide = {c: back.pivot(on="joint", index="t", values=c).sort("t") for c in ("q", "qd", "qdd")}
    t = wide["q"]["t"].to_numpy()
    q, qd, qdd = (wide[c].select(list(robot.joint_names)).to_numpy() for c in ("q", "qd", "qdd"))

    model = pin.buildModelFromUrdf(str(robot.folder / f"{name}.urdf"))  # built here, not taken from the robot
    model.gravity.linear = np.array(robot.gravity)
    model.armature = np.array([j.motor_inertia * j.gear_ratio**2 for j in robot.joints])
    data = model.createData()
    viscous = np.array([j.viscous_friction for j in robot.joints])
    coulomb = np.array([j.coulomb_friction for j in robot.joints])
    expected = np.array([pin.rnea(model, data, *x) for x in zip(q, qd, qdd)]) + viscous * qd + coulomb * np.sign(qd)

    got = joint_torques(robot, State(q, qd, qdd, np.zeros_like(q)))
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-9)
    report = verify_plan(robot, traj, times=t)
    row = report.row("torque")
    seg = traj.segment_at(t)
    for k in range(traj.n_segments):
        written = np.abs(expected[seg == k]).max(axis=0)
        peak = np.abs(report.value[row, k])
        assert np.all(peak >= written - 1e-9)  # the written samples are among those checked
        assert np.all(peak <= written * 1.001 + 1e-9)  # and the densest peak is not far from them


@given(seed=st.integers(0, 2**32 - 1))
def test_worst_samples_are_the_brute_force_maxima(robots, seed):
    robot = robots["puma560"]
    rng = np.random.default_rng(seed)
    wp = random_waypoints(robot, rng.uniform(size=(rng.integers(2, 5), 6)))
    traj = plan(wp, segment_limits(robot, wp), robot.joint_names)
    limits = segment_limits(robot, wp)
    report = verify(traj, robot, limits)
    t = check_times(traj)
    state = traj.evaluate(t)
    seg = traj.segment_at(t)
    rated = np.array([j.rated_torque for j in robot.joints])
    for name, x, limit in (("velocity", state.qd, limits.velocity[seg]), ("torque", joint_torques(robot, state), rated)):
        row = report.row(name)
        for k in range(traj.n_segments):
            block, use = x[seg == k], (np.abs(x) / limit)[seg == k]
            i = use.argmax(axis=0)  # the first sample of highest utilisation
            cols = np.arange(6)
            np.testing.assert_array_equal(report.utilisation[row, k], use[i, cols])
            np.testing.assert_array_equal(report.value[row, k], block[i, cols])
            np.testing.assert_array_equal(report.time[row, k], t[seg == k][i])


# --- verify.parquet -------------------------------------------------------------------------------


def test_verify_frame_has_a_row_per_segment_joint_and_quantity(robots, tmp_path):
    robot = robots["puma560"]
    wp = random_waypoints(robot, np.random.default_rng(5).uniform(size=(3, 6)))
    report = verify_plan(robot, plan(wp, segment_limits(robot, wp), robot.joint_names))
    frame = verify_frame(report, "src.csv")
    frame.write_parquet(tmp_path / "verify.parquet")
    back = pl.read_parquet(tmp_path / "verify.parquet")
    assert back.schema == pl.Schema(VERIFY_SCHEMA)
    assert back.height == 2 * 6 * len(report.quantities)
    worst = back.group_by("quantity", "joint").agg(pl.col("utilisation").max())
    for f in report.peaks():
        row = worst.filter(pl.col("quantity") == f.quantity, pl.col("joint") == f.joint)
        assert row["utilisation"][0] == f.utilisation
    assert back["passed"].all() == report.ok
    assert set(back["unit"]) >= {"rad", "rad/s", "N m"}


# --- the command line -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def puma_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("wp") / "puma.csv"
    path.write_text("j1,j2,j3,j4,j5,j6\n0,1.5,-1.5,0,0,0\n1,1,-1,1,1,1\n0,0.5,-0.5,0,0,0\n")
    return path


def test_plan_verifies_by_default_and_writes_verify_parquet(tmp_path):
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-m", "proposed", "-m", "reference", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert result.output.count("verification passed") == 2
    frame = pl.read_parquet(out / "verify.parquet")
    assert frame["passed"].all() and set(frame["method"]) == {"proposed", "reference"}
    again = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-o", str(out), "--no-verify"])
    assert again.exit_code == 0 and "verification" not in again.output
    assert not (out / "verify.parquet").exists()  # no stale report beside new results


def test_a_failing_plan_exits_1_naming_joint_quantity_time_and_value(puma_file, tmp_path):
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(puma_file), "-r", "puma560", "-o", str(out)])
    assert result.exit_code == 1
    last = result.output.strip().splitlines()[-1]
    assert last.startswith("error: ") and "verification failed: torque of joint j1 in segment 1 at t = 0.13" in last
    assert "N m against limit 48.8 N m" in last
    frame = pl.read_parquet(out / "verify.parquet")  # written anyway, marked failed
    assert not frame["passed"].all()
    assert set(frame.filter(~pl.col("passed"))["quantity"]) == {"torque"}
    assert (out / "segments.parquet").is_file() and (out / "samples.parquet").is_file()


def test_plan_json_carries_the_verification(puma_file):
    result = runner.invoke(app, ["plan", str(puma_file), "-r", "puma560", "--json"])
    assert result.exit_code == 1
    data = json.loads(result.output[: result.output.rindex("}") + 1])
    [check] = data["verification"]
    assert check["passed"] is False and check["violations"][0]["quantity"] == "torque"
    assert len(check["peaks"]) == 6 * 10


def test_verify_command_rechecks_written_results(puma_file, tmp_path):
    good, bad = tmp_path / "good", tmp_path / "bad"
    assert runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-m", "proposed", "-m", "reference", "-o", str(good)]).exit_code == 0
    runner.invoke(app, ["plan", str(puma_file), "-r", "puma560", "-o", str(bad), "--no-verify"])
    result = runner.invoke(app, ["verify", str(good)])
    assert result.exit_code == 0, result.output
    assert result.output.count("samples.parquet holds this trajectory") == 2 and "peaks:" in result.output
    result = runner.invoke(app, ["verify", str(bad), "--write"])
    assert result.exit_code == 1 and "torque of joint j1 in segment 1" in result.output.splitlines()[-1]
    assert not pl.read_parquet(bad / "verify.parquet")["passed"].all()


def test_verify_command_finds_tampered_results(tmp_path):
    out = tmp_path / "out"
    runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-o", str(out)])
    samples = pl.read_parquet(out / "samples.parquet")
    samples.with_columns(pl.when(pl.col("t") > 1.0).then(pl.col("qd") * 1.001).otherwise(pl.col("qd")).alias("qd")).write_parquet(out / "samples.parquet")
    result = runner.invoke(app, ["verify", str(out), "--brief"])
    assert result.exit_code == 1 and "samples.parquet DIFFERS" in result.output
    segments = pl.read_parquet(out / "segments.parquet")
    segments.with_columns(pl.col("planned_jerk") * 2).write_parquet(out / "segments.parquet")
    result = runner.invoke(app, ["verify", str(out), "--brief", "--json"])
    assert result.exit_code == 1
    found = json.loads(result.output[: result.output.rindex("]") + 1])[0]["violations"]
    assert {"jerk", "acceleration"} <= {v["quantity"] for v in found}


def test_verify_command_reads_every_part_of_a_batch_folder(puma_file, tmp_path):
    batch = tmp_path / "batch"
    batch.mkdir()
    for part, args in (("-a", [str(TABLE6), "-r", "paper6"]), ("-b", [str(puma_file), "-r", "puma560", "--no-verify"])):
        runner.invoke(app, ["plan", *args, "-o", str(tmp_path / part)])
        for table in ("segments", "samples"):
            (tmp_path / part / f"{table}.parquet").rename(batch / f"{table}{part}.parquet")
    result = runner.invoke(app, ["verify", str(batch), "--brief", "--write"])
    assert result.exit_code == 1, result.output
    assert "samples-a.parquet holds this trajectory" in result.output and "samples-b.parquet holds" in result.output
    assert "2 trajectories: 1 passed, 1 failed" in result.output
    assert "puma.csv (proposed): verification failed: torque of joint j1" in result.output.splitlines()[-1]
    assert pl.read_parquet(batch / "verify-a.parquet")["passed"].all()
    assert not pl.read_parquet(batch / "verify-b.parquet")["passed"].all()


def test_verify_command_errors(tmp_path):
    result = runner.invoke(app, ["verify", str(tmp_path / "nowhere")])
    assert result.exit_code == 2 and "no such folder" in result.output
    result = runner.invoke(app, ["verify", str(tmp_path)])
    assert result.exit_code == 2 and "no segments*.parquet" in result.output


def test_verify_runs_as_a_real_process(tmp_path):
    out = tmp_path / "out"
    run = [sys.executable, "-c", "from ptp_tui.cli import main; main()"]
    done = subprocess.run([*run, "plan", str(TABLE6), "-r", "paper6", "-o", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    done = subprocess.run([*run, "verify", str(out), "--brief"], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.startswith("verification passed: proposed"), done.stderr
