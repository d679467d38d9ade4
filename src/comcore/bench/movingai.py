"""MovingAI ``.map`` and ``.scen`` files as comcore scenarios (first-k-agents, ``at_goal: stay``).

MovingAI rows count from the top; comcore's ``y`` grows north, so row ``r`` is
``y = height - 1 - r``. Agents have no heading: their first move is free.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from comcore.errors import InputError
from comcore.model.geometry import Cell
from comcore.model.grid import Grid
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.vessel import Vessel

__all__ = ["read_map", "read_scen", "movingai_scenario", "data_path"]


def data_path(name: str) -> Path:
    return Path(str(resources.files("comcore") / "data" / "mapf" / name))


def read_map(path: Path) -> Grid:
    lines = path.read_text().splitlines()
    try:
        height = int(lines[1].split()[1])
        width = int(lines[2].split()[1])
        rows = lines[4 : 4 + height]
    except (IndexError, ValueError):
        raise InputError(str(path), None, "not a MovingAI map (type / height / width / map)") from None
    blocked = {(x, height - 1 - r) for r, row in enumerate(rows) for x, ch in enumerate(row) if ch in "@TOW"}
    return Grid(width, height, 10.0, frozenset(blocked))


def read_scen(path: Path, height: int) -> list[tuple[Cell, Cell]]:
    out = []
    for line in path.read_text().splitlines()[1:]:
        f = line.split("\t")
        if len(f) < 8:
            continue
        sx, sy, gx, gy = int(f[4]), int(f[5]), int(f[6]), int(f[7])
        out.append(((sx, height - 1 - sy), (gx, height - 1 - gy)))
    return out


def movingai_scenario(map_name: str, scen_name: str | None, k: int) -> Scenario:
    grid = read_map(data_path(map_name))
    pairs = read_scen(data_path(scen_name), grid.height)[:k] if scen_name else []
    fleet = tuple(Vessel(f"a{i:04d}", s, g) for i, (s, g) in enumerate(pairs))
    return Scenario(f"{Path(map_name).stem}-k{k}", grid, fleet, AtGoal.STAY)
