"""Peaks searched chunk by chunk (verify.CHUNK samples scored at once) are the peaks of one search over all."""

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui import verify as verify_module
from ptp_tui.limits import segment_limits
from ptp_tui.planner import plan
from ptp_tui.robot import load_robot
from ptp_tui.verify import _chunks, verify


@pytest.fixture(scope="module")
def ur5e():
    return load_robot("ur5e")


@contextmanager
def chunk_size(size: int) -> Iterator[None]:
    """verify.CHUNK set to `size` for the duration (hypothesis runs many examples in one test call)."""
    old, verify_module.CHUNK = verify_module.CHUNK, size
    try:
        yield
    finally:
        verify_module.CHUNK = old


def reports_equal(a, b) -> bool:
    return all(np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True) for f in ("value", "limit", "utilisation", "time"))


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), chunk=st.sampled_from([1, 7, 300, 5000]))
def test_any_chunk_size_finds_the_same_report_bit_for_bit(ur5e, seed, chunk):
    rng = np.random.default_rng(seed)
    low, high = ur5e.position_limits
    wp = rng.uniform(np.maximum(low, -3.0), np.minimum(high, 3.0), (int(rng.integers(2, 7)), 6))
    limits = segment_limits(ur5e, wp, None, "coupled")
    traj = plan(wp, limits, ur5e.joint_names)
    whole = verify(traj, ur5e, limits)
    with chunk_size(chunk):
        chunked = verify(traj, ur5e, limits)
    assert reports_equal(whole, chunked)


@pytest.mark.parametrize(("starts", "size", "runs"), [
    ([0, 10, 20, 30], 50, [(0, 3)]),  # all in one
    ([0, 100, 101, 250, 260], 50, [(0, 1), (1, 2), (2, 3), (3, 4)]),  # a segment larger than a chunk stands alone
    ([0, 20, 40, 60, 80], 40, [(0, 2), (2, 4)]),
    ([0, 0, 5, 5, 5], 1, [(0, 1), (1, 2), (2, 4)]),  # empty segments go along with the next ones
])
def test_chunks_cover_every_segment_once_in_order(starts, size, runs):
    assert _chunks(np.array(starts), size) == runs
