"""The occupancy index, updated plan by plan, must equal one built from scratch."""

from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.model import AtGoal
from comcore.planning.occupancy import FleetIndex

from .strategies import walks

paths = walks(7)
ops = st.lists(st.tuples(st.sampled_from(["a", "b", "c", "d"]), st.one_of(st.none(), paths)), min_size=1, max_size=12)


def change(index: FleetIndex, current: dict, vid: str, path) -> None:
    """Set ``vid``'s plan to ``path`` in the index and in ``current`` (``None``: remove her, if there)."""
    if path is None:
        if vid in current:
            index.remove(vid)
            del current[vid]
    else:
        index.set(vid, path)
        current[vid] = path


def tables(index: FleetIndex, horizon: int):
    out = []
    for t in range(horizon + 2):
        for cell in [(x, y) for x in range(-2, 8) for y in range(-2, 8)]:
            out.append(
                (
                    t,
                    cell,
                    index.occupied(cell, t, None),
                    index.occupied(cell, t, "a"),
                    index.near_of(cell, t, None),
                    index.near_of(cell, t, "b"),
                )
            )
            for d in ((1, 0), (0, 1), (-1, 0), (0, -1)):
                nb = (cell[0] + d[0], cell[1] + d[1])
                out.append((t, cell, nb, index.moving(cell, nb, t, None), index.moving(cell, nb, t, "c")))
        out.append(("static", index.t_static(None), index.t_static("a")))
    for cell in [(x, y) for x in range(6) for y in range(6)]:
        if index.stay:
            out.append(("visit", cell, index.last_visit(cell, None), index.last_visit(cell, "d")))
    return out


@settings(max_examples=60, deadline=None)
@given(ops, st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]), st.booleans())
def test_incremental_index_equals_a_fresh_one(operations, at_goal, query_early):
    index = FleetIndex(at_goal, {})
    current = {}
    for k, (vid, path) in enumerate(operations):
        if k == 1 and query_early:
            index.occupied((0, 0), 0, None)  # build the tables part way, then keep them up to date
        change(index, current, vid, path)
    fresh = FleetIndex(at_goal, {}, current)
    horizon = max((len(p) for p in current.values()), default=1)
    assert tables(index, horizon) == tables(fresh, horizon)


def plain_last_visit(current, cell, exclude):
    """The definition: the last step a vessel other than ``exclude`` is in ``cell``, infinite if she
    moors there (her plan's last cell), -1 if none is ever there."""
    steps = [
        float("inf") if path[-1] == cell else max(t for t, c in enumerate(path) if c == cell)
        for vid, path in current.items()
        if vid != exclude and cell in path
    ]
    return max(steps, default=-1)


cells = st.tuples(st.integers(0, 6), st.integers(0, 6))


@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["a", "b", "c", "d"]), st.one_of(st.none(), paths), cells), max_size=12))
def test_last_visit_and_t_static_are_the_plain_definitions_whatever_was_asked_before(operations):
    # Only the cells asked about (and every plan's last cell) have their visits kept: a cell first
    # asked about part way must be read off the plans then, and kept up to date after.
    index = FleetIndex(AtGoal.STAY, {})
    current = {}
    for vid, path, cell in operations:
        change(index, current, vid, path)
        for exclude in (None, vid, "a"):
            assert index.last_visit(cell, exclude) == plain_last_visit(current, cell, exclude)
            latest = max((len(p) - 1 for v, p in current.items() if v != exclude), default=-1)
            assert index.t_static(exclude) == latest + 1  # (the step after the last arrival but hers)
    for cell in [(x, y) for x in range(7) for y in range(7)]:
        assert index.last_visit(cell, "a") == plain_last_visit(current, cell, "a")


def test_a_track_made_already_is_entered_as_it_is_and_only_for_its_own_path():
    from comcore.model import Heading
    from comcore.planning.tracks import Track

    for tables in (True, False):  # (a plan entered anew, then one replaced in the tables or not)
        index = FleetIndex(AtGoal.LEAVE, {"a": Heading.E}, {"a": ((0, 0), (1, 0))}, tables=tables)
        index.ensure_built()
        path = ((0, 0), (1, 0), (2, 0))
        made = Track(path, Heading.E, AtGoal.LEAVE)
        made.arrays()  # (worked out once: kept, not worked out again)
        index.set("a", path, made)
        assert index.tracks["a"] is made and index.ends["a"] == 2
        other = ((0, 0), (0, 1))
        index.set("a", other, made)  # (a track of another path: not taken)
        assert index.tracks["a"] is not made and index.tracks["a"].path is other
        index.set("b", path, made)  # (a track with another heading than hers: not taken)
        assert index.tracks["b"] is not made and index.tracks["b"].heading is None
