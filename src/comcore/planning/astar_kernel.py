"""Phase 1's heading-aware A* (:mod:`.astar`), compiled (numba): the same search, step for step.

The same states (``(cell, heading)`` as ``(x + y · width) · 5 + heading``), the same order —
``f``, then the deeper, then the order of generation, moves forward, starboard, port — and
the same refusal of a state reached again at no lower cost, so the same path
(``tests/planning/test_astar.py`` compares the two on random grids). The cost and parent
tables are kept across the vessels of one grid and stamped per search instead of cleared.
"""

from __future__ import annotations

import threading

import numpy as np
from numba import njit

from comcore.planning.array_heap import grown, grown_rows, sift_down, sift_up
from comcore.planning.borrowed import borrowed

__all__ = ["Tables", "find_path", "find_paths"]

_DX = (0, 1, 0, -1)
_DY = (1, 0, -1, 0)
_FREE = 4


class Tables:
    """Per grid: land, and the cost, parent and stamp of every state (reused search after search)."""

    def __init__(self, land) -> None:  # type: ignore[no-untyped-def]
        """Search tables over ``land`` (a cell's flag at ``x + y · width``: kept, read only)."""
        self.land = land
        states = 5 * land.shape[0]
        self.g = np.zeros(states, np.int32)
        self.parent = np.full(states, -1, np.int32)
        self.stamp = np.zeros(states, np.int32)
        # One stamp per search (:meth:`take_marks`, under `lock`). The search lets go of Python's lock
        # (nogil), so two threads must not search in one set of tables at once: a search holds `lock`
        # (two solves on one grid in two threads of the caller's take turns), and phase 1 on threads
        # gives each thread tables of its own (:meth:`beside`).
        self._marks = 0
        self.lock = threading.Lock()

    def take_marks(self, n: int = 1) -> int:
        """The first of ``n`` stamps for searches of their own in these tables (the caller holds :attr:`lock`)."""
        self._marks += n
        return self._marks - n + 1

    @classmethod
    def of_grid(cls, width: int, height: int, obstacles) -> Tables:  # type: ignore[no-untyped-def]
        """Tables for a ``width`` × ``height`` grid with land at ``obstacles``."""
        land = np.zeros(width * height, np.bool_)
        for x, y in obstacles:
            if 0 <= x < width and 0 <= y < height:
                land[x + y * width] = True
        return cls(land)

    @classmethod
    def beside(cls, other: Tables) -> Tables:
        """Tables of the same grid as ``other`` (its land shared, read only) for another thread."""
        return cls(other.land)


# find_path's counters, kept in a small array across the runs of its loop (_run).
_SIZE, _COUNTER, _FOUND = 0, 1, 2
_NEED_ROOM, _NONE = -1, -2  # (_FOUND: the goal's state, or one of these)


