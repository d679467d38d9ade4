"""Step 4 of the solution list: rounds of mending a finished plan's breaches (``repair.MENDING_ROUNDS``).

Each round goes over the fleet once more, every vessel uncertified; it is kept only if the plan
then departs from the rules fewer times, else the plan before it is restored.
"""

import pytest

from comcore.planning import repair
from comcore.planning.solver import solve
from comcore.traffic import harbour_scene, transit_mix

from .soundness import assert_sound

ROUNDS = repair.MENDING_ROUNDS
# Scenes with departures left by the list without the rounds (and some with none).
SCENES = [
    *transit_mix(24, seed=11, max_vessels=25, sides=(7, 10, 15, 20)),
    harbour_scene(0, width=32, height=32, vessels=30),
    harbour_scene(1, width=16, height=16, vessels=14),
]


def _solved(sc, rounds, monkeypatch):
    monkeypatch.setattr(repair, "MENDING_ROUNDS", rounds)
    sol = solve(sc)
    assert_sound(sc, sol)
    return sol


def test_a_round_is_kept_only_if_it_departs_fewer_times_else_the_plan_is_as_before(monkeypatch):
    """Round by round: fewer departures, or the very plan (and list) of the round before."""
    fewer = 0
    for sc in SCENES:
        by_rounds = [_solved(sc, r, monkeypatch) for r in (0, 1, 2)]
        for before, after in zip(by_rounds, by_rounds[1:], strict=False):
            if not before.departures:  # (a calm plan never starts a round)
                assert after.paths == before.paths and after.encounters == before.encounters
            elif len(after.departures) < len(before.departures):
                fewer += 1
                assert after.encounters[: len(before.encounters)] == before.encounters  # (the round's, after)
            else:
                assert after.paths == before.paths and after.encounters == before.encounters
    assert fewer >= 3


def test_the_harbour_mouth_s_departures_are_mended(monkeypatch):
    """A breakwater with a two-cell mouth, 30 vessels: 8 departures without the rounds, none with."""
    sc = SCENES[-2]
    assert len(_solved(sc, 0, monkeypatch).departures) == 8
    assert _solved(sc, ROUNDS, monkeypatch).departures == ()


@pytest.mark.parametrize("rounds", [1, 2])
def test_a_round_under_a_work_limit_counts_its_searches(monkeypatch, rounds):
    """The rounds spend the solve's expansions like any search: a solve within its limit is the
    unlimited one, rounds and all; past it, unresolved with the limit named."""
    sc = SCENES[-2]
    monkeypatch.setattr(repair, "MENDING_ROUNDS", rounds)
    free = solve(sc)
    assert solve(sc, max_expansions=10**9).paths == free.paths
    short = solve(sc, max_expansions=150_000)
    assert short.status == "unresolved" and short.unresolved[0].reason.startswith(repair.SEARCH_LIMIT)


def test_the_rounds_replans_are_said_to_be_theirs_in_the_file_the_words_and_the_figure(tmp_path):
    from comcore.io.solution_file import read_solution, write_solution
    from comcore.report import explain_encounter
    from comcore.viz.figure import _encounter_label

    sc = SCENES[-2]
    sol = solve(sc)
    rounds = [e for e in sol.encounters if e.mending]
    assert rounds and {e.mending for e in rounds} <= set(range(1, ROUNDS + 1))
    assert all(e.mending == 0 for e in sol.encounters[: len(sol.encounters) - len(rounds)])  # (the rounds come last)
    write_solution(sol, tmp_path / "s.json")
    back = read_solution(tmp_path / "s.json")
    assert back.encounters == sol.encounters
    assert all("mending" not in e.to_dict() for e in sol.encounters if not e.mending)  # (the file as before)
    e = rounds[0]
    assert f", mending round {e.mending} over the finished plan: " in explain_encounter(e)
    assert _encounter_label(1, e).endswith(f"(mending {e.mending})")


def test_the_rounds_can_be_turned_off_from_the_command_line(tmp_path, capsys):
    import json

    import yaml

    from comcore.cli import main
    from comcore.io.scenario_file import scenario_to_mapping

    sc = SCENES[-2]
    f = tmp_path / "harbour.yaml"
    f.write_text(yaml.safe_dump(scenario_to_mapping(sc)))
    plans = {}
    for rounds in ("0", "2"):
        out = tmp_path / f"r{rounds}.json"
        assert main(["solve", str(f), "--mending-rounds", rounds, "-o", str(out)]) == 0
        plans[rounds] = json.loads(out.read_text())
    assert plans["0"]["paths"] == {v: [list(c) for c in p] for v, p in solve(sc, mending_rounds=0).paths.items()}
    assert len(plans["0"]["departures"]) == 8 and plans["2"]["departures"] == []
    capsys.readouterr()
    assert main(["solve", str(f), "--mending-rounds", "-1", "-o", str(tmp_path / "x.json")]) == 2
    assert capsys.readouterr().err.strip() == "comcore: error: --mending-rounds: must be from 0 to 10, not -1"
    assert not (tmp_path / "x.json").exists()
    for bad in (-1, 1.5, 2.0, True, "2"):  # (a float that is whole is refused too: a count of rounds)
        with pytest.raises(ValueError, match="mending_rounds must be a whole number from 0"):
            solve(sc, mending_rounds=bad)  # type: ignore[arg-type]
