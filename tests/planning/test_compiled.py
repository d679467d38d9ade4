"""The compiled loops are the Python ones, move for move: the same paths, plans, breaches, problems
and expansions (phase 1's A*, the space-time search, the fleet arrays, the pair judgement).

Each test runs both (``compiled_switch.ENABLED`` switched) on the same input and compares.
"""

import functools
import itertools
import random
from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from comcore.errors import NoPathError
from comcore.model import AtGoal, Grid, Heading, Vessel
from comcore.model.geometry import DELTAS
from comcore.planning import compiled as compiled_switch
from comcore.planning import path_arrays, spacetime
from comcore.planning.astar import HeadingAStar, plan_all
from comcore.planning.close_quarters import step_violations
from comcore.planning.occupancy import FleetIndex
from comcore.planning.solver import solve
from comcore.planning.tracks import Track, courses_of, xy_arrays
from comcore.planning.watch import (
    ProblemWatch,
    _first_look_compiled,
    _fleet_in_range_compiled,
    _order,
    _problem_of_row,
    _row_order,
    first_breaches,
    first_problem,
    first_problems,
    first_problems_compiled,
    in_range_steps,
)
from comcore.traffic import random_scene, transit_mix, transit_scene

from .strategies import walks

pytest.importorskip("numba")
from comcore.planning import fleet_arrays, look_kernel, search_kernel  # noqa: E402
from comcore.planning.fleet_arrays import arrays_of  # noqa: E402


@contextmanager
def compiled(on: bool):
    before, loaded = compiled_switch.ENABLED, compiled_switch._loaded
    compiled_switch.ENABLED = on
    compiled_switch.prefer()  # (wanted whatever the fleet size; conftest prefers them for the suite too)
    try:
        yield
    finally:
        compiled_switch.ENABLED = before
        compiled_switch.prefer(loaded)


_BIT = {"starboard": search_kernel.STARBOARD, "ahead": search_kernel.AHEAD, "stand-on": search_kernel.OFF}


def test_violations_count_what_step_violations_returns():
    for code, ha, hb, first in itertools.product(range(4), range(4), range(4), (True, False)):
        for bx, by in itertools.product(range(-2, 3), repeat=2):
            for (adx, ady), (bdx, bdy) in itertools.product(DELTAS + ((0, 0),), repeat=2):
                a_now, b_now = (0, 0), (bx, by)
                a_prev = None if first else (-adx, -ady)
                b_prev = None if first else (bx - bdx, by - bdy)
                found = step_violations(code, ha, hb, a_prev, a_now, b_prev, b_now)
                args = (code, ha, hb, first, 0, 0, *(a_prev or (0, 0)), bx, by, *(b_prev or (0, 0)))
                assert search_kernel.violations(*args) == len(found), (code, ha, hb, a_prev, b_prev, b_now)
                assert search_kernel.violation_bits(*args) == sum(_BIT[what] for _, what in found)


ops = st.lists(
    st.tuples(st.sampled_from(["a", "b", "c", "d"]), st.one_of(st.none(), walks(7))),
    min_size=1,
    max_size=12,
)


@pytest.mark.parametrize("min_shift", [0, 2, 3])
@settings(max_examples=60, deadline=None)
@given(ops, st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]), st.integers(0, 11), st.booleans())
def test_the_arrays_answer_as_the_index_does_after_any_changes(min_shift, operations, at_goal, read_after, each):
    """Kept in step change by change (read part way, so the later changes are synced, not built;
    or read after every change, so that most syncs re-enter one plan); plans reaching past the
    first ones' cells, off the grid's quarter too, grow the arrays."""
    index = FleetIndex(at_goal, dict.fromkeys("abcd"))
    fleet_arrays.MIN_SHIFT, before = min_shift, fleet_arrays.MIN_SHIFT  # (zones of 8 cells too)
    try:
        _compare_arrays(index, operations, read_after, each)
    finally:
        fleet_arrays.MIN_SHIFT = before


