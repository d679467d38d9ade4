"""The COLREGs-aware space-time planner on its own."""

from comcore.model import AtGoal, Grid, Heading, Scenario, Vessel
from comcore.planning.close_quarters import judge_plan
from comcore.planning.conflicts import iter_conflicts
from comcore.planning.spacetime import SpaceTimePlanner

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
