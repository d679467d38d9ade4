from comcore.planning.detours import give_way_insertion, head_on_insertion, ring_walk, splice


def test_ring_walk_goes_anticlockwise():
    assert ring_walk((3, 3), (4, 3), (3, 4)) == ((4, 3), (4, 4), (3, 4))


def test_head_on_insertions_of_the_worked_example():
    assert head_on_insertion((3, 3), (2, 3), (4, 3)) == ((2, 3), (2, 2), (3, 2), (4, 2), (4, 3))
    assert head_on_insertion((3, 3), (4, 3), (2, 3)) == ((4, 3), (4, 4), (3, 4), (2, 4), (2, 3))


def test_give_way_passes_astern_then_through_the_centre():
    assert give_way_insertion((3, 3), (2, 3), (3, 2), (4, 3)) == ((2, 3), (2, 2), (3, 2), (3, 3), (4, 3))


def test_give_way_that_ends_on_its_next_cell_stops_there():
    # Give-way from the west turning south at the centre: the stand-on came from the south.
    assert give_way_insertion((3, 3), (2, 3), (3, 2), (3, 2)) == ((2, 3), (2, 2), (3, 2))


def test_splice_replaces_the_window():
    path = tuple((x, 3) for x in range(7))
    out = splice(path, 3, ((2, 3), (2, 2), (3, 2), (4, 2), (4, 3)))
    assert out[0] == path[0] and out[-1] == path[-1]
    assert out == ((0, 3), (1, 3), (2, 3), (2, 2), (3, 2), (4, 2), (4, 3), (5, 3), (6, 3))
