"""The arrays noted beside the paths the compiled searches make (planning/path_arrays.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.model.solution import Splice
from comcore.planning import path_arrays
from comcore.planning.path_arrays import flat_arrays, kept, note, note_splice, xy_arrays

from .strategies import walks


def _noted_arrays(path):
    xs, ys = np.array([c[0] for c in path], np.int64), np.array([c[1] for c in path], np.int64)
    return xs, ys


def test_a_note_is_kept_only_while_a_solve_runs_and_answers_for_that_very_path():
    path = ((0, 0), (1, 0), (1, 1))
    xs, ys = _noted_arrays(path)
    note(path, xs, ys)  # (no solve under way: not kept)
    assert xy_arrays(path)[0] is not xs
    with kept():
        with kept():  # (nested: one set of notes)
            note(path, xs, ys)
        got = xy_arrays(path)
        assert got[0] is xs and got[1] is ys
        twin = tuple(list(path))  # equal, another object: laid out anew, to the same cells
        assert twin == path and twin is not path
        other = xy_arrays(twin)
        assert other[0] is not xs and other[0].tolist() == [0, 1, 1] and other[1].tolist() == [0, 0, 1]
    assert not path_arrays._notes and path_arrays._cells == 0  # emptied when the outermost block ends
    assert xy_arrays(path)[0] is not xs


def test_the_notes_are_bounded_the_oldest_dropped_first(monkeypatch):
    monkeypatch.setattr(path_arrays, "MOST_CELLS", 10)
    paths = [tuple((k, y) for y in range(4)) for k in range(4)]
    arrays = [_noted_arrays(p) for p in paths]
    with kept():
        for p, (xs, ys) in zip(paths, arrays, strict=True):
            note(p, xs, ys)
        assert [xy_arrays(p)[0] is a[0] for p, a in zip(paths, arrays, strict=True)] == [False, False, True, True]
        assert path_arrays._cells == 8
        note(paths[3], *arrays[3])  # (noted again: counted once)
        assert path_arrays._cells == 8 and len(path_arrays._notes) == 2
        long = tuple((0, y) for y in range(30))
        note(long, *_noted_arrays(long))  # longer than the bound alone: kept, the others dropped
        assert list(path_arrays._notes) == [id(long)] and path_arrays._cells == 30


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(walks(12), st.booleans()), max_size=6))
def test_paths_laid_end_to_end_are_the_same_noted_or_not(paths_and_noted):
    """Some paths noted, some not (fewer or more than half: both ways of laying them out)."""
    paths = [p for p, _ in paths_and_noted]
    plain = [c for p in paths for c in p]
    with kept():
        for p, noted in paths_and_noted:
            if noted:
                note(p, *_noted_arrays(p))
        xs, ys = flat_arrays(paths)
    assert xs.dtype == ys.dtype == np.int64
    assert (xs.tolist(), ys.tolist()) == ([x for x, _ in plain], [y for _, y in plain])


@pytest.mark.parametrize("spliced_from", [0, 10**9], ids=["spliced", "laid-out"])
@settings(max_examples=200, deadline=None)
@given(walks(12), st.integers(0, 13), st.integers(0, 4), walks(4), st.booleans())
def test_a_spliced_plan_is_noted_from_the_plan_it_changes(spliced_from, before, start, length, inserted, noted):
    """Only if the plan it changes is noted; its arrays are its own cells either way — spliced from
    the arrays before, or laid out whole (a short plan: ``SPLICED_FROM``)."""
    start = min(start, len(before))
    splice = Splice("v", start, before[start : start + length], inserted)
    after = splice.apply(before)
    saved, path_arrays.SPLICED_FROM = path_arrays.SPLICED_FROM, spliced_from
    try:
        with kept():
            if noted:
                note(before, *_noted_arrays(before))
            note_splice(before, start, start + len(splice.removed), inserted, after)
            got = path_arrays._noted(after)
            assert (got is not None) == noted
            xs, ys = xy_arrays(after)
    finally:
        path_arrays.SPLICED_FROM = saved
    assert (xs.tolist(), ys.tolist()) == ([x for x, _ in after], [y for _, y in after])


def test_a_replaced_plan_is_forgotten_and_only_that_one():
    path, other = ((0, 0), (1, 0)), ((5, 5), (5, 6), (5, 7))
    twin = tuple(list(path))
    with kept():
        note(path, *_noted_arrays(path))
        note(other, *_noted_arrays(other))
        path_arrays.forget(twin)  # (an equal plan, another object: not it)
        assert path_arrays._noted(path) is not None
        path_arrays.forget(path)
        assert path_arrays._noted(path) is None and path_arrays._noted(other) is not None
        assert path_arrays._cells == len(other)
