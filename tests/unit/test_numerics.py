"""Numerical safety: extreme displacements and limits plan without NaN, inf or limit violations,
and the same inputs give bit-identical results every run.

Ranges (issue 8): displacements 1e-12 to 1e3 rad, limits 1e-4 to 1e7, ratios of 1e8 between
joints. The number of examples is bounded in CI; PTP_EXAMPLES raises it (see conftest.py).
"""

import subprocess
import sys

import numpy as np
import polars as pl
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from ptp_tui.planner import METHODS, SegmentLimits, plan
from ptp_tui.profile import evaluate, plan_profiles

SLACK = 1 + 1e-9  # relative rounding allowed on a limit


def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """Magnitudes spread evenly over the decades from `low` to `high`."""
    return st.floats(np.log10(low), np.log10(high)).map(lambda e: float(10.0**e))


def signed(magnitudes: st.SearchStrategy[float]) -> st.SearchStrategy[float]:
    return st.tuples(st.sampled_from([-1.0, 1.0]), magnitudes).map(lambda p: p[0] * p[1])


DISPLACEMENT = signed(log_uniform(1e-12, 1e3))
LIMIT = log_uniform(1e-4, 1e7)


@st.composite
def problems(draw, max_joints: int = 6):
    """Waypoints whose steps span 1e-12..1e3 rad, with per-joint limits spanning 1e-4..1e7."""
    n_j = draw(st.integers(1, max_joints))
    n_seg = draw(st.integers(1, 4))
    steps = draw(hnp.arrays(float, (n_seg, n_j), elements=DISPLACEMENT | st.just(0.0)))
    start = draw(hnp.arrays(float, n_j, elements=st.floats(-1e3, 1e3)))
    wp = np.vstack([start, start + np.cumsum(steps, axis=0)])
    lim = [np.tile(draw(hnp.arrays(float, n_j, elements=LIMIT)), (n_seg, 1)) for _ in range(3)]
    return wp, SegmentLimits(*lim)


def dense_times(traj, per_segment: int = 200) -> np.ndarray:
    """Times across every segment, every phase boundary and just before each one."""
    ends = traj.phase_times()
    grid = [np.linspace(s, s + d, per_segment) for s, d in zip(traj.start_times, traj.durations)]
    return np.unique(np.concatenate([*grid, ends, np.nextafter(ends, -np.inf).clip(0.0)]))


def check_trajectory(wp: np.ndarray, lim: SegmentLimits, method: str) -> None:
    """Finite everywhere, waypoints reached at rest, no limit exceeded anywhere."""
    traj = plan(wp, lim, tuple(f"j{i}" for i in range(wp.shape[1])), method)
    for name in ("dsf", "vsf", "asf", "jsf", "start_times"):
        assert np.all(np.isfinite(getattr(traj, name))), name
    assert np.all(np.isfinite(traj.durations)) and np.all(traj.durations >= 0)
    moving = np.abs(np.diff(wp, axis=0)).max(axis=1) > 0
    assert np.all(traj.durations[moving] > 0)
    at_rest = traj.evaluate(traj.waypoint_times)
    np.testing.assert_array_equal(at_rest.q, wp)
    assert np.all(at_rest.qd == 0) and np.all(at_rest.qdd == 0)
    t = dense_times(traj)
    s = traj.evaluate(t)
    for x in (s.q, s.qd, s.qdd, s.qddd):
        assert np.all(np.isfinite(x))
    k = traj.segment_at(t)
    assert np.all(np.abs(s.qd) <= lim.velocity[k] * SLACK)
    assert np.all(np.abs(s.qdd) <= lim.acceleration[k] * SLACK)
    assert np.all(np.abs(s.qddd) <= lim.jerk[k] * SLACK)
    low, high = np.minimum(wp[k], wp[k + 1]), np.maximum(wp[k], wp[k + 1])
    span = np.abs(wp[k + 1] - wp[k]) * 1e-12
    assert np.all((s.q >= low - span) & (s.q <= high + span)), "a joint overshoots its segment"


@given(problems(), st.sampled_from(METHODS))
@example(  # ratios of 1e8 between joints in every limit, and a 1e-12 rad step beside a 1e3 rad one
    (np.array([[0.0, 0.0, 0.0], [1e3, 1e-12, -5.0]]),
     SegmentLimits(np.array([[1e-4, 1e4, 1.0]]), np.array([[1e7, 1e-1, 1e-4]]), np.array([[1e-1, 1e7, 1e3]]))),
    "proposed",
)
@example(
    (np.array([[0.0, 0.0], [1e-12, 1e-12], [1e3, -1e3]]),
     SegmentLimits(np.array([[1e-4, 1e4]] * 2), np.array([[1e-4, 1e4]] * 2), np.array([[1e-4, 1e4]] * 2))),
    "reference",
)
def test_extreme_problems_plan_finite_and_within_limits(problem, method):
    check_trajectory(*problem, method)


