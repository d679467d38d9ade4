"""The paper's worked examples (SPEC §2), exactly — by both methods — and the literal method's limits."""

import pytest

from comcore.model import AtGoal, Grid, Heading, Scenario, Vessel
from comcore.planning.solver import solve
from comcore.planning.validate import validate_plan

BOTH = pytest.mark.parametrize("method", ["paper", "comcore"])


@BOTH
def test_worked_head_on(paper, method):
    sol = solve(paper("paper-head-on"), method=method)
    assert sol.status == "solved"
    assert sol.paths["red"] == ((0, 3), (1, 3), (2, 3), (2, 2), (3, 2), (4, 2), (4, 3), (5, 3), (6, 3))
    assert sol.paths["blue"] == ((6, 3), (5, 3), (4, 3), (4, 4), (3, 4), (2, 4), (2, 3), (1, 3), (0, 3))
    assert sol.initial_paths["red"] == tuple((x, 3) for x in range(7))
    (e,) = sol.encounters
    assert (e.time, e.cell, e.type, e.give_way, e.stand_on, e.rules) == (3, (3, 3), "head-on", None, None, ("14",))
    assert sol.iterations == 1


@BOTH
def test_worked_crossing(paper, method):
    sol = solve(paper("paper-crossing"), method=method)
    assert sol.status == "solved"
    assert sol.paths["red"] == ((0, 3), (1, 3), (2, 3), (2, 2), (3, 2), (3, 3), (4, 3), (5, 3), (6, 3))
    assert sol.paths["blue"] == tuple((3, y) for y in range(7))
    (e,) = sol.encounters
    assert (e.type, e.give_way, e.stand_on) == ("crossing", "red", "blue")


@BOTH
def test_one_step_variants(paper, method):
    h = solve(paper("paper-head-on-one-step"), method=method)
    assert h.solved and h.encounters[0].time == 1
    c = solve(paper("paper-crossing-one-step"), method=method)
    assert c.solved and (c.encounters[0].give_way, c.encounters[0].stand_on) == ("blue", "red")
    assert c.paths["red"] == c.initial_paths["red"]  # the stand-on keeps her course


@BOTH
def test_ten_vessels(paper, method):
    sc = paper("paper-ten-vessels")
    sol = solve(sc, method=method)
    assert sol.solved and len(sol.encounters) >= 5
    assert {e.type for e in sol.encounters} == {"head-on", "crossing"}
    assert validate_plan(sc, sol.paths, reported_holds=sol.speed_changes()) == []
    if method == "paper":
        assert sol.speed_changes() == {}  # the paper's manoeuvres never hold


@BOTH
def test_solution_list_keeps_every_node(paper, method):
    sol = solve(paper("paper-ten-vessels"), method=method)
    assert len(sol.nodes) == sol.iterations + 1
    assert sol.nodes[-1].conflict is None
    assert sol.node_paths(0) == sol.initial_paths
    assert sol.node_paths(len(sol.nodes) - 1) == sol.paths
    for node in sol.nodes[:-1]:
        assert node.conflict is not None and node.encounter is not None and node.splices


def test_paper_swap_is_never_solved():
    # Reciprocal courses one cell apart: they would swap cells between steps 0 and 1.
    sc = Scenario("swap", Grid(5, 3), (Vessel("a", (1, 1), (4, 1), Heading.E), Vessel("b", (2, 1), (0, 1), Heading.W)))
    sol = solve(sc, method="paper")
    assert sol.status == "unresolved"
    (u,) = sol.unresolved
    assert u.conflict.kind.value == "swap" and "swap" in u.reason


def test_paper_head_on_along_the_border_has_no_sea_room():
    sc = Scenario(
        "border", Grid(7, 3), (Vessel("a", (0, 0), (6, 0), Heading.E), Vessel("b", (6, 0), (0, 0), Heading.W))
    )
    sol = solve(sc, method="paper")
    assert sol.status == "unresolved"
    assert "no sea room" in sol.unresolved[0].reason and sol.unresolved[0].type == "head-on"


