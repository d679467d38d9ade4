"""Shared helpers for the suite."""

from __future__ import annotations

import pytest

from comcore.demo import scenario_path
from comcore.io.scenario_file import load_scenario


@pytest.fixture
def paper():
    """Load one of the paper's shipped scenarios by name."""
    return lambda name: load_scenario(scenario_path(name))
