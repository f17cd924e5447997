"""Real-sized work: waypoint files read at array speed with the same messages, odd files refused in one
line, long tables shortened on the terminal but complete in --json, progress on a terminal only, and
verification that finds every peak a per-sample search finds."""

import json
import os
from pathlib import Path

import numpy as np
import polars as pl
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from conftest import ROOT
from helpers import on_a_pty
from ptp_tui.api import plan_robot, segment_summary, trajectory_summary
from ptp_tui.cli import app
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits
from ptp_tui.report import HEAD, TAIL, format_plan
from ptp_tui.verify import check_times, joint_torques, verify_plan, verify_plans
from ptp_tui.waypoints import read_waypoints
from test_robustness_cli import catalogue, ptp, refused

NAMES = ("J1", "J2", "J3", "J4", "J5", "J6")
HEADER = ",".join(NAMES)


def write(path: Path, text: str | bytes) -> Path:
    path.write_bytes(text.encode("utf-8") if isinstance(text, str) else text)
    return path


def random_csv(path: Path, rows: int, seed: int = 0) -> np.ndarray:
    """A random 6-joint walk of `rows` waypoints (steps up to 3 rad), written as CSV with a header."""
    points = np.cumsum(np.random.default_rng(seed).uniform(-3, 3, (rows, 6)), axis=0)
    np.savetxt(path, points, delimiter=",", header=HEADER, comments="", fmt="%.9f")
    return np.loadtxt(path, delimiter=",", skiprows=1)


# ---- waypoint files: read at once, bad lines still named ------------------------------------------

def test_a_large_file_reads_exactly_and_keeps_its_line_numbers(tmp_path):
    expected = random_csv(tmp_path / "wp.csv", 50_000)
    wp = read_waypoints(tmp_path / "wp.csv", NAMES)
    np.testing.assert_array_equal(wp.positions, expected)
    assert wp.lines == tuple(range(2, 50_002))


def test_comments_and_blank_lines_keep_each_waypoint_on_its_own_line(tmp_path):
    text = "# a comment\nJ1,J2,J3,J4,J5,J6\n\n0,0,0,0,0,0  # start\n   \n  # note\n1,2,3,4,5,6\n\n"
    wp = read_waypoints(write(tmp_path / "wp.csv", text), NAMES)
    assert wp.lines == (4, 7)
    np.testing.assert_array_equal(wp.positions, [[0] * 6, [1, 2, 3, 4, 5, 6]])


def test_a_bad_cell_deep_in_a_large_file_is_named_by_line(tmp_path):
    random_csv(tmp_path / "wp.csv", 20_000)
    lines = (tmp_path / "wp.csv").read_text().splitlines()
    lines[12_345] = lines[12_345].replace(",", ",x", 1)
    write(tmp_path / "wp.csv", "\n".join(lines) + "\n")
    with pytest.raises(PtpError, match=r"line 12346, J2: 'x[-0-9.]+' is not a number"):
        read_waypoints(tmp_path / "wp.csv", NAMES)


@pytest.mark.parametrize("cell", ["1_5", "１", "0x10", "1.5f"])
def test_only_what_csv_readers_take_is_a_number(tmp_path, cell):
    with pytest.raises(PtpError, match=f"line 2, J1: '{cell}' is not a number"):
        read_waypoints(write(tmp_path / "wp.csv", f"{HEADER}\n{cell},0,0,0,0,0\n0,0,0,0,0,0\n"), NAMES)


@given(st.lists(st.floats(-1e6, 1e6), min_size=12, max_size=12), st.sampled_from([",", ";", "\t", " "]))
def test_numbers_read_exactly_as_python_writes_them(values, sep):
    import tempfile

    rows = np.array(values).reshape(2, 6)
    text = sep.join(NAMES) + "\n" + "\n".join(sep.join(repr(float(x)) for x in row) for row in rows) + "\n"
    with tempfile.TemporaryDirectory() as folder:
        wp = read_waypoints(write(Path(folder) / "wp.csv", text), NAMES)
    np.testing.assert_array_equal(wp.positions, rows)