def test_paper_conflict_at_a_goal_has_no_window():
    sc = Scenario("goal", Grid(7, 7), (Vessel("a", (0, 3), (3, 3), Heading.E), Vessel("b", (3, 0), (3, 6), Heading.N)))
    sol = solve(sc, method="paper")
    assert sol.status == "unresolved" and "no collision window" in sol.unresolved[0].reason


def test_paper_stay_vessel_blocking_a_path_is_unresolved_not_solved():
    sc = Scenario(
        "stay",
        Grid(7, 7),
        (Vessel("a", (2, 3), (3, 3), Heading.E), Vessel("b", (3, 0), (3, 6), Heading.N)),
        at_goal=AtGoal.STAY,
    )
    sol = solve(sc, method="paper")
    assert sol.status == "unresolved"


def test_iteration_bound_is_honoured(paper):
    sol = solve(paper("paper-ten-vessels"), method="paper", max_iterations=2)
    assert sol.status == "unresolved" and sol.iterations == 2
    assert "iteration bound" in sol.unresolved[0].reason


def test_to_dict_is_the_contract(paper):
    d = solve(paper("paper-head-on")).to_dict()
    assert d["method"] == "comcore" and d["speed_changes"] == {} and d["departures"] == []
    assert list(d)[:9] == [
        "format",
        "scenario",
        "status",
        "paths",
        "initial_paths",
        "encounters",
        "unresolved",
        "iterations",
        "timing",
    ]
    assert d["format"] == "comcore.solution/1" and d["scenario"] == "paper-head-on"
    assert d["paths"]["red"] == [[0, 3], [1, 3], [2, 3], [2, 2], [3, 2], [4, 2], [4, 3], [5, 3], [6, 3]]
    assert d["encounters"] == [
        {
            "time": 3,
            "cell": [3, 3],
            "vessels": ["blue", "red"],
            "type": "head-on",
            "give_way": None,
            "stand_on": None,
            "rules": ["14"],
            "manoeuvre": "both alter to starboard",
            "conflict": "vertex",
            "steps_added": {"blue": 2, "red": 2},
            "holds": {},
            "actions": {"blue": "starboard", "red": "starboard"},
        }
    ]
    assert d["unresolved"] == [] and d["iterations"] == 1
    assert set(d["timing"]) == {"phase1_s", "phase2_s"}


def test_replans_past_their_budgets_take_the_safe_plan_and_report_its_breaches(monkeypatch):
    """With no expansions allowed for keeping the rules, every replan takes the shortest safe plan:
    the fleet's plan is still valid and safe, and each breach left is reported as a departure."""
    from comcore.planning import repair
    from comcore.planning.close_quarters import judge_plan
    from comcore.traffic import transit_scene

    monkeypatch.setattr(repair, "STRICT_BUDGET", 0)
    monkeypatch.setattr(repair, "SOFT_BUDGET", 0)
    named = 0
    for seed in range(6):
        sc = transit_scene(seed, width=10, height=10, vessels=12)
        sol = solve(sc)
        assert sol.solved, sol.unresolved
        assert validate_plan(sc, sol.paths, holds_allowed=True) == []
        breached = [e for e in judge_plan(sc, sol.paths) if e.judged and not e.compliant]
        assert len(sol.departures) == len(breached)
        named += len(sol.departures)
    # The last resorts were taken (no other plan is within budgets of 0: the fleet plan is made of
    # them), and their breaches named. A replan that then finds a vessel's own plan again records
    # nothing (docs/colregs.md, step 2): until session 25 it was a "rule-2b-departure" of 0 steps.
    assert named > 0


