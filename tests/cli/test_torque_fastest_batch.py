"""`ptp batch` job files with `torque_fastest = true`: every input planned as `ptp plan --torque-fastest` plans it,
the mode in runs.parquet, segments and verify parts, `ptp verify` passing on the folder, resume, and refusals."""

import json
import shutil
from pathlib import Path

import polars as pl
import pytest
from typer.testing import CliRunner

from helpers import cron, one_error_line
from ptp_tui.cli import app
from ptp_tui.results import RUNS_SCHEMA, trajectory_from_segments

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def write_job(folder: Path, extra: str, robot: str = "puma560") -> Path:
    (folder / "inputs").mkdir(parents=True)
    shutil.copy(ROOT / "jobs" / "table6.csv", folder / "inputs" / "table6.csv")
    path = folder / "job.toml"
    path.write_text(f'name = "fast"\nrobot = "{robot}"\ninputs = ["inputs/*.csv"]\nmethods = ["proposed", "reference"]\n'
                    f'rate = 100\noutput = "out"\n{extra}\n')
    return path


def test_a_torque_fastest_job_plans_as_ptp_plan_does_and_verifies(tmp_path):
    job = write_job(tmp_path, "torque_fastest = true")
    first = runner.invoke(app, ["batch", str(job)])
    assert first.exit_code == 0, first.output
    runs = pl.read_parquet(tmp_path / "out" / "runs.parquet")
    assert runs["torque_fastest"].to_list() == [True, True] and runs["status"].to_list() == ["ok", "ok"]
    planned = runner.invoke(app, ["plan", str(tmp_path / "inputs" / "table6.csv"), "-r", "puma560", "--torque-fastest",
                                  "-m", "proposed", "-m", "reference", "--json"])
    times = {t["method"]: t["total_time"] for t in json.loads(planned.stdout)["trajectories"]}
    segments = pl.read_parquet(tmp_path / "out" / "segments*.parquet")
    for group in segments.partition_by("method", maintain_order=True):
        assert trajectory_from_segments(group).total_time == times[group["method"][0]]  # the same plan, to the bit
    assert pl.read_parquet(tmp_path / "out" / "verify*.parquet")["torque_fastest"].all()
    proc = cron("verify", tmp_path / "out", "--brief", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == "" and "2 trajectories: 2 passed, 0 failed" in proc.stdout
    again = runner.invoke(app, ["batch", str(job)])
    assert again.exit_code == 0 and "unchanged since its last success" in again.stderr


def test_other_jobs_runs_table_keeps_its_columns(tmp_path):
    job = write_job(tmp_path, "torque_safe = true")
    assert runner.invoke(app, ["batch", str(job)]).exit_code == 0
    assert pl.read_parquet(tmp_path / "out" / "runs.parquet").columns == list(RUNS_SCHEMA)


@pytest.mark.parametrize("extra,robot,text", [
    ("torque_fastest = true\ntorque_safe = true", "puma560", "job.toml: torque_safe and torque_fastest exclude each other"),
    ("torque_fastest = 1", "puma560", "job.toml: torque_fastest must be true or false, got 1"),
    ('torque_fastest = true\nconfig = "C"', "paper6", "job fast: torque_fastest needs a robot with a dynamic model"),
])
def test_refused_jobs_are_one_line_exit_2_and_write_nothing(tmp_path, extra, robot, text):
    job = write_job(tmp_path, extra, robot)
    proc = cron("batch", job, cwd=tmp_path)
    one_error_line(proc, 2, text)
    assert not (tmp_path / "out").exists()


def test_waypoint_files_given_directly_take_the_flag(tmp_path):
    write_job(tmp_path, "")
    proc = cron("batch", "inputs/table6.csv", "-r", "puma560", "--torque-fastest", "-o", "direct", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert pl.read_parquet(tmp_path / "direct" / "runs.parquet")["torque_fastest"].to_list() == [True]
    both = cron("batch", "inputs/table6.csv", "-r", "puma560", "--torque-fastest", "--torque-safe", "-o", "both",
                cwd=tmp_path)
    one_error_line(both, 2, "ptp batch: torque_safe and torque_fastest exclude each other")
    over = cron("batch", "job.toml", "--torque-fastest", cwd=tmp_path)
    one_error_line(over, 2, "job.toml: --torque-fastest apply to waypoint files given directly")
    assert not (tmp_path / "both").exists() and not (tmp_path / "out").exists()
