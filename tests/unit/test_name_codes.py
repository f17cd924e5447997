"""The name columns of the tables (results.names_at, tiled_names) hold, row by row, the name a Python list gives."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from ptp_tui.results import NAME, names_at, tiled_names

NAMES = st.lists(st.text(min_size=1, max_size=6), min_size=1, max_size=7, unique=True).map(tuple)


@given(names=NAMES, data=st.data())
def test_names_at_index_and_null_at_minus_one(names, data) -> None:
    index = data.draw(st.lists(st.integers(-1, len(names) - 1), max_size=40))
    column = names_at(names, np.array(index, dtype=np.int64))
    assert column.dtype == NAME
    assert column.to_list() == [None if k < 0 else names[k] for k in index]


@given(names=NAMES, times=st.integers(0, 30))
def test_tiled_names_repeat_the_names_in_order(names, times) -> None:
    column = tiled_names(names, times)
    assert column.dtype == NAME and column.to_list() == list(names) * times
