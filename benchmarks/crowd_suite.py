"""Measure the planner on crowds: the scenes where mending vessel by vessel runs out.

    python benchmarks/crowd_suite.py [--seeds 8] [--only TEXT] [--each] [--harbour]

Scenes, for each seed: random traffic on 32×32 (``comcore.traffic.random_scene``) with 60, 100
and 140 vessels, under ``leave`` and ``stay``; transit traffic (``transit_scene``) with 100
vessels on 32×32, 200 and 240 on 64×64 and 300 on 128×128, with and without 10 % land — 112
scenes for eight seeds. The 300-scene transit suite never reaches a last resort; a fifth or so
of these do (or did, before session 23 planned such a crowd afresh: docs/bench.md). Prints the
totals — solved, time, steps added, Rule 2(b) departures, fleet plans made, last resorts — and
with ``--each`` one JSON line a scene, to compare two versions of the planner scene by scene.
``--harbour`` runs, instead, the hard case left (docs/bench.md, Session 23): harbour traffic
(``traffic.harbour_scene``, a breakwater with a two-cell mouth) with 30 and 60 vessels on 32×32
and 120 on 64×64, three seeds each, each solve within 30 M expansions.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable, Iterator

from comcore.model import AtGoal, Scenario
from comcore.planning import compiled, repair
from comcore.planning.solver import solve
from comcore.planning.validate import validate_plan
from comcore.traffic import harbour_scene, random_scene, transit_scene

#: The work bound of a harbour scene's solve (``--harbour``): 200 vessels on 64 × 64 reach it.
HARBOUR_EXPANSIONS = 30_000_000


def scenes(seeds: int) -> Iterator[tuple[str, Callable[[], Scenario]]]:
    for seed in range(seeds):
        for n in (60, 100, 140):
            for at_goal in (AtGoal.LEAVE, AtGoal.STAY):
                yield (
                    f"random-32-n{n}-{at_goal.value}-s{seed}",
                    lambda seed=seed, n=n, at_goal=at_goal: random_scene(
                        seed, width=32, height=32, vessels=n, at_goal=at_goal
                    ),
                )
        for side, n in ((32, 100), (64, 200), (64, 240), (128, 300)):
            for land in (0.0, 0.1):
                yield (
                    f"transit-{side}-n{n}-l{round(land * 100)}-s{seed}",
                    lambda seed=seed, side=side, n=n, land=land: transit_scene(
                        seed, width=side, height=side, vessels=n, land=land
                    ),
                )


def harbour_scenes() -> Iterator[tuple[str, Callable[[], Scenario]]]:
    for side, n in ((32, 30), (32, 60), (64, 120)):
        for seed in range(3):
            yield (
                f"harbour-{side}-n{n}-s{seed}",
                lambda seed=seed, side=side, n=n: harbour_scene(seed, width=side, height=side, vessels=n),
            )


def main() -> None:
    compiled.prefer()  # many scenes in one process: the compiled loops (if installed) from the first
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--only", default="", help="only the scenes whose name holds this")
    ap.add_argument("--each", action="store_true", help="one JSON line a scene")
    ap.add_argument("--harbour", action="store_true", help="the harbour scenes instead (the hard case left)")
    args = ap.parse_args()
    counts = {"last resorts": 0, "fleet plans": 0}
    last_resort, prioritised = repair.Work.last_resort, repair._prioritised

    def counted_last_resort(self, planner, vessel):  # type: ignore[no-untyped-def]
        counts["last resorts"] += 1
        return last_resort(self, planner, vessel)

    def counted_prioritised(*args, **kwargs):  # type: ignore[no-untyped-def]
        counts["fleet plans"] += 1
        return prioritised(*args, **kwargs)

    repair.Work.last_resort, repair._prioritised = counted_last_resort, counted_prioritised
    total = solved = invalid = added = departures = 0
    seconds = 0.0
    limit = HARBOUR_EXPANSIONS if args.harbour else None
    for name, make in harbour_scenes() if args.harbour else scenes(args.seeds):
        if args.only not in name:
            continue
        sc = make()
        before = dict(counts)
        t = time.perf_counter()
        sol = solve(sc, max_expansions=limit)
        dt = time.perf_counter() - t
        total += 1
        seconds += dt
        steps = sum(len(p) - len(sol.initial_paths[v]) for v, p in sol.paths.items())
        if sol.solved:
            solved += 1
            added += steps
            departures += len(sol.departures)
            invalid += bool(validate_plan(sc, sol.paths, holds_allowed=True))
        if args.each:
            row = {"name": name, "status": str(sol.status), "s": round(dt, 3), "added": steps}
            row |= {"departures": len(sol.departures)}
            row |= {k.replace(" ", "_"): counts[k] - before[k] for k in counts}
            print(json.dumps(row), flush=True)
    kind = "harbours" if args.harbour else "crowds"
    print(f"{kind}: {total} scenes, solved {solved}, invalid or unsafe among solved {invalid}")
    print(f"time {seconds:.1f} s; steps added {added}; Rule 2(b) departures {departures}")
    print(f"fleet plans made {counts['fleet plans']}; last resorts {counts['last resorts']}")


if __name__ == "__main__":
    main()
