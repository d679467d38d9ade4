"""The plan readers the reports are made of, against their plain definitions."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.model.geometry import Heading
from comcore.model.solution import first_action, holds
from comcore.planning.repair import _same_track, _without_holds

from ..planning.strategies import walk, walks


def _first_action(old, new):
    for k in range(1, min(len(old), len(new))):
        if old[k] == new[k]:
            continue
        if new[k] == new[k - 1]:
            return "slow-down"
        if old[k] == old[k - 1]:
            return "speed-up"
        was, now = Heading.between(old[k - 1], old[k]), Heading.between(new[k - 1], new[k])
        return "starboard" if now is was.starboard else "port" if now is was.port else "other"
    return None if old == new else "other"


@settings(max_examples=300, deadline=None)
@given(walks(14))
def test_holds_and_the_plan_without_them(path):
    assert holds(path) == tuple(t for t in range(1, len(path)) if path[t] == path[t - 1])
    assert _without_holds(path) == path[:1] + tuple(c for t, c in enumerate(path[1:], 1) if c != path[t - 1])


_moves = st.lists(st.sampled_from([(1, 0), (0, 1), (-1, 0), (0, -1), (0, 0)]), max_size=8)


@settings(max_examples=400, deadline=None)
@given(walks(10), st.integers(0, 10), _moves)
def test_the_first_action_of_a_changed_plan(old, at, moves):
    """``new`` keeps ``old`` up to a step, then goes its own way (holds, turns, or the same moves)."""
    k = min(at, len(old) - 1)
    new = old[:k] + walk(old[k], moves)
    assert first_action(old, new) == _first_action(old, new)


@settings(max_examples=600, deadline=None)
@given(walks(10), st.integers(0, 10), _moves, st.lists(st.integers(0, 12), max_size=3))
def test_the_same_track_held_at_other_steps(old, at, moves, held):
    """``new`` keeps ``old`` up to a step and goes its own way, or is ``old`` held at other steps."""
    k = min(at, len(old) - 1)
    new = old[:k] + walk(old[k], moves)
    if len(held) > 1:  # (old itself, a cell held longer here and there)
        new = list(_without_holds(old))
        for t in held:
            t = min(t, len(new) - 1)
            new.insert(t, new[t])
        new = tuple(new)
    assert _same_track(old, new) == (_without_holds(old) == _without_holds(new))


def test_a_replan_on_the_same_track_is_named_by_its_first_change_of_speed():
    """A replan that only changes where a vessel holds is a slow-down if she first holds more,
    a speed-up if she first holds less (until session 25 both were slow-downs)."""
    from types import SimpleNamespace

    from comcore.planning.repair import _manoeuvre_name

    crossing = SimpleNamespace(type="crossing", give_way="a", stand_on="b")
    straight = ((0, 0), (1, 0), (2, 0), (3, 0))
    held_at_1 = ((0, 0), (0, 0), (1, 0), (2, 0), (3, 0))
    held_at_3 = ((0, 0), (1, 0), (2, 0), (2, 0), (3, 0))
    assert _manoeuvre_name(crossing, "a", straight, held_at_1, 0) == "slow-down"
    assert _manoeuvre_name(crossing, "a", held_at_1, straight, 0) == "speed-up"  # the hold taken out
    assert _manoeuvre_name(crossing, "a", held_at_1, held_at_3, 0) == "speed-up"  # the hold put later
    assert _manoeuvre_name(crossing, "a", held_at_3, held_at_1, 0) == "slow-down"  # the hold put earlier
    assert _manoeuvre_name(crossing, "a", straight, held_at_1, 1) == "rule-2b-departure"
