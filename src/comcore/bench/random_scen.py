"""Random MovingAI scenarios for maps the benchmark's own files do not come with.

The MovingAI benchmark (Stern et al., SoCS 2019) gives each map 25 ``random`` scenario files.
comcore ships those of two maps only (``data/mapf``: no more came with the project's data, and
nothing is downloaded); for the other maps of the benchmark it has, this module makes scenario
files **the way the benchmark's random ones are made**, checked against the two it has
(``tests/bench/test_random_scen.py``): every one of their 870 lines has the shape made here.

- The agents' cells are the map's largest region of open cells joined side by side (agents
  move 4-connected), taken in a seeded random order; the benchmark's random files hold half that
  region's cells, up to 1 000: 461 agents on ``random-32-32-10`` (922 open cells), 409 on
  ``random-32-32-20``.
- Starts are distinct, goals are distinct, and no agent's goal is her start.
- Each line's optimal length is the map's shortest 8-connected path, diagonals ``√2`` and no
  corner cut (a diagonal only where both side cells are open), written to 8 decimals as the
  benchmark writes it (``√2`` as 1.414213562); its bucket is that length divided by 4, rounded
  down. Both read the same as the benchmark's on all 870 lines.

A made file is not one of the benchmark's: it is named ``<map>-comcore-<seed>.scen``, and the bench
says so. Made the same way from the same seed, it is the same file, byte for byte
(:func:`random_agents` draws from ``random.Random`` seeded with a string, whatever the hash seed).

>>> from comcore.bench.movingai import data_path, read_map
>>> grid = read_map(data_path("room-32-32-4.map"))
>>> lines = scen_text(grid, "room-32-32-4.map", random_agents(grid, 1, count=2)).splitlines()
>>> lines[0], len(lines)
('version 1', 3)
"""

from __future__ import annotations

import heapq
import math
import random
from collections.abc import Sequence

from comcore.model.geometry import DELTAS, Cell
from comcore.model.grid import Grid

__all__ = ["largest_region", "optimal_length", "random_agents", "scen_text", "MOST_AGENTS"]

#: The most agents a made file holds (the benchmark's random files of large maps hold 1 000).
MOST_AGENTS = 1000
_SQRT2 = math.sqrt(2.0)
#: The benchmark's files write a path of ``a`` side steps and ``b`` diagonals as ``a + 1.414213562 b``
#: to 8 decimals: with ``√2`` itself, 83 of their 870 lines read one in the eighth decimal off (24 + 7√2
#: is 33.899494937: the file has 33.89949493). With this, all 870 read the same.
_FILES_SQRT2 = 1.414213562
_MOVES = tuple((dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy)


def largest_region(grid: Grid) -> list[Cell]:
    """The largest set of open cells joined side by side, sorted (of two as large, the one with the
    first cell in sorted order)."""
    seen: set[Cell] = set()
    best: list[Cell] = []
    for x in range(grid.width):
        for y in range(grid.height):
            if (x, y) in seen or not grid.is_water((x, y)):
                continue
            region, todo = [], [(x, y)]
            seen.add((x, y))
            while todo:  # (each open cell is entered once: bounded by the map)
                cx, cy = todo.pop()
                region.append((cx, cy))
                for dx, dy in DELTAS:
                    n = (cx + dx, cy + dy)
                    if n not in seen and grid.is_water(n):
                        seen.add(n)
                        todo.append(n)
            if len(region) > len(best):
                best = region
    return sorted(best)


def optimal_length(grid: Grid, start: Cell, goal: Cell) -> float | None:
    """The length of the shortest 8-connected path from ``start`` to ``goal`` on ``grid``: a side
    step 1, a diagonal ``√2`` where both cells beside it are open (no corner cut). ``None``: none.

    >>> optimal_length(Grid(4, 4), (0, 0), (3, 1))
    3.414213562373095
    """
    moves = _shortest(grid, start, goal)
    return None if moves is None else moves[0] + _SQRT2 * moves[1]


def _shortest(grid: Grid, start: Cell, goal: Cell) -> tuple[int, int] | None:
    """The side steps and diagonals of a shortest path of :func:`optimal_length` (of two as short,
    the same counts: ``a + b√2`` names its ``a`` and ``b``). A* with the octile distance, which never
    overestimates, so the first pop of the goal is optimal."""

    def octile(c: Cell) -> float:
        dx, dy = abs(c[0] - goal[0]), abs(c[1] - goal[1])
        return abs(dx - dy) + _SQRT2 * min(dx, dy)

    best = {start: 0.0}
    todo = [(octile(start), 0.0, 0, 0, start)]
    while todo:  # (a cell is pushed only when its length falls: bounded)
        _, d, sides, diagonals, cell = heapq.heappop(todo)
        if cell == goal:
            return sides, diagonals
        if d > best[cell]:
            continue
        x, y = cell
        for dx, dy in _MOVES:
            n = (x + dx, y + dy)
            if not grid.is_water(n) or (dx and dy and not (grid.is_water((x + dx, y)) and grid.is_water((x, y + dy)))):
                continue
            nd = d + (_SQRT2 if dx and dy else 1.0)
            if nd < best.get(n, math.inf) - 1e-9:
                best[n] = nd
                step = (sides, diagonals + 1) if dx and dy else (sides + 1, diagonals)
                heapq.heappush(todo, (nd + octile(n), nd, *step, n))
    return None


def random_agents(grid: Grid, seed: int, *, count: int | None = None) -> list[tuple[Cell, Cell]]:
    """``(start, goal)`` of ``count`` agents (default: half the largest region's cells, at most
    :data:`MOST_AGENTS`) in the largest region, seeded: starts distinct, goals distinct, no goal
    a start. ``ValueError`` for a count the region has no room for (each agent needs two cells)."""
    region = largest_region(grid)
    most = len(region) // 2
    count = min(most, MOST_AGENTS) if count is None else count
    if not 1 <= count <= most:
        raise ValueError(f"the map's largest open region has room for 1 to {most} agents, not {count}")
    rng = random.Random(f"comcore-scen/{grid.width}x{grid.height}/{seed}")
    starts, goals = rng.sample(region, count), rng.sample(region, count)
    for i in range(count):  # a goal on her start: swapped with the next agent's (never hers: distinct)
        if goals[i] == starts[i]:
            j = (i + 1) % count
            if count == 1:
                goals[i] = next(c for c in region if c != starts[i])
            else:
                goals[i], goals[j] = goals[j], goals[i]
    return list(zip(starts, goals, strict=True))


def scen_text(grid: Grid, map_name: str, pairs: Sequence[tuple[Cell, Cell]]) -> str:
    """A MovingAI scenario file of ``pairs`` on ``grid`` (the map file ``map_name``): ``version 1``
    then a tab-separated line an agent, rows counted from the top as the format has them."""
    h = grid.height
    lines = ["version 1"]
    for (sx, sy), (gx, gy) in pairs:
        moves = _shortest(grid, (sx, sy), (gx, gy))
        if moves is None:  # (one region: never; a caller's own pairs may be apart)
            raise ValueError(f"no path from {(sx, sy)} to {(gx, gy)} on {map_name}")
        length = moves[0] + _FILES_SQRT2 * moves[1]
        lines.append(
            f"{int(length // 4)}\t{map_name}\t{grid.width}\t{h}\t{sx}\t{h - 1 - sy}\t{gx}\t{h - 1 - gy}\t{length:.8f}"
        )
    return "\n".join(lines) + "\n"
