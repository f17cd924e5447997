"""`ptp batch --executor dask` (issue 19): a LocalCluster run writes the local run's dataset, a worker killed
mid-run loses nothing, and a submitting process killed by SIGKILL leaves no process behind and resumes."""

import os
import signal
import threading
import time

import polars as pl
import pytest

from cron import cron, write_inputs
from ptp_tui.jobs import direct_job, prepare, run_batch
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
    proc.kill()
    proc.wait(timeout=60)
    wait_gone(proc.pid)
    proc.communicate(timeout=60)
    rest = cron(*args, "--json", cwd=tmp_path)
    assert rest.returncode == 0, rest.stderr
    assert "skipped" in rest.stdout and not list((tmp_path / "out").glob(".*.tmp"))
    assert [line for line in rest.stderr.splitlines() if not line[:4].isdigit()] == []  # only the project's lines
