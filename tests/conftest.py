"""Shared helpers for the suite."""

from __future__ import annotations

import pytest

from comcore.demo import scenario_path
from comcore.io.scenario_file import load_scenario
from comcore.planning import compiled

# The suite solves hundreds of scenes in one process: compiled (with numba installed) from the
# first, small ones too, so the frozen plans and the whole solves are held in the compiled mode.
# tests/planning/test_compiled.py checks that a fresh process leaves small solves in Python.
compiled.prefer()


@pytest.fixture
def paper():
    """Load one of the paper's shipped scenarios by name."""
    return lambda name: load_scenario(scenario_path(name))
