"""`ptp plan` and `ptp robots` through typer's runner and as a real subprocess."""

import json
import subprocess
import sys

import numpy as np
import polars as pl
import pytest
from typer.testing import CliRunner

from conftest import TABLE6
from ptp_tui.api import plan_robot
from ptp_tui.cli import app
from ptp_tui.results import trajectory_from_segments

runner = CliRunner()


@pytest.fixture(scope="module")
def table6_plans(paper6, table6):
    return {m: plan_robot(paper6, table6, m, "C") for m in ("proposed", "reference")}


def test_plan_prints_both_methods_and_the_ratio(table6_plans):
    result = runner.invoke(app, ["plan", str(TABLE6), "--robot", "paper6", "-c", "C", "-m", "proposed", "-m", "reference"])
    assert result.exit_code == 0, result.output
    ratio = table6_plans["reference"].total_time / table6_plans["proposed"].total_time
    assert f"total {table6_plans['proposed'].total_time:.4f} s over 8 segments" in result.output
    assert f"{ratio:.3f}" in result.output.strip().splitlines()[-1]


def test_plan_json_matches_the_library(table6_plans):
    result = runner.invoke(app, ["plan", str(TABLE6), "--robot", "paper6", "-m", "proposed", "-m", "reference", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["config"] == "C"
    proposed, reference = data["trajectories"]
    np.testing.assert_array_equal([s["duration"] for s in proposed["segments"]], table6_plans["proposed"].durations)
    assert reference["total_time"] == table6_plans["reference"].total_time
    assert data["comparison"]["total_ratio"]["reference"] == pytest.approx(
        table6_plans["reference"].total_time / table6_plans["proposed"].total_time, rel=1e-15
    )
    assert proposed["segments"][0]["limited_by"] == {"v": "J5", "a": "J2", "j": "J2"}


def test_plan_writes_parquet_that_reads_back_exactly(tmp_path, table6_plans):
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-m", "proposed", "-m", "reference", "-o", str(out)])
    assert result.exit_code == 0, result.output
    segments = pl.read_parquet(out / "segments.parquet")
    samples = pl.read_parquet(out / "samples.parquet")
    assert segments.height == 2 * 8 * 6
    for method, traj in table6_plans.items():
        back = trajectory_from_segments(segments.filter(pl.col("method") == method))
        t = np.linspace(0, traj.total_time, 777)
        np.testing.assert_array_equal(back.evaluate(t).q, traj.evaluate(t).q)
        rows = samples.filter(pl.col("method") == method, pl.col("joint") == "J2").sort("t")
        state = traj.evaluate(rows["t"].to_numpy())
        np.testing.assert_array_equal(rows["q"].to_numpy(), state.q[:, 1])
        np.testing.assert_array_equal(rows["qd"].to_numpy(), state.qd[:, 1])
        assert set(traj.phase_times()) <= set(rows["t"].to_list())
    assert samples["t"].max() == table6_plans["reference"].total_time
    assert not list(out.glob(".*tmp"))


def test_rate_zero_writes_no_samples(tmp_path):
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "--rate", "0", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "segments.parquet").is_file() and not (out / "samples.parquet").exists()


@pytest.mark.parametrize(
    "args,code,message",
    [
        (["--rate", "-5"], 2, "--rate must be"),
        (["--method", "fastest"], 2, "--method 'fastest' is unknown"),
        (["--config", "Z"], 2, "no configuration 'Z'"),
    ],
)
def test_bad_flags_exit_2_and_write_nothing(tmp_path, args, code, message):
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-o", str(out), *args])
    assert result.exit_code == code
    assert message in result.output
    assert not out.exists()


def test_bad_waypoint_file_exits_1_with_the_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("J1,J2,J3,J4,J5,J6\n0,0,0,0,0,0\n0,x,0,0,0,0\n")
    out = tmp_path / "out"
    result = runner.invoke(app, ["plan", str(bad), "-r", "paper6", "-o", str(out)])
    assert result.exit_code == 1
    assert f"{bad}: line 3, J2: 'x' is not a number" in result.output
    assert "Traceback" not in result.output and not out.exists()


def test_unknown_robot_exits_2():
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "no_such_robot"])
    assert result.exit_code == 2
    assert "robot 'no_such_robot': no such folder" in result.output


def test_robots_lists_the_bundled_robots():
    result = runner.invoke(app, ["robots"])
    assert result.exit_code == 0
    assert "paper6" in result.output and "tabulated (A, B, C)" in result.output


def test_plan_as_a_real_subprocess(tmp_path, table6_plans):
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "ptp_tui", "plan", str(TABLE6), "--robot", "paper6", "--json", "--out", str(out)],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["trajectories"][0]["total_time"] == table6_plans["proposed"].total_time
    assert (out / "segments.parquet").is_file()


def test_subprocess_error_has_no_traceback(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "ptp_tui", "plan", str(tmp_path / "missing.csv"), "--robot", "paper6"],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 1
    assert "no such waypoint file" in proc.stderr and "Traceback" not in proc.stderr
