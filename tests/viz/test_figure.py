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


def _inches(artist, fig):
    box = artist.get_window_extent(fig.canvas.get_renderer())
    return box.x0 / fig.dpi, box.x1 / fig.dpi, box.y0 / fig.dpi, box.y1 / fig.dpi


def test_a_large_fleet_s_figure_keeps_its_plot_whole_and_its_list_beside_it():
    from comcore.planning.solver import solve
    from comcore.traffic import transit_scene
    from comcore.viz.figure import plan_figure

    scenario = transit_scene(1, width=128, height=128, vessels=50, land=0.1)
    solution = solve(scenario)
    assert len(solution.encounters) > 20
    fig = plan_figure(scenario, solution)
    fig.canvas.draw()
    ax = fig.axes[0]
    x0, x1, y0, y1 = _inches(ax, fig)
    assert x1 - x0 >= 8.0 and y1 - y0 >= 8.0  # the plot is not squeezed by the list beside it
    width, height = fig.get_size_inches()
    listing = max(ax.texts, key=lambda t: t.get_text().count("\n"))
    lx0, lx1, ly0, ly1 = _inches(listing, fig)
    assert lx0 >= x1 and lx1 <= width and ly1 <= height  # beside the plot, on the page
    for label in (ax.xaxis.label, ax.yaxis.label, ax.title):  # nothing cut off at the page's edges
        a, b, c, d = _inches(label, fig)
        assert 0 <= a and b <= width and 0 <= c and d <= height


def test_a_long_list_of_encounters_stays_below_the_legend_and_on_the_page():
    import dataclasses

    from comcore.demo import scenario_path
    from comcore.io.scenario_file import load_scenario
    from comcore.planning.solver import solve
    from comcore.viz.figure import plan_figure

    scenario = load_scenario(scenario_path("paper-ten-vessels"))  # ten vessels: the legend is drawn
    solution = solve(scenario)
    many = dataclasses.replace(solution, encounters=solution.encounters * 9)  # 99 to list
    fig = plan_figure(scenario, many)
    fig.canvas.draw()
    ax = fig.axes[0]
    listing = max(ax.texts, key=lambda t: t.get_text().count("\n"))
    assert "more: the solution file lists them all" in listing.get_text()
    _, _, _, top = _inches(listing, fig)
    _, _, legend_bottom, _ = _inches(ax.get_legend(), fig)
    assert top <= legend_bottom and top <= fig.get_size_inches()[1]
