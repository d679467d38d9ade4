"""The bench's warm-up loads every compiled loop its timed solves call (comcore.bench.warm)."""

import json
import subprocess
import sys

import pytest

from comcore.planning import compiled

pytestmark = pytest.mark.skipif(not compiled.ENABLED, reason="the compiled loops are not installed")

# In a fresh process (this one has loaded whatever earlier tests called): the warm-up, then each
# bench instance up to 100 vessels on 64 × 64 solved by the solvers the bench runs on it, the loops
# counted around each solve.
_CHILD = """
import json
from comcore.planning import compiled
from comcore.planning.solver import solve
from comcore.bench import run
from comcore.bench.warm import loaded_loops, warm_up

compiled.prefer()
warm_up()
warm = loaded_loops()
missed, solved = [], 0
for inst in run.instances(False):
    if inst.vessels > 100 or inst.side > 64:
        continue
    sc = inst.make()
    for solver in run._ours_on(inst):
        before = loaded_loops()
        solve(sc, **run.SOLVE_ARGS[solver])
        solved += 1
        if loaded_loops() != before:
            missed.append(f"{inst.name} by {solver}: {loaded_loops() - before}")
print(json.dumps({"warm": warm, "missed": missed, "solved": solved}))
"""


def test_after_the_warm_up_no_bench_solve_loads_a_compiled_loop():
    r = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.splitlines()[-1])
    assert out["warm"] > 10  # (the count sees the loops: the search, the looks, the fleet arrays, ...)
    assert out["solved"] >= 40
    assert out["missed"] == []


_ROWS = """
import json, queue
from comcore.planning import compiled
from comcore.bench import run
from comcore.traffic import transit_scene

compiled.prefer()
sc = transit_scene(1, width=32, height=32, vessels=10)
notes = []
for _ in range(2):
    q = queue.Queue()
    run._ours(sc, "comcore", q)
    notes.append(q.get()["note"])
print(json.dumps(notes))
"""


def test_a_bench_row_says_when_its_timing_loaded_a_loop():
    """Without the warm-up, the first timed solve of a process loads the loops and its row says so;
    the second, on loops then loaded, says nothing."""
    r = subprocess.run([sys.executable, "-c", _ROWS], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    first, second = json.loads(r.stdout.splitlines()[-1])
    count, words = first.split(" ", 1)
    assert int(count) > 1 and words == "compiled loops loaded while timed"
    assert second == ""
