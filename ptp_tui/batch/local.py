"""Running a batch: the output folder's lock, then the inputs in this process or in a pool of local
worker processes (or on Dask, batch/dask_executor.py), then runs.parquet."""

from __future__ import annotations

import fcntl
import os
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import replace
from multiprocessing import get_context
from pathlib import Path

from ptp_tui.atomic import signals_held
from ptp_tui.batch.job import Batch
from ptp_tui.batch.outcome import Outcome, Result, stamp
from ptp_tui.batch.resume import remove_sources, remove_temporaries, split_skipped, stray_sources, write_runs
from ptp_tui.batch.work import chunks, run_chunk
from ptp_tui.batch.workers import stop_on_signals, worker_init
from ptp_tui.dataset import LOCK
from ptp_tui.errors import PtpError

@contextmanager
def locked(output: Path) -> Iterator[None]:
    """Hold the output folder's lock file for the run; a second run fails at once with a clear message."""
    try:
        output.mkdir(parents=True, exist_ok=True)
        handle = open(output / LOCK, "a+", encoding="utf-8")
    except OSError as exc:
        raise PtpError(f"{output}: cannot create the output folder or its lock: {exc.strerror or exc}") from None
    with handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            holder = handle.read().strip() or "another process"
            raise PtpError(
                f"{output / LOCK}: another run is writing to this output folder ({holder}); "
                "nothing was done: wait for it to finish, or give another output folder"
            ) from None
        handle.seek(0)
        handle.truncate()
        handle.write(f"pid {os.getpid()} since {stamp()}\n")
        handle.flush()
        yield


def run_batch(
    batch: Batch, workers: int = 1, force: bool = False, fail_fast: bool = False,
    report: Callable[[Outcome], None] = lambda outcome: None, prune: bool = False,
    log: Callable[[str], None] = lambda line: None, scheduler: str | None = None, executor: str = "local",
) -> Result:
    """Run every input (in `workers` processes), report each outcome, then write runs.parquet. The rows of
    sources not in the job are kept (other jobs' or earlier runs' results), removed only with `prune`
    once every input was run, each source logged before it goes. With the dask executor, the chunks run on a Dask
    cluster (`scheduler`'s, or a local one of `workers` processes) and this process keeps the lock and runs."""
    output = batch.job.output
    start = time.perf_counter()
    with locked(output), stop_on_signals():
        remove_temporaries(output)
        try:
            outcomes, complete = run_executor(batch, executor, scheduler, workers, force, fail_fast, report)
            order = {item.source: i for i, item in enumerate(batch.inputs)}
            outcomes = tuple(sorted(outcomes, key=lambda o: order[o.source]))
            others = stray_sources(batch)
            pruned = remove_sources(batch, others, log) if prune and complete else ()
            write_runs(batch, outcomes)
        finally:  # also on Ctrl-C: a cluster's worker killed mid-write (its input ran again elsewhere, or not yet)
            remove_temporaries(output)
    strays = tuple(s for sources in others.values() for s in sources if s not in pruned)
    return Result(batch, outcomes, complete, time.perf_counter() - start, workers, pruned, strays)


def run_executor(
    batch: Batch, executor: str, scheduler: str | None, workers: int, force: bool, fail_fast: bool, report: Callable
) -> tuple[list[Outcome], bool]:
    """The outcomes of the inputs not skipped, from the executor asked for, and whether every input was run."""
    if executor == "dask":
        from ptp_tui.batch.dask_executor import run_dask

        return run_dask(batch, scheduler, workers, force, fail_fast, report)
    if workers > 1:
        return run_parallel(batch, workers, force, fail_fast, report)
    return run_serial(batch, force, fail_fast, report)


def run_serial(batch: Batch, force: bool, fail_fast: bool, report: Callable) -> tuple[list[Outcome], bool]:
    """Every input in this process, in order, a chunk at a time."""
    outcomes = []
    for items in chunks(batch.inputs, fail_fast):
        for outcome in run_chunk(batch, items, force, fail_fast):
            outcomes.append(outcome)
            report(outcome)
            if fail_fast and outcome.status == "error":
                return outcomes, len(outcomes) == len(batch.inputs)
    return outcomes, True


def run_parallel(batch: Batch, workers: int, force: bool, fail_fast: bool, report: Callable) -> tuple[list[Outcome], bool]:
    """Inputs spread over `workers` fresh processes (spawned: no inherited threads or locks), a chunk per
    task; unchanged inputs are skipped here, without a round trip to a worker."""
    task = replace(batch, inputs=())  # what a worker needs, without the list of every input to pickle each time
    context = get_context("spawn")
    stop = context.Event()
    pool_options = {"mp_context": context, "initializer": worker_init, "initargs": (os.getpid(), stop)}
    with ProcessPoolExecutor(workers, **pool_options) as pool:
        pending: set[Future] = set()
        try:
            todo, outcomes = split_skipped(batch, force, report)
            with signals_held():  # workers start with Ctrl-C, SIGTERM and SIGHUP blocked: the batch answers them
                pending = {pool.submit(run_chunk, task, items, True, fail_fast) for items in chunks(todo, fail_fast)}
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    for outcome in future.result():
                        outcomes.append(outcome)
                        report(outcome)
                if fail_fast and any(o.status == "error" for o in outcomes):
                    for future in pending:
                        future.cancel()
                    finished = [f for f in pending if not f.cancelled()]
                    for future in finished:
                        for outcome in future.result():
                            outcomes.append(outcome)
                            report(outcome)
                    return outcomes, len(outcomes) == len(batch.inputs)
        except BaseException:  # Ctrl-C, SIGTERM, a full disk: drop the queued inputs, finish the ones being written
            stop.set()
            pool.shutdown(cancel_futures=True)  # here, not on leaving `with`, which would plan every queued one
            raise
    return outcomes, True
