"""Continuous motion (issue 9): through-waypoint and zone blending, checked by verification,
closed forms, an independent ruckig evaluation, the paper's Table 6, parquet and the CLI."""

import json
import subprocess
import sys
from dataclasses import replace

import numpy as np
import polars as pl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from typer.testing import CliRunner

from conftest import TABLE6
from ptp_tui.api import plan_robot
from ptp_tui.cli import app
from ptp_tui.continuous import MARGIN, ContinuousTrajectory, Zone, parse_zone, plan_continuous
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits
from ptp_tui.planner import SegmentLimits, plan
from ptp_tui.profile import plan_profiles
from ptp_tui.results import segments_frame, trajectory_from_segments
from ptp_tui.robot import load_robot
from ptp_tui.torque_safe import torque_safe
from ptp_tui.verify import verify

ROBOTS = ("paper6", "puma560", "ur5e")
EXAMPLES = settings.default.max_examples
runner = CliRunner()


@pytest.fixture(scope="module")
def robots():
    return {name: load_robot(name) for name in ROBOTS}


def config_of(robot) -> str | None:
    return None if robot.has_dynamics else "C"


@st.composite
def waypoint_sets(draw, robot, max_points: int = 6):
    """2 to `max_points` waypoints inside the robot's position limits (±2 rad where it has none);
    fractions on a coarse ladder often repeat, so joints often stay still in a segment."""
    n = draw(st.integers(2, max_points))
    fractions = draw(hnp.arrays(float, (n, robot.n_joints), elements=st.floats(0.0, 1.0) | st.sampled_from([0.2, 0.5, 0.8])))
    low, high = robot.position_limits
    low, high = np.where(np.isfinite(low), low, -2.0), np.where(np.isfinite(high), high, 2.0)
    inset = 0.05 * (high - low)
    return low + inset + fractions * (high - low - 2 * inset)


def point_to_point(robot, waypoints: np.ndarray):
    """The proposed point-to-point trajectory that passes verification: torque-safe on robots with a model."""
    limits = segment_limits(robot, waypoints, config_of(robot))
    traj = plan(waypoints, limits, robot.joint_names)
    return torque_safe(robot, traj, limits).trajectory if robot.has_dynamics else traj


def check(traj: ContinuousTrajectory, robot, waypoints: np.ndarray) -> None:
    """Full verification, waypoints reached (exactly or within the zone), continuity at every join."""
    report = verify(traj, robot, segment_limits(robot, waypoints, config_of(robot)))
    assert report.ok, [(v.quantity, v.joint, v.segment, v.utilisation) for v in report.violations()[:5]]
    if traj.blend == "through":
        assert np.abs(traj.deviation).max() <= 1e-9
    assert np.all(np.abs(traj.deviation) <= traj.tolerance + 1e-9)
    assert np.abs(traj.deviation[[0, -1]]).max() <= 1e-9
    # both sides of every motion boundary and of every passing time, exactly evaluated
    times = np.unique(np.concatenate([traj.phase_times(), traj.waypoint_times]))
    left, right = traj.evaluate(np.maximum(times - 1e-12, 0.0)), traj.evaluate(times)
    for order, (a, b) in enumerate(zip((left.q, left.qd, left.qdd), (right.q, right.qd, right.qdd))):
        slope = np.maximum(*(np.abs((x.qd, x.qdd, x.qddd)[order]) for x in (left, right)))
        assert np.all(np.abs(a - b) <= 1e-9 * (1 + np.abs(b)) + 2e-12 * np.abs(slope)), order
    rest = traj.evaluate(traj.waypoint_times[[0, -1]])
    assert np.abs(rest.qd).max() <= 1e-12 and np.abs(rest.qdd).max() <= 1e-9


