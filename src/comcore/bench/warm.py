"""Warming the compiled loops before the bench forks its timed children.

Every solve of the bench runs in a forked child (:mod:`comcore.bench.run`). A child inherits the
loops its parent has loaded, but keeps nothing that a sibling loaded: a loop that the parent never
called is loaded in each child that calls it, inside the timed solve — 10–50 ms from numba's disk
cache, and after installing (an empty cache) its whole compilation, several seconds for the search.
Session 29 saw the latter: the first run after the cache was emptied read 9.4 s for comcore on
MovingAI ``random-32-32-20`` k80, whose warm solve takes 0.16 s (the last resorts' reading
search was compiled inside it, and a solve over 5 s is not timed again).

So the parent solves :func:`warm_up`'s scenes first, one of each kind the bench meets, by each of
comcore's solvers: between them they call every loop, with every argument type, that a bench
solve calls. :func:`loaded_loops` counts what is loaded; the children count it around their timed
solves, and a row whose timing loaded a loop says so in its note (a test holds the warm-up
complete for the bench's instances).
"""

from __future__ import annotations

import sys

__all__ = ["loaded_loops", "warm_up"]


def loaded_loops() -> int:
    """How many compiled loops (numba dispatchers' overloads, one per argument types) comcore's
    imported modules hold loaded in this process (0 when they are off: ``COMCORE_PURE_PYTHON``, or
    numba not installed)."""
    from comcore.planning import compiled

    if not compiled.ENABLED:
        return 0
    from numba.core.registry import CPUDispatcher

    count = 0
    for name, module in list(sys.modules.items()):
        if name.startswith("comcore") and module is not None:
            count += sum(len(v.overloads) for v in vars(module).values() if isinstance(v, CPUDispatcher))
    return count


def warm_up() -> None:
    """Solve one small scene of each kind the bench meets, by each of comcore's solvers, so that
    every compiled loop a bench solve calls is loaded (the first time after installing: compiled)
    here. About half a second with a warm cache; each scene chosen for what it reaches:

    - the paper's ten vessels, by comcore and by the paper's literal method;
    - a two-vessel transit on 7 × 7 (the pair's first look of a two-vessel fleet);
    - ten vessels through land on 32 × 32 (the moves' check against land);
    - ten random starts and goals on 32 × 32 under ``stay``, with and without the rounds of mending
      (the moored vessels' entries);
    - 30 vessels on 10 × 10 under ``stay`` (a mooring that shuts a vessel in) and 100 on 20 × 20
      (the last resorts' reading search);
    - on the MovingAI map ``room-32-32-4``, the first 40 of 120 agents drawn with seed 19
      (:func:`~comcore.bench.random_scen.random_agents`): a last resort's answer kept and used again,
      its breaches counted along it — met first by the bench on 80 agents of that map, whose solve
      takes a second; this one takes 0.1 s.
    """
    from comcore.bench.movingai import data_path, first_agents, read_map
    from comcore.bench.random_scen import random_agents
    from comcore.bench.run import _paper, _random_stay, _transit
    from comcore.bench.solvers import LITERAL, SOLVE_ARGS, UNMENDED
    from comcore.model.scenario import AtGoal, Scenario
    from comcore.planning.solver import solve
    from comcore.traffic import random_scene

    rooms = read_map(data_path("room-32-32-4.map"))
    scenes = [
        (_paper("paper-ten-vessels")(), ("comcore", LITERAL)),
        (_transit(1, 7, 2, 0.0)(), ("comcore",)),
        (_transit(1, 32, 10, 0.1)(), ("comcore",)),
        (_random_stay(1, 32, 10)(), ("comcore", UNMENDED)),
        (random_scene(1, width=10, height=10, vessels=30, at_goal=AtGoal.STAY), ("comcore",)),
        (random_scene(2, width=20, height=20, vessels=100, at_goal=AtGoal.STAY), ("comcore",)),
        (
            Scenario("rooms", rooms, first_agents(random_agents(rooms, 19, count=120), 40, "rooms"), AtGoal.STAY),
            ("comcore",),
        ),
    ]
    for sc, solvers in scenes:
        for solver in solvers:
            solve(sc, **SOLVE_ARGS[solver])
