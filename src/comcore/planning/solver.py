"""Phase 2: the solution list (SPEC §2).

Node 0 holds the phase-1 paths. Each node finds the earliest conflict, resolves it
with :func:`~comcore.planning.resolve.resolve` and hands the spliced paths to a
child; a node without conflict is the goal node.

Termination: the loop runs at most ``max_iterations`` nodes (default
``100 + 20 × vessels``) and stops as soon as a node's paths equal an earlier
node's (the list would cycle). Either way the answer is ``unresolved`` with the
conflict that was being worked on named; a plan is reported ``solved`` only after
it passes the validator.

>>> from comcore.model import Grid, Scenario, Vessel, Heading
>>> sc = Scenario("head-on", Grid(7, 7), (
...     Vessel("red", (0, 3), (6, 3), Heading.E), Vessel("blue", (6, 3), (0, 3), Heading.W)))
>>> sol = solve(sc)
>>> sol.status, sol.paths["red"]
('solved', ((0, 3), (1, 3), (2, 3), (2, 2), (3, 2), (4, 2), (4, 3), (5, 3), (6, 3)))
"""

from __future__ import annotations

import time
from numbers import Integral

from comcore.errors import ComcoreError, ScenarioError
from comcore.model.conflict import Path
from comcore.model.scenario import Scenario, fleet_problem
from comcore.model.solution import Node, Solution, Status, Unresolved
from comcore.planning import compiled, path_arrays
from comcore.planning.astar import PathFinder, plan_all
from comcore.planning.collector import collector_paused
from comcore.planning.conflicts import earliest_conflict
from comcore.planning.repair import repair
from comcore.planning.resolve import UNCLASSIFIED, Resolution, resolve
from comcore.planning.validate import validate_plan

__all__ = ["solve", "default_max_iterations"]


def default_max_iterations(n_vessels: int) -> int:
    """The default bound on solution-list nodes."""
    return 100 + 20 * n_vessels


METHODS = ("comcore", "paper")
#: The solution list runs its loops compiled (when they are: :mod:`~comcore.planning.compiled`) for
#: fleets of this many vessels or more; a pair of vessels is quicker in Python, where setting up
#: the arrays costs more than the few judgements save (measured: docs/bench.md) — but for its
#: space-time searches, which run compiled whenever the loops do (``repair(compiled_searches=...)``).
COMPILED_FROM = 3


