"""The Python API: the README's API section runs as written; SegmentLimits takes per-joint vectors and names
a wrong shape; plan_checked plans, makes torque-safe and verifies in one call, as `ptp plan` does."""

import json
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from conftest import ROOT, TABLE6
from ptp_tui import CheckedPlan, PlanOptions, SegmentLimits, plan_checked
from ptp_tui.cli import app
from ptp_tui.continuous import plan_continuous
from ptp_tui.errors import PtpError
from ptp_tui.planner import plan, plan_many
from ptp_tui.robot import load_robot
from ptp_tui.verify import verify

runner = CliRunner()
NAMES = ("a", "b", "c")
PUMA_WAYPOINTS = np.array([[0, 1.5, -1.5, 0, 0, 0], [1, 1, -1, 1, 1, 1], [0, 0.5, -0.5, 0, 0, 0]])


def api_examples() -> list[str]:
    """The ```python blocks of the README's "Python API" section, in order."""
    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Python API\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_readme_api_section_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "jobs").mkdir()
    (tmp_path / "jobs" / "table6.csv").write_text(TABLE6.read_text())
    examples = api_examples()
    assert len(examples) >= 4 and any("plan_checked" in e for e in examples) and any("ruckig" in e for e in examples)
    namespace: dict = {}
    for code in examples:
        if "import toppra" in code:
            pytest.importorskip("toppra")
        exec(compile(code, "README.md", "exec"), namespace)
    assert len(namespace["ruckig_durations"]) == 2


# ---- SegmentLimits: per-joint vectors and wrong shapes ------------------------------------------------------

vectors = st.lists(st.floats(0.1, 100.0), min_size=3, max_size=3).map(np.array)
paths = st.lists(st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3), min_size=1, max_size=6).map(np.array)


@given(paths, vectors, vectors, vectors)
def test_per_joint_vectors_plan_as_their_tiled_arrays(waypoints, v, a, j):
    rows = len(waypoints) - 1
    tiled = SegmentLimits(*(np.tile(x, (rows, 1)) for x in (v, a, j)))
    for method in ("proposed", "reference"):
        ours, full = plan(waypoints, SegmentLimits(v, a, j), NAMES, method), plan(waypoints, tiled, NAMES, method)
        np.testing.assert_array_equal(ours.durations, full.durations)
        np.testing.assert_array_equal(ours.limits.jerk, full.limits.jerk)
    batch = plan_many([waypoints, waypoints[::-1]], [SegmentLimits(v.tolist(), a, j), tiled], NAMES)
    np.testing.assert_array_equal(batch[0].durations, plan(waypoints, tiled, NAMES).durations)


def test_one_number_is_every_joints_limit():
    waypoints = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.5]])
    np.testing.assert_array_equal(
        plan(waypoints, SegmentLimits(2.0, 5.0, 50.0), NAMES).durations,
        plan(waypoints, SegmentLimits(*(np.full((1, 3), x) for x in (2.0, 5.0, 50.0))), NAMES).durations,
    )


def test_continuous_takes_per_joint_vectors():
    waypoints = np.array([[0.0, 0.0, 0.0], [1.0, -0.5, 0.5], [0.2, 0.3, 0.0]])
    limits = SegmentLimits([2.0, 2.0, 3.0], [5.0, 6.0, 7.0], [50.0, 60.0, 70.0])
    tiled = SegmentLimits(*(np.tile(x, (2, 1)) for x in limits.quantities()))
    traj = plan_continuous(waypoints, limits, NAMES)
    assert traj.total_time == plan_continuous(waypoints, tiled, NAMES).total_time


shapes = st.lists(st.integers(0, 5), min_size=0, max_size=3).map(tuple)


@given(shapes)
def test_a_wrong_shape_is_one_error_naming_it(shape):
    waypoints = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.5], [0.0, 1.0, 0.0]])
    good = np.ones((2, 3))
    if shape in ((), (3,), (2, 3)):
        plan(waypoints, SegmentLimits(np.ones(shape), good, good), NAMES)
        return
    with pytest.raises(PtpError, match=re.escape(f"SegmentLimits.velocity has shape {shape}; expected (3,)")):
        plan(waypoints, SegmentLimits(np.ones(shape), good, good), NAMES)


