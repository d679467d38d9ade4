"""Random traffic, reproducible from a seed: the scenes comcore is measured on.

``transit`` traffic: each vessel enters from a border cell (not a corner), heading
inward, bound for a random cell on the opposite border, as ships crossing an area.
``land`` is the share of interior cells blocked (borders stay open so that every
entry and exit is water). A vessel whose goal no legal path reaches (or, under
``stay``, whose goal another vessel already has) is given another goal (at most 20
draws) and otherwise left out, so every scene is plannable.

>>> sc = transit_scene(3, width=7, height=7, vessels=5)
>>> len(sc.vessels), sc.name
(5, 'transit-7x7-n5-l0-s3')
"""

from __future__ import annotations

import random

import numpy as np

from comcore.errors import NoPathError
from comcore.model.geometry import Cell, Heading
from comcore.model.grid import Grid
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.vessel import Vessel
from comcore.planning.astar import HeadingAStar
from comcore.shuffling import shuffle

__all__ = ["transit_scene", "transit_mix", "random_scene", "harbour_scene", "border_entries", "MIX_SIDES", "MIX_LANDS"]


def border_entries(width: int, height: int) -> list[tuple[Cell, Heading]]:
    """Every non-corner border cell with the heading that points into the grid."""
    out = [((x, 0), Heading.N) for x in range(1, width - 1)]
    out += [((x, height - 1), Heading.S) for x in range(1, width - 1)]
    out += [((0, y), Heading.E) for y in range(1, height - 1)]
    out += [((width - 1, y), Heading.W) for y in range(1, height - 1)]
    return out


def _opposite(cell: Cell, heading: Heading, width: int, height: int, rng: random.Random) -> Cell:
    if heading is Heading.N:
        return (rng.randrange(1, width - 1), height - 1)
    if heading is Heading.S:
        return (rng.randrange(1, width - 1), 0)
    if heading is Heading.E:
        return (width - 1, rng.randrange(1, height - 1))
    return (0, rng.randrange(1, height - 1))


def transit_scene(
    seed: int,
    *,
    width: int,
    height: int,
    vessels: int,
    land: float = 0.0,
    at_goal: AtGoal = AtGoal.LEAVE,
    cell_size: float = 10.0,
) -> Scenario:
    """A transit scene; the same arguments always give the same scene."""
    rng = random.Random(f"transit/{seed}/{width}x{height}/{vessels}/{land}")
    interior = [(x, y) for x in range(1, width - 1) for y in range(1, height - 1)]
    blocked = frozenset(rng.sample(interior, round(land * len(interior)))) if land > 0 else frozenset()
    grid = Grid(width, height, cell_size, blocked)
    entries = border_entries(width, height)
    rng.shuffle(entries)
    finder = HeadingAStar()
    fleet = []
    goals: set[Cell] = set()
    for start, heading in entries[:vessels]:
        for _ in range(20):
            v = Vessel(f"v{len(fleet):02d}", start, _opposite(start, heading, width, height, rng), heading)
            if at_goal is AtGoal.STAY and v.goal in goals:
                continue  # under stay, two vessels bound for one cell could never both arrive
            if not _plannable(grid, v, finder):
                continue
            fleet.append(v)
            goals.add(v.goal)
            break
    name = f"transit-{width}x{height}-n{vessels}-l{round(100 * land)}-s{seed}"
    return Scenario(name, grid, tuple(fleet), at_goal)


#: The mix issue 3 measures on: grids 7×7 to 32×32, 2 to 50 vessels, some land.
MIX_SIDES = (7, 10, 15, 20, 32)
MIX_LANDS = (0.0, 0.05, 0.10)


def transit_mix(count: int, seed: int, *, max_vessels: int = 50, sides: tuple[int, ...] = MIX_SIDES) -> list[Scenario]:
    """``count`` transit scenes of random size, fleet (2 to as many as the borders hold, at most
    ``max_vessels``) and land share, all drawn from ``seed``."""
    rng = random.Random(f"mix/{seed}")
    out = []
    for k in range(count):
        side = rng.choice(sides)
        cap = min(max_vessels, len(border_entries(side, side)))
        out.append(transit_scene(k, width=side, height=side, vessels=rng.randint(2, cap), land=rng.choice(MIX_LANDS)))
    return out


def _blocked(rng: random.Random, width: int, height: int, land: float, keep: set[Cell]) -> frozenset[Cell]:
    cells = [(x, y) for x in range(width) for y in range(height) if (x, y) not in keep]
    return frozenset(rng.sample(cells, min(len(cells), round(land * width * height)))) if land > 0 else frozenset()


