"""The compiled loops against pure Python, on the same instances: CPU time and the plans.

    python benchmarks/compiled_ab.py [--runs 3]

Each instance is solved in a fresh process per mode (``COMCORE_PURE_PYTHON=1`` for pure
Python), best of ``--runs`` CPU times after one warm-up solve (so numba's loading is not
timed), and the plans' fingerprints compared: a difference is an error, not a result.
Prints a markdown table.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

INSTANCES = (
    "paper-ten-vessels",
    "transit-32-n10-l0",
    "random-32-n50-stay",
    "random-32-n100-stay",
    "transit-64-n100-l10",
    "transit-256-n500-l0",
    "random-256-n1000-leave",
)

_CHILD = """
import hashlib, json, sys, time
from comcore.bench.run import instances
from comcore.planning import compiled
from comcore.planning.solver import solve
compiled.prefer()  # (small instances too: the loops are loaded by the warm-up solve, not timed)
by_name = {i.name: i for i in instances(False)}
out = {}
for name in sys.argv[2].split(","):
    sc = by_name[name].make()
    sol = solve(sc)
    best = None
    for _ in range(int(sys.argv[1])):
        t = time.process_time()
        sol = solve(sc)
        dt = time.process_time() - t
        best = dt if best is None else min(best, dt)
    key = repr((sol.status, sorted(sol.paths.items()), [repr(e) for e in sol.encounters],
                [repr(d) for d in sol.departures]))
    out[name] = {"s": best, "phase1_s": sol.timing["phase1_s"], "plan": hashlib.sha1(key.encode()).hexdigest()[:12]}
print(json.dumps(out))
"""


def measure(runs: int, pure: bool) -> dict:  # type: ignore[type-arg]
    env = dict(os.environ)
    env.pop("COMCORE_PURE_PYTHON", None)
    if pure:
        env["COMCORE_PURE_PYTHON"] = "1"
    done = subprocess.run(
        [sys.executable, "-c", _CHILD, str(runs), ",".join(INSTANCES)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    python, fast = measure(args.runs, True), measure(args.runs, False)
    print("| instance | pure Python | compiled | speed-up | phase 1 (Python → compiled) | same plan |")
    print("|---|---|---|---|---|---|")
    for name in INSTANCES:
        p, f = python[name], fast[name]
        same = "yes" if p["plan"] == f["plan"] else "**NO**"
        print(
            f"| {name} | {p['s'] * 1e3:.1f} ms | {f['s'] * 1e3:.1f} ms | {p['s'] / f['s']:.1f} × "
            f"| {p['phase1_s'] * 1e3:.1f} → {f['phase1_s'] * 1e3:.1f} ms | {same} |"
        )
    if any(python[n]["plan"] != fast[n]["plan"] for n in INSTANCES):
        sys.exit("the compiled loops changed a plan")


if __name__ == "__main__":
    main()
