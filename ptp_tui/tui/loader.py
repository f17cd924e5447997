"""Written results for the TUI: every segments*.parquet under a folder, read back as exact trajectories.

The files are found and named by dataset.py (`ptp plan --out` writes one segments.parquet;
a batch folder holds segments parts and a runs.parquet listing them). A batch is listed from its
runs.parquet alone and each trajectory is read when it is first shown: a folder of
10,000 inputs opens at once.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ptp_tui import dataset
from ptp_tui.dataset import DONE, PATTERN, RUNS, source_paths
from ptp_tui.errors import PtpError
from ptp_tui.continuous import ContinuousTrajectory
from ptp_tui.planner import Trajectory

EXTRA_COLUMNS = ("blend", "tolerance", "torque_safe")  # what runs.parquet adds to the segments' RUN_COLUMNS


@dataclass(frozen=True)
class Written:
    """One (source, method) trajectory of a segments file, with the parameters it was planned with; its
    trajectory is read from `file` by `load` unless it is already here."""

    source: str
    method: str
    run: dict[str, Any]  # results.RUN_COLUMNS and EXTRA_COLUMNS values, None where unknown
    file: Path
    n_segments: int
    total_time: float
    trajectory: Trajectory | ContinuousTrajectory | None = None

    def load(self) -> Trajectory | ContinuousTrajectory:
        """The exact trajectory, read from its segments file (a PtpError names the file if it cannot be)."""
        if self.trajectory is not None:
            return self.trajectory
        import polars as pl

        for w in read_file(self.file, pl.col("source") == self.source, pl.col("method") == self.method):
            return w.trajectory
        raise PtpError(f"{self.file}: holds no segments of {self.source} {self.method} (runs.parquet lists them)")


def segment_files(folder: Path) -> list[Path]:
    """The segments*.parquet files under `folder` (or `folder` itself if it is one), sorted."""
    folder = Path(folder)
    if folder.is_file():
        return [folder]
    if not folder.is_dir():
        raise PtpError(f"{folder}: no such results folder")
    files = dataset.segment_files(folder)
    if not files:
        raise PtpError(f"{folder}: no {PATTERN} under it; write results with `ptp plan ... --out {folder}`")
    return files


def read_results(folder: Path) -> tuple[list[Written], list[str]]:
    """Every trajectory under `folder` (batch parts listed from their runs.parquet, unread), and one problem
    line per file that could not be read."""
    written: list[Written] = []
    problems: list[str] = []
    files = segment_files(folder)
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

    from ptp_tui.results import RUN_COLUMNS

    try:
        frame = pl.read_parquet(runs)
    except Exception as exc:  # polars raises several types for unreadable files
        raise PtpError(f"{runs}: not a readable parquet file: {exc}") from None
    wanted = ("source", "method", "status", "n_segments", "total_time")
    if any(c not in frame.columns for c in wanted):
        raise PtpError(f"{runs}: not a runs table (needs columns {', '.join(wanted)})")
    keys = [c for c in (*RUN_COLUMNS, *EXTRA_COLUMNS) if c in frame.columns]
    out, missing = [], 0
    for row in frame.filter(pl.col("status").is_in(DONE)).iter_rows(named=True):
        file = source_paths(runs.parent, row["source"])["segments"]
        if file not in files:
            missing += 1
            continue
        run = {c: row.get(c) for c in keys}
        out.append(Written(row["source"], row["method"], run, file, row["n_segments"], row["total_time"]))
    return out, missing


def read_file(file: Path, *where: Any) -> list[Written]:
    """The trajectories of one segments file (the rows `where` selects), in the order they were written."""
    import polars as pl

    from ptp_tui.results import RUN_COLUMNS, SEGMENT_SCHEMA, trajectory_from_segments

    try:
        frame = pl.scan_parquet(file).filter(*where).collect() if where else pl.read_parquet(file)
    except Exception as exc:  # polars raises several types for unreadable files
        raise PtpError(f"{file}: not a readable parquet file: {exc}") from None
    missing = [c for c in SEGMENT_SCHEMA if c not in RUN_COLUMNS and c not in frame.columns]
    if missing:
        raise PtpError(f"{file}: not a segments table (missing columns {', '.join(missing[:4])})")
    if frame.is_empty():
        raise PtpError(f"{file}: holds no segments")
    out = []
    for (source, method), group in frame.partition_by("source", "method", maintain_order=True, as_dict=True).items():
        run = {c: (group[c][0] if c in group.columns else None) for c in RUN_COLUMNS}
        traj = trajectory_from_segments(group)
        out.append(Written(str(source), str(method), run, file, traj.n_segments, traj.total_time, traj))
    return out
