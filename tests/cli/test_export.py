"""`ptp export`: every format, for every method, re-evaluates to the planned trajectory within 1e-12; the ROS 2
YAML is a JointTrajectory; the URScript streams at 500 Hz; refusals are one line; nothing is overwritten."""

import json
import math
import re
import subprocess
import sys

import numpy as np
import polars as pl
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from conftest import ROOT, TABLE6
from ptp_tui.api import plan_robot
from ptp_tui.cli import app
from ptp_tui.dataset import input_name
from ptp_tui.export.grid import grid_times
from ptp_tui.results import run_parameters, write_plan
from ptp_tui.robot import load_robot
from ptp_tui.waypoints import read_waypoints
from ptp_tui.continuous import parse_zone

UR5E = ROOT / "jobs" / "generated" / "ur5e_001.csv"
PLANS = {  # name: method, blend, zone
    "proposed": ("proposed", "through", None), "reference": ("reference", "through", None),
    "continuous": ("continuous", "through", None),
}
runner = CliRunner()


def plan_folder(folder, robot_name, waypoints, methods=PLANS):
    """Plan `waypoints` with every method into `folder` through the library; the planned trajectories by method."""
    robot = load_robot(robot_name)
    points = read_waypoints(waypoints, robot.joint_names, robot.position_limits).positions
    trajs = [plan_robot(robot, points, m, None, "paper", b, z) for m, b, z in methods.values()]
    write_plan(trajs, folder, 0.0, str(waypoints), run_parameters(robot, None, "paper"))
    return robot, {t.method: t for t in trajs}


@pytest.fixture(scope="module")
def paper6_plans(tmp_path_factory):
    folder = tmp_path_factory.mktemp("paper6")
    return folder, *plan_folder(folder, "paper6", TABLE6)


