import pytest

from comcore.errors import NoPathError
from comcore.model import Grid, Heading, Vessel
from comcore.planning.astar import HeadingAStar, plan_all
from comcore.planning.validate import motion_violations

astar = HeadingAStar()


def test_straight_line_when_clear():
    p = astar.find_path(Grid(7, 7), Vessel("a", (0, 3), (6, 3), Heading.E))
    assert p == tuple((x, 3) for x in range(7))


def test_goal_behind_needs_a_loop_not_a_reversal():
    # Facing east, goal one cell west: the shortest legal path turns three times (3 moves).
    p = astar.find_path(Grid(5, 5), Vessel("a", (2, 2), (1, 2), Heading.E))
    assert len(p) - 1 == 3
    assert not motion_violations(Vessel("a", (2, 2), (1, 2), Heading.E), p)


def test_free_first_move_without_heading():
    p = astar.find_path(Grid(5, 5), Vessel("a", (2, 2), (1, 2)))
    assert p == ((2, 2), (1, 2))


def test_optimal_around_land():
    land = frozenset({(2, y) for y in range(0, 4)})
    p = astar.find_path(Grid(5, 5, obstacles=land), Vessel("a", (0, 0), (4, 0), Heading.N))
    assert len(p) - 1 == 4 + 4 + 4  # up to row 4, across, and down
    assert all(c not in land for c in p)


def test_dead_end_facing_the_wrong_way_has_no_path():
    # A 1-wide channel: facing into the dead end, the vessel can never turn round.
    land = frozenset({(x, 1) for x in range(5)} | {(x, 3) for x in range(5)} | {(0, 2)})
    grid = Grid(5, 5, obstacles=land)
    with pytest.raises(NoPathError) as info:
        astar.find_path(grid, Vessel("stuck", (2, 2), (4, 2), Heading.W))
    assert info.value.vessel_id == "stuck"


def test_start_is_goal():
    assert astar.find_path(Grid(3, 3), Vessel("a", (1, 1), (1, 1), Heading.N)) == ((1, 1),)


def test_plan_all_is_in_id_order_and_deterministic():
    vs = (Vessel("b", (0, 0), (4, 4)), Vessel("a", (4, 0), (0, 4)))
    assert list(plan_all(Grid(5, 5), vs)) == ["a", "b"]
    assert plan_all(Grid(5, 5), vs) == plan_all(Grid(5, 5), vs[::-1])
