"""benchmarks/kernel_floor.py: the compiled calls of a solve, recorded by phase and replayed faithfully."""

import pytest

from comcore.planning import compiled
from tests.scripts import script

floor = script("kernel_floor")

pytestmark = pytest.mark.skipif(not compiled.ENABLED, reason="the compiled loops are not installed")


def test_every_compiled_call_of_a_solve_is_recorded_by_phase_and_replays_as_it_ran(paper):
    from comcore.planning import solver

    kept = compiled._loaded
    compiled.prefer()
    try:
        scene = paper("paper-ten-vessels")
        measured, calls = floor._solve_and_record(scene, runs=2)
        answer = solver.solve(scene)
    finally:
        compiled.prefer(kept)
    assert measured["phase1_s"] > 0 and measured["phase2_s"] > 0
    names = {phase: [kernel.__name__ for kernel, _ in made] for phase, made in calls.items()}
    assert names["phase 1"] == ["find_paths"]  # every vessel's A* in one call, nothing else
    kernel, call = calls["phase 1"][0]
    cells, offsets, failed = kernel(*call)  # (replayed: the fleet's paths end to end, in id order)
    lengths = [len(answer.initial_paths[v]) for v in sorted(answer.initial_paths)]
    assert failed == -1 and (offsets[1:] - offsets[:-1]).tolist() == lengths
    searches = [call for kernel, call in calls["phase 2"] if kernel.__name__ == "search"]
    assert len(searches) >= answer.iterations  # (every replan searches at least once)
    assert "plan_clean" in names["other"]  # the validation of the answer: neither phase
    # Everything put back: the solver's phases and the kernels.
    assert solver.plan_all.__name__ == "plan_all" and solver.repair.__name__ == "repair"
    assert "recording" not in repr(compiled.loops().search_kernel.search)
    # A replayed call does the same work on its copy: the recorded search answers as it did.
    kernel = compiled.loops().search_kernel.search
    first, again = kernel(*searches[0]), kernel(*searches[0])
    assert [first[0], first[3], first[4]] == [again[0], again[3], again[4]]
    assert first[1].tolist() == again[1].tolist() and first[0] > 0
    assert floor._hot(kernel, searches[0], 3) > 0
