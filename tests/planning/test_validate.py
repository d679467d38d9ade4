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


# -- the quick pass (quick_checks) against the loops ------------------------------------------
import pytest  # noqa: E402
from hypothesis import example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from comcore.planning import compiled, validate  # noqa: E402

from .strategies import walk  # noqa: E402

_STEPS = st.sampled_from([(1, 0), (0, 1), (-1, 0), (0, -1), (0, 0), (1, 0), (0, 1), (-1, 0), (0, -1), (2, 0)])
_plans = st.dictionaries(
    st.sampled_from("abcd"),
    st.builds(walk, st.tuples(st.integers(-1, 5), st.integers(0, 5)), st.lists(_STEPS, max_size=8)),
    min_size=1,
    max_size=4,
)


@pytest.mark.parametrize(
    "compiled_pass, dense", [(False, True), (True, True), (True, False)], ids=["numpy", "compiled", "compiled-sorting"]
)
@settings(max_examples=500, deadline=None)
@example({"a": ((0, 0), (2, 0), (3, 0))}, set(), {"a": Heading.E}, AtGoal.LEAVE, False, False, False)  # a jump alone
@example({"a": ((0, 0), (1, 0), (2, 0)), "b": ((1, 0), (0, 0), (0, 1))}, set(), {}, AtGoal.LEAVE, False, False, False)
@example({"a": ((0, 0), (1, 0)), "b": ((2, 0), (1, 0), (1, 1))}, set(), {}, AtGoal.STAY, False, False, False)
@given(
    _plans,
    st.sets(st.tuples(st.integers(0, 5), st.integers(0, 5)), max_size=4),
    st.dictionaries(st.sampled_from("abcd"), st.sampled_from([None, *Heading])),
    st.sampled_from(list(AtGoal)),
    st.booleans(),
    st.booleans(),
    st.booleans(),
)
def test_the_quick_pass_finds_a_plan_valid_exactly_when_the_loops_do(
    compiled_pass, dense, plans, land, headings, at_goal, holds_allowed, report_holds, misplace_goal
):
    """The numpy passes (quick_checks), and the one compiled pass (quick_kernel) where the loops run
    compiled — its conflicts found step by step in tables of stamps, or (``dense`` off) by sorting —
    against the loops."""
    vessels = tuple(
        Vessel(v, p[0], (p[-1][0], p[-1][1] + 1) if misplace_goal and v == "a" else p[-1], headings.get(v))
        for v, p in sorted(plans.items())
        if Grid(6, 6).contains(p[0])
    )
    if not vessels:
        return
    sc = Scenario("q", Grid(6, 6, obstacles=frozenset(land)), vessels, at_goal)
    reported = (
        {v: [t for t in range(1, len(p)) if p[t] == p[t - 1]] for v, p in plans.items()} if report_holds else None
    )
    kw = {"holds_allowed": holds_allowed, "reported_holds": reported}
    saved = validate.QUICK_FROM, validate.QUICK_IMPORT_FROM
    kernel = compiled.loops().quick_kernel if compiled.ENABLED else None
    most = kernel.STAMP_ROOM if kernel else None
    try:
        if kernel and not dense:
            kernel.STAMP_ROOM = 0
        validate.QUICK_FROM = validate.QUICK_IMPORT_FROM = 10**9  # the loops alone
        with compiled.within(False):
            plain = validate_plan(sc, plans, **kw)
        validate.QUICK_FROM = validate.QUICK_IMPORT_FROM = 0  # the quick pass first
        with compiled.within(compiled_pass):
            assert compiled.on() == (compiled_pass and compiled.ENABLED)
            quick = validate._quickly_valid(sc, plans, **kw)
            both = validate_plan(sc, plans, **kw)
    finally:
        validate.QUICK_FROM, validate.QUICK_IMPORT_FROM = saved
        if kernel:
            kernel.STAMP_ROOM = most
    assert both == plain
    if quick:
        assert plain == []
    if plain == [] and not (reported and any(reported.values()) and not holds_allowed):
        assert quick  # (the quick pass is not a pass that always defers)


# -- motion_kept: a splice judged around itself, against the whole plan read -------------------
from comcore.model.geometry import DELTAS  # noqa: E402
from comcore.model.solution import Splice  # noqa: E402

_TURNS = st.sampled_from([0, 0, 0, 1, 3, 1, 3, "hold", "jump", 2])  # mostly keeping the rule


def _steered(start, heading, turns):
    """A plan from ``start`` turning by ``turns`` (quarters to starboard; faults now and then)."""
    out, h = [start], 0 if heading is None else int(heading)
    for turn in turns:
        x, y = out[-1]
        if turn == "hold":
            out.append((x, y))
            continue
        if turn == "jump":
            out.append((x + 2, y))
            continue
        h = (h + turn) % 4
        out.append((x + DELTAS[h][0], y + DELTAS[h][1]))
    return tuple(out)


def _connected(a, b):
    """The cells from ``a`` to ``b`` (``b`` included, ``a`` not): along x first, then along y."""
    out, (x, y) = [], a
    while x != b[0]:
        x += 1 if b[0] > x else -1
        out.append((x, y))
    while y != b[1]:
        y += 1 if b[1] > y else -1
        out.append((x, y))
    return tuple(out)


@pytest.mark.parametrize("compiled_pass", [False, True], ids=["python", "compiled"])
@settings(max_examples=1500, deadline=None)
@given(
    st.sampled_from([None, *Heading]),
    st.lists(_TURNS, max_size=14),
    st.integers(0, 14),
    st.integers(0, 4),
    st.sampled_from(["before", "first"]),
    st.sampled_from([None, *Heading]),
    st.lists(_TURNS, max_size=5),
    st.sampled_from([None, "removed", 0, 1, 2, 3]),
)
def test_a_splice_keeps_the_motion_rule_exactly_when_the_whole_plan_does(
    compiled_pass, heading, turns, start, removed, begin, inserted_heading, inserted_turns, end
):
    """The inserted cells begin with a move from the cell before the splice or at its first cell,
    and may end on the last cell taken out or beside the first cell kept after: the joins are
    moves, and the moves next to them may reverse them."""
    path = _steered((0, 0), heading, turns)
    start = min(start, len(path) - 1)
    removed = path[start : start + removed]
    anchor = path[start - 1] if begin == "before" and start > 0 else path[start]
    cells = _steered(anchor, inserted_heading, inserted_turns)[1:]
    if begin == "first" or not cells:
        cells = (path[start], *cells)
    after = start + len(removed)
    if end == "removed" and removed:
        cells += _connected(cells[-1], removed[-1])
    elif end is not None and end != "removed" and after < len(path):
        x, y = path[after]
        cells += _connected(cells[-1], (x + DELTAS[end][0], y + DELTAS[end][1]))
    splice = Splice("a", start, removed, cells)
    vessel = Vessel("a", (0, 0), (9, 9), heading)
    whole = not validate.motion_violations(vessel, splice.apply(path))
    saved = validate.AROUND_FROM
    try:
        validate.AROUND_FROM = 0  # (around every splice that can be)
        with compiled.within(compiled_pass):
            assert validate.motion_kept(vessel, path, splice) == whole
    finally:
        validate.AROUND_FROM = saved
