"""tests/same_outputs.py, the comparison of main's outputs with a branch's: equal rows compare equal whatever
folder wrote them (its paths read as <root>) and however the rows are split into part files; a changed value,
a missing table or other runs rows in a part's metadata is named."""

import json

import polars as pl

from ptp_tui.dataset import RUNS_KEY
from same_outputs import ROOT_FILE, compare


def written(out, root, total_time=4.0, parts=("segments-0a.parquet",), runs="ok"):
    """A folder as `same_outputs.py write` leaves it, written from the tree `root`: a batch's segments and runs."""
    batch = out / "out" / "job"
    batch.mkdir(parents=True)
    (out / ROOT_FILE).write_text(root)
    rows = pl.DataFrame({"source": ["a.csv", "b.csv"], "robot_folder": [f"{root}/robots/paper6"] * 2,
                         "total_time": [total_time, 5.0], "plan_seconds": [0.1, 0.2]})
    for i, name in enumerate(parts):
        meta = {RUNS_KEY: json.dumps({"a.csv": [{"status": runs, "robot_folder": f"{root}/robots/paper6"}]})}
        rows[i:: len(parts)].write_parquet(batch / name, metadata=meta if i == 0 else None)
    rows.select("source", "total_time").write_parquet(batch / "runs.parquet")


def test_the_same_rows_written_elsewhere_in_other_parts_compare_equal(tmp_path):
    written(tmp_path / "ref", "/main")
    written(tmp_path / "new", "/branch", parts=("segments-0a.parquet", "segments-0b.parquet"))
    assert compare(tmp_path / "ref", tmp_path / "new") == 0


def test_a_changed_value_a_missing_table_and_other_runs_metadata_are_named(tmp_path, capsys):
    written(tmp_path / "ref", "/main")
    written(tmp_path / "value", "/main", total_time=4.5)
    written(tmp_path / "runs", "/main", runs="error")
    assert compare(tmp_path / "ref", tmp_path / "value") == 2  # segments and runs
    assert compare(tmp_path / "ref", tmp_path / "runs") == 1
    (tmp_path / "runs" / "out" / "job" / "runs.parquet").unlink()
    assert compare(tmp_path / "ref", tmp_path / "runs") == 2
    said = capsys.readouterr().out
    assert "differs: out/job/segments\n" in said and "runs rows in the metadata of out/job/segments" in said
    assert "only in one folder: out/job/runs" in said