def test_a_large_parquet_file_with_one_null_names_its_row(tmp_path):
    frame = pl.DataFrame(np.zeros((30_000, 6)), schema=list(NAMES))
    frame = frame.with_columns(pl.when(pl.int_range(pl.len()) == 20_000).then(None).otherwise(pl.col("J4")).alias("J4"))
    frame.write_parquet(tmp_path / "wp.parquet")
    with pytest.raises(PtpError, match="row 20001, J4: None is not a finite number"):
        read_waypoints(tmp_path / "wp.parquet", NAMES)


# ---- the bad-input catalogue: one line, exit 1, nothing written -------------------------------------

SHORT = 300  # characters an error line about many columns may take


def test_many_unknown_columns_give_a_short_line(tmp_path):
    names = [f"c{i}" for i in range(3000)]
    write(tmp_path / "wide.csv", ",".join(names) + "\n" + ",".join(["0"] * 3000) + "\n" + ",".join(["1"] * 3000) + "\n")
    proc = ptp("plan", tmp_path / "wide.csv", "-r", "paper6", "-o", tmp_path / "out")
    refused(proc, 1, "unknown joint(s) c0, c1, c2, c3, c4 and 2,995 more; missing joint(s) J1", tmp_path / "out")
    assert len(proc.stderr) < SHORT


def test_a_hundred_thousand_columns_are_refused_at_once(tmp_path):
    names = [f"J{i}" for i in range(1, 100_001)]
    write(tmp_path / "wide.csv", ",".join(names) + "\n" + ",".join(["0"] * 100_000) + "\n")
    proc = ptp("plan", tmp_path / "wide.csv", "-r", "paper6", "-o", tmp_path / "out")
    refused(proc, 1, "unknown joint(s) J7, J8, J9, J10, J11 and 99,989 more", tmp_path / "out")
    assert len(proc.stderr) < SHORT


def test_many_duplicate_columns_give_a_short_line(tmp_path):
    names = [f"c{i % 1000}" for i in range(3000)]
    write(tmp_path / "dup.csv", ",".join(names) + "\n" + ",".join(["0"] * 3000) + "\n")
    proc = ptp("plan", tmp_path / "dup.csv", "-r", "paper6")
    refused(proc, 1, "column(s) c0, c1, c10, c100, c101 and 995 more appear more than once")
    assert len(proc.stderr) < SHORT


def test_a_doubled_byte_order_mark_is_stripped(tmp_path):
    good = (ROOT / "tests" / "data" / "bad" / "good_paper6.csv").read_bytes()
    write(tmp_path / "bom2.csv", b"\xef\xbb\xbf\xef\xbb\xbf" + good)
    proc = ptp("plan", tmp_path / "bom2.csv", "-r", "paper6", "--json")
    plain = ptp("plan", ROOT / "tests" / "data" / "bad" / "good_paper6.csv", "-r", "paper6", "--json")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["trajectories"][0]["total_time"] == json.loads(plain.stdout)["trajectories"][0]["total_time"]


def test_utf16_without_a_byte_order_mark_is_not_utf8(tmp_path):
    text = (ROOT / "tests" / "data" / "bad" / "good_paper6.csv").read_text()
    write(tmp_path / "utf16.csv", text.encode("utf-16-le"))
    refused(ptp("plan", tmp_path / "utf16.csv", "-r", "paper6", "-o", tmp_path / "out"), 1,
            "utf16.csv: not a UTF-8 text file (a NUL character at byte 1; UTF-16?)", tmp_path / "out")


def test_a_fifo_is_not_a_regular_file_and_does_not_block(tmp_path):
    os.mkfifo(tmp_path / "pipe.csv")
    refused(ptp("plan", tmp_path / "pipe.csv", "-r", "paper6", "-o", tmp_path / "out"), 1,
            "pipe.csv: not a regular file (a FIFO, socket or device); give a waypoint file", tmp_path / "out")


def test_a_symlink_loop_is_named_as_such(tmp_path):
    (tmp_path / "loop.csv").symlink_to(tmp_path / "loop.csv")
    refused(ptp("plan", tmp_path / "loop.csv", "-r", "paper6", "-o", tmp_path / "out"), 1,
            "loop.csv: a symbolic link loop (too many levels of symbolic links)", tmp_path / "out")


