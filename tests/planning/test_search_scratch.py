"""The compiled search works in the node arrays of the search before it (``scratch``): whatever
they hold, it answers as with fresh ones, and it keeps using them rather than making new ones."""

import copy

import numpy as np
import pytest

from comcore.model import AtGoal
from comcore.planning import compiled as compiled_switch
from comcore.planning.solver import solve
from comcore.traffic import transit_scene

pytest.importorskip("numba")
from comcore.planning import search_kernel  # noqa: E402


@pytest.fixture(scope="module")
def searches():
    """The kernel calls of two crowded solves (their arguments copied as they were, without the
    scratch), with their answers."""
    calls, answers, search = [], [], search_kernel.search

    def recording(*call):
        found = search(*call)
        calls.append(copy.deepcopy(call[:-1]))
        answers.append(_answer(found))
        return found

    before, loaded = compiled_switch.ENABLED, compiled_switch._loaded
    compiled_switch.ENABLED = True
    compiled_switch.prefer()
    search_kernel.search = recording
    try:
        for seed in range(2):
            solve(transit_scene(seed, width=40, height=40, vessels=60, land=0.2, at_goal=AtGoal.STAY))
    finally:
        search_kernel.search = search
        compiled_switch.ENABLED = before
        compiled_switch.prefer(loaded)
    return calls, answers


def _answer(found):
    status, xs, ys, breaches, expansions, _ = found
    return int(status), xs.tolist(), ys.tolist(), int(breaches), int(expansions)


def _garbage(rows, seed):
    """Node arrays holding anything (the bits and their tag are a search's own: fresh ones)."""
    rng = np.random.default_rng(seed)
    nodes = rng.integers(-(2**31), 2**31, size=(rows, 10), dtype=np.int32)  # (as no_scratch's: int32)
    return nodes, rng.integers(-(2**31), 2**31, size=rows, dtype=np.int32), *search_kernel.no_scratch()[2:]


def test_a_search_answers_the_same_in_any_scratch(searches):
    calls, answers = searches
    assert len(calls) > 20
    grew = 0
    scratch = search_kernel.no_scratch()
    for k, (call, answer) in enumerate(zip(calls, answers, strict=True)):
        assert _answer(search_kernel.search(*call, search_kernel.no_scratch())) == answer
        assert _answer(search_kernel.search(*call, _garbage(4096, k))) == answer
        assert _answer(search_kernel.search(*call, _garbage(7, k))) == answer  # (too small: made anew)
        found = search_kernel.search(*call, scratch)  # (the one before's, as the planner gives it)
        assert _answer(found) == answer
        scratch = found[-1]
        grew = max(grew, scratch[0].shape[0])
    assert grew > 1024  # (a search outgrew the first arrays: else the grown ones were never passed on)


def test_a_search_keeps_working_in_the_arrays_it_is_given(searches):
    calls, _ = searches
    big = _garbage(1 << 18, 0)
    for call in calls:
        nodes, chain, *_ = search_kernel.search(*call, big)[-1]
        assert np.shares_memory(nodes, big[0]) and np.shares_memory(chain, big[1])


def test_the_bits_kept_from_search_to_search_read_as_empty_under_a_new_tag():
    """A search's bits carry its tag: a byte of another tag reads as empty and is taken over whole;
    when the tags start again, the bytes of the searches before are cleared."""
    bit, set_bit, tagged, tags_in_turn = (
        search_kernel._bit,
        search_kernel._set_bit,
        search_kernel._tagged,
        search_kernel._TAGS,
    )
    dense, pushed, tags = search_kernel.no_scratch()[2:]
    dense, pushed, tag = tagged(dense, pushed, tags, 64)  # (too small: fresh ones)
    assert (tag, dense.shape[0], pushed.shape[0], tags[0]) == (1, 64, 64, 1)
    first = dense
    set_bit(dense, 8 * 5 + 2, np.uint8(tag))  # (cell-step 5, course 2)
    set_bit(pushed, 8 * 9 + 4, np.uint8(tag))
    assert bit(dense, 8 * 5 + 2, np.uint8(1)) and not bit(dense, 8 * 5 + 1, np.uint8(1))
    dense, pushed, tag = tagged(dense, pushed, tags, 64)
    assert tag == 2 and dense is first
    assert not bit(dense, 8 * 5 + 2, np.uint8(2))  # (search 1's byte: empty to search 2)
    set_bit(dense, 8 * 5 + 3, np.uint8(2))
    assert bit(dense, 8 * 5 + 3, np.uint8(2)) and not bit(dense, 8 * 5 + 2, np.uint8(2))
    set_bit(dense, 8 * 6 + 0, np.uint8(1))  # (left with tag 1 until the tags start again)
    for want in range(3, tags_in_turn + 1):
        dense, pushed, tag = tagged(dense, pushed, tags, 64)
        assert tag == want
        assert bit(dense, 8 * 6 + 0, np.uint8(1)) and bit(pushed, 8 * 9 + 4, np.uint8(1))  # (kept as they were)
    dense, pushed, tag = tagged(dense, pushed, tags, 64)
    assert tag == 1 and tags[0] == 1 and dense is first
    assert not dense.any() and not pushed.any()  # (cleared: search 1's bytes would read as set)
