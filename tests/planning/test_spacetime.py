"""The COLREGs-aware space-time planner on its own."""

import random

from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.model import AtGoal, Grid, Heading, Scenario, Vessel
from comcore.planning.astar import plan_all
from comcore.planning.close_quarters import NOT_JUDGED, judge_plan
from comcore.planning.conflicts import iter_conflicts
from comcore.planning.spacetime import SpaceTimePlanner, _dominates
from comcore.planning.tracks import Track
from comcore.traffic import transit_scene

E, W, N = Heading.E, Heading.W, Heading.N


GRID7 = Grid(7, 7)


def planner(fixed, headings, grid=GRID7, at_goal=AtGoal.LEAVE):
    return SpaceTimePlanner(grid, fixed, headings, at_goal)


def test_head_on_replan_passes_port_to_port():
    blue = tuple((x, 3) for x in range(6, -1, -1))
    red = Vessel("red", (0, 3), (6, 3), E)
    path, breaches = planner({"blue": blue}, {"blue": W}).plan(red, (red.start,))
    assert breaches == 0 and path[0] == red.start and path[-1] == red.goal
    sc = Scenario("h", Grid(7, 7), (red, Vessel("blue", (6, 3), (0, 3), W)))
    assert all(e.compliant for e in judge_plan(sc, {"red": path, "blue": blue}))
    assert min(y for _, y in path) < 3  # red went south: her starboard side


def test_give_way_slows_down_to_pass_astern():
    blue = tuple((3, y) for y in range(7))
    red = Vessel("red", (0, 3), (6, 3), E)
    path, _ = planner({"blue": blue}, {"blue": N}).plan(red, (red.start,))
    assert any(path[t] == path[t - 1] for t in range(1, len(path)))  # a hold: a speed change
    assert all(y == 3 for _, y in path)  # and no detour


def test_swap_is_refused_even_when_the_others_already_collide():
    # a and b share (2, 0) at t=0 (their own conflict); a then moves into me's cell: moving into
    # (2, 0) at once would swap with a, so me must go round.
    a = ((2, 0), (3, 0), (4, 0))
    b = ((2, 0), (2, 1), (2, 2))
    me = Vessel("me", (3, 0), (0, 0), W)
    found = planner({"a": a, "b": b}, {"a": E, "b": N}, grid=Grid(5, 3)).plan(me, (me.start,), strict=False)
    assert found is not None
    assert found[0][1] != (2, 0)
    paths = {"a": a, "b": b, "me": found[0]}
    assert not [c for c in iter_conflicts(paths) if "me" in c.vessels]


def test_stay_goal_waits_until_nobody_passes_it():
    # other passes through (3, 3) at t=3; under stay, me must not moor there before that.
    other = tuple((3, y) for y in range(7))
    me = Vessel("me", (1, 3), (3, 3), E)
    path, _ = planner({"other": other}, {"other": N}, at_goal=AtGoal.STAY).plan(me, (me.start,))
    assert len(path) - 1 > 3 and path[-1] == (3, 3)


def test_no_plan_when_boxed_in():
    land = frozenset({(1, 0), (0, 1), (1, 1)})
    me = Vessel("me", (0, 0), (2, 2), None)
    assert planner({}, {}, grid=Grid(3, 3, obstacles=land)).plan(me, (me.start,)) is None


def test_budget_bounds_the_search_and_expansions_are_counted():
    blue = tuple((x, 3) for x in range(6, -1, -1))
    red = Vessel("red", (0, 3), (6, 3), E)
    p = planner({"blue": blue}, {"blue": W})
    assert p.plan(red, (red.start,), budget=2) is None
    assert p.expansions == 2
    found = p.plan(red, (red.start,))
    assert found is not None and found[1] == 0
    assert p.expansions > 2 + len(found[0]) - 1  # the detour took more than one expansion a step


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(3, 9), st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]))
def test_breaches_counted_along_a_plan_equal_the_searchs_own(seed, n, at_goal):
    """The soft search adds breaches move by move; the safety-alone search counts them afterwards
    along its plan: the two counts agree on the soft plan, and the safety-alone plan is safe."""
    sc = transit_scene(seed, width=8, height=8, vessels=n, at_goal=at_goal)
    if len({v.goal for v in sc.vessels}) < len(sc.vessels):
        return
    paths = plan_all(sc.grid, sc.vessels)
    me = sc.vessels[0]
    others = {v: p for v, p in paths.items() if v != me.id}
    headings = {v.id: v.heading for v in sc.vessels}
    p = SpaceTimePlanner(sc.grid, others, headings, at_goal, exclude=me.id)
    course = int(me.heading) if me.heading is not None else 4
    eps = p._episodes_along(Track((me.start,), me.heading, at_goal), 0) if me.heading is not None else ()
    soft = p.plan(me, (me.start,), strict=False)
    if soft is not None:
        assert p._breaches(soft[0], 0, course, eps) == soft[1]
    safe = p.plan(me, (me.start,), strict=False, rules=False)
    if soft is not None:
        assert safe is not None
    if safe is not None:
        path, breaches = safe
        assert path[0] == me.start and path[-1] == me.goal
        assert breaches == p._breaches(path, 0, course, eps)
        assert not [c for c in iter_conflicts({**others, me.id: path}, at_goal) if me.id in c.vessels]


