"""Measure the planner on random transit traffic (issue 3's targets).

    python benchmarks/transit_suite.py [--scenes N] [--method comcore|paper] [--seed S]

Scenes: grids 7, 10, 15, 20 and 32 cells a side, 2 to 50 vessels (as many as the
borders hold), land 0 %, 5 % or 10 % of the interior, drawn from one seed. Prints
the solve rate, validity and safety of every solved plan, close-quarters
compliance, and time.
"""

from __future__ import annotations

import argparse
import statistics
import time

from comcore.errors import NoPathError
from comcore.planning import compiled
from comcore.planning.close_quarters import judge_plan
from comcore.planning.solver import solve
from comcore.planning.validate import validate_plan
from comcore.traffic import transit_mix


def main() -> None:
    compiled.prefer()  # many scenes in one process: the compiled loops (if installed) from the first
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=300)
    ap.add_argument("--method", default="comcore")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--show", type=int, default=5, help="list this many unsolved scenes")
    args = ap.parse_args()
    solved = invalid = judged = compliant = added = departures = planned = 0
    times, unsolved = [], []
    total = 0
    for sc in transit_mix(args.scenes, args.seed):
        total += 1
        t = time.perf_counter()
        try:
            sol = solve(sc, method=args.method)
        except NoPathError:
            unsolved.append((sc.name, "no path"))
            continue
        times.append(time.perf_counter() - t)
        if not sol.solved:
            unsolved.append((sc.name, sol.unresolved[0].reason))
            continue
        solved += 1
        added += sum(len(p) - len(sol.initial_paths[v]) for v, p in sol.paths.items())
        departures += len(sol.departures)
        planned += sum(len(p) - 1 for p in sol.initial_paths.values())
        if validate_plan(sc, sol.paths, holds_allowed=True):
            invalid += 1
        eps = [e for e in judge_plan(sc, sol.paths) if e.judged]
        judged += len(eps)
        compliant += sum(e.compliant for e in eps)
    print(f"method={args.method} scenes={total} seed={args.seed}")
    print(f"solved {solved}/{total} = {100 * solved / total:.1f}%; invalid or unsafe among solved: {invalid}")
    print(f"close-quarters encounters judged {judged}, compliant {compliant} = {100 * compliant / max(judged, 1):.1f}%")
    print(
        f"steps added {added} ({100 * added / max(planned, 1):.2f} % of the phase-1 steps), "
        f"Rule 2(b) departures reported {departures}"
    )
    print(f"time per scene: median {1000 * statistics.median(times):.1f} ms, max {max(times):.2f} s")
    for name, why in unsolved[: args.show]:
        print(f"  unsolved {name}: {why}")


if __name__ == "__main__":
    main()
