"""The pairwise problem watch must give the whole sweep's answer, before and after plan changes."""

from types import SimpleNamespace

from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from comcore.model import AtGoal, Heading
from comcore.planning import compiled
from comcore.planning.close_quarters import judge_plan
from comcore.planning.conflicts import iter_conflicts
from comcore.planning.occupancy import FleetIndex
from comcore.planning.problems import earliest_problem
from comcore.planning.watch import ProblemWatch, first_breaches, judge_pair

from .strategies import walks

IDS = ("a", "b", "c", "d", "e")
paths = walks(8)
fleets = st.dictionaries(st.sampled_from(IDS), paths, min_size=2, max_size=5)
#: The watch's modes: its loops compiled (the suite's default, with numba), in Python reading the
#: index's per-step tables, in Python reading the other plans directly (an index without tables:
#: a pair whose searches run compiled).
MODES = ("compiled", "python", "direct")


def headings(fleet):
    return {v: None if v == "e" else Heading(IDS.index(v) % 4) for v in fleet}  # ("e": no initial heading)


def sweep_answer(at_goal, fleet, certified):
    index = FleetIndex(at_goal, headings(fleet), fleet)
    return earliest_problem(SimpleNamespace(at_goal=at_goal), fleet, certified, index.tracks)


def certified_pairs_conflict_free(fleet, at_goal, certified):
    return not any(set(c.vessels) <= certified for c in iter_conflicts(fleet, at_goal))


@settings(max_examples=150, deadline=None)
@given(fleets, st.sets(st.sampled_from(IDS)), st.sampled_from([AtGoal.LEAVE, AtGoal.STAY]))
def test_watch_equals_the_sweep(fleet, certified, at_goal):
    assume(certified_pairs_conflict_free(fleet, at_goal, certified))
    watch = ProblemWatch(FleetIndex(at_goal, headings(fleet), fleet))
    assert watch.earliest(certified) == sweep_answer(at_goal, fleet, certified)


@settings(max_examples=300, deadline=None)
@given(
    fleets,
    st.lists(st.tuples(st.sampled_from(IDS), paths, st.integers(0, 8)), min_size=1, max_size=4),
    st.sampled_from(list(AtGoal)),
    st.booleans(),
    st.sampled_from(MODES),
)
def test_watch_kept_up_to_date_equals_a_fresh_sweep(fleet, changes, at_goal, with_old, mode):
    """The pairs' problems kept change by change are those of a watch started on the plans now —
    also when told the plan replaced (then only the rest from the first step that changed is
    scanned, and a pair's problem before it kept). A change keeps a prefix of the old plan of
    some length, as a replan does. In each of the watch's modes (:data:`MODES`)."""
    with compiled.within(mode == "compiled"):
        _kept_up_to_date(fleet, changes, at_goal, with_old, tables=False if mode == "direct" else None)


def _kept_up_to_date(fleet, changes, at_goal, with_old, *, tables):
    index = FleetIndex(at_goal, headings(fleet), fleet, tables=tables)
    watch = ProblemWatch(index)
    current = dict(fleet)
    for vid, rest, keep in changes:
        if vid not in current:
            continue
        old_path = current[vid]
        prefix = old_path[: min(keep, len(old_path) - 1) + 1]
        path = prefix + tuple((prefix[-1][0] + x - rest[0][0], prefix[-1][1] + y - rest[0][1]) for x, y in rest[1:])
        old = index.tracks[vid] if with_old else None
        current[vid] = path
        index.set(vid, path)
        watch.update(vid, old)
        assert watch.earliest(set()) == sweep_answer(at_goal, current, set())
        fresh = ProblemWatch(FleetIndex(at_goal, headings(current), current))
        assert watch.problems() == fresh.problems()
        assert dict(watch.pairs()) == dict(fresh.pairs())
        # Pairs of certified vessels dropped from the heap come back when the watch is reopened.
        watch.earliest(set(current))
        watch.reopen()
        assert watch.earliest(set()) == fresh.earliest(set())


@settings(max_examples=100, deadline=None)
@given(fleets, st.sampled_from(list(AtGoal)))
def test_pairwise_episodes_are_the_judges(fleet, at_goal):
    assume(not any(True for _ in iter_conflicts(fleet, at_goal)))  # the judge is run on conflict-free plans
    index = FleetIndex(at_goal, headings(fleet), fleet)
    watch = ProblemWatch(index)
    tracks = index.tracks
    mine = []
    for (a, b), steps in watch.pairs():
        mine.extend(judge_pair(a, b, tracks[a], tracks[b], steps, first_only=False)[0])
    mine.sort(key=lambda e: (e.start, e.a, e.b))
    scenario = SimpleNamespace(
        at_goal=at_goal, vessels=[SimpleNamespace(id=v, heading=h) for v, h in sorted(headings(fleet).items())]
    )
    assert mine == judge_plan(scenario, fleet)


