"""A vessel shut in by the vessels moored on their goals: proven to have no plan, without a search.

Under ``stay`` a vessel that reaches her goal holds it for ever, so from her last step on her goal
cell is closed to every other vessel. On an open grid that rarely matters, but where the land
leaves a goal one way in (the pockets of the MovingAI maps), a vessel moored in the way shuts the
pocket for good. A space-time search for a vessel whose goal is so shut off cannot know it: it
fills the volume in front of her until its budget is spent — 20 000 expansions, ~15 ms on
``random-32-32-20`` with 80 agents, and asked again and again as the solution list goes on.

:func:`shut_in` proves it instead, on a relaxation of the search: the vessel may hold or move to
any water cell beside her (no heading, no rules, no moving vessel in her way), and only the
moorings close cells — cell ``c`` from step ``close[c]``, the last step of the vessel whose plan
ends there. Every plan the search could find from ``start`` at step ``t0`` is a plan of the
relaxation: each cell of it is open when she is there. Closed cells stay closed, so arriving
earlier is never worse, and a breadth-first walk from ``start`` gives her earliest step at each
cell; a cell she cannot enter at that step she can never enter. If the walk cannot enter the goal,
no search from ``start`` at ``t0`` finds a plan, whatever its rules or budget: ``shut_in`` is
``True`` only then (``False`` says nothing).

The repair runs the proof only for a vessel whose goal is a :func:`dead_end` or one of whose
searches has already come back empty after :data:`PROVE_AFTER` expansions, and skips only searches
whose result alone is used (:meth:`~comcore.planning.repair.Work.no_plan`): the plans are the same
as with every search run.

This module is the reference (plain Python, from the fleet index's plans); the solution list's
compiled searches use :func:`comcore.planning.moorings_kernel.shut_in`, the same walk on the fleet
arrays, held equal to this one by ``tests/planning/test_moorings.py``.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Mapping

from comcore.model.geometry import DELTAS, Cell

__all__ = ["PROVE_AFTER", "closures", "dead_end", "shut_in"]

#: A vessel one of whose searches found nothing after this many expansions (~1 ms) is proven shut
#: in (or not) before each later search of the solve: the proof costs a walk over her reachable
#: cells (~5 µs on 32 × 32), worth it only where a search may be long.
PROVE_AFTER = 1_000


def dead_end(water: Callable[[Cell], bool], cell: Cell) -> bool:
    """Whether ``cell`` has one water cell beside it at most: one mooring there shuts it off."""
    x, y = cell
    return sum(water((x + dx, y + dy)) for dx, dy in DELTAS) <= 1


def closures(plans: Mapping[str, tuple[Cell, ...]], exclude: str | None) -> dict[Cell, int]:
    """Under ``stay``: each plan's last cell and the first step it is closed from (her last step;
    the earliest of two plans ending there), the plan of ``exclude`` left out."""
    close: dict[Cell, int] = {}
    for vid, path in plans.items():
        if vid == exclude or not path:
            continue
        end, cell = len(path) - 1, path[-1]
        if end < close.get(cell, end + 1):
            close[cell] = end
    return close


def shut_in(water: Callable[[Cell], bool], close: Mapping[Cell, int], start: Cell, t0: int, goal: Cell) -> bool:
    """Whether no plan from ``start`` at step ``t0`` can reach ``goal``: the cells ``water`` says
    are water, each closed from step ``close[cell]`` on (see the module docstring)."""
    if start == goal:
        return False
    step = {start: t0}
    todo = deque([start])
    while todo:  # (each cell is queued once at most: bounded by the grid)
        cell = todo.popleft()
        t = step[cell] + 1
        for dx, dy in DELTAS:
            n = (cell[0] + dx, cell[1] + dy)
            if n in step or not water(n):
                continue
            step[n] = t  # (first seen at her earliest step: if it is closed then, it stays closed)
            if t >= close.get(n, t + 1):
                continue
            if n == goal:
                return False
            todo.append(n)
    return True
