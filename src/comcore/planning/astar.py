"""Phase 1: an optimal heading-aware path per vessel (SPEC §2).

A* over states ``(cell, heading)``; from heading ``h`` a vessel moves forward, to
port or to starboard, never back into the cell it came from. Unit cost per move,
Manhattan heuristic (consistent, so the first expansion of a state is optimal).

Ties are broken deterministically: lower ``f`` first, then the deeper node
(higher ``g``: it heads for the goal instead of widening the frontier), then the
order of generation, with moves tried forward, starboard, port. The search is
bounded by the number of states, ``5 · width · height``.

>>> from comcore.model import Grid, Vessel, Heading
>>> HeadingAStar().find_path(Grid(7, 7), Vessel("red", (0, 3), (6, 3), Heading.E))
((0, 3), (1, 3), (2, 3), (3, 3), (4, 3), (5, 3), (6, 3))
"""

from __future__ import annotations

import os
import threading
import time
from functools import lru_cache
from heapq import heappop, heappush
from itertools import islice
from typing import Protocol

from comcore.errors import InputError, NoPathError
from comcore.model.conflict import Path
from comcore.model.geometry import DELTAS
from comcore.model.grid import Grid
from comcore.model.vessel import Vessel
from comcore.planning import compiled, path_arrays

__all__ = ["PathFinder", "HeadingAStar", "plan_all"]

_FREE = 4  # the heading slot of a start state with no heading: every move allowed
# Moves from each heading: forward, starboard, port (never the reciprocal).
_MOVES = tuple((h, (h + 1) % 4, (h + 3) % 4) for h in range(4)) + ((0, 1, 2, 3),)


class PathFinder(Protocol):
    """Anything that finds one vessel's path on a grid; raises :class:`NoPathError`."""

    def find_path(self, grid: Grid, vessel: Vessel) -> Path: ...


class HeadingAStar:
    """The default phase-1 planner."""

    def find_path(self, grid: Grid, vessel: Vessel, tables=None) -> Path:  # type: ignore[no-untyped-def]
        """``vessel``'s path; compiled, searched in ``tables`` if given (a thread's own: :func:`plan_all`)."""
        width, height = grid.width, grid.height
        blocked = _blocked(grid)
        sx, sy = vessel.start
        gx, gy = vessel.goal
        if vessel.start == vessel.goal:
            return (vessel.start,)
        if compiled.on():  # the same search, step for step (astar_kernel)
            return self._compiled(grid, vessel, tables)
        start = (sx + sy * width) * 5 + (_FREE if vessel.heading is None else int(vessel.heading))
        g_score = {start: 0}
        parent: dict[int, int] = {}
        # Entries (f, -g, order of generation, state, x, y): the order is unique, so the cell rides
        # along without ever being compared (no divmod per expansion).
        heap = [(abs(gx - sx) + abs(gy - sy), 0, 0, start, sx, sy)]
        counter = 0
        while heap:
            _, neg_g, _, state, x, y = heappop(heap)
            if -neg_g > g_score[state]:
                continue  # reached again at a lower cost since this entry was pushed: expanded then
            if x == gx and y == gy:
                return _reconstruct(state, parent, width)
            g = -neg_g + 1
            for nh in _MOVES[state % 5]:
                dx, dy = DELTAS[nh]
                nx, ny = x + dx, y + dy
                if not (0 <= nx < width and 0 <= ny < height):
                    continue
                nidx = nx + ny * width
                if nidx in blocked:
                    continue
                nstate = nidx * 5 + nh
                # A state expanded already has its least cost (consistent heuristic): never pushed again.
                if g_score.get(nstate, g + 1) <= g:
                    continue
                g_score[nstate] = g
                parent[nstate] = state
                counter += 1
                heappush(heap, (g + abs(gx - nx) + abs(gy - ny), -g, counter, nstate, nx, ny))
        raise _no_path(vessel)

    @staticmethod
    def _compiled(grid: Grid, vessel: Vessel, tables=None) -> Path:  # type: ignore[no-untyped-def]
        """The compiled search, in ``tables`` (a thread's own: :func:`plan_all`) or the grid's."""
        astar_kernel = compiled.loops().astar_kernel  # (numba: imported on the first search)
        tables = tables or _tables(grid)
        (sx, sy), (gx, gy) = vessel.start, vessel.goal
        heading = -1 if vessel.heading is None else int(vessel.heading)
        with tables.lock:  # (the search lets go of Python's lock: one search at a time in these tables)
            cells = astar_kernel.find_path(
                tables.land, tables.g, tables.parent, tables.stamp, tables.take_marks(),
                grid.width, grid.height, sx, sy, heading, gx, gy,
            )  # fmt: skip
        if not len(cells):
            raise _no_path(vessel)
        path = tuple(zip(*cells.T.tolist(), strict=True))  # (cells as tuples: zip makes them in C)
        path_arrays.note(path, cells[:, 0].copy(), cells[:, 1].copy())  # (read again by the watch and the index)
        return path


