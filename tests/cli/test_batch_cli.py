"""`ptp batch` through typer's runner and as real subprocesses: exit codes, logs, resume, --force, a SIGKILL
part-way, two runs at once, and --workers 2 against --workers 1."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import polars as pl
import pytest
from typer.testing import CliRunner

from helpers import held_sources
from helpers import on_a_pty
from ptp_tui.cli import app

ROOT = Path(__file__).resolve().parents[2]
HEADER = "J1,J2,J3,J4,J5,J6"
runner = CliRunner()


def write_inputs(folder: Path, n: int, seed: int = 0) -> None:
    """`n` random paper6 waypoint files of 3 to 7 waypoints each."""
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    for k in range(n):
        q = rng.uniform(-2.0, 2.0, (int(rng.integers(3, 8)), 6))
        np.savetxt(folder / f"wp_{k:03d}.csv", q, delimiter=",", header=HEADER, comments="", fmt="%.6f")


def write_job(folder: Path, rate: float = 100.0, verify: bool = True) -> Path:
    path = folder / "job.toml"
    path.write_text(
        'name = "cli"\nrobot = "paper6"\nconfig = "C"\ninputs = ["inputs/*.csv"]\nmethods = ["proposed", "reference"]\n'
        f'rate = {rate}\nverify = {str(verify).lower()}\noutput = "out"\n'
    )
    return path


def ptp(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ptp_tui", *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def start(*args: str, cwd: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "ptp_tui", *args], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def statuses(out: Path) -> dict[str, str]:
    runs = pl.read_parquet(out / "runs.parquet")
    return dict(runs.group_by("source").agg(pl.col("status").first()).iter_rows())


def wait_for_parts(out: Path, n: int, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    """Poll until `n` inputs are written (the run is under way, with its lock held)."""
    deadline = time.monotonic() + timeout
    while len(held_sources(out)) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the run wrote no parts"
        time.sleep(0.005)


def test_good_and_bad_files_exit_1_and_record_exactly_the_bad_ones(tmp_path):
    write_inputs(tmp_path / "inputs", 3)
    (tmp_path / "inputs" / "bad_cell.csv").write_text(f"{HEADER}\n0,0,0,0,0,0\n1,2,x,4,5,6\n")
    (tmp_path / "inputs" / "bad_header.csv").write_text("A,B\n0,0\n1,1\n")
    job = write_job(tmp_path)
    first = ptp("batch", str(job), cwd=tmp_path)
    assert first.returncode == 1, first.stderr
    assert "Traceback" not in first.stderr
    lines = [line for line in first.stderr.splitlines() if " inputs/" in line]
    assert len(lines) == 5 and all(line[:4].isdigit() and "T" in line.split()[0] for line in lines)
    assert sorted(line.split()[2].rstrip(":") for line in lines if line.split()[1] == "error") == [
        "inputs/bad_cell.csv", "inputs/bad_header.csv"]
    assert "\x1b[" not in first.stderr  # no colour when stderr is not a terminal
    assert "failed inputs:" in first.stdout and "inputs/bad_cell.csv" in first.stdout
    assert statuses(tmp_path / "out") == {
        "inputs/bad_cell.csv": "error", "inputs/bad_header.csv": "error",
        "inputs/wp_000.csv": "ok", "inputs/wp_001.csv": "ok", "inputs/wp_002.csv": "ok",
    }
    (tmp_path / "inputs" / "bad_cell.csv").unlink()
    (tmp_path / "inputs" / "bad_header.csv").unlink()
    rerun = ptp("batch", str(job), "--json", cwd=tmp_path)
    assert rerun.returncode == 0, rerun.stderr
    summary = json.loads(rerun.stdout)
    assert (summary["ok"], summary["skipped"], summary["error"], summary["exit_code"]) == (0, 3, 0, 0)
    assert set(statuses(tmp_path / "out").values()) == {"skipped"}
    forced = ptp("batch", str(job), "--force", "--json", cwd=tmp_path)
    assert forced.returncode == 0 and json.loads(forced.stdout)["ok"] == 3
    assert set(statuses(tmp_path / "out").values()) == {"ok"}


def test_sigkill_part_way_leaves_only_whole_files_and_the_next_run_finishes(tmp_path):
    n = 300
    write_inputs(tmp_path / "inputs", n)
    job = write_job(tmp_path, rate=200.0, verify=False)
    out = tmp_path / "out"
    proc = start("batch", str(job), cwd=tmp_path)
    wait_for_parts(out, 10, proc)
    second = ptp("batch", str(job), cwd=tmp_path)  # while the first holds the lock
    assert proc.poll() is None, "the first run ended before the second started; use more inputs"
    assert second.returncode == 2 and "another run is writing to this output folder" in second.stderr
    assert "nothing was done" in second.stderr
    wait_for_parts(out, n - 30, proc)  # late in the run, so the next run has little left to do
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    files = sorted(out.glob("*.parquet"))
    done = held_sources(out)
    assert len(done) < n, "the kill landed after the run"
    for path in files:
        pl.read_parquet(path)  # every parquet file present reads back whole
    finish = ptp("batch", str(job), "--json", cwd=tmp_path)
    assert finish.returncode == 0, finish.stderr
    summary = json.loads(finish.stdout)
    assert summary["skipped"] == len(done) and summary["ok"] == n - len(done)
    assert not list(out.glob(".*.tmp"))
    segments = pl.read_parquet(out / "segments*.parquet")
    samples = pl.read_parquet(out / "samples*.parquet")
    assert segments["source"].n_unique() == samples["source"].n_unique() == n


def test_workers_2_output_equals_workers_1(tmp_path):
    write_inputs(tmp_path / "inputs", 8)
    runs = {}
    for workers in ("1", "2"):
        proc = ptp("batch", "inputs/*.csv", "-r", "paper6", "-m", "proposed", "-m", "reference", "--rate", "50",
                   "--out", f"out{workers}", "--workers", workers, cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr
        runs[workers] = pl.read_parquet(tmp_path / f"out{workers}" / "runs.parquet").drop("plan_seconds", "planned_at")
    assert runs["1"].equals(runs["2"])
    order = {
        "segments": ("source", "method", "segment", "joint_index"),
        "samples": ("source", "method", "segment", "t", "joint"),
        "verify": ("source", "method", "segment", "joint", "quantity"),
    }
    for table, keys in order.items():
        one, two = (pl.read_parquet(tmp_path / d / f"{table}*.parquet").sort(keys) for d in ("out1", "out2"))
        assert one.height > 0 and one.equals(two), table


def test_a_held_lock_makes_a_second_run_exit_2_at_once(tmp_path):
    import fcntl

    write_inputs(tmp_path / "inputs", 1)
    job = write_job(tmp_path)
    (tmp_path / "out").mkdir()
    with open(tmp_path / "out" / ".lock", "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        proc = ptp("batch", str(job), cwd=tmp_path)
    assert proc.returncode == 2 and "another run is writing" in proc.stderr
    assert not (tmp_path / "out" / "runs.parquet").exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (["job.toml", "--robot", "paper6"], "--robot apply to waypoint files given directly"),
        (["job.toml", "other.toml"], "give one job file alone"),
        (["inputs/*.csv"], "waypoint files need --robot"),
        (["inputs/*.csv", "-r", "paper6", "-m", "fastest"], "method 'fastest' is unknown"),
        (["inputs/*.csv", "-r", "paper6", "--rate", "-5"], "rate must be a finite number"),
        (["inputs/*.csv", "-r", "nobody"], "no bundled robot"),
        (["none/*.csv", "-r", "paper6"], "match no files"),
        (["job.toml", "--workers", "0"], "--workers must be at least 1"),
        (["missing.toml"], "no such job file"),
        (["job.toml", "--torque-safe"], "--torque-safe apply to waypoint files given directly"),
        (["inputs/*.csv", "-r", "paper6", "--torque-safe"], "torque_safe needs a robot with a dynamic model"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(tmp_path, monkeypatch, args, message):
    write_inputs(tmp_path / "inputs", 1)
    write_job(tmp_path)
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["batch", *args])
    assert result.exit_code == 2, result.output
    assert message in result.output and len(result.output.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists() and not (tmp_path / "out" / "batch").exists()


def test_unknown_job_key_exits_2_naming_it(tmp_path, monkeypatch):
    write_inputs(tmp_path / "inputs", 1)
    job = write_job(tmp_path)
    job.write_text(job.read_text() + "worker = 4\n")
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["batch", "job.toml"])
    assert result.exit_code == 2 and "unknown key(s) worker" in result.output and "job.toml" in result.output


def test_direct_files_with_defaults(tmp_path, monkeypatch):
    write_inputs(tmp_path / "inputs", 2)
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["batch", "inputs/wp_000.csv", "inputs/wp_001.csv", "-r", "paper6", "--no-verify"])
    assert result.exit_code == 0, result.output
    out = tmp_path / "out" / "batch"
    assert held_sources(out) == {"inputs/wp_000.csv", "inputs/wp_001.csv"}
    assert not list(out.glob("samples*.parquet")) and not list(out.glob("verify*.parquet"))  # rate 0, no verify
    runs = pl.read_parquet(out / "runs.parquet")
    assert runs["source"].to_list() == ["inputs/wp_000.csv", "inputs/wp_001.csv"]
    assert runs["method"].unique().to_list() == ["proposed"]


def test_torque_safe_batch_on_the_puma_passes_where_the_plain_one_fails(tmp_path, monkeypatch):
    """The PUMA 560's j1 friction exceeds the 20 % margin: plain plans fail torque verification, safe ones pass."""
    monkeypatch.chdir(tmp_path)
    table6 = str(ROOT / "jobs" / "table6.csv")
    plain = runner.invoke(app, ["batch", table6, "-r", "puma560", "-o", "plain"])
    safe = runner.invoke(app, ["batch", table6, "-r", "puma560", "-o", "safe", "--torque-safe"])
    assert plain.exit_code == 1 and safe.exit_code == 0, safe.output
    runs = {name: pl.read_parquet(tmp_path / name / "runs.parquet").row(0, named=True) for name in ("plain", "safe")}
    assert runs["plain"]["verified"] is False and runs["safe"]["verified"] is True
    assert runs["safe"]["torque_safe"] is True and runs["plain"]["torque_safe"] is False
    assert runs["safe"]["total_time"] > runs["plain"]["total_time"]
    verify = pl.read_parquet(next((tmp_path / "safe").glob("verify-*.parquet")))
    torque = verify.filter(pl.col("quantity") == "torque")
    assert torque.height > 0 and torque["utilisation"].max() <= 1.0 + 1e-6


