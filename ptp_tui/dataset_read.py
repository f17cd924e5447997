"""A results folder read back: which trajectories it holds, what each was planned with, and its exact
trajectory from its segments rows (on the robot it records, for `ptp verify` and the exports).

The one reader of the TUI, `ptp verify` (recheck.py), `ptp export` and `ptp plot`; dataset.py says
which files to read. A batch folder is listed from its runs.parquet alone and each trajectory is read
when first asked for, so a folder of 10,000 inputs lists at once. Polars loads only when a file is read.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ptp_tui.dataset import DONE, PATTERN, RUNS, segment_files, source_paths
from ptp_tui.errors import PtpError

if TYPE_CHECKING:
    import polars as pl

    from ptp_tui.motion import Motion
    from ptp_tui.results import RunParameters
    from ptp_tui.robot import Robot


@dataclass(frozen=True)
class Written:
    """One (source, method) trajectory of a segments file, with what it was planned with; its trajectory is
    read from `file` by `load` unless it is already here."""

    source: str
    method: str
    run: RunParameters
    blend: str | None  # the continuous method's blend (runs.parquet gives it for every method of a batch)
    file: Path
    n_segments: int
    total_time: float
    trajectory: Motion | None = None

    def load(self) -> Motion:
        """The exact trajectory, read from its segments file (a PtpError names the file if it cannot be)."""
        if self.trajectory is not None:
            return self.trajectory
        import polars as pl

        for w in read_file(self.file, pl.col("source") == self.source, pl.col("method") == self.method):
            return w.trajectory
        raise PtpError(f"{self.file}: holds no segments of {self.source} {self.method} (runs.parquet lists them)")


def result_files(folder: Path) -> list[Path]:
    """The segments*.parquet files under `folder` (or `folder` itself if it is one), sorted."""
    folder = Path(folder)
    if folder.is_file():
        return [folder]
    if not folder.is_dir():
        raise PtpError(f"{folder}: no such results folder")
    files = segment_files(folder)
    if not files:
        raise PtpError(f"{folder}: no {PATTERN} under it; write results with `ptp plan ... --out {folder}`")
    return files


def read_results(folder: Path) -> tuple[list[Written], list[str]]:
    """Every trajectory under `folder` (batch parts listed from their runs.parquet, unread), and one problem
    line per file that could not be read."""
    written: list[Written] = []
    problems: list[str] = []
    files = result_files(folder)
    listed: set[Path] = set()
    for runs in sorted({f.parent / RUNS for f in files if (f.parent / RUNS).is_file()}):
        try:
            entries, missing = list_batch(runs, set(files))
        except PtpError as exc:
            problems.append(str(exc))
            continue
        if missing:
            problems.append(f"{runs}: lists {missing} run(s) whose segments part is missing; they are not shown")
        written.extend(entries)
        listed.update(w.file for w in entries)
    for file in files:
        if file not in listed:
            try:
                written.extend(read_file(file))
            except PtpError as exc:
                problems.append(str(exc))
    if not written:
        raise PtpError("; ".join(problems))
    return written, problems


def list_batch(runs: Path, files: set[Path]) -> tuple[list[Written], int]:
    """The successful runs a batch's runs.parquet lists whose segments part is there, unread, and how many
    others it lists whose part is missing; a run skipped as unchanged is a success of an earlier run."""
    import polars as pl

    from ptp_tui.results import FASTEST_RUN, RUN_COLUMNS, RunParameters

    try:
        frame = pl.read_parquet(runs)
    except Exception as exc:  # polars raises several types for unreadable files
        raise PtpError(f"{runs}: not a readable parquet file: {exc}") from None
    wanted = ("source", "method", "status", "n_segments", "total_time")
    if any(c not in frame.columns for c in wanted):
        raise PtpError(f"{runs}: not a runs table (needs columns {', '.join(wanted)})")
    out, missing = [], 0
    known: dict[tuple, RunParameters] = {}  # the runs of a job share their parameters: one object for them all
    for row in frame.filter(pl.col("status").is_in(DONE)).iter_rows(named=True):
        file = source_paths(runs.parent, row["source"])["segments"]
        if file not in files:
            missing += 1
            continue
        values = tuple(map(row.get, (*RUN_COLUMNS, *FASTEST_RUN)))
        run = known.get(values) or known.setdefault(values, RunParameters(*values))
        out.append(Written(row["source"], row["method"], run, row.get("blend"), file, row["n_segments"], row["total_time"]))
    return out, missing


def read_file(file: Path, *where: Any) -> list[Written]:
    """The trajectories of one segments file (the rows `where` selects), in the order they were written."""
    import polars as pl

    from ptp_tui.results import RUN_COLUMNS, SEGMENT_SCHEMA

    try:
        frame = pl.scan_parquet(file).filter(*where).collect() if where else pl.read_parquet(file)
    except Exception as exc:  # polars raises several types for unreadable files
        raise PtpError(f"{file}: not a readable parquet file: {exc}") from None
    missing = [c for c in SEGMENT_SCHEMA if c not in RUN_COLUMNS and c not in frame.columns]
    if missing:
        raise PtpError(f"{file}: not a segments table (missing columns {', '.join(missing[:4])})")
    if frame.is_empty():
        raise PtpError(f"{file}: holds no segments")
    return list(trajectories(file, frame))


def trajectories(file: Path, frame: pl.DataFrame) -> Iterator[Written]:
    """Each (source, method) of a segments file's `frame`, in the order written: its run's parameters (as its
    first row records them) and its trajectory, rebuilt exactly (one at a time: a caller may drop each)."""
    from ptp_tui.results import RunParameters, trajectory_from_segments

    for (source, method), group in frame.partition_by("source", "method", maintain_order=True, as_dict=True).items():
        first = group.row(0, named=True)
        traj = trajectory_from_segments(group)
        yield Written(str(source), str(method), RunParameters.from_row(first), first.get("blend"), file,
                      traj.n_segments, traj.total_time, traj)


def part_trajectories(
    out_dir: Path, path: Path, segments: pl.DataFrame, robot: str | None, robots: dict[tuple, Robot]
) -> Iterator[tuple[Written, Robot]]:
    """Each trajectory of the segments part at `path`, with the robot its run records (or `robot`; loaded once
    per distinct run in `robots`), whose joints must be the trajectory's."""
    for w in trajectories(path, segments):
        run = w.run
        key = (robot, run.robot_folder, run.robot, run.torque_margin, run.accel_time)
        if key not in robots:
            robots[key] = recorded_robot(out_dir, robot, w)
        bot = robots[key]
        if w.trajectory.joint_names != bot.joint_names:
            raise PtpError(f"{path}: {w.source} ({w.method}) has joints {', '.join(w.trajectory.joint_names)}; "
                           f"robot {bot.name} has {', '.join(bot.joint_names)}")
        yield w, bot


def recorded_robot(out_dir: Path, given: str | None, written: Written) -> Robot:
    """The robot a run was planned with: `given`, else its recorded folder or bundled name, with its recorded
    torque margin and time to reach constant acceleration (they set the limits)."""
    from ptp_tui.robot_folder import load_robot

    run = written.run
    name = given or (run.robot_folder if run.robot_folder and Path(run.robot_folder).is_dir() else run.robot)
    if name is None:
        raise PtpError(f"{out_dir / 'segments.parquet'}: no robot is recorded for {written.source}; pass --robot")
    bot = load_robot(name)
    changes = {} if given else {k: getattr(run, k) for k in ("torque_margin", "accel_time") if getattr(run, k) is not None}
    return replace(bot, **changes) if changes else bot
