"""Freeze the plans of a fixed suite, so that speed work can prove it changed no answer.

    python benchmarks/make_plan_regression.py

Writes tests/data/plans-regression.json: per scene, the status and a SHA-256 of the
canonical JSON of its paths (and of its encounters). tests/planning/test_plan_regression.py
solves the suite again and compares. Regenerate only when a change of answers is intended,
and say so in the commit.
"""

import hashlib
import json
from pathlib import Path

from comcore.demo import DEMO_SCENARIOS, scenario_path
from comcore.io.scenario_file import load_scenario
from comcore.model.scenario import AtGoal
from comcore.planning.solver import solve
from comcore.traffic import random_scene, transit_mix

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "plans-regression.json"


def suite():
    for name in DEMO_SCENARIOS:
        yield name, load_scenario(scenario_path(name))
    for k, sc in enumerate(transit_mix(40, seed=11, max_vessels=25, sides=(7, 10, 15, 20))):
        yield f"transit-{k}", sc
    for k in range(8):
        yield f"random-stay-{k}", random_scene(k, width=12, height=12, vessels=12, at_goal=AtGoal.STAY)


def fingerprint(sol) -> dict:
    paths = json.dumps({v: [list(c) for c in p] for v, p in sorted(sol.paths.items())}, separators=(",", ":"))
    encounters = json.dumps([e.to_dict() for e in sol.encounters], sort_keys=True, separators=(",", ":"))
    return {
        "status": sol.status,
        "paths": hashlib.sha256(paths.encode()).hexdigest(),
        "encounters": hashlib.sha256(encounters.encode()).hexdigest(),
    }


if __name__ == "__main__":
    doc = {name: fingerprint(solve(sc)) for name, sc in suite()}
    OUT.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    print(f"froze {len(doc)} plans in {OUT}")
