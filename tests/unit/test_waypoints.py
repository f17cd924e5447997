"""Waypoint files: the accepted forms and one clear error for each kind of bad file."""

import math

import numpy as np
import polars as pl
import pytest

from ptp_tui.errors import PtpError
from ptp_tui.waypoints import read_waypoints

NAMES = ("a", "b", "c")
LIMITS = (np.full(3, -3.0), np.full(3, 3.0))


def read(tmp_path, text: str, **kw):
    path = tmp_path / "wp.csv"
    path.write_bytes(text.encode("utf-8") if isinstance(text, str) else text)
    return read_waypoints(path, NAMES, kw.pop("limits", LIMITS), **kw)


def test_table6_reads_in_radians(paper6):
    from conftest import TABLE6

    wp = read_waypoints(TABLE6, paper6.joint_names, paper6.position_limits)
    assert wp.positions.shape == (9, 6)
    np.testing.assert_array_equal(wp.positions[0], [0, 1.57, 0, 0, -1.57, 0])
    assert wp.lines[0] == 5  # after three comment lines and the header on line 4


@pytest.mark.parametrize(
    "text",
    [
        "a,b,c\n1,2,0\n0,0,0\n",
        "b,c,a\n2,0,1\n0,0,0\n",  # any column order
        "j1,j2,j3\n1,2,0\n0,0,0\n",  # generic names
        "\ufeffa;b;c\r\n1;2;0\r\n0;0;0\r\n",  # BOM, semicolons, Windows line ends
        "a\tb\tc\n1\t2\t0\n0\t0\t0\n",
        "# comment\n\na, b, c   # header\n 1, 2, 0  # first\n0,0,0\n",
        "1,2,0\n0,0,0\n",  # no header: the robot's order
    ],
)
def test_accepted_forms(tmp_path, text):
    wp = read(tmp_path, text)
    np.testing.assert_array_equal(wp.positions, [[1, 2, 0], [0, 0, 0]])


def test_degrees_are_converted_once(tmp_path):
    wp = read(tmp_path, "a,b,c\n90,-45,0\n0,0,0\n", degrees=True)
    np.testing.assert_allclose(wp.positions[0], [math.pi / 2, -math.pi / 4, 0])


def test_parquet_input(tmp_path):
    path = tmp_path / "wp.parquet"
    pl.DataFrame({"c": [0.0, 1.0], "a": [0.5, 0.0], "b": [0.0, -1.0]}).write_parquet(path)
    wp = read_waypoints(path, NAMES, LIMITS)
    np.testing.assert_array_equal(wp.positions, [[0.5, 0, 0], [0, -1, 1]])


@pytest.mark.parametrize(
    "text,message",
    [
        ("", "empty file"),
        ("# only a comment\n", "empty file"),
        ("a,b,c\n", "0 waypoint"),
        ("a,b,c\n1,2,3\n", "1 waypoint"),
        ("a,b,c\n1,2\n0,0,0\n", "line 2: 2 values, expected 3"),
        ("a,b,x\n1,2,0\n0,0,0\n", "unknown joint(s) x"),
        ("a,b\n1,2\n0,0\n", "missing joint(s) c"),
        ("a,a,b\n1,2,0\n0,0,0\n", "appear more than once"),
        ("a,b,c\n1,two,0\n0,0,0\n", "line 2, b: 'two' is not a number"),
        ("a;b;c\n1,5;2;0\n0;0;0\n", "decimal comma"),
        ("a,b,c\n1,nan,0\n0,0,0\n", "line 2, b: nan is not a finite number"),
        ("a,b,c\n1,2,0\n0,inf,0\n", "line 3, b: inf is not a finite number"),
        ("a,b,c\n1,2,0\n0,0,3.5\n", "line 3, joint c: 3.5 rad is outside the position limits"),
        ("a,b,c\n90,0,0\n0,0,0\n", "these look like degrees: use --degrees"),
        ("1,2\n0,0\n", "2 columns and no header"),
    ],
)
def test_bad_files_name_the_line_and_problem(tmp_path, text, message):
    with pytest.raises(PtpError) as err:
        read(tmp_path, text)
    assert message in str(err.value)
    assert "wp.csv" in str(err.value)


def test_binary_file_is_refused(tmp_path):
    with pytest.raises(PtpError, match="not a UTF-8 text file"):
        read(tmp_path, b"\xff\xfe\x00\x01garbage")


def test_missing_file(tmp_path):
    with pytest.raises(PtpError, match="no such waypoint file"):
        read_waypoints(tmp_path / "nope.csv", NAMES, LIMITS)


def test_unreadable_parquet(tmp_path):
    path = tmp_path / "bad.parquet"
    path.write_bytes(b"PAR1 not really")
    with pytest.raises(PtpError, match="not a readable parquet file"):
        read_waypoints(path, NAMES, LIMITS)


def test_parquet_nan_cell(tmp_path):
    path = tmp_path / "wp.parquet"
    pl.DataFrame({"a": [0.0, float("nan")], "b": [0.0, 1.0], "c": [0.0, 1.0]}).write_parquet(path)
    with pytest.raises(PtpError, match="row 2, a"):
        read_waypoints(path, NAMES, LIMITS)


def test_degrees_leave_prismatic_joints_in_metres(tmp_path):
    from conftest import ROOT
    from ptp_tui.robot import load_robot

    arm7 = load_robot(ROOT / "tests" / "data" / "robots" / "arm7")
    assert arm7.prismatic[0] and not any(arm7.prismatic[1:])
    path = tmp_path / "wp.csv"
    path.write_text(",".join(arm7.joint_names) + "\n0.1,0,0,0,0,0,0\n0.5,30,20,10,0,0,0\n")
    wp = read_waypoints(path, arm7.joint_names, arm7.position_limits, True, arm7.prismatic)
    np.testing.assert_allclose(wp.positions[1, :4], [0.5, math.pi / 6, math.pi / 9, math.pi / 18], rtol=1e-15)
    assert wp.positions[0, 0] == 0.1


def test_a_prismatic_joint_outside_its_limits_is_reported_in_metres(tmp_path):
    path = tmp_path / "wp.csv"
    path.write_text("a,b,c\n0,0,0\n9,0,0\n")
    with pytest.raises(PtpError) as err:
        read_waypoints(path, NAMES, LIMITS, False, (True, False, False))
    assert "joint a: 9 m is outside the position limits [-3, 3] m" in str(err.value)
    assert "degrees" not in str(err.value)
