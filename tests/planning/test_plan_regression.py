"""Speed never changes an answer: the plans of a fixed suite, frozen, must come out identical."""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FROZEN = json.loads((ROOT / "tests" / "data" / "plans-regression.json").read_text())
_spec = importlib.util.spec_from_file_location("make_plan_regression", ROOT / "benchmarks" / "make_plan_regression.py")
maker = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(maker)


@pytest.mark.parametrize("name, scenario", list(maker.suite()), ids=lambda v: v if isinstance(v, str) else "")
def test_plan_is_unchanged(name, scenario):
    from comcore.planning.solver import solve

    assert maker.fingerprint(solve(scenario)) == FROZEN[name]