def test_an_unreadable_file_is_one_error_line():
    # /proc/self/mem is a regular file that cannot be read from its start (EIO), whoever runs the test
    refused(ptp("plan", "/proc/self/mem", "-r", "paper6"), 1, "/proc/self/mem: cannot read: Input/output error")


def test_a_digit_separator_is_not_a_number(tmp_path):
    write(tmp_path / "sep.csv", f"{HEADER}\n1_5,0,0,0,0,0\n0,0,0,0,0,0\n")
    refused(ptp("plan", tmp_path / "sep.csv", "-r", "paper6", "-o", tmp_path / "out"), 1,
            "sep.csv: line 2, J1: '1_5' is not a number", tmp_path / "out")


CATALOGUE = (
    "not a UTF-8 text file (a NUL character at byte 1; UTF-16?)",
    "not a regular file (a FIFO, socket or device); give a waypoint file",
    "a symbolic link loop (too many levels of symbolic links)",
    "cannot read: Input/output error",
    "line 2, J1: '1_5' is not a number",
    "unknown joint(s) c0, c1, c2, c3, c4 and 2,995 more",
)


def test_the_new_messages_are_in_the_readme_catalogue():
    section = catalogue()
    assert [m for m in CATALOGUE if m not in section] == []


# ---- long plans: tables shortened, --json complete ----------------------------------------------------

def test_a_long_table_shows_its_ends_and_json_every_segment(tmp_path):
    random_csv(tmp_path / "wp.csv", 501)
    runner = CliRunner()
    text = runner.invoke(app, ["plan", str(tmp_path / "wp.csv"), "-r", "paper6", "--no-verify", "-m", "proposed", "-m", "reference"])
    assert text.exit_code == 0, text.output
    lines = text.output.splitlines()  # two plans and their comparison
    assert lines.count(f"... {500 - HEAD - TAIL:,} segments not shown (--json and --out hold every one) ...") == 3
    assert sum(line.startswith((f"{HEAD:>3} ", f"{HEAD:>5} ")) for line in lines) == 3
    assert sum(line.startswith((f"{HEAD + 1:>3} ", f"{HEAD + 1:>5} ")) for line in lines) == 0
    assert sum(line.startswith(("500 ", "  500 ")) for line in lines) == 3
    data = json.loads(runner.invoke(app, ["plan", str(tmp_path / "wp.csv"), "-r", "paper6", "--no-verify", "--json"]).output)
    assert [s["segment"] for s in data["trajectories"][0]["segments"]] == list(range(1, 501))  # numbered from 1


def test_the_summary_of_picked_segments_is_those_rows_of_the_whole(paper6, tmp_path):
    positions = random_csv(tmp_path / "wp.csv", 200)
    for method in ("proposed", "reference", "continuous"):
        traj = plan_robot(paper6, positions[:60] if method == "continuous" else positions, method)
        whole = segment_summary(traj)
        take = np.array([0, 3, traj.n_segments - 1])
        assert segment_summary(traj, take) == [whole[k] for k in take]


def test_summary_rows_match_the_trajectory_segment_by_segment(paper6, tmp_path):
    traj = plan_robot(paper6, random_csv(tmp_path / "wp.csv", 80))
    for k, row in enumerate(segment_summary(traj)):
        assert row.duration == traj.profiles.duration[k] and row.start_time == traj.start_times[k]
        assert row.max_joint == traj.joint_names[traj.max_joint[k]]
        active = ["v"] * bool(traj.profiles.t_cruise[k] > 0) + ["a"] * bool(traj.profiles.t_acc[k] > 2 * traj.profiles.t_jerk[k]) + ["j"]
        assert row.limited_by == {q: traj.joint_names[traj.limiting_joints[k, "vaj".index(q)]] for q in active}


def test_long_joint_names_keep_the_table_aligned(robots):
    ur5e = robots["ur5e"]
    wp = read_waypoints(ROOT / "jobs" / "generated" / "ur5e_001.csv", ur5e.joint_names, ur5e.position_limits)
    text = format_plan(trajectory_summary(plan_robot(ur5e, wp.positions), "wp.csv"), "ur5e", None)
    header, *rows = text.splitlines()[1:-1]
    start = header.index("limited by")
    assert all(row[start - 2 : start] == "  " and row[start] != " " for row in rows)
    assert all(len(row.split()) >= 11 for row in rows)


