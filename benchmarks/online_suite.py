"""Fly random transit traffic online (issue 4's safety figures) and report the worst run.

    python benchmarks/online_suite.py [--seeds 30]

Scenes: ``transit_scene(seed, 7x7 and 15x15, 10 vessels)`` for seeds 0..N-1, each simulated
online (every group member replans from her own view). Prints the smallest hull clearance,
the disagreements and failed replans, and whether every vessel arrived, over all runs.
"""

from __future__ import annotations

import argparse
import time

from comcore.planning import compiled
from comcore.sim.metrics import summarise
from comcore.sim.simulator import simulate
from comcore.traffic import transit_scene


def main() -> None:
    compiled.prefer()  # many scenes in one process: the compiled loops (if installed) from the first
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=30)
    args = ap.parse_args()
    worst, disagreements, failed, not_arrived, runs = None, 0, 0, 0, 0
    t0 = time.perf_counter()
    for side in (7, 15):
        for seed in range(args.seeds):
            s = summarise(simulate(transit_scene(seed, width=side, height=side, vessels=10)))
            runs += 1
            disagreements += s["disagreements"]
            failed += s["failed_replans"]
            not_arrived += not s["all_arrived"]
            if worst is None or s["min_hull_clearance_m"] < worst[0]:
                worst = (s["min_hull_clearance_m"], s["scenario"])
    assert worst is not None
    print(f"{runs} online runs in {time.perf_counter() - t0:.1f} s")
    print(f"smallest hull clearance {worst[0]:.2f} m ({worst[1]})")
    print(f"disagreements {disagreements}, failed replans {failed}, runs where a vessel did not arrive {not_arrived}")


if __name__ == "__main__":
    main()