@settings(max_examples=150, deadline=None)
@given(
    st.integers(0, 10_000),
    st.integers(3, 10),
    st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]),
    st.sampled_from(["soft", "safety", "phase-1"]),
)
def test_the_searchs_step_rule_counts_the_judges_breaches_along_any_plan(seed, n, at_goal, which):
    """The search keeps an episode that is not judged, or is judged no more (the other vessel has
    arrived), without its entry courses — so that states differing only in those are one. Along
    any plan of hers, its count of breaches is still the judge's (``judge_plan``, her episodes)."""
    sc = transit_scene(seed, width=8, height=8, vessels=n, at_goal=at_goal)
    if len({v.goal for v in sc.vessels}) < len(sc.vessels):
        return
    paths = plan_all(sc.grid, sc.vessels)
    me = sc.vessels[seed % n]
    others = {v: p for v, p in paths.items() if v != me.id}
    headings = {v.id: v.heading for v in sc.vessels}
    p = SpaceTimePlanner(sc.grid, others, headings, at_goal, exclude=me.id)
    if which == "phase-1":
        path = paths[me.id]
    else:
        found = p.plan(me, (me.start,), strict=False, rules=which == "soft")
        if found is None:
            return
        path = found[0]
    if me.heading is None:
        return  # (no course at the start: the search's count begins with her first move)
    if [c for c in iter_conflicts({**others, me.id: path}, at_goal) if me.id in c.vessels]:
        return  # (a phase-1 plan may share a cell: the judge sees one vessel there)
    eps = p._episodes_along(Track((me.start,), me.heading, at_goal), 0)
    # Pair by pair (the others' own conflicts would hide a vessel from the judge).
    judged = [ep for w in others for ep in judge_plan(sc, {w: others[w], me.id: path})]
    mine = [t for ep in judged for t, _, _ in ep.breaches if t > 0]
    assert p._breaches(path, 0, int(me.heading), eps) == len(mine)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 10_000), st.integers(3, 10), st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]))
def test_a_state_whose_episodes_bind_no_more_keeps_every_move_the_other_keeps(seed, n, at_goal):
    """The search drops a state when one closed at the same cell, course and step has episodes
    that bind no more (each not judged, or the same). Sound because that order is kept along
    any moves: here a walk of hers, and at a step of it her episodes with some made not judged —
    from there on the freer ones breach no more at any step and still bind no more."""
    sc = transit_scene(seed, width=8, height=8, vessels=n, at_goal=at_goal)
    me = sc.vessels[seed % n]
    if me.heading is None:
        return
    others = {v: p for v, p in plan_all(sc.grid, sc.vessels).items() if v != me.id}
    p = SpaceTimePlanner(sc.grid, others, {v.id: v.heading for v in sc.vessels}, at_goal, exclude=me.id)
    rng = random.Random(seed)
    cell, course = me.start, int(me.heading)
    eps = p._episodes_along(Track((me.start,), me.heading, at_goal), 0)
    freer, split = None, rng.randrange(1, 12)
    for t in range(1, 25):
        moves = [(course + turn) % 4 for turn in (0, 1, 3)] + [None]  # ahead, starboard, port, hold
        h = rng.choice(moves)
        nxt = cell if h is None else (cell[0] + (0, 1, 0, -1)[h], cell[1] + (1, 0, -1, 0)[h])
        if not sc.grid.is_water(nxt):
            h, nxt = None, cell
        course = course if h is None else h
        eps, breaches = p._step(eps, cell, course, nxt, t)
        if freer is not None:
            freer, fewer = p._step(freer, cell, course, nxt, t)
            assert fewer <= breaches
            assert _dominates(freer, eps)
        cell = nxt
        if t == split:
            freer = tuple((e[0], NOT_JUDGED, 0, 0) if rng.random() < 0.5 else e for e in eps)
            assert _dominates(freer, eps) and _dominates(eps, eps)
            if freer != eps:
                assert not _dominates(eps, freer)  # (a judged episode binds more than none)