@njit(cache=True, nogil=True)
def find_path(land, g_of, parent, stamp, mark, width, height, sx, sy, heading, gx, gy):  # type: ignore[no-untyped-def]
    """The cells of the path as rows ``(x, y)`` (``(0, 2)``: no path). ``mark`` is this search's stamp:
    a state's cost and parent count only where ``stamp`` holds it.

    The loop is :func:`_run`, which reassigns no array (numba counts the references of an array
    variable reassigned in a loop at every turn of it, and of every array a helper receives at
    every call): it stops when the heap or the states are full, and they are grown here."""
    start = (sx + sy * width) * 5 + (_FREE if heading < 0 else heading)
    stamp[start] = mark
    g_of[start] = 0
    parent[start] = -1
    # The heap: (f, -g, order of generation); the state of each generated entry by its order.
    hf, hg, hc = np.empty(1024, np.int64), np.empty(1024, np.int64), np.empty(1024, np.int64)
    state_of = np.empty(1024, np.int64)
    hf[0], hg[0], hc[0], state_of[0] = abs(gx - sx) + abs(gy - sy), 0, 0, start
    counters = np.zeros(3, np.int64)
    counters[_SIZE] = 1
    while True:
        _run(land, g_of, parent, stamp, mark, width, height, gx, gy, hf, hg, hc, state_of, counters)
        state = counters[_FOUND]
        if state == _NONE:
            return np.empty((0, 2), np.int64)
        if state >= 0:
            break
        if counters[_COUNTER] + 4 >= state_of.shape[0]:
            state_of = grown(state_of)
        if counters[_SIZE] + 4 > hf.shape[0]:
            hf, hg, hc = grown(hf), grown(hg), grown(hc)
    n, k = 1, state
    while parent[k] >= 0 and n <= parent.shape[0]:  # (a path visits a state once: bounded all the same)
        n += 1
        k = parent[k]
    out = np.empty((n, 2), np.int64)
    k = state
    for i in range(n - 1, -1, -1):
        out[i, 0], out[i, 1] = (k // 5) % width, (k // 5) // width
        k = parent[k]
    return out


@njit(cache=True, nogil=True)
def find_paths(land, g_of, parent, stamp, mark0, width, height, fleet):  # type: ignore[no-untyped-def]
    """:func:`find_path` for each vessel ``k`` in turn — row ``k`` of ``fleet`` her start, heading (-1:
    none) and goal ``(sx, sy, heading, gx, gy)``, her stamp ``mark0 + k``; a start on the goal: the one
    cell — in one call: ``(cells, offsets, failed)``, vessel ``k``'s rows ``offsets[k]:offsets[k + 1]`` of
    ``cells``; ``failed`` the first vessel with no path (``-1``: none), where the searches stop (the
    vessels after it have no rows). Phase 1 of a fleet whose searches are short: each one's call from
    Python cost about as much as the search (:func:`comcore.planning.astar.plan_all`)."""
    n = fleet.shape[0]
    offsets = np.zeros(n + 1, np.int64)
    least = 0  # (the fewest cells the paths can have: room for them and a quarter more, grown if short)
    for k in range(n):
        least += abs(fleet[k, 0] - fleet[k, 3]) + abs(fleet[k, 1] - fleet[k, 4]) + 1
    cells = np.empty((16 + least + least // 4, 2), np.int64)
    used = 0
    for k in range(n):
        sx, sy, heading, gx, gy = fleet[k, 0], fleet[k, 1], fleet[k, 2], fleet[k, 3], fleet[k, 4]
        if sx == gx and sy == gy:
            path = np.empty((1, 2), np.int64)
            path[0, 0], path[0, 1] = sx, sy
        else:
            path = find_path(land, g_of, parent, stamp, mark0 + k, width, height, sx, sy, heading, gx, gy)
            if path.shape[0] == 0:
                return cells[:used], offsets[: k + 1], k
        m = path.shape[0]
        if used + m > cells.shape[0]:
            cells = grown_rows(cells, used, used + m)
        cells[used : used + m] = path
        used += m
        offsets[k + 1] = used
    return cells[:used], offsets, -1


@njit(cache=True)
def _run(land, g_of, parent, stamp, mark, width, height, gx, gy, hf, hg, hc, state_of, counters):  # type: ignore[no-untyped-def]
    """The loop of :func:`find_path` on borrowed views (:mod:`.borrowed`: its caller holds the
    arrays), from ``counters`` and back into them: ``_FOUND`` the goal's state, ``_NONE`` (the heap
    is empty) or ``_NEED_ROOM`` (no room for one more expansion's four entries: checked before it)."""
    land, g_of, parent, stamp = borrowed(land), borrowed(g_of), borrowed(parent), borrowed(stamp)
    hf, hg, hc, state_of = borrowed(hf), borrowed(hg), borrowed(hc), borrowed(state_of)
    size, counter = counters[_SIZE], counters[_COUNTER]
    found = _NONE
    while size > 0:
        if counter + 4 >= state_of.shape[0] or size + 4 > hf.shape[0]:
            found = _NEED_ROOM
            break
        neg_g, state = hg[0], state_of[hc[0]]
        size -= 1
        if size > 0:
            sift_down(hf, hg, hc, size, hf[size], hg[size], hc[size])
        if -neg_g > g_of[state]:
            continue  # reached again at a lower cost since this entry was pushed: expanded then
        idx = state // 5
        x, y = idx % width, idx // width
        if x == gx and y == gy:
            found = state
            break
        g = -neg_g + 1
        h = state % 5
        for o in range(4 if h == _FREE else 3):
            nh = o if h == _FREE else (h if o == 0 else ((h + 1) % 4 if o == 1 else (h + 3) % 4))
            nx, ny = x + _DX[nh], y + _DY[nh]
            if nx < 0 or ny < 0 or nx >= width or ny >= height:
                continue
            nidx = nx + ny * width
            if land[nidx]:
                continue
            nstate = nidx * 5 + nh
            if stamp[nstate] == mark and g_of[nstate] <= g:
                continue
            stamp[nstate] = mark
            g_of[nstate] = g
            parent[nstate] = state
            counter += 1
            state_of[counter] = nstate
            sift_up(hf, hg, hc, size, g + abs(gx - nx) + abs(gy - ny), -g, counter)
            size += 1
    counters[_SIZE], counters[_COUNTER], counters[_FOUND] = size, counter, found
