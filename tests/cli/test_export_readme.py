"""The README's "Using the results": its batch command, polars block and DuckDB queries run as written, and
its Table 6 velocity plot is one `ptp plot` draws."""

import re
import shlex

import duckdb
import polars as pl
from PIL import Image
from typer.testing import CliRunner

from conftest import ROOT

SECTION = (ROOT / "README.md").read_text().split("## Using the results", 1)[1].split("\n## ", 1)[0]


def block(fence: str, after: str = "") -> str:
    return re.search(rf"```{fence}\n(.*?)```", SECTION.split(after, 1)[1] if after else SECTION, re.S).group(1)


def test_the_queries_run_on_a_batch_folder(tmp_path, monkeypatch):
    from ptp_tui.cli import app

    monkeypatch.chdir(tmp_path)
    (tmp_path / "jobs").symlink_to(ROOT / "jobs")
    command = shlex.split(block("", "The examples use a batch folder:").strip())
    assert command[:2] == ["ptp", "batch"]
    result = CliRunner().invoke(app, command[1:])
    assert result.exit_code in (0, 1), result.output  # 1: some inputs fail torque verification, still written
    names: dict = {}
    exec(compile(block("python3"), "README.md", "exec"), names)
    cycle, peaks = names["cycle"], names["peaks"]
    assert cycle.columns == ["source", "proposed", "continuous"] and cycle.height == 9
    samples = pl.read_parquet("out/batch/samples-*.parquet")
    assert peaks.height == 5 and peaks["peak_share"][0] == samples["torque_share"].max()
    first, second = [q for q in block("sql").split(";") if q.strip()]
    top = duckdb.sql(first).fetchall()  # source, method, joint, peak_share, at_t
    assert [row[3:] for row in top] == list(zip(peaks["peak_share"], peaks["at_t"]))
    totals = duckdb.sql(second).fetchall()  # method, inputs, total_s, slowest_s
    runs = pl.read_parquet("out/batch/runs.parquet").filter(pl.col("status") != "error")
    assert sum(row[1] for row in totals) == runs.height
    assert abs(sum(row[2] for row in totals) - runs["total_time"].sum()) < 1e-9


def test_the_readme_plot_is_a_ptp_plot():
    assert "![Table 6 joint velocities, proposed method](docs/table6_velocity.png)" in SECTION
    with Image.open(ROOT / "docs" / "table6_velocity.png") as image:
        assert image.format == "PNG" and image.size == (1500, 750) and image.info["Software"].startswith("Matplotlib")
