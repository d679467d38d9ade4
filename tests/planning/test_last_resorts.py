"""A last-resort answer kept by :mod:`comcore.planning.last_resorts` is the search made again.

The searches' budgets are cut (``repair.STRICT_BUDGET`` and ``SOFT_BUDGET``) so that crowded
scenes fall back on the last resort often, and its repeats are kept: each answer given again is
checked against a fresh search on the fleet as it is (plan, expansions, breaches), and whole
solves against the same solves with nothing kept.
"""

import numpy as np
import pytest

from comcore.model import AtGoal
from comcore.planning import compiled as compiled_switch
from comcore.planning import repair
from comcore.planning.last_resorts import LastResorts, _Kept
from comcore.planning.occupancy import FleetIndex
from comcore.planning.solver import solve
from comcore.planning.tracks import Track
from comcore.traffic import random_scene, transit_scene

from .test_compiled import _fingerprint as _plans

pytest.importorskip("numba")

SCENES = [transit_scene(s, width=24, height=24, vessels=50) for s in range(3)] + [
    transit_scene(1, width=32, height=32, vessels=80),
    random_scene(0, width=12, height=12, vessels=40, at_goal=AtGoal.STAY),
]


@pytest.fixture
def crowded(monkeypatch):
    """Small budgets (last resorts come often), the compiled loops on, and every memo made recorded."""
    monkeypatch.setattr(repair, "STRICT_BUDGET", 200)
    monkeypatch.setattr(repair, "SOFT_BUDGET", 200)
    before, loaded = compiled_switch.ENABLED, compiled_switch._loaded
    compiled_switch.ENABLED = True
    compiled_switch.prefer()
    made = []
    init = LastResorts.__init__

    def recorded(self, *a, **kw):
        init(self, *a, **kw)
        made.append(self)

    monkeypatch.setattr(LastResorts, "__init__", recorded)
    yield made
    compiled_switch.ENABLED = before
    compiled_switch.prefer(loaded)


def _fingerprint(result):
    """The plans, their records and (what a solve with ``max_expansions`` answers) its nodes."""
    return (*_plans(result), [repr(n) for n in result.nodes])


def test_every_answer_given_again_is_what_a_fresh_search_finds(crowded, monkeypatch):
    checked = []
    answer = LastResorts.answer

    def checking(self, planner, vessel, limit):
        kept = answer(self, planner, vessel, limit)
        if kept is not None:
            before = planner.expansions
            fresh = planner.plan(vessel, (vessel.start,), strict=False, rules=False, budget=limit)
            spent = planner.expansions - before
            planner.expansions = before
            assert fresh is not None
            assert kept == (fresh[0], spent)
            assert planner.breaches_from_start(vessel, fresh[0]) == fresh[1]
            checked.append(vessel.id)
        return kept

    monkeypatch.setattr(LastResorts, "answer", checking)
    for scenario in SCENES:
        solve(scenario)
    assert len(checked) >= 10  # (the scenes give them: 20 with these budgets)
    assert sum(m.hits for m in crowded) == len(checked)


@pytest.mark.parametrize("max_expansions", [None, 10_000])
def test_a_solve_is_the_same_whether_its_last_resorts_are_kept_or_searched_again(crowded, monkeypatch, max_expansions):
    kept = [_fingerprint(solve(s, max_expansions=max_expansions)) for s in SCENES]
    assert sum(m.hits for m in crowded) > 0
    monkeypatch.setattr(LastResorts, "answer", lambda *a: None)
    searched = [_fingerprint(solve(s, max_expansions=max_expansions)) for s in SCENES]
    assert kept == searched


def _track(cells, at_goal=AtGoal.LEAVE):
    return Track(tuple(cells), None, at_goal)


def test_a_changed_step_is_probed_where_a_move_out_of_an_expanded_state_reads_it():
    """Her plan east along row 2 of a 6 x 6 grid, then the same with step 3 one cell north: the
    probes are the two cells of step 3 and their four neighbours, at steps 2 and 3 — the states a
    move into the cell (from step 2) or a swap with it (at step 3) is judged from."""
    w = h = 6
    old = _track([(0, 2), (1, 2), (2, 2), (3, 2), (4, 2)])
    new = _track([(0, 2), (1, 2), (2, 2), (2, 3), (3, 3)])
    memo = LastResorts(FleetIndex(AtGoal.LEAVE, {}), w, h)
    probes = {int(p) for p in memo._probes(old, new, t_static=10)}

    def at(x, y, t):
        return (t * h + y) * w + x

    changed = [((3, 2), 3), ((2, 3), 3), ((4, 2), 4), ((3, 3), 4)]
    want = {
        at(x + dx, y + dy, t - dt)
        for (x, y), t in changed
        for dt in (0, 1)
        for dx, dy in ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1))
    }
    assert probes == want
    # capped at the step the fleet stands still from, as the search folds its states
    capped = {int(p) for p in memo._probes(old, new, t_static=3)}
    assert capped == {
        at(x + dx, y + dy, min(t - dt, 3))
        for x, y, t in [(c[0][0], c[0][1], c[1]) for c in changed]
        for dt in (0, 1)
        for dx, dy in ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1))
    }