@given(DISPLACEMENT, LIMIT, LIMIT, LIMIT)
@example(1e-12, 1e7, 1e7, 1e-4)
@example(1e3, 1e-4, 1e7, 1e7)
@example(-1e3, 1e7, 1e-4, 1e7)
@example(1e-12, 1e-4, 1e-4, 1e-4)
def test_single_profiles_at_the_extremes(d, v, a, j):
    p = plan_profiles(d, v, a, j)
    for name in p.__dataclass_fields__:
        assert np.all(np.isfinite(getattr(p, name))), name
    assert np.all(p.phase_durations >= 0)
    t = np.concatenate([p.phase_ends[0], np.linspace(0, p.duration[0], 500)])  # ends at the duration
    x, vel, acc, jerk = evaluate(p.take(np.zeros(t.size, int)), t)
    assert x[-1] == d and vel[-1] == 0
    assert np.all(np.abs(vel) <= v * SLACK) and np.all(np.abs(acc) <= a * SLACK) and np.all(np.abs(jerk) <= j * SLACK)
    assert np.all(np.abs(x) <= abs(d) * SLACK)


@given(signed(log_uniform(1e-6, 1e3)), LIMIT, LIMIT, LIMIT)
@example(1e-6, 1e7, 1e7, 1e-4)
@example(1e3, 1e-4, 1e7, 1e7)
def test_extreme_durations_match_ruckig(d, v, a, j):
    """ruckig (an independent solver) agrees on the minimum time down to its own position precision."""
    ruckig = pytest.importorskip("ruckig")
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [d]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    traj = ruckig.Trajectory(1)
    assert ruckig.Ruckig(1).calculate(inp, traj) == ruckig.Result.Working
    assert plan_profiles(d, v, a, j).duration[0] == pytest.approx(traj.duration, rel=1e-6)


@given(signed(log_uniform(1e-12, 1e-6)), LIMIT)
def test_tiny_displacements_match_the_closed_form(d, j):
    """Below ruckig's precision, with v and a limits of 1e7 (never reached here): T = 4 (|d| / 2j)^(1/3)."""
    t_jerk = np.cbrt(abs(d) / (2 * j))
    p = plan_profiles(d, 1e7, 1e7, j)
    assert p.duration[0] == pytest.approx(4 * t_jerk, rel=1e-12)
    assert p.t_cruise[0] == 0 and p.t_acc[0] == pytest.approx(2 * t_jerk, rel=1e-12)


def plan_twice_in_subprocesses(args: list[str], tmp_path) -> list[pl.DataFrame]:
    """Run `ptp plan` twice in fresh processes and read back what each wrote."""
    frames = []
    for run in ("a", "b"):
        out = tmp_path / run
        proc = subprocess.run(
            [sys.executable, "-m", "ptp_tui", "plan", *args, "--out", str(out)], capture_output=True, text=True, timeout=120
        )
        assert proc.returncode == 0, proc.stderr
        frames.append([pl.read_parquet(out / name) for name in ("segments.parquet", "samples.parquet")])
    return frames


def test_same_inputs_give_identical_parquet_every_run(tmp_path):
    from conftest import TABLE6

    (seg_a, smp_a), (seg_b, smp_b) = plan_twice_in_subprocesses(
        [str(TABLE6), "-r", "paper6", "-m", "proposed", "-m", "reference", "--rate", "250"], tmp_path
    )
    assert seg_a.equals(seg_b) and smp_a.equals(smp_b)
    assert smp_a.height > 0 and seg_a.height == 2 * 8 * 6


def test_batch_output_is_identical_with_any_worker_count(tmp_path):
    """`ptp batch --workers 1` and `--workers 2` write the same values, row for row after sorting."""
    from conftest import ROOT, TABLE6

    bad = ROOT / "tests" / "data" / "bad"
    inputs = [TABLE6, bad / "good_paper6.csv", bad / "tab_separated.csv", bad / "bom_semicolon_crlf.csv"]
    tables = []
    for workers in ("1", "2"):
        out = tmp_path / f"w{workers}"
        proc = subprocess.run(
            [sys.executable, "-m", "ptp_tui", "batch", *map(str, inputs), "-r", "paper6", "-m", "proposed",
             "-m", "reference", "--rate", "200", "--out", str(out), "--workers", workers],
            capture_output=True, text=True, timeout=300,
        )
        assert proc.returncode == 0, proc.stderr
        tables.append({
            name: pl.read_parquet(out / f"{name}*.parquet").sort(keys)
            for name, keys in (("segments", ["source", "method", "segment", "joint"]),
                               ("samples", ["source", "method", "t", "joint"]))
        })
    for name in ("segments", "samples"):
        assert tables[0][name].height > 0 and tables[0][name].equals(tables[1][name]), name
