"""The output folder's layout is dataset.py's alone: `ptp verify`, the exports and the TUI find the same
files by the same rule (every segments*.parquet under a folder, subfolders included)."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from conftest import TABLE6
from cron import cron
from ptp_tui.cli import app
from ptp_tui.dataset import companion, plan_paths, segment_files
from ptp_tui.tui.loader import read_results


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
