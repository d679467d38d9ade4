"""Write the regression suite of transit scenes that tests/planning/test_transit_suite.py runs.

    python benchmarks/make_transit_suite.py

The scenes are kept as scenario files (not only as seeds) so that a change to the
generator never silently changes what the suite holds.
"""

import json
from pathlib import Path

from comcore.io.scenario_file import scenario_to_mapping
from comcore.traffic import transit_mix

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "transit-suite.json"

if __name__ == "__main__":
    scenes = transit_mix(60, seed=7, max_vessels=30, sides=(7, 10, 15, 20))
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps([scenario_to_mapping(s) for s in scenes], separators=(",", ":")) + "\n")
    print(f"wrote {len(scenes)} scenes to {OUT}")