def test_bundled_table6_job_as_a_subprocess(tmp_path):
    jobs = tmp_path / "jobs"
    jobs.mkdir()
    (jobs / "table6.csv").write_text((ROOT / "jobs" / "table6.csv").read_text())
    (jobs / "paper6_table6.toml").write_text((ROOT / "jobs" / "paper6_table6.toml").read_text())
    proc = ptp("batch", "jobs/paper6_table6.toml", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    runs = pl.read_parquet(tmp_path / "out" / "paper6_table6" / "runs.parquet")
    times = dict(runs.select("method", "total_time").iter_rows())
    assert times["reference"] / times["proposed"] > 1.5  # the paper's Table 6: proposed is much faster
    assert runs["verified"].all()


def test_progress_bar_only_on_a_terminal(tmp_path):
    """Under a pseudo-terminal the log lines are drawn by rich with a progress bar; the dataset is the same."""
    write_inputs(tmp_path / "inputs", 3)
    job = write_job(tmp_path, verify=False)
    code, drawn = on_a_pty("batch", job, cwd=tmp_path)
    assert code == 0
    assert "3/3" in drawn and "0 failed" in drawn and "inputs/wp_002.csv" in drawn
    assert statuses(tmp_path / "out") == {f"inputs/wp_00{k}.csv": "ok" for k in range(3)}
