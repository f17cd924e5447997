"""`ptp plan --out` chunk by chunk (verify_chunks): the samples, segments and verify tables of a small forced
chunk are those of one pass over the whole motion, through typer's runner and as a real process, and a write that
fails or is interrupted midway leaves the earlier results and no temporary file."""

from pathlib import Path

import numpy as np
import polars as pl
import pytest
from typer.testing import CliRunner

from helpers import cron, digests, one_error_line
from ptp_tui import verify_chunks
from ptp_tui.cli import app
from ptp_tui.pipeline import plan_robot
from ptp_tui.results import sample_rows
from ptp_tui.robot import load_robot

UR5E = "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint"
TABLES = ("samples", "segments", "verify")
SMALL = "import ptp_tui.verify_chunks as v; v.CHUNK_TIMES = 300"  # chunks of a few segments each


def waypoints(folder: Path, n_segments: int = 24, seed: int = 3) -> Path:
    path = folder / "random.csv"
    points = np.random.default_rng(seed).uniform(-2.0, 2.0, (n_segments + 1, 6))
    np.savetxt(path, points, delimiter=",", header=UR5E, comments="", fmt="%.17g")
    return path


def tables(out: Path) -> dict[str, pl.DataFrame]:
    return {name: pl.read_parquet(out / f"{name}.parquet") for name in TABLES}


def plan(csv: Path, out: Path, *more: str, chunk: int) -> None:
    old, verify_chunks.CHUNK_TIMES = verify_chunks.CHUNK_TIMES, chunk
    try:
        result = CliRunner().invoke(app, ["plan", str(csv), "-r", "ur5e", "-o", str(out), *more])
    finally:
        verify_chunks.CHUNK_TIMES = old
    assert result.exit_code in (0, 1), result.output


@pytest.mark.parametrize("more", [(), ("-m", "proposed", "-m", "reference", "-m", "continuous", "--rate", "333")])
def test_small_chunks_write_the_tables_of_one_chunk(tmp_path, more):
    csv = waypoints(tmp_path)
    plan(csv, tmp_path / "small", *more, chunk=300)
    plan(csv, tmp_path / "one", *more, chunk=10**9)
    small, one = tables(tmp_path / "small"), tables(tmp_path / "one")
    for name in TABLES:
        assert small[name].schema == one[name].schema and small[name].equals(one[name]), name


def test_the_samples_are_those_of_the_whole_motion_at_once(tmp_path):
    csv = waypoints(tmp_path)
    plan(csv, tmp_path / "out", "--rate", "250", chunk=100)
    robot = load_robot("ur5e")
    traj = plan_robot(robot, np.loadtxt(csv, delimiter=",", skiprows=1))
    whole = sample_rows(traj, traj.sample_times(250.0), str(csv), robot)
    written = tables(tmp_path / "out")["samples"]
    assert written.schema == whole.schema and written.equals(whole)
    assert written["segment"].n_unique() == traj.n_segments


def test_a_real_process_in_small_chunks_writes_what_one_chunk_writes(tmp_path):
    csv, chunked, whole = waypoints(tmp_path, 40), tmp_path / "chunked", tmp_path / "whole"
    small = cron("plan", csv, "-r", "ur5e", "-o", chunked, cwd=tmp_path, prefix=SMALL)
    one = cron("plan", csv, "-r", "ur5e", "-o", whole, cwd=tmp_path)
    assert small.returncode == one.returncode and small.stderr == one.stderr and "Traceback" not in small.stderr
    assert small.stdout.replace(str(chunked), str(whole)) == one.stdout
    assert all(tables(chunked)[n].equals(tables(whole)[n]) for n in TABLES)


FAULT = SMALL + """
import errno, ptp_tui.results as r
real, calls = r.sample_rows, []
def sample_rows(*args, **kwargs):
    calls.append(1)
    if len(calls) == 3:
        raise {error}
    return real(*args, **kwargs)
r.sample_rows = sample_rows
"""


@pytest.mark.parametrize("error,code,line", [
    ("OSError(errno.ENOSPC, 'No space left on device')", 1, "samples.parquet: No space left on device"),
    ("KeyboardInterrupt", 130, ""),  # Ctrl-C: exit 130, as a shell reports it
])
def test_a_write_stopped_midway_keeps_the_earlier_results(tmp_path, error, code, line):
    csv, out = waypoints(tmp_path), tmp_path / "out"
    assert cron("plan", csv, "-r", "ur5e", "-o", out, "--rate", "100", cwd=tmp_path).returncode in (0, 1)  # fails torque
    before = digests(out)
    proc = cron("plan", csv, "-r", "ur5e", "-o", out, cwd=tmp_path, prefix=FAULT.format(error=error))
    if code == 1:
        one_error_line(proc, code, line)
    else:
        assert proc.returncode == code and line in proc.stderr and "Traceback" not in proc.stderr
    assert digests(out) == before and sorted(p.name for p in out.iterdir()) == sorted(before)


def test_verify_rows_streamed_a_few_segments_at_a_time_are_the_whole_frame(tmp_path):
    from ptp_tui.results import verify_chunked, verify_frame
    from ptp_tui.verify import verify_plans

    robot = load_robot("ur5e")
    points = np.loadtxt(waypoints(tmp_path), delimiter=",", skiprows=1)
    reports = verify_plans(robot, [plan_robot(robot, points, m) for m in ("proposed", "reference")])
    whole = pl.concat([verify_frame(r, "src.csv") for r in reports])
    streamed = verify_chunked(reports, "src.csv", segments=5).collect()
    assert streamed.schema == whole.schema and streamed.equals(whole)