@pytest.mark.parametrize("enabled", [True, False])
def test_the_cycle_collector_is_left_as_it_was(enabled):
    import gc

    from comcore.errors import NoPathError

    was = gc.isenabled()
    try:
        (gc.enable if enabled else gc.disable)()
        head_on = Scenario(
            "h", Grid(7, 7), (Vessel("a", (0, 3), (6, 3), Heading.E), Vessel("b", (6, 3), (0, 3), Heading.W))
        )
        assert solve(head_on).solved
        assert gc.isenabled() is enabled
        walled = Scenario(
            "w", Grid(3, 3, obstacles=frozenset({(1, 0), (1, 1), (1, 2)})), (Vessel("a", (0, 0), (2, 2)),)
        )
        with pytest.raises(NoPathError):
            solve(walled)
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()


@pytest.mark.parametrize("budget", [None, 0])
def test_prioritised_planning_gives_every_vessel_a_safe_plan(monkeypatch, budget):
    """The last step of the solution list: each vessel planned from her start around those before
    her. With the budgets at 0 every search past the first takes the shortest safe plan."""
    from comcore.planning import repair
    from comcore.planning.conflicts import iter_conflicts
    from comcore.traffic import transit_scene

    if budget is not None:
        monkeypatch.setattr(repair, "STRICT_BUDGET", budget)
        monkeypatch.setattr(repair, "SOFT_BUDGET", budget)
    sc = transit_scene(3, width=10, height=10, vessels=12)
    plans = repair._prioritised(sc, {v.id: v for v in sc.vessels})
    assert plans is not None and set(plans) == {v.id for v in sc.vessels}
    assert all(plans[v.id][0] == v.start and plans[v.id][-1] == v.goal for v in sc.vessels)
    assert not list(iter_conflicts(plans, sc.at_goal))
    assert validate_plan(sc, plans, holds_allowed=True) == []


def test_fallbacks_run_only_when_no_vessel_of_the_problem_keeps_the_rules(monkeypatch):
    from comcore.planning import repair
    from comcore.traffic import transit_scene

    problems: list[list[tuple[bool, bool]]] = []  # per replanned problem: (compliant asked, plan found)
    real_replan, real_one = repair._replan, repair._replan_one

    def replan(*args, compliant, **kw):
        found = real_replan(*args, compliant=compliant, **kw)
        problems[-1].append((compliant, found is not None))
        return found

    def replan_one(*args, **kw):
        problems.append([])
        return real_one(*args, **kw)

    monkeypatch.setattr(repair, "_replan", replan)
    monkeypatch.setattr(repair, "_replan_one", replan_one)
    for side, seed, n in ((10, 0, 6), (10, 23, 6), (10, 17, 8), (10, 1, 12), (7, 0, 8), (7, 3, 8)):
        assert solve(transit_scene(seed, width=side, height=side, vessels=n)).solved
    spared = [p for p in problems if p[:2] == [(True, False), (True, True)]]
    assert spared and all(len(p) == 2 for p in spared)  # the second vessel complied: no fallback ran
    for attempts in problems:
        if any(not compliant for compliant, _ in attempts):
            assert not any(found for compliant, found in attempts if compliant)
    assert any(not compliant for p in problems for compliant, _ in p)  # and fallbacks do run


def test_a_vessel_that_cannot_beat_the_plan_in_hand_is_not_searched(monkeypatch):
    """In a head-on either vessel may act and the cheaper plan wins: the second vessel is not
    searched when even her straightest plan would not be cheaper — and the fleet plans are the
    same as when every candidate is searched."""
    from comcore.planning import repair
    from comcore.traffic import random_scene, transit_scene

    scenes = [transit_scene(s, width=16, height=16, vessels=12) for s in range(6)]
    scenes += [random_scene(s, width=24, height=24, vessels=40) for s in range(3)]
    searched = []
    real_replan = repair._replan

    def replan(scenario, vessel, *args, **kwargs):
        searched.append(vessel.id)
        return real_replan(scenario, vessel, *args, **kwargs)

    monkeypatch.setattr(repair, "_replan", replan)
    skipping = [solve(sc) for sc in scenes]
    fewer = len(searched)
    searched.clear()
    monkeypatch.setattr(repair, "_fewest_cells", lambda vessel: -1)  # no bound: every candidate searched
    every = [solve(sc) for sc in scenes]
    assert len(searched) > fewer  # the bound spared some searches
    for a, b in zip(skipping, every, strict=True):
        assert (a.paths, a.encounters, a.departures) == (b.paths, b.encounters, b.departures)


