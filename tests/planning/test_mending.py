"""Step 4 of the solution list: rounds of mending a finished plan's breaches (``repair.MENDING_ROUNDS``).

Each round goes over the fleet once more, every vessel uncertified; it is kept only if the plan
then departs from the rules fewer times, else the plan before it is restored.
"""

import pytest

from comcore.planning import repair
from comcore.planning.close_quarters import judge_plan
from comcore.planning.conflicts import iter_conflicts
from comcore.planning.solver import solve
from comcore.planning.validate import validate_plan
from comcore.traffic import harbour_scene, transit_mix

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
    assert sol.solved
    assert not validate_plan(sc, sol.paths, reported_holds=sol.speed_changes())
    assert next(iter_conflicts(sol.paths, sc.at_goal), None) is None  # safe
    assert len(sol.departures) == sum(1 for e in judge_plan(sc, sol.paths) if e.judged and not e.compliant)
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
