"""`ptp batch --executor dask`: a job's chunks as tasks on a Dask distributed cluster.

The submitting process holds the output folder's lock, decides what is skipped, and writes
runs.parquet; the workers plan and write each input's parts atomically into the output folder,
which they must share (NFS, a cluster's scratch). A task whose worker dies is run again on
another, and its temporary files are removed when the run ends, so the dataset is the one the
local executor writes.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from ptp_tui.batch.job import Batch
from ptp_tui.batch.outcome import Outcome
from ptp_tui.batch.resume import split_skipped
from ptp_tui.batch.work import chunks, run_chunk
from ptp_tui.batch.workers import die_with_parent, ignore_stop_signals, stop_signals_ignored
from ptp_tui.errors import PtpError

# Dask's nannies start workers with glibc's heap trimmed at 64 KiB, so each of verification's arrays of a megabyte
# is mapped and faulted in afresh: a third more CPU (300 UR5e inputs: 3 s more system time). A local cluster's do not.
TRIM = "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_"


def run_dask(
    batch: Batch, scheduler: str | None, workers: int, force: bool, fail_fast: bool, report: Callable[[Outcome], None]
) -> tuple[list[Outcome], bool]:
    """Every input not skipped, a chunk per task, on the cluster at `scheduler` (or a LocalCluster of `workers`
    single-threaded processes); outcomes reported as they finish. Ctrl-C or SIGTERM cancels the cluster's tasks."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise PtpError("--executor dask needs the distributed package: pip install 'ptp_tui[dask]'") from None
    task = replace(batch, inputs=())
    cluster = local_cluster(workers) if scheduler is None else None
    try:
        client = Client(cluster or scheduler, timeout="20s")
    except OSError as exc:
        raise PtpError(f"--scheduler {scheduler}: cannot reach the Dask scheduler: {exc}") from None
    with client:
        if cluster is not None:  # its nannies and workers die with this process, so none writes without the lock
            from distributed.diagnostics.plugin import NannyPlugin, WorkerPlugin

            client.register_plugin(type("DieWithNanny", (WorkerPlugin,), {"setup": lambda self, worker: own_worker()})())
            client.register_plugin(type("DieWithBatch", (NannyPlugin,), {"setup": lambda self, nanny: die_with_parent()})())
        todo, outcomes = split_skipped(batch, force, report)
        futures = [client.submit(run_chunk, task, items, True, fail_fast, pure=False) for items in chunks(todo, fail_fast)]
        try:
            for future in as_completed(futures):
                collect(future.result(), outcomes, report)
                if fail_fast and any(o.status == "error" for o in outcomes):
                    client.cancel(futures)
                    return outcomes, len(outcomes) == len(batch.inputs)
        except BaseException:  # Ctrl-C, SIGTERM, a full disk: the queued tasks are cancelled on the cluster
            client.cancel(futures)
            raise
        finally:
            if cluster is not None:
                cluster.close()
    return outcomes, True


def local_cluster(workers: int) -> Any:
    """A LocalCluster of `workers` single-threaded processes, started with Ctrl-C, SIGTERM and SIGHUP ignored
    (they inherit that), glibc's own heap trimming (TRIM), no dashboard and no warning of a busy dashboard port."""
    import dask
    from distributed import LocalCluster

    with stop_signals_ignored(), dask.config.set({TRIM: None}):
        return LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=logging.ERROR, scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"},
        )


def collect(done: list[Outcome], outcomes: list[Outcome], report: Callable[[Outcome], None]) -> None:
    """Add and report a finished chunk's outcomes."""
    for outcome in done:
        outcomes.append(outcome)
        report(outcome)


def own_worker() -> None:
    """In each worker of the batch's own cluster: Ctrl-C of the terminal is the batch's to answer (it cancels the
    tasks and closes the cluster), so the worker leaves the terminal's process group (polars would answer a
    Ctrl-C inside a write itself, even an ignored one); and it dies with its nanny."""
    ignore_stop_signals()
    os.setpgid(0, 0)
    die_with_parent()
