"""The name columns of the samples, segments and verify tables are categorical (results.NAME): read back with
polars they give the same strings, tables of several files read as one, and tables written with String
columns (earlier versions) are still read, verified and opened."""

import json
import subprocess
import sys

import numpy as np
import polars as pl
import pytest
from typer.testing import CliRunner

from conftest import ROOT
from ptp_tui.cli import app as cli
from ptp_tui.errors import PtpError
from ptp_tui.results import NAME, SAMPLE_SCHEMA, SEGMENT_SCHEMA, VERIFY_SCHEMA, trajectory_from_segments

runner = CliRunner()
TABLE6 = ROOT / "jobs" / "table6.csv"
TABLES = {"segments": SEGMENT_SCHEMA, "samples": SAMPLE_SCHEMA, "verify": VERIFY_SCHEMA}
PAPER6 = ("J1", "J2", "J3", "J4", "J5", "J6")


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """Table 6 planned with both methods, samples at 50 Hz and verified, by the command as a real process."""
    out = tmp_path_factory.mktemp("out")
    args = ["plan", str(TABLE6), "-r", "paper6", "-m", "proposed", "-m", "reference", "--rate", "50", "--out", str(out)]
    done = subprocess.run([sys.executable, "-m", "ptp_tui", *args], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    return out


def as_strings(frame: pl.DataFrame) -> pl.DataFrame:
    """The frame as an earlier version wrote it: every name column String."""
    return frame.with_columns(pl.col(c).cast(pl.String) for c, t in frame.schema.items() if t == NAME)


@pytest.mark.parametrize("table", TABLES)
def test_every_name_column_is_categorical_and_reads_back_as_its_strings(written, table):
    frame = pl.read_parquet(written / f"{table}.parquet")
    assert dict(frame.schema) == TABLES[table]
    assert set(frame["source"].to_list()) == {str(TABLE6)}
    assert frame["method"].unique(maintain_order=True).to_list() == ["proposed", "reference"]
    assert frame.filter(pl.col("method") == "reference").height == frame["method"].to_list().count("reference") > 0
    assert set(frame["joint"].to_list()) == set(PAPER6)


def test_the_same_trajectory_reads_back_from_string_columns(written):
    frame = pl.read_parquet(written / "segments.parquet").filter(pl.col("method") == "reference")
    new, old = trajectory_from_segments(frame), trajectory_from_segments(as_strings(frame))
    assert old.joint_names == new.joint_names == PAPER6 and old.method == new.method == "reference"
    np.testing.assert_array_equal(old.max_joint, new.max_joint)
    np.testing.assert_array_equal(old.durations, new.durations)


def test_a_name_column_of_another_type_is_still_refused(written):
    frame = pl.read_parquet(written / "segments.parquet").with_columns(pl.col("joint").to_physical())
    with pytest.raises(PtpError, match="column.s. joint not of the segments schema's type"):
        trajectory_from_segments(frame)


def test_folders_written_with_string_columns_verify_and_open(written, tmp_path):
    for table in TABLES:
        as_strings(pl.read_parquet(written / f"{table}.parquet")).write_parquet(tmp_path / f"{table}.parquet")
    new = runner.invoke(cli, ["verify", str(written), "--json"])
    old = runner.invoke(cli, ["verify", str(tmp_path), "--json"])
    assert new.exit_code == old.exit_code == 0, old.output
    assert json.loads(old.output) == json.loads(new.output)
    from ptp_tui.tui.session import Session

    runs = Session().add_results(tmp_path)
    assert [(r.method, r.trajectory.total_time) for r in runs] == [
        (r.method, r.trajectory.total_time) for r in Session().add_results(written)
    ]


def test_tables_of_several_files_read_as_one(written, tmp_path):
    """Two inputs' segments (as a batch writes parts): one glob reads both, names kept apart."""
    other = tmp_path / "other.csv"
    other.write_text((ROOT / "jobs" / "table6.csv").read_text())
    result = runner.invoke(cli, ["plan", str(other), "-r", "paper6", "--rate", "0", "--out", str(tmp_path / "b")])
    assert result.exit_code == 0, result.output
    (tmp_path / "b" / "segments-a.parquet").hardlink_to(written / "segments.parquet")
    both = pl.scan_parquet(tmp_path / "b" / "segments*.parquet").collect()
    assert dict(both.group_by("source").len().rows()) == {str(TABLE6): 2 * 8 * 6, str(other): 8 * 6}
    assert both.filter(pl.col("source") == str(other))["method"].to_list() == ["proposed"] * 8 * 6