@settings(max_examples=100, deadline=None)
@given(fleets, st.sampled_from(list(AtGoal)))
def test_vectorised_first_look_equals_the_index_scan(fleet, at_goal):
    index = FleetIndex(at_goal, headings(fleet), fleet)
    fresh = ProblemWatch(index)  # vectorised
    scanned = ProblemWatch(FleetIndex(at_goal, headings(fleet), fleet))
    for v in sorted(fleet):  # recompute every pair through the index's tables
        scanned.update(v)
    assert dict(fresh.pairs()) == dict(scanned.pairs())
    assert fresh.earliest(set()) == scanned.earliest(set())


@settings(max_examples=100, deadline=None)
@given(fleets, st.sampled_from(list(AtGoal)))
def test_vectorised_and_plain_loops_agree(fleet, at_goal):
    from comcore.planning import watch

    tracks = FleetIndex(at_goal, headings(fleet), fleet).tracks
    plain = watch.in_range_steps(tracks, at_goal is AtGoal.STAY)
    saved = watch._SMALL
    watch._SMALL = -1  # force the vectorised path
    try:
        vectorised = watch.in_range_steps(tracks, at_goal is AtGoal.STAY)
    finally:
        watch._SMALL = saved
    assert vectorised == plain


@settings(max_examples=200, deadline=None)
@given(fleets, st.sampled_from(list(AtGoal)), st.booleans())
def test_vectorised_conflict_test_agrees_with_the_scan(fleet, at_goal, vectorised):
    from comcore.planning import conflicts

    saved = conflicts._SMALL
    conflicts._SMALL = -1 if vectorised else saved
    try:
        found = conflicts.has_conflict(fleet, at_goal)
    finally:
        conflicts._SMALL = saved
    assert found == (conflicts.earliest_conflict(fleet, at_goal) is not None)


@settings(max_examples=200, deadline=None)
@given(
    fleets,
    st.dictionaries(st.sampled_from(IDS), paths, min_size=1, max_size=2),
    st.sets(st.sampled_from(IDS)),
    st.integers(min_value=0, max_value=20),
    st.sampled_from(list(AtGoal)),
    st.sampled_from(MODES),
)
# Found by Hypothesis: under stay, `a` moored early at (1, 0) is met there at step 2 by `b`, who
# arrives later; each mover was judged only to her own horizon, so the meeting was missed.
@example(
    {"a": ((0, 0),), "b": ((0, 0),)}, {"a": ((1, 0),), "b": ((0, 1), (1, 1), (1, 0))}, set(), 4, AtGoal.STAY, "compiled"
)
@example(
    {"a": ((0, 0),), "b": ((0, 0),)}, {"a": ((1, 0),), "b": ((0, 1), (1, 1), (1, 0))}, set(), 4, AtGoal.STAY, "python"
)
def test_a_trial_change_is_judged_as_if_it_were_entered(fleet, trial, certified, until, at_goal, mode):
    """`earliest_if` answers what entering the change and asking `earliest` would (up to `until`),
    and leaves the watch as it was (in each of the watch's modes, :data:`MODES`)."""
    from comcore.planning.tracks import Track

    trial = {v: p for v, p in trial.items() if v in fleet and v not in certified}
    assume(trial)
    assume(certified_pairs_conflict_free(fleet, at_goal, certified))
    with compiled.within(mode == "compiled"):
        index = FleetIndex(at_goal, headings(fleet), fleet, tables=False if mode == "direct" else None)
        watch = ProblemWatch(index)
        before = watch.earliest(certified)
        changed = {v: Track(p, headings(fleet)[v], at_goal) for v, p in trial.items()}
        answer = watch.earliest_if(changed, certified, until)
    assert watch.earliest(certified) == before  # nothing entered
    entered = ProblemWatch(FleetIndex(at_goal, headings(fleet), {**fleet, **trial}))
    expected = entered.earliest(certified)
    if expected is not None and expected.key[0] > until:
        expected = None
    assert answer == expected


@settings(max_examples=150, deadline=None)
@given(
    fleets,
    st.lists(st.tuples(st.sampled_from(IDS), paths), max_size=3),
    st.sampled_from(list(AtGoal)),
    st.booleans(),
)
def test_the_breaches_are_those_of_every_pair_in_range(fleet, changes, at_goal, on):
    """The departures' episodes, judged on the pairs the watch holds a problem for, are every pair's
    (also after plans changed: under ``stay`` a longer plan moves the horizon on) — each pair's steps
    in range found in Python or, with the loops on, with its walk in one compiled call."""
    index = FleetIndex(at_goal, headings({**fleet, **dict(changes)}), fleet)
    watch = ProblemWatch(index)
    for vid, path in changes:
        index.set(vid, path)
        watch.update(vid)
    tracks = index.tracks
    every = [ep for (a, b), steps in watch.pairs() for ep in first_breaches(a, b, tracks[a], tracks[b], steps)]
    with compiled.within(on):
        got = watch.breaches()
    assert [repr(e) for e in got] == [repr(e) for e in every]
    assert got == every
