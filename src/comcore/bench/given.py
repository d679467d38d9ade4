"""The MovingAI files a user gives ``comcore bench`` (``--movingai MAP SCEN``), run as the standard does.

The bench ships seven MovingAI maps with one scenario file each (two of them the benchmark's own).
A researcher comparing planners runs the whole benchmark — every scenario file of a map (25
``random`` and 25 ``even`` ones each), with more and more agents — and reports, per map and fleet
size, how many instances each solver solved within its time limit and how long it took. So
``comcore bench --movingai MAP SCEN [SCEN ...] [--movingai MAP SCEN ...] [--agents 10,20,40,80]`` (a
map, then one or more of its scenario files, for each map) runs those files instead of the bench's
own instances:

- each map and scenario file makes one *family*: its first ``k`` agents for each ``k`` of ``--agents``
  (``at_goal: stay``), comcore and the peers side by side as on the bench's own MovingAI
  instances; a ``k`` above the agents a file has is left out, and said;
- a solver that fails a family at some ``k`` (unsolved, or stopped at the time limit) is not run
  on it at the larger ones — the benchmark's "until failure" — and its rows say so;
- ``bench.md`` gains a table by map and fleet size (:func:`by_map`): each solver's instances
  solved, and the median and slowest of their times; the plot's MovingAI panel draws the median
  over a map's scenario files.

Every file is read and checked before anything runs (:func:`given_instances`): a problem is one
line naming the file, the line and what is wrong, exit 2, nothing written.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from statistics import median
from typing import Any

from comcore.bench.movingai import agents as _agents
from comcore.bench.movingai import blocked_share, file_scenario, first_agents, read_map, read_scen
from comcore.errors import InputError
from comcore.model.grid import Grid
from comcore.stats import share

__all__ = ["AGENTS", "given_instances", "parse_agents", "by_map", "map_of", "family_of", "MOST_AGENTS"]

#: ``--agents`` when not given: the fleet sizes of the bench's own MovingAI instances.
AGENTS = (10, 20, 40, 80)
#: The most agents ``--agents`` may ask for (a scenario file of the benchmark has at most 1 000 lines).
MOST_AGENTS = 10_000


def parse_agents(text: str) -> tuple[int, ...]:
    """``--agents``: fleet sizes, comma-separated (``10,20,40``), each from 1 to :data:`MOST_AGENTS`;
    returned in increasing order, once each."""
    sizes = []
    for part in text.split(","):
        part = part.strip()
        if not part.isdigit() or not 1 <= int(part) <= MOST_AGENTS:
            raise InputError(
                "--agents", None, f"must be whole numbers from 1 to {MOST_AGENTS}, comma-separated, not {text!r}"
            )
        sizes.append(int(part))
    return tuple(sorted(set(sizes)))


def given_instances(pairs: Sequence[tuple[str, str]], agents: Sequence[int]) -> tuple[list[Any], list[str]]:
    """The bench's instances of the ``(map file, scenario file)`` ``pairs``, each family's in
    increasing ``k``, and what was left out (a ``k`` above a file's agents), to be said. Reads and
    checks every file first: an :class:`~comcore.errors.InputError` for the first problem."""
    from comcore.bench.run import Instance

    out, left_out = [], []
    names: dict[str, str] = {}
    grids: dict[Path, Grid] = {}  # (a map with 25 scenario files is read once)
    for map_file, scen_file in pairs:
        map_path, scen_path = Path(map_file), Path(scen_file)
        if map_path not in grids:
            grids[map_path] = read_map(map_path)
        grid = grids[map_path]
        found = read_scen(scen_path, grid, map_path.name)
        count = len(found)
        ks = [k for k in agents if k <= count]
        if not ks:
            raise InputError(scen_file, None, f"{_agents(count)}, fewer than the fewest asked for ({min(agents)})")
        if len(ks) < len(agents):
            left_out.append(
                f"{scen_file}: {_agents(count)}, so k {', '.join(str(k) for k in agents if k > count)} left out"
            )
        first_agents(found, ks[-1], str(scen_path))  # (the largest fleet holds every smaller one: checked once)
        family = scen_path.stem if scen_path.stem.startswith(map_path.stem) else f"{map_path.stem}-{scen_path.stem}"
        if family in names:
            raise InputError(scen_file, None, f"makes the instances of {names[family]} again (both named {family!r})")
        names[family] = scen_file
        side = max(grid.width, grid.height)
        for k in ks:
            out.append(
                Instance(
                    "movingai", f"{family}-k{k}", _maker(map_path, scen_path, k, f"{family}-k{k}"), k, side,
                    blocked_share(grid), peers=True, map=map_path.stem, family=family,
                )
            )  # fmt: skip
    return out, left_out


def _maker(map_path: Path, scen_path: Path, k: int, name: str):  # type: ignore[no-untyped-def]
    def make():  # type: ignore[no-untyped-def]
        return file_scenario(map_path, scen_path, k, name=name)

    return make


def by_map(rows: list[dict[str, Any]]) -> list[str]:
    """The markdown table of the MovingAI rows by map, fleet size and solver: instances solved of
    those run (and that share with its 95 % Wilson interval: 25 scenario files a map leave it wide),
    and the median and slowest time of the solved (empty: no MovingAI rows)."""
    cells: dict[tuple[str, int, str], list[dict[str, Any]]] = {}
    for r in rows:
        if r["suite"] == "movingai":
            cells.setdefault((map_of(r), r["vessels"], r["solver"]), []).append(r)
    if not cells:
        return []
    lines = [
        "| map | agents | solver | solved | share solved (95 % interval) | median | slowest solved |",
        "|---|---|---|---|---|---|---|",
    ]
    order = {s: n for n, s in enumerate(dict.fromkeys(r["solver"] for r in rows))}  # (the run's order: comcore first)
    for (name, k, solver), runs in sorted(cells.items(), key=lambda c: (c[0][0], c[0][1], order[c[0][2]])):
        times = [r["total_s"] for r in runs if r.get("solved") and r.get("total_s") is not None]
        said = f"{median(times) * 1000:.1f} ms" if times else "—"
        slowest = f"{max(times) * 1000:.1f} ms" if times else "—"
        lines.append(
            f"| {name} | {k} | {solver} | {len(times)} of {len(runs)} | {share(len(times), len(runs))} | {said} "
            f"| {slowest} |"
        )
    return lines


def side_by_side(rows: list[dict[str, Any]]) -> list[str]:
    """The markdown table of the MovingAI rows with one scenario file a map (the bench's own suite): a
    row a scenario file (its family: the map, or ``<map>-comcore-1`` for a scenario comcore made) and
    fleet size, a column a solver (the run's order), each cell the time in ms, the quickest in bold,
    or ``failed`` / ``not run`` (after a failure at a smaller k, or beyond CBS's fleets); then
    comcore's Rule 2(b) departures (empty: no MovingAI rows)."""
    cells: dict[tuple[str, int], dict[str, dict[str, Any]]] = {}
    for r in rows:
        if r["suite"] == "movingai":
            cells.setdefault((family_of(r), r["vessels"]), {})[r["solver"]] = r
    if not cells:
        return []
    solvers = list(dict.fromkeys(r["solver"] for r in rows if r["suite"] == "movingai"))
    lines = [
        "| map and scenario | agents | " + " | ".join(solvers) + " | comcore's departures |",
        "|---|---|" + "---|" * len(solvers) + "---|",
    ]
    maps = list(dict.fromkeys(name for name, _ in cells))  # (the run's order of maps)
    for name, k in sorted(cells, key=lambda c: (maps.index(c[0]), c[1])):
        by = cells[name, k]
        times = {s: f"{r['total_s'] * 1000:.1f}" for s, r in by.items() if r.get("solved") and r.get("total_s")}
        quickest = min(times.values(), key=float, default=None)  # (as written: two that read alike are both bold)
        said = []
        for s in solvers:
            if s in times:
                said.append(f"**{times[s]}**" if times[s] == quickest else times[s])
            elif s not in by:
                said.append("")
            else:
                said.append("not run" if str(by[s].get("note", "")).startswith("not run") else "failed")
        departures = by.get("comcore", {}).get("departures")
        lines.append(f"| {name} | {k} | " + " | ".join(said) + f" | {'' if departures is None else departures} |")
    return lines


def map_of(row: dict[str, Any]) -> str:
    """A MovingAI row's map: its file's stem (a row made elsewhere: its instance's name without ``-kN``)."""
    return str(row.get("map") or _stem(row))


def family_of(row: dict[str, Any]) -> str:
    """A MovingAI row's family, its map and scenario file (a row made elsewhere: its instance's name
    without ``-kN``)."""
    return str(row.get("family") or _stem(row))


def _stem(row: dict[str, Any]) -> str:
    return str(row["instance"].rsplit("-k", 1)[0])