def test_limits_that_are_not_numbers_and_waypoints_of_the_wrong_shape():
    waypoints = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.5]])
    with pytest.raises(PtpError, match="SegmentLimits.jerk: not an array of numbers"):
        plan(waypoints, SegmentLimits(1.0, 1.0, "fast"), NAMES)
    with pytest.raises(PtpError, match=re.escape("waypoints have shape (2, 2); expected (n_points, 3)")):
        plan(waypoints[:, :2], SegmentLimits(1.0, 1.0, 1.0), NAMES)
    with pytest.raises(PtpError, match=re.escape("waypoints have shape (3,); expected (n_points, 3)")):
        plan(waypoints[0], SegmentLimits(1.0, 1.0, 1.0), NAMES)


# ---- plan_checked ----------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def puma():
    return load_robot("puma560")


def test_plan_checked_is_what_ptp_plan_torque_safe_does(puma, tmp_path):
    result = plan_checked(puma, PUMA_WAYPOINTS, PlanOptions(torque_safe=True))
    assert isinstance(result, CheckedPlan) and result.ok and result.report.ok
    assert list(result.torque_safe.slowed) == [0, 1] and result.torque_safe.time_cost > 0
    csv = tmp_path / "puma.csv"
    csv.write_text("j1,j2,j3,j4,j5,j6\n" + "\n".join(",".join(map(str, row)) for row in PUMA_WAYPOINTS) + "\n")
    cli = json.loads(runner.invoke(app, ["plan", str(csv), "-r", "puma560", "--torque-safe", "--json"]).output)
    assert cli["trajectories"][0]["total_time"] == result.trajectory.total_time
    assert cli["verification"][0]["passed"] is True


def test_plan_checked_without_torque_safety_reports_the_failure(puma):
    result = plan_checked(puma, PUMA_WAYPOINTS)
    assert result.torque_safe is None and not result.ok and result.report.violations()[0].quantity == "torque"
    unverified = plan_checked(puma, PUMA_WAYPOINTS, PlanOptions(verify=False))
    assert unverified.report is None and not unverified.ok
    assert unverified.trajectory.total_time == result.trajectory.total_time


def test_plan_checked_continuous_and_tabulated(puma, paper6, table6):
    continuous = plan_checked(puma, PUMA_WAYPOINTS, PlanOptions(("continuous",), torque_safe=True))
    assert continuous.ok and continuous.trajectory.method == "continuous" and not continuous.torque_safe.slowed.size
    tabulated = plan_checked(paper6, table6, PlanOptions(("reference",), "C"))
    assert tabulated.ok and tabulated.trajectory.total_time == pytest.approx(6.8446, abs=5e-5)
    with pytest.raises(PtpError, match="needs a dynamic model"):
        plan_checked(paper6, table6, PlanOptions(torque_safe=True))


def test_plan_checked_checks_its_options_as_ptp_plan_does(paper6, table6):
    with pytest.raises(PtpError, match=re.escape("plan_checked: accel 'fast' is unknown")):
        plan_checked(paper6, table6, PlanOptions(accel="fast"))
    with pytest.raises(PtpError, match="plan_checked: plans one method, not proposed, reference"):
        plan_checked(paper6, table6, PlanOptions(("proposed", "reference", "proposed"), "C"))


def test_verify_takes_per_joint_vectors(paper6, table6):
    table = paper6.config("C")
    limits = SegmentLimits(table.velocity, table.acceleration, table.jerk)
    assert verify(plan(table6, limits, paper6.joint_names), paper6, limits).ok


def test_plan_many_names_the_path_with_a_wrong_shape():
    waypoints = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.5], [0.0, 1.0, 0.0]])
    good, short = SegmentLimits(*(np.ones((2, 3)),) * 3), SegmentLimits(1.0, 1.0, np.ones(2))
    with pytest.raises(PtpError, match=re.escape("input 2: SegmentLimits.jerk has shape (2,); expected (3,)")):
        plan_many([waypoints, waypoints, waypoints], [good, short, good], NAMES)
