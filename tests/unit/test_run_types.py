"""What a run was planned with (results.RunParameters) and a batch's runs rows (results.RunRow): one field per
column of the tables they fill, typed as the schemas say, and a runs row read back from a part's metadata as
it was written (JSON: planned_at as ISO text, rows of older parts with keys of their own)."""

import json
from dataclasses import fields
from datetime import datetime, timezone

import polars as pl
from hypothesis import given
from hypothesis import strategies as st

from ptp_tui.results import FASTEST_RUN, RUN_COLUMNS, RUNS_SCHEMA, UNKNOWN, RunParameters, RunRow, run_parameters, runs_frame
from ptp_tui.robot import load_robot

texts = st.none() | st.text(max_size=8)
numbers = st.none() | st.floats(allow_nan=False, allow_infinity=False)
parameters = st.builds(RunParameters, texts, texts, texts, texts, numbers, numbers, texts, texts, st.none() | st.booleans())
times = st.none() | st.datetimes(timezones=st.just(timezone.utc))
rows = st.builds(RunRow, st.text(max_size=8), st.sampled_from(("proposed", "continuous")),
                 st.sampled_from(("ok", "error", "skipped")), parameters, texts, st.none() | st.integers(0, 2**31 - 1),
                 numbers, numbers, times, st.none() | st.booleans(), texts)


def test_the_parameters_are_the_run_columns_in_their_order():
    # torque_fastest: a column of --torque-fastest runs' tables only (results.FASTEST_RUN)
    assert tuple(f.name for f in fields(RunParameters)) == (*RUN_COLUMNS, *FASTEST_RUN)
    own = {"robot_folder", "torque_margin", "accel_time", *FASTEST_RUN}
    assert set(RunRow(*"smo", UNKNOWN).flat()) - own <= set(RUNS_SCHEMA)


def test_a_plan_records_its_robot_config_for_tabulated_and_accel_for_dynamic_robots():
    paper6, puma = load_robot("paper6"), load_robot("puma560")
    assert run_parameters(paper6, None, "coupled") == RunParameters(
        "paper6", str(paper6.folder.resolve()), paper6.default_config, None, paper6.torque_margin, paper6.accel_time,
        None, None, False,
    )
    assert (run_parameters(puma, "C", "coupled", "0.01", True).config, run_parameters(puma, "C", "coupled").accel) == (None, "coupled")


@given(parameters)
def test_the_columns_repeat_each_parameter_with_the_schema_type(run):
    frame = pl.DataFrame({"n": [1, 2]}).with_columns(**run.columns()).drop("n")
    assert dict(frame.schema) == RUN_COLUMNS
    assert RunParameters.from_row(frame.row(1, named=True)) == run


@given(rows)
def test_a_runs_row_comes_back_from_its_json_as_it_was(row):
    stored = json.loads(json.dumps(row.flat(), default=datetime.isoformat))
    assert RunRow.from_flat(stored) == row


@given(st.lists(rows, max_size=4), st.none() | st.text(max_size=8))
def test_the_runs_table_has_the_schema_and_the_job_s_columns_on_every_row(listed, name):
    frame = runs_frame(listed, job=name, rate=10.0)
    assert dict(frame.schema) == RUNS_SCHEMA and frame.height == len(listed)
    assert frame["job"].to_list() == [name] * len(listed) and frame["rate"].to_list() == [10.0] * len(listed)
    assert frame["status"].to_list() == [r.status for r in listed]
    assert frame["robot"].to_list() == [r.run.robot for r in listed]
    assert frame["planned_at"].to_list() == [r.planned_at for r in listed]


def test_an_older_part_s_row_without_verified_or_error_reads_as_unknown_there():
    old = {"robot": "paper6", "robot_folder": "/r", "config": "C", "source": "a.csv", "method": "proposed",
           "status": "ok", "content_hash": "h", "n_segments": 8, "total_time": 4.0, "plan_seconds": 0.1,
           "planned_at": "2026-12-16T20:00:00+00:00", "unknown_key": 1}
    row = RunRow.from_flat(old)
    assert (row.verified, row.error, row.run.robot_folder, row.run.accel) == (None, None, "/r", None)
    assert row.planned_at == datetime(2026, 12, 16, 20, tzinfo=timezone.utc)
