"""The count table and the labels, for every pair of approach directions."""

import pytest

from comcore.model import Heading, step
from comcore.planning.colregs import RING, classify, ring_count

CENTRE = (3, 3)


def prev_cell(heading: Heading):
    """Where a vessel on ``heading`` was one step before reaching the centre."""
    return step(CENTRE, heading.reciprocal)


def test_ring_is_anticlockwise_from_east():
    assert RING[0] == (1, 0) and RING[2] == (0, 1) and RING[4] == (-1, 0) and RING[6] == (0, -1)


@pytest.mark.parametrize("hi", list(Heading))
def test_reciprocal_courses_are_head_on(hi):
    s = classify("i", prev_cell(hi), "j", prev_cell(hi.reciprocal), CENTRE)
    assert ring_count(CENTRE, prev_cell(hi), prev_cell(hi.reciprocal)) == 4
    assert s.type == "head-on" and s.give_way is None and s.stand_on is None


@pytest.mark.parametrize("hi", list(Heading))
@pytest.mark.parametrize("side", ["port", "starboard"])
def test_crossing_give_way_has_the_other_on_her_starboard(hi, side):
    # j's heading is i's turned to one side; j then comes from the *other* side of i.
    hj = hi.port if side == "port" else hi.starboard
    s = classify("i", prev_cell(hi), "j", prev_cell(hj), CENTRE)
    assert s.type == "crossing"
    # Heading on i's port turn, j arrives from i's starboard: i must give way (Rule 15).
    j_on_i_starboard = hj is hi.port
    assert s.give_way == ("i" if j_on_i_starboard else "j")
    assert s.stand_on == ("j" if j_on_i_starboard else "i")
    count = ring_count(CENTRE, prev_cell(hi), prev_cell(hj))
    assert count == (2 if j_on_i_starboard else 6)


@pytest.mark.parametrize("hi", list(Heading))
@pytest.mark.parametrize("hj", list(Heading))
def test_classification_is_symmetric(hi, hj):
    if hi is hj:
        return
    a = classify("i", prev_cell(hi), "j", prev_cell(hj), CENTRE)
    b = classify("j", prev_cell(hj), "i", prev_cell(hi), CENTRE)
    assert a == b


def test_same_previous_cell_is_not_classified():
    assert classify("i", (2, 3), "j", (2, 3), CENTRE) is None
