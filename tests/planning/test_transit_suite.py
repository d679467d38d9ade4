"""The regression suite of random transit scenes: issue 3's targets, held."""

import json
from pathlib import Path

import pytest

from comcore.io.scenario_file import scenario_from_mapping
from comcore.planning.close_quarters import judge_plan
from comcore.planning.solver import solve
from comcore.planning.validate import validate_plan

SUITE = json.loads((Path(__file__).resolve().parents[1] / "data" / "transit-suite.json").read_text())


@pytest.fixture(scope="module")
def results():
    out = []
    for k, doc in enumerate(SUITE):
        sc = scenario_from_mapping(doc, f"transit-suite[{k}]")
        out.append((sc, solve(sc)))
    return out


def test_nearly_every_scene_is_solved(results):
    solved = sum(sol.solved for _, sol in results)
    assert solved >= 0.99 * len(results)


def test_every_solved_plan_is_valid_and_safe(results):
    for sc, sol in results:
        if sol.solved:
            assert validate_plan(sc, sol.paths, reported_holds=sol.speed_changes()) == [], sc.name


def test_close_quarters_compliance_and_every_breach_reported(results):
    judged = compliant = 0
    for sc, sol in results:
        if not sol.solved:
            continue
        reported = {d.vessels for d in sol.departures}
        for ep in judge_plan(sc, sol.paths):
            if ep.judged:
                judged += 1
                compliant += ep.compliant
                assert ep.compliant or (ep.a, ep.b) in reported, sc.name
    assert judged > 500
    assert compliant >= 0.95 * judged