@pytest.mark.parametrize("at_goal", [AtGoal.LEAVE, AtGoal.STAY])
def test_a_plan_made_longer_is_probed_after_her_old_end(at_goal):
    """Gone (``leave``) or moored on her goal (``stay``) after her end: a plan that now ends later is
    probed where it differs from what the old one put there, gone or moored."""
    w = h = 6
    old = _track([(0, 2), (1, 2), (2, 2)], at_goal)
    new = _track([(0, 2), (0, 3), (1, 3), (2, 3), (2, 2)], at_goal)
    memo = LastResorts(FleetIndex(at_goal, {}), w, h)
    probes = {int(p) for p in memo._probes(old, new, t_static=10)}
    at = lambda x, y, t: (t * h + y) * w + x  # noqa: E731
    assert at(2, 3, 3) in probes and at(2, 3, 2) in probes  # her new step 3
    # her step 4 on her goal: gone before under leave (a change), moored there before under stay (none)
    assert (at(2, 2, 4) in probes) == (at_goal is AtGoal.LEAVE)
    assert at(1, 2, 1) in probes  # her old step 1
    assert at(5, 5, 3) not in probes


def test_a_kept_answer_is_refused_once_a_change_touches_what_it_read():
    w = h = 6
    index = FleetIndex(AtGoal.LEAVE, {"a": None}, {"a": ((0, 2), (1, 2), (2, 2), (3, 2), (4, 2))})
    memo = LastResorts(index, w, h)
    at = lambda x, y, t: (t * h + y) * w + x  # noqa: E731
    reads = np.array(sorted({at(0, 0, 0), at(1, 0, 1), at(2, 4, 2)}), np.int64)
    kept = _Kept(dict(index.tracks), 10, None, 5, ((0, 0), (1, 0)), reads)
    assert memo._unread(kept, "me")  # nothing changed
    index.set("a", ((0, 2), (1, 2), (2, 2), (3, 2), (3, 3)))  # her step 4 moved: read nowhere near
    assert memo._unread(kept, "me")
    index.set("a", ((0, 2), (1, 2), (2, 2), (2, 3), (3, 3)))  # and step 3 to (2, 3): next to (2, 4) of step 2
    assert not memo._unread(kept, "me")
    assert memo._unread(kept, "a")  # her own plan is not read


def test_nothing_is_kept_where_the_searches_run_in_python(crowded):
    """The Python search says nothing of what it read: no memo there, and the same plans."""
    fast = _fingerprint(solve(SCENES[3]))
    made = len(crowded)
    assert made and sum(m.hits for m in crowded) > 0
    with compiled_switch.within(False):
        python = _fingerprint(solve(SCENES[3]))
    assert len(crowded) == made
    assert python == fast


@pytest.mark.parametrize(
    "change",
    ["none", "t_static", "last_visit", "limit"],
)
def test_a_kept_answer_is_given_only_for_the_same_step_of_standing_still_goal_and_budget(change):
    """What the search reads besides the cells: the step from which the fleet stands still (it
    folds its states there), the goal's last visit by another vessel under ``stay``, and its budget."""
    from types import SimpleNamespace

    w = h = 6
    index = FleetIndex(AtGoal.STAY, {"a": None}, {"a": ((0, 2), (1, 2), (2, 2))})
    memo = LastResorts(index, w, h)
    me = SimpleNamespace(id="me", goal=(1, 2))  # (her goal on a's way: last visited at step 1)
    planner = SimpleNamespace(t_static=2, stay=True)
    memo.keep(planner, me, ((0, 0), (1, 0)), 7, np.array([0], np.int64))
    limit = 7
    if change == "t_static":
        planner.t_static = 3
    elif change == "last_visit":
        me.goal = (2, 2)  # (a moors there: visited for good)
    elif change == "limit":
        limit = 6
    given = memo.answer(planner, me, limit)
    assert given == ((((0, 0), (1, 0)), 7) if change == "none" else None)
    assert memo.hits == (change == "none")
