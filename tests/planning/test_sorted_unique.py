"""``array_heap.sorted_unique`` (the radix sort that gives a last resort's cell-steps) answers as
``np.unique`` does, whatever the values' size (one pass or several, digits of every width) and
their repeats; the values it is given stay as they were."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

pytest.importorskip("numba")
from comcore.planning.array_heap import sorted_unique  # noqa: E402

values = st.one_of(
    st.lists(st.integers(0, 40), max_size=200),  # many repeats, one pass
    st.lists(st.integers(0, 2**26), max_size=200),  # two passes of 13 bits (a 256 × 256 crowd's cell-steps)
    st.lists(st.integers(0, 2**62), max_size=200),  # five passes
)


@settings(max_examples=300, deadline=None)
@given(values)
@example([])
@example([0, 0, 0])
@example([1 << 13, (1 << 13) - 1, 1 << 13])  # a carry into the second digit
def test_sorted_unique_is_np_unique(xs):
    a = np.array(xs, np.int64)
    before = a.copy()
    out = sorted_unique(a)
    assert out.dtype == np.int64
    assert out.tolist() == np.unique(a).tolist()
    assert (a == before).all()


def test_sorted_unique_of_a_closed_set_sized_input():
    rng = np.random.default_rng(7)
    a = rng.integers(0, 600 * 256 * 256, 200_000)
    assert (sorted_unique(a) == np.unique(a)).all()
