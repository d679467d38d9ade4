"""The hard cases of issue 3, each solved, valid, safe, and judged by the close-quarters rules."""

import pytest

from comcore.model import AtGoal, Grid, Heading, Scenario, Vessel
from comcore.planning.close_quarters import judge_plan
from comcore.planning.solver import solve
from comcore.planning.validate import validate_plan
from comcore.traffic import transit_scene

E, W, N, S = Heading.E, Heading.W, Heading.N, Heading.S


def solved_and_safe(sc: Scenario):
    sol = solve(sc)
    assert sol.status == "solved", [u.reason for u in sol.unresolved]
    assert validate_plan(sc, sol.paths, reported_holds=sol.speed_changes()) == []
    judged = [e for e in judge_plan(sc, sol.paths) if e.judged]
    reported = {d.vessels for d in sol.departures}
    for ep in judged:
        assert ep.compliant or (ep.a, ep.b) in reported  # a breach is always reported as a departure
    return sol, judged


def test_swap_on_reciprocal_courses_both_alter_to_starboard():
    sc = Scenario("swap", Grid(5, 3), (Vessel("a", (1, 1), (4, 1), E), Vessel("b", (2, 1), (0, 1), W)))
    sol, judged = solved_and_safe(sc)
    (e,) = sol.encounters
    assert (e.conflict, e.type, e.manoeuvre) == ("swap", "head-on", "both alter to starboard")
    assert sol.paths["a"][:4] == ((1, 1), (1, 0), (2, 0), (3, 0))  # a (eastbound) goes south: her starboard
    assert sol.paths["b"][:4] == ((2, 1), (2, 2), (1, 2), (0, 2))  # b (westbound) goes north: hers
    assert all(ep.compliant for ep in judged) and not sol.departures


def test_head_on_along_the_border():
    # a's starboard side is off the grid: b alters to starboard and a stands on; they pass port to port.
    sc = Scenario("border", Grid(7, 3), (Vessel("a", (0, 0), (6, 0), E), Vessel("b", (6, 0), (0, 0), W)))
    sol, judged = solved_and_safe(sc)
    assert judged and all(ep.compliant for ep in judged) and not sol.departures
    assert sol.paths["a"] == sol.initial_paths["a"]


def channel(width_cells: int, length: int = 9) -> Grid:
    """Open basins of three columns at both ends joined by a channel ``width_cells`` wide."""
    height = width_cells + 4
    lo = (height - width_cells) // 2
    land = {(x, y) for x in range(3, 3 + length) for y in range(height) if not lo <= y < lo + width_cells}
    return Grid(3 + length + 3, height, obstacles=frozenset(land))


def test_three_cell_wide_channel_with_traffic_both_ways():
    g = channel(3)
    xe = g.width - 1
    sc = Scenario(
        "channel-3",
        g,
        (
            Vessel("east1", (0, 2), (xe, 2), E),
            Vessel("east2", (0, 4), (xe, 4), E),
            Vessel("west1", (xe, 2), (0, 2), W),
            Vessel("west2", (xe, 4), (0, 4), W),
        ),
    )
    sol, _ = solved_and_safe(sc)
    assert sol.encounters


def test_one_cell_wide_channel_with_traffic_both_ways():
    # No room to pass inside: one vessel must wait in her basin (a speed change) for the other.
    g = channel(1)
    xe = g.width - 1
    sc = Scenario("channel-1", g, (Vessel("east", (0, 2), (xe, 2), E), Vessel("west", (xe, 2), (0, 2), W)))
    sol, _ = solved_and_safe(sc)
    assert sum(len(p) for p in sol.paths.values()) > sum(len(p) for p in sol.initial_paths.values())


def test_four_vessels_converging_on_one_cell():
    sc = Scenario(
        "four",
        Grid(7, 7),
        (
            Vessel("e", (0, 3), (6, 3), E),
            Vessel("w", (6, 3), (0, 3), W),
            Vessel("n", (3, 0), (3, 6), N),
            Vessel("s", (3, 6), (3, 0), S),
        ),
    )
    sol, judged = solved_and_safe(sc)
    assert len(sol.encounters) >= 2
    assert sum(ep.compliant for ep in judged) >= len(judged) - 1


def test_crossing_whose_conflict_lies_on_a_goal():
    sc = Scenario("goal", Grid(7, 7), (Vessel("a", (0, 3), (3, 3), E), Vessel("b", (3, 0), (3, 6), N)))
    sol, judged = solved_and_safe(sc)
    assert all(ep.compliant for ep in judged)
    # a has b on her starboard side: a gives way and b keeps her course.
    assert sol.paths["b"] == sol.initial_paths["b"]


def test_stay_vessel_is_an_obstruction_to_keep_clear_of():
    # a moors on (3, 6) at t=1, far from b; b, bound north through (3, 6), keeps clear of her.
    sc = Scenario(
        "stay", Grid(7, 10), (Vessel("a", (2, 6), (3, 6), E), Vessel("b", (3, 0), (3, 9), N)), at_goal=AtGoal.STAY
    )
    sol, _ = solved_and_safe(sc)
    assert sol.paths["a"] == ((2, 6), (3, 6))
    assert (3, 6) not in sol.paths["b"]
    (e,) = sol.encounters
    assert (e.type, e.give_way, e.manoeuvre) == ("obstruction", "b", "keep-clear")


def test_vessel_arriving_on_a_track_ahead_waits_as_give_way():
    # a would moor on b's track two cells ahead of her: a has b on her starboard side and waits.
    sc = Scenario(
        "arrive", Grid(7, 7), (Vessel("a", (2, 3), (3, 3), E), Vessel("b", (3, 0), (3, 6), N)), at_goal=AtGoal.STAY
    )
    sol, judged = solved_and_safe(sc)
    assert sol.paths["b"] == sol.initial_paths["b"]
    assert sol.speed_changes()["a"] and all(ep.compliant for ep in judged)


@pytest.mark.parametrize("seed", range(3))
def test_stay_traffic(seed):
    solved_and_safe(transit_scene(seed, width=10, height=10, vessels=12, at_goal=AtGoal.STAY))


@pytest.mark.parametrize("seed", range(3))
def test_twenty_vessels_on_seven_by_seven(seed):
    sc = transit_scene(seed, width=7, height=7, vessels=20)
    assert len(sc.vessels) == 20
    solved_and_safe(sc)


def test_shared_goal_under_stay_is_unresolved_at_once():
    sc = Scenario(
        "same", Grid(5, 5), (Vessel("a", (0, 2), (4, 2), E), Vessel("b", (2, 0), (4, 2), N)), at_goal=AtGoal.STAY
    )
    sol = solve(sc)
    assert sol.status == "unresolved" and "both bound for [4, 2]" in sol.unresolved[0].reason
