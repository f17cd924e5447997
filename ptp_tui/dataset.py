"""The output folder's layout: which file holds which table, and the marks a batch part carries.

One place knows the file names, so `ptp plan --out`, `ptp batch`, `ptp verify`, the exports and
the TUI read and write the same folder the same way.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

# Per-input tables, in the order they are written: segments last, as the mark of a finished input.
TABLES = ("samples", "verify", "segments")
HASH_KEY = "ptp_content_hash"  # parquet metadata of a segments part: what it was planned from
RUNS_KEY = "ptp_runs"  # parquet metadata of a segments part: its runs rows, as JSON
SIZES_KEY = "ptp_part_sizes"  # parquet metadata of a segments part: the byte size of the input's other parts
LOCK = ".lock"


def part_name(source: str) -> str:
    """File name (no suffix) of a source's parts: readable stem plus a hash of the whole source."""
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(source).stem)[:40]
    return f"{stem}-{hashlib.sha256(source.encode()).hexdigest()[:12]}"


def table_paths(output: Path, part: str) -> dict[str, Path]:
    """Where an input's part of each table goes: `<table>-<part>.parquet` in the output folder."""
    return {table: output / f"{table}-{part}.parquet" for table in TABLES}