@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("blend", ["through", "zone"])
@settings(max_examples=max(4, EXAMPLES // 6))
@given(data=st.data())
def test_random_waypoints_pass_verification_and_are_never_slower(robots, name, blend, data):
    robot = robots[name]
    waypoints = data.draw(waypoint_sets(robot))
    zone = Zone(radians=(data.draw(st.floats(0.0, 0.2)),)) if blend == "zone" else None
    traj = plan_robot(robot, waypoints, "continuous", config_of(robot), blend=blend, zone=zone)
    check(traj, robot, waypoints)
    assert traj.total_time <= point_to_point(robot, waypoints).total_time


@settings(max_examples=max(6, EXAMPLES // 4))
@given(data=st.data())
def test_a_zone_is_never_slower_than_passing_through(robots, data):
    """Zone blending continues the through search with the passing positions free, so it never takes longer
    than passing every waypoint exactly (a larger tolerance usually, not always, gains more: see the README)."""
    robot = robots[data.draw(st.sampled_from(["paper6", "ur5e"]))]
    waypoints = data.draw(waypoint_sets(robot, 8))
    limits = segment_limits(robot, waypoints, config_of(robot))
    fractions = data.draw(st.lists(st.floats(0.0, 0.5), min_size=1, max_size=3))
    zones = [Zone(fraction=f) for f in fractions] + [Zone(radians=(r,)) for r in (0.0, 0.01, 0.05, 0.3)]
    args = (waypoints, limits, robot.joint_names, robot.position_limits)
    through = plan_continuous(*args, "through").total_time
    assert all(plan_continuous(*args, "zone", z).total_time <= through for z in zones)


def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(np.log10(low), np.log10(high)).map(lambda e: float(10.0**e))


@st.composite
def extreme_problems(draw):
    """Steps of 1e-9 to 10 rad (or none) beside each other, limits of 1e-3 to 1e6 (velocity from 0.1) with wide
    ratios between joints; motions stay under a few hundred seconds, which verification samples at 1 kHz."""
    n_j, n_seg = draw(st.integers(1, 4)), draw(st.integers(1, 4))
    step = st.tuples(st.sampled_from([-1.0, 1.0]), log_uniform(1e-9, 10.0)).map(lambda p: p[0] * p[1]) | st.just(0.0)
    steps = draw(hnp.arrays(float, (n_seg, n_j), elements=step))
    waypoints = np.vstack([np.zeros(n_j), np.cumsum(steps, axis=0)])
    low = (0.1, 1e-3, 1e-3)
    limits = [np.tile(draw(hnp.arrays(float, n_j, elements=log_uniform(x, 1e6))), (n_seg, 1)) for x in low]
    return waypoints, SegmentLimits(*limits)


@settings(max_examples=max(10, EXAMPLES // 2))
@given(problem=extreme_problems(), blend=st.sampled_from(["through", "zone"]))
def test_extreme_problems_verify_and_are_never_slower(paper6, problem, blend):
    waypoints, limits = problem
    n_j = waypoints.shape[1]
    robot = replace(paper6, joints=paper6.joints[:n_j])  # unbounded joints, no model: limits come from `limits`
    traj = plan_continuous(waypoints, limits, robot.joint_names, None, blend, Zone(fraction=0.2))
    report = verify(traj, robot, limits, waypoint_tolerance=1e-9 * (1 + np.abs(waypoints)).max())
    assert report.ok, [(v.quantity, v.joint, v.segment, v.utilisation) for v in report.violations()[:5]]
    assert traj.total_time <= plan(waypoints, limits, robot.joint_names).total_time


def test_table6_through_is_at_least_ten_percent_faster_than_proposed(paper6, table6):
    proposed = plan_robot(paper6, table6, "proposed", "C")
    reference = plan_robot(paper6, table6, "reference", "C")
    through = plan_robot(paper6, table6, "continuous", "C")
    check(through, paper6, table6)
    assert through.total_time <= 0.9 * proposed.total_time < reference.total_time


def test_table6_zone_times_fall_with_the_tolerance_and_stay_within_it(paper6, table6):
    proposed = plan_robot(paper6, table6, "proposed", "C")
    trajs = [plan_robot(paper6, table6, "continuous", "C", blend="zone", zone=parse_zone(t)) for t in ("0", "0.005", "0.01", "0.05")]
    for traj in trajs:
        check(traj, paper6, table6)
    times = [t.total_time for t in trajs]
    assert times == sorted(times, reverse=True) and times[0] <= proposed.total_time and times[-1] < times[0]
    assert np.abs(trajs[1].deviation).max() <= 0.005


def test_a_joint_that_carries_on_passes_at_full_speed_like_one_longer_profile():
    """Closed form: 0 -> 1 -> 2 on one joint is the rest-to-rest profile of 2 rad, passing 1 rad at v_max."""
    limits = SegmentLimits(*(np.full((2, 1), x) for x in (1.0, 10.0, 100.0)))
    traj = plan_continuous(np.array([[0.0], [1.0], [2.0]]), limits, ("j",))
    single = plan_profiles(2.0, 1.0, 10.0, 100.0).duration[0]  # 2 / v + v / a + a / j = 2.2 s
    assert traj.total_time == pytest.approx(single, rel=10 * MARGIN)
    assert traj.passing.qd[1, 0] == pytest.approx(1.0, rel=10 * MARGIN) and abs(traj.passing.qdd[1, 0]) < 1e-6
    assert plan(np.array([[0.0], [1.0], [2.0]]), limits, ("j",)).total_time == pytest.approx(2.4)


def test_segments_match_ruckig_evaluated_independently(paper6, table6):
    """Each segment's motion, evaluated by this package, is what ruckig itself evaluates between the passing states."""
    ruckig = pytest.importorskip("ruckig")
    limits = segment_limits(paper6, table6, "C")
    traj = plan_robot(paper6, table6, "continuous", "C")
    zero = np.zeros((1, 6))
    v, a = np.vstack([traj.motions.v0, zero]), np.vstack([traj.motions.a0, zero])  # the passing states
    compared = 0
    for k in range(traj.n_segments):
        inp = ruckig.InputParameter(6)
        inp.current_position, inp.target_position = table6[k], table6[k + 1]
        inp.current_velocity, inp.current_acceleration = v[k], a[k]
        inp.target_velocity, inp.target_acceleration = v[k + 1], a[k + 1]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = (x[k] * (1 - MARGIN) for x in limits.quantities())
        out = ruckig.Trajectory(6)
        assert ruckig.Ruckig(6).calculate(inp, out) == ruckig.Result.Working
        duration = traj.motions.duration[k]
        assert duration <= out.duration
        if duration == out.duration:  # ruckig's motion (not the point-to-point one, where that is faster)
            tau = np.linspace(0.0, duration, 50)
            ours = traj.evaluate(traj.motions.start[k] + tau)
            theirs = [np.array(out.at_time(x)) for x in tau]
            for i, x in enumerate((ours.q, ours.qd, ours.qdd)):
                np.testing.assert_allclose(x, [s[i] for s in theirs], rtol=0, atol=1e-7)
            compared += 1
    assert compared >= 7


def test_tight_position_limits_are_kept(paper6):
    """Waypoints at the very edge of tight limits: no passage may overshoot them."""
    rng = np.random.default_rng(7)
    for _ in range(5):
        waypoints = rng.uniform(-1.0, 1.0, (6, 6))
        joints = tuple(replace(j, position_min=float(lo), position_max=float(hi))
                       for j, lo, hi in zip(paper6.joints, waypoints.min(axis=0), waypoints.max(axis=0)))
        tight = replace(paper6, joints=joints)
        for blend, zone in (("through", None), ("zone", Zone(fraction=0.3))):
            traj = plan_robot(tight, waypoints, "continuous", "C", blend=blend, zone=zone)
            check(traj, tight, waypoints)


def test_the_same_inputs_give_the_same_bits(paper6, table6):
    a, b = (plan_robot(paper6, table6, "continuous", "C") for _ in range(2))
    for field in ("start", "duration", "v0", "a0", "t", "j"):
        assert np.array_equal(getattr(a.motions, field), getattr(b.motions, field))


@pytest.mark.parametrize("zone", [None, Zone(fraction=0.1)])
def test_segments_parquet_rebuilds_the_trajectory_exactly(tmp_path, paper6, table6, zone):
    traj = plan_robot(paper6, table6, "continuous", "C", blend="zone" if zone else "through", zone=zone)
    segments_frame(traj, "table6").write_parquet(tmp_path / "s.parquet")
    frame = pl.read_parquet(tmp_path / "s.parquet")
    back = trajectory_from_segments(frame)
    t = traj.sample_times(500)
    for x, y in zip(vars(traj.evaluate(t)).values(), vars(back.evaluate(t)).values()):
        assert np.array_equal(x, y)
    assert np.array_equal(back.waypoint_times, traj.waypoint_times)
    rows = frame.sort("segment", "joint_index")
    np.testing.assert_array_equal(rows["qd_end"].to_numpy().reshape(8, 6), traj.passing.qd[1:])
    np.testing.assert_array_equal(rows["deviation_end"].to_numpy().reshape(8, 6), traj.deviation[1:])
    assert rows["blend"].unique().to_list() == [traj.blend] and rows["dsf"].null_count() == rows.height


def test_zone_tolerance_parsing():
    assert parse_zone("10%") == Zone(fraction=0.1)
    assert parse_zone("0.01,0.02") == Zone(radians=(0.01, 0.02))
    for bad in ("abc", "-0.1", "nan", "5%%"):
        with pytest.raises(PtpError):
            parse_zone(bad)
    with pytest.raises(PtpError, match="one per joint"):
        Zone(radians=(0.1, 0.2)).allowed(np.zeros((3, 6)))


def test_cli_plans_three_ways_and_writes_what_reads_back(tmp_path, paper6, table6):
    out = tmp_path / "out"
    args = ["plan", str(TABLE6), "-r", "paper6", "-c", "C", "-m", "proposed", "-m", "reference", "-m", "continuous"]
    result = runner.invoke(app, [*args, "--json", "-o", str(out), "--rate", "200"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    proposed, reference, continuous = data["trajectories"]
    assert continuous["blend"] == "through" and continuous["total_time"] <= 0.9 * proposed["total_time"]
    assert data["comparison"]["total_ratio"]["continuous"] == continuous["total_time"] / proposed["total_time"]
    assert all(v["passed"] for v in data["verification"])
    segments = pl.read_parquet(out / "segments.parquet").filter(pl.col("method") == "continuous")
    back = trajectory_from_segments(segments)
    samples = pl.read_parquet(out / "samples.parquet").filter(pl.col("method") == "continuous", pl.col("joint") == "J1")
    samples = samples.sort("t")
    np.testing.assert_array_equal(samples["q"].to_numpy(), back.evaluate(samples["t"].to_numpy()).q[:, 0])
    assert back.total_time == plan_robot(paper6, table6, "continuous", "C").total_time


def test_cli_zone_reports_deviations_within_the_tolerance(tmp_path):
    out = tmp_path / "zone"
    args = ["plan", str(TABLE6), "-r", "paper6", "-m", "continuous", "--blend", "zone", "--tolerance", "20%"]
    result = runner.invoke(app, [*args, "-o", str(out), "--rate", "0"])
    assert result.exit_code == 0, result.output
    assert "continuous method (zone blending)" in result.output and "verification passed" in result.output
    rows = pl.read_parquet(out / "segments.parquet")
    assert (rows["deviation_end"].abs() <= rows["tolerance_end"] + 1e-12).all()
    assert rows["tolerance_end"].max() > 0 and rows["deviation_end"].abs().max() > 0


@pytest.mark.parametrize(
    "flags, message",
    [
        (["-m", "continuous", "--blend", "zone"], "--blend zone needs --tolerance"),
        (["-m", "continuous", "--blend", "zone", "--tolerance", "wide"], "zone tolerance 'wide'"),
        (["-m", "continuous", "--blend", "sideways"], "--blend 'sideways' is unknown"),
        (["-m", "proposed", "--blend", "zone", "--tolerance", "0.1"], "apply to --method continuous"),
        (["-m", "continuous", "--tolerance", "0.1"], "--tolerance applies to --blend zone"),
        (["-m", "continuous", "--blend", "zone", "--tolerance", "0.1,0.2"], "one per joint"),
    ],
)
def test_cli_bad_blend_flags_are_one_line_and_exit_2(tmp_path, flags, message):
    out = tmp_path / "never"
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", *flags, "-o", str(out)])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and message in lines[0], lines
    assert not out.exists()


def test_cli_as_a_subprocess_on_a_dynamic_robot(tmp_path):
    wp = tmp_path / "ur5e.csv"
    wp.write_text(
        "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n"
        "0,-1.57,1.57,0,0,0\n0.8,-1.2,1.2,0.3,0.4,0.5\n1.6,-0.9,0.6,0.6,0.2,1.0\n0.4,-1.5,1.4,0,0,0\n"
    )
    cmd = [sys.executable, "-m", "ptp_tui", "plan", str(wp), "-r", "ur5e", "-m", "proposed", "-m", "continuous", "--rate", "0"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    assert "verification passed: continuous" in proc.stdout and "continuous/proposed" in proc.stdout


def test_readme_continuous_example_runs(tmp_path, monkeypatch, capsys):
    """The Python example of the README's continuous motion section runs and prints what it says."""
    import re

    from conftest import ROOT

    section = (ROOT / "README.md").read_text().split("## Continuous motion", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(ROOT)
    exec(compile(code, "README.md", "exec"), {})
    assert capsys.readouterr().out.startswith("3.3009 s, 3.2805 s")
