"""Written results for the TUI: every segments*.parquet under a folder, read back as exact trajectories.

This is the one place that knows the output layout (`ptp plan --out` writes one
segments.parquet; a batch folder may hold many, in subfolders), so a layout change
is made here only.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ptp_tui.errors import PtpError
from ptp_tui.continuous import ContinuousTrajectory
from ptp_tui.planner import Trajectory

PATTERN = "segments*.parquet"


@dataclass(frozen=True)
class Written:
    """One (source, method) trajectory read from a segments file, with the parameters it was planned with."""

    source: str
    trajectory: Trajectory | ContinuousTrajectory
    run: dict[str, Any]  # results.RUN_COLUMNS values, None where the file lacks them
    file: Path


def segment_files(folder: Path) -> list[Path]:
    """The segments*.parquet files under `folder` (or `folder` itself if it is one), sorted."""
    folder = Path(folder)
    if folder.is_file():
        return [folder]
    if not folder.is_dir():
        raise PtpError(f"{folder}: no such results folder")
    files = sorted(p for p in folder.rglob(PATTERN) if p.is_file())
    if not files:
        raise PtpError(f"{folder}: no {PATTERN} under it; write results with `ptp plan ... --out {folder}`")
    return files


def read_results(folder: Path) -> tuple[list[Written], list[str]]:
    """Every trajectory under `folder`, and one problem line per file that could not be read."""
    written: list[Written] = []
    problems: list[str] = []
    for file in segment_files(folder):
        try:
            written.extend(read_file(file))
        except PtpError as exc:
            problems.append(str(exc))
    if not written:
        raise PtpError("; ".join(problems))
    return written, problems


def read_file(file: Path) -> list[Written]:
    """The trajectories of one segments file, in the order they were written."""
    import polars as pl

    from ptp_tui.results import RUN_COLUMNS, SEGMENT_SCHEMA, trajectory_from_segments

    try:
        frame = pl.read_parquet(file)
    except Exception as exc:  # polars raises several types for unreadable files
        raise PtpError(f"{file}: not a readable parquet file: {exc}") from None
    missing = [c for c in SEGMENT_SCHEMA if c not in RUN_COLUMNS and c not in frame.columns]
    if missing:
        raise PtpError(f"{file}: not a segments table (missing columns {', '.join(missing[:4])})")
    if frame.is_empty():
        raise PtpError(f"{file}: holds no segments")
    out = []
    for (source, _), group in frame.partition_by("source", "method", maintain_order=True, as_dict=True).items():
        run = {c: (group[c][0] if c in group.columns else None) for c in RUN_COLUMNS}
        out.append(Written(str(source), trajectory_from_segments(group), run, file))
    return out
