"""A batch part rewritten: the rows of the inputs it already holds kept, those of the inputs planned now put
in their place, every table of the part renamed into place together (atomic.replace_all).

A part holds every input whose source hashes to it (dataset.part_name). Only the task that owns a part
writes it during a run, so a rewrite never races another; the other inputs' rows are carried over as
they are, and a file that cannot be read carries over none of them (their jobs plan them again).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ptp_tui.dataset import HASH_KEY, RUNS_KEY, TABLES, held, read_json_key, table_paths

if TYPE_CHECKING:
    from ptp_tui.results import RunParameters, RunRow


@dataclass(frozen=True)
class Planned:
    """One input planned and ready to write: its content hash, its runs rows, its samples frame (None at rate 0),
    and its trajectories and verification reports, framed with its part's other inputs when the part is written."""

    key: str
    rows: tuple[RunRow, ...]
    samples: Any  # polars DataFrame or None
    motions: tuple[Any, ...]
    reports: tuple[Any, ...]  # empty without verification
    run: RunParameters

    def holds(self, table: str) -> bool:
        """Whether this input has rows in `table`."""
        return {"samples": self.samples is not None, "verify": bool(self.reports), "segments": True}[table]


@dataclass(frozen=True)
class PartState:
    """What a part's files say about their inputs: the content hash of each by table, and the runs rows."""

    hashes: dict[str, dict[str, str]]  # table -> source -> content hash
    runs: dict[str, list[dict[str, Any]]]  # source -> its runs rows (RunRow.flat(), as JSON), from the segments file


def read_state(output: Path, part: str) -> PartState:
    """A part's state from its files' metadata (footers only); a missing or unreadable file holds nothing."""
    paths = table_paths(output, part)
    runs = read_json_key(paths["segments"], RUNS_KEY) or {}
    return PartState({table: held(path) for table, path in paths.items()}, runs)


def finished_rows(state: PartState, source: str, key: str, wanted: set[str]) -> list[RunRow] | None:
    """The runs rows of `source` if every method succeeded from `key` and exactly the wanted tables hold it,
    each planned from `key`; None if the input must be planned again."""
    for table in TABLES:
        stored = state.hashes[table].get(source)
        if (stored is not None) != (table in wanted) or stored not in (None, key):
            return None
    rows = state.runs.get(source)
    if not isinstance(rows, list) or not rows or any(r.get("status") != "ok" for r in rows):
        return None
    from ptp_tui.results import RunRow

    return [RunRow.from_flat(r) for r in rows]


def write_part(
    output: Path, part: str, planned: dict[str, Planned], drop: set[str] = frozenset(),
    before_rename: Callable[[], None] = lambda: None,
) -> None:
    """Rewrite a part with the `planned` inputs in it and the `drop` sources out of it, keeping every other
    input it holds; rows sorted by source, so the files do not depend on which run planned what. A table
    left without rows loses its file."""
    import polars as pl

    from ptp_tui.results import write_all_atomic

    paths = table_paths(output, part)
    state = read_state(output, part)
    kept = set(state.hashes["segments"]) - set(planned) - set(drop)
    old = {table: old_rows(paths[table], kept & set(state.hashes[table])) for table in TABLES}
    if old["segments"] is None:
        kept = set()  # their segments are lost: none of their rows is kept
    frames, own, fresh = {}, {}, fresh_frames(planned)
    for table in TABLES:
        keep = {s: k for s, k in state.hashes[table].items() if s in kept and old[table] is not None}
        rows = old[table] if keep else []
        hashes = {**keep, **{s: p.key for s, p in planned.items() if p.holds(table)}}
        if hashes:
            # diagonal: a torque_fastest job's rows carry more columns (results.FASTEST_COLUMNS) than others'
            frames[paths[table]] = pl.concat([*rows, *fresh[table]], how="diagonal_relaxed").sort("source", maintain_order=True)
            own[paths[table]] = {HASH_KEY: json.dumps(dict(sorted(hashes.items())))}
    if paths["segments"] in frames:
        runs = {s: state.runs[s] for s in kept if s in state.runs}
        runs.update({s: [r.flat() for r in p.rows] for s, p in planned.items()})
        stored = json.dumps(dict(sorted(runs.items())), default=datetime.isoformat)
        own[paths["segments"]][RUNS_KEY] = stored
    write_all_atomic(frames, None, before_rename, own)
    for path in paths.values():
        if path not in frames:
            path.unlink(missing_ok=True)  # no input needs it any more


def fresh_frames(planned: dict[str, Planned]) -> dict[str, list[Any]]:
    """The planned inputs' rows by table: each one's samples, and the segments and the verify rows of all of them
    in one frame each (a frame an input cost more than its rows)."""
    from ptp_tui.results import segments_frames, verify_frames

    run = next(iter(planned.values())).run if planned else None  # unused without planned inputs
    motions = [(source, m) for source, p in planned.items() for m in p.motions]
    reports = [(source, r) for source, p in planned.items() for r in p.reports]
    return {
        "samples": [p.samples for p in planned.values() if p.samples is not None],
        "verify": [verify_frames(reports, run)] if reports else [],
        "segments": [segments_frames(motions, run)] if motions else [],
    }


def old_rows(path: Path, sources: set[str]) -> list[Any] | None:
    """The rows of `sources` in a part's file ([] if none is asked for), None if it cannot be read."""
    import polars as pl

    if not sources:
        return []
    try:
        return [pl.read_parquet(path).filter(pl.col("source").is_in(sorted(sources)))]
    except (OSError, pl.exceptions.PolarsError):
        return None
