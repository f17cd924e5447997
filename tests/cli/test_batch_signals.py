"""No process outlives its batch (issue 13): `ptp batch --workers 2` under cron's environment stopped by
SIGTERM or SIGHUP exits 143 / 129 as cleanly as Ctrl-C, and killed by SIGKILL leaves no worker alive and
nothing written after it; a kill loop at random moments, resumed, ends with the dataset of a clean run."""

import os
import random
import signal
import subprocess
import time
from pathlib import Path

import polars as pl
import pytest

from helpers import CRON_ENV, cron, cron_args, held_sources, write_inputs

FAST = ("-r", "paper6", "-c", "C", "--no-verify", "--workers", "2")


def start(*args: str | Path, cwd: Path) -> subprocess.Popen:
    """A batch under cron's environment in its own session (so its process group is its own)."""
    return subprocess.Popen(
        cron_args(*args), cwd=cwd, env=CRON_ENV, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True, start_new_session=True,
    )


def group(pgid: int) -> list[int]:
    """Live (not zombie) processes of a process group."""
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] != "Z" and int(fields[2]) == pgid:
            pids.append(int(stat.parent.name))
    return pids


def wait_gone(pgid: int, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while group(pgid):
        if time.monotonic() > deadline:
            survivors = group(pgid)
            os.killpg(pgid, signal.SIGKILL)  # the test leaves nothing behind either
            raise AssertionError(f"processes of the batch survive it: {survivors}")
        time.sleep(0.02)


def snapshot(out: Path) -> dict[str, tuple[int, int]]:
    return {p.name: (p.stat().st_size, p.stat().st_mtime_ns) for p in out.iterdir()} if out.is_dir() else {}


def wait_for_parts(out: Path, n: int, proc: subprocess.Popen) -> None:
    deadline = time.monotonic() + 120
    while len(held_sources(out)) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.01)


def dataset(out: Path) -> dict[str, pl.DataFrame]:
    """The tables of a batch folder, read back (runs without its timings)."""
    tables = {t: pl.read_parquet(out / f"{t}-*.parquet").sort("source", "method", maintain_order=True) for t in ("segments",)}
    tables["runs"] = pl.read_parquet(out / "runs.parquet").drop("plan_seconds", "planned_at", "status")
    return tables


@pytest.mark.parametrize(("signum", "code"), [(signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_sigterm_and_sighup_stop_a_batch_like_ctrl_c(tmp_path, signum, code):
    write_inputs(tmp_path / "in", [f"w{i:03d}.csv" for i in range(120)], rows=(40, 60))
    proc = start("batch", "in/*.csv", *FAST, "--rate", "50", "--out", "out", cwd=tmp_path)
    wait_for_parts(tmp_path / "out", 2, proc)
    proc.send_signal(signum)  # the batch only, as `kill PID` from cron or a hang-up does
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == code, stderr
    assert f"stopped by {signal.Signals(signum).name}" in stderr and "Traceback" not in stderr
    wait_gone(proc.pid)
    out = tmp_path / "out"
    assert len(held_sources(out)) < 120, "queued inputs were planned after the signal"
    assert not list(out.glob(".*.tmp"))
    for table in out.glob("*.parquet"):
        pl.read_parquet(table)
    rest = cron("batch", "in/*.csv", *FAST, "--rate", "50", "--out", "out", cwd=tmp_path)
    assert rest.returncode == 0, rest.stderr


def test_kill_loop_leaves_no_process_and_resumes_to_the_clean_dataset(tmp_path):
    write_inputs(tmp_path / "in", [f"w{i:03d}.csv" for i in range(300)], rows=(3, 6))
    clean = cron("batch", "in/*.csv", *FAST, "--out", "clean", cwd=tmp_path)
    assert clean.returncode == 0, clean.stderr
    rng = random.Random(13)
    out = tmp_path / "out"
    for attempt in range(20):
        force = ("--force",) if attempt % 2 else ()
        proc = start("batch", "in/*.csv", *FAST, "--out", "out", *force, cwd=tmp_path)
        time.sleep(rng.uniform(0.3, 2.5))
        proc.kill()  # SIGKILL to the batch alone: its workers must not outlive it
        proc.wait(timeout=60)
        wait_gone(proc.pid)
        proc.communicate(timeout=60)
        before = snapshot(out)
        time.sleep(0.3)
        assert snapshot(out) == before, f"files written after the kill (attempt {attempt})"
    final = cron("batch", "in/*.csv", *FAST, "--out", "out", cwd=tmp_path)
    assert final.returncode == 0, final.stderr
    assert sorted(p.name for p in out.glob("*.parquet")) == sorted(p.name for p in (tmp_path / "clean").glob("*.parquet"))
    mine, theirs = dataset(out), dataset(tmp_path / "clean")
    for table in mine:
        assert mine[table].equals(theirs[table]), table
    assert os.path.getsize(out / ".lock") > 0
