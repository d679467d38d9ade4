"""The paper-style plan figure: north-up, metres on the axes (SPEC §1).

Grid lines at cell edges, land shaded, starts ●, goals +, phase-1 paths dashed,
resolved paths solid, and every resolved encounter's conflict cell and 3×3
collision grid outlined with its type and roles.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING, Any

from comcore.io.atomic import write_bytes_atomic
from comcore.model.grid import Grid
from comcore.model.scenario import Scenario
from comcore.model.solution import Solution
from comcore.viz.formats import figure_format

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["draw_plan", "draw_water", "plan_figure", "save_plan_figure", "vessel_colours", "write_figure", "write_png"]

_PALETTE = (
    "tab:red",
    "tab:blue",
    "tab:green",
    "tab:orange",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "tab:gray",
)


def vessel_colours(ids: list[str]) -> dict[str, Any]:
    """A colour per vessel: its id when that names a colour (``red``), else the palette in id order."""
    from matplotlib.colors import is_color_like

    out: dict[str, Any] = {}
    k = 0
    for vid in sorted(ids):
        if is_color_like(vid) and vid not in ("none",):
            out[vid] = vid
        else:
            out[vid] = _PALETTE[k % len(_PALETTE)]
            k += 1
    return out


def draw_plan(
    ax: Axes, scenario: Scenario, solution: Solution | None = None, *, title: str | None = None, before: bool = False
) -> None:
    """Draw ``scenario`` and, if given, ``solution``: resolved paths solid over the phase-1 ones
    dashed, or with ``before`` only the phase-1 paths and the conflicts they would meet."""

    g = scenario.grid
    L = g.cell_size
    W, H = g.width * L, g.height * L
    draw_water(ax, g)
    k = mark_scale(ax, g)  # markers and lines as drawn on a small grid, smaller where cells are small
    ids = [v.id for v in scenario.vessels]
    colours = vessel_colours(ids)
    n = len(ids)
    offsets = {vid: ((k - (n - 1) / 2) * min(0.05, 0.4 / max(n, 1))) * L for k, vid in enumerate(ids)}
    if solution is not None and before:
        _draw_conflicts(ax, scenario, solution, L)
    elif solution is not None:
        _draw_encounters(ax, solution, L, beside=1.12 if scenario.origin is not None else 1.02)
    for v in scenario.vessels:
        c = colours[v.id]
        off = offsets[v.id]
        if solution is not None and before:
            _line(ax, solution.initial_paths[v.id], L, off, color=c, linestyle="--", linewidth=2.0 * k, label=v.id)
        elif solution is not None:
            _line(ax, solution.initial_paths[v.id], L, off, color=c, linestyle="--", linewidth=1.2 * k, alpha=0.55)
            _line(ax, solution.paths[v.id], L, off, color=c, linestyle="-", linewidth=2.2 * k, label=v.id)
        if solution is not None and not before:
            held = sorted({solution.paths[v.id][t] for t in solution.speed_changes().get(v.id, ())})
            if held:  # where she slows down (holds a cell): a speed change
                ax.plot(
                    [(x + 0.5) * L + off for x, _ in held],
                    [(y + 0.5) * L + off for _, y in held],
                    "s",
                    markersize=8 * k,
                    markerfacecolor="none",
                    markeredgecolor=c,
                    markeredgewidth=1.5 * k,
                    zorder=6,
                )
        sx, sy = g.centre_m(v.start)
        gx, gy = g.centre_m(v.goal)
        ax.plot(sx, sy, "o", color=c, markersize=9 * k, zorder=5, markeredgecolor="black", markeredgewidth=0.6)
        ax.plot(gx, gy, "+", color=c, markersize=14 * k, markeredgewidth=2.5 * k, zorder=5)
        if v.heading is not None:
            dx, dy = v.heading.delta
            ax.annotate(
                "",
                xy=(sx + 0.42 * L * dx, sy + 0.42 * L * dy),
                xytext=(sx, sy),
                arrowprops={"arrowstyle": "-|>", "color": c, "lw": 1.5 * k, "mutation_scale": 10 * k},
                zorder=6,
            )
    if solution is not None and not before and solution.speed_changes():
        ax.plot([], [], "s", markerfacecolor="none", markeredgecolor="0.3", label="slows down (holds)")
    if solution is not None and n <= 12:
        ax.legend(
            loc="upper left",
            bbox_to_anchor=(1.12 if scenario.origin is not None else 1.01, 1.0),
            fontsize=8,
            title="vessels",
            title_fontsize=8,
            frameon=False,
        )
    ax.set_title(title or _title(scenario, solution, before), fontsize=10)
    if scenario.origin is not None:
        geo_ticks(ax, scenario.origin, W, H)


def geo_ticks(ax: Axes, origin: tuple[float, float], width_m: float, height_m: float) -> None:
    """Longitude along the top and latitude along the right of a metric, north-up plot."""
    import numpy as np
    from pyproj.enums import TransformDirection

    from comcore.io.geo import LocalFrame

    frame = LocalFrame(*origin)
    tr = frame._fwd
    mid_lat = frame.to_latlon(width_m / 2, height_m / 2)[0]
    mid_lon = frame.to_latlon(width_m / 2, height_m / 2)[1]

    def x_to_lon(x: Any) -> Any:
        x = np.asarray(x, dtype=float)
        lon, _ = tr.transform(x, np.full_like(x, height_m / 2), direction=TransformDirection.INVERSE)
        return lon

    def lon_to_x(lon: Any) -> Any:
        lon = np.asarray(lon, dtype=float)
        x, _ = tr.transform(lon, np.full_like(lon, mid_lat))
        return x

    def y_to_lat(y: Any) -> Any:
        y = np.asarray(y, dtype=float)
        _, lat = tr.transform(np.full_like(y, width_m / 2), y, direction=TransformDirection.INVERSE)
        return lat

    def lat_to_y(lat: Any) -> Any:
        lat = np.asarray(lat, dtype=float)
        _, y = tr.transform(np.full_like(lat, mid_lon), lat)
        return y

    top = ax.secondary_xaxis("top", functions=(x_to_lon, lon_to_x))
    right = ax.secondary_yaxis("right", functions=(y_to_lat, lat_to_y))
    top.set_xlabel("longitude (°E)", fontsize=8)
    right.set_ylabel("latitude (°N)", fontsize=8)
    for axis in (top, right):
        axis.tick_params(labelsize=6)
    top.xaxis.set_major_formatter(lambda v, _: f"{v:.4f}")
    right.yaxis.set_major_formatter(lambda v, _: f"{v:.4f}")


def draw_water(ax: Axes, g: Grid) -> None:
    """The north-up metric frame of a grid: cell lines, land shaded, a north mark (SPEC §1)."""
    from matplotlib.patches import Rectangle

    L = g.cell_size
    ax.set_xlim(0, g.width * L)
    ax.set_ylim(0, g.height * L)  # y grows north: north-up
    ax.set_aspect("equal")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    if g.width <= 64 and g.height <= 64:
        # Every cell line, those under a labelled tick too (matplotlib drops a minor tick where a
        # major one is: on the paper's 7 × 7 grid of 10 m cells, every one of them).
        ax.xaxis.remove_overlapping_locs = ax.yaxis.remove_overlapping_locs = False
        ax.set_xticks([x * L for x in range(g.width + 1)], minor=True)
        ax.set_yticks([y * L for y in range(g.height + 1)], minor=True)
        ax.grid(which="minor", color="0.85", linewidth=0.6)
    ax.tick_params(which="minor", length=0)
    for x, y in sorted(g.obstacles):
        ax.add_patch(Rectangle((x * L, y * L), L, L, facecolor="0.55", edgecolor="0.4", linewidth=0.5, zorder=1))
    ax.text(0.99, 0.99, "N ↑", transform=ax.transAxes, ha="right", va="top", fontsize=9, fontweight="bold")


def _line(ax: Axes, path: tuple[tuple[int, int], ...], L: float, off: float, **kw: Any) -> None:
    xs = [(x + 0.5) * L + off for x, _ in path]
    ys = [(y + 0.5) * L + off for _, y in path]
    ax.plot(xs, ys, zorder=3, solid_capstyle="round", **kw)


def _draw_encounters(ax: Axes, solution: Solution, L: float, *, beside: float = 1.02) -> None:
    """The encounters' collision grids on the plot, and past 3 of them their list beside it (in
    ``beside`` axes widths; cut to what fits by :func:`_fit_list` once the page is laid out)."""
    from matplotlib.patches import Rectangle

    terse = len(solution.encounters) > 3  # many encounters: number the cells, list them beside the plot
    by_cell: dict[tuple[int, int], list[int]] = {}
    for k, e in enumerate(solution.encounters, start=1):
        x, y = e.cell
        by_cell.setdefault(e.cell, []).append(k)
        ax.add_patch(
            Rectangle(
                ((x - 1) * L, (y - 1) * L),
                3 * L,
                3 * L,
                fill=False,
                edgecolor="goldenrod",
                linestyle=":",
                linewidth=1.2,
                zorder=2,
            )
        )
        ax.add_patch(Rectangle((x * L, y * L), L, L, facecolor="gold", alpha=0.35, edgecolor="goldenrod", zorder=2))
    for (x, y), ks in by_cell.items():
        if terse:
            label = ",".join(map(str, ks))
        else:
            label = "\n".join(_encounter_label(k, solution.encounters[k - 1]) for k in ks)
        ax.text(
            (x + 0.5) * L,
            (y + 0.5) * L,
            label,
            ha="center",
            va="center",
            fontsize=6.5 if terse else 5.5,
            zorder=7,
            bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "alpha": 0.75, "linewidth": 0},
        )
    if terse:
        # (no more lines than the page could hold, a line at least its type's height: what _fit_list
        # measures stays short for a crowd's thousand encounters)
        most = int(ax.figure.get_size_inches()[1] * 72 / 5.5)
        lines = [_encounter_label(k, e).replace("\n", " ") for k, e in enumerate(solution.encounters[:most], 1)]
        ax.text(beside, 0.0, "\n".join(lines), transform=ax.transAxes, ha="left", va="bottom", fontsize=5.5, gid=_LIST)
    for u in solution.unresolved:
        x, y = u.conflict.cell
        ax.add_patch(Rectangle((x * L, y * L), L, L, facecolor="none", edgecolor="crimson", linewidth=2, zorder=7))
        ax.text((x + 0.5) * L, (y + 1.05) * L, "unresolved", ha="center", fontsize=6, color="crimson", zorder=7)


_LIST = "encounter-list"  # (the gid of the list of encounters beside the plot)


def _fit_list(fig: Figure, ax: Axes, total: int) -> None:
    """Cut the list of encounters beside the plot (if there is one) to the lines that fit between
    the bottom of the plot and the legend above it (or the top of the page), as drawn."""
    listing = next((t for t in ax.texts if t.get_gid() == _LIST), None)
    if listing is None:
        return
    renderer = fig.canvas.get_renderer()
    legend = ax.get_legend()
    ceiling = legend.get_window_extent(renderer).y0 if legend is not None else fig.bbox.y1
    lines = listing.get_text().split("\n")
    box = listing.get_window_extent(renderer)
    fit = int((ceiling - 4 - box.y0) / (box.height / len(lines)))  # (4 px apart from the legend)
    if fit >= len(lines) == total:
        return
    shown = lines[: max(0, min(fit, len(lines)) - 1)]
    listing.set_text("\n".join([*shown, f"… and {total - len(shown)} more: the solution file lists them all"]))


def plot_inches(g: Grid) -> float:
    """The side of a plot of grid ``g``, in inches: 5 up to 32 cells a side, growing to 9 at 128."""
    return min(9.0, max(5.0, 5.0 + (max(g.width, g.height) - 32) / 24))


def mark_scale(ax: Axes, g: Grid) -> float:
    """The scale of markers and line widths: 1 where a cell is drawn 16 points wide or more (the
    paper's 7 × 7 grid), less on a finer grid, down to 0.3, so that a vessel's mark and track stay
    about a cell wide."""
    w_in, h_in = ax.figure.get_size_inches()
    box = ax.get_position()
    cell_pt = 72 * min(box.width * w_in / g.width, box.height * h_in / g.height)
    return min(1.0, max(0.3, cell_pt / 16))


def _encounter_label(k: int, e: Any) -> str:
    if e.fleet_replan:
        return f"{k}: {e.type} t={e.time}\n{' & '.join(e.vessels)}\nfleet replanned ({len(e.steps_added)} vessels)"
    mending = f"\n(mending {e.mending})" if e.mending else ""  # (step 4: a round over the finished plan)
    if e.type == "crossing":
        return f"{k}: crossing t={e.time}\n{e.give_way} gives way\n{e.stand_on} stands on{mending}"
    return f"{k}: {e.type} t={e.time}\n{' & '.join(e.vessels)}{mending}"


def _draw_conflicts(ax: Axes, scenario: Scenario, solution: Solution, L: float) -> None:
    from comcore.planning.conflicts import iter_conflicts

    for c in iter_conflicts(solution.initial_paths, scenario.at_goal):
        x, y = c.cell
        ax.plot((x + 0.5) * L, (y + 0.5) * L, "X", color="crimson", markersize=13, zorder=8, markeredgecolor="white")
        ax.text(
            (x + 0.5) * L,
            (y + 0.85) * L,
            f"{c.kind.value} t={c.time}",
            ha="center",
            fontsize=6,
            color="crimson",
            zorder=8,
        )


def _title(scenario: Scenario, solution: Solution | None, before: bool = False) -> str:
    if solution is not None and before:
        return f"{scenario.name}: before COMCORE (phase-1 paths)\n× marks where they would collide"
    if solution is None:
        return f"{scenario.name}: {len(scenario.vessels)} vessels"
    added = sum(solution.steps_added().values())
    return (
        f"{scenario.name}: {solution.status}, {len(solution.encounters)} encounter(s), "
        f"+{added} step(s)\n(phase 1 dashed, COMCORE solid)"
    )


def save_plan_figure(
    path: str | Path,
    scenario: Scenario,
    solution: Solution | None = None,
    *,
    title: str | None = None,
    dpi: int = 130,
    before: bool = False,
) -> None:
    """Draw and write a PNG, SVG or PDF (by the suffix of ``path``) atomically (headless: no pyplot,
    no display needed)."""
    write_figure(path, plan_figure(scenario, solution, title=title, before=before), dpi)


def write_png(path: str | Path, fig: Figure, dpi: int) -> None:
    """``fig`` rendered as a PNG at ``dpi`` and written atomically (the figures of fixed names)."""
    write_figure(path, fig, dpi, fmt="png")


def write_figure(path: str | Path, fig: Figure, dpi: int, *, fmt: str | None = None) -> None:
    """``fig`` rendered at ``dpi`` in ``fmt`` (default: by the suffix of ``path``, PNG, SVG or PDF:
    :func:`~comcore.viz.formats.figure_format`) and written atomically (every figure comcore writes).
    A vector figure carries no creation date and no random ids, so that one plan drawn twice is the
    same file."""
    import matplotlib

    fmt = fmt or figure_format(path)
    buf = io.BytesIO()
    metadata = {"png": None, "svg": {"Date": None}, "pdf": {"CreationDate": None}}[fmt]
    with matplotlib.rc_context({"svg.hashsalt": "comcore"}):  # (the SVG's ids: not random)
        fig.savefig(buf, format=fmt, dpi=dpi, metadata=metadata)
    write_bytes_atomic(path, buf.getvalue())


def plan_figure(
    scenario: Scenario, solution: Solution | None = None, *, title: str | None = None, before: bool = False
) -> Figure:
    """The figure :func:`save_plan_figure` writes (on an Agg canvas)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    g = scenario.grid
    # The plot grows with the grid (plot_inches), with margins for its
    # labels (and the longitudes and latitudes of a geographic scene) and a column to its right for
    # the legend (up to 12 vessels, at the top) and the list of encounters (more than 3, at the
    # bottom), so that neither is taken out of the plot.
    geo = scenario.origin is not None
    plot_in = plot_inches(g)
    legend_in = 1.6 if solution is not None and len(scenario.vessels) <= 12 else 0.0
    listing_in = 2.9 if solution is not None and not before and len(solution.encounters) > 3 else 0.0
    left, bottom, top = 0.8, 0.6, 0.6 + (0.5 if geo else 0.0)
    right = 0.25 + (0.8 if geo else 0.0) + max(legend_in, listing_in)
    width_in, height_in = left + plot_in + right, bottom + plot_in + top
    fig = Figure(figsize=(width_in, height_in))
    FigureCanvasAgg(fig)
    fig.subplots_adjust(
        left=left / width_in, right=1 - right / width_in, bottom=bottom / height_in, top=1 - top / height_in
    )
    ax = fig.add_subplot()
    ax.set_anchor("W")  # (a grid wider than high or higher than wide keeps to the left, by its labels)
    draw_plan(ax, scenario, solution, title=title, before=before)
    if solution is not None:
        _fit_list(fig, ax, len(solution.encounters))
    return fig
