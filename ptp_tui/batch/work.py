"""The work of a batch on one task: its inputs planned CHUNK at a time together, each verified on its own,
and each part they belong to rewritten once (batch/parts.py), atomically.

This is what a worker process (local or on Dask) runs.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, replace
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ptp_tui.batch.job import Batch, Input
from ptp_tui.batch.outcome import Outcome
from ptp_tui.batch.parts import Planned, write_part
from ptp_tui.batch.resume import content_key, done_outcomes
from ptp_tui.batch.workers import _stop, holds_lock
from ptp_tui.errors import PtpError

if TYPE_CHECKING:
    from ptp_tui.results import RunRow

CHUNK = 16  # inputs read and planned together (planner.plan_many), then verified one by one


def chunks(items: tuple[Input, ...] | list[Input], fail_fast: bool) -> Iterator[list[Input]]:
    """The tasks of a run: every input of a part in one task (so no two workers rewrite one file), parts taken
    in input order and joined until a task has CHUNK inputs (one part a task with --fail-fast)."""
    parts: dict[str, list[Input]] = {}
    for item in items:
        parts.setdefault(item.part, []).append(item)
    task: list[Input] = []
    for inputs in parts.values():
        task += inputs
        if fail_fast or len(task) >= CHUNK:
            yield task
            task = []
    if task:
        yield task


@dataclass(frozen=True)
class Prepared:
    """An input read and planned together with others (`plan_together`): its waypoints, its point-to-point
    trajectories by method, and each one's share of the planning time (s)."""

    points: Any  # waypoints.Waypoints
    trajectories: dict[str, Any]
    seconds: dict[str, float]


def plan_together(batch: Batch, items: list[Input]) -> dict[str, Prepared]:
    """Read the inputs, compute each one's limits once, and plan every point-to-point method of all of them
    in one planner.plan_many call. An input that fails here is left out: run_input plans it alone and
    records its error (and if the batch call fails, every input is planned alone)."""
    from ptp_tui.limits import segment_limits
    from ptp_tui.planner import METHODS, plan_many
    from ptp_tui.waypoints import read_waypoints

    job = batch.job
    robot = worker_robot(batch.robot_folder)
    read, limits = {}, {}
    for item in items:
        try:
            read[item.source] = read_waypoints(
                item.path, robot.joint_names, robot.position_limits, job.degrees, robot.prismatic
            )
            limits[item.source] = segment_limits(robot, read[item.source].positions, job.config, job.accel)
        except Exception:  # any failure: run_input meets it again on its own and records it
            read.pop(item.source, None)
    ready = {source: Prepared(points, {}, {}) for source, points in read.items()}
    sizes = {source: max(len(points.positions) - 1, 0) for source, points in read.items()}
    for method in (m for m in job.methods if m in METHODS):
        start = time.perf_counter()
        try:
            trajs = plan_many([p.positions for p in read.values()], list(limits.values()), robot.joint_names, method)
        except PtpError:
            return {}
        share = (time.perf_counter() - start) / max(sum(sizes.values()), 1)
        for source, traj in zip(read, trajs):
            ready[source].trajectories[method] = traj
            ready[source].seconds[method] = share * sizes[source]
    return ready


def run_chunk(batch: Batch, items: list[Input], force: bool, fail_fast: bool = False) -> list[Outcome]:
    """Run a task's inputs: the unchanged ones are skipped, the others planned CHUNK at a time together and
    each verified on its own; each part is rewritten once, when its last input is planned (or the run stops
    here: the batch was stopped, or an input failed at --fail-fast)."""
    outcomes = {} if force else done_outcomes(batch, items)
    todo = [item for item in items if item.source not in outcomes]
    left = Counter(item.part for item in todo)
    planned: dict[str, dict[str, Planned]] = {}
    for start in range(0, len(todo), CHUNK):
        piece = todo[start : start + CHUNK]
        ready = plan_together(batch, piece)
        for item in piece:
            if _stop and _stop[0].is_set():
                return written(batch, planned, outcomes, items)  # the rest is planned by the next run
            outcome, done = run_input(batch, item, ready.get(item.source))
            outcomes[item.source] = outcome
            if done is not None:
                planned.setdefault(item.part, {})[item.source] = done
            left[item.part] -= 1
            if fail_fast and outcome.status == "error":
                return written(batch, planned, outcomes, items)
            if not left[item.part] and item.part in planned:
                write_part(batch.job.output, item.part, planned.pop(item.part), before_rename=holds_lock)
    return written(batch, planned, outcomes, items)


def written(
    batch: Batch, planned: dict[str, dict[str, Planned]], outcomes: dict[str, Outcome], items: list[Input]
) -> list[Outcome]:
    """Write the parts still holding planned inputs; the outcomes of the task's inputs that ran, in their order."""
    for part, inputs in planned.items():
        write_part(batch.job.output, part, inputs, before_rename=holds_lock)
    return [outcomes[item.source] for item in items if item.source in outcomes]


