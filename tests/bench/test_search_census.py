"""benchmarks/search_census.py: every compiled search of a solve counted once, by stage, mode and outcome."""

import pytest

from comcore.planning import compiled, repair
from comcore.planning.solver import solve
from comcore.traffic import transit_scene
from tests.scripts import script

census = script("search_census")

pytestmark = pytest.mark.skipif(not compiled.ENABLED, reason="the compiled loops are not installed")


def test_a_crowds_searches_are_counted_once_each_by_stage_and_put_back(monkeypatch):
    # (small budgets: a crowd on 24 x 24 runs out of them and is planned afresh, as in tests/planning/test_crowds.py)
    monkeypatch.setattr(repair, "STRICT_BUDGET", 200)
    monkeypatch.setattr(repair, "SOFT_BUDGET", 200)
    kept = compiled._loaded
    compiled.prefer()
    try:
        sc = transit_scene(0, width=24, height=24, vessels=50)
        kernels = compiled.loops().search_kernel
        seen = []  # (an independent count: every call of either kernel, and its expansions)

        def seeing(fn):
            def run(*a):
                out = fn(*a)
                seen.append(out[4])
                return out

            return run

        for attr in ("search", "search_reading"):
            monkeypatch.setattr(kernels, attr, seeing(getattr(kernels, attr)))
        seconds, counts = census._census(sc, None)
        # Everything put back as the census found it: the fleet plan, and the kernels (here, the wrappers above).
        assert repair._prioritised.__name__ == "_prioritised"
        assert all("seeing" in getattr(kernels, attr).__qualname__ for attr in ("search", "search_reading"))
        monkeypatch.undo()
        assert solve(sc).paths is not None  # (the solver as it was)
    finally:
        compiled.prefer(kept)
    assert seconds > 0
    stages = {stage for stage, _, _ in counts}
    assert stages == set(census._STAGES)  # a first pass, the fleet plan, and its breaches mended after it
    assert sum(n for n, _, _ in counts.values()) == len(seen)
    assert sum(e for _, e, _ in counts.values()) == sum(seen)
    modes = {mode for _, mode, _ in counts}
    assert {"strict", "soft"} <= modes <= {"strict", "soft", "rules off"}
    # With budgets of 200 (a replan's strict searches share theirs), some searches spend all of it, none more.
    spent = [(n, e) for (_, _, outcome), (n, e, _) in counts.items() if outcome == "budget spent"]
    assert spent and all(0 < e <= 200 * n for n, e in spent)
