from comcore.model import AtGoal, Grid, Heading, Scenario, Vessel
from comcore.planning.validate import validate_plan

SC = Scenario(
    "v",
    Grid(5, 5, obstacles=frozenset({(2, 4)})),
    (
        Vessel("a", (0, 2), (4, 2), Heading.E),
        Vessel("b", (2, 0), (2, 3), Heading.N),
    ),
)


def kinds(paths, sc=SC, **kw):
    return sorted({v.kind for v in validate_plan(sc, paths, **kw)})


GOOD_A = tuple((x, 2) for x in range(5))


def test_valid_plan():
    sc = Scenario("v", SC.grid, (SC.vessels[0],))
    assert validate_plan(sc, {"a": GOOD_A}) == []


def test_each_kind_of_problem_is_named():
    sc = Scenario("v", SC.grid, (SC.vessels[0],))
    assert kinds({"a": ((0, 2), (1, 2), (3, 2), (4, 2))}, sc) == ["jump"]
    assert kinds({"a": ((0, 2), (1, 2), (0, 2), (1, 2), (2, 2), (3, 2), (4, 2))}, sc) == ["reversal"]
    assert kinds({"a": ((0, 2), (1, 2), (1, 2), (2, 2), (3, 2), (4, 2))}, sc) == ["hold"]
    assert kinds({"a": ((0, 2), (1, 2), (1, 2), (2, 2), (3, 2), (4, 2))}, sc, holds_allowed=True) == []
    assert kinds({"a": ((1, 2), (2, 2), (3, 2), (4, 2))}, sc) == ["start"]
    assert kinds({"a": ((0, 2), (1, 2), (2, 2), (3, 2))}, sc) == ["goal"]
    assert kinds({"a": ((0, 2), (0, 1), (0, 0), (1, 0), (1, -1))}, sc) == ["goal", "off-grid"]
    assert kinds({}, sc) == ["missing"]
    assert kinds({"a": GOOD_A, "zz": GOOD_A}, sc) == ["unknown"]


def test_reversal_against_the_initial_heading():
    sc = Scenario("v", Grid(5, 5), (Vessel("a", (2, 2), (1, 2), Heading.E),))
    assert kinds({"a": ((2, 2), (1, 2))}, sc) == ["reversal"]


def test_land():
    sc = Scenario("v", SC.grid, (Vessel("a", (1, 4), (3, 4), Heading.E),))
    assert kinds({"a": ((1, 4), (2, 4), (3, 4))}, sc) == ["land"]


def test_conflicts_under_at_goal():
    a = ((0, 2), (1, 2), (2, 2), (3, 2), (4, 2))
    b = ((2, 0), (2, 1), (2, 2), (2, 3))
    assert kinds({"a": a, "b": b}) == ["vertex"]
    swap_sc = Scenario(
        "s", Grid(5, 1), (Vessel("a", (0, 0), (3, 0), Heading.E), Vessel("b", (3, 0), (0, 0), Heading.W))
    )
    assert kinds({"a": ((0, 0), (1, 0), (2, 0), (3, 0)), "b": ((3, 0), (2, 0), (1, 0), (0, 0))}, swap_sc) == ["swap"]
    stay = Scenario(
        "st",
        Grid(5, 5),
        (Vessel("a", (0, 2), (1, 2), Heading.E), Vessel("b", (1, 4), (1, 0), Heading.S)),
        at_goal=AtGoal.STAY,
    )
    paths = {"a": ((0, 2), (1, 2)), "b": ((1, 4), (1, 3), (1, 2), (1, 1), (1, 0))}
    assert kinds(paths, stay) == ["vertex"]
    leave = Scenario("lv", stay.grid, stay.vessels)
    assert kinds(paths, leave) == []
