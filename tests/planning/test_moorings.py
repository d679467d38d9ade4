"""A vessel shut in by moorings (planning/moorings.py): the proof, its compiled twin, and the searches
it lets the repair skip without changing a plan."""

import random

import pytest

from comcore.bench.movingai import movingai_scenario
from comcore.model import AtGoal, Grid
from comcore.planning import compiled, moorings, repair
from comcore.planning.occupancy import FleetIndex
from comcore.planning.solver import solve
from comcore.planning.spacetime import SpaceTimePlanner
from comcore.traffic import random_scene

from .soundness import answer_of

needs_loops = pytest.mark.skipif(not compiled.ENABLED, reason="the compiled loops are not installed")

# A dead end to the south-east, one way in (its mouth, (5, 1)), north-up: her goal is at its end.
#   y=2  . . . . . .
#   y=1  # # # # # .
#   y=0  # # # # # G
POCKET = Grid(6, 3, 10.0, frozenset({(x, y) for x in range(5) for y in (0, 1)}))


@pytest.mark.parametrize(
    ("close", "t0", "shut"),
    [
        ({}, 0, False),  # nothing moored
        ({(5, 1): 6}, 0, True),  # moored in the mouth at step 6, the step she could first be there
        ({(5, 1): 7}, 0, False),  # ... at step 7: she is through at 6
        ({(5, 1): 7}, 1, True),  # ... but not if she sets out a step later
        ({(3, 2): 2}, 0, True),  # moored on her way (one cell wide) before she gets there...
        ({(3, 2): 4}, 0, False),  # ... and after she is past
        ({(0, 2): 0}, 0, False),  # her own start, closed under her (the search's business, not the walk's)
    ],
)
def test_the_walk_finds_a_goal_shut_off_and_only_that(close, t0, shut):
    assert moorings.shut_in(POCKET.is_water, close, (0, 2), t0, (5, 0)) is shut


def test_a_dead_end_has_one_way_in_at_most():
    assert moorings.dead_end(POCKET.is_water, (5, 0))  # (the pocket's end)
    assert moorings.dead_end(
        POCKET.is_water, (0, 2)
    )  # (the row's west end: land to the south, off the grid to the west)
    assert not moorings.dead_end(POCKET.is_water, (2, 2))
    assert not moorings.dead_end(POCKET.is_water, (5, 1))  # (the mouth: the row and the pocket)
    assert not moorings.dead_end(Grid(3, 3).is_water, (0, 0))  # (a corner of open water: two ways)


def test_a_vessel_at_her_goal_is_never_shut_in():
    assert moorings.shut_in(POCKET.is_water, {(5, 1): 0}, (5, 0), 3, (5, 0)) is False


def test_the_closures_are_the_last_cells_at_the_last_steps_the_planned_vessel_left_out():
    plans = {"a": ((0, 0), (1, 0), (2, 0)), "b": ((2, 0),), "me": ((4, 4), (4, 3)), "c": ()}
    assert moorings.closures(plans, "me") == {(2, 0): 0}  # (b moors there from step 0, before a)
    assert moorings.closures(plans, "b") == {(2, 0): 2, (4, 3): 1}


def _walk(rng, grid, start, steps):
    path = [start]
    for _ in range(steps):
        x, y = path[-1]
        moves = [c for c in ((x, y + 1), (x + 1, y), (x, y - 1), (x - 1, y), (x, y)) if grid.is_water(c)]
        path.append(rng.choice(moves))
    return tuple(path)


def _fleets(count):
    """Random small harbours: land, a vessel and the others' plans as random walks, moored where they end."""
    for seed in range(count):
        rng = random.Random(f"moorings/{seed}")
        scene = random_scene(seed, width=8, height=8, vessels=9, land=0.3, at_goal=AtGoal.STAY)
        me, *others = scene.vessels
        plans = {v.id: _walk(rng, scene.grid, v.start, rng.randrange(0, 12)) for v in others}
        yield scene.grid, me, plans, rng.randrange(0, 4)


