"""``bench.png``: time against fleet size, log-log, in three panels (matplotlib, imported when drawn)."""

from __future__ import annotations

import math
from pathlib import Path
from statistics import median
from typing import Any

from comcore.bench.given import map_of
from comcore.bench.solvers import LITERAL, UNMENDED

__all__ = ["plot", "movingai_series"]

_MAP_LINES = ("-", "--", "-.", ":")  # (the MovingAI panel: a line style per map)


def plot(path: Path, rows: list[dict[str, Any]]) -> None:
    """Three log-log panels: comcore's scaling on transit traffic (a colour per grid, dotted with
    land); random instances of multi-agent path finding, comcore against each peer (and the paper's
    scenes); the MovingAI instances, comcore against each peer (a line style per map: at each k the
    median time over the map's scenario files, those not solved counted as slowest: :func:`movingai_series`)."""
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from comcore.viz.figure import write_png

    done = [r for r in rows if r.get("solved") and r.get("total_s")]
    fig = Figure(figsize=(15, 5.2))
    FigureCanvasAgg(fig)
    left, middle, right = fig.subplots(1, 3, sharey=True)
    sides = sorted({r["side"] for r in done if r["suite"] == "scaling"})
    colours = colormaps["viridis"]
    for k, side in enumerate(sides):
        for land in (0.0, 0.1):
            pts = sorted(
                (r["vessels"], r["total_s"])
                for r in done
                if r["suite"] == "scaling" and r["side"] == side and abs(r["land"] - land) < 1e-9
            )
            if pts:
                left.plot(
                    *zip(*pts, strict=True),
                    "o-" if land == 0 else "s:",
                    color=colours(k / max(1, len(sides) - 1) * 0.9),
                    markersize=4,
                    label=f"{side}×{side}" + (", 10 % land" if land else ""),
                )
    pts = sorted((r["vessels"], r["total_s"]) for r in done if r["suite"] == "open")
    if pts:
        left.plot(*zip(*pts, strict=True), "D-", color="tab:red", markersize=4, label="256×256, random traffic")
    left.set_title("comcore, transit traffic (and random traffic)", fontsize=10)
    styles = {
        "comcore": ("o", "black"),
        UNMENDED: ("o", "tab:gray"),
        "lacam": ("^", "tab:red"),
        "pibt": ("v", "tab:orange"),
        "cbs": ("s", "tab:purple"),
        "wcbs": ("D", "tab:brown"),
    }
    for solver, (marker, colour) in styles.items():
        pts = sorted((r["vessels"], r["total_s"]) for r in done if r["suite"] == "peers" and r["solver"] == solver)
        if pts:
            line = "-" if solver == "comcore" else (":" if solver == UNMENDED else "--")
            middle.plot(*zip(*pts, strict=True), marker + line, color=colour, markersize=4, label=solver)
    for solver, colour, label in (
        ("comcore", "tab:green", "comcore, the paper's scenes"),
        (LITERAL, "tab:olive", "the paper's literal method, its scenes"),
    ):
        paper = [(r["vessels"], r["total_s"]) for r in done if r["suite"] == "paper" and r["solver"] == solver]
        if paper:
            middle.plot(*zip(*paper, strict=True), "*", color=colour, markersize=8, label=label)
    middle.set_title("random 32×32, stay (the peers solve a relaxed problem)", fontsize=10)
    series = movingai_series(rows)
    maps = sorted({name for name, _ in series})
    labelled: set[str] = set()
    for m, name in enumerate(maps):
        for solver, (marker, colour) in styles.items():
            pts = series.get((name, solver))
            if pts:
                right.plot(
                    *zip(*pts, strict=True),
                    marker + _MAP_LINES[m % len(_MAP_LINES)],
                    color=colour,
                    markersize=4,
                    markerfacecolor=colour if m == 0 else "white",
                    label="_" if solver in labelled else solver,  # (the legend: a solver once, then the maps' lines)
                )
                labelled.add(solver)
    right.set_title("MovingAI instances, first k agents, stay (peers relaxed)", fontsize=10)
    for ax in (left, middle, right):
        ax.set_xscale("log")
        ax.set_yscale("log")
        sizes = sorted({int(x) for line in ax.get_lines() for x in line.get_xdata()})
        ax.set_xticks(sizes, [str(n) for n in sizes])
        ax.xaxis.set_minor_formatter("")
        ax.set_xlabel("vessels" if ax is not right else "agents (k)")
        ax.grid(alpha=0.3, which="both")
        if ax.get_lines() and ax is right:  # (the solvers by colour, then each map by its line)
            from matplotlib.lines import Line2D

            handles, labels = ax.get_legend_handles_labels()
            for m, name in enumerate(maps):
                handles.append(Line2D([], [], color="gray", linestyle=_MAP_LINES[m % len(_MAP_LINES)]))
                labels.append(name)
            ax.legend(handles, labels, fontsize=6.5, loc="best", ncol=2)
        elif ax.get_lines():
            ax.legend(fontsize=7, loc="upper left" if ax is left else "best")  # (the peers panel: clear of its lines)
        else:  # (a run of some suites only: say so rather than leave the panel blank)
            ax.text(0.5, 0.5, "not in this run", transform=ax.transAxes, ha="center", va="center", color="gray")
    left.set_ylabel("time to solve (s)")
    fig.tight_layout()
    write_png(path, fig, 120)


def movingai_series(rows: list[dict[str, Any]]) -> dict[tuple[str, str], list[tuple[int, float]]]:
    """The MovingAI panel's lines, ``(map, solver) -> [(k, seconds)]``: at each k the median time over
    the map's scenario files, a file the solver did not solve (failed, stopped, or not run after a
    failure) counted as slower than any time — so a k where it solved half the files or fewer has no
    point, rather than the median of the few it solved. Past as many maps as there are line styles
    (the whole benchmark has some thirty) the lines would be a tangle: then one line a solver, the
    median over every map's files, named ``all N maps`` — and, where some k ran on fewer maps (the
    built-in suite's 160 and 320 agents, on the benchmark's own two files), how many there
    (``all 7 maps (k = 160, 320: 2)``). ``bench.md``'s table keeps each map."""
    movingai = [r for r in rows if r["suite"] == "movingai"]
    names = {map_of(r) for r in movingai}
    pooled = len(names) > len(_MAP_LINES)
    label = _pooled_label(movingai, len(names)) if pooled else ""
    times: dict[tuple[str, str], dict[int, list[float]]] = {}
    for r in movingai:
        key = (label if pooled else map_of(r), r["solver"])
        solved = r.get("solved") and r.get("total_s")
        times.setdefault(key, {}).setdefault(r["vessels"], []).append(r["total_s"] if solved else math.inf)
    out = {}
    for key, by_k in times.items():
        pts = sorted((k, median(ts)) for k, ts in by_k.items())
        if pts := [(k, t) for k, t in pts if t < math.inf]:
            out[key] = pts
    return out


def _pooled_label(movingai: list[dict[str, Any]], maps: int) -> str:
    """``all N maps``, and the ks that ran on fewer of them, with how many: ``all 7 maps (k = 160, 320: 2)``."""
    per_k: dict[int, set[str]] = {}
    for r in movingai:
        per_k.setdefault(r["vessels"], set()).add(map_of(r))
    fewer = sorted(k for k, ran in per_k.items() if len(ran) < maps)
    if not fewer:
        return f"all {maps} maps"
    counts = " or ".join(str(n) for n in sorted({len(per_k[k]) for k in fewer}))
    return f"all {maps} maps (k = {', '.join(str(k) for k in fewer)}: {counts})"
