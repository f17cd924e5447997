"""Written tables checked against each other (`ptp verify OUT_DIR`): each samples, verify and runs table
complete and of the trajectories its segments part holds, so a cut, mixed or stale dataset is named.

Every check raises a PtpError naming the table and the input; none re-plans anything.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import polars as pl

from ptp_tui.dataset import DONE, HASH_KEY, RUNS, batch_parts, companion, read_json_key, source_paths, wanted_tables
from ptp_tui.errors import PtpError
from ptp_tui.results import SAMPLE_SCHEMA, VERIFY_SCHEMA, same_type

TIME_SNAP = 1e-9  # s per s of motion: a written time this close to a phase boundary is that boundary


def check_columns(frame: pl.DataFrame, schema: dict[str, Any], path: Path) -> None:
    """Every column of `schema` present and of its type."""
    missing = [c for c in schema if c not in frame.columns]
    if missing:
        raise PtpError(f"{path}: missing column(s) {', '.join(missing)}; plan it again")
    wrong = [c for c in schema if not same_type(frame.schema[c], schema[c])]
    if wrong:
        raise PtpError(f"{path}: column(s) {', '.join(wrong)} not of the {path.stem.split('-')[0]} schema's type; plan it again")


def check_unique(frame: pl.DataFrame, keys: list[str], path: Path) -> None:
    """No two rows with the same `keys` (a duplicated row would count twice and break every pivot)."""
    doubled = frame.filter(frame.select(keys).is_duplicated())
    if doubled.height:
        row = doubled.row(0, named=True)
        where = ", ".join(f"{k} = {row[k]}" for k in keys[2:])
        raise PtpError(
            f"{path}: {doubled.height} duplicated rows, first of {row['source']} ({row['method']}) at {where}; plan it again"
        )


def check_owned(frame: pl.DataFrame, trajectories: set[tuple[str, str]], path: Path, segments: Path) -> None:
    """Every (source, method) of a table is one its segments part holds (not rows of another input)."""
    pairs = frame.select("source", "method").unique(maintain_order=True).iter_rows()
    for source, method in pairs:
        if (source, method) not in trajectories:
            raise PtpError(f"{path}: rows of {source} ({method}), which {segments.name} does not hold; plan it again")


def check_samples(written: pl.DataFrame, traj: Any, source: str, method: str, path: Path) -> None:
    """The samples of one trajectory: every joint at every time, from 0 to the end, every phase boundary there."""
    label = f"{path}: samples of {source} ({method})"
    if written.is_empty():
        raise PtpError(f"{label}: none, though its segments are written; plan it again")
    times = np.unique(written["t"].to_numpy())
    n_j = len(traj.joint_names)
    if written.height != times.size * n_j or set(written["joint"].unique()) != set(traj.joint_names):
        raise PtpError(f"{label}: {written.height} rows, not one per time and joint ({times.size} x {n_j}); plan it again")
    expected = np.asarray(traj.phase_times(), float)
    snap = TIME_SNAP * (1.0 + traj.total_time)
    nearest = np.clip(np.searchsorted(times, expected), 1, max(times.size - 1, 1))
    gap = np.minimum(np.abs(times[nearest] - expected), np.abs(times[nearest - 1] - expected))
    outside = (times < -snap) | (times > traj.total_time + snap)
    if (gap > snap).any() or outside.any():
        lost = expected[gap > snap]
        what = f"no sample at t = {lost[0]:.6g} s" if lost.size else f"a sample at t = {times[outside][0]:.6g} s"
        raise PtpError(
            f"{label}: {what} (they run {times[0]:.6g} .. {times[-1]:.6g} s, the motion 0 .. {traj.total_time:.6g} s); "
            "rows are missing or of another motion; plan it again"
        )


def check_verify(frame: pl.DataFrame, traj: Any, source: str, method: str, path: Path) -> None:
    """The verification rows of one trajectory: one per segment, joint and quantity checked."""
    label = f"{path}: verification of {source} ({method})"
    if frame.is_empty():
        raise PtpError(f"{label}: none, though its segments are written; plan it again")
    n_q = frame["quantity"].n_unique()
    expected = n_q * traj.n_segments * len(traj.joint_names)
    if frame.height != expected or frame["segment"].max() != traj.n_segments:  # counted from 1
        raise PtpError(
            f"{label}: {frame.height} rows, not one per segment, joint and quantity "
            f"({traj.n_segments} x {len(traj.joint_names)} x {n_q}); plan it again"
        )


def read_parquet(path: Path) -> pl.DataFrame:
    """A table of a results folder; a file that is not parquet is a user error naming it."""
    try:
        return pl.read_parquet(path)
    except (OSError, pl.exceptions.PolarsError) as exc:
        raise PtpError(f"{path}: cannot read as parquet: {exc}") from None


def read_table(path: Path, schema: dict[str, Any], keys: list[str]) -> pl.DataFrame:
    """A samples or verify part read, typed and free of duplicated rows."""
    frame = read_parquet(path)
    check_columns(frame, schema, path)
    check_unique(frame, keys, path)
    return frame


def read_samples(path: Path) -> pl.DataFrame:
    return read_table(path, SAMPLE_SCHEMA, ["source", "method", "t", "joint"])


def read_verify(path: Path) -> pl.DataFrame:
    return read_table(path, VERIFY_SCHEMA, ["source", "method", "segment", "joint", "quantity"])


def check_runs(out_dir: Path) -> None:
    """runs.parquet (a batch folder) against the parts: every input it lists as done is held by each part it
    needs, planned from the content hash it records; and no samples or verify part lacks its segments part."""
    for orphan in [p for p in batch_parts(out_dir) if not p.name.startswith("segments-")]:
        segments = companion(orphan, "segments")
        if not segments.is_file():
            raise PtpError(f"{orphan}: no {segments.name} beside it (its input's segments are gone); plan it again")
    path = out_dir / RUNS
    if not path.is_file():
        return
    try:
        runs = pl.read_parquet(path)
    except (OSError, pl.exceptions.PolarsError) as exc:
        raise PtpError(f"{path}: cannot read as parquet: {exc}") from None
    check_columns(runs, {c: runs.schema.get(c) for c in ("source", "method", "status", "content_hash")}, path)
    done = runs.filter(pl.col("status").is_in(DONE))
    holding: dict[Path, dict[str, str] | None] = {}
    for row in done.iter_rows(named=True):
        paths = source_paths(out_dir, row["source"])
        wanted = wanted_tables(row.get("rate"), row.get("verify"))
        for table in [t for t in ("segments", "samples", "verify") if t in wanted]:
            if paths[table] not in holding:
                holding[paths[table]] = read_json_key(paths[table], HASH_KEY) if paths[table].is_file() else None
            hashes = holding[paths[table]]
            if hashes is None or row["source"] not in hashes:
                what = "is missing" if not paths[table].is_file() else "does not hold it" if hashes else "cannot be read"
                raise PtpError(
                    f"{path}: lists {row['source']} ({row['method']}) as {row['status']}, but its {table} part "
                    f"{paths[table].name} {what}; plan it again"
                )
            if hashes[row["source"]] != row["content_hash"]:
                raise PtpError(
                    f"{path}: lists {row['source']} ({row['method']}) as planned from {str(row['content_hash'])[:12]}, "
                    f"but {paths[table].name} holds it from {str(hashes[row['source']])[:12]}; plan it again"
                )
