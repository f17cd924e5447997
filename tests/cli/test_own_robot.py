"""Bringing a robot no test data has: `ptp robot init` on generated URDFs (7-DOF arm, two-finger gripper,
continuous base joint, prismatic axis), then check, lock, plan and verify; the URDF's <limit> standing in
for the sheet's figures is labelled in `ptp limits` and the parquet results."""

import math
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin
import polars as pl
import pytest
from typer.testing import CliRunner

from ptp_tui.cli import app
from ptp_tui.errors import PtpError
from ptp_tui import dynamics
from ptp_tui.limits import velocity_limits
from ptp_tui.robot import load_robot
from urdfgen import ARM7, arm7_urdf, write_arm7

runner = CliRunner()
NAMES = [row[0] for row in ARM7]
# base_yaw beyond a turn (continuous), the telescope in metres
WAYPOINTS = "base_yaw,shoulder,upper_roll,telescope,elbow,wrist_roll,wrist_pitch\n" + "\n".join(
    ["0,0.3,0,0.05,-0.5,0,0.2", "7.5,-0.4,1.0,0.15,0.8,-1.0,-0.5", "-2.0,0.6,-1.5,0.0,1.2,2.0,1.0"]
) + "\n"


def ptp(*args: object, cwd: Path | None = None, env: dict | None = None) -> subprocess.CompletedProcess:
    """`ptp ARGS` as a real subprocess."""
    command = [sys.executable, "-m", "ptp_tui", *map(str, args)]
    return subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=cwd, env=env)


def init(tmp_path: Path, **options: bool) -> Path:
    """`ptp robot init` on the generated arm, into tmp_path/gen7."""
    urdf = write_arm7(tmp_path / "src", **options)
    result = runner.invoke(app, ["robot", "init", str(urdf), "--out", str(tmp_path / "gen7")])
    assert result.exit_code == 0, result.output
    return tmp_path / "gen7"


def add_to_joint(folder: Path, joint: str, lines: str) -> Path:
    """Insert sheet lines into joint `joint`'s table (right after its name)."""
    sheet = folder / "robot.toml"
    text = sheet.read_text()
    head = f'name = "{joint}"'
    start = text.index(head)
    end = text.index("\n", start)
    sheet.write_text(text[: end + 1] + lines + "\n" + text[end + 1 :])
    return folder


@pytest.fixture(scope="module")
def gen7(tmp_path_factory):
    return init(tmp_path_factory.mktemp("gen7"))


def test_init_lists_every_movable_joint_in_chain_order_and_locks_the_gripper(gen7):
    sheet = tomllib.loads((gen7 / "robot.toml").read_text())
    assert [j["name"] for j in sheet["joints"]] == NAMES
    assert sheet["locked"] == [{"name": "finger_joint1", "position": 0.0}, {"name": "finger_joint2", "position": 0.0}]
    assert all(set(j) == {"name"} for j in sheet["joints"])  # no rating invented: the URDF stands in
    text = (gen7 / "robot.toml").read_text()
    for line in text.splitlines():
        if re.match(r"\w+ = \[?-?\d", line):  # a number the sheet gives
            assert "[URDF]" in line or "assumed" in line or "TO FILL" in line, line
    assert (gen7 / "gen7.urdf").read_text() == arm7_urdf()


def test_the_urdf_stands_in_for_what_the_sheet_leaves_out(gen7):
    robot = load_robot(gen7)
    assert [j.rated_torque for j in robot.joints] == [row[5] for row in ARM7]
    np.testing.assert_array_equal(velocity_limits(robot), [row[6] for row in ARM7])
    assert all(j.from_urdf == ("rated_torque", "max_speed") for j in robot.joints)
    assert [j.continuous for j in robot.joints] == [True] + [False] * 6
    assert [j.prismatic for j in robot.joints] == [False] * 3 + [True] + [False] * 3
    assert robot.position_limits[0][0] == -math.inf and robot.position_limits[1][3] == 0.2


