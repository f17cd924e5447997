"""`ptp batch --executor dask` (issue 19): a LocalCluster run writes the local run's dataset, a worker killed
mid-run loses nothing, and a submitting process killed by SIGKILL leaves no process behind and resumes."""

import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import polars as pl
import pytest

from helpers import CRON_ENV, cron, cron_args, digests, held_sources, write_inputs
from helpers import on_a_pty
from ptp_tui.batch.job import direct_job, prepare
from ptp_tui.batch.local import run_batch
from test_batch_signals import group, start, wait_gone

distributed = pytest.importorskip("distributed")


def batch_in(tmp_path, out: str, n: int = 40):
    write_inputs(tmp_path / "in", [f"w{i:03d}.csv" for i in range(n)], rows=(4, 9))
    job = direct_job([str(tmp_path / "in" / "*.csv")], "paper6", tmp_path / out, "C", ["proposed", "reference"],
                     "paper", 20.0, False, True)
    return prepare(job)


def tables(out) -> dict[str, pl.DataFrame]:
    found = {t: pl.read_parquet(out / f"{t}-*.parquet").sort("source", "method", maintain_order=True)
             for t in ("segments", "samples", "verify")}
    found["runs"] = pl.read_parquet(out / "runs.parquet").drop("plan_seconds", "planned_at")
    return found


def same_dataset(a, b) -> None:
    assert sorted(p.name for p in a.iterdir()) == sorted(p.name for p in b.iterdir())
    mine, theirs = tables(a), tables(b)
    for table in mine:
        assert mine[table].equals(theirs[table]), table


def test_a_local_cluster_writes_the_local_dataset(tmp_path):
    local = run_batch(batch_in(tmp_path, "local"))
    dask = run_batch(batch_in(tmp_path, "dask"), workers=2, executor="dask")
    assert [o.status for o in dask.outcomes] == [o.status for o in local.outcomes] == ["ok"] * 40
    same_dataset(tmp_path / "local", tmp_path / "dask")
    again = run_batch(batch_in(tmp_path, "dask"), workers=2, executor="dask")
    assert {o.status for o in again.outcomes} == {"skipped"}


def test_a_worker_killed_mid_run_loses_nothing(tmp_path):
    run_batch(batch_in(tmp_path, "local", 64))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            pids = list(client.run(os.getpid).values())
        killed = []

        def kill_one() -> None:  # once the run is under way, a worker dies as a machine would
            while not list((tmp_path / "dask").glob("segments-*.parquet")):
                time.sleep(0.01)
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

        killer = threading.Thread(target=kill_one, daemon=True)
        killer.start()
        result = run_batch(batch_in(tmp_path, "dask", 64), scheduler=cluster.scheduler_address, executor="dask")
        killer.join(timeout=30)
    assert killed and result.count("ok") == 64
    same_dataset(tmp_path / "local", tmp_path / "dask")


def test_sigkill_of_the_submitting_process_leaves_no_process_and_resumes(tmp_path):
    write_inputs(tmp_path / "in", [f"w{i:03d}.csv" for i in range(80)], rows=(20, 30))
    args = ("batch", "in/*.csv", "-r", "paper6", "-c", "C", "--rate", "20", "--executor", "dask", "--workers", "2",
            "--out", "out")
    proc = start(*args, cwd=tmp_path)
    deadline = time.monotonic() + 120
    while not list((tmp_path / "out").glob("segments-*.parquet")):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.02)
    assert len(group(proc.pid)) > 1  # the cluster's processes are running
    workers = descendants(proc.pid)
    proc.kill()
    proc.wait(timeout=60)
    wait_gone(proc.pid)
    wait_all_gone(workers)
    proc.communicate(timeout=60)
    rest = cron(*args, "--json", cwd=tmp_path)
    assert rest.returncode == 0, rest.stderr
    assert "skipped" in rest.stdout and not list((tmp_path / "out").glob(".*.tmp"))
    assert [line for line in rest.stderr.splitlines() if not line[:4].isdigit()] == []  # only the project's lines


DASK = ("batch", "in/*.csv", "-r", "paper6", "-c", "C", "--rate", "20", "--executor", "dask", "--workers", "2",
        "--out", "out")


def started(tmp_path, n: int = 80):
    """A Dask submission under cron's environment, once its first part is written."""
    write_inputs(tmp_path / "in", [f"w{i:03d}.csv" for i in range(n)], rows=(20, 30))
    proc = subprocess.Popen(
        cron_args(*DASK), cwd=tmp_path, env=CRON_ENV, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # a background shell may ignore SIGINT
    )
    deadline = time.monotonic() + 120
    while not list((tmp_path / "out").glob("segments-*.parquet")):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.02)
    return proc


def descendants(pid: int) -> set[int]:
    """The live processes started by `pid`, and theirs (the cluster's workers leave its process group)."""
    parents = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] != "Z":
            parents[int(stat.parent.name)] = int(fields[1])
    found, todo = set(), [pid]
    while todo:
        pid = todo.pop()
        children = {child for child, parent in parents.items() if parent == pid}
        todo.extend(children - found)
        found |= children
    return found


def wait_all_gone(pids: set[int], timeout: float = 20.0) -> None:
    deadline = time.monotonic() + timeout
    while alive := [pid for pid in pids if Path(f"/proc/{pid}").exists() and "Z" != status(pid)]:
        if time.monotonic() > deadline:
            for pid in alive:
                os.kill(pid, signal.SIGKILL)  # the test leaves nothing behind either
            raise AssertionError(f"processes of the batch survive it: {alive}")
        time.sleep(0.05)


def status(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return "Z"


def test_ctrl_c_cancels_the_clusters_tasks_and_exits_130(tmp_path):
    proc = started(tmp_path)
    workers = descendants(proc.pid)
    assert len(workers) >= 2
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C in a terminal reaches the batch and the cluster it started
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert [line for line in stderr.splitlines() if not line[:4].isdigit() and line != "interrupted"] == []
    wait_gone(proc.pid)
    wait_all_gone(workers)
    out = tmp_path / "out"
    assert len(held_sources(out)) < 80, "the queued tasks were planned after Ctrl-C"
    written = digests(out)
    time.sleep(1.0)
    assert digests(out) == written  # no task of the cluster still runs
    assert not list(out.glob(".*.tmp"))
    for table in out.glob("*.parquet"):
        pl.read_parquet(table)


def errors(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if not line[:4].isdigit()]


def test_a_second_submission_is_refused_by_the_lock(tmp_path):
    proc = started(tmp_path)
    try:
        before = {p.name for p in (tmp_path / "out").iterdir() if not p.name.endswith(".tmp")}  # whole files only
        second = cron(*DASK, cwd=tmp_path)
        assert proc.poll() is None  # the first run was still going when the second was refused
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.communicate(timeout=120)
        wait_gone(proc.pid)
    assert second.returncode == 2 and "another run is writing to this output folder" in second.stderr
    assert "Traceback" not in second.stderr and len(errors(second.stderr)) == 1
    assert before <= {p.name for p in (tmp_path / "out").iterdir()}


def test_progress_shows_on_a_terminal(tmp_path):
    write_inputs(tmp_path / "in", [f"w{i:03d}.csv" for i in range(6)], rows=(4, 9))
    code, text = on_a_pty(*DASK, cwd=tmp_path)
    assert code == 0, text
    assert "6/6" in text and "in/w005.csv" in text and "Traceback" not in text
