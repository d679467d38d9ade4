"""Speed never changes an answer: the plans of a fixed suite, frozen, must come out identical."""

import json

import pytest

from tests.scripts import ROOT, script

FROZEN = json.loads((ROOT / "tests" / "data" / "plans-regression.json").read_text())
maker = script("make_plan_regression")


@pytest.mark.parametrize("name, scenario", list(maker.suite()), ids=lambda v: v if isinstance(v, str) else "")
def test_plan_is_unchanged(name, scenario):
    from comcore.planning.solver import solve

    assert maker.fingerprint(solve(scenario)) == FROZEN[name]