def _compare_arrays(index, operations, read_after, each=False):
    for k, (vid, path) in enumerate(operations):
        if path is None:
            if vid in index:
                index.remove(vid)
        else:
            index.set(vid, path)
        if k == read_after or (each and k >= read_after):
            arrays_of(index)
    fleet = arrays_of(index)
    for tr in index.tracks.values():  # the zones cover every cell of every plan
        assert all(
            fleet.x0 <= x < fleet.x0 + fleet.width and fleet.y0 <= y < fleet.y0 + fleet.height for x, y in tr.path
        )
    args, sizes, stay = fleet.kernel_args(), fleet.kernel_sizes(), index.stay
    near = search_kernel.np.empty(8, search_kernel.np.int32)
    for t, x, y, me in itertools.product(range(index.horizon + 2), range(-3, 10), range(-3, 10), (-1, 0, 2)):
        exclude = None if me < 0 else "abcd"[me]
        n = search_kernel._near(args, sizes, me, x, y, t, near)
        assert ["abcd"[r] for r in near[:n]] == (index.near_of((x, y), t, exclude) or [])
        inside = fleet.x0 <= x < fleet.x0 + fleet.width and fleet.y0 <= y < fleet.y0 + fleet.height
        if not inside:
            continue  # (occupancy and swaps are asked of the grid's cells only, which the box holds)
        assert search_kernel._occupied(args, sizes, stay, me, x, y, t) == index.occupied((x, y), t, exclude)
        for dx, dy in DELTAS:
            nx, ny = x + dx, y + dy
            if not (fleet.x0 <= nx < fleet.x0 + fleet.width and fleet.y0 <= ny < fleet.y0 + fleet.height):
                continue
            moving = index.moving((nx, ny), (x, y), t, exclude)
            assert search_kernel._swapping(args, sizes, stay, me, x, y, nx, ny, t) == moving


@pytest.mark.parametrize("at_goal", [AtGoal.LEAVE, AtGoal.STAY])
def test_a_replaced_plan_one_cell_past_the_zones_grows_them(at_goal):
    """The usual sync (one plan replaced, the horizon as it was) re-enters the plan in place only
    if every cell of it is in the zones' box; one cell past its edge grows the box."""
    index = FleetIndex(at_goal, dict.fromkeys("ab"), {"a": ((0, 0), (1, 0)), "b": ((0, 1), (0, 2))})
    fleet = arrays_of(index)
    assert (fleet.x0, fleet.y0, fleet.width, fleet.height) == (0, 0, 2, 3)
    horizon = index.horizon
    index.set("a", ((1, 0), (2, 0)))  # (x = 2: the first column past the box)
    assert index.horizon == horizon
    fleet = arrays_of(index)
    assert fleet.x0 <= 2 < fleet.x0 + fleet.width
    _compare_arrays(index, [], -1)


fleets = st.dictionaries(st.sampled_from("abcde"), walks(8), min_size=2, max_size=5)


@settings(max_examples=300, deadline=None)
@given(
    fleets, st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]), st.lists(st.sampled_from(range(4)), min_size=5, max_size=5)
)
def test_a_pair_is_judged_the_same_compiled(fleet, at_goal, courses):
    """The watch's first problem of a pair, and its breach episodes, compiled and not."""
    headings = {v: Heading(courses["abcde".index(v)]) for v in fleet}
    index = FleetIndex(at_goal, headings, fleet)
    tracks = index.tracks
    for (a, b), steps in in_range_steps(tracks, index.stay).items():
        got = {}
        for on in (False, True):
            with compiled(on):
                problem = first_problem(a, b, tracks[a], tracks[b], steps)
                breaches = first_breaches(a, b, tracks[a], tracks[b], steps)
            got[on] = (repr(problem), [repr(e) for e in breaches])
        assert got[True] == got[False]


headings_or_none = st.sampled_from([None, *Heading])


@settings(max_examples=300, deadline=None)
@given(walks(12), headings_or_none)
def test_the_courses_are_worked_out_the_same_compiled(path, heading):
    """The courses kernel (what compiled tracks read) against ``courses_of``."""
    want = [-1 if c is None else int(c) for c in courses_of(path, heading)]
    xs, ys = xy_arrays(path)
    assert look_kernel.courses(xs, ys, -1 if heading is None else int(heading)).tolist() == want


