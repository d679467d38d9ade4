"""Solution files read back whole: what was solved is what is drawn, checked or exported from its file."""

import json

import pytest

from comcore import load_scenario, solve
from comcore.cli import main
from comcore.demo import scenario_path
from comcore.io.solution_file import read_solution, write_solution
from comcore.model import Grid, Scenario, Vessel
from comcore.traffic import transit_scene


def _round_trip(sol, tmp_path):
    write_solution(sol, tmp_path / "s.json")
    return read_solution(tmp_path / "s.json")


@pytest.mark.parametrize(
    "scenario",
    [
        load_scenario(scenario_path("paper-ten-vessels")),  # holds, a Rule 2(b) departure, both alter
        transit_scene(4, width=16, height=16, vessels=30),
    ],
    ids=lambda s: s.name,
)
def test_a_solution_reads_back_as_it_was_written(tmp_path, scenario):
    sol = solve(scenario)
    back = _round_trip(sol, tmp_path)
    assert back.paths == sol.paths and back.initial_paths == sol.initial_paths
    assert back.encounters == sol.encounters  # steps added, holds and actions included
    assert back.departures == sol.departures and back.unresolved == ()
    assert (back.status, back.iterations, back.method, back.timing) == (
        sol.status,
        sol.iterations,
        sol.method,
        sol.timing,
    )
    assert back.to_dict() | {"nodes": None} == sol.to_dict() | {"nodes": None}


def test_what_is_left_unresolved_reads_back(tmp_path):
    swap = Scenario("swap", Grid(5, 3), (Vessel("a", (1, 1), (4, 1)), Vessel("b", (2, 1), (0, 1))))
    sol = solve(swap, method="paper")
    assert sol.unresolved
    back = _round_trip(sol, tmp_path)
    assert back.unresolved == sol.unresolved
    assert back.to_dict()["unresolved"] == sol.to_dict()["unresolved"]


_ENCOUNTER = {"time": 1, "cell": [0, 0], "vessels": ["a", "b"], "type": "crossing"}


@pytest.mark.parametrize(
    "key, bad, field",
    [
        ("encounters", [_ENCOUNTER | {"steps_added": [1]}], "encounters[0]"),
        ("encounters", [_ENCOUNTER | {"cell": [0.5, 1]}], "encounters[0]"),
        ("encounters", [_ENCOUNTER | {"mending": -1}], "encounters[0]"),
        ("encounters", [_ENCOUNTER | {"mending": "1"}], "encounters[0]"),
        ("departures", [{"time": 1, "vessels": ["a", "b"], "type": "crossing", "rules": "2(b)"}], "departures[0]"),
        ("unresolved", [_ENCOUNTER | {"cell": [0]}], "unresolved[0]"),
        ("unresolved", {"a": 1}, "unresolved"),
        ("iterations", -1, "iterations"),
        ("status", 7, "status: must be 'solved' or 'unresolved', not 7"),
        ("status", "fine", "status"),
        ("timing", "fast", "timing: must map names to seconds"),
        ("timing", {"phase1_s": "1 ms"}, "timing"),
    ],
)
def test_a_bad_record_is_one_line_naming_it(tmp_path, capsys, key, bad, field):
    scenario = scenario_path("paper-crossing")
    write_solution(solve(load_scenario(scenario)), tmp_path / "s.json")
    doc = json.loads((tmp_path / "s.json").read_text())
    doc[key] = bad
    (tmp_path / "s.json").write_text(json.dumps(doc))
    assert main(["plot", str(scenario), str(tmp_path / "s.json"), "-o", str(tmp_path / "p.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{tmp_path / 's.json'}" in err[0] and field in err[0]
    assert not (tmp_path / "p.png").exists()