def _no_path(vessel: Vessel) -> NoPathError:
    return NoPathError(
        vessel.id,
        f"no path from {list(vessel.start)} to {list(vessel.goal)}"
        + ("" if vessel.heading is None else f" starting on heading {vessel.heading.name}"),
    )


@lru_cache(maxsize=4)
def _tables(grid: Grid):  # type: ignore[no-untyped-def]
    """The compiled search's tables for ``grid`` (kept for the vessels after the first)."""
    from comcore.planning.astar_kernel import Tables

    return Tables.of_grid(grid.width, grid.height, grid.obstacles)


@lru_cache(maxsize=8)
def _blocked(grid: Grid) -> frozenset[int]:
    """The grid's land as cell indices ``x + y · width``, once per grid (not once per vessel)."""
    return frozenset(x + y * grid.width for x, y in grid.obstacles)


def _reconstruct(state: int, parent: dict[int, int], width: int) -> Path:
    cells = []
    while True:
        y, x = divmod(state // 5, width)
        cells.append((x, y))
        if state not in parent:
            break
        state = parent[state]
    return tuple(reversed(cells))


#: Phase 1 hands the rest of a fleet to threads (:func:`plan_all`) once its compiled searches have
#: taken this long each on average (seconds) with at least :data:`THREADED_REST` vessels left.
#: Measured here (2 cores): 1000 vessels on 256 × 256 with 10 % land, 1.3 ms a search, 1.35 →
#: 0.72 s on two threads; 1000 on open water, 0.09 ms a search, 86 → 100 ms (the Python around
#: each search holds the lock the threads share), so short searches stay on one thread.
THREADED_FROM_S = 5e-4
THREADED_REST = 32
THREADED_SAMPLE = 8  # (searches timed before the choice)
#: The environment variable that sets how many threads phase 1 may use (1: one, the caller's).
THREADS_VARIABLE = "COMCORE_THREADS"


def threads() -> int:
    """How many threads phase 1 may use: :data:`THREADS_VARIABLE` if set, else the processors this
    process may run on (at most 8)."""
    value = os.environ.get(THREADS_VARIABLE, "").strip()
    if value:
        if not value.isdigit() or int(value) < 1:
            raise InputError("environment", THREADS_VARIABLE, f"must be a whole number of at least 1, not {value!r}")
        return int(value)
    usable = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else range(os.cpu_count() or 1)
    return max(1, min(8, len(usable)))


def plan_all(grid: Grid, vessels: tuple[Vessel, ...], finder: PathFinder | None = None) -> dict[str, Path]:
    """Phase 1 for a fleet: ``{vessel id: path}`` in id order.

    Each vessel's path depends on the grid and that vessel alone, so with the compiled search the
    fleet may be planned on several threads (:func:`threads`; the kernel lets go of Python's lock
    while it searches): once the searches so far have taken :data:`THREADED_FROM_S` each on
    average and :data:`THREADED_REST` vessels or more are left, the rest are shared out among the
    threads, each searching in tables of its own (the choice is made once, after
    :data:`THREADED_SAMPLE` searches); else (and for a fleet too small to share out, or with one
    thread) they are searched in one compiled call (:func:`_plan_batched`). The paths are the same
    either way, and so is a failure: the vessel first in id order without a path is the one named."""
    order = sorted(vessels, key=lambda v: v.id)
    if finder is not None or not compiled.on():
        finder = finder or HeadingAStar()
        return {v.id: finder.find_path(grid, v) for v in order}
    n = threads()
    if n == 1 or len(order) < THREADED_SAMPLE + 1 + THREADED_REST:
        return _plan_batched(grid, order)  # (no choice to make: one thread)
    out: dict[str, Path] = {}
    finder = HeadingAStar()
    started = 0.0
    for k, v in enumerate(order[: THREADED_SAMPLE + 1]):
        if k == 1:
            started = time.perf_counter()  # (timed from the second: the first builds the grid's tables)
        out[v.id] = finder.find_path(grid, v)
    if time.perf_counter() - started >= THREADED_FROM_S * THREADED_SAMPLE:
        out.update(_plan_threaded(grid, order[THREADED_SAMPLE + 1 :], n))
    else:
        out.update(_plan_batched(grid, order[THREADED_SAMPLE + 1 :]))
    return out  # (in id order: the rest, from the threads or the batch, in id order after the first)


def _plan_batched(grid: Grid, order: list[Vessel]) -> dict[str, Path]:
    """``order``'s paths by one compiled call (:func:`astar_kernel.find_paths`: the same search for each,
    in the grid's tables); raises the error of the first vessel in ``order`` that has no path. A call
    a vessel cost ~2 µs of Python more than its share of this one, around a search of a few µs on
    open water (phase 1 alone, 100 vessels on 32 × 32: 0.57 ms a call a vessel, 0.34 ms in one)."""
    k = compiled.loops()  # (numba: imported on the first search)
    tables = _tables(grid)
    fleet = k.np.array(
        [(*v.start, -1 if v.heading is None else int(v.heading), *v.goal) for v in order], k.np.int64
    ).reshape(-1, 5)
    with tables.lock:  # (the search lets go of Python's lock: one search at a time in these tables)
        mark0 = tables.take_marks(len(order))
        cells, offsets, failed = k.astar_kernel.find_paths(
            tables.land, tables.g, tables.parent, tables.stamp, mark0, grid.width, grid.height, fleet
        )
    xs, ys = cells[:, 0].copy(), cells[:, 1].copy()
    at = offsets.tolist()
    every = zip(xs.tolist(), ys.tolist(), strict=True)  # (the cells as tuples, made in C, path by path)
    out: dict[str, Path] = {}
    for i in range(len(at) - 1):
        a, b = at[i], at[i + 1]
        path = tuple(islice(every, b - a))
        path_arrays.note(path, xs[a:b], ys[a:b])  # (read again by the watch and the index)
        out[order[i].id] = path
    if failed >= 0:
        raise _no_path(order[failed])
    return out


def _plan_threaded(grid: Grid, order: list[Vessel], n: int) -> dict[str, Path]:
    """``order``'s paths on ``n`` threads, the caller's among them, vessel ``k`` on thread ``k % n``;
    raises the error of the first vessel in ``order`` that has no path."""
    from comcore.planning.astar_kernel import Tables

    compiled.loops()  # (imported before the threads start)
    answers: dict[str, Path | Exception] = {}  # (each thread writes its own keys: dict items are atomic)
    shared = _tables(grid)

    def plan(i: int) -> None:
        tables = shared if i == 0 else Tables.beside(shared)
        finder = HeadingAStar()
        for v in order[i::n]:
            try:
                answers[v.id] = finder.find_path(grid, v, tables)
            except Exception as e:  # (raised by the caller, in id order, once every thread is done)
                answers[v.id] = e

    helpers = [threading.Thread(target=plan, args=(i,), name=f"comcore-phase-1-{i}") for i in range(1, n)]
    for h in helpers:
        h.start()
    try:
        plan(0)
    finally:
        for h in helpers:
            h.join()
    out: dict[str, Path] = {}
    for v in order:
        answer = answers[v.id]
        if isinstance(answer, Exception):
            raise answer
        out[v.id] = answer
    return out