def test_a_track_with_a_jump_raises_compiled_as_in_python():
    track = Track(((0, 0), (1, 0), (3, 0)), Heading.E, AtGoal.LEAVE)
    with pytest.raises(ValueError, match="not a 4-neighbour"):
        track.arrays()
    with pytest.raises(ValueError, match="not a 4-neighbour"):
        ProblemWatch(FleetIndex(AtGoal.LEAVE, {}, {"a": ((0, 0), (2, 0)), "b": ((5, 5),)}, tables=False))


big_fleets = st.dictionaries(
    st.sampled_from("abcdefgh"),
    st.tuples(walks(12), st.integers(0, 3), st.integers(0, 3)).map(
        lambda w: tuple((x + 4 * w[1], y + 4 * w[2]) for x, y in w[0])  # (spread over zones of 4 cells)
    ),
    min_size=2,
    max_size=8,
)


def _look(tracks, stay):
    """The watch's first look in Python: each pair's steps and first problem."""
    return {
        pair: (steps, repr(first_problem(*pair, tracks[pair[0]], tracks[pair[1]], steps)))
        for pair, steps in in_range_steps(tracks, stay).items()
    }


@settings(max_examples=300, deadline=None)
@given(
    big_fleets,
    st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]),
    st.dictionaries(st.sampled_from("abcdefgh"), headings_or_none),
)
def test_the_first_look_at_a_fleet_is_the_same_compiled(fleet, at_goal, headings):
    """Pairs in range, their steps and their first problems: one compiled look for the fleet against
    the vectorised (or plain) look and the per-pair judgement."""
    index = FleetIndex(at_goal, headings, fleet)
    with compiled(False):
        want = _look(index.tracks, index.stay)
    fresh = FleetIndex(at_goal, headings, fleet)  # (tracks with no arrays yet: the look makes them)
    tracks = fresh.tracks
    got = {}
    for (a, b), row in _first_look_compiled(tracks, fresh.stay):
        problem = _problem_of_row(a, b, tracks[a], tracks[b], row)
        got[(a, b)] = repr(problem)
        assert _row_order(a, b, tracks[a], row) == _order(problem)  # the heap's order, before it is made
    assert got == {pair: problem for pair, (_, problem) in want.items() if problem != "None"}
    ids, _, (pa, pb, cuts, ts) = _fleet_in_range_compiled(tracks, fresh.stay)
    at = cuts.tolist()
    steps = {(ids[a], ids[b]): ts[at[k] : at[k + 1]].tolist() for k, (a, b) in enumerate(zip(pa, pb, strict=True))}
    assert steps == {pair: pair_steps for pair, (pair_steps, _) in want.items()}
    for v, tr in fresh.tracks.items():  # and the tracks took views with the right courses
        assert look_kernel.course_array(courses_of(tr.path, headings.get(v))).tolist() == tr.arrays()[2].tolist()


@settings(max_examples=300, deadline=None)
@given(
    st.dictionaries(st.sampled_from("ab"), walks(7), min_size=2, max_size=2) | big_fleets,
    st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]),
    st.dictionaries(st.sampled_from("abcdefgh"), headings_or_none),
)
@example({"a": ((0, 0), (1, 0), (2, 0), (3, 0)), "b": ((2, 0),)}, AtGoal.STAY, {})  # (b moored in a's way)
def test_a_first_look_compiled_where_the_list_runs_in_python_is_the_same(fleet, at_goal, headings):
    """A pair's solution list runs in Python but its first look compiled (one call on the two plans'
    arrays; a fleet's by the fleet's look): the same problems as the Python look."""
    index = FleetIndex(at_goal, headings, fleet)
    with compiled(False):
        want = first_problems(index.tracks, index.stay)
    fresh = FleetIndex(at_goal, headings, fleet)  # (tracks with no arrays yet: the look makes them)
    with compiled_switch.within(False):
        got = first_problems_compiled(fresh.tracks, fresh.stay)
    assert repr(got) == repr(want)
    for v, tr in fresh.tracks.items():  # (a fleet's tracks take views of its arrays: the right courses)
        assert look_kernel.course_array(courses_of(tr.path, headings.get(v))).tolist() == tr.arrays()[2].tolist()


