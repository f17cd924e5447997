"""Resume: which inputs are done (their parts whole and planned from the same content hash), and the
folder's bookkeeping around a run: runs.parquet, temporaries, and parts of sources not in the job."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import Any

from ptp_tui.batch.job import Batch, Input
from ptp_tui.batch.outcome import Outcome, stamp
from ptp_tui.dataset import HASH_KEY, RUNS, RUNS_KEY, SIZES_KEY, batch_parts, part_of, source_paths, table_paths, wanted_tables

def content_key(fingerprint: str, data: bytes) -> str:
    """The content hash of one input: its bytes plus the job's fingerprint."""
    return hashlib.sha256(fingerprint.encode() + hashlib.sha256(data).digest()).hexdigest()


def skipped(batch: Batch, item: Input) -> Outcome | None:
    """The outcome of an input whose parts are current (nothing to do), else None."""
    try:
        key = content_key(batch.fingerprint, item.path.read_bytes())
    except OSError:
        return None  # planning it records the error
    done = finished_rows(table_paths(batch.job.output, item.part), key, wanted_tables(batch.job.rate, batch.job.verify))
    return None if done is None else Outcome(item.source, "skipped", tuple({**r, "status": "skipped"} for r in done))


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
    write_atomic(pl.concat([rows, earlier_runs(batch, rows.schema)]), job.output / RUNS)


def earlier_runs(batch: Batch, schema: Any) -> Any:
    """The previous runs.parquet's rows of sources not among this job's inputs whose segments part is still
    there (empty if there is none, or it is not a runs table)."""
    import polars as pl

    path = batch.job.output / RUNS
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
    return source is not None and source_paths(batch.job.output, source)["segments"].is_file()


def remove_temporaries(output: Path) -> None:
    """Delete the temporary files a killed run left behind (never read: they are not *.parquet)."""
    for tmp in output.glob(".*.tmp"):
        tmp.unlink(missing_ok=True)


def stray_parts(batch: Batch) -> list[Path]:
    """The part files of sources not among the job's inputs: another job's, or of inputs that are gone."""
    keep = {item.part for item in batch.inputs}
    return [path for path in batch_parts(batch.job.output) if part_of(path) not in keep]


def remove_parts(paths: list[Path], log: Callable[[str], None]) -> tuple[str, ...]:
    """Remove part files (--prune), logging each before it goes."""
    for path in paths:
        log(f"{stamp()} removing {path}")
        path.unlink(missing_ok=True)
    return tuple(str(path) for path in paths)
