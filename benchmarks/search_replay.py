"""The compiled space-time search alone: every search of one solve, recorded and replayed.

    python benchmarks/search_replay.py [--instance random-32-n100-stay] [--runs 7]

Solves a bench instance (``comcore.bench.run.instances``) once with the compiled loops,
recording a copy of the arguments of each call of ``search_kernel.search`` (the fleet arrays
change as the solve goes on, so each call's are copied as they were), then runs those calls
again ``--runs`` times and prints the best time, the expansions and the time per expansion —
the kernel without the Python around it, to compare variants of it (session 7: 49 → 34 ms
for the 108 searches of 100 vessels on 32×32, once the loop stopped counting references).
The replayed answers are checked against the recorded ones: a difference is an error.
"""

from __future__ import annotations

import argparse
import copy
import time

from comcore.bench.run import instances
from comcore.planning import compiled
from comcore.planning.solver import solve


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--instance", default="random-32-n100-stay")
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    compiled.prefer()
    from comcore.planning import search_kernel

    by_name = {i.name: i for i in instances(False)}
    scenario = by_name[args.instance].make()
    solve(scenario)  # (the loops loaded and compiled before anything is recorded)
    calls, answers = [], []
    search = search_kernel.search

    def recording(*call):  # type: ignore[no-untyped-def]
        calls.append(copy.deepcopy(call))
        found = search(*call)
        answers.append(_comparable(found))
        return found

    search_kernel.search = recording
    try:
        solve(scenario)
    finally:
        search_kernel.search = search
    best = float("inf")
    for _ in range(args.runs):
        t = time.perf_counter()
        replayed = [search(*call) for call in calls]
        best = min(best, time.perf_counter() - t)
        if [_comparable(found) for found in replayed] != answers:
            raise SystemExit("a replayed search answered differently from the recorded one")
    expansions = sum(int(found[5]) for found in replayed)
    print(
        f"{args.instance}: {len(calls)} searches, {expansions} expansions, best of {args.runs} "
        f"{best * 1e3:.1f} ms, {best / max(1, expansions) * 1e9:.0f} ns an expansion"
    )


def _comparable(found):  # type: ignore[no-untyped-def]
    status, cells, k, penalty, more, expansions = found
    return status, cells.tolist(), k, penalty, more, expansions


if __name__ == "__main__":
    main()