@pytest.mark.parametrize("pair", [True, False])
def test_a_compiled_first_look_raises_on_a_move_of_more_than_one_cell(pair):
    """As the tracks' courses do (the compiled look works out every course; the Python one only
    those it judges): a plan is never judged on a move the motion model does not have."""
    fleet = {"a": ((0, 0), (1, 0), (3, 0)), "b": ((5, 5),)} | ({} if pair else {"c": ((6, 6), (6, 5))})
    tracks = {v: Track(p, Heading.E, AtGoal.LEAVE) for v, p in fleet.items()}
    with pytest.raises(ValueError, match="one cell|4-neighbour|adjacent"):
        first_problems_compiled(tracks, False)


@pytest.mark.parametrize("side, n", [(256, 10), (64, 50), (32, 100), (128, 200)])
def test_the_watch_starts_the_same_compiled_on_real_traffic(side, n):
    """Wide zones (few vessels on a large grid) and crowds: the watch's pairs and problems."""
    sc = transit_scene(3, width=side, height=side, vessels=n)
    paths = plan_all(sc.grid, sc.vessels)
    headings = {v.id: v.heading for v in sc.vessels}
    got = {}
    for on in (False, True):
        with compiled(on):
            watch = ProblemWatch(FleetIndex(sc.at_goal, headings, paths))
        got[on] = (watch.pairs(), {p: repr(b) for p, b in watch.problems().items()})
    assert got[True] == got[False]
    assert got[True][0]  # (pairs in range: the look was put to work)


def _both(planner_of, vessel, prefix, **kw):
    """The search in Python and compiled: its answer, its expansions and what it read of the fleet
    (the cell-steps of the states it expanded, which :mod:`~comcore.planning.last_resorts` keeps)."""
    out = []
    for on in (False, True):
        with compiled(on):
            p = planner_of()
            reads: list = []
            found = p.plan(vessel, prefix, reads=reads, **kw)
            out.append((found, p.expansions, [r.tolist() for r in reads]))
    return out


@pytest.mark.parametrize("mode", ["strict", "safety"])
def test_a_search_that_asks_for_its_memory_ahead_is_the_same_compiled(mode):
    """A search whose closed set outgrows :data:`search_kernel._PREFETCH_FROM` rows asks for the rows
    of the nodes it will pop next ahead of time (:mod:`comcore.planning.prefetch`), and one with the
    rules left out then keeps the closed keys as bits too (:data:`search_kernel._DENSE_SHARE`: here
    from 4 096 rows), closes its states before ``t_static`` in the bits alone and makes no move into
    a state closed or moved into already: the same expansions, and the same cell-steps read, as the
    Python loop.
    ``b`` snakes over the top of the area for 300 steps and moors on
    ``a``'s goal: under ``stay`` that goal is never free, so ``a``'s search floods the space-time
    volume (every ``f`` infinite) until its budget is spent."""
    side = 30
    snake = [(x if (29 - y) % 2 == 0 else side - 1 - x, y) for y in range(29, 19, -1) for x in range(side)]
    down = [(snake[-1][0], y) for y in range(19, 9, -1)]
    across = [(x, 10) for x in range(1, 16)]  # (the snake's last row runs west: it ends at x = 0)
    b_path = tuple(snake + down + across)
    assert b_path[-1] == (15, 10)
    a = Vessel("a", (2, 5), (15, 10), Heading.E)
    b = Vessel("b", b_path[0], (15, 10), Heading.E)
    headings = {"a": a.heading, "b": b.heading}
    index = FleetIndex(AtGoal.STAY, headings, {"a": ((2, 5), (3, 5)), "b": b_path})
    kw = {"strict": mode == "strict", "rules": mode != "safety", "budget": 12_000}
    planner = functools.partial(spacetime.SpaceTimePlanner, Grid(side, side), index, headings, AtGoal.STAY, exclude="a")
    with path_arrays.kept():
        python, fast = _both(planner, a, ((2, 5),), **kw)
        assert fast == python
        assert python[0] is None and python[1] == 12_000
        if mode == "safety":  # the bits kept with the node arrays, search after search, tags round
            scratch = fleet_arrays.arrays_of(index).scratch
            for _ in range(search_kernel._TAGS + 2):
                again = _both(planner, a, ((2, 5),), **kw)[1]
                assert again == fast
            kept = fleet_arrays.arrays_of(index).scratch
            assert np.shares_memory(kept[2], scratch[2]) and np.shares_memory(kept[3], scratch[3])
            assert kept[4][0] == (search_kernel._TAGS + 3) % search_kernel._TAGS  # (the tags began again)
    # (12 000 states closed, of 900 cells × 5 courses × 340 steps, each one key: the closed set, a power
    # of two of at least twice its states' rows, is 32 768 rows, so the search asked ahead from 8 192 on)
    assert 2 * (12_000 + 1) > search_kernel._PREFETCH_FROM // 2


