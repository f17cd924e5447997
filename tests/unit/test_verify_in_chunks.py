"""Verification chunk by chunk of whole segments (verify_chunks) gives the report of one pass over the whole motion."""

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui import verify_chunks
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits
from ptp_tui.pipeline import plan_robot
from ptp_tui.robot import load_robot
from ptp_tui.verify import EDGE, PER_PHASE, RATE, _sample_peaks, _torque_limit, check_times, joint_torques, verify
from ptp_tui.verify_chunks import chunks


@pytest.fixture(scope="module")
def bots():
    return {name: load_robot(name) for name in ("ur5e", "paper6")}


@contextmanager
def chunk_times(size: int) -> Iterator[None]:
    """verify_chunks.CHUNK_TIMES set to `size` for the duration (hypothesis runs many examples in one call)."""
    old, verify_chunks.CHUNK_TIMES = verify_chunks.CHUNK_TIMES, size
    try:
        yield
    finally:
        verify_chunks.CHUNK_TIMES = old


def whole_peaks(traj, robot, limits, rate, times):
    """The worst samples as verification found them before chunks: every check time at once."""
    n = max(traj.n_segments, 1)
    lim = limits.per_segment(traj.n_segments, len(traj.joint_names))
    t = check_times(traj, (RATE, rate), times=times)
    state = traj.evaluate(t)
    samples = {"velocity": (state.qd, lim.velocity), "acceleration": (state.qdd, lim.acceleration),
               "jerk": (state.qddd, lim.jerk)}
    rated = _torque_limit(robot, "rated_torque")
    if rated is not None:
        samples["torque"] = (joint_torques(robot, state), np.broadcast_to(rated, (n, rated.size)))
    return t, _sample_peaks(state.q, robot.position_limits, samples, t, traj.segment_at(t), n)


def random_plan(robot, seed: int, method: str):
    rng = np.random.default_rng(seed)
    low, high = robot.position_limits
    wp = rng.uniform(np.maximum(low, -3.0), np.minimum(high, 3.0), (int(rng.integers(2, 9)), 6))
    return plan_robot(robot, wp, method, accel="coupled" if robot.has_dynamics else "paper")


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), size=st.sampled_from([1, 50, 700, 5000]),
       method=st.sampled_from(["proposed", "reference", "continuous"]), name=st.sampled_from(["ur5e", "paper6"]),
       rate=st.sampled_from([0.0, 333.0, 2500.0]), extra=st.booleans())
def test_chunked_report_is_the_whole_pass_bit_for_bit(bots, seed, size, method, name, rate, extra):
    robot = bots[name]
    traj = random_plan(robot, seed, method)
    limits = segment_limits(robot, traj.waypoints, None, "coupled" if robot.has_dynamics else "paper")
    times = np.random.default_rng(seed).uniform(-1.0, traj.total_time + 1.0, 40) if extra else None
    t, whole = whole_peaks(traj, robot, limits, rate, times)
    with chunk_times(size):
        parts = list(chunks(traj, (RATE, rate), PER_PHASE, EDGE, times))
        report = verify(traj, robot, limits, rate, times=times)
    with chunk_times(10**12):
        one = verify(traj, robot, limits, rate, times=times)  # continuity and waypoints too, in one run
    for field in ("value", "limit", "utilisation", "time"):
        assert np.array_equal(getattr(report, field), getattr(one, field), equal_nan=True), field
    assert report.quantities == one.quantities and report.n_samples == one.n_samples
    assert np.array_equal(np.concatenate([c.times for c in parts]), t)  # the same times, none twice
    assert [c.first for c in parts[1:]] == [c.end for c in parts[:-1]] and parts[-1].end == max(traj.n_segments, 1)
    assert report.n_samples == t.size
    for name, found in whole.items():
        for i, field in enumerate(("value", "limit", "utilisation", "time")):
            assert np.array_equal(getattr(report, field)[report.row(name)], found[i], equal_nan=True), (name, field)


def test_a_tiny_chunk_makes_one_chunk_per_segment_and_the_same_findings(bots):
    robot = bots["ur5e"]
    traj = random_plan(robot, 7, "proposed")
    limits = segment_limits(robot, traj.waypoints, None, "coupled")
    whole = verify(traj, robot, limits)
    with chunk_times(1):
        assert len(list(chunks(traj, (RATE,), PER_PHASE, EDGE))) == traj.n_segments
        chunked = verify(traj, robot, limits)
    assert chunked.violations() == whole.violations() and chunked.peaks() == whole.peaks()


def test_one_segment_too_long_to_check_is_one_error_naming_it(bots):
    robot = bots["paper6"]
    traj = plan_robot(robot, np.array([[0.0] * 6, [0.1] * 6, [0.2] * 6]))
    limits = segment_limits(robot, traj.waypoints, None, "paper")
    with pytest.raises(PtpError, match=r"segment 1 alone .* sample rows to check, more than 3e\+07"):
        verify(traj, robot, limits, rate=1e9)
