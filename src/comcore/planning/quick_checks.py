"""Quick passes over a whole plan with numpy: is it clean? (Listing what is wrong is not theirs.)

:func:`~comcore.planning.validate.validate_plan` and
:func:`~comcore.planning.conflicts.has_conflict` ask these first on large plans: a plan without
fault is the common case (the solver validates every plan it returns), and then nothing needs
listing. A pass answers ``True`` only when it has checked that nothing is wrong; on anything
else the caller runs its plain, detailed loops, which stay the one definition of a valid plan
(property tests hold the two together).

The plans are laid end to end (:func:`flat`): ``xs``, ``ys``, and vessel ``r``'s cells at
``offsets[r]:offsets[r + 1]``. numpy is imported with this module, so only large plans load it.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from itertools import accumulate

import numpy as np

from comcore.model.conflict import Path
from comcore.model.grid import Grid
from comcore.planning.path_arrays import flat_arrays

__all__ = ["flat", "water_of", "cells_ok", "moves_ok", "any_conflict"]


def flat(paths: Sequence[Path]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(xs, ys, offsets)`` of ``paths`` laid end to end (contiguous int64: what the compiled
    loops read too)."""
    if len(paths) < 256:  # (numpy's calls cost more than the Python sum for a small fleet: 10 plans 17 → 4.5 µs)
        offsets = np.array([0, *accumulate(map(len, paths))], np.int64)
    else:
        offsets = np.zeros(len(paths) + 1, np.int64)
        np.cumsum(np.fromiter(map(len, paths), np.int64, len(paths)), out=offsets[1:])
    xs, ys = flat_arrays(paths)  # (the arrays a compiled search noted with its paths, if it did)
    return xs, ys, offsets


@lru_cache(maxsize=8)
def water_of(grid: Grid) -> np.ndarray:
    """The grid's water cells as booleans indexed ``[x, y]``."""
    water = np.ones((grid.width, grid.height), np.bool_)
    for x, y in grid.obstacles:
        if 0 <= x < grid.width and 0 <= y < grid.height:
            water[x, y] = False
    return water


def cells_ok(grid: Grid, xs: np.ndarray, ys: np.ndarray) -> bool:
    """Every cell on the grid and on water."""
    if not len(xs):
        return True
    if xs.min() < 0 or ys.min() < 0 or xs.max() >= grid.width or ys.max() >= grid.height:
        return False
    return not grid.obstacles or bool(water_of(grid)[xs, ys].all())


def moves_ok(xs: np.ndarray, ys: np.ndarray, offsets: np.ndarray, headings: np.ndarray, *, holds: bool) -> bool:
    """The motion rule (SPEC §1): every step a move to a 4-neighbour (or, with ``holds``, a hold),
    and no move the reverse of the one before it (holds between them or not), nor of the vessel's
    initial heading (``headings[r]``, ``-1`` for none)."""
    dx, dy = np.diff(xs), np.diff(ys)
    within = np.ones(len(dx), np.bool_)
    within[offsets[1:-1] - 1] = False  # (the step from one plan's last cell to the next plan's first)
    size = np.abs(dx) + np.abs(dy)
    if (within & (size > 1)).any():
        return False
    if not holds and (within & (size == 0)).any():
        return False
    at = np.flatnonzero(within & (size == 1))  # the moves: from flat cell `at` to `at + 1`
    heading = np.where(dy[at] == 1, 0, np.where(dx[at] == 1, 1, np.where(dy[at] == -1, 2, 3)))
    vessel = np.searchsorted(offsets, at, "right") - 1
    same = vessel[1:] == vessel[:-1]
    if (same & ((heading[1:] - heading[:-1]) % 4 == 2)).any():
        return False
    first = np.ones(len(at), np.bool_)
    first[1:] = ~same  # each vessel's first move, against her initial heading
    initial = headings[vessel[first]]
    return not ((initial >= 0) & ((heading[first] - initial) % 4 == 2)).any()


def any_conflict(xs: np.ndarray, ys: np.ndarray, offsets: np.ndarray, stay: bool) -> bool:
    """Whether two plans share a cell at a step, or swap cells between two steps (``stay``: a
    vessel occupies her goal from her arrival to the last arrival of all, and beyond)."""
    lengths = np.diff(offsets)
    if not len(lengths):
        return False
    if stay:  # every vessel at every step up to the longest plan (moored on her goal after her own)
        horizon = int(lengths.max())
        vessel = np.repeat(np.arange(len(lengths)), horizon)
        t = np.tile(np.arange(horizon), len(lengths))
        index = offsets[:-1][vessel] + np.minimum(t, lengths[vessel] - 1)
        xs, ys = xs[index], ys[index]
    else:
        t = np.arange(len(xs)) - np.repeat(offsets[:-1], lengths)
    x0, y0 = xs.min(), ys.min()
    span_y = int(ys.max() - y0) + 1
    n_cells = (int(xs.max() - x0) + 1) * span_y
    cell = (xs - x0) * span_y + (ys - y0)
    if n_cells * n_cells * (int(t.max()) + 1) >= 2**62:  # too wide to encode: the caller's plain loops
        raise OverflowError("plans too wide to encode")
    taken = np.sort(t * n_cells + cell)
    if (taken[1:] == taken[:-1]).any():
        return True
    # Two moves along one edge between the same steps: opposite ways, a swap — the same way, both
    # vessels would have been in one cell at the first step, which the test above has ruled out.
    a, b = cell[:-1], cell[1:]
    moving = (t[1:] == t[:-1] + 1) & (a != b)  # (a step within one plan, not a hold)
    tm, a, b = t[:-1][moving], a[moving], b[moving]
    edges = np.sort((tm * n_cells + np.minimum(a, b)) * n_cells + np.maximum(a, b))
    return bool((edges[1:] == edges[:-1]).any())
