"""The tables `ptp plan --out` writes are lz4-compressed parquet (results.PARQUET_OPTIONS) that polars and DuckDB
read alike, whatever wrote them before: a zstd table of an earlier version reads as the same rows."""

import duckdb
import numpy as np
import polars as pl
from typer.testing import CliRunner

from ptp_tui.cli import app
from ptp_tui.results import PARQUET_OPTIONS, trajectory_from_segments

ROWS = "J1,J2,J3,J4,J5,J6\n0,0,0,0,0,0\n1,-1,0.5,2,0,1\n-0.5,0.2,0.1,0,1,1\n"


def test_plan_tables_are_lz4_and_read_by_duckdb_as_by_polars(tmp_path) -> None:
    (tmp_path / "w.csv").write_text(ROWS)
    result = CliRunner().invoke(app, ["plan", str(tmp_path / "w.csv"), "-r", "paper6", "--rate", "50", "-o", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    for table in ("segments", "samples", "verify"):
        path = str(tmp_path / "out" / f"{table}.parquet")
        codecs = {row[0] for row in duckdb.sql(f"select distinct compression from parquet_metadata('{path}')").fetchall()}
        assert codecs <= {"LZ4_RAW", "UNCOMPRESSED"} and "LZ4_RAW" in codecs, (table, codecs)
        frame = pl.read_parquet(path)
        numbers = [c for c, t in frame.schema.items() if t == pl.Float64 and frame[c].null_count() == 0]
        quoted = ", ".join(f'"{c}"' for c in numbers)  # limit and time are SQL words
        seen = duckdb.sql(f"select {quoted} from '{path}'").fetchnumpy()
        assert all(np.array_equal(seen[c], frame[c].to_numpy()) for c in numbers), table
        assert duckdb.sql(f"select count(*) from '{path}'").fetchall() == [(frame.height,)]


def test_a_zstd_table_of_an_earlier_version_reads_the_same(tmp_path) -> None:
    (tmp_path / "w.csv").write_text(ROWS)
    CliRunner().invoke(app, ["plan", str(tmp_path / "w.csv"), "-r", "paper6", "--rate", "0", "-o", str(tmp_path / "out")])
    written = pl.read_parquet(tmp_path / "out" / "segments.parquet")
    written.write_parquet(tmp_path / "old.parquet", compression="zstd", compression_level=1)
    old = pl.read_parquet(tmp_path / "old.parquet")
    assert old.equals(written) and old.schema == written.schema
    assert trajectory_from_segments(old).total_time == trajectory_from_segments(written).total_time
    assert PARQUET_OPTIONS["compression"] == "lz4"

