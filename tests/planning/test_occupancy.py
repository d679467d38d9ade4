"""The occupancy index, updated plan by plan, must equal one built from scratch."""

from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.model import AtGoal
from comcore.planning.occupancy import FleetIndex

from .strategies import walks

paths = walks(7)
ops = st.lists(st.tuples(st.sampled_from(["a", "b", "c", "d"]), st.one_of(st.none(), paths)), min_size=1, max_size=12)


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
        if path is None:
            if vid in current:
                index.remove(vid)
                del current[vid]
        else:
            index.set(vid, path)
            current[vid] = path
    fresh = FleetIndex(at_goal, {}, current)
    horizon = max((len(p) for p in current.values()), default=1)
    assert tables(index, horizon) == tables(fresh, horizon)
