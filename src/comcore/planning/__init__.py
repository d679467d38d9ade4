"""The planning core: pure functions from scenarios to plans. No files, no printing."""

from comcore.planning.astar import HeadingAStar, PathFinder, plan_all
from comcore.planning.conflicts import earliest_conflict, iter_conflicts
from comcore.planning.solver import solve
from comcore.planning.validate import Violation, validate_plan

__all__ = [
    "HeadingAStar",
    "PathFinder",
    "Violation",
    "earliest_conflict",
    "iter_conflicts",
    "plan_all",
    "solve",
    "validate_plan",
]
