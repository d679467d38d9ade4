"""Same scenario, same plan: whatever the order of the vessels, whatever the hash seed."""

import json
import os
import random
import subprocess
import sys

import yaml

from comcore.demo import scenario_path
from comcore.io.scenario_file import load_scenario, scenario_from_mapping
from comcore.planning.solver import solve


def test_vessel_order_in_the_file_does_not_matter():
    doc = yaml.safe_load(scenario_path("paper-ten-vessels").read_text())
    reference = solve(load_scenario(scenario_path("paper-ten-vessels")))
    rng = random.Random(7)
    for _ in range(5):
        rng.shuffle(doc["vessels"])
        sol = solve(scenario_from_mapping(doc, "shuffled.yaml"))
        assert sol.paths == reference.paths
        assert sol.encounters == reference.encounters


def test_hash_seed_does_not_matter(tmp_path):
    outs = []
    for seed in ("0", "1", "12345"):
        out = tmp_path / f"s{seed}.json"
        subprocess.run(
            [sys.executable, "-m", "comcore.cli", "solve", str(scenario_path("paper-ten-vessels")), "-o", str(out)],
            check=True,
            capture_output=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
        )
        doc = json.loads(out.read_text())
        doc.pop("timing")
        outs.append(doc)
    assert outs[0] == outs[1] == outs[2]
