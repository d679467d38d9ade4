"""The compiled search's open list (a bucket queue, ``search_kernel._push`` / ``_pop``) gives its
nodes in the order of the Python search's heap: by key ``(b, sub)``, then first in first out —
whatever the order of the pushes and pops, and with the runs it frees taken again by other
buckets (where a stale hint to a run that went would misplace a node)."""

import heapq

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("numba")
from comcore.planning import search_kernel as sk  # noqa: E402

# A push (its key: bucket, sub) or a pop (None); the pops of an empty list are skipped.
ops = st.lists(
    st.one_of(st.none(), st.tuples(st.integers(0, 12), st.integers(-3, 6))),
    min_size=1,
    max_size=300,
)


def _queue(n):  # type: ignore[no-untyped-def]
    buckets = np.empty(64, np.int64)
    hints = np.empty(64, np.int64)
    runs = np.empty((n + 1, 4), np.int64)
    nodes = np.zeros((n + 1, sk._NODE_COLUMNS), np.int32)  # (as the search's)
    state = np.zeros(sk._STATE_SIZE, np.int64)
    state[sk._CURSOR], state[sk._LAST_BUCKET], state[sk._FREE_RUN], state[sk._RUNS] = 0, -1, -1, 0
    return buckets, hints, runs, nodes, state


@settings(max_examples=300, deadline=None)
@given(ops)
def test_the_open_list_pops_in_key_then_push_order(sequence):
    buckets, hints, runs, nodes, state = _queue(len(sequence))
    reference: list[tuple[int, int, int]] = []
    popped, expected = [], []
    node = 0
    for op in sequence:
        if op is None:
            if not reference:
                continue
            expected.append(heapq.heappop(reference)[2])
            popped.append(int(sk._pop(buckets, hints, runs, nodes, state)))
        else:
            b, sub = op
            sk._push(buckets, hints, runs, nodes, state, b, sub, node)
            heapq.heappush(reference, (b, sub, node))
            node += 1
    while reference:  # (and the rest, emptied)
        expected.append(heapq.heappop(reference)[2])
        popped.append(int(sk._pop(buckets, hints, runs, nodes, state)))
    assert popped == expected
