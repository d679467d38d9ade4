"""A search asked again on the same plans is answered as it was (repair.Work.search, FleetIndex.answers)."""

import pytest

from comcore.bench.movingai import movingai_scenario
from comcore.model import AtGoal
from comcore.planning.occupancy import FleetIndex
from comcore.planning.solver import solve
from comcore.planning.spacetime import SpaceTimePlanner

from .soundness import answer_of


def test_the_memo_holds_only_answers_of_the_plans_as_they_are():
    index = FleetIndex(AtGoal.LEAVE, {"a": None, "b": None}, {"a": ((0, 0), (1, 0)), "b": ((5, 5), (5, 4))})
    index.answers()["k"] = 1
    assert index.answers() == {"k": 1}
    index.set("a", ((0, 0), (0, 1)))
    assert index.answers() == {}  # (a plan changed: every answer dropped)
    index.answers()["k"] = 2
    index.remove("b")
    assert index.answers() == {}


@pytest.fixture(scope="module")
def crowd():
    # 80 agents on MovingAI's random-32-32-20: its rounds of mending ask the same searches again, on
    # plans no round changed, 40 000 expansions at a time (docs/bench.md, Session 26).
    return movingai_scenario("random-32-32-20.map", "random-32-32-20-random-1.scen", 80)


@pytest.mark.parametrize("limit", [None, 450_000, 650_000])
def test_answers_given_again_change_no_plan_and_spend_what_the_search_did(crowd, monkeypatch, limit):
    searched = []
    plan = SpaceTimePlanner.plan

    def counted(self, vessel, prefix, **kw):
        searched.append(vessel.id)
        return plan(self, vessel, prefix, **kw)

    monkeypatch.setattr(SpaceTimePlanner, "plan", counted)
    kept = answer_of(solve(crowd, max_expansions=limit))
    with_memo = len(searched)
    searched.clear()
    monkeypatch.setattr(FleetIndex, "answers", lambda self: {})  # (nothing kept: every search made)
    fresh = answer_of(solve(crowd, max_expansions=limit))
    assert kept == fresh  # the same plan, or the same place where the limit stopped it
    if limit is None:
        assert kept[0] == "solved" and with_memo < len(searched)  # (and some searches not made again)
    else:
        assert kept[0] == "unresolved" and "search limit reached" in kept[4][0]["reason"]