@settings(max_examples=300, deadline=None)
@given(
    st.integers(0, 10_000),
    st.integers(6, 12),
    st.integers(2, 14),
    st.sampled_from([0.0, 0.15]),
    st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]),
    st.sampled_from(["strict", "follow", "soft", "safety"]),
    st.floats(0, 1),
    st.sampled_from([None, 5, 40]),
    st.booleans(),
    st.lists(st.tuples(st.floats(0, 1), st.integers(1, 3)), max_size=3),
)
def test_a_search_finds_the_same_plan_compiled(seed, side, n, land, at_goal, mode, cut, budget, anywhere, holds):
    """Every kind of search, on phase-1 plans (which conflict); the plan followed may hold cells
    (so that the rest can be resumed at two steps in one cell)."""
    make = random_scene if anywhere else transit_scene
    sc = make(seed, width=side, height=side, vessels=n, land=land, at_goal=at_goal)
    if at_goal is AtGoal.STAY and len({v.goal for v in sc.vessels}) < len(sc.vessels):
        return
    paths = plan_all(sc.grid, sc.vessels)
    me = sc.vessels[seed % len(sc.vessels)]
    headings = {v.id: v.heading for v in sc.vessels}
    index = FleetIndex(at_goal, headings, paths)
    own = paths[me.id]
    for at, steps in holds:
        j = int(at * (len(own) - 1))
        own = own[:j] + (own[j],) * steps + own[j:]
    index.set(me.id, own)
    t_from = int(cut * (len(own) - 1))
    kw = {"budget": budget}
    if mode == "follow":
        kw.update(follow=own, after=min(len(own) - 1, t_from + 2))
    elif mode == "soft":
        kw.update(strict=False)
    elif mode == "safety":
        kw.update(strict=False, rules=False)
    prefix = own[: t_from + 1] if mode in ("strict", "follow") else (me.start,)

    def planner():
        return spacetime.SpaceTimePlanner(sc.grid, index, headings, at_goal, exclude=me.id)

    with path_arrays.kept():  # as in a solve: the compiled search notes the arrays of the plan it makes
        python, fast = _both(planner, me, prefix, **kw)
        found = fast[0]
        if found is not None and found[0] is not prefix:
            noted = path_arrays._noted(found[0])  # (a plan made, not the prefix handed back)
            assert noted is not None
            xs, ys = noted
            assert (xs.tolist(), ys.tolist()) == ([x for x, _ in found[0]], [y for _, y in found[0]])
            assert xs.dtype == ys.dtype == "int64" and xs.flags.c_contiguous and ys.flags.c_contiguous
    assert fast == python


def test_a_borrowed_view_is_the_array_itself():
    """What the search kernel's loop works on: the same memory, shape and strides (a column too)."""
    from numba import njit

    from comcore.planning.borrowed import borrowed

    @njit
    def through_a_view(a):
        view = borrowed(a)
        view[1, 2] = 7
        column = borrowed(a[:, 1])
        column[0] = -1
        return view.shape[0], view.shape[1], view.sum(), column.sum()

    a = search_kernel.np.arange(12, dtype=search_kernel.np.int32).reshape(3, 4)
    assert through_a_view(a) == (3, 4, 66 - 6 + 7 - 1 - 1, -1 + 5 + 9)
    assert a[1, 2] == 7 and a[0, 1] == -1


