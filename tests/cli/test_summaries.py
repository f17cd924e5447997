"""The summaries are frozen dataclasses whose fields are exactly what `--json` prints, key for key and in order;
the comparison's ratios are the times over the first method's; a tuple prints in JSON as the list would."""

import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from conftest import TABLE6
from ptp_tui.api import limits_summary, plan_robot, segment_summary
from ptp_tui.cli import app
from ptp_tui.json_text import dumps
from ptp_tui.report import time_ratios
from ptp_tui.robot import load_robot
from ptp_tui.summaries import ContinuousSegmentRow, SegmentRow, TorqueSafeSummary, TrajectorySummary
from ptp_tui.torque_safe import torque_safe_plan, torque_safe_summary

runner = CliRunner()
METHODS = ("proposed", "reference", "continuous")


def plan_json(*args: str) -> dict:
    result = runner.invoke(app, ["plan", str(TABLE6), *args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_the_plan_json_holds_each_segment_rows_fields_in_order(paper6, table6):
    printed = plan_json("-r", "paper6", "-c", "C", *(f"-m{m}" for m in METHODS))
    for method, plan in zip(METHODS, printed["trajectories"]):
        rows = segment_summary(plan_robot(paper6, table6, method, "C"))
        kind = ContinuousSegmentRow if method == "continuous" else SegmentRow
        assert [list(r) for r in plan["segments"]] == [[f.name for f in dataclasses.fields(kind)]] * len(rows)
        assert [kind(**r) for r in plan["segments"]] == rows  # floats print exactly (repr) and read back equal
        assert ("blend" in plan) == (method == "continuous")


def test_a_trajectory_summary_is_frozen(paper6, table6):
    from ptp_tui.api import trajectory_summary

    summary = trajectory_summary(plan_robot(paper6, table6, "proposed", "C"), "t.csv")
    with pytest.raises(dataclasses.FrozenInstanceError):
        summary.total_time = 0.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        summary.segments[0].duration = 0.0  # type: ignore[misc]
    assert list(summary.json()) == ["source", "method", "total_time", "n_segments", "segments"]


@pytest.mark.parametrize("robot", ["paper6", "puma560"])
def test_the_limits_json_of_a_real_process_is_the_summary(robot):
    run = [sys.executable, "-m", "ptp_tui", "limits", robot, "--json"]
    printed = subprocess.run(run, capture_output=True, text=True, check=True)
    assert printed.stderr == ""
    summary = limits_summary(load_robot(robot))
    assert json.loads(printed.stdout) == json.loads(json.dumps(summary.json()))
    assert list(json.loads(printed.stdout)) == ["robot", "torque_margin", "accel_time", "kind", "configurations"]


def test_the_torque_safe_json_is_the_summary_of_each_plan():
    puma = load_robot("puma560")
    q = np.array([[0, 1.5, -1.5, 0, 0, 0], [1, 1, -1, 1, 1, 1], [0, 0.5, -0.5, 0, 0, 0]])
    summary = torque_safe_summary(torque_safe_plan(puma, plan_robot(puma, q)))
    assert isinstance(summary, TorqueSafeSummary) and [s.segment for s in summary.slowed] == [1, 2]
    printed = json.loads(dumps(summary.json()))
    assert printed["slowed"][0] == dataclasses.asdict(summary.slowed[0]) and printed["time_after"] == summary.time_after


def made_up(method: str, durations: list[float]) -> TrajectorySummary:
    """A plan summary of `durations`, the other columns left at zero (time_ratios reads only the times)."""
    rows = tuple(SegmentRow(k + 1, 0.0, d, None, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, {}) for k, d in enumerate(durations))
    return TrajectorySummary("s.csv", method, None, sum(durations), len(rows), rows)


@given(st.lists(st.tuples(*[st.floats(0.0, 1e3)] * 3), min_size=1, max_size=20))
def test_the_comparison_ratios_are_the_times_over_the_first_methods(times):
    methods = ("proposed", "reference", "other")
    summaries = [made_up(m, [t[i] for t in times]) for i, m in enumerate(methods)]
    table = time_ratios(summaries)
    for k, seg in enumerate(table.segments):
        first = times[k][0]
        assert seg.times == dict(zip(methods, times[k]))
        assert seg.ratios == {m: (t / first if first > 0 else None) for m, t in zip(methods, times[k])}
    printed = json.loads(dumps(table.json()))
    assert list(printed["segments"][0]) == ["segment", "times", "ratio_to_proposed"]
    assert printed["total"] == {m: s.total_time for m, s in zip(methods, summaries)}


records = st.dictionaries(st.sampled_from("abc"), st.one_of(st.integers(), st.text(max_size=3), st.none()), max_size=3)


@given(st.lists(st.one_of(records, st.lists(records, max_size=3)), max_size=4))
def test_a_tuple_prints_as_the_list_would(values):
    as_tuples = tuple(tuple(v) if isinstance(v, list) else v for v in values)
    assert dumps({"x": as_tuples}) == dumps({"x": values})
    assert json.loads(dumps({"x": as_tuples})) == {"x": values}


def test_the_robots_json_holds_a_robot_rows_fields_and_an_unusable_ones_known_ones(tmp_path):
    from ptp_tui.robot_cli import UNUSABLE_KEYS, RobotRow

    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "robot.toml").write_text("nonsense = [\n")
    env = {**os.environ, "PTP_ROBOTS": str(tmp_path)}
    printed = subprocess.run([sys.executable, "-m", "ptp_tui", "robots", "--json"], capture_output=True, text=True,
                             check=True, env=env, cwd=tmp_path)
    rows = {r["name"]: r for r in json.loads(printed.stdout)}
    assert tuple(rows["broken"]) == UNUSABLE_KEYS and "not valid TOML" in rows["broken"]["error"]
    assert list(rows["paper6"]) == [f.name for f in dataclasses.fields(RobotRow)] and rows["paper6"]["joints"] == 6