def test_locked_fingers_weigh_on_the_arm_as_pinocchio_says_of_the_whole_tree(tmp_path, gen7):
    """Oracle: RNEA on the full URDF model (fingers as joints at their locked opening) against the reduced one."""
    folder = init(tmp_path)
    sheet = folder / "robot.toml"
    sheet.write_text(sheet.read_text().replace("position = 0  # m", "position = 0.03  # m"))
    robot = load_robot(folder)
    full = pin.buildModelFromUrdf(str(folder / "gen7.urdf"))  # continuous base: (cos, sin) in q
    rng = np.random.default_rng(5)
    low = np.array([-4, -2, -2.9, 0, -2.5, -2.9, -2])
    for q in rng.uniform(low, -low + [0, 0, 0, 0.2, 0, 0, 0], (20, 7)):
        q_full = np.concatenate([[math.cos(q[0]), math.sin(q[0])], q[1:], [0.03, 0.03]])
        expected = pin.computeGeneralizedGravity(full, full.createData(), q_full)[:7]
        np.testing.assert_allclose(dynamics.gravity(robot, q), expected, rtol=1e-12, atol=1e-12)


def test_init_never_replaces_an_existing_sheet(gen7):
    before = (gen7 / "robot.toml").read_bytes()
    result = runner.invoke(app, ["robot", "init", str(gen7 / "gen7.urdf"), "--out", str(gen7)])
    assert result.exit_code == 2 and "already exists" in result.output
    assert (gen7 / "robot.toml").read_bytes() == before


def test_init_then_check_then_plan_then_verify_as_subprocesses(tmp_path):
    folder = init(tmp_path)
    check = ptp("robot", "check", folder)
    assert check.returncode == 0, check.stdout + check.stderr
    assert "to fill: joint base_yaw: rated_torque (the URDF's effort), max_speed (the URDF's velocity)" in check.stdout
    (tmp_path / "wp.csv").write_text(WAYPOINTS)
    planned = ptp("plan", tmp_path / "wp.csv", "-r", folder, "--out", tmp_path / "out", "--torque-safe")
    assert planned.returncode == 0, planned.stderr
    assert planned.stderr == ""
    verified = ptp("verify", tmp_path / "out")
    assert verified.returncode == 0, verified.stdout + verified.stderr
    segments = pl.read_parquet(tmp_path / "out" / "segments.parquet")
    assert set(segments["urdf_limits"]) == {"; ".join(f"{n}: rated_torque, max_speed" for n in NAMES)}
    assert segments.filter(pl.col("joint") == "base_yaw")["q_end"].to_list()[0] == 7.5


def test_the_urdf_stand_ins_are_labelled_in_limits_and_runs_parquet(tmp_path):
    folder = add_to_joint(init(tmp_path), "shoulder", 'rated_torque = 350.0\nmax_speed = "90 deg/s"')
    result = runner.invoke(app, ["limits", str(folder)])
    assert result.exit_code == 0, result.output
    assert "rated = the URDF's <limit effort> (the sheet gives none): base_yaw, upper_roll, telescope," in result.output
    (tmp_path / "wp.csv").write_text(WAYPOINTS)
    batch = ptp("batch", tmp_path / "wp.csv", "-r", folder, "--out", tmp_path / "batch")
    assert batch.returncode == 0, batch.stderr
    runs = pl.read_parquet(tmp_path / "batch" / "runs.parquet")
    label = runs["urdf_limits"][0]
    assert label.startswith("base_yaw: rated_torque, max_speed; upper_roll: rated_torque, max_speed;")
    assert "shoulder" not in label
    assert velocity_limits(load_robot(folder))[1] == pytest.approx(math.pi / 2, rel=1e-15)


def test_an_unlocked_mimic_joint_is_refused_with_its_name(tmp_path):
    folder = init(tmp_path)
    sheet = folder / "robot.toml"
    text = sheet.read_text()
    sheet.write_text(text[: text.index("[[locked]]")])
    with pytest.raises(PtpError, match=r"joint finger_joint2 mimics joint finger_joint1, .* lock it"):
        load_robot(folder)


def test_a_gripper_without_mimic_is_unplannable_until_locked(tmp_path):
    folder = init(tmp_path, mimic=False)
    sheet = folder / "robot.toml"
    text = sheet.read_text()
    sheet.write_text(text[: text.index("[[locked]]")])
    with pytest.raises(PtpError, match="not a serial chain: joint finger_joint2 hangs from"):
        load_robot(folder)


@pytest.mark.parametrize(
    ("position", "message"),
    [("0.5", "locked joint finger_joint1: position 0.5 is outside its URDF limits 0.0 .. 0.04"),
     ('"open"', "locked joint finger_joint1: position must be a finite number")],
)
def test_a_locked_position_is_checked(tmp_path, position, message):
    folder = init(tmp_path)
    sheet = folder / "robot.toml"
    sheet.write_text(sheet.read_text().replace("position = 0  # m", f"position = {position}  # m", 1))
    with pytest.raises(PtpError, match=message):
        load_robot(folder)