def test_a_long_search_grows_its_arrays_and_finds_the_same_plan_compiled():
    """Searches of hundreds of expansions, so that the kernel grows its nodes, heap, episode pool and
    closed set between runs of its loop (it starts with room for about 200 expansions) — the same plans
    and expansions as the Python loop."""
    most = 0
    for seed, mode in itertools.product(range(6), ("strict", "soft", "safety")):
        sc = transit_scene(seed, width=40, height=40, vessels=40, land=0.2, at_goal=AtGoal.LEAVE)
        paths = plan_all(sc.grid, sc.vessels)
        headings = {v.id: v.heading for v in sc.vessels}
        index = FleetIndex(AtGoal.LEAVE, headings, paths)
        me = sc.vessels[seed]
        kw = {"strict": mode == "strict", "rules": mode != "safety", "budget": None}
        planner = functools.partial(spacetime.SpaceTimePlanner, sc.grid, index, headings, AtGoal.LEAVE, exclude=me.id)
        python, fast = _both(planner, me, (me.start,), **kw)
        assert fast == python
        most = max(most, python[1])
    assert most > 600  # (> 512 states closed, > 1 024 nodes: else the arrays never grew and this tests nothing)


@pytest.mark.parametrize("mode", ["strict", "soft", "safety"])
def test_a_search_for_a_goal_moored_on_for_good_is_the_same_compiled(mode):
    """Under ``stay``, a goal another vessel moors on is never free: every node's ``f`` is infinite and
    the order is the deeper first, then the order of creation (the kernel's buckets: one, by ``-g``).
    No plan within the budget, the same expansions spent."""
    grid = Grid(9, 9)
    a = Vessel("a", (0, 4), (6, 4), Heading.E)
    b = Vessel("b", (8, 0), (6, 4), Heading.N)
    headings = {"a": a.heading, "b": b.heading}
    paths = {"a": ((0, 4), (1, 4)), "b": ((8, 0), (8, 1), (8, 2), (8, 3), (8, 4), (7, 4), (6, 4))}
    index = FleetIndex(AtGoal.STAY, headings, paths)
    kw = {"strict": mode == "strict", "rules": mode != "safety", "budget": 400}
    planner = functools.partial(spacetime.SpaceTimePlanner, grid, index, headings, AtGoal.STAY, exclude="a")
    with path_arrays.kept():
        python, fast = _both(planner, a, ((0, 4),), **kw)
    assert fast == python
    assert python[0] is None and python[1] == 400


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 30), st.integers(2, 30), st.sampled_from([0.0, 0.2, 0.4]))
def test_phase_one_finds_the_same_paths_compiled(seed, width, height, land):
    """Every path, or the same refusal, on random grids (random land walls some goals off)."""
    rng = random.Random(seed)
    cells = [(x, y) for x in range(width) for y in range(height)]
    grid = Grid(width, height, obstacles=frozenset(c for c in cells if rng.random() < land))
    water = [c for c in cells if c not in grid.obstacles] or [(0, 0)]
    for k in range(6):
        start, goal = rng.choice(water), rng.choice(water)
        heading = rng.choice([None, *Heading])
        vessel = Vessel(f"v{k}", start, goal, heading)
        got = []
        for on in (False, True):
            with compiled(on), path_arrays.kept():
                try:
                    got.append(HeadingAStar().find_path(grid, vessel))
                except NoPathError as exc:
                    got.append(str(exc))
                noted = path_arrays._noted(got[-1])  # (the compiled search notes its path's arrays)
            assert (noted is not None) == (on and not isinstance(got[-1], str) and start != goal)
            if noted is not None:
                assert [a.tolist() for a in noted] == [[x for x, _ in got[-1]], [y for _, y in got[-1]]]
        assert got[0] == got[1]


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 30), st.integers(2, 30), st.sampled_from([0.0, 0.2, 0.4]))
def test_phase_one_of_a_fleet_in_one_call_finds_each_vessels_own_path(seed, width, height, land):
    """``plan_all``'s one compiled call for the fleet (one thread: ``astar._plan_batched``) gives each
    vessel the path her own search in Python finds — a start on her goal, and paths long enough to
    grow the call's rows, included — with their arrays noted, or refuses the first vessel in id order
    that has none, as the Python searches do."""
    rng = random.Random(seed)
    cells = [(x, y) for x in range(width) for y in range(height)]
    grid = Grid(width, height, obstacles=frozenset(c for c in cells if rng.random() < land))
    water = [c for c in cells if c not in grid.obstacles] or [(0, 0)]
    fleet = []
    for k in range(rng.randint(1, 12)):
        start = rng.choice(water)
        goal = start if rng.random() < 0.15 else rng.choice(water)
        fleet.append(Vessel(f"v{rng.randint(0, 99):02d}-{k}", start, goal, rng.choice([None, *Heading])))
    got = []
    for on in (False, True):
        with compiled(on), path_arrays.kept():
            try:
                paths = plan_all(grid, tuple(fleet))
            except NoPathError as exc:
                got.append(str(exc))
                continue
            got.append(paths)
            if on:
                for path in paths.values():
                    noted = path_arrays._noted(path)
                    assert noted is not None
                    assert [a.tolist() for a in noted] == [[x for x, _ in path], [y for _, y in path]]
    assert got[0] == got[1]
    if isinstance(got[0], dict):
        assert list(got[0]) == sorted(v.id for v in fleet)