def solve(
    scenario: Scenario,
    *,
    method: str = "comcore",
    path_finder: PathFinder | None = None,
    max_iterations: int | None = None,
    max_expansions: int | None = None,
    mending_rounds: int | None = None,
) -> Solution:
    """Plan the fleet of ``scenario``: phase 1, then the solution list.

    ``method="comcore"`` (the default) resolves what the paper cannot
    (:mod:`~comcore.planning.repair`); ``method="paper"`` is the literal method and
    answers ``unresolved`` where SPEC §3's gaps stop it. Raises
    :class:`~comcore.errors.NoPathError` when a vessel's goal cannot be reached.

    ``max_expansions`` bounds the work of the whole solution list: the expansions of all its
    space-time searches together (``None``, the default: each search has its own bounds only).
    Past it the plan is returned ``unresolved``, naming the earliest problem left and the limit.
    It is counted in expansions, not seconds, so a limited solve stays deterministic; about
    100 000 expansions a second on this kind of machine (docs/bench.md).

    A fleet that breaks the rules of its grid (:func:`~comcore.model.scenario.fleet_problem`: a start
    or goal off the grid or on land, an id or a start used twice) raises
    :class:`~comcore.errors.ScenarioError` naming the vessel.

    ``mending_rounds`` (default :data:`~comcore.planning.repair.MENDING_ROUNDS`, 2) bounds the rounds
    of mending a finished plan's breaches (docs/colregs.md, step 4); 0: none, the plans of
    before session 24, quicker in dense traffic (100 vessels on 32 × 32 under ``stay``: about a
    quarter) for more Rule 2(b) departures (13 against 5 there).

    Python's cycle collector is paused meanwhile (:mod:`~comcore.planning.collector`). The
    loops run compiled once they are wanted (:func:`comcore.planning.compiled.consider`: a large
    fleet, or a process that solves many); the plans are the same either way.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, not {method!r}")
    if mending_rounds is not None and (
        isinstance(mending_rounds, bool) or not isinstance(mending_rounds, Integral) or mending_rounds < 0
    ):
        raise ValueError(f"mending_rounds must be a whole number from 0, not {mending_rounds!r}")
    broken = fleet_problem(scenario.grid, scenario.vessels)
    if broken is not None:  # (a scenario made in code: a file's was checked as it was read)
        k, key, problem = broken
        raise ScenarioError(f"scenario {scenario.name!r}", f"vessel {scenario.vessels[k].id!r}.{key}", problem)
    compiled.consider(len(scenario.vessels))
    with collector_paused(), path_arrays.kept():
        return _solve(scenario, method, path_finder, max_iterations, max_expansions, mending_rounds)


def _solve(
    scenario: Scenario,
    method: str,
    path_finder: PathFinder | None,
    max_iterations: int | None,
    max_expansions: int | None = None,
    mending_rounds: int | None = None,
) -> Solution:
    t0 = time.perf_counter()
    initial = plan_all(scenario.grid, scenario.vessels, path_finder)
    t1 = time.perf_counter()
    bound = default_max_iterations(len(scenario.vessels)) if max_iterations is None else max_iterations
    if method == "comcore":
        loops = compiled.on()
        whole = loops and len(scenario.vessels) >= COMPILED_FROM
        with compiled.within(whole):  # (a pair's solution list in Python, but its searches compiled)
            out = repair(
                scenario,
                initial,
                bound,
                max_expansions,
                compiled_searches=loops and not whole,
                mending_rounds=mending_rounds,
            )
        t2 = time.perf_counter()
        return _finish(
            scenario,
            initial,
            out.paths,
            out.encounters,
            out.unresolved,
            out.nodes,
            t0,
            t1,
            t2,
            departures=out.departures,
            method=method,
        )
    vessels = {v.id: v for v in scenario.vessels}
    paths = dict(initial)
    nodes: list[Node] = []
    encounters = []
    unresolved: list[Unresolved] = []
    seen = {_state(paths)}
    while True:
        conflict = earliest_conflict(paths, scenario.at_goal)
        if conflict is None:
            nodes.append(Node(len(nodes)))
            break
        if len(nodes) >= bound:
            unresolved.append(
                Unresolved(conflict, UNCLASSIFIED, None, None, f"iteration bound reached ({bound} nodes)")
            )
            break
        outcome = resolve(scenario.grid, vessels, paths, conflict, scenario.at_goal)
        if not isinstance(outcome, Resolution):
            unresolved.append(outcome)
            break
        nodes.append(Node(len(nodes), conflict, outcome.encounter, outcome.splices))
        encounters.append(outcome.encounter)
        for s in outcome.splices:
            paths[s.vessel] = s.apply(paths[s.vessel])
        state = _state(paths)
        if state in seen:
            unresolved.append(
                Unresolved(
                    conflict,
                    outcome.encounter.type,
                    outcome.encounter.give_way,
                    outcome.encounter.stand_on,
                    "cycle: this resolution returns to an earlier node's paths",
                )
            )
            break
        seen.add(state)
    t2 = time.perf_counter()
    return _finish(scenario, initial, paths, encounters, unresolved, nodes, t0, t1, t2, method=method)


def _finish(scenario, initial, paths, encounters, unresolved, nodes, t0, t1, t2, *, departures=(), method):  # type: ignore[no-untyped-def]
    status = Status.UNRESOLVED if unresolved else Status.SOLVED
    if status == Status.SOLVED:
        problems = validate_plan(scenario, paths, holds_allowed=True)
        if problems:
            raise ComcoreError(f"internal error: a conflict-free plan failed validation: {problems[0].message}")
    return Solution(
        scenario=scenario.name,
        status=status,
        paths=paths,
        initial_paths=initial,
        encounters=tuple(encounters),
        unresolved=tuple(unresolved),
        iterations=len(encounters),
        timing={"phase1_s": round(t1 - t0, 6), "phase2_s": round(t2 - t1, 6)},
        nodes=tuple(nodes),
        departures=tuple(departures),
        method=method,
    )


def _state(paths: dict[str, Path]) -> int:
    # Paths are tuples of int tuples: their hash does not depend on PYTHONHASHSEED.
    return hash(tuple(paths[v] for v in sorted(paths)))
