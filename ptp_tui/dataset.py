"""The output folder's layout: which file holds which table, how a batch groups its inputs into part
files, what a part's metadata records, and how a reader finds them.

One place knows the file names, so `ptp plan --out`, `ptp batch`, `ptp verify`, the exports, the
consistency checks and the TUI write and find the same files the same way:

    segments<part>.parquet   the segments (results.SEGMENT_SCHEMA); the part is empty for `ptp plan --out`
    samples<part>.parquet    beside it, at a positive rate (results.SAMPLE_SCHEMA)
    verify<part>.parquet     beside it, when verified (results.VERIFY_SCHEMA)
    runs.parquet             a batch folder's runs (results.RUNS_SCHEMA)
    .lock                    held by a running batch

A batch puts each input in one of PARTS parts by a hash of its source (`segments-3f.parquet`), so a
folder of 10,000 inputs is a few hundred files that one glob scans, and an input stays in its part
from run to run. Each part file records in its metadata the content hash of every input it holds
(HASH_KEY), and a segments part the runs rows of each (RUNS_KEY): an input is done when every table
it needs holds it from the same content hash. A reader takes every segments*.parquet under a
folder, in subfolders too, with its companions beside it.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

# Per-input tables, in the order they are written: segments last, as the mark of a finished input.
TABLES = ("samples", "verify", "segments")
PATTERN = "segments*.parquet"
RUNS = "runs.parquet"
DONE = ("ok", "skipped")  # runs.parquet statuses whose results the parts hold (skipped: unchanged)
LOCK = ".lock"
HASH_KEY = "ptp_content_hashes"  # parquet metadata of a batch part: {source: content hash it was planned from}
RUNS_KEY = "ptp_runs"  # parquet metadata of a segments part: {source: its runs rows}, as JSON
PART_DIGITS = 2  # hex digits of a source's hash that name its part: 256 parts, about 40 inputs each at 10,000


def plan_paths(out: Path) -> dict[str, Path]:
    """The files `ptp plan --out` (and the TUI's write) puts in `out`, by table."""
    return {table: Path(out) / f"{table}.parquet" for table in TABLES}


def part_name(source: str) -> str:
    """The part (file name without table and suffix) that holds a source: the first hex digits of its hash."""
    return hashlib.sha256(source.encode()).hexdigest()[:PART_DIGITS]


def input_name(source: str) -> str:
    """A name of one input for files made from it (exports): readable stem plus a hash of the whole source."""
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(source).stem)[:40]
    return f"{stem}-{hashlib.sha256(source.encode()).hexdigest()[:12]}"


def table_paths(output: Path, part: str) -> dict[str, Path]:
    """A part's file of each table: `<table>-<part>.parquet` in the output folder."""
    return {table: output / f"{table}-{part}.parquet" for table in TABLES}


def source_paths(output: Path, source: str) -> dict[str, Path]:
    """The part files of a batch folder that hold `source`'s rows, by table."""
    return table_paths(output, part_name(source))


def wanted_tables(rate: float | None, verify: bool | None) -> set[str]:
    """The tables a batch writes for every input: segments, samples at a positive rate, verify if on."""
    return {"segments"} | ({"samples"} if (rate or 0) > 0 else set()) | ({"verify"} if verify else set())


def companion(path: Path, table: str) -> Path:
    """The file of another table beside a table's file, of the same part (samples-a.parquet -> segments-a.parquet)."""
    own = next(t for t in TABLES if path.name.startswith(t))
    return path.with_name(table + path.name.removeprefix(own))


def segment_files(folder: Path) -> list[Path]:
    """Every segments*.parquet under `folder`, subfolders included, sorted (the one rule every reader uses)."""
    return sorted(p for p in Path(folder).rglob(PATTERN) if p.is_file())


def batch_parts(output: Path) -> list[Path]:
    """Every part file of a batch folder, table by table in TABLES order."""
    return [path for table in TABLES for path in sorted(output.glob(f"{table}-*.parquet"))]


def part_of(path: Path) -> str:
    """The part of a batch part file's name: `segments-<part>.parquet` -> `<part>`."""
    return path.name.split("-", 1)[1].removesuffix(".parquet")


def read_json_key(path: Path, key: str) -> dict | None:
    """A JSON object of a parquet file's metadata; None if the file is missing, unreadable or lacks it."""
    import polars as pl

    try:
        value = json.loads(pl.read_parquet_metadata(path)[key])
    except (OSError, KeyError, ValueError, pl.exceptions.PolarsError):
        return None
    return value if isinstance(value, dict) else None


def held(path: Path) -> dict[str, str]:
    """The sources a batch part file holds, each with the content hash it was planned from ({} if none can be read)."""
    return read_json_key(path, HASH_KEY) or {}
