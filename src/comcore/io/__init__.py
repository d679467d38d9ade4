"""File I/O around the planning core: scenarios, solutions, atomic writes."""

from comcore.io.scenario_file import load_scenario, scenario_from_mapping, scenario_to_mapping
from comcore.io.solution_file import read_solution_paths, solution_json, write_solution

__all__ = [
    "load_scenario",
    "read_solution_paths",
    "scenario_from_mapping",
    "scenario_to_mapping",
    "solution_json",
    "write_solution",
]