@needs_loops
def test_the_compiled_walk_answers_as_the_reference_and_never_shuts_in_a_vessel_a_search_can_plan():
    answers = []
    for grid, me, plans, t0 in _fleets(150):
        headings = {me.id: me.heading, **{v: None for v in plans}}
        index = FleetIndex(AtGoal.STAY, headings, plans)
        planner = SpaceTimePlanner(grid, index, headings, AtGoal.STAY, exclude=me.id)
        prefix = (me.start,) * (t0 + 1)  # (holding on her start for t0 steps)
        with compiled.within(False):
            reference = planner.shut_in(me, prefix)
        assert planner.shut_in(me, prefix) is reference
        if reference:  # the search with the rules left out finds nothing, its budget not spent: there is none
            assert planner.plan(me, prefix, strict=False, rules=False, budget=10**6) is None
            assert planner.expansions < 10**6
        answers.append(reference)
    assert 10 <= sum(answers) <= len(answers) - 10  # (both answers given, often)


def _proofs(monkeypatch):
    """The vessels the repair skipped searches for, proven shut in."""
    skipped = []
    no_plan = repair.Work.no_plan

    def counted(self, planner, vessel, prefixes):
        found = no_plan(self, planner, vessel, prefixes)
        if found:
            skipped.append(vessel.id)
        return found

    monkeypatch.setattr(repair.Work, "no_plan", counted)
    return skipped


@pytest.mark.parametrize("loops", [True, False], ids=["compiled", "python"])
def test_the_searches_skipped_change_no_plan(monkeypatch, loops):
    if loops and not compiled.ENABLED:
        pytest.skip("the compiled loops are not installed")
    skipped = _proofs(monkeypatch)
    scenes = [random_scene(seed, width=10, height=10, vessels=20, land=0.3, at_goal=AtGoal.STAY) for seed in range(8)]
    with compiled.within(loops):
        monkeypatch.setattr(repair, "PROVE_AFTER", 1)  # (the proof before every search once one found nothing)
        proven = [answer_of(solve(s)) for s in scenes]
        assert skipped  # (some searches were skipped)
        monkeypatch.setattr(
            repair.Work, "no_plan", lambda self, planner, vessel, prefixes: False
        )  # (every search made)
        searched = [answer_of(solve(s)) for s in scenes]
    assert proven == searched


def test_a_limited_solve_searches_all_the_same(monkeypatch):
    skipped = _proofs(monkeypatch)
    monkeypatch.setattr(repair, "PROVE_AFTER", 1)
    for seed in range(4):
        solve(random_scene(seed, width=10, height=10, vessels=20, land=0.3, at_goal=AtGoal.STAY), max_expansions=10**9)
    assert not skipped  # (the expansions a skipped search would spend are not known: none skipped)


@needs_loops
def test_on_movingai_the_vessel_shut_in_is_not_searched_for_again(monkeypatch):
    # 80 agents on random-32-32-20: a goal in a pocket whose mouth is another's goal (docs/bench.md, Session 27).
    crowd = movingai_scenario("random-32-32-20.map", "random-32-32-20-random-1.scen", 80)
    skipped = _proofs(monkeypatch)
    searched = []
    plan = SpaceTimePlanner.plan

    def counted(self, vessel, prefix, **kw):
        found = plan(self, vessel, prefix, **kw)
        searched.append(self.expansions)
        return found

    monkeypatch.setattr(SpaceTimePlanner, "plan", counted)
    proven = answer_of(solve(crowd))
    with_proofs = len(searched)
    assert proven[0] == "solved" and "a0042" in skipped
    searched.clear()
    monkeypatch.setattr(repair.Work, "no_plan", lambda self, planner, vessel, prefixes: False)
    assert answer_of(solve(crowd)) == proven
    assert with_proofs + 5 <= len(searched)  # (at least five searches skipped)