def test_a_continuous_joint_takes_the_sheets_limits(tmp_path):
    folder = add_to_joint(init(tmp_path), "base_yaw", "position_min = -3.0\nposition_max = 3.0")
    assert load_robot(folder).position_limits[1][0] == 3.0
    (tmp_path / "wp.csv").write_text(WAYPOINTS)
    result = ptp("plan", tmp_path / "wp.csv", "-r", folder)
    assert result.returncode == 1 and "base_yaw" in result.stderr and "7.5" in result.stderr


@pytest.mark.parametrize(
    ("joint", "value", "expected"),
    [("shoulder", '"45 deg/s"', math.pi / 4), ("shoulder", '"6 rpm"', math.pi / 5), ("shoulder", "1.5", 1.5),
     ("telescope", '"250 mm/s"', 0.25)],
)
def test_max_speed_as_vendors_publish_it(tmp_path, joint, value, expected):
    robot = load_robot(add_to_joint(init(tmp_path), joint, f"max_speed = {value}"))
    assert velocity_limits(robot)[NAMES.index(joint)] == pytest.approx(expected, rel=1e-15)
    assert "max_speed" not in robot.joints[NAMES.index(joint)].from_urdf


@pytest.mark.parametrize(
    ("joint", "value", "message"),
    [("telescope", '"90 deg/s"', "joint telescope: max_speed is in deg/s, but the joint is prismatic"),
     ("elbow", '"0.3 m/s"', "joint elbow: max_speed is in m/s, but the joint is revolute"),
     ("elbow", '"fast"', "joint elbow: max_speed 'fast': give a number and a unit"),
     ("elbow", '"90 deg"', "joint elbow: max_speed '90 deg': give a number and a unit"),
     ("elbow", "-2.0", "joint elbow: max_speed must be positive")],
)
def test_a_wrong_max_speed_is_named(tmp_path, joint, value, message):
    with pytest.raises(PtpError, match=message):
        load_robot(add_to_joint(init(tmp_path), joint, f"max_speed = {value}"))


def test_check_finds_a_drive_too_weak_for_gravity_and_a_speed_beyond_the_gearbox(tmp_path):
    folder = add_to_joint(init(tmp_path), "shoulder", "rated_torque = 60.0")
    add_to_joint(folder, "elbow", "max_speed = 2.5\ngearbox_max_output_speed = 15.0")  # 15 rpm = 1.571 rad/s
    result = ptp("robot", "check", folder)
    assert result.returncode == 1, result.stdout + result.stderr
    assert "problem: joint shoulder cannot hold the arm against gravity in " in result.stdout
    assert "problem: joint elbow: max_speed gives 2.5 rad/s, beyond the gearbox's max output speed 1.571" in result.stdout
    assert result.stdout.strip().endswith("2 problem(s), 7 joint(s) with figures still from the URDF")


def test_check_finds_ratings_beyond_the_urdfs_own_limits(tmp_path):
    folder = add_to_joint(init(tmp_path), "elbow", "rated_torque = 130.0\nmax_speed = 3.5")
    result = runner.invoke(app, ["robot", "check", str(folder)])
    assert result.exit_code == 1
    assert "joint elbow: rated_torque 130 N m is beyond the URDF's effort limit 120" in result.output
    assert "joint elbow: the sheet allows 3.5 rad/s, beyond the URDF's velocity limit 3" in result.output


def test_check_of_an_unloadable_folder_exits_2(tmp_path):
    result = runner.invoke(app, ["robot", "check", str(tmp_path)])
    assert result.exit_code == 2 and "not a robot folder" in result.output


