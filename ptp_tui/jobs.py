"""Batch jobs: many waypoint files planned into one parquet dataset, safe to run unattended.

A job (a TOML file, or waypoint files named on the command line) plans every input with
every method and writes a flat output folder, each table under its own prefix so that one
glob reads it (`segments*.parquet`, also the name `ptp plan --out` writes):

    segments-<part>.parquet   one per input: the segments of every method (results.SEGMENT_SCHEMA)
    samples-<part>.parquet    one per input at the job's rate (none at rate 0)
    verify-<part>.parquet     one per input when the job verifies (results.VERIFY_SCHEMA)
    runs.parquet              one row per input and method of the latest run (results.RUNS_SCHEMA)
    .lock                     held with flock while a run is going

Every file appears atomically. An input's parts are written together, its segments part
renamed into place last; it carries, in its parquet metadata, the content hash the input was
planned from: it is the mark that the input is done, so a run killed at any moment loses at
most the inputs it was working on.
"""

from __future__ import annotations

import ctypes
import fcntl
import glob
import hashlib
import json
import math
import os
import re
import signal
import stat
import time
import tomllib
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from datetime import datetime, timezone
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from ptp_tui.atomic import signals_held
from ptp_tui.errors import PtpError, WriteError
from ptp_tui.options import Naming, PlanOptions, check_options, check_rate

REQUIRED_KEYS = ("name", "robot", "inputs", "output")
JOB_KEYS = {
    *REQUIRED_KEYS, "config", "methods", "accel", "blend", "tolerance", "rate", "verify", "degrees", "torque_safe",
}
# Per-input tables, in the order they are written: segments last, as the mark of a finished input.
TABLES = ("samples", "verify", "segments")
HASH_KEY = "ptp_content_hash"  # parquet metadata of a segments part: what it was planned from
RUNS_KEY = "ptp_runs"  # parquet metadata of a segments part: its runs rows, as JSON
SIZES_KEY = "ptp_part_sizes"  # parquet metadata of a segments part: the byte size of the input's other parts
LOCK = ".lock"
CHUNK = 16  # inputs read and planned together (planner.plan_many), then verified and written one by one


@dataclass(frozen=True)
class Job:
    """A validated job: what to plan, how, and where the dataset goes (paths already resolved)."""

    name: str
    robot: str
    inputs: tuple[str, ...]  # globs (or plain paths) relative to `folder`
    folder: Path
    output: Path
    config: str | None = None
    methods: tuple[str, ...] = ("proposed",)
    accel: str = "paper"
    blend: str = "through"  # continuous method: pass waypoints exactly (through) or within a zone
    tolerance: str | None = None  # zone blending: as `ptp plan --tolerance` (0.01, 0.01,0.02,..., 10%)
    rate: float = 0.0
    verify: bool = True
    degrees: bool = False
    torque_safe: bool = False  # point-to-point segments beyond rated torque slowed until they pass (torque_safe.py)

    @property
    def options(self) -> PlanOptions:
        """How every input of the job is planned, as `ptp plan` takes it."""
        return PlanOptions(self.methods, self.config, self.accel, self.blend, self.tolerance, self.rate,
                           self.torque_safe, self.verify, self.degrees)