@pytest.fixture(scope="module")
def ur5e_plans(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ur5e")
    return folder, *plan_folder(folder, "ur5e", UR5E)


def export(*args):
    result = runner.invoke(app, ["export", *map(str, args)])
    return result


def assert_close(written, exact):
    assert np.max(np.abs(np.asarray(written) - exact), initial=0.0) <= 1e-12


@pytest.mark.parametrize("rate", [125.0, 250.0, 1000.0])
def test_csv_of_every_method_is_the_trajectory_on_a_uniform_grid(paper6_plans, tmp_path, rate):
    folder, robot, trajs = paper6_plans
    result = export(folder, "--format", "csv", "--rate", rate, "--out", tmp_path)
    assert result.exit_code == 0, result.output
    for method, traj in trajs.items():
        frame = pl.read_csv(tmp_path / f"table6.{method}.csv")
        t = frame["t"].to_numpy()
        assert t[0] == 0.0 and t[-1] == traj.total_time  # the last sample exactly at the end
        steps = np.diff(t)
        assert np.allclose(steps[:-1], 1 / rate, rtol=0, atol=1e-12) and 0 < steps[-1] <= 1 / rate + 1e-6
        state = traj.evaluate(t)
        columns = (("q", "position", "rad"), ("qd", "velocity", "rad/s"), ("qdd", "acceleration", "rad/s^2"))
        for field, quantity, unit in columns:
            columns = [f"{j}_{quantity}_{unit}" for j in robot.joint_names]
            assert_close(frame.select(columns).to_numpy(), getattr(state, field))
        assert not any("torque" in c for c in frame.columns)  # paper6 has no model


def test_csv_in_degrees_converts_angles(paper6_plans, tmp_path):
    folder, robot, trajs = paper6_plans
    assert export(folder, "--degrees", "--out", tmp_path).exit_code == 0
    frame = pl.read_csv(tmp_path / "table6.proposed.csv")
    state = trajs["proposed"].evaluate(frame["t"].to_numpy())
    assert_close(frame.select([f"{j}_velocity_deg/s" for j in robot.joint_names]).to_numpy(), np.degrees(state.qd))


def test_csv_torques_are_rnea_with_friction(ur5e_plans, tmp_path):
    import pinocchio as pin

    folder, robot, trajs = ur5e_plans
    assert export(folder, "--rate", 125, "--out", tmp_path).exit_code == 0
    frame = pl.read_csv(tmp_path / "ur5e_001.proposed.csv")
    state = trajs["proposed"].evaluate(frame["t"].to_numpy())
    data = robot.model.createData()
    tau = np.array([pin.rnea(robot.model, data, q, qd, qdd) for q, qd, qdd in zip(state.q, state.qd, state.qdd)])
    tau += np.array([j.viscous_friction for j in robot.joints]) * state.qd
    tau += np.array([j.coulomb_friction for j in robot.joints]) * np.sign(state.qd)
    written = frame.select([f"{j}_torque_Nm" for j in robot.joint_names]).to_numpy()
    assert np.max(np.abs(written - tau)) <= 1e-9 * (1 + np.abs(tau).max())


def test_ros2_yaml_is_a_joint_trajectory_of_the_exact_motion(paper6_plans, tmp_path):
    folder, robot, trajs = paper6_plans
    result = export(folder, "--format", "ros2", "--rate", 250, "--out", tmp_path)
    assert result.exit_code == 0, result.output
    for method, traj in trajs.items():
        msg = yaml.safe_load((tmp_path / f"table6.{method}.trajectory.yaml").read_text())
        assert yaml.safe_load((tmp_path / f"table6.{method}.goal.yaml").read_text()) == {"trajectory": msg}
        assert json.loads((tmp_path / f"table6.{method}.trajectory.json").read_text()) == msg
        assert set(msg) == {"header", "joint_names", "points"}
        assert msg["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
        assert msg["joint_names"] == list(robot.joint_names)
        points = msg["points"]
        for p in points:
            assert set(p) == {"positions", "velocities", "accelerations", "effort", "time_from_start"}
            assert all(type(x) is float for key in ("positions", "velocities", "accelerations") for x in p[key])
            assert all(len(p[key]) == 6 for key in ("positions", "velocities", "accelerations")) and p["effort"] == []
            d = p["time_from_start"]
            assert set(d) == {"sec", "nanosec"} and type(d["sec"]) is int and 0 <= d["nanosec"] < 10**9
        ns = np.array([p["time_from_start"]["sec"] * 10**9 + p["time_from_start"]["nanosec"] for p in points])
        t = grid_times(traj.total_time, 250.0)
        assert np.array_equal(ns[:-1], np.arange(len(ns) - 1) * 4_000_000)
        assert abs(ns[-1] - traj.total_time * 1e9) <= 0.5
        state = traj.evaluate(t)
        for key, field in (("positions", "q"), ("velocities", "qd"), ("accelerations", "qdd")):
            assert_close([p[key] for p in points], getattr(state, field))


def test_urscript_streams_servoj_at_500_hz(ur5e_plans, tmp_path):
    folder, robot, trajs = ur5e_plans
    result = export(folder, "--format", "urscript", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    for method, traj in trajs.items():
        lines = (tmp_path / f"ur5e_001.{method}.script").read_text().splitlines()
        name = f"ptp_ur5e_001_{method}"
        assert lines[0] == f"def {name}():" and lines[-2:] == ["end", f"{name}()"] and lines[-3] == "  stopj(2.0)"
        assert lines[2].startswith("  movej([")
        servo = [re.fullmatch(r"  servoj\(\[(.*)\], 0, 0, 0\.002, 0\.03, 300\)", line) for line in lines[3:-3]]
        assert all(servo)
        q = np.array([[float(x) for x in m.group(1).split(", ")] for m in servo])
        t = grid_times(traj.total_time, 500.0)
        assert len(q) == len(t) == math.ceil((traj.total_time - 1e-6) * 500) + 1
        assert_close(q, traj.evaluate(t).q)
        assert_close([float(x) for x in lines[2][len("  movej(["):lines[2].index("]")].split(", ")], traj.waypoints[0])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--format", "urscript"), "robot paper6 is not a Universal Robots arm"),
        (("--format", "ros2", "--rate", "300"), "--rate 300 Hz has a step of 3.33333e+06 ns"),
        (("--format", "ros2", "--degrees"), "--degrees applies to --format csv"),
        (("--format", "xml"), "--format 'xml' is unknown"),
        (("--rate", "0"), "--rate must be a positive number of Hz"),
        (("--rate", "1e9"), "more than 1e+07 values; lower --rate"),
    ],
)
def test_what_a_format_cannot_serve_is_one_line(paper6_plans, tmp_path, args, message):
    folder, _, _ = paper6_plans
    result = export(folder, *args, "--out", tmp_path / "x")
    assert result.exit_code == 2 and message in result.output and len(result.output.splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_urscript_refuses_another_rate(ur5e_plans, tmp_path):
    result = export(ur5e_plans[0], "--format", "urscript", "--rate", 250, "--out", tmp_path)
    assert result.exit_code == 2
    assert "streams at the UR controller's 500 Hz; --rate 250 cannot be served" in result.output


def test_an_earlier_export_is_replaced_only_with_force(paper6_plans, tmp_path):
    folder, _, _ = paper6_plans
    assert export(folder, "--out", tmp_path, "--rate", 125).exit_code == 0
    target = tmp_path / "table6.reference.csv"
    target.write_text("mine")
    result = export(folder, "--out", tmp_path)
    assert result.exit_code == 1 and f"{tmp_path / 'table6.proposed.csv'}: exists; pass --force" in result.output
    assert target.read_text() == "mine"
    assert export(folder, "--out", tmp_path, "--force").exit_code == 0 and target.read_text().startswith("t,")


def test_a_folder_without_results_is_refused(tmp_path):
    result = export(tmp_path)
    assert result.exit_code == 2 and "no segments*.parquet" in result.output


def test_zone_blending_and_batch_parts_export_too(tmp_path):
    """A batch part (segments-<part>.parquet) is exported under each input's name; the zone-blended method
    re-evaluates exactly too."""
    zone = {"continuous": ("continuous", "zone", parse_zone("10%"))}
    _, trajs = plan_folder(tmp_path / "batch", "paper6", TABLE6, zone)
    (tmp_path / "batch" / "segments.parquet").rename(tmp_path / "batch" / "segments-table6_csv.parquet")
    assert export(tmp_path / "batch", "--format", "ros2").exit_code == 0
    name = input_name(pl.read_parquet(tmp_path / "batch" / "segments-table6_csv.parquet")["source"][0])
    msg = json.loads((tmp_path / "batch" / "export" / f"{name}.continuous.trajectory.json").read_text())
    t = grid_times(trajs["continuous"].total_time, 500.0)
    assert_close([p["positions"] for p in msg["points"]], trajs["continuous"].evaluate(t).q)


def test_export_as_a_subprocess_prints_only_its_lines(paper6_plans, tmp_path):
    folder, _, _ = paper6_plans
    run = subprocess.run([sys.executable, "-m", "ptp_tui", "export", str(folder), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and run.stderr == ""
    assert run.stdout.splitlines() == [f"wrote {tmp_path / f'table6.{m}.csv'}" for m in PLANS]
    again = subprocess.run([sys.executable, "-m", "ptp_tui", "export", str(folder), "--out", str(tmp_path)],
                           capture_output=True, text=True, timeout=120)
    assert again.returncode == 1 and again.stderr.count("\n") == 1 and "exists; pass --force" in again.stderr


@settings(max_examples=200)
@given(st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=6, max_size=6))
def test_ros2_numbers_read_back_as_the_same_floats_in_yaml_and_json(row):
    """Every finite float, the shortest text that reads back to it, with a decimal point for YAML 1.1."""
    from ptp_tui.export.ros2 import _vectors
    from ptp_tui.export.urscript import _vectors as ur_vectors

    text = _vectors(np.array([row]))[0]
    assert yaml.safe_load(f"[{text}]") == row and json.loads(f"[{text}]") == row
    if max(map(abs, row)) < 1e6:  # joint positions: URScript's fixed point within 1e-15 of them
        fixed = [float(x) for x in ur_vectors(np.array([row]))[0].split(", ")]
        assert np.max(np.abs(np.array(fixed) - row)) <= 1e-15 * (1 + max(map(abs, row)))


def test_a_full_disk_keeps_the_earlier_export_whole_and_leaves_no_partial_file(paper6_plans, tmp_path, monkeypatch):
    import errno

    from ptp_tui.export import ros2

    folder, _, _ = paper6_plans
    assert export(folder, "--format", "ros2", "--out", tmp_path).exit_code == 0
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}

    def full_disk(grid, names, path):  # the third file of the first trajectory runs out of space half-way
        path.write_text('{"header": ')
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(ros2, "write_json", full_disk)
    result = export(folder, "--format", "ros2", "--rate", 250, "--out", tmp_path, "--force")
    assert result.exit_code == 1
    path = tmp_path / "table6.proposed.trajectory.json"
    assert result.output == f"error: cannot write results: {path}: No space left on device\n"
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before  # old files whole, no temporary left


def test_results_without_a_recorded_robot_take_robot(tmp_path):
    """The TUI saves results of an unknown robot without one: --robot names it (for torques, the UR check)."""
    robot, trajs = plan_folder(tmp_path, "ur5e", UR5E, {"proposed": PLANS["proposed"]})
    write_plan(list(trajs.values()), tmp_path, 0.0, str(UR5E))  # no run parameters
    assert "no robot is recorded" in export(tmp_path).output
    assert export(tmp_path, "--robot", "ur5e", "--format", "urscript").exit_code == 0
