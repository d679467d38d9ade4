"""The sum-of-costs lower bound of a multi-agent instance: what the bench's ``cost_ratio`` divides by.

The field measures a plan's quality by its **sum of costs** — each vessel's arrival step (a peer's
final waits on its goal left out), added up — against a **lower bound**: each vessel's shortest
distance from start to goal over the water, moving to a side cell a step, alone on the grid, added
up. Every solver's plan, comcore's or a peer's, costs at least that, so ``cost_ratio = sum of costs /
lower bound`` is 1 for a plan no vessel had to give way in, and says how much longer the fleet's
voyages are than the shortest. comcore keeps rules the peers do not (no reversal, COLREGs), and its
ratio says what that costs.

>>> from comcore.model.grid import Grid
>>> from comcore.model.scenario import AtGoal, Scenario
>>> from comcore.model.vessel import Vessel
>>> wall = Grid(3, 3, 10.0, frozenset({(1, 0), (1, 1)}))  # a wall up the middle, open at the top
>>> lower_bound(Scenario("s", wall, (Vessel("a", (0, 0), (2, 0)), Vessel("b", (0, 2), (2, 2))), AtGoal.STAY))
8
"""

from __future__ import annotations

from collections import deque

from comcore.model.geometry import DELTAS
from comcore.model.scenario import Scenario

__all__ = ["lower_bound", "cost_ratio"]


def lower_bound(scenario: Scenario) -> int:
    """The sum over ``scenario``'s vessels of the fewest steps from start to goal over the water (4
    neighbours, the others ignored). ``ValueError`` naming a vessel whose goal the water does not
    reach."""
    grid = scenario.grid
    total = 0
    for v in scenario.vessels:
        if v.start == v.goal:
            continue
        steps = {v.start: 0}
        todo = deque([v.start])
        found = None
        while todo and found is None:  # (each water cell entered once: bounded by the grid)
            x, y = todo.popleft()
            for dx, dy in DELTAS:
                n = (x + dx, y + dy)
                if n not in steps and grid.is_water(n):
                    steps[n] = steps[(x, y)] + 1
                    if n == v.goal:
                        found = steps[n]
                        break
                    todo.append(n)
        if found is None:
            raise ValueError(f"vessel {v.id!r}: no way over the water from {list(v.start)} to {list(v.goal)}")
        total += found
    return total


def cost_ratio(path_cells: int, vessels: int, bound: int) -> float | None:
    """A plan's sum of costs over the lower bound: ``path_cells`` counts each vessel's cells up to her
    arrival, one more than her cost (``None`` when the bound is 0: every vessel starts on her goal)."""
    return None if bound == 0 else (path_cells - vessels) / bound
