"""Robot sheets and URDFs that no robot can have, refused as one line naming the file, the joint or link and
the key (exit 2), through `ptp` as a real subprocess in a cron-like environment (no TTY, no HOME, LANG=C)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import ROOT
from urdfgen import write_arm7

CRON = {"PATH": "/usr/bin:/bin", "LANG": "C", "PYTHONPATH": str(ROOT)}
UR5E = ROOT / "robots" / "ur5e"
WAYPOINTS = (
    "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n"
    "0,-1.5,0,-1.5,0,0\n1,-1,0.5,-1,0.5,0.5\n"
)


def ptp(*args: object, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ptp_tui", *map(str, args)], capture_output=True, text=True,
                          timeout=300, cwd=cwd, env=CRON, stdin=subprocess.DEVNULL)


def ur5e_with(tmp_path: Path, old: str, new: str, count: int = 1) -> Path:
    """A copy of the bundled UR5e whose sheet has `old` replaced by `new` (the first `count` times)."""
    folder = tmp_path / "bot"
    folder.mkdir()
    (folder / "ur5e.urdf").write_text((UR5E / "ur5e.urdf").read_text())
    sheet = (UR5E / "robot.toml").read_text()
    assert old in sheet
    (folder / "robot.toml").write_text(sheet.replace(old, new, count))
    (tmp_path / "wp.csv").write_text(WAYPOINTS)
    return folder


def refused(proc: subprocess.CompletedProcess, *parts: str) -> None:
    """Exit 2 and exactly one `error:` line holding every part, no traceback, nothing on stdout."""
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), proc.stderr
    assert "internal error" not in lines[0] and proc.stdout == ""
    for part in parts:
        assert part in lines[0], lines[0]


DRIVE = "gear_ratio = 101.0                # harmonic drive ratio, not published by UR [A]"
SHEETS = {
    "gear ratio 1e308": (DRIVE, "gear_ratio = 1e308", ("joint shoulder_pan_joint: gear_ratio = 1e+308 is beyond 1e+10",)),
    "motor inertia 1e300": (DRIVE, DRIVE + "\nmotor_inertia = 1e300",
                            ("joint shoulder_pan_joint: motor_inertia = 1e+300 is beyond 1e+10",)),
    "a reflected inertia too large": (DRIVE, "gear_ratio = 1e9\nmotor_inertia = 1e-4",
                                      ("joint shoulder_pan_joint: motor_inertia 0.0001", "gear_ratio 1e+09", "reflects 1e+14")),
    "a motor speed too small": ("motor_rated_speed = 3030.0 ", "motor_rated_speed = 1e-9 ",
                                ("joint shoulder_pan_joint: motor_rated_speed / gear_ratio gives a speed of 1.037e-12 rad/s",)),
    "payload mass 1e308": ("[[joints]]", "[payload]\nmass = 1e308\n\n[[joints]]", ("payload.mass = 1e+308 is beyond 1e+10",)),
    "payload far away": ("[[joints]]", "[payload]\nmass = 1.0\ncom = [1e200, 0.0, 0.0]\n\n[[joints]]",
                         ("payload.com[0] = 1e+200 is beyond 1e+10",)),
    "payload negative inertia": ("[[joints]]", "[payload]\nmass = 2.0\ninertia = [-0.01, 0.01, 0.01, 0.0, 0.0, 0.0]\n\n"
                                 "[[joints]]", ("payload.inertia", "not positive semi-definite")),
    "payload impossible products": ("[[joints]]", "[payload]\nmass = 2.0\ninertia = [0.01, 0.01, 0.01, 0.02, 0.0, 0.0]"
                                    "\n\n[[joints]]", ("payload.inertia", "principal moments -0.01")),
    "locked joint not in the URDF": ("[[joints]]", '[[locked]]\nname = "gripper"\nposition = 0.0\n\n[[joints]]',
                                     ("locked joint gripper is not a movable joint of",)),
    "max speed without a unit": ("gearbox_max_output_speed = 30.0 ", 'max_speed = "3.14"\ngearbox_max_output_speed = 30.0 ',
                                 ("joint shoulder_pan_joint: max_speed '3.14': give a number and a unit",)),
}


@pytest.mark.parametrize("case", SHEETS)
def test_impossible_drive_sheets_name_the_file_joint_and_key(tmp_path, case):
    old, new, parts = SHEETS[case]
    folder = ur5e_with(tmp_path, old, new)
    for command in (["plan", "wp.csv", "-r", folder], ["limits", folder], ["robot", "check", folder]):
        refused(ptp(*command, cwd=tmp_path), str(folder / "robot.toml"), *parts)


URDFS = {  # a change to the first link of each name after it in the generated arm
    "inertia not positive definite": ("upper_roll_link", 'izz="1e-3"', 'izz="-1e-3"',
                                      "link upper_roll_link: inertia is not positive semi-definite"),
    "inertia with a NaN": ("upper_roll_link", 'ixy="0"', 'ixy="nan"',
                           "link upper_roll_link: inertia ixy = nan is not a finite number"),
    "negative mass": ("telescope_link", '<mass value="2.5"/>', '<mass value="-2.5"/>',
                      "link telescope_link: mass -2.5 must be"),
    "unreadable inertia": ("elbow_link", 'izz="1e-3"', 'izz="heavy"', "link elbow_link: inertia izz = 'heavy' is not a number"),
}


@pytest.mark.parametrize("case", URDFS)
def test_physically_invalid_urdfs_are_refused_with_the_link_named(tmp_path, case):
    link, old, new, message = URDFS[case]
    urdf = write_arm7(tmp_path / "src")
    text = urdf.read_text()
    start = text.index(f'<link name="{link}">')
    assert old in text[start:]
    urdf.write_text(text[:start] + text[start:].replace(old, new, 1))
    refused(ptp("robot", "init", urdf, "--out", tmp_path / "bot", cwd=tmp_path), str(urdf), message)
    assert not (tmp_path / "bot").exists()


def test_a_mimic_joint_is_refused_with_its_name_unless_locked(tmp_path):
    urdf = write_arm7(tmp_path / "bot")
    (tmp_path / "bot" / "robot.toml").write_text(
        'urdf = "gen7.urdf"\n' + "".join(f'[[joints]]\nname = "{n}"\n' for n in
                                         ("base_yaw", "shoulder", "upper_roll", "telescope", "elbow", "wrist_roll",
                                          "wrist_pitch", "finger_joint1"))
    )
    refused(ptp("limits", tmp_path / "bot", "--at", "0,0,0,0,0,0,0,0", cwd=tmp_path), str(urdf),
            "joint finger_joint2 mimics joint finger_joint1", '[[locked]] name = "finger_joint2"')


def test_position_limits_of_1e308_reach_stderr_as_nothing(tmp_path):
    limits = "position_min = -1e308\nposition_max = 1e308\ngearbox_max_output_speed = 30.0 "
    folder = ur5e_with(tmp_path, "gearbox_max_output_speed = 30.0 ", limits, count=6)
    for command in (["plan", "wp.csv", "-r", folder, "--out", "out"], ["verify", "out"], ["limits", folder],
                    ["robot", "check", folder]):
        proc = ptp(*command, cwd=tmp_path)
        assert proc.returncode == 0 and proc.stderr == "", (command, proc.stderr)
    assert os.path.getsize(tmp_path / "out" / "samples.parquet") > 0
