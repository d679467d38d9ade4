"""A track's courses: read step by step off the path, or worked out for the whole path — one rule."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.model import AtGoal, Heading
from comcore.planning.tracks import Track, courses_of

from .strategies import walks


@settings(max_examples=400, deadline=None)
@given(walks(12), st.sampled_from([None, *Heading]), st.lists(st.integers(0, 16), max_size=6))
def test_a_course_read_alone_is_the_course_of_the_whole_list(path, heading, asked):
    """Whatever steps are asked first (and beyond the end), before or after the list is made."""
    want = courses_of(path, heading)
    track = Track(path, heading, AtGoal.STAY)
    assert [track.course(t) for t in asked] == [want[min(t, len(path) - 1)] for t in asked]
    assert track.courses == want
    assert [track.course(t) for t in asked] == [want[min(t, len(path) - 1)] for t in asked]


def test_the_rule_on_a_small_case():
    track = Track(((0, 0), (0, 0), (1, 0), (1, 0), (1, 1)), None, AtGoal.LEAVE)
    assert [track.course(t) for t in range(6)] == [Heading.E, Heading.E, Heading.E, Heading.E, Heading.N, Heading.N]
    assert Track(((2, 2), (2, 2)), None, AtGoal.LEAVE).course(1) is None


def test_a_move_that_is_not_to_a_neighbour_raises_when_read():
    track = Track(((0, 0), (1, 0), (3, 0)), Heading.E, AtGoal.LEAVE)
    assert track.course(1) is Heading.E
    with pytest.raises(ValueError, match="not a 4-neighbour"):
        track.course(2)


@settings(max_examples=300, deadline=None)
@given(walks(10), st.integers(0, 11), walks(6))
def test_two_plans_agree_up_to_their_first_difference(path, at, other):
    """A plan and another that keeps it up to a step, then goes its own way (or ends there)."""
    new = path[: min(at, len(path))] + other
    n = min(len(path), len(new))
    want = next((t for t in range(n) if path[t] != new[t]), n)
    assert Track(path, None, AtGoal.STAY).agrees_until(Track(new, None, AtGoal.STAY)) == want
    assert Track(new, None, AtGoal.LEAVE).agrees_until(Track(path, None, AtGoal.LEAVE)) == want
