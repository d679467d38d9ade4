"""comcore — COLREGs-compliant conflict resolution for fleets of autonomous surface vessels.

>>> from comcore import load_scenario, solve
>>> from comcore.demo import scenario_path
>>> sol = solve(load_scenario(scenario_path("paper-crossing")))
>>> sol.status, [(e.type, e.give_way, e.stand_on) for e in sol.encounters]
('solved', [('crossing', 'red', 'blue')])
"""

from comcore.api import solve
from comcore.errors import ComcoreError, NoPathError, ScenarioError
from comcore.io.scenario_file import load_scenario
from comcore.model import AtGoal, Cell, Grid, Heading, Scenario, Vessel
from comcore.model.solution import Encounter, Solution

__version__ = "0.1.0"

__all__ = [
    "AtGoal",
    "Cell",
    "ComcoreError",
    "Encounter",
    "Grid",
    "Heading",
    "NoPathError",
    "Scenario",
    "ScenarioError",
    "Solution",
    "Vessel",
    "load_scenario",
    "solve",
]