def test_a_long_phase_one_search_grows_its_heap_and_finds_the_same_path_compiled():
    """Around a wall with one gap, far from the straight line: tens of thousands of states, so that
    the kernel's heap and state list (room for 1 024 at first) grow between runs of its loop."""
    side = 90
    wall = frozenset((45, y) for y in range(side - 1)) | frozenset((x, 60) for x in range(10, 45))
    grid = Grid(side, side, obstacles=wall)
    for k, (start, goal, heading) in enumerate(
        [((0, 0), (89, 0), Heading.S), ((44, 59), (46, 0), Heading.N), ((0, 89), (89, 1), None)]
    ):
        vessel = Vessel(f"v{k}", start, goal, heading)
        with compiled(False):
            python = HeadingAStar().find_path(grid, vessel)
        with compiled(True):
            fast = HeadingAStar().find_path(grid, vessel)
        assert fast == python and len(python) > side


def _fingerprint(result):
    return (
        result.status,
        sorted(result.paths.items()),
        [repr(e) for e in result.encounters],
        [repr(d) for d in result.departures],
    )


@pytest.mark.parametrize(
    "scenario",
    transit_mix(12, 5, max_vessels=30)
    + [random_scene(s, width=12, height=12, vessels=25, at_goal=AtGoal.STAY) for s in range(3)]
    + [transit_scene(s, width=9, height=9, vessels=20, land=0.1, at_goal=AtGoal.STAY) for s in range(3)]
    + [transit_scene(s, width=128, height=128, vessels=10) for s in range(3)]  # (zones of 16 cells)
    + [transit_scene(0, width=96, height=96, vessels=40, land=0.1)],
    ids=lambda s: s.name,
)
def test_a_whole_solve_is_the_same_compiled(scenario):
    with compiled(False):
        python = _fingerprint(solve(scenario))
    with compiled(True):
        fast = _fingerprint(solve(scenario))
    assert fast == python


def test_a_pairs_solution_list_runs_in_python_with_its_searches_compiled(monkeypatch):
    """Two vessels: the list's watch and index in Python (``solver.COMPILED_FROM``), the space-time
    searches of its replans compiled — the same solve as all in Python."""
    searches, search = [], search_kernel.search
    monkeypatch.setattr(search_kernel, "search", lambda *a: searches.append(1) or search(*a))
    with compiled(True):
        for seed in range(40):  # (the first pair whose solve replans a vessel)
            scenario = transit_scene(seed, width=32, height=32, vessels=2)
            searches.clear()
            fast = _fingerprint(solve(scenario))
            if searches:
                break
    assert searches
    with compiled(False):
        python = _fingerprint(solve(scenario))
    assert fast == python


def test_a_block_can_run_in_python_and_the_switch_comes_back():
    with compiled(True):
        assert compiled_switch.on()
        with compiled_switch.within(False):
            assert not compiled_switch.on()
            assert FleetIndex(AtGoal.LEAVE, {}).keep_tables  # (a Python block keeps the index's tables)
            with compiled_switch.within(True):
                assert compiled_switch.on()
            assert not compiled_switch.on()
        assert compiled_switch.on() and not FleetIndex(AtGoal.LEAVE, {}).keep_tables
    with compiled(False), compiled_switch.within(True):
        assert not compiled_switch.on()  # (never compiled where it is switched off)


