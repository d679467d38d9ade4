"""Figures and animations of simulated runs (headless: Agg canvas, GIF through Pillow)."""

from __future__ import annotations

import io
import math
from bisect import bisect_left, bisect_right
from collections import defaultdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

from comcore.io.atomic import write_bytes_atomic
from comcore.viz.figure import draw_water, mark_scale, plot_inches, vessel_colours, write_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from comcore.sim.simulator import SimResult

__all__ = ["run_figure", "save_run_figure", "save_animation"]


def _background(ax: Axes, result: SimResult) -> None:
    draw_water(ax, result.scenario.grid)


def _tracks(result: SimResult) -> dict[str, list[tuple[float, float, float, float]]]:
    out: dict[str, list[tuple[float, float, float, float]]] = defaultdict(list)
    for s in result.samples:
        out[s.vessel].append((s.t, s.x, s.y, s.heading))
    return out


def _centres(path: Any, L: float) -> tuple[list[float], list[float]]:
    return [(x + 0.5) * L for x, _ in path], [(y + 0.5) * L for _, y in path]


def save_run_figure(path: str | Path, result: SimResult, *, dpi: int = 130) -> None:
    """Tracks flown (solid), phase-1 plans (dashed), starts ●, goals +, replans marked ×; a PNG, SVG
    or PDF by the suffix of ``path``."""
    write_figure(path, run_figure(result), dpi)


