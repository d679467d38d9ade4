"""A scenario: a grid, a fleet, and what a vessel does on arrival."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from comcore.model.grid import Grid
from comcore.model.vessel import Vessel

__all__ = ["AtGoal", "Scenario"]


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
