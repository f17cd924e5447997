"""torque_safe.py per quantity: a slowed segment is never slower than the plain time scaling that passes,
keeps the jerk its torque allows, comes near the fastest (v, a, j) a grid finds, and is deterministic;
every result stays within its limits and rated torque."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pinocchio as pin
import polars as pl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from conftest import ROOT
from ptp_tui.limits import segment_limits
from ptp_tui.planner import SegmentLimits, plan
from ptp_tui.robot import load_robot
from ptp_tui.torque_safe import torque_safe
from ptp_tui.verify import verify

README = ROOT / "README.md"
EXAMPLES = max(8, int(os.environ.get("PTP_EXAMPLES", "60")) // 5)  # each example bisects many re-plans
DENSE = 2001  # samples of one segment for the independent torque check
ACCELERATING = np.array([[0.0, 1.5, -1.5, 0.0, 0.0, 0.0], [1.0, 1.0, -1.0, 1.0, 1.0, 1.0]])  # over in its acceleration


@pytest.fixture(scope="module")
def puma():
    return load_robot("puma560")


def rnea_use(robot, q, qd, qdd) -> float:
    """Largest |torque| / rated of any joint over the samples, by pinocchio's RNEA one sample at a time plus friction."""
    data = robot.model.createData()
    tau = np.array([pin.rnea(robot.model, data, *x) for x in zip(q, qd, qdd)])
    viscous = np.array([j.viscous_friction for j in robot.joints])
    coulomb = np.array([j.coulomb_friction for j in robot.joints])
    rated = np.array([j.rated_torque for j in robot.joints])
    return float((np.abs(tau + viscous * qd + coulomb * np.sign(qd)) / rated).max())


def time_scaled_duration(robot, traj, k: int) -> float:
    """Duration of segment k slowed by the plain time scaling t -> t / f with the largest f that keeps rated torque.

    In closed form, without the planner: q stays, qd scales by f and qdd by f^2, so each f is
    checked on the unslowed segment's own samples; f is bisected to 1e-4.
    """
    t = traj.start_times[k] + np.linspace(0.0, traj.durations[k], DENSE)
    state = traj.evaluate(t)
    low, high = 0.0, 1.0
    while high - low > 1e-4:
        f = 0.5 * (low + high)
        if rnea_use(robot, state.q, f * state.qd, f * f * state.qdd) <= 1.0:
            low = f
        else:
            high = f
    return float(traj.durations[k] / low)


def segment_use(robot, traj, k: int) -> float:
    t = traj.start_times[k] + np.linspace(0.0, traj.durations[k], DENSE)
    state = traj.evaluate(t)
    return rnea_use(robot, state.q, state.qd, state.qdd)


@settings(max_examples=EXAMPLES, deadline=None)
@given(unit=arrays(float, st.tuples(st.integers(2, 3), st.just(6)), elements=st.floats(0, 1)),
       accel=st.sampled_from(["paper", "coupled"]))
def test_slowed_segments_are_no_slower_than_the_time_scaling_and_stay_within_everything(puma, unit, accel):
    low, high = (np.clip(x, -3.0, 3.0) for x in puma.position_limits)
    wp = low + unit * (high - low)
    limits = segment_limits(puma, wp, None, accel)
    before = plan(wp, limits, puma.joint_names)
    result = torque_safe(puma, before, limits)
    after = result.trajectory
    assert verify(after, puma, limits).ok  # velocity, acceleration and jerk limits and rated torque, as verified
    for k in result.slowed:
        assert segment_use(puma, after, int(k)) <= 1.0 + 1e-6
        assert after.durations[k] <= time_scaled_duration(puma, before, int(k)) * (1.0 + 2e-3)
    again = torque_safe(puma, before, limits)
    np.testing.assert_array_equal(again.factors, result.factors)  # the same bits
    np.testing.assert_array_equal(again.trajectory.durations, after.durations)


def test_a_segment_over_while_accelerating_keeps_its_jerk_and_beats_the_time_scaling(puma):
    limits = segment_limits(puma, ACCELERATING)
    before = plan(ACCELERATING, limits, puma.joint_names)
    result = torque_safe(puma, before, limits)
    v, a, j = result.factors[0]
    assert j == 1.0 and a < 0.5 <= v  # the acceleration lowered most, the speed a little (less friction), jerk kept
    assert result.trajectory.total_time < 0.95 * time_scaled_duration(puma, before, 0)


def test_a_slowed_segment_is_near_the_fastest_a_grid_of_factors_finds(puma):
    limits = segment_limits(puma, ACCELERATING)
    result = torque_safe(puma, plan(ACCELERATING, limits, puma.joint_names), limits)
    best = np.inf
    for fv in (1.0, 0.9, 0.8):
        for fj in (1.0, 0.5, 0.25):
            low, high = 0.0, 1.0  # the acceleration factor bisected, with the test's own torque check
            for _ in range(10):
                fa = 0.5 * (low + high)
                scaled = SegmentLimits(limits.velocity * fv, limits.acceleration * fa, limits.jerk * fj)
                trial = plan(ACCELERATING, scaled, puma.joint_names)
                low, high = (fa, high) if segment_use(puma, trial, 0) <= 1.0 else (low, fa)
            scaled = SegmentLimits(limits.velocity * fv, limits.acceleration * low, limits.jerk * fj)
            best = min(best, plan(ACCELERATING, scaled, puma.joint_names).total_time)
    assert result.trajectory.total_time <= best * 1.005


def test_the_readme_example_as_a_real_process(tmp_path):
    wp = tmp_path / "puma.csv"
    wp.write_text("j1,j2,j3,j4,j5,j6\n0,1.5,-1.5,0,0,0\n1,1,-1,1,1,1\n0,0.5,-0.5,0,0,0\n")
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "ptp_tui", "plan", "puma.csv", "-r", "puma560", "--torque-safe",
                           "-o", str(out)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    line = next(ln for ln in done.stdout.splitlines() if ln.startswith("torque-safe:"))
    assert line in README.read_text(encoding="utf-8")  # the README shows what it prints
    assert pl.read_parquet(out / "verify.parquet")["passed"].all()
