"""The quick checks of a whole plan (:mod:`.quick_checks`) compiled, in one pass: is it clean?

:func:`~comcore.planning.validate.validate_plan` asks :func:`plan_clean` first when the loops
run compiled (:mod:`.compiled`), whatever the plan's size: the numpy passes cost ~0.2 ms of
set-up, so small plans went to the plain loops, and those cost ~2 µs a cell (the paper's ten
vessels: 0.19 ms of a 4 ms solve). As with the numpy passes, ``True`` means checked clean;
anything else sends the caller to its loops, the one definition of a valid plan (a property
test holds the two together).

Only built when numba is installed (the ``fast`` extra).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from comcore.planning.search_kernel import heading_of

__all__ = ["plan_clean", "moves_clean"]


#: The bytes a key of :func:`plan_clean`'s conflict check may take in its tables of the last step at
#: which each cell was taken and each edge crossed each way (12 bytes a cell of the grid, whatever the
#: plans' length): 32, what a key costs the sort it does otherwise (its keys, and numpy's sorted copy,
#: of the cells and of the moves) — so the check's memory stays within the sort's, linear in the
#: plans. Measured (the check alone, in a solve): 100 vessels on 32 × 32 0.40 → 0.13 ms, 200 on
#: 64 × 64 2.6 → 0.34 ms, random 1000 on 256 × 256 22.5 → 4.4 ms (docs/bench.md, Session 34).
STAMP_ROOM = 32


@njit(cache=True)
def plan_clean(water, xs, ys, offsets, headings, holds, stay, room):  # type: ignore[no-untyped-def]
    """Whether the plans laid end to end in ``xs, ys`` (plan ``r`` at ``offsets[r]:offsets[r + 1]``,
    each at least one cell) keep to the water (``water[x, y]``, the grid's cells), keep the motion
    rule (SPEC §1: every step a move to a 4-neighbour or, with ``holds``, a hold; no move the
    reverse of the one before it, holds between them or not, nor of the initial heading
    ``headings[r]``, ``-1`` for none), and share no cell at a step and swap no cells between two
    steps (``stay``: a vessel on her goal from her arrival to the longest plan's end). A repeat is
    found in tables of the last step at which each cell and edge was used, step by step, where they
    take at most ``room`` bytes a key (:data:`STAMP_ROOM`; 0: never), else by sorting the keys: the
    same answer."""
    width, height = water.shape
    for i in range(xs.shape[0]):
        x, y = xs[i], ys[i]
        if x < 0 or y < 0 or x >= width or y >= height or not water[x, y]:
            return False
    n = offsets.shape[0] - 1
    longest = 0
    for r in range(n):
        lo, hi = offsets[r], offsets[r + 1]
        longest = max(longest, hi - lo)
        if not _moves_ok(xs, ys, lo, hi, headings[r], holds):
            return False
    # Each vessel-step's (step, cell), and each move's (step, edge): a repeat is a conflict (two
    # moves along one edge between the same steps are a swap, or two vessels in one cell before).
    cells = width * height
    keys = n * longest if stay else xs.shape[0]
    if 12 * cells <= room * keys:
        return _no_repeat(xs, ys, offsets, longest, width, cells, stay)
    taken = np.empty(n * longest if stay else xs.shape[0], np.int64)
    edges = np.empty(xs.shape[0], np.int64)
    m = e = 0
    for r in range(n):
        lo, hi = offsets[r], offsets[r + 1]
        for t in range(longest if stay else hi - lo):
            i = lo + min(t, hi - lo - 1)
            c = ys[i] * width + xs[i]
            taken[m] = t * cells + c
            m += 1
            if t < hi - lo - 1 and (xs[i + 1] != xs[i] or ys[i + 1] != ys[i]):
                d = ys[i + 1] * width + xs[i + 1]
                edges[e] = (t * cells + min(c, d)) * 2 + (xs[i + 1] == xs[i])  # (the edge: its lower cell, which way)
                e += 1
    for keys, k in ((taken, m), (edges, e)):
        ordered = np.sort(keys[:k])
        for j in range(1, k):
            if ordered[j] == ordered[j - 1]:
                return False
    return True


@njit(cache=True)
def _no_repeat(xs, ys, offsets, longest, width, cells, stay):  # type: ignore[no-untyped-def]
    """:func:`plan_clean`'s conflict check step by step, each cell and each edge (its lower cell, which
    way) stamped with the step it was last used at: whether no key of the sort's is made twice."""
    taken = np.zeros(cells, np.int32)
    edges = np.zeros(2 * cells, np.int32)
    for t in range(longest):
        stamp = t + 1
        for r in range(offsets.shape[0] - 1):
            lo, hi = offsets[r], offsets[r + 1]
            if t >= hi - lo and not stay:
                continue
            i = lo + min(t, hi - lo - 1)
            c = ys[i] * width + xs[i]
            if taken[c] == stamp:
                return False
            taken[c] = stamp
            if t < hi - lo - 1 and (xs[i + 1] != xs[i] or ys[i + 1] != ys[i]):
                d = ys[i + 1] * width + xs[i + 1]
                e = min(c, d) * 2 + (xs[i + 1] == xs[i])
                if edges[e] == stamp:
                    return False
                edges[e] = stamp
    return True


@njit(cache=True)
def moves_clean(xs, ys, heading):  # type: ignore[no-untyped-def]
    """Whether the one plan ``xs, ys`` keeps the motion rule with no hold allowed: every step a move
    to a 4-neighbour, none the reverse of the one before it nor of the initial heading ``heading``
    (``-1`` for none). :func:`~comcore.planning.validate.motion_kept` reads a plan's splice
    alone when this holds."""
    return _moves_ok(xs, ys, 0, xs.shape[0], heading, False)


@njit(cache=True, inline="always")
def _moves_ok(xs, ys, lo, hi, heading, holds):  # type: ignore[no-untyped-def]
    """The motion rule on the plan at ``lo:hi`` of ``xs, ys`` from ``heading`` (``-1``: none): every
    step a move to a 4-neighbour or, with ``holds``, a hold; no move the reverse of the one before
    it, holds between them or not, nor of the initial heading."""
    last = heading
    for i in range(lo + 1, hi):
        dx, dy = xs[i] - xs[i - 1], ys[i] - ys[i - 1]
        size = abs(dx) + abs(dy)
        if size > 1:
            return False
        if size == 0:
            if not holds:
                return False
            continue
        h = heading_of(dx, dy)
        if last >= 0 and (h - last) % 4 == 2:
            return False
        last = h
    return True
