"""`ptp verify` checks every written table is complete and consistent with the others (issue 13): samples cut
short, of another source, with a duplicated row or a column missing; verify rows missing; a batch folder whose
runs.parquet lists an input ok whose parts are gone or stale. Each is one line naming the table and the input,
exit 2, under cron's environment; the untouched results pass."""

import json
import shutil
from pathlib import Path

import polars as pl
import pytest

from helpers import cron, one_error_line, write_inputs
from ptp_tui.dataset import HASH_KEY, source_paths

ROOT = Path(__file__).resolve().parents[2]
TABLE6 = ROOT / "jobs" / "table6.csv"


@pytest.fixture(scope="module")
def planned(tmp_path_factory) -> Path:
    """`ptp plan --out` results of Table 6 with two methods and samples."""
    folder = tmp_path_factory.mktemp("plan")
    proc = cron("plan", TABLE6, "-r", "paper6", "-c", "C", "-m", "proposed", "-m", "continuous", "--rate", "50",
                "-o", "out", cwd=folder)
    assert proc.returncode == 0, proc.stderr
    return folder / "out"


@pytest.fixture(scope="module")
def batch(tmp_path_factory) -> Path:
    """A batch folder of three inputs, with samples and verification."""
    folder = tmp_path_factory.mktemp("batch")
    write_inputs(folder / "in", ["a.csv", "b.csv", "c.csv"])
    proc = cron("batch", "in/*.csv", "-r", "paper6", "-c", "C", "--rate", "20", "--out", "out", cwd=folder)
    assert proc.returncode == 0, proc.stderr
    return folder / "out"


def damaged(results: Path, tmp_path: Path, table: str, change) -> Path:
    """A copy of `results` whose first `table` part is rewritten by `change` (a frame to a frame)."""
    copy = tmp_path / "copy"
    shutil.copytree(results, copy)
    path = sorted(copy.glob(f"{table}*.parquet"))[0]
    change(pl.read_parquet(path)).write_parquet(path)
    return copy


def test_untouched_results_pass(planned, batch, tmp_path):
    for folder in (planned, batch):
        proc = cron("verify", folder, "--brief", cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr


@pytest.mark.parametrize(("change", "message"), [
    (lambda f: f.filter(pl.col("t") < 2.0), "(proposed): no sample at t = "),  # the second half lost
    (lambda f: f.filter(pl.col("joint") != "J3"), "samples.parquet: samples of {src} ("),
    (lambda f: f.with_columns(pl.lit("other.csv").alias("source")), "samples.parquet: rows of other.csv (proposed), "
                                                                     "which segments.parquet does not hold"),
    (lambda f: pl.concat([f, f.slice(7, 1)]), "samples.parquet: 2 duplicated rows, first of {src} (proposed)"),
    (lambda f: f.drop("qddd"), "samples.parquet: missing column(s) qddd"),
    (lambda f: f.with_columns(pl.col("q").cast(pl.Float32)), "samples.parquet: column(s) q not of the samples schema's type"),
])
def test_damaged_samples_are_named(planned, tmp_path, change, message):
    folder = damaged(planned, tmp_path, "samples", change)
    one_error_line(cron("verify", folder, cwd=tmp_path), 2, message.format(src=TABLE6))


def test_samples_of_one_method_missing_are_named(planned, tmp_path):
    folder = damaged(planned, tmp_path, "samples", lambda f: f.filter(pl.col("method") == "proposed"))
    one_error_line(cron("verify", folder, cwd=tmp_path), 2, f"samples of {TABLE6} (continuous): none")


@pytest.mark.parametrize(("change", "message"), [
    (lambda f: f.filter(pl.col("segment") != 2), "verify.parquet: verification of {src} (proposed): "),
    (lambda f: pl.concat([f, f.head(1)]), "verify.parquet: 2 duplicated rows"),
    (lambda f: f.drop("passed"), "verify.parquet: missing column(s) passed"),
])
def test_damaged_verification_is_named(planned, tmp_path, change, message):
    folder = damaged(planned, tmp_path, "verify", change)
    one_error_line(cron("verify", folder, cwd=tmp_path), 2, message.format(src=TABLE6))


def test_a_batch_input_whose_segments_part_is_gone_is_named(batch, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(batch, copy)
    part = source_paths(copy, "in/b.csv")["segments"]  # b's part holds b alone
    part.unlink()
    one_error_line(cron("verify", copy, cwd=tmp_path), 2, f"samples-{part.name[9:]}: no {part.name} beside it")
    for other in copy.glob(f"*-{part.name[9:]}"):
        other.unlink()
    one_error_line(cron("verify", copy, cwd=tmp_path), 2,
                   f"runs.parquet: lists in/b.csv (proposed) as ok, but its segments part {part.name} is missing")


def test_a_batch_part_from_another_run_is_named(batch, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(batch, copy)
    a, c = (source_paths(copy, f"in/{name}.csv")["segments"] for name in "ac")
    shutil.copy(c, a)  # c's segments under a's name
    one_error_line(cron("verify", copy, cwd=tmp_path), 2,
                   f"runs.parquet: lists in/a.csv (proposed) as ok, but its segments part {a.name} does not hold it")
    frame, meta = pl.read_parquet(a), pl.read_parquet_metadata(a)
    frame.write_parquet(a, metadata={**meta, HASH_KEY: json.dumps({"in/a.csv": "0" * 64})})  # a planned from other content
    one_error_line(cron("verify", copy, cwd=tmp_path), 2, "runs.parquet: lists in/a.csv (proposed) as planned from ")
