"""The README's catalogue of bad input ("Bad input: what you see"), one test per entry, through
`ptp` as a real subprocess: the exit code, the one-line message, nothing written, the input untouched.

Exit codes: 1 for a failed input (waypoint file, output folder), 2 for a usage error (flags, robot
folder, job file), 130 for Ctrl-C. Robot folders with one mistake are made from the bundled ones.
"""

import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import polars as pl
import pytest

from conftest import ROOT
from helpers import held_sources

BAD = ROOT / "tests" / "data" / "bad"
ROBOTS = ROOT / "robots"
README = ROOT / "README.md"


def ptp(*args: object, prefix: str = "") -> subprocess.CompletedProcess:
    """Run `ptp ARGS` in a fresh interpreter (after the Python statements `prefix`, if any)."""
    if prefix:
        code = f"import sys\n{prefix}\nsys.argv = ['ptp', *sys.argv[1:]]\nfrom ptp_tui.cli import main\nmain()"
        command = [sys.executable, "-c", code]
    else:
        command = [sys.executable, "-m", "ptp_tui"]
    return subprocess.run([*command, *map(str, args)], capture_output=True, text=True, timeout=180)


def digests(folder: Path) -> dict[str, str]:
    """Content hash of every file under `folder`, to show that inputs are never modified."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest() for p in folder.rglob("*") if p.is_file()}


def refused(proc: subprocess.CompletedProcess, code: int, message: str, out: Path | None = None) -> None:
    """Exit `code`, exactly one 'error: ...' line holding `message`, no traceback, nothing written to `out`."""
    assert proc.returncode == code, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), proc.stderr
    assert message in lines[0], lines[0]
    assert "Traceback" not in proc.stdout + proc.stderr
    if out is not None:
        assert not out.exists(), sorted(out.rglob("*"))


# ---- waypoint files: exit 1 --------------------------------------------------------------------

WAYPOINT_FILES = [
    ("empty.csv", "paper6", "empty file; expected a header of joint names and one waypoint per row"),
    ("header_only.csv", "paper6", "0 waypoint(s); a trajectory needs at least two"),
    ("one_row.csv", "paper6", "1 waypoint(s); a trajectory needs at least two"),
    ("wrong_column_count.csv", "paper6", "line 3: 4 values, expected 6 (one per column of the header)"),
    ("unknown_joint.csv", "paper6", "line 1: unknown joint(s) J9; missing joint(s) J6; the robot's joints are"),
    ("duplicate_joint.csv", "paper6", "line 1: column(s) J2 appear more than once"),
    ("text_cell.csv", "paper6", "line 3, J2: 'abc' is not a number"),
    ("nan_cell.csv", "paper6", "line 3, J3: NaN is not a finite number"),
    ("inf_cell.csv", "paper6", "line 3, J4: inf is not a finite number"),
    ("decimal_comma.csv", "paper6", "line 2, J2: '1,57' is not a number (decimal comma? use '.')"),
    ("trailing_separator.csv", "paper6", "line 1: column 7 of the header has no name (a separator too many?)"),
    ("no_header_too_few_columns.csv", "paper6", "3 columns and no header, but the robot has 6 joints"),
    ("not_utf8.csv", "paper6", "not a UTF-8 text file"),
    ("huge_step.csv", "paper6", "line 3, joint J1: the step from 0 to 1e+300 rad is beyond 1e+10 rad"),
    ("puma560_outside_limits.csv", "puma560",
     "line 3, joint j1: 3 rad is outside the position limits [-2.79253, 2.79253] rad"),
    ("ur5e_degrees.csv", "ur5e", "line 3, joint shoulder_lift_joint: -90 rad is outside the position limits "
     "[-6.28319, 6.28319] rad; these look like degrees: use --degrees"),
]


@pytest.mark.parametrize("name,robot,message", WAYPOINT_FILES, ids=[w[0] for w in WAYPOINT_FILES])
def test_bad_waypoint_file(tmp_path, name, robot, message):
    before = digests(BAD)
    out = tmp_path / "out"
    refused(ptp("plan", BAD / name, "-r", robot, "-o", out), 1, f"{BAD / name}: {message}", out)
    assert digests(BAD) == before


def test_missing_waypoint_file(tmp_path):
    out = tmp_path / "out"
    refused(ptp("plan", tmp_path / "nope.csv", "-r", "paper6", "-o", out), 1, "nope.csv: no such waypoint file", out)


def test_a_folder_given_as_waypoint_file(tmp_path):
    out = tmp_path / "out"
    refused(ptp("plan", BAD, "-r", "paper6", "-o", out), 1, "is a folder; give one waypoint file", out)


def test_a_file_name_too_long_for_the_file_system(tmp_path):
    out = tmp_path / "out"
    refused(ptp("plan", "x" * 300 + ".csv", "-r", "paper6", "-o", out), 1, "File name too long", out)


PARQUET_FILES = {
    "corrupt": (None, "not a readable parquet file"),
    "null cell": ({"J3": [0.0, None]}, "row 2, J3: None is not a finite number"),
    "text column": ({"J2": ["0", "abc"]}, "row 1, J2: '0' is not a finite number"),
    "nan cell": ({"J1": [0.0, float("nan")]}, "row 2, J1: nan is not a finite number"),
}


@pytest.mark.parametrize("case", PARQUET_FILES)
def test_bad_parquet_waypoint_file(tmp_path, case):
    change, message = PARQUET_FILES[case]
    path = tmp_path / "wp.parquet"
    if change is None:
        path.write_bytes(b"PAR1 this is not parquet PAR1")
    else:
        pl.DataFrame({**{f"J{i}": [0.0, 0.1] for i in range(1, 7)}, **change}).write_parquet(path)
    out = tmp_path / "out"
    refused(ptp("plan", path, "-r", "paper6", "-o", out), 1, f"{path}: {message}", out)


@pytest.mark.parametrize("name", ["bom_semicolon_crlf.csv", "tab_separated.csv"])
def test_accepted_variants_plan_like_the_plain_file(tmp_path, name):
    """A byte-order mark, semicolons, tabs and Windows line endings are not errors: same plan as plain CSV."""
    plain, variant = (ptp("plan", BAD / f, "-r", "paper6", "--json", "--no-verify") for f in ("good_paper6.csv", name))
    assert plain.returncode == 0 and variant.returncode == 0, variant.stderr
    times = [re.findall(r'"total_time": ([0-9.e+-]+)', p.stdout) for p in (plain, variant)]
    assert times[0] == times[1] and times[0]


def test_degrees_on_a_robot_without_position_limits_go_unnoticed(tmp_path):
    """paper6 publishes no position limits, so a file in degrees read as radians is a (slow) valid plan."""
    proc = ptp("plan", BAD / "good_paper6.csv", "-r", "paper6", "--degrees", "--no-verify")
    assert proc.returncode == 0, proc.stderr


def test_debug_shows_the_traceback():
    proc = ptp("--debug", "plan", BAD / "text_cell.csv", "-r", "paper6")
    assert proc.returncode != 0 and "Traceback" in proc.stderr and "'abc' is not a number" in proc.stderr


BUG = "import ptp_tui.waypoints\nptp_tui.waypoints.read_waypoints = lambda *args: 1 / 0  # a bug, not a user error"


def test_a_bug_is_one_internal_error_line_and_a_traceback_with_debug():
    refused(ptp("plan", BAD / "good_paper6.csv", "-r", "paper6", prefix=BUG), 1,
            "internal error (ZeroDivisionError: division by zero); rerun with --debug and report it")
    proc = ptp("--debug", "plan", BAD / "good_paper6.csv", "-r", "paper6", prefix=BUG)
    assert proc.returncode == 1 and "Traceback" in proc.stderr and "ZeroDivisionError" in proc.stderr


# ---- robot folders: exit 2 -------------------------------------------------------------------

def set_joint_key(text: str, joint: str, key: str, value: str | None) -> str:
    """The sheet with `key` of joint `joint` set to `value` (None: the line removed)."""
    start = text.index(f'name = "{joint}"')
    match = re.compile(rf"^{key} = .*$", re.M).search(text, start)
    return text[: match.start()] + (f"{key} = {value}" if value is not None else "") + text[match.end():]


def drop_last_joint(text: str) -> str:
    """The sheet without its last joint (and that joint's home position)."""
    text = re.sub(r"(?m)^home = \[([^\]]*), [^,\]]+\]", r"home = [\1]", text)
    return text[: text.rindex("[[joints]]")]


UR5E_SHEETS = {
    "malformed TOML": (lambda t: t.replace('name = "ur5e"', 'name = "ur5e'), "robot.toml: not valid TOML"),
    "unknown key": (lambda t: t.replace('name = "ur5e"', 'colour = "blue"\nname = "ur5e"'),
                    "robot.toml: robot: unknown key(s) colour"),
    "missing URDF": (lambda t: t.replace('urdf = "ur5e.urdf"', 'urdf = "missing.urdf"'), "missing.urdf: no such URDF file"),
    "joint the URDF lacks": (lambda t: t.replace('"wrist_3_joint"', '"wrist_9_joint"'),
                             "joint wrist_9_joint is not a movable joint of"),
    "joint the sheet lacks": (drop_last_joint, "has movable joint(s) wrist_3_joint that the sheet does not list"),
    "zero torque": (lambda t: set_joint_key(t, "elbow_joint", "rated_torque", "0.0"),
                    "joint elbow_joint: rated_torque must be positive, got 0.0"),
    "negative torque": (lambda t: set_joint_key(t, "elbow_joint", "rated_torque", "-120.0"),
                        "joint elbow_joint: rated_torque must be positive, got -120.0"),
    "negative speed": (lambda t: set_joint_key(t, "wrist_1_joint", "motor_rated_speed", "-3030.0"),
                       "joint wrist_1_joint: motor_rated_speed must be positive, got -3030.0"),
    "zero gearbox speed": (lambda t: set_joint_key(t, "wrist_1_joint", "gearbox_max_output_speed", "0"),
                           "joint wrist_1_joint: gearbox_max_output_speed must be positive, got 0"),
    "text ratio": (lambda t: set_joint_key(t, "wrist_2_joint", "gear_ratio", '"101"'),
                   "joint wrist_2_joint: gear_ratio must be a finite number, got '101'"),
    "NaN ratio": (lambda t: set_joint_key(t, "wrist_2_joint", "gear_ratio", "nan"),
                  "joint wrist_2_joint: gear_ratio must be a finite number, got nan"),
    "missing ratio": (lambda t: set_joint_key(t, "wrist_2_joint", "gear_ratio", None),
                      "joint wrist_2_joint: gear_ratio is missing (needed to derive its limits)"),
    "margin of 1": (lambda t: re.sub(r"(?m)^torque_margin = .*$", "torque_margin = 1.0", t),
                    "robot.toml: torque_margin must be below 1.0, got 1.0"),
    "negative margin": (lambda t: re.sub(r"(?m)^torque_margin = .*$", "torque_margin = -0.1", t),
                        "robot.toml: torque_margin must be at least 0.0, got -0.1"),
}


def robot_copy(tmp_path: Path, name: str, edit=None) -> Path:
    """A copy of bundled robot `name` whose drive sheet went through `edit`."""
    folder = tmp_path / f"{name}_copy"
    shutil.copytree(ROBOTS / name, folder)
    if edit is not None:
        sheet = folder / "robot.toml"
        sheet.write_text(edit(sheet.read_text()))
    return folder


@pytest.mark.parametrize("case", UR5E_SHEETS)
def test_bad_robot_sheet(tmp_path, case):
    edit, message = UR5E_SHEETS[case]
    folder = robot_copy(tmp_path, "ur5e", edit)
    before = digests(folder)
    out = tmp_path / "out"
    refused(ptp("plan", BAD / "good_ur5e.csv", "-r", folder, "-o", out), 2, message, out)
    assert digests(folder) == before


def test_malformed_urdf(tmp_path):
    folder = robot_copy(tmp_path, "ur5e")
    urdf = folder / "ur5e.urdf"
    urdf.write_text(urdf.read_text()[:3000])
    out = tmp_path / "out"
    refused(ptp("plan", BAD / "good_ur5e.csv", "-r", folder, "-o", out), 2, "ur5e.urdf: line", out)


def test_urdf_that_is_a_tree_not_a_chain(tmp_path):
    folder = robot_copy(tmp_path, "ur5e")
    urdf = folder / "ur5e.urdf"
    text = urdf.read_text()
    # a second arm on the base: a joint whose parent is the base but whose child is a new link
    extra = ('<link name="second_link"/><joint name="second_joint" type="revolute"><parent link="base_link"/>'
             '<child link="second_link"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
             "</joint></robot>")
    urdf.write_text(text.replace("</robot>", extra))
    proc = ptp("plan", BAD / "good_ur5e.csv", "-r", folder, "-o", tmp_path / "out")
    refused(proc, 2, "ur5e.urdf", tmp_path / "out")
    assert "second_joint" in proc.stderr


def test_joint_that_cannot_hold_itself_against_gravity(tmp_path):
    folder = robot_copy(tmp_path, "ur5e", lambda t: set_joint_key(t, "shoulder_lift_joint", "rated_torque", "10.0"))
    out = tmp_path / "out"
    refused(
        ptp("plan", BAD / "ur5e_arm_stretched_out.csv", "-r", folder, "-o", out), 2,
        "joint shoulder_lift_joint cannot hold itself against gravity at", out,
    )


def test_unknown_robot(tmp_path):
    refused(ptp("plan", BAD / "good_paper6.csv", "-r", "nosuchbot"), 2, "robot 'nosuchbot': no such folder, and no bundled robot")


def test_folder_without_a_drive_sheet(tmp_path):
    refused(ptp("plan", BAD / "good_paper6.csv", "-r", tmp_path), 2, "not a robot folder (no robot.toml in it)")


PAPER6_SHEETS = {
    "short limit list": (lambda t: t.replace("velocity = [3.14, 3.14, 3.14, 3.14, 3.14, 3.14]", "velocity = [3.14]", 1),
                         "configs.A.velocity must be a list of 6 numbers"),
    "negative jerk": (lambda t: t.replace("jerk = [215.20,", "jerk = [-215.20,"), "configs.A.jerk[0] must be positive"),
    "unknown default": (lambda t: t.replace('default_config = "C"', 'default_config = "D"'),
                        "default_config 'D' is not one of the configs (A, B, C)"),
    "limit the planner cannot compute with": (lambda t: t.replace("jerk = [215.20,", "jerk = [1e-300,"),
                                              "configs.A.jerk[0] = 1e-300 is outside [1e-10, 1e+10]"),
}


@pytest.mark.parametrize("case", PAPER6_SHEETS)
def test_bad_tabulated_sheet(tmp_path, case):
    edit, message = PAPER6_SHEETS[case]
    folder = robot_copy(tmp_path, "paper6", edit)
    out = tmp_path / "out"
    refused(ptp("plan", BAD / "good_paper6.csv", "-r", folder, "-c", "A", "-o", out), 2, message, out)


# ---- flags: exit 2 -----------------------------------------------------------------------------

FLAGS = {
    "negative rate": (["-r", "paper6", "--rate", "-5"], "--rate must be a finite number of Hz, at least 0 (got -5.0)"),
    "NaN rate": (["-r", "paper6", "--rate", "nan"], "--rate must be a finite number of Hz, at least 0 (got nan)"),
    "unknown method": (["-r", "paper6", "-m", "fastest"], "--method 'fastest' is unknown; expected one of"),
    "unknown accel": (["-r", "ur5e", "--accel", "sideways"], "unknown acceleration mode 'sideways'"),
    "unknown config": (["-r", "paper6", "-c", "Z"], "robot paper6: no configuration 'Z' (known: A, B, C)"),
    "config on a dynamic robot": (["-r", "ur5e", "-c", "A"], "--config applies to tabulated robots"),
    "rate too high for the motion": (["-r", "paper6", "--rate", "1e7"], "lower the sample rate, or use 0"),
}


@pytest.mark.parametrize("case", FLAGS)
def test_bad_flag(tmp_path, case):
    args, message = FLAGS[case]
    waypoints = BAD / ("good_ur5e.csv" if "ur5e" in args else "good_paper6.csv")
    out = tmp_path / "out"
    refused(ptp("plan", waypoints, *args, "-o", out), 2, message, out)


def test_a_motion_too_long_to_verify(tmp_path):
    """A step of 1e9 rad is inside the planner's range, but checking 3e8 s of motion would need terabytes."""
    out = tmp_path / "out"
    proc = ptp("plan", BAD / "very_long_motion.csv", "-r", "paper6", "--rate", "0", "-o", out)
    refused(proc, 2, VERY_LONG_MOTION, out)
    assert ptp("plan", BAD / "very_long_motion.csv", "-r", "paper6", "--rate", "0", "--no-verify").returncode == 0


VERY_LONG_MOTION = "more than 3e+07; put waypoints between its ends, or skip verification (--no-verify)"


@pytest.mark.parametrize(
    "args,message",
    [
        (["--rate", "abc"], "Invalid value for '--rate'"),
        (["--bogus"], "No such option: --bogus"),
        ([], "Missing option '--robot'"),
    ],
)
def test_flags_the_command_line_parser_refuses(tmp_path, args, message):
    """typer's own usage errors: exit 2 with one error line (tests/cli/test_cli_conventions.py checks the line)."""
    out = tmp_path / "out"
    proc = ptp("plan", BAD / "good_paper6.csv", *args, "-o", out)
    assert proc.returncode == 2 and message in proc.stderr and "Traceback" not in proc.stderr
    assert not out.exists()


def test_rate_zero_is_not_an_error_it_writes_no_samples(tmp_path):
    out = tmp_path / "out"
    proc = ptp("plan", BAD / "good_paper6.csv", "-r", "paper6", "--rate", "0", "--no-verify", "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert (out / "segments.parquet").is_file() and not (out / "samples.parquet").exists()


# ---- output: exit 1, no partial files, earlier results kept -----------------------------------

def test_output_folder_that_is_a_file(tmp_path):
    target = tmp_path / "results"
    target.write_text("my notes\n")
    refused(ptp("plan", BAD / "good_paper6.csv", "-r", "paper6", "-o", target), 1, "exists and is not a folder")
    assert target.read_text() == "my notes\n"


def test_output_folder_that_cannot_be_created(tmp_path):
    (tmp_path / "file").write_text("")
    out = tmp_path / "file" / "out"
    refused(ptp("plan", BAD / "good_paper6.csv", "-r", "paper6", "-o", out), 1, f"cannot write results: {out}: Not a directory")


FULL_DISK = """
import errno
import polars as pl
real = pl.LazyFrame.sink_parquet  # DataFrame.write_parquet sinks too
calls = []
def full_disk(self, file, *args, **kwargs):  # the second table's write (samples) runs out of space half-way
    calls.append(file)
    if len(calls) == 2:
        real(self.head(1), file)
        raise OSError(errno.ENOSPC, "No space left on device", str(file))
    return real(self, file, *args, **kwargs)
pl.LazyFrame.sink_parquet = full_disk
"""


def test_full_disk_keeps_the_earlier_results_and_leaves_no_partial_file(tmp_path):
    out = tmp_path / "out"
    first = ptp("plan", BAD / "good_paper6.csv", "-r", "paper6", "-o", out)
    assert first.returncode == 0, first.stderr
    before = digests(out)
    proc = ptp("plan", ROOT / "jobs" / "table6.csv", "-r", "paper6", "-o", out, prefix=FULL_DISK)
    refused(proc, 1, f"cannot write results: {out / 'samples.parquet'}: No space left on device")
    assert digests(out) == before  # the old segments, samples and verify tables, whole and unchanged


def test_ctrl_c_exits_130_and_writes_nothing(tmp_path):
    rng = np.random.default_rng(8)
    waypoints = tmp_path / "long.csv"
    np.savetxt(waypoints, rng.uniform(-3, 3, (2000, 6)), delimiter=",", header="J1,J2,J3,J4,J5,J6", comments="")
    out = tmp_path / "out"
    started = "import sys\nprint('started', file=sys.stderr, flush=True)"
    code = f"{started}\nsys.argv = ['ptp', *sys.argv[1:]]\nfrom ptp_tui.cli import main\nmain()"
    proc = subprocess.Popen(
        [sys.executable, "-c", code, "plan", str(waypoints), "-r", "paper6", "--rate", "100", "-o", str(out)],
        stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # a background shell may ignore SIGINT
    )
    assert proc.stderr.readline().strip() == "started"
    time.sleep(1.5)  # inside planning and verification (the whole run takes far longer)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    assert not out.exists()
    assert digests(tmp_path) == {"long.csv": hashlib.sha256(waypoints.read_bytes()).hexdigest()}


# ---- job files (ptp batch): exit 2, or 1 when some inputs fail ---------------------------------

GOOD_JOB = 'name = "nightly"\nrobot = "paper6"\ninputs = ["wp/*.csv"]\noutput = "out"\nrate = 0.0\nverify = false\n'
JOB_FILES = {
    "malformed TOML": (lambda t: t.replace('"nightly"', '"nightly'), "job.toml: not valid TOML"),
    "unknown key": (lambda t: t + 'colour = "blue"\n', "job.toml: unknown key(s) colour (known: "),
    "missing field": (lambda t: t.replace('output = "out"\n', ""), "job.toml: missing key(s) output"),
    "glob matching nothing": (lambda t: t.replace("wp/*.csv", "none/*.csv"), "job nightly: the inputs none/*.csv match no files"),
    "unknown method": (lambda t: t + 'methods = ["fastest"]\n', "job.toml: method 'fastest' is unknown"),
    "negative rate": (lambda t: t.replace("rate = 0.0", "rate = -1.0"), "job.toml: rate must be a finite number of Hz, at least 0"),
    "unknown robot": (lambda t: t.replace('"paper6"', '"nosuchbot"'), "robot 'nosuchbot': no such folder"),
    "unwritable output folder": (lambda t: t.replace('"out"', '"notes.txt/out"'),
                                 "notes.txt/out: cannot create the output folder or its lock: Not a directory"),
}


def job_folder(tmp_path: Path, text: str) -> Path:
    """A job file beside two waypoint files, one good and one bad, and a plain file notes.txt."""
    (tmp_path / "wp").mkdir()
    shutil.copy(BAD / "good_paper6.csv", tmp_path / "wp" / "good.csv")
    shutil.copy(BAD / "text_cell.csv", tmp_path / "wp" / "bad.csv")
    (tmp_path / "notes.txt").write_text("not a folder\n")
    (tmp_path / "job.toml").write_text(text)
    return tmp_path / "job.toml"


@pytest.mark.parametrize("case", JOB_FILES)
def test_bad_job_file(tmp_path, case):
    edit, message = JOB_FILES[case]
    job = job_folder(tmp_path, edit(GOOD_JOB))
    before = digests(tmp_path)
    proc = ptp("batch", job)
    assert proc.returncode == 2, proc.stderr
    last = proc.stderr.strip().splitlines()[-1]  # after at most the job's timestamped start line
    assert last.startswith("error: ") and message in last, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    assert not (tmp_path / "out").exists() and digests(tmp_path) == before


def test_missing_job_file(tmp_path):
    refused(ptp("batch", tmp_path / "nope.toml"), 2, "nope.toml: no such job file")


def test_zero_workers(tmp_path):
    refused(ptp("batch", job_folder(tmp_path, GOOD_JOB), "--workers", "0"), 2, "--workers must be at least 1 (got 0)")


def test_a_bad_input_in_a_job_is_recorded_and_the_others_still_run(tmp_path):
    job = job_folder(tmp_path, GOOD_JOB)
    proc = ptp("batch", job)
    assert proc.returncode == 1, proc.stderr
    assert "bad.csv: line 3, J2: 'abc' is not a number" in proc.stdout + proc.stderr
    runs = pl.read_parquet(tmp_path / "out" / "runs.parquet").sort("source")
    assert runs["status"].to_list() == ["error", "ok"]
    assert "line 3, J2: 'abc' is not a number" in runs["error"][0]


def test_ctrl_c_stops_a_batch_soon_leaving_only_whole_files(tmp_path):
    """Ctrl-C in a terminal reaches the whole process group: the batch and its workers stop, queued inputs
    are dropped, and every file left is a complete parquet table (the next run plans the rest)."""
    rng = np.random.default_rng(9)
    (tmp_path / "wp").mkdir()
    for i in range(40):
        np.savetxt(tmp_path / "wp" / f"w{i:02d}.csv", rng.uniform(-3, 3, (300, 6)), delimiter=",",
                   header="J1,J2,J3,J4,J5,J6", comments="")
    out = tmp_path / "out"
    args = ["batch", str(tmp_path / "wp" / "*.csv"), "-r", "paper6", "--rate", "10", "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen([sys.executable, "-m", "ptp_tui", *args], stderr=subprocess.PIPE, stdout=subprocess.PIPE,
                            text=True, start_new_session=True)
    assert "job batch: 40 inputs" in proc.stderr.readline()
    time.sleep(2.0)
    os.killpg(proc.pid, signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    assert len(held_sources(out)) < 40, "the queued inputs were planned after Ctrl-C"
    assert not list(out.glob(".*.tmp"))
    for table in out.glob("*.parquet"):
        pl.read_parquet(table)


# ---- written results (ptp verify OUT_DIR): exit 2 ------------------------------------------------

def written_segments() -> pl.DataFrame:
    """The segments table `ptp plan --out` writes for good_paper6.csv on paper6."""
    from ptp_tui.api import plan_robot
    from ptp_tui.results import run_parameters, segments_frame
    from ptp_tui.robot import load_robot
    from ptp_tui.waypoints import read_waypoints

    robot = load_robot("paper6")
    points = read_waypoints(BAD / "good_paper6.csv", robot.joint_names, robot.position_limits)
    return segments_frame(plan_robot(robot, points.positions), "good_paper6.csv", run_parameters(robot, None, "paper"))


RESULTS = {
    "no results in the folder": (None, "no segments*.parquet; `ptp verify` reads a folder"),
    "not parquet": (b"PAR1 junk", "segments.parquet: cannot read as parquet"),
    "a column missing": (lambda f: f.drop("t_jerk"), "segments of good_paper6.csv (proposed): missing column(s) t_jerk"),
    "a column of the wrong type": (lambda f: f.with_columns(pl.col("q_start").cast(pl.String)),
                                   "segments of good_paper6.csv (proposed): column(s) q_start not of the segments schema's type"),
    "a NaN": (lambda f: f.with_columns(pl.lit(float("nan")).alias("t_acc")),
              "segments of good_paper6.csv (proposed): empty, NaN or infinite values; plan it again"),
    "rows missing": (lambda f: f.head(5), "(proposed) has joints J1, J2, J3, J4, J5; robot paper6 has J1, J2, J3, J4, J5, J6"),
}


@pytest.mark.parametrize("case", RESULTS)
def test_damaged_results_folder(tmp_path, case):
    damage, message = RESULTS[case]
    folder = tmp_path / "results"
    folder.mkdir()
    if isinstance(damage, bytes):
        (folder / "segments.parquet").write_bytes(damage)
    elif damage is not None:
        damage(written_segments()).write_parquet(folder / "segments.parquet")
    before = digests(folder)
    refused(ptp("verify", folder), 2, message)
    assert digests(folder) == before


# ---- the catalogue is the README's ---------------------------------------------------------------

def catalogue() -> str:
    text = README.read_text()
    start = text.index("## Bad input: what you see")
    end = text.find("\n## ", start + 1)
    return text[start:end if end > 0 else None]


def test_every_message_tested_here_is_in_the_readme_catalogue():
    messages = [m for _, _, m in WAYPOINT_FILES]
    messages += [m for _, m in PARQUET_FILES.values()] + [m for _, m in UR5E_SHEETS.values()]
    messages += [m for _, m in PAPER6_SHEETS.values()] + [m for _, m in FLAGS.values()]
    messages += [m for _, m in JOB_FILES.values()] + [m for _, m in RESULTS.values()] + [VERY_LONG_MOTION]
    section = catalogue()
    missing = [m for m in messages if m not in section]
    assert not missing, missing
