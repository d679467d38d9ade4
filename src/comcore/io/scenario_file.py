"""Scenario files (YAML, or JSON with the same schema) into :class:`Scenario`.

The one place a scenario mapping is checked. Every problem raises
:class:`~comcore.errors.ScenarioError` naming the file, the field (``grid.width``,
``vessels[2].start``) and the problem. Unknown keys are errors.

>>> sc = scenario_from_mapping({"grid": {"width": 7, "height": 7},
...     "vessels": [{"id": "red", "start": [0, 3], "goal": [6, 3], "heading": "E"}]}, "x.yaml")
>>> sc.name, sc.vessels[0].heading, sc.grid.cell_size
('x', <Heading.E: 1>, 10.0)
>>> scenario_from_mapping({"grid": {"width": 7, "height": 7, "colour": 1}, "vessels": []}, "x.yaml")
Traceback (most recent call last):
...
comcore.errors.ScenarioError: x.yaml: grid: unknown key 'colour' (allowed: cell_size, height, obstacles, width)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from comcore.errors import ScenarioError
from comcore.io.documents import read_document
from comcore.model.geometry import Cell, Heading
from comcore.model.grid import MAX_SIDE, Grid, cell_size_problem
from comcore.model.scenario import AtGoal, Scenario, fleet_problem
from comcore.model.vessel import DEFAULT_LENGTH_M, DEFAULT_SPEED_MPS, DEFAULT_TURN_RATE_DPS, Vessel

__all__ = ["load_scenario", "scenario_from_mapping", "scenario_to_mapping"]

_TOP_KEYS = {"name", "grid", "at_goal", "vessels", "origin", "land"}
_GRID_KEYS = {"width", "height", "cell_size", "obstacles"}
_VESSEL_KEYS = {"id", "start", "goal", "heading", "meta", "speed", "length", "turn_rate"}
#: (default, largest accepted) of each motion field; all must be positive.
_MOTION = {
    "speed": (DEFAULT_SPEED_MPS, 50.0),
    "length": (DEFAULT_LENGTH_M, 500.0),
    "turn_rate": (DEFAULT_TURN_RATE_DPS, 360.0),
}


def load_scenario(path: str | Path) -> Scenario:
    """Read and check a scenario file (``.json`` as JSON, otherwise YAML)."""
    p = Path(path)
    data = read_document(p, error=ScenarioError)
    return scenario_from_mapping(data, str(p), default_name=p.stem, base_dir=p.parent)


class _Checker:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, field: str | None, problem: str) -> ScenarioError:
        return ScenarioError(self.source, field, problem)

    def mapping(self, value: Any, field: str | None, allowed: set[str]) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.fail(field, f"must be a mapping, not {_kind(value)}")
        for key in value:
            if key not in allowed:
                raise self.fail(field, f"unknown key {key!r} (allowed: {', '.join(sorted(allowed))})")
        return value

    def integer(self, value: Any, field: str, *, low: int, high: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(field, f"must be an integer, not {_kind(value)}")
        if not low <= value <= high:
            raise self.fail(field, f"must be between {low} and {high}, not {value}")
        return value

    def cell(self, value: Any, field: str, grid: Grid | None = None) -> Cell:
        if (
            not isinstance(value, (list, tuple))
            or len(value) != 2
            or any(isinstance(c, bool) or not isinstance(c, int) for c in value)
        ):
            raise self.fail(field, f"must be two integers [x, y], not {value!r}")
        cell = (value[0], value[1])
        if grid is not None and not grid.contains(cell):
            raise self.fail(field, f"{list(cell)} is off the {grid.width}x{grid.height} grid")
        return cell


def scenario_from_mapping(
    data: Any, source: str, *, default_name: str | None = None, base_dir: Path | None = None
) -> Scenario:
    """Check a parsed scenario document and build the :class:`Scenario`.

    ``base_dir`` is where a ``land`` file named relatively is looked for (the scenario's folder).
    """
    ck = _Checker(source)
    if data is None:
        raise ck.fail(None, "the file is empty")
    kind = data.get("format") if isinstance(data, Mapping) else None
    if isinstance(kind, str) and kind.startswith("comcore."):
        # (another of comcore's files — a solution, say — where a scenario was asked for)
        raise ck.fail("format", f"this is a {kind!r} file, not a scenario")
    top = ck.mapping(data, None, _TOP_KEYS)
    name = top.get("name", default_name if default_name is not None else Path(source).stem)
    if not isinstance(name, str) or not name.strip():
        raise ck.fail("name", "must be a non-empty string")
    if "grid" not in top:
        raise ck.fail("grid", "missing (a mapping with width and height)")
    grid = _grid(ck, top["grid"])
    origin = _origin(ck, top["origin"]) if "origin" in top else None
    frame = None
    if origin is not None:
        from comcore.io.geo import LocalFrame

        frame = LocalFrame(*origin)
    if "land" in top:
        if frame is None:
            raise ck.fail("land", "needs an origin: land is given in latitude and longitude")
        grid = _with_land(ck, top["land"], grid, frame, base_dir or Path(source).parent)
    at_goal_raw = top.get("at_goal", "leave")
    try:
        at_goal = AtGoal(at_goal_raw)
    except ValueError:
        raise ck.fail("at_goal", f"must be 'leave' or 'stay', not {at_goal_raw!r}") from None
    if "vessels" not in top:
        raise ck.fail("vessels", "missing (a list of at least one vessel)")
    raw_vessels = top["vessels"]
    if not isinstance(raw_vessels, list) or not raw_vessels:
        raise ck.fail("vessels", "must be a non-empty list of vessels")
    vessels = [_vessel(ck, raw, f"vessels[{k}]", grid, frame) for k, raw in enumerate(raw_vessels)]
    _check_fleet(ck, grid, vessels)
    return Scenario(name=name, grid=grid, vessels=tuple(vessels), at_goal=at_goal, origin=origin)


def _latlon(ck: _Checker, value: Any, field: str) -> tuple[float, float]:
    m = ck.mapping(value, field, {"lat", "lon"})
    out = []
    for key, limit in (("lat", 90.0), ("lon", 180.0)):
        v = m.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or abs(v) > limit:
            raise ck.fail(f"{field}.{key}", f"must be a number of degrees within ±{limit:g}, not {v!r}")
        out.append(float(v))
    return out[0], out[1]


def _origin(ck: _Checker, value: Any) -> tuple[float, float]:
    lat, lon = _latlon(ck, value, "origin")
    if abs(lat) > 85:
        raise ck.fail("origin.lat", f"{lat} is too near a pole for a local grid")
    return lat, lon


def _with_land(ck: _Checker, value: Any, grid: Grid, frame: Any, base: Path) -> Grid:
    from comcore.io.land import RULES, land_cells

    if isinstance(value, str):
        spec: Mapping[str, Any] = {"file": value}
    else:
        spec = ck.mapping(value, "land", {"file", "cells"})
    if not isinstance(spec.get("file"), str):
        raise ck.fail("land.file" if not isinstance(value, str) else "land", "must name a GeoJSON file")
    rule = spec.get("cells", "touching")
    if rule not in RULES:
        raise ck.fail("land.cells", f"must be one of {', '.join(RULES)}, not {rule!r}")
    path = Path(spec["file"])
    blocked = land_cells(
        path if path.is_absolute() else base / path, frame, grid.width, grid.height, grid.cell_size, rule
    )
    return Grid(grid.width, grid.height, grid.cell_size, grid.obstacles | blocked)


def _grid(ck: _Checker, raw: Any) -> Grid:
    g = ck.mapping(raw, "grid", _GRID_KEYS)
    for key in ("width", "height"):
        if key not in g:
            raise ck.fail(f"grid.{key}", "missing")
    width = ck.integer(g["width"], "grid.width", low=1, high=MAX_SIDE)
    height = ck.integer(g["height"], "grid.height", low=1, high=MAX_SIDE)
    size = g.get("cell_size", 10)
    problem = cell_size_problem(size)
    if problem is not None:
        raise ck.fail("grid.cell_size", problem)
    bare = Grid(width, height, float(size))
    raw_obstacles = g.get("obstacles", [])
    if not isinstance(raw_obstacles, list):
        raise ck.fail("grid.obstacles", f"must be a list of [x, y] cells, not {_kind(raw_obstacles)}")
    obstacles = frozenset(ck.cell(c, f"grid.obstacles[{k}]", bare) for k, c in enumerate(raw_obstacles))
    return Grid(width, height, float(size), obstacles)


def _vessel(ck: _Checker, raw: Any, field: str, grid: Grid, frame: Any = None) -> Vessel:
    v = ck.mapping(raw, field, _VESSEL_KEYS)
    for key in ("id", "start", "goal"):
        if key not in v:
            raise ck.fail(f"{field}.{key}", "missing")
    vid = v["id"]
    if isinstance(vid, bool) or not isinstance(vid, (str, int)) or not str(vid).strip():
        raise ck.fail(f"{field}.id", f"must be a non-empty string or integer, not {vid!r}")
    cells = {}
    for key in ("start", "goal"):
        if isinstance(v[key], Mapping):
            if frame is None:
                raise ck.fail(f"{field}.{key}", "is given as {lat, lon}: the scenario needs an origin")
            lat, lon = _latlon(ck, v[key], f"{field}.{key}")
            cell = frame.cell_of(lat, lon, grid.cell_size)
            if not grid.contains(cell):
                raise ck.fail(f"{field}.{key}", f"({lat}, {lon}) is off the {grid.width}x{grid.height} grid")
        else:
            cell = ck.cell(v[key], f"{field}.{key}", grid)
        if cell in grid.obstacles:
            raise ck.fail(f"{field}.{key}", f"{list(cell)} is on land (an obstacle)")
        cells[key] = cell
    heading = None
    if v.get("heading") is not None:
        try:
            heading = Heading[v["heading"]] if isinstance(v["heading"], str) else None
        except KeyError:
            heading = None
        if heading is None:
            raise ck.fail(f"{field}.heading", f"must be one of N, E, S, W, not {v['heading']!r}")
    meta = v.get("meta", {})
    if not isinstance(meta, Mapping):
        raise ck.fail(f"{field}.meta", f"must be a mapping, not {_kind(meta)}")
    motion = {
        key: _positive(ck, v.get(key, default), f"{field}.{key}", high) for key, (default, high) in _MOTION.items()
    }
    return Vessel(str(vid), cells["start"], cells["goal"], heading, MappingProxyType(dict(meta)), **motion)


def _positive(ck: _Checker, value: Any, field: str, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ck.fail(field, f"must be a number, not {value!r}")
    if not 0 < value <= high:
        raise ck.fail(field, f"must be above 0 and at most {high:g}, not {value!r}")
    return float(value)


def _check_fleet(ck: _Checker, grid: Grid, vessels: list[Vessel]) -> None:
    problem = fleet_problem(grid, vessels)
    if problem is not None:
        k, key, text = problem
        raise ck.fail(f"vessels[{k}].{key}", text)


def scenario_to_mapping(scenario: Scenario) -> dict[str, Any]:
    """The scenario as a mapping that :func:`scenario_from_mapping` reads back."""
    g = scenario.grid
    grid: dict[str, Any] = {"width": g.width, "height": g.height, "cell_size": g.cell_size}
    if g.obstacles:
        grid["obstacles"] = [list(c) for c in sorted(g.obstacles)]
    vessels = []
    for v in scenario.vessels:
        d: dict[str, Any] = {"id": v.id, "start": list(v.start), "goal": list(v.goal)}
        if v.heading is not None:
            d["heading"] = v.heading.name
        if v.meta:
            d["meta"] = dict(v.meta)
        for key, (default, _) in _MOTION.items():
            if getattr(v, key) != default:
                d[key] = getattr(v, key)
        vessels.append(d)
    out: dict[str, Any] = {"name": scenario.name, "grid": grid, "at_goal": scenario.at_goal.value}
    if scenario.origin is not None:
        out["origin"] = {"lat": scenario.origin[0], "lon": scenario.origin[1]}
    out["vessels"] = vessels
    return out


def _kind(value: Any) -> str:
    return {dict: "a mapping", list: "a list", str: "a string", bool: "a boolean", type(None): "empty"}.get(
        type(value), type(value).__name__
    )