def test_limits_at_a_weak_configuration_prints_the_table_and_marks_the_joint(tmp_path):
    folder = add_to_joint(init(tmp_path), "shoulder", "rated_torque = 60.0")
    at = "0,1.2,0,0.1,0,0,0"  # shoulder forward: the arm stretched out
    result = ptp("limits", folder, "--at", at)
    assert result.returncode == 0 and result.stderr == ""
    rows = {line.split()[0]: line for line in result.stdout.splitlines() if line.split()[:1] and line.split()[0] in NAMES}
    assert rows["shoulder"].endswith("! cannot hold itself") and "-" in rows["shoulder"].split()
    assert not rows["elbow"].endswith("! cannot hold itself")
    assert "! joint shoulder cannot hold itself against gravity at q = (" in result.stdout
    data = runner.invoke(app, ["limits", str(folder), "--at", at, "--json"])
    joints = {j["name"]: j for j in __import__("json").loads(data.output)["configurations"][0]["joints"]}
    assert joints["shoulder"]["holds"] is False and joints["shoulder"]["max_acceleration"] is None
    assert joints["elbow"]["holds"] is True and joints["elbow"]["max_acceleration"] > 0


def test_ptp_robots_searches_ptp_robots_folders_before_the_bundled_ones(tmp_path):
    mine, theirs = tmp_path / "mine", tmp_path / "theirs"
    init(mine)
    init(theirs)
    (theirs / "gen7").rename(theirs / "Gen7")
    env = {**os.environ, "PTP_ROBOTS": os.pathsep.join([str(mine), str(theirs)])}
    listed = ptp("robots", cwd=tmp_path, env=env)
    assert listed.returncode == 0, listed.stderr
    lines = listed.stdout.splitlines()
    assert lines[0].startswith("gen7 ") and "PTP_ROBOTS" in lines[0]
    assert lines[1].startswith("Gen7 ") and lines[1].endswith("(hidden by an earlier robot of this name)")
    assert [line.split()[0] for line in lines[2:]] == ["paper6", "puma560", "ur5e"] and "bundled" in lines[2]
    data = __import__("json").loads(ptp("robots", "--json", cwd=tmp_path, env=env).stdout)
    assert [(r["name"], r["origin"], r["shadowed"]) for r in data][:2] == [("gen7", "PTP_ROBOTS", False),
                                                                           ("Gen7", "PTP_ROBOTS", True)]
    assert data[0]["locked"] == ["finger_joint1", "finger_joint2"] and data[0]["joints"] == 7
    limits = ptp("limits", "UR5E", cwd=tmp_path, env=env)  # a bundled robot, by any case, beside PTP_ROBOTS
    assert limits.returncode == 0 and limits.stdout.startswith("ur5e:")
    missed = ptp("limits", "gen8", cwd=tmp_path, env=env)
    assert missed.returncode == 2 and missed.stderr.strip().endswith("did you mean gen7?")


def test_a_joint_with_neither_a_sheet_nor_a_urdf_rating_is_named(tmp_path):
    folder = init(tmp_path)
    urdf = folder / "gen7.urdf"
    urdf.write_text(urdf.read_text().replace('effort="120.0" velocity="3.0"', 'effort="0" velocity="0"'))
    with pytest.raises(PtpError, match=r"joint elbow: rated_torque is missing, and .*gen7.urdf gives no <limit effort>"):
        load_robot(folder)
    add_to_joint(folder, "elbow", "rated_torque = 100.0")
    with pytest.raises(PtpError, match=r"joint elbow: no speed: give max_speed .* gives no <limit velocity>"):
        load_robot(folder)
    add_to_joint(folder, "elbow", 'max_speed = "120 deg/s"')
    assert load_robot(folder).joints[4].from_urdf == ()


def test_a_ptp_robots_folder_that_does_not_exist_is_named_when_a_robot_is_not_found(tmp_path):
    env = {**os.environ, "PTP_ROBOTS": os.pathsep.join([str(tmp_path / "nope"), str(tmp_path)])}
    result = ptp("plan", "wp.csv", "-r", "mybot", cwd=tmp_path, env=env)
    assert result.returncode == 2
    assert result.stderr.strip().endswith(f"$PTP_ROBOTS names {tmp_path / 'nope'}, which is not a folder")


@pytest.mark.parametrize(
    ("urdf", "message"),
    [(None, "nope.urdf: no such URDF file"),
     ('<robot name="still"><link name="base"/></robot>', "still.urdf: no movable joint (revolute, continuous or")],
)
def test_init_refuses_a_urdf_with_nothing_to_plan(tmp_path, urdf, message):
    path = tmp_path / ("nope.urdf" if urdf is None else "still.urdf")
    if urdf is not None:
        path.write_text(urdf)
    result = ptp("robot", "init", path, "--out", tmp_path / "out")
    assert result.returncode == 2 and message in result.stderr and len(result.stderr.splitlines()) == 1
    assert not (tmp_path / "out").exists()
