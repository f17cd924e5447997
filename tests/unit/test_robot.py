"""Robot folders with a URDF: the bundled real arms load, and every broken folder gives one clear error."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ptp_tui.errors import PtpError
from ptp_tui.robot import load_robot
from helpers import BUNDLED, ROBOTS, ROOT, TABLE6, variant


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_real_robots_load_with_a_model(name):
    robot = load_robot(name)
    assert robot.has_dynamics and robot.n_joints == 6 and robot.model.nq == 6
    assert tuple(robot.model.names[1:]) == robot.joint_names
    assert robot.home is not None and all(not j.prismatic for j in robot.joints)


def test_puma560_position_limits_come_from_its_urdf():
    low, high = load_robot("puma560").position_limits
    np.testing.assert_allclose(np.degrees(high), [160, 110, 135, 266, 100, 266], rtol=1e-14)
    np.testing.assert_array_equal(low, -high)


def test_ur5e_drive_sheet_numbers():
    robot = load_robot("ur5e")
    assert [j.rated_torque for j in robot.joints] == [120.0] * 3 + [22.4] * 3  # 0.8 x 150 and 0.8 x 28
    np.testing.assert_allclose(robot.position_limits[1], [2 * math.pi] * 6, rtol=1e-14)


BROKEN = {
    "missing_urdf": ["missing_urdf/absent.urdf", "no such URDF file"],
    "unknown_joint": ["unknown_joint/robot.toml", "joint wrist is not a movable joint of", "shoulder, elbow"],
    "zero_torque": ["zero_torque/robot.toml", "joint shoulder: rated_torque must be positive, got 0.0"],
    "negative_speed": ["negative_speed/robot.toml", "joint shoulder: motor_rated_speed must be positive, got -3000.0"],
    "tree": ["tree/tree.urdf", "not a serial chain", "joint right hangs from the base, not from left"],
}


@pytest.mark.parametrize("folder", sorted(BROKEN))
def test_broken_folder_gives_one_clear_error(folder):
    with pytest.raises(PtpError) as info:
        load_robot(ROBOTS / folder)
    message = str(info.value)
    assert "\n" not in message
    for part in BROKEN[folder]:
        assert part in message


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"gear_ratio = 100.0                # made up": "gear_ratio = 0"}, "joint shoulder: gear_ratio must be positive"),
        (
            {"gearbox_max_output_speed = 80.0   # made up": "gearbox_max_output_speed = -80.0"},
            "joint elbow: gearbox_max_output_speed must be positive",
        ),
        ({"rated_torque = 20.0               # made up": "rated_torque = -1"}, "joint elbow: rated_torque must be positive"),
        (
            {"gear_ratio = 100.0                # made up\n": ""},
            "joint shoulder: gear_ratio is missing (needed to derive its limits)",
        ),
        ({'urdf = "planar2.urdf"': 'urdf = "other.urdf"'}, "other.urdf: no such URDF file"),
    ],
)
def test_bad_drive_data_is_named(tmp_path, change, expected):
    with pytest.raises(PtpError) as info:
        load_robot(variant(tmp_path, "planar2", change))
    assert expected in str(info.value)


@pytest.mark.parametrize("folder", sorted(BROKEN))
def test_broken_folder_on_the_command_line_is_one_red_line(tmp_path, folder):
    wp = tmp_path / "wp.csv"
    wp.write_text("0,0\n0.1,0.1\n")
    run = subprocess.run(
        [sys.executable, "-m", "ptp_tui", "plan", str(wp), "--robot", str(ROBOTS / folder)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == 2
    assert run.stdout == ""
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and BROKEN[folder][-1] in lines[0]


def test_readme_table6_times_on_the_real_robots():
    from ptp_tui.api import plan_robot
    from ptp_tui.waypoints import read_waypoints

    text = (ROOT / "README.md").read_text()
    start = text.index("**The paper's Table 6 on real robots.**")
    section = text[start : text.index("\n## ", start)]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip().strip("*") for c in line.strip().strip("|").split("|")]
        if line.startswith("| ") and cells[0] not in ("segment", "---:"):
            rows[cells[0]] = [float(c) for c in cells[1:]]
    columns = [("ur5e", "paper"), ("ur5e", "coupled"), ("puma560", "paper"), ("puma560", "coupled")]
    for c, (name, accel) in enumerate(columns):
        robot = load_robot(name)
        wp = read_waypoints(TABLE6, robot.joint_names, robot.position_limits)  # inside the arm's limits
        proposed, reference = (plan_robot(robot, wp.positions, m, accel=accel) for m in ("proposed", "reference"))
        times = [*proposed.durations, proposed.total_time]
        assert [rows[k][c] for k in [*map(str, range(1, 9)), "total"]] == [round(t, 4) for t in times]
        assert rows["reference total"][c] == round(reference.total_time, 4)


def test_a_robot_is_found_by_name_under_the_working_folders_robots(tmp_path, monkeypatch):
    import shutil

    shutil.copytree(ROOT / "robots" / "paper6", tmp_path / "robots" / "mine")
    monkeypatch.chdir(tmp_path)
    assert load_robot("mine").folder == Path("robots") / "mine"
    with pytest.raises(PtpError, match="no bundled robot of that name"):
        load_robot("yours")