@pytest.mark.parametrize("limit", [1, 40, 300, 2000])
def test_the_search_limit_bounds_the_work_of_a_solve(monkeypatch, paper, limit):
    """The expansions of every search of the solve together stay within ``max_expansions``; a solve
    stopped by it says so, is the same every time, and a limit it never reaches changes nothing."""
    from comcore.planning import spacetime

    sc = paper("paper-ten-vessels")
    free = solve(sc)
    spent = []
    real = spacetime.SpaceTimePlanner.plan

    def plan(self, *args, **kwargs):
        before = self.expansions
        found = real(self, *args, **kwargs)
        spent.append(self.expansions - before)
        return found

    monkeypatch.setattr(spacetime.SpaceTimePlanner, "plan", plan)
    limited = solve(sc, max_expansions=limit)
    assert sum(spent) <= limit
    again = solve(sc, max_expansions=limit)
    assert (again.status, again.paths, again.encounters) == (limited.status, limited.paths, limited.encounters)
    if sum(spent[: len(spent) // 2]) < limit:  # the limit never reached: as if there were none
        assert limited.solved and (limited.paths, limited.encounters) == (free.paths, free.encounters)
    else:
        (u,) = limited.unresolved
        assert f"search limit reached ({limit} expansion{'' if limit == 1 else 's'} in all)" in u.reason


def test_the_search_limit_is_met_by_the_fleet_plan_of_a_larger_scene(monkeypatch):
    from comcore.traffic import random_scene

    sc = random_scene(3, width=24, height=24, vessels=40)
    free = solve(sc)
    assert free.solved and free.encounters
    assert solve(sc, max_expansions=10**7).paths == free.paths
    cut = solve(sc, max_expansions=50)
    assert not cut.solved and "search limit reached" in cut.unresolved[0].reason


@pytest.mark.parametrize(
    "grid, fleet, field, problem",
    [
        (Grid(5, 5), [("a", (7, 0), (1, 1))], "vessel 'a'.start", "[7, 0] is off the 5x5 grid"),
        (Grid(5, 5), [("a", (0, 0), (1, -1))], "vessel 'a'.goal", "[1, -1] is off the 5x5 grid"),
        (Grid(5, 5, 10.0, frozenset({(0, 0)})), [("a", (0, 0), (1, 1))], "vessel 'a'.start", "[0, 0] is on land"),
        (Grid(5, 5, 10.0, frozenset({(1, 1)})), [("a", (0, 0), (1, 1))], "vessel 'a'.goal", "[1, 1] is on land"),
        (Grid(5, 5), [("a", (0, 0), (1, 1)), ("a", (2, 2), (3, 3))], "vessel 'a'.id", "duplicate id 'a'"),
        (Grid(5, 5), [("a", (0, 0), (1, 1)), ("b", (0, 0), (3, 3))], "vessel 'b'.start", "is also the start of 'a'"),
    ],
)
def test_a_fleet_made_in_code_that_breaks_its_grid_is_named_not_planned(grid, fleet, field, problem):
    """It used to end in "internal error: a conflict-free plan failed validation"."""
    from comcore.errors import ScenarioError

    sc = Scenario("made", grid, tuple(Vessel(i, s, g) for i, s, g in fleet))
    with pytest.raises(ScenarioError) as info:
        solve(sc)
    assert info.value.source == "scenario 'made'" and info.value.field == field and problem in info.value.problem


@pytest.mark.parametrize("last", [0, 1, 3, 9, 40])
def test_a_strict_replan_starts_from_each_lookback_once_latest_first(last):
    from comcore.planning.repair import _LOOKBACK, _starts

    for entry in range(-2, 50):
        want = sorted({max(0, min(entry - d, last)) for d in _LOOKBACK} | {0}, reverse=True)
        assert _starts(entry, last) == want, (entry, last)
