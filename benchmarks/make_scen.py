"""Make random MovingAI scenario files for maps that came without the benchmark's own.

    python benchmarks/make_scen.py MAP [MAP ...] [--seed 1] [--count N] [-o FOLDER]

For each map file, ``<map>-comcore-<seed>.scen`` in ``FOLDER`` (default: beside the map), made as
the benchmark's random files are (:mod:`comcore.bench.random_scen`): half the largest open
region's cells, up to 1 000 agents, unless ``--count``. The files shipped in
``src/comcore/data/mapf`` were made by

    cd src/comcore/data/mapf
    python ../../../../benchmarks/make_scen.py empty-32-32.map room-32-32-4.map random-64-64-10.map \
        warehouse-10-20-10-2-1.map den312d.map

and making them again gives the same bytes (a test holds one of them so).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from comcore.bench.movingai import read_map
from comcore.bench.random_scen import random_agents, scen_text
from comcore.io.atomic import write_text_atomic


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("maps", nargs="+", type=Path, metavar="MAP")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=None)
    ap.add_argument("-o", "--out", type=Path, default=None, metavar="FOLDER")
    args = ap.parse_args()
    for path in args.maps:
        began = time.perf_counter()
        grid = read_map(path)
        pairs = random_agents(grid, args.seed, count=args.count)
        target = (args.out or path.parent) / f"{path.stem}-comcore-{args.seed}.scen"
        write_text_atomic(target, scen_text(grid, path.name, pairs))
        print(f"{target}: {len(pairs)} agents ({time.perf_counter() - began:.1f} s)")


if __name__ == "__main__":
    main()
