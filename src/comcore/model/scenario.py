"""A scenario: a grid, a fleet, and what a vessel does on arrival."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

from comcore.model.grid import Grid
from comcore.model.vessel import Vessel

__all__ = ["AtGoal", "Scenario", "fleet_problem"]


class AtGoal(StrEnum):
    """What a vessel does once it reaches its goal (SPEC §1)."""

    LEAVE = "leave"  # occupies the goal at its last step, then leaves the area
    STAY = "stay"  # stays on the goal for ever (the MAPF benchmark convention)


@dataclass(frozen=True)
class Scenario:
    """A planning problem. ``vessels`` is kept sorted by id so that the order in
    which a file lists them never changes a plan."""

    name: str
    grid: Grid
    vessels: tuple[Vessel, ...]
    at_goal: AtGoal = AtGoal.LEAVE
    #: ``(lat, lon)`` of the grid's south-west corner (WGS84) for a geographic scenario.
    origin: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        ordered = tuple(sorted(self.vessels, key=lambda v: v.id))
        object.__setattr__(self, "vessels", ordered)

    def vessel(self, vessel_id: str) -> Vessel:
        """The vessel with this id (``KeyError`` if there is none)."""
        for v in self.vessels:
            if v.id == vessel_id:
                return v
        raise KeyError(vessel_id)


def fleet_problem(grid: Grid, vessels: Sequence[Vessel]) -> tuple[int, str, str] | None:
    """The first rule of a fleet on its grid that ``vessels`` break, as ``(index in vessels, key,
    problem)``, or ``None``: a start or goal off the grid or on land, an id used twice, two vessels
    starting in one cell. The scenario file's validator asks it of the fleet a file lists (in the
    file's order); :func:`~comcore.planning.solver.solve` of a scenario made in code, where a
    broken fleet would otherwise end in a plan that fails its own validation."""
    ids: dict[str, int] = {}
    starts: dict[tuple[int, int], int] = {}
    for k, v in enumerate(vessels):
        for key, cell in (("start", v.start), ("goal", v.goal)):
            if not grid.contains(cell):
                return k, key, f"{list(cell)} is off the {grid.width}x{grid.height} grid"
            if cell in grid.obstacles:
                return k, key, f"{list(cell)} is on land (an obstacle)"
        if v.id in ids:
            return k, "id", f"duplicate id {v.id!r} (also vessels[{ids[v.id]}])"
        ids[v.id] = k
        if v.start in starts:
            other = vessels[starts[v.start]].id
            return k, "start", f"{list(v.start)} is also the start of {other!r}: two vessels cannot start in one cell"
        starts[v.start] = k
    return None