def _plannable(grid: Grid, v: Vessel, finder: HeadingAStar) -> bool:
    try:
        finder.find_path(grid, v)
    except NoPathError:
        return False
    return True


def random_scene(
    seed: int,
    *,
    width: int,
    height: int,
    vessels: int,
    land: float = 0.0,
    at_goal: AtGoal = AtGoal.LEAVE,
    cell_size: float = 10.0,
) -> Scenario:
    """Random starts and goals anywhere on the water (distinct starts; distinct goals under ``stay``),
    random headings: the multi-agent path finding kind of instance.

    The pool of goals is reshuffled after each vessel — a scene is its random stream, so it stays
    so — by :func:`comcore.shuffling.shuffle`, Python's shuffle compiled on long runs (1000 vessels
    on 256 × 256: 102 s → 8 s to make, the same scene)."""
    rng = random.Random(f"random/{seed}/{width}x{height}/{vessels}/{land}")
    blocked = _blocked(rng, width, height, land, set())
    grid = Grid(width, height, cell_size, blocked)
    water = [(x, y) for x in range(width) for y in range(height) if (x, y) not in blocked]
    work = len(water) * (vessels + 2)  # (the items all the shuffles below move)
    shuffle(rng, water, work=work)
    starts = water[:vessels]
    goals_pool = np.arange(len(water))  # (the pool as indices into `water`, reshuffled after each vessel)
    shuffle(rng, goals_pool, work=work)
    finder = HeadingAStar()
    fleet: list[Vessel] = []
    used: set[Cell] = set()
    for start in starts:
        for goal in map(water.__getitem__, goals_pool[:40].tolist()):
            if goal == start or (at_goal is AtGoal.STAY and goal in used):
                continue
            v = Vessel(f"v{len(fleet):03d}", start, goal, Heading(rng.randrange(4)))
            if _plannable(grid, v, finder):
                fleet.append(v)
                used.add(goal)
                break
        shuffle(rng, goals_pool, work=work)
    return Scenario(f"random-{width}x{height}-n{vessels}-s{seed}", grid, tuple(fleet), at_goal)


#: The lowest grid a harbour fits: two rows of berths, the breakwater, a row of open water.
HARBOUR_MIN_HEIGHT = 4


def harbour_scene(
    seed: int,
    *,
    width: int,
    height: int,
    vessels: int,
    land: float = 0.0,
    at_goal: AtGoal = AtGoal.LEAVE,
    cell_size: float = 10.0,
) -> Scenario:
    """A harbour approach: a breakwater across the south of the area with a two-cell mouth
    in the middle; about half the fleet is bound in (from the open borders to berths inside),
    the rest is leaving (from berths to the open borders). The grid must be at least
    :data:`HARBOUR_MIN_HEIGHT` cells high: berths, the breakwater, and water north of it."""
    if height < HARBOUR_MIN_HEIGHT:
        raise ValueError(f"a harbour needs a grid at least {HARBOUR_MIN_HEIGHT} cells high, not {height}")
    rng = random.Random(f"harbour/{seed}/{width}x{height}/{vessels}/{land}")
    wall_y = max(2, height // 4)
    mouth = {width // 2 - 1, width // 2}
    wall = {(x, wall_y) for x in range(width) if x not in mouth}
    inside = [(x, y) for x in range(width) for y in range(wall_y)]
    outside_entries = [e for e in border_entries(width, height) if e[0][1] > wall_y]
    blocked = frozenset(wall) | _blocked(rng, width, height, land, set(inside) | {c for c, _ in outside_entries} | wall)
    grid = Grid(width, height, cell_size, blocked)
    berths = [c for c in inside if c not in blocked]
    rng.shuffle(berths)
    rng.shuffle(outside_entries)
    finder = HeadingAStar()
    fleet: list[Vessel] = []
    starts: set[Cell] = set()
    goals: set[Cell] = set()
    for k in range(vessels):
        for _ in range(20):
            if k % 2 == 0 and outside_entries:
                (start, heading) = outside_entries[rng.randrange(len(outside_entries))]
                goal = berths[rng.randrange(len(berths))]
            else:
                start = berths[rng.randrange(len(berths))]
                heading = Heading.N
                goal = outside_entries[rng.randrange(len(outside_entries))][0]
            if start in starts or start == goal or (at_goal is AtGoal.STAY and goal in goals):
                continue
            v = Vessel(f"v{len(fleet):03d}", start, goal, heading)
            if _plannable(grid, v, finder):
                fleet.append(v)
                starts.add(start)
                goals.add(goal)
                break
    return Scenario(f"harbour-{width}x{height}-n{vessels}-s{seed}", grid, tuple(fleet), at_goal)
