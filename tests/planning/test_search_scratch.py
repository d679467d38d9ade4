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
    rng = np.random.default_rng(seed)
    nodes = rng.integers(-(2**31), 2**31, size=(rows, 10), dtype=np.int32)  # (as no_scratch's: int32)
    return nodes, rng.integers(-(2**31), 2**31, size=rows, dtype=np.int32)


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
        nodes, chain = search_kernel.search(*call, big)[-1]
        assert np.shares_memory(nodes, big[0]) and np.shares_memory(chain, big[1])
