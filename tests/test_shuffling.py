"""The fast shuffle is ``random.Random.shuffle``: the same order, the generator left in the same state."""

from __future__ import annotations

import random
from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from comcore import shuffling
from comcore.planning import compiled as compiled_switch
from comcore.traffic import random_scene

pytest.importorskip("numba")


@contextmanager
def compiled(on: bool):
    before, loaded = compiled_switch.ENABLED, compiled_switch._loaded
    compiled_switch.ENABLED = on
    compiled_switch.prefer()
    try:
        yield
    finally:
        compiled_switch.ENABLED = before
        compiled_switch.prefer(loaded)


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(0, 3000),
    seed=st.integers(0, 2**32),
    drawn=st.integers(0, 1500),
    as_array=st.booleans(),
)
@example(n=512, seed=0, drawn=0, as_array=False)  # (the shortest list the fast way takes)
@example(n=2049, seed=7, drawn=623, as_array=True)  # (a length just past a power of two: most words refused)
def test_the_fast_shuffle_is_pythons(n, seed, drawn, as_array):
    """Lengths either side of the fast way's shortest, generators part-way through a block of the
    twister's words (``drawn``), lists and arrays; then the next draws agree too."""
    ours, theirs = random.Random(seed), random.Random(seed)
    for r in (ours, theirs):
        r.getrandbits(drawn * 32 or 1)
    x = np.arange(n) if as_array else list(range(n))
    y = list(range(n))
    with compiled(True):
        shuffling.shuffle(ours, x)
    theirs.shuffle(y)
    assert list(x) == y
    assert ours.getstate() == theirs.getstate()
    assert ours.random() == theirs.random()


def test_the_words_running_short_are_drawn_again():
    """The compiled loop reports running out of words (-1) rather than reading past them, and the
    shuffle then draws more: still Python's order."""
    from comcore import shuffle_kernel

    order = np.arange(1000, dtype=np.int64)
    assert shuffle_kernel.fisher_yates(order, np.zeros(10, np.int64)) == -1
    ours, theirs = random.Random(3), random.Random(3)
    x, y = list(range(5000)), list(range(5000))
    want = shuffling._first_words
    try:
        shuffling._first_words = lambda n: 8  # (far too few: the loop runs out, then doubles them)
        with compiled(True):
            shuffling.shuffle(ours, x)
    finally:
        shuffling._first_words = want
    theirs.shuffle(y)
    assert x == y and ours.getstate() == theirs.getstate()


def test_a_random_scene_is_the_same_made_either_way():
    """A scene of 64 × 64 water cells (every shuffle long enough for the fast way) is the one pure
    Python makes."""
    with compiled(False):
        python = random_scene(2, width=64, height=64, vessels=40)
    with compiled(True):
        fast = random_scene(2, width=64, height=64, vessels=40)
    assert fast == python
    assert len(fast.vessels) == 40