def run_input(batch: Batch, item: Input, ready: Prepared | None = None) -> tuple[Outcome, Planned | None]:
    """Plan one input with every method (or take its `ready` plans): its outcome, and what to write of it (None
    if no method planned)."""
    start = time.perf_counter() - (sum(ready.seconds.values()) if ready else 0.0)
    key, done = None, None
    try:
        key = content_key(batch.fingerprint, item.path.read_bytes())
        done = plan_input(batch, item, key, ready)
        rows = done.rows
    except Exception as exc:  # one bad input must not stop the batch: record it, keep its earlier rows, go on
        message = error_message(exc, item.path)
        rows = tuple(error_row(batch, item, m, message, key) for m in batch.job.methods)
    failed = [r.error for r in rows if r.status == "error"]
    status = "error" if failed else "ok"
    return Outcome(item.source, status, rows, failed[0] if failed else None, time.perf_counter() - start), done


def error_row(batch: Batch, item: Input, method: str, message: str, key: str | None) -> RunRow:
    """The runs row of a method that failed on an input."""
    from ptp_tui.results import RunRow

    return RunRow(item.source, method, "error", batch.run, key, error=message)


def error_message(exc: Exception, path: Path) -> str:
    """The runs table's error text: a PtpError as it is, a file error with its file, anything else as internal."""
    if isinstance(exc, PtpError):
        return str(exc)
    if isinstance(exc, OSError):
        return f"{exc.filename or path}: {exc.strerror or exc}"
    return f"internal error: {type(exc).__name__}: {exc}"


def plan_input(batch: Batch, item: Input, key: str, ready: Prepared | None = None) -> Planned:
    """Plan (and verify) every method on one input: its runs rows and what to write of it (parts.Planned).

    A method that cannot plan the input, or whose verification fails, is an error row, so a rerun plans
    it again; the methods that planned are written all the same (verify.parquet says where one fails)."""
    import polars as pl

    from ptp_tui.pipeline import verify_runs
    from ptp_tui.results import RunRow, samples_frame
    from ptp_tui.waypoints import read_waypoints

    job = batch.job
    robot = worker_robot(batch.robot_folder)
    points = ready.points if ready else read_waypoints(
        item.path, robot.joint_names, robot.position_limits, job.degrees, robot.prismatic
    )
    planned: dict[str, Any] = {}
    rows: dict[str, RunRow] = {}
    failure: PtpError | None = None
    for method in job.methods:
        try:
            traj, seconds = plan_method(batch, robot, points.positions, method, ready)
        except PtpError as exc:  # this method cannot plan the input: the others are still written
            failure = failure or exc
            rows[method] = error_row(batch, item, method, str(exc), key)
            continue
        planned[method] = traj
        at = datetime.now(timezone.utc)
        rows[method] = RunRow(item.source, method, "ok", batch.run, key, traj.n_segments, traj.total_time, seconds, at)
    if failure is not None and not planned:
        raise failure
    trajs = list(planned.values())
    samples = pl.concat([samples_frame(t, job.rate, item.source, robot) for t in trajs]) if job.rate > 0 else None
    reports = verify_runs(robot, trajs, job.options) if job.verify else []
    for method, report in zip(planned, reports):
        rows[method] = replace(rows[method], verified=report.ok)
        if not report.ok:
            from ptp_tui.verify_text import format_violation

            worst = format_violation(report.violations()[0])
            rows[method] = replace(rows[method], status="error", error=f"{method}: verification failed: {worst}")
    return Planned(key, tuple(rows[m] for m in job.methods), samples, tuple(trajs), tuple(reports), batch.run)


def plan_method(batch: Batch, robot: Any, positions: Any, method: str, ready: Prepared | None) -> tuple[Any, float]:
    """One method's trajectory of an input (taken from `ready` if planned together) and its planning time (s)."""
    from ptp_tui.api import plan_robot
    from ptp_tui.pipeline import make_fastest, make_torque_safe

    job = batch.job
    start = time.perf_counter()
    if ready and method in ready.trajectories:
        traj, seconds = ready.trajectories[method], ready.seconds[method]
    else:
        traj = plan_robot(robot, positions, method, job.config, job.accel, job.blend, job.options.zone)
        seconds = time.perf_counter() - start
    if job.torque_safe:
        start = time.perf_counter()
        (safe,) = make_torque_safe(robot, [traj], job.options)
        traj, seconds = safe.trajectory, seconds + time.perf_counter() - start
    if job.torque_fastest:
        start = time.perf_counter()
        (fast,) = make_fastest(robot, [traj], job.options)
        traj, seconds = (traj if fast is None else fast.trajectory), seconds + time.perf_counter() - start
    return traj, seconds
_robots: dict[Path, Any] = {}


def worker_robot(folder: Path) -> Any:
    """The robot of a folder, loaded once per process (each worker loads its own)."""
    if folder not in _robots:
        from ptp_tui.robot import load_robot

        _robots[folder] = load_robot(folder)
    return _robots[folder]