def test_the_watch_reads_the_kernels_row_kinds_by_their_values():
    """watch.py names pair_problems' row kinds without importing numba: the same values."""
    from comcore.planning import watch

    kinds = (search_kernel.NO_PROBLEM, search_kernel.VERTEX, search_kernel.BREACH, search_kernel.SWAP)
    assert (watch.NO_PROBLEM, watch.VERTEX, watch.BREACH, watch.SWAP) == kinds


def _fresh_solve(vessels: int, side: int) -> dict:
    """Solve one random scene in a fresh process: its status and whether numba got loaded."""
    import json
    import subprocess
    import sys

    code = (
        "import json, sys\n"
        "from comcore.planning.solver import solve\n"
        "from comcore.traffic import random_scene\n"
        f"sol = solve(random_scene(1, width={side}, height={side}, vessels={vessels}))\n"
        "print(json.dumps({'status': str(sol.status), 'numba': 'numba' in sys.modules}))\n"
    )
    env = {k: v for k, v in __import__("os").environ.items() if k != "COMCORE_PURE_PYTHON"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    return json.loads(done.stdout)


def test_a_one_off_small_solve_stays_in_python_and_a_large_one_runs_compiled():
    """A fresh process (``comcore solve`` on a small scene) does not pay for loading the loops; a
    fleet of ONE_OFF_FROM vessels does (it wins the load back)."""
    small = _fresh_solve(10, 32)
    assert small == {"status": "solved", "numba": False}
    large = _fresh_solve(compiled_switch.ONE_OFF_FROM, 128)
    assert large["numba"] is True


def test_after_a_large_solve_every_loop_runs_compiled():
    before = compiled_switch._loaded
    with compiled(True):
        try:
            compiled_switch.prefer(False)
            assert not compiled_switch.on()
            compiled_switch.consider(compiled_switch.ONE_OFF_FROM - 1)
            assert not compiled_switch.on()
            compiled_switch.consider(compiled_switch.ONE_OFF_FROM)
            assert compiled_switch.on()
            compiled_switch.consider(3)
            assert compiled_switch.on()
        finally:
            compiled_switch.prefer(before)


def _alive_mirrors() -> int:
    import gc

    # (type(), not isinstance(): a dead weakref.proxy among the objects raises on isinstance)
    return sum(type(o) is fleet_arrays.FleetArrays for o in gc.get_objects())


def test_the_arrays_die_with_their_index():
    """No cycle and no global table keeps a solve's mirror alive (a campaign solves thousands)."""
    import gc
    import weakref

    sc = transit_scene(1, width=16, height=16, vessels=8)
    paths = plan_all(sc.grid, sc.vessels)
    index = FleetIndex(sc.at_goal, {v.id: v.heading for v in sc.vessels}, paths, tables=False)
    mirror = weakref.ref(arrays_of(index, (16, 16)))
    was = gc.isenabled()
    gc.disable()  # (reference counting alone must free them: solve pauses the collector)
    try:
        del index
        assert mirror() is None
    finally:
        if was:
            gc.enable()
    with compiled(True):
        before = _alive_mirrors()
        for _ in range(3):
            solve(sc)
        after = _alive_mirrors()
    assert after <= before


@settings(max_examples=300, deadline=None)
@given(
    big_fleets,
    st.dictionaries(st.sampled_from("abcdefgh"), walks(12), min_size=1, max_size=2),
    st.sets(st.sampled_from("abcdefgh")),
    st.integers(0, 30),
    st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]),
    st.dictionaries(st.sampled_from("abcdefgh"), headings_or_none),
)
def test_a_trial_is_judged_the_same_compiled(fleet, trial, certified, until, at_goal, headings):
    """`earliest_if`'s compiled scan and judgement of a trial track against the fleet arrays, against
    the Python loops — certified vessels among the changed ones too (their pairs with certified
    vessels left out)."""
    trial = {v: p for v, p in trial.items() if v in fleet}
    got = {}
    for on in (False, True):
        with compiled(on):
            index = FleetIndex(at_goal, headings, fleet)
            watch = ProblemWatch(index)
            changed = {v: Track(p, headings.get(v), at_goal) for v, p in trial.items()}
            got[on] = repr(watch.earliest_if(changed, certified, until))
    assert got[True] == got[False]