def read_job(path: str | Path) -> Job:
    """Read and check a job file; globs, robot folders and the output are relative to its folder."""
    path = Path(path)
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise PtpError(f"{path}: no such job file") from None
    except tomllib.TOMLDecodeError as exc:
        raise PtpError(f"{path}: not valid TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise PtpError(f"{path}: cannot read: {exc}") from None
    unknown = sorted(set(raw) - JOB_KEYS)
    if unknown:
        raise PtpError(f"{path}: unknown key(s) {', '.join(unknown)} (known: {', '.join(sorted(JOB_KEYS))})")
    missing = [k for k in REQUIRED_KEYS if k not in raw]
    if missing:
        raise PtpError(f"{path}: missing key(s) {', '.join(missing)}")
    folder = path.resolve().parent
    robot = _text(path, "robot", raw["robot"])
    if (folder / robot / "robot.toml").is_file():
        robot = str(folder / robot)
    return check_job(
        path,
        name=_text(path, "name", raw["name"]),
        robot=robot,
        inputs=_texts(path, "inputs", raw["inputs"]),
        folder=folder,
        output=(folder / _text(path, "output", raw["output"])).resolve(),
        config=_text(path, "config", raw["config"]) if "config" in raw else None,
        methods=_texts(path, "methods", raw.get("methods", ["proposed"])),
        accel=_text(path, "accel", raw.get("accel", "paper")),
        blend=_text(path, "blend", raw.get("blend", "through")),
        tolerance=_tolerance(path, raw["tolerance"]) if "tolerance" in raw else None,
        rate=check_rate(raw.get("rate", 0.0), Naming(str(path))),
        verify=_flag(path, "verify", raw.get("verify", True)),
        degrees=_flag(path, "degrees", raw.get("degrees", False)),
        torque_safe=_flag(path, "torque_safe", raw.get("torque_safe", False)),
    )


def check_job(where: str | Path, **values: Any) -> Job:
    """A Job from already typed values, checking the choices that do not depend on the robot (options.check_options)."""
    job = Job(**values)
    checked = check_options(job.options, str(where))
    if not job.inputs:
        raise PtpError(f"{where}: no inputs; give waypoint files or globs")
    return replace(job, methods=checked.methods, rate=checked.rate)


def _text(where: Path, key: str, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise PtpError(f"{where}: {key} must be a non-empty string, got {value!r}")
    return value


def _texts(where: Path, key: str, value: Any) -> tuple[str, ...]:
    if not isinstance(value, list):
        raise PtpError(f"{where}: {key} must be a list of strings, got {value!r}")
    return tuple(_text(where, f"{key}[{i}]", v) for i, v in enumerate(value))


def _flag(where: Path, key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise PtpError(f"{where}: {key} must be true or false, got {value!r}")
    return value


def _tolerance(where: Path, value: Any) -> str:
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise PtpError(f"{where}: tolerance must be a number of rad or a string (0.01,0.02,... or 10%), got {value!r}")
    return str(value)


@dataclass(frozen=True)
class Input:
    """One waypoint file of a job: its name in the dataset, where it is, and its part file name."""

    source: str
    path: Path
    part: str


@dataclass(frozen=True)
class Batch:
    """A job ready to run: its inputs and the fingerprint of everything besides them that shapes results."""

    job: Job
    robot_folder: Path
    inputs: tuple[Input, ...]
    fingerprint: str
    run: dict[str, Any]  # robot, config, accel as recorded in segments and runs


def expand_inputs(job: Job) -> tuple[Input, ...]:
    """Every file the job's globs and paths name, each real file once however it is named (relative, absolute,
    ./, a symlink), none inside the job's output folder, sorted by source; a plain path is kept even if missing."""
    found: dict[str, str] = {}  # real path -> its shortest name, the source
    inside = 0
    for pattern in job.inputs:
        magic = glob.has_magic(pattern)
        for name in glob.glob(pattern, root_dir=job.folder, recursive=True) if magic else [pattern]:
            path = job.folder / name
            if magic and (path.is_dir() or not os.path.exists(path)):  # folders, dangling links
                continue
            real = os.path.realpath(path)
            if Path(real).is_relative_to(job.output):
                if not magic:
                    raise PtpError(f"job {job.name}: input {name} is inside the output folder {job.output}; an input is never an output")
                inside += 1
                continue
            check_regular(job, name, path)
            source = os.path.normpath(name)
            found[real] = min(found.get(real, source), source, key=lambda s: (len(s), s))
    if not found and inside:
        raise PtpError(
            f"job {job.name}: the inputs {', '.join(job.inputs)} match only files inside the output folder "
            f"{job.output} ({inside}), and results are never inputs; keep the waypoint files outside it"
        )
    if not found:
        raise PtpError(f"job {job.name}: the inputs {', '.join(job.inputs)} match no files in {job.folder}")
    return tuple(Input(s, job.folder / s, part_name(s)) for s in sorted(found.values()))


def check_regular(job: Job, name: str, path: Path) -> None:
    """Refuse an input that is not a regular file (a FIFO would block the run while it holds the lock)."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return  # a missing plain path: planning it records "no such file"
    except OSError as exc:
        raise PtpError(f"job {job.name}: input {name}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(mode):
        kind = "a FIFO" if stat.S_ISFIFO(mode) else "a folder" if stat.S_ISDIR(mode) else "a device or socket"
        raise PtpError(f"job {job.name}: input {name} is {kind}, not a regular file; give waypoint files")


def part_name(source: str) -> str:
    """File name (no suffix) of a source's parts: readable stem plus a hash of the whole source."""
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(source).stem)[:40]
    return f"{stem}-{hashlib.sha256(source.encode()).hexdigest()[:12]}"


def prepare(job: Job) -> Batch:
    """Load the job's robot, check its configuration, find the inputs and fingerprint the parameters."""
    from ptp_tui import __version__
    from ptp_tui.results import run_parameters
    from ptp_tui.robot import load_robot

    robot = load_robot(job.robot)
    if robot.has_dynamics and job.config is not None:
        raise PtpError(
            f"job {job.name}: robot {robot.name} derives its limits from its model; config applies to tabulated robots"
        )
    if not robot.has_dynamics:
        robot.config(job.config)
    if job.torque_safe and not robot.has_dynamics:
        raise PtpError(f"job {job.name}: torque_safe needs a robot with a dynamic model (a URDF); {robot.name} has none")
    params = {
        "version": __version__, "robot": robot_digest(robot.folder), "config": job.config, "accel": job.accel,
        "blend": job.blend, "tolerance": job.tolerance, "methods": job.methods, "rate": job.rate,
        "verify": job.verify, "degrees": job.degrees, "torque_safe": job.torque_safe,
    }
    fingerprint = hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()
    run = run_parameters(robot, job.config, job.accel, job.tolerance, job.torque_safe)
    return Batch(job, robot.folder, expand_inputs(job), fingerprint, run)


def robot_digest(folder: Path) -> str:
    """Hash of a robot's drive sheet and URDF, so a changed robot replans every input."""
    sheet = folder / "robot.toml"
    digest = hashlib.sha256(sheet.read_bytes())
    urdf = tomllib.loads(sheet.read_text(encoding="utf-8")).get("urdf")
    if isinstance(urdf, str) and (folder / urdf).is_file():
        digest.update((folder / urdf).read_bytes())
    return digest.hexdigest()


def content_key(fingerprint: str, data: bytes) -> str:
    """The content hash of one input: its bytes plus the job's fingerprint."""
    return hashlib.sha256(fingerprint.encode() + hashlib.sha256(data).digest()).hexdigest()


def stamp() -> str:
    """Local time now, ISO 8601 with its UTC offset, to the second."""
    return datetime.now().astimezone().isoformat(timespec="seconds")


@dataclass(frozen=True)
class Outcome:
    """What happened to one input: ok, skipped (unchanged since its last success) or error."""

    source: str
    status: str
    rows: tuple[dict[str, Any], ...]  # runs rows, one per method
    error: str | None = None
    seconds: float = 0.0
    at: str = field(default_factory=stamp)


def table_paths(output: Path, part: str) -> dict[str, Path]:
    """Where an input's part of each table goes: `<table>-<part>.parquet` in the output folder."""
    return {table: output / f"{table}-{part}.parquet" for table in TABLES}


def wanted_tables(job: Job) -> set[str]:
    """The tables a job writes for every input: segments, samples at a positive rate, verify if on."""
    return {"segments"} | ({"samples"} if job.rate > 0 else set()) | ({"verify"} if job.verify else set())


def skipped(batch: Batch, item: Input) -> Outcome | None:
    """The outcome of an input whose parts are current (nothing to do), else None."""
    try:
        key = content_key(batch.fingerprint, item.path.read_bytes())
    except OSError:
        return None  # planning it records the error
    done = finished_rows(table_paths(batch.job.output, item.part), key, wanted_tables(batch.job))
    return None if done is None else Outcome(item.source, "skipped", tuple({**r, "status": "skipped"} for r in done))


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


def run_chunk(batch: Batch, items: list[Input], force: bool) -> list[Outcome]:
    """Run a few inputs: the unchanged ones are skipped, the others planned together and each verified and
    written on its own."""
    outcomes = {}
    for item in items:
        if not force and (outcome := skipped(batch, item)) is not None:
            outcomes[item.source] = outcome
    todo = [item for item in items if item.source not in outcomes]
    ready = plan_together(batch, todo)
    for item in todo:
        if _stop and _stop[0].is_set():
            break  # the batch was stopped: the rest of the chunk is planned by the next run
        outcomes[item.source] = run_input(batch, item, True, ready.get(item.source))
    return [outcomes[item.source] for item in items if item.source in outcomes]


def run_input(batch: Batch, item: Input, force: bool, ready: Prepared | None = None) -> Outcome:
    """Plan one input with every method (or take its `ready` plans) and write its parts, or skip it if its
    parts are current."""
    if not force and (outcome := skipped(batch, item)) is not None:
        return outcome
    start = time.perf_counter() - (sum(ready.seconds.values()) if ready else 0.0)
    paths = table_paths(batch.job.output, item.part)
    key = None
    try:
        key = content_key(batch.fingerprint, item.path.read_bytes())
        rows = plan_and_write(batch, item, key, paths, ready)
    except WriteError:
        raise  # a full disk fails every input after it: the batch stops, earlier results intact
    except Exception as exc:  # one bad input must not stop the batch: record it, keep its earlier parts, go on
        message = error_message(exc, item.path)
        rows = tuple(error_row(batch, item, m, message, key) for m in batch.job.methods)
    failed = [r["error"] for r in rows if r["status"] == "error"]
    status = "error" if failed else "ok"
    return Outcome(item.source, status, rows, failed[0] if failed else None, time.perf_counter() - start)


def error_row(batch: Batch, item: Input, method: str, message: str, key: str | None) -> dict[str, Any]:
    """The runs row of a method that failed on an input."""
    return {**batch.run, "source": item.source, "method": method, "status": "error", "error": message, "content_hash": key}


def error_message(exc: Exception, path: Path) -> str:
    """The runs table's error text: a PtpError as it is, a file error with its file, anything else as internal."""
    if isinstance(exc, PtpError):
        return str(exc)
    if isinstance(exc, OSError):
        return f"{exc.filename or path}: {exc.strerror or exc}"
    return f"internal error: {type(exc).__name__}: {exc}"


def finished_rows(paths: dict[str, Path], key: str, wanted: set[str]) -> list[dict[str, Any]] | None:
    """The runs rows stored with an input's parts if every method succeeded from `key` and exactly the
    wanted parts are there, whole (each footer readable and planned from `key`, each companion of the size
    its segments part recorded); None if the input must be planned again."""
    import polars as pl

    if any(path.is_file() != (table in wanted) for table, path in paths.items()):
        return None
    try:
        metas = {table: pl.read_parquet_metadata(paths[table]) for table in wanted}
        sizes = json.loads(metas["segments"][SIZES_KEY])
        rows = json.loads(metas["segments"][RUNS_KEY])
        actual = {paths[t].name: paths[t].stat().st_size for t in wanted - {"segments"}}
    except (OSError, KeyError, ValueError, pl.exceptions.PolarsError):
        return None
    if any(meta.get(HASH_KEY) != key for meta in metas.values()) or sizes != actual:
        return None
    if any(r["status"] != "ok" for r in rows):
        return None
    return [{**r, "planned_at": datetime.fromisoformat(r["planned_at"])} for r in rows]


def plan_and_write(
    batch: Batch, item: Input, key: str, paths: dict[str, Path], ready: Prepared | None = None
) -> tuple[dict[str, Any], ...]:
    """Plan (and verify) every method on one input, write its parts together (segments renamed last),
    and return its runs rows.

    A method that cannot plan the input, or whose verification fails, is an error row, so a rerun plans
    it again; the methods that planned are written all the same (verify.parquet says where one fails)."""
    import polars as pl

    from ptp_tui.pipeline import verify_runs
    from ptp_tui.results import samples_frame, segments_frame, verify_frame, write_all_atomic
    from ptp_tui.waypoints import read_waypoints

    job = batch.job
    robot = worker_robot(batch.robot_folder)
    points = ready.points if ready else read_waypoints(
        item.path, robot.joint_names, robot.position_limits, job.degrees, robot.prismatic
    )
    planned: dict[str, Any] = {}
    rows: dict[str, dict[str, Any]] = {}
    failure: PtpError | None = None
    for method in job.methods:
        try:
            traj, seconds = plan_method(batch, robot, points.positions, method, ready)
        except PtpError as exc:  # this method cannot plan the input: the others are still written
            failure = failure or exc
            rows[method] = error_row(batch, item, method, str(exc), key)
            continue
        planned[method] = traj
        rows[method] = {
            **batch.run, "source": item.source, "method": method, "status": "ok", "content_hash": key,
            "n_segments": traj.n_segments, "total_time": traj.total_time,
            "plan_seconds": seconds, "planned_at": datetime.now(timezone.utc),
        }
    if failure is not None and not planned:
        raise failure
    trajs = list(planned.values())
    frames = {"samples": pl.concat([samples_frame(t, job.rate, item.source, robot) for t in trajs])} if job.rate > 0 else {}
    reports = verify_runs(robot, trajs, job.options) if job.verify else []
    for method, report in zip(planned, reports):
        rows[method]["verified"] = report.ok
        if not report.ok:
            from ptp_tui.verify_text import format_violation

            worst = format_violation(report.violations()[0])
            rows[method].update(status="error", error=f"{method}: verification failed: {worst}")
    if reports:
        frames["verify"] = pl.concat([verify_frame(r, item.source, batch.run) for r in reports])
    frames["segments"] = pl.concat([segments_frame(t, item.source, batch.run) for t in trajs])
    ordered = tuple(rows[m] for m in job.methods)
    stored = json.dumps(list(ordered), default=datetime.isoformat)
    write_all_atomic(
        {paths[t]: frames[t] for t in TABLES if t in frames}, {HASH_KEY: key, RUNS_KEY: stored}, SIZES_KEY, holds_lock
    )
    for table in set(TABLES) - set(frames):
        paths[table].unlink(missing_ok=True)  # left by an earlier run with other parameters
    return ordered


def plan_method(batch: Batch, robot: Any, positions: Any, method: str, ready: Prepared | None) -> tuple[Any, float]:
    """One method's trajectory of an input (taken from `ready` if planned together) and its planning time (s)."""
    from ptp_tui.api import plan_robot
    from ptp_tui.pipeline import make_torque_safe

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
    return traj, seconds


_robots: dict[Path, Any] = {}
_parent: list[int] = []  # in a worker: the pid of the batch that holds the lock
_stop: list[Any] = []  # in a worker: the event the batch sets when it is stopped (Ctrl-C, SIGTERM, SIGHUP)
PR_SET_PDEATHSIG = 1  # linux/prctl.h


def worker_init(parent: int, stop: Any) -> None:
    """In each worker: ignore the signals the batch answers, be killed when the parent dies (Linux prctl death
    signal), then check the parent is still the one that started it (it may have died before that was set)."""
    _parent.append(parent)
    _stop.append(stop)
    ignore_stop_signals()  # the batch stops its workers through `stop`; a signal here would cut an import or a write
    die_with_parent()
    holds_lock()


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def ignore_stop_signals() -> None:
    """Ignore Ctrl-C, SIGTERM and SIGHUP in a worker (they may arrive blocked): the batch answers them."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


@contextmanager
def stop_signals_ignored() -> Iterator[None]:
    """Ctrl-C, SIGTERM and SIGHUP ignored while worker processes are started: they inherit that from the start."""
    with signals_held():
        previous = {s: signal.signal(s, signal.SIG_IGN) for s in STOP_SIGNALS}
        try:
            yield
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)


def die_with_parent() -> None:
    """Ask the kernel to SIGKILL this process when its parent dies (Linux prctl; elsewhere nothing)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):  # not Linux: the parent check before every write still holds
        pass


def holds_lock() -> None:
    """Called before an input's files are renamed into place: a worker whose parent (the lock holder) is gone
    exits at once, so no file is written by a process that does not hold the lock."""
    if _parent and os.getppid() != _parent[0]:
        os._exit(1)


class Stopped(KeyboardInterrupt):
    """SIGTERM or SIGHUP: the batch stops as on Ctrl-C (whole files only), and the command exits 128 + signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum
        self.exit_code = 128 + signum


@contextmanager
def stop_on_signals() -> Iterator[None]:
    """While a batch runs, SIGTERM and SIGHUP raise Stopped in it (as Ctrl-C raises KeyboardInterrupt)."""

    def stop(signum: int, frame: Any) -> None:
        raise Stopped(signum)

    previous = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def worker_robot(folder: Path) -> Any:
    """The robot of a folder, loaded once per process (each worker loads its own)."""
    if folder not in _robots:
        from ptp_tui.robot import load_robot

        _robots[folder] = load_robot(folder)
    return _robots[folder]


@dataclass(frozen=True)
class Result:
    """A finished (or stopped) run: the outcome of every input it got to, in input order."""

    batch: Batch
    outcomes: tuple[Outcome, ...]
    complete: bool  # every input was run (not stopped by --fail-fast)
    seconds: float
    workers: int
    pruned: tuple[str, ...] = ()  # part files removed (--prune)
    strays: tuple[str, ...] = ()  # part files of sources not in this job, kept

    def count(self, status: str) -> int:
        return sum(o.status == status for o in self.outcomes)

    @property
    def exit_code(self) -> int:
        """0 when every input succeeded (or was unchanged), 1 when some failed or were not run."""
        return 0 if self.complete and self.count("error") == 0 else 1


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
    """Run every input (in `workers` processes), report each outcome, then write runs.parquet. The parts of
    sources not in the job are kept (other jobs' or earlier runs' results), removed only with `prune`
    once every input was run, each logged before it goes. With the dask executor, the chunks run on a Dask
    cluster (`scheduler`'s, or a local one of `workers` processes) and this process keeps the lock and runs."""
    output = batch.job.output
    start = time.perf_counter()
    with locked(output), stop_on_signals():
        remove_temporaries(output)
        if executor == "dask":
            from ptp_tui.dask_run import run_dask

            outcomes, complete = run_dask(batch, scheduler, workers, force, fail_fast, report)
        elif workers > 1:
            outcomes, complete = run_parallel(batch, workers, force, fail_fast, report)
        else:
            outcomes, complete = run_serial(batch, force, fail_fast, report)
        order = {item.source: i for i, item in enumerate(batch.inputs)}
        outcomes = tuple(sorted(outcomes, key=lambda o: order[o.source]))
        others = stray_parts(batch)
        pruned = remove_parts(others, log) if prune and complete else ()
        write_runs(batch, outcomes)
        remove_temporaries(output)  # of a worker that died mid-write (its input ran again elsewhere)
    strays = tuple(str(path) for path in others if str(path) not in pruned)
    return Result(batch, outcomes, complete, time.perf_counter() - start, workers, pruned, strays)


def chunks(items: tuple[Input, ...] | list[Input], fail_fast: bool) -> Iterator[list[Input]]:
    """The inputs CHUNK at a time (one at a time with --fail-fast, which stops at the first failure)."""
    size = 1 if fail_fast else CHUNK
    for start in range(0, len(items), size):
        yield list(items[start : start + size])


def run_serial(batch: Batch, force: bool, fail_fast: bool, report: Callable) -> tuple[list[Outcome], bool]:
    """Every input in this process, in order, a chunk at a time."""
    outcomes = []
    for items in chunks(batch.inputs, fail_fast):
        for outcome in run_chunk(batch, items, force):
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
                pending = {pool.submit(run_chunk, task, items, True) for items in chunks(todo, fail_fast)}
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


def split_skipped(batch: Batch, force: bool, report: Callable) -> tuple[list[Input], list[Outcome]]:
    """The inputs to plan, and the outcomes (reported) of those unchanged since their last success."""
    todo, outcomes = [], []
    for item in batch.inputs:
        outcome = None if force else skipped(batch, item)
        if outcome is None:
            todo.append(item)
        else:
            outcomes.append(outcome)
            report(outcome)
    return todo, outcomes


def write_runs(batch: Batch, outcomes: tuple[Outcome, ...]) -> None:
    """runs.parquet: one row per input and method of this run, with the job's parameters, then the earlier
    rows of sources not in this job whose parts are still in the folder."""
    import polars as pl

    from ptp_tui.results import runs_frame, write_atomic

    job = batch.job
    params = {
        "job": job.name, "blend": job.blend, "tolerance": job.tolerance, "rate": job.rate, "verify": job.verify,
        "degrees": job.degrees, "torque_safe": job.torque_safe,
    }
    rows = runs_frame([{**row, **params} for o in outcomes for row in o.rows])
    write_atomic(pl.concat([rows, earlier_runs(batch, rows.schema)]), job.output / "runs.parquet")


def earlier_runs(batch: Batch, schema: Any) -> Any:
    """The previous runs.parquet's rows of sources not among this job's inputs whose segments part is still
    there (empty if there is none, or it is not a runs table)."""
    import polars as pl

    path = batch.job.output / "runs.parquet"
    mine = [item.source for item in batch.inputs]
    try:
        old = pl.read_parquet(path).select(list(schema)).cast(dict(schema)) if path.is_file() else None
    except (OSError, pl.exceptions.PolarsError):
        old = None
    if old is None:
        return pl.DataFrame(schema=schema)
    kept = [s for s in old["source"].unique().to_list() if s not in mine and there(batch, s)]
    return old.filter(pl.col("source").is_in(kept)).sort("source", maintain_order=True)


def there(batch: Batch, source: str | None) -> bool:
    """Whether a source's segments part is in the output folder."""
    return source is not None and (batch.job.output / f"segments-{part_name(source)}.parquet").is_file()


def remove_temporaries(output: Path) -> None:
    """Delete the temporary files a killed run left behind (never read: they are not *.parquet)."""
    for tmp in output.glob(".*.tmp"):
        tmp.unlink(missing_ok=True)


def stray_parts(batch: Batch) -> list[Path]:
    """The part files of sources not among the job's inputs: another job's, or of inputs that are gone."""
    keep = {item.part for item in batch.inputs}
    return [
        path for table in TABLES for path in sorted(batch.job.output.glob(f"{table}-*.parquet"))
        if path.stem.removeprefix(f"{table}-") not in keep
    ]


def remove_parts(paths: list[Path], log: Callable[[str], None]) -> tuple[str, ...]:
    """Remove part files (--prune), logging each before it goes."""
    for path in paths:
        log(f"{stamp()} removing {path}")
        path.unlink(missing_ok=True)
    return tuple(str(path) for path in paths)


def log_line(outcome: Outcome) -> str:
    """One line per input for the log: timestamp, status, source and what happened."""
    head = f"{outcome.at} {outcome.status:<7} {outcome.source}"
    if outcome.status == "error":
        return f"{head}: {outcome.error}"
    times = ", ".join(f"{r['method']} {r['total_time']:.4f} s" for r in outcome.rows)
    when = f"in {outcome.seconds:.3f} s" if outcome.status == "ok" else "unchanged since its last success"
    return f"{head}: {times} ({when})"


def summary_text(result: Result) -> str:
    """The closing table: inputs per status, then every failed input with its error."""
    job = result.batch.job
    total = len(result.batch.inputs)
    not_run = total - len(result.outcomes)
    lines = [
        f"job {job.name}: {total} inputs x {len(job.methods)} methods ({', '.join(job.methods)}) -> {job.output}",
        f"{'status':<8} {'inputs':>7}",
        *(f"{s:<8} {result.count(s):>7}" for s in ("ok", "skipped", "error")),
    ]
    if not_run:
        lines.append(f"{'not run':<8} {not_run:>7}  (stopped by --fail-fast)")
    lines.append(f"{'total':<8} {total:>7}  in {result.seconds:.2f} s with {result.workers} worker(s)")
    lines.extend(method_table(result))
    if result.pruned:
        lines.append(f"removed {len(result.pruned)} part file(s) of sources not in the job (--prune)")
    if result.strays:
        lines.append(f"kept {len(result.strays)} part file(s) of sources not in this job (--prune removes them)")
    failed = [o for o in result.outcomes if o.status == "error"]
    if failed:
        lines.append("failed inputs:")
        lines.extend(f"  {o.source}: {o.error}" for o in failed)
    return "\n".join(lines) + "\n"


def summary_json(result: Result) -> dict[str, Any]:
    """The run as plain data (what `ptp batch --json` prints)."""
    job = result.batch.job
    return {
        "job": job.name, "output": str(job.output), "methods": list(job.methods), "workers": result.workers,
        "inputs": len(result.batch.inputs), "ok": result.count("ok"), "skipped": result.count("skipped"),
        "error": result.count("error"), "not_run": len(result.batch.inputs) - len(result.outcomes),
        "seconds": result.seconds, "exit_code": result.exit_code, "pruned": list(result.pruned),
        "kept": list(result.strays), "by_method": method_summary(result),
        "results": [{"source": o.source, "status": o.status, "error": o.error} for o in result.outcomes],
    }


def method_summary(result: Result) -> list[dict[str, Any]]:
    """Per method, the inputs that passed (ok or skipped) by cycle time: fastest, slowest, total; and failures."""
    summary = []
    for method in result.batch.job.methods:
        rows = [r for o in result.outcomes for r in o.rows if r["method"] == method]
        passed = sorted((r["total_time"], r["source"]) for r in rows if r["status"] in ("ok", "skipped"))
        summary.append({
            "method": method, "passed": len(passed), "failed": len(rows) - len(passed),
            "fastest": {"source": passed[0][1], "total_time": passed[0][0]} if passed else None,
            "slowest": {"source": passed[-1][1], "total_time": passed[-1][0]} if passed else None,
            "total_time": math.fsum(t for t, _ in passed),
        })
    return summary


def method_table(result: Result) -> list[str]:
    """The closing table's cycle times: per method, fastest and slowest input, total, and failures."""
    lines = [f"{'method':<11} {'passed':>6} {'failed':>6} {'fastest (s)':>12} {'slowest (s)':>12} {'total (s)':>11}"]
    for m in method_summary(result):
        lines.append(
            f"{m['method']:<11} {m['passed']:>6} {m['failed']:>6} {_cycle(m['fastest'])} {_cycle(m['slowest'])} "
            f"{m['total_time']:>11.4f}"
        )
        if m["fastest"]:
            lines.append(f"{'':<11} fastest {m['fastest']['source']}, slowest {m['slowest']['source']}")
    return lines


def _cycle(entry: dict[str, Any] | None) -> str:
    return f"{entry['total_time']:>12.4f}" if entry else f"{'-':>12}"


def direct_job(
    patterns: list[str], robot: str, output: Path, config: str | None, methods: list[str] | None,
    accel: str, rate: float, degrees: bool, verify: bool, blend: str = "through", tolerance: str | None = None,
    torque_safe: bool = False,
) -> Job:
    """A job from waypoint files or globs named on the command line (relative to the current folder)."""
    return check_job(
        "ptp batch", name="batch", robot=robot, inputs=tuple(patterns), folder=Path.cwd(), output=output.resolve(),
        config=config, methods=tuple(methods or ("proposed",)), accel=accel, rate=check_rate(rate, Naming("ptp batch")),
        degrees=degrees, verify=verify, blend=blend, tolerance=tolerance, torque_safe=torque_safe,
    )
