"""The close-quarters judge: the definition of issue 3, case by case."""

from comcore.model import AtGoal, Grid, Heading, Scenario, Vessel
from comcore.planning.close_quarters import judge_plan

E, W, N, S = Heading.E, Heading.W, Heading.N, Heading.S


GRID9 = Grid(9, 9)


def judge(vessels, paths, at_goal=AtGoal.LEAVE, grid=GRID9):
    sc = Scenario("cq", grid, tuple(vessels), at_goal)
    return [e for e in judge_plan(sc, paths)]


def row(y, xs):
    return tuple((x, y) for x in xs)


def test_head_on_port_to_port_is_compliant():
    # The worked example: red detours south, blue north; when abeam each has the other to port.
    red = ((0, 3), (1, 3), (2, 3), (2, 2), (3, 2), (4, 2), (4, 3), (5, 3), (6, 3))
    blue = ((6, 3), (5, 3), (4, 3), (4, 4), (3, 4), (2, 4), (2, 3), (1, 3), (0, 3))
    (ep,) = judge([Vessel("red", (0, 3), (6, 3), E), Vessel("blue", (6, 3), (0, 3), W)], {"red": red, "blue": blue})
    assert ep.type == "head-on" and ep.compliant


def test_starboard_to_starboard_in_adjacent_lanes_is_a_breach():
    a = row(3, range(0, 9))
    b = row(2, range(8, -1, -1))  # westbound one lane south of the eastbound a: on a's starboard side
    (ep,) = judge([Vessel("a", a[0], a[-1], E), Vessel("b", b[0], b[-1], W)], {"a": a, "b": b})
    assert ep.type == "head-on" and not ep.compliant
    assert ep.breaches[0][1] == "14"


def test_port_to_port_in_adjacent_lanes_is_compliant():
    a = row(3, range(0, 9))
    b = row(4, range(8, -1, -1))
    (ep,) = judge([Vessel("a", a[0], a[-1], E), Vessel("b", b[0], b[-1], W)], {"a": a, "b": b})
    assert ep.compliant


def test_give_way_crossing_ahead_of_the_stand_on_is_a_breach():
    # a eastbound on y=4 crosses x=4 at t=4; b northbound on x=4 is at y=2 then: a is two cells ahead of her.
    a = row(4, range(0, 9))
    b = ((4, 0), (4, 1), (4, 2), (4, 3), (4, 4), (4, 5), (4, 6), (4, 7), (4, 8))
    vessels = [Vessel("a", a[0], a[-1], E), Vessel("b", b[0], b[-1], N)]
    paths = {"a": a, "b": b[:2] + b[1:]}  # b holds once: a crosses two cells ahead of her at t=4
    eps = judge(vessels, paths)
    (ep,) = [e for e in eps if e.judged]
    assert ep.type == "crossing" and ep.give_way == "a" and ep.stand_on == "b"
    assert any(rule == "15" for _, rule, _ in ep.breaches)


def test_give_way_passing_astern_is_compliant():
    # The worked crossing: red gives way and passes astern of blue.
    red = ((0, 3), (1, 3), (2, 3), (2, 2), (3, 2), (3, 3), (4, 3), (5, 3), (6, 3))
    blue = tuple((3, y) for y in range(7))
    (ep,) = judge([Vessel("red", (0, 3), (6, 3), E), Vessel("blue", (3, 0), (3, 6), N)], {"red": red, "blue": blue})
    assert (ep.type, ep.give_way, ep.stand_on, ep.compliant) == ("crossing", "red", "blue", True)


def test_stand_on_that_turns_in_close_quarters_is_a_breach():
    red = row(3, range(0, 7))  # eastbound
    blue = ((3, 0), (3, 1), (4, 1), (5, 1), (6, 1))  # northbound from red's starboard side, then turns east
    vs = [Vessel("red", (0, 3), (6, 3), E), Vessel("blue", (3, 0), (6, 1), N)]
    (ep,) = judge(vs, {"red": red, "blue": blue})
    assert ep.type == "crossing" and ep.give_way == "red" and ep.stand_on == "blue"
    assert {rule for _, rule, _ in ep.breaches} == {"17"}  # blue, stand-on, turned while red was close


def test_moored_vessel_is_not_an_encounter():
    a = ((2, 2), (3, 2))  # moors at (3, 2) at t=1
    b = tuple((x, 4) for x in range(8, -1, -1))
    (ep,) = judge([Vessel("a", (2, 2), (3, 2), E), Vessel("b", (8, 4), (0, 4), W)], {"a": a, "b": b}, AtGoal.STAY)
    assert ep.type == "not-judged"


def test_same_course_is_not_judged():
    a = row(3, range(0, 6))
    b = row(4, range(1, 7))
    (ep,) = judge([Vessel("a", (0, 3), (5, 3), E), Vessel("b", (1, 4), (6, 4), E)], {"a": a, "b": b})
    assert ep.type == "not-judged"
