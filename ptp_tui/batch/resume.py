"""Resume: which inputs are done (every table they need holds them from the same content hash), and the
folder's bookkeeping around a run: runs.parquet, temporaries, and the rows of sources not in the job."""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

from ptp_tui.batch.job import Batch, Input
from ptp_tui.batch.outcome import Outcome, stamp
from ptp_tui.batch.parts import PartState, finished_rows, read_state, write_part
from ptp_tui.dataset import RUNS, batch_parts, held, part_name, part_of, table_paths, wanted_tables


def content_key(fingerprint: str, data: bytes) -> str:
    """The content hash of one input: its bytes plus the job's fingerprint."""
    return hashlib.sha256(fingerprint.encode() + hashlib.sha256(data).digest()).hexdigest()


def done_outcomes(batch: Batch, items: list[Input] | tuple[Input, ...]) -> dict[str, Outcome]:
    """The outcomes of the inputs whose rows are current (nothing to do), by source; each part's metadata is
    read once."""
    wanted = wanted_tables(batch.job.rate, batch.job.verify)
    states: dict[str, PartState] = {}
    done = {}
    for item in items:
        try:
            key = content_key(batch.fingerprint, item.path.read_bytes())
        except OSError:
            continue  # planning it records the error
        if item.part not in states:
            states[item.part] = read_state(batch.job.output, item.part)
        rows = finished_rows(states[item.part], item.source, key, wanted)
        if rows is not None:
            done[item.source] = Outcome(item.source, "skipped", tuple(replace(r, status="skipped") for r in rows))
    return done


def split_skipped(batch: Batch, force: bool, report: Callable) -> tuple[list[Input], list[Outcome]]:
    """The inputs to plan, and the outcomes (reported) of those unchanged since their last success."""
    todo, outcomes = [], []
    done = {} if force else done_outcomes(batch, batch.inputs)
    for item in batch.inputs:
        outcome = done.get(item.source)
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
    rows = runs_frame(
        [row for o in outcomes for row in o.rows], job=job.name, blend=job.blend, tolerance=job.tolerance,
        rate=job.rate, verify=job.verify, degrees=job.degrees, torque_safe=job.torque_safe,
    )
    earlier = earlier_runs(batch, rows.schema)  # a torque_fastest job's rows add that column (results.FASTEST_RUN)
    write_atomic(pl.concat([batch.run.fastest(rows), earlier], how="diagonal_relaxed"), job.output / RUNS)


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
    holding: dict[str, dict[str, str]] = {}
    kept = [s for s in old["source"].unique().to_list() if s not in mine and there(batch, s, holding)]
    return old.filter(pl.col("source").is_in(kept)).sort("source", maintain_order=True)


def there(batch: Batch, source: str | None, holding: dict[str, dict[str, str]]) -> bool:
    """Whether a source's segments part holds it (`holding` keeps each part's sources, read once)."""
    if source is None:
        return False
    part = part_name(source)
    if part not in holding:
        holding[part] = held(table_paths(batch.job.output, part)["segments"])
    return source in holding[part]


def remove_temporaries(output: Path) -> None:
    """Delete the temporary files a killed run left behind (never read: they are not *.parquet)."""
    for tmp in output.glob(".*.tmp"):
        tmp.unlink(missing_ok=True)


def stray_sources(batch: Batch) -> dict[str, list[str]]:
    """By part, the sources its files hold that are not among the job's inputs: another job's, or gone inputs'."""
    mine = {item.source for item in batch.inputs}
    strays = {}
    for part in sorted({part_of(path) for path in batch_parts(batch.job.output)}):
        state = read_state(batch.job.output, part)
        others = sorted({s for hashes in state.hashes.values() for s in hashes} - mine)
        if others:
            strays[part] = others
    return strays


def remove_sources(batch: Batch, strays: dict[str, list[str]], log: Callable[[str], None]) -> tuple[str, ...]:
    """Remove the rows of sources not in the job from their parts (--prune), logging each source before it goes."""
    output = batch.job.output
    for part, sources in strays.items():
        for source in sources:
            log(f"{stamp()} removing {source} from {output}/*-{part}.parquet")
        write_part(output, part, {}, set(sources))
    return tuple(s for sources in strays.values() for s in sources)
