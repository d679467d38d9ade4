from comcore.model import Grid, Heading, chebyshev, manhattan, step


def test_headings_are_clockwise_from_north():
    assert [h.degrees for h in Heading] == [0, 90, 180, 270]
    assert Heading.N.delta == (0, 1) and Heading.E.delta == (1, 0)
    assert Heading.S.delta == (0, -1) and Heading.W.delta == (-1, 0)


def test_starboard_is_clockwise_and_port_anticlockwise():
    for h in Heading:
        assert h.starboard.port is h
        assert h.starboard.starboard is h.reciprocal
    assert Heading.E.starboard is Heading.S
    assert Heading.E.port is Heading.N


def test_between_and_step_agree():
    for h in Heading:
        assert Heading.between((3, 3), step((3, 3), h)) is h


def test_distances():
    assert manhattan((0, 0), (2, 3)) == 5
    assert chebyshev((0, 0), (2, 3)) == 3


def test_grid_origin_is_south_west_and_centres_in_metres():
    g = Grid(7, 5, cell_size=10)
    assert g.centre_m((0, 0)) == (5.0, 5.0)
    assert g.centre_m((6, 4)) == (65.0, 45.0)
    assert g.contains((6, 4)) and not g.contains((7, 4)) and not g.contains((0, -1))
