"""The peak search's scoring (verify._use_by_joint) is _ratio's utilisation bit for bit, in any limit: zero, NaN,
infinite, the same on every segment or not, for values at rest (+-0), NaN and of any size."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui.verify import _ratio, _use_by_joint

SPECIAL = st.sampled_from([0.0, -0.0, np.nan, np.inf, -np.inf, 1e-300, 1e300, 5e-324])
NUMBER = st.one_of(SPECIAL, st.floats(-1e6, 1e6))


@settings(max_examples=200, deadline=None)
@given(data=st.data(), n_seg=st.integers(1, 5), n_j=st.integers(1, 4), same=st.booleans())
def test_scores_are_ratio_of_each_sample_against_its_segments_limit(data, n_seg, n_j, same):
    counts = np.array(data.draw(st.lists(st.integers(0, 6), min_size=n_seg, max_size=n_seg)))
    cells = int(counts.sum()) * n_j
    x = np.array(data.draw(st.lists(NUMBER, min_size=cells, max_size=cells)), float).reshape(-1, n_j)
    rows = 1 if same else n_seg
    limit = np.array(data.draw(st.lists(NUMBER, min_size=rows * n_j, max_size=rows * n_j)), float).reshape(rows, n_j)
    limit = np.broadcast_to(limit, (n_seg, n_j))
    expected = _ratio(x, np.repeat(limit, counts, axis=0))[2].T
    found = _use_by_joint(x, limit, counts)
    assert found.flags.c_contiguous and found.shape == (n_j, counts.sum())
    np.testing.assert_array_equal(found, expected)
    assert np.array_equal(np.signbit(found), np.signbit(expected))
