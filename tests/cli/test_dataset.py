"""The output folder's layout is dataset.py's alone: `ptp verify`, the exports and the TUI find the same
files by the same rule (every segments*.parquet under a folder, subfolders included); a batch part holds
several inputs, each planned again, kept or skipped on its own."""

from __future__ import annotations

import json
from pathlib import Path

import polars as pl
from typer.testing import CliRunner

from conftest import TABLE6
from helpers import cron, write_inputs
from ptp_tui.cli import app
from ptp_tui.dataset import HASH_KEY, companion, part_name, plan_paths, segment_files, source_paths
from ptp_tui.dataset_read import read_results


def test_companion_names_the_same_part_of_another_table():
    assert companion(Path("o/samples-a-1f.parquet"), "segments") == Path("o/segments-a-1f.parquet")
    assert companion(Path("o/segments.parquet"), "verify") == plan_paths(Path("o"))["verify"]


def test_verify_and_the_tui_read_the_same_nested_results(tmp_path):
    """Two `ptp plan --out` folders inside one: `ptp verify` (in-process and as a subprocess) checks both, as the
    TUI lists both."""
    for name in ("a", "b"):
        plan = CliRunner().invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-c", "C", "-o", str(tmp_path / "all" / name)])
        assert plan.exit_code == 0, plan.output
    files = segment_files(tmp_path / "all")
    assert [f.parent.name for f in files] == ["a", "b"]
    written, problems = read_results(tmp_path / "all")
    assert not problems and sorted({w.file for w in written}) == files
    checked = CliRunner().invoke(app, ["verify", str(tmp_path / "all"), "--json"])
    assert checked.exit_code == 0, checked.output
    assert len(json.loads(checked.output)) == len(written) == 2
    proc = cron("verify", tmp_path / "all", "--brief", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == "" and "2 trajectories: 2 passed" in proc.stdout


BATCH = ("-r", "paper6", "-c", "C", "--rate", "20", "--out", "out")
SHARING = ["w003.csv", "w011.csv"]  # two sources of one part (part_name "ac")


def rows_of(out: Path, table: str, source: str) -> pl.DataFrame:
    return pl.read_parquet(out / f"{table}-*.parquet").filter(pl.col("source") == source)


def test_two_sources_of_one_part_are_planned_and_kept_apart(tmp_path):
    """A changed input is planned again in the part it shares, and its neighbour's rows stay as they were;
    a damaged input of the part is planned again and the other skipped; one glob reads each input once."""
    assert part_name(SHARING[0]) == part_name(SHARING[1])
    write_inputs(tmp_path, [*SHARING, "w028.csv"])
    assert cron("batch", "w*.csv", *BATCH, cwd=tmp_path).returncode == 0
    out = tmp_path / "out"
    before = {t: rows_of(out, t, SHARING[1]) for t in ("segments", "samples", "verify")}
    write_inputs(tmp_path, [SHARING[0]], seed=3)  # another motion for the first
    proc = cron("batch", "w*.csv", *BATCH, "--json", cwd=tmp_path)
    assert [r["status"] for r in json.loads(proc.stdout)["results"]] == ["ok", "skipped", "skipped"]
    for table, frame in before.items():
        assert rows_of(out, table, SHARING[1]).equals(frame), table
    meta = pl.read_parquet_metadata(source_paths(out, SHARING[0])["samples"])
    assert sorted(json.loads(meta[HASH_KEY])) == SHARING
    verify = source_paths(out, SHARING[1])["verify"]
    frame = pl.read_parquet(verify)
    frame.filter(pl.col("source") != SHARING[1]).write_parquet(verify)  # whole, but without the part's metadata
    proc = cron("batch", "w*.csv", *BATCH, "--json", cwd=tmp_path)
    assert [r["status"] for r in json.loads(proc.stdout)["results"]] == ["ok", "ok", "skipped"]
    segments = pl.scan_parquet(out / "segments*.parquet").collect()
    assert segments.select("source", "method", "segment", "joint").is_duplicated().sum() == 0
    assert set(segments["source"]) == {*SHARING, "w028.csv"}
    assert cron("verify", "out", "--brief", cwd=tmp_path).returncode == 0


def test_an_unreadable_part_loses_only_its_own_inputs(tmp_path):
    """A part file cut short: its inputs are planned again on the next run, the other parts' are skipped."""
    write_inputs(tmp_path, [*SHARING, "w028.csv"])
    assert cron("batch", "w*.csv", *BATCH, cwd=tmp_path).returncode == 0
    samples = source_paths(tmp_path / "out", SHARING[0])["samples"]
    samples.write_bytes(samples.read_bytes()[:-100])
    proc = cron("batch", "w*.csv", *BATCH, "--json", cwd=tmp_path)
    assert [r["status"] for r in json.loads(proc.stdout)["results"]] == ["ok", "ok", "skipped"]
    pl.scan_parquet(tmp_path / "out" / "samples*.parquet").collect()