@pytest.fixture(scope="module")
def robots():
    from ptp_tui.robot import load_robot

    return {name: load_robot(name) for name in ("ur5e", "puma560")}


# ---- progress: on a terminal only ---------------------------------------------------------------------

def test_a_pipe_gets_no_progress_output(tmp_path):
    random_csv(tmp_path / "wp.csv", 2000)
    proc = ptp("plan", tmp_path / "wp.csv", "-r", "paper6", "--rate", "0", "-o", tmp_path / "out")
    assert proc.returncode == 0 and proc.stderr == ""
    assert "\x1b" not in proc.stdout and "\r" not in proc.stdout


def test_a_terminal_sees_the_progress_bar(tmp_path):
    random_csv(tmp_path / "wp.csv", 2000)
    code, drawn = on_a_pty("plan", tmp_path / "wp.csv", "-r", "paper6", "--rate", "0", cwd=tmp_path)
    assert code == 0
    assert "planning wp.csv" in drawn


# ---- verification: every peak of a per-sample search -------------------------------------------------

@given(seed=st.integers(0, 2**32 - 1), accel=st.sampled_from(["paper", "coupled"]))
def test_every_check_peaks_where_a_per_sample_search_finds_it(robots, seed, accel):
    robot = robots["ur5e"]
    rng = np.random.default_rng(seed)
    low, high = robot.position_limits
    wp = rng.uniform(np.maximum(low, -3), np.minimum(high, 3), (rng.integers(2, 6), 6))
    wp[:, 1] = rng.uniform(-np.pi, 0.0, len(wp))  # upper arm above horizontal: the drives can hold it
    try:
        traj = plan_robot(robot, wp, "proposed", accel=accel)
    except PtpError:
        return  # a configuration the drives cannot hold
    limits = segment_limits(robot, wp, None, accel)
    report = verify_plan(robot, traj, None, accel, 0.0)
    t = check_times(traj)
    state = traj.evaluate(t)
    seg = traj.segment_at(t)
    tau = joint_torques(robot, state)
    rated = np.array([j.rated_torque for j in robot.joints])
    centre, half = (low + high) / 2, (high - low) / 2
    oracles = {
        "position": np.abs(state.q - centre) / half, "velocity": np.abs(state.qd) / limits.velocity[seg],
        "acceleration": np.abs(state.qdd) / limits.acceleration[seg], "jerk": np.abs(state.qddd) / limits.jerk[seg],
        "torque": np.abs(tau) / rated,
    }
    assert report.n_samples == t.size
    for name, use in oracles.items():
        for k in range(traj.n_segments):
            block = use[seg == k]
            i = block.argmax(axis=0)
            np.testing.assert_array_equal(report.utilisation[report.row(name), k], block[i, np.arange(6)])
            np.testing.assert_array_equal(report.time[report.row(name), k], t[seg == k][i])


def test_methods_that_plan_the_same_motion_share_one_verification(robots):
    robot = robots["ur5e"]
    wp = read_waypoints(ROOT / "jobs" / "generated" / "ur5e_002.csv", robot.joint_names, robot.position_limits)
    trajs = [plan_robot(robot, wp.positions, m, accel=a) for a in ("coupled", "paper") for m in ("proposed", "reference")]
    shared = verify_plans(robot, trajs, None, "coupled", 0.0)
    alone = [verify_plan(robot, t, None, "coupled", 0.0) for t in trajs]
    for a, b in zip(shared, alone):
        assert a.method == b.method and a.n_samples == b.n_samples
        for field in ("value", "limit", "utilisation", "time"):
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field))


def test_waypoints_in_another_column_order_are_rows_in_memory(tmp_path):
    # the model computes per waypoint row: a column-major array gives limits one rounding apart
    wp = read_waypoints(write(tmp_path / "wp.csv", "J6,J5,J4,J3,J2,J1\n1,2,3,4,5,6\n0,0,0,0,0,0\n"), NAMES)
    assert wp.positions.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(wp.positions[0], [6, 5, 4, 3, 2, 1])
