from comcore.model import AtGoal
from comcore.model.conflict import ConflictKind
from comcore.planning.conflicts import earliest_conflict, iter_conflicts, position


def test_vertex_conflict():
    paths = {"red": ((0, 3), (1, 3), (2, 3), (3, 3)), "blue": ((6, 3), (5, 3), (4, 3), (3, 3))}
    c = earliest_conflict(paths)
    assert c.kind is ConflictKind.VERTEX and c.time == 3 and c.cell == (3, 3) and c.vessels == ("blue", "red")


def test_swap_is_a_conflict():
    paths = {"a": ((0, 0), (1, 0), (2, 0), (3, 0)), "b": ((3, 0), (2, 0), (1, 0), (0, 0))}
    c = earliest_conflict(paths)
    assert c.kind is ConflictKind.SWAP
    assert c.time == 1 and {c.cell, c.other_cell} == {(1, 0), (2, 0)}


def test_swap_orders_between_steps():
    # A swap between 1 and 2 comes before a vertex conflict at 2 and after one at 1.
    paths = {
        "a": ((0, 0), (1, 0), (2, 0)),
        "b": ((3, 0), (2, 0), (1, 0)),
        "c": ((5, 5), (5, 6), (6, 6)),
        "d": ((7, 6), (7, 7), (6, 6)),
    }
    kinds = [(c.kind, c.time) for c in iter_conflicts(paths)]
    assert kinds == [(ConflictKind.SWAP, 1), (ConflictKind.VERTEX, 2)]


def test_leave_and_stay():
    paths = {"a": ((0, 0), (1, 0)), "b": ((1, 2), (1, 1), (1, 0))}
    assert earliest_conflict(paths, AtGoal.LEAVE) is None
    c = earliest_conflict(paths, AtGoal.STAY)
    assert c.time == 2 and c.cell == (1, 0)
    assert position(paths["a"], 5, AtGoal.LEAVE) is None
    assert position(paths["a"], 5, AtGoal.STAY) == (1, 0)


def test_three_in_one_cell_gives_each_pair():
    paths = {v: (s, (1, 1)) for v, s in (("a", (0, 1)), ("b", (1, 0)), ("c", (2, 1)))}
    pairs = [c.vessels for c in iter_conflicts(paths)]
    assert pairs == [("a", "b"), ("a", "c"), ("b", "c")]
    assert earliest_conflict(paths).vessels == ("a", "b")
