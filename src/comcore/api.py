"""The public entry points: plan a scenario, with what the I/O layer adds to the answer."""

from __future__ import annotations

from typing import Any

from comcore.model.scenario import Scenario
from comcore.model.solution import Solution
from comcore.planning.solver import solve as _plan

__all__ = ["solve"]


def solve(scenario: Scenario, **options: Any) -> Solution:
    """Plan ``scenario`` (see :func:`comcore.planning.solver.solve` for the options).

    A geographic scenario's solution also carries ``paths_geo``: the latitude and
    longitude of each cell centre, per step.

    >>> from comcore import load_scenario
    >>> from comcore.demo import scenario_path
    >>> solve(load_scenario(scenario_path("paper-head-on"))).status
    'solved'
    """
    solution = _plan(scenario, **options)
    if scenario.origin is None:
        return solution
    from comcore.io.geo import attach_geo

    return attach_geo(solution, scenario)
