"""The vocabulary of comcore as types: cells, headings, grids, vessels, scenarios, solutions."""

from comcore.model.geometry import Cell, Heading, chebyshev, manhattan, step
from comcore.model.grid import Grid
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.vessel import Vessel

__all__ = [
    "AtGoal",
    "Cell",
    "Grid",
    "Heading",
    "Scenario",
    "Vessel",
    "chebyshev",
    "manhattan",
    "step",
]