def run_figure(result: SimResult) -> Figure:
    """The figure :func:`save_run_figure` writes (on an Agg canvas)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    grid = result.scenario.grid
    side = plot_inches(grid)  # (the plot grows with the grid, as the plan figure's does)
    fig = Figure(figsize=(side + (1.6 if len(result.scenario.vessels) <= 12 else 0.4), side + 0.4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    _background(ax, result)
    k = mark_scale(ax, grid)
    L = grid.cell_size
    colours = vessel_colours([v.id for v in result.scenario.vessels])
    tracks = _tracks(result)
    for v in result.scenario.vessels:
        c = colours[v.id]
        xs, ys = _centres(result.phase1[v.id], L)
        ax.plot(xs, ys, "--", color=c, alpha=0.45, linewidth=1.1 * k)
        tr = tracks[v.id]
        ax.plot([p[1] for p in tr], [p[2] for p in tr], "-", color=c, linewidth=2.0 * k, label=v.id)
        for t0, _ in result.plans[v.id][1:]:
            p = min(tr, key=lambda q: abs(q[0] - t0))
            ax.plot(p[1], p[2], "x", color=c, markersize=8 * k, markeredgewidth=2 * k)
        sx, sy = grid.centre_m(v.start)
        gx, gy = grid.centre_m(v.goal)
        ax.plot(sx, sy, "o", color=c, markersize=8 * k, markeredgecolor="black", markeredgewidth=0.6)
        ax.plot(gx, gy, "+", color=c, markersize=13 * k, markeredgewidth=2.5 * k)
    from comcore.sim.metrics import closest_approach

    ca = closest_approach(result)
    closest = (
        f"closest approach {ca['separation_m']:.1f} m at t={ca['t']} s"
        if ca["t"] is not None
        else "no two vessels at sea at one time"
    )
    ax.set_title(
        f"{result.scenario.name}: simulated, {len(result.events)} replan(s)\n{closest} (× = replan)", fontsize=10
    )
    if len(result.scenario.vessels) <= 12:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fig.tight_layout()
    return fig


def _glyph(x: float, y: float, heading: float, length: float) -> list[tuple[float, float]]:
    """A boat outline, bow pointing along ``heading`` (clockwise from north)."""
    h = math.radians(heading)
    fwd = (math.sin(h), math.cos(h))
    stb = (math.cos(h), -math.sin(h))
    pts = [(0.6, 0.0), (-0.4, 0.35), (-0.4, -0.35)]
    return [(x + length * (a * fwd[0] + b * stb[0]), y + length * (a * fwd[1] + b * stb[1])) for a, b in pts]


def save_animation(
    path: str | Path, result: SimResult, *, fps: int = 8, max_frames: int = 240, dpi: int = 100, progress: bool = True
) -> int:
    """Write an animated GIF of the run; returns the number of frames (6 in square at ``dpi``: 600 pixels).

    Vessel glyphs turned to their heading, trails, each vessel's current plan, and the
    latest replan (its group ringed, its encounters written) highlighted for a while.

    The frame — the water, its cell lines and land, the axes and the layout — is drawn once and
    kept as pixels, and each vessel's artists are made once; a frame restores those pixels and
    draws only what moves on them (the figure rebuilt for every frame spent most of its time
    making tick marks and laying the page out again).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle, Polygon
    from PIL import Image

    sc = result.scenario
    L = sc.grid.cell_size
    tracks = _tracks(result)
    end = max(s.t for s in result.samples)
    frame_dt = max(1.0, end / max_frames)
    times = [k * frame_dt for k in range(int(end / frame_dt) + 1)]
    colours = vessel_colours([v.id for v in sc.vessels])
    glyph_len = max(L * 0.45, max(v.length for v in sc.vessels))  # visible even when hulls are small
    leave = sc.at_goal.value == "leave"
    fig = Figure(
        figsize=(6.0, 6.0), dpi=dpi
    )  # (the dpi was taken and not used: the frames were 600 px whatever it said)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    _background(ax, result)
    title = ax.set_title(f"{sc.name}\nreplan", fontsize=8)  # (two lines: the layout keeps room for a replan's)
    fig.tight_layout()
    drawn = {}
    for v in sc.vessels:
        c = colours[v.id]
        (plan_line,) = ax.plot([], [], ":", color=c, alpha=0.6, linewidth=1.0)
        (trail_line,) = ax.plot([], [], "-", color=c, linewidth=2.0, alpha=0.8)
        glyph = ax.add_patch(
            Polygon([(0, 0)] * 3, closed=True, facecolor=c, edgecolor="black", linewidth=0.6, zorder=5)
        )
        ring = ax.add_patch(Circle((0, 0), 0.6 * L, fill=False, edgecolor="crimson", linewidth=1.2, zorder=4))
        gx, gy = sc.grid.centre_m(v.goal)
        (goal,) = ax.plot([gx], [gy], "+", color=c, markersize=10, markeredgewidth=2)
        plans = result.plans[v.id]
        drawn[v.id] = (plan_line, trail_line, glyph, ring, goal, [p[0] for p in tracks[v.id]], [t0 for t0, _ in plans])
    # What moves is drawn over the still frame in the order the figure would draw it: by zorder,
    # then as added (the plans, trails and goals, the north mark over them, then the rings, then the
    # glyphs; the title last).
    layered = [a for d in drawn.values() for a in d[:5]] + list(ax.texts)
    moving = sorted(layered, key=lambda a: a.get_zorder()) + [title]
    for artist in moving:
        artist.set_animated(True)  # (left out of the still frame)
    canvas.draw()
    still = canvas.copy_from_bbox(fig.bbox)
    centres: dict[int, tuple[list[float], list[float]]] = {}  # a plan's cell centres, by the plan's id
    frames = []
    bar = None
    if progress:
        from rich.console import Console
        from rich.progress import Progress

        bar = Progress(console=Console(stderr=True), transient=True)
        bar.start()
        task = bar.add_task(f"rendering {Path(path).name}", total=len(times))
    try:
        for t in times:
            event = next((e for e in reversed(result.events) if e.t <= t < e.t + 8 * result.step_s), None)
            for v in sc.vessels:
                plan_line, trail_line, glyph, ring, goal, stamps, plan_starts = drawn[v.id]
                track = tracks[v.id]
                n = bisect_right(stamps, t)  # her samples up to t
                shown = n > 0 and not (leave and track[n - 1][0] < t - 1.0)  # (not yet out, or left the area)
                for artist in (plan_line, trail_line, glyph, goal):
                    artist.set_visible(shown)
                ring.set_visible(shown and event is not None and v.id in event.vessels)
                if not shown:
                    continue
                plan = result.plans[v.id][bisect_right(plan_starts, t) - 1][1]
                if id(plan) not in centres:
                    centres[id(plan)] = _centres(plan, L)
                plan_line.set_data(*centres[id(plan)])
                trail = track[bisect_left(stamps, t - 12 * result.step_s) : n]
                trail_line.set_data([p[1] for p in trail], [p[2] for p in trail])
                _, x, y, hd = track[n - 1]
                glyph.set_xy(_glyph(x, y, hd, glyph_len))
                ring.set_center((x, y))
            text = f"{sc.name}   t = {t:5.1f} s"
            if event is not None:
                what = "; ".join(event.encounters[:2]) or event.status
                text += f"\nreplan at {event.t:.0f} s: {what}" + ("" if event.agreed else "  [DISAGREEMENT]")
            title.set_text(text)
            canvas.restore_region(still)
            for artist in moving:
                if artist.get_visible():
                    ax.draw_artist(artist)
            rgba = canvas.buffer_rgba()
            img = Image.frombuffer("RGBA", canvas.get_width_height(), bytes(rgba), "raw", "RGBA", 0, 1)
            frames.append(
                img.convert("RGB").quantize(colors=64, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
            )
            if bar is not None:
                bar.advance(task)
    finally:
        if bar is not None:
            bar.stop()
    buf = io.BytesIO()
    frames[0].save(buf, format="GIF", save_all=True, append_images=frames[1:], duration=int(1000 / fps), loop=0)
    write_bytes_atomic(path, buf.getvalue())
    return len(frames)
