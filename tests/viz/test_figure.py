"""The plan figure's frame: north-up metres with every cell line drawn."""

from matplotlib.figure import Figure

from comcore.model.grid import Grid
from comcore.viz.figure import draw_water


def test_every_cell_line_is_drawn_those_under_a_labelled_tick_too():
    ax = Figure().add_subplot()
    draw_water(ax, Grid(7, 7, 10.0))  # the paper's grid: every cell line falls on a labelled tick
    assert list(ax.xaxis.get_minorticklocs()) == [10.0 * k for k in range(8)]
    assert list(ax.yaxis.get_minorticklocs()) == [10.0 * k for k in range(8)]
    assert ax.get_xlim() == (0.0, 70.0) and ax.get_ylim() == (0.0, 70.0)  # y grows north: north-up
    assert all(tick.gridline.get_visible() for tick in ax.xaxis.get_minor_ticks())
