"""Missions an autopilot can fly: QGroundControl WPL 110 and ``.plan``, GeoJSON and CSV.

One file per vessel, named after her. Waypoints are the cells where the course
changes, plus start and goal (``every_cell`` for all of them). A held cell — the plan
slowing the vessel down — becomes a waypoint whose hold time (``param1`` of
``MAV_CMD_NAV_WAYPOINT``, which ArduRover honours) is the time the plan holds her
there.

- **QGC WPL 110**: tab-separated, coordinates with 8 decimals; row 0 is the home
  position (the start, frame 0), then ``MAV_CMD_DO_CHANGE_SPEED`` (178) to her cruising
  speed, then ``MAV_CMD_NAV_WAYPOINT`` (16) items in frame 3 (global, relative altitude).
- **QGroundControl .plan**: ArduPilot firmware (3), surface boat (11), cruise speed from
  the scenario, the start as planned home position, the same waypoints as SimpleItems.
- **GeoJSON**: a Feature with the vessel's LineString (``[lon, lat]``, as GeoJSON wants)
  and waypoint Points with their step and hold time.
- **CSV**: ``seq, step, lat, lon, hold_s``.
"""

from __future__ import annotations

import csv
import io
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from comcore.errors import SolutionFileError
from comcore.io.atomic import write_text_atomic
from comcore.model.solution import Solution

__all__ = ["Waypoint", "FORMATS", "waypoints", "export_missions"]

FORMATS = ("qgc-wpl", "qgc-plan", "geojson", "csv")
_SUFFIX = {"qgc-wpl": ".waypoints", "qgc-plan": ".plan", "geojson": ".geojson", "csv": ".csv"}
MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_TYPE_SURFACE_BOAT = 11


@dataclass(frozen=True)
class Waypoint:
    step: int  # the plan step she reaches it
    lat: float
    lon: float
    hold_s: float  # how long the plan holds her there


def waypoints(solution: Solution, vessel: str, *, step_s: float, every_cell: bool = False) -> list[Waypoint]:
    """The waypoints of one vessel: start, every course change or hold, goal."""
    if solution.geo is None:
        raise SolutionFileError(
            solution.scenario or "solution",
            "paths_geo",
            "not a geographic solution: give the scenario an origin and solve it again",
        )
    path = solution.paths[vessel]
    geo = solution.geo["paths_geo"][vessel]
    out: list[Waypoint] = []
    k = 0
    while k < len(path):
        j = k
        while j + 1 < len(path) and path[j + 1] == path[k]:
            j += 1  # held cells: one waypoint with a hold time
        turn = 0 < k and j + 1 < len(path) and _heading(path[k - 1], path[k]) != _heading(path[j], path[j + 1])
        if every_cell or k == 0 or j == len(path) - 1 or turn or j > k:
            out.append(Waypoint(k, geo[k][0], geo[k][1], round((j - k) * step_s, 3)))
        k = j + 1
    return out


def _heading(a: Any, b: Any) -> tuple[int, int]:
    return (b[0] - a[0], b[1] - a[1])


def _safe_name(vessel: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", vessel)


def export_missions(solution: Solution, out_dir: str | Path, fmt: str, *, every_cell: bool = False) -> list[Path]:
    """Write one mission file per vessel into ``out_dir``; the files written."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {FORMATS}")
    if solution.geo is None:
        raise SolutionFileError(
            solution.scenario or "solution",
            "paths_geo",
            "not a geographic solution: give the scenario an origin and solve it again",
        )
    cruise = solution.geo.get("cruise_mps") or {}
    size = float(solution.geo.get("cell_size", 10.0))
    slowest = min(cruise.values()) if cruise else 1.0
    step_s = size / slowest  # the plan's step at the fleet's pace
    written = []
    for vessel in sorted(solution.paths):
        wps = waypoints(solution, vessel, step_s=step_s, every_cell=every_cell)
        speed = float(cruise.get(vessel, slowest))
        text = _WRITERS[fmt](vessel, wps, speed)
        target = Path(out_dir) / f"{_safe_name(vessel)}{_SUFFIX[fmt]}"
        write_text_atomic(target, text)
        written.append(target)
    return written


def _wpl(vessel: str, wps: list[Waypoint], speed: float) -> str:
    rows = ["QGC WPL 110"]
    home = wps[0]
    rows.append(_row(0, 1, MAV_FRAME_GLOBAL, MAV_CMD_NAV_WAYPOINT, (0, 0, 0, 0), home.lat, home.lon))
    rows.append(_row(1, 0, MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_CMD_DO_CHANGE_SPEED, (1, speed, -1, 0), 0.0, 0.0))
    for seq, w in enumerate(wps, start=2):
        rows.append(
            _row(seq, 0, MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_CMD_NAV_WAYPOINT, (w.hold_s, 0, 0, 0), w.lat, w.lon)
        )
    return "\n".join(rows) + "\n"


def _row(seq: int, current: int, frame: int, cmd: int, params: tuple[float, ...], lat: float, lon: float) -> str:
    p = "\t".join(f"{v:.8f}" for v in params)
    return f"{seq}\t{current}\t{frame}\t{cmd}\t{p}\t{lat:.8f}\t{lon:.8f}\t{0:.6f}\t1"


def _plan(vessel: str, wps: list[Waypoint], speed: float) -> str:
    items = []
    for k, w in enumerate(wps, start=1):
        items.append(
            {
                "type": "SimpleItem",
                "autoContinue": True,
                "command": MAV_CMD_NAV_WAYPOINT,
                "doJumpId": k,
                "frame": MAV_FRAME_GLOBAL_RELATIVE_ALT,
                "params": [w.hold_s, 0, 0, None, w.lat, w.lon, 0],
                "Altitude": 0,
                "AltitudeMode": 1,
                "AMSLAltAboveTerrain": None,
            }
        )
    doc = {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "comcore",
        "mission": {
            "version": 2,
            "firmwareType": MAV_AUTOPILOT_ARDUPILOTMEGA,
            "vehicleType": MAV_TYPE_SURFACE_BOAT,
            "cruiseSpeed": speed,
            "hoverSpeed": speed,
            "globalPlanAltitudeMode": 1,
            "plannedHomePosition": [wps[0].lat, wps[0].lon, 0],
            "items": items,
        },
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "rallyPoints": {"points": [], "version": 2},
    }
    return json.dumps(doc, indent=2, allow_nan=False) + "\n"


def _geojson(vessel: str, wps: list[Waypoint], speed: float) -> str:
    features: list[dict[str, Any]] = [
        {
            "type": "Feature",
            "properties": {"vessel": vessel, "cruise_mps": speed},
            "geometry": {"type": "LineString", "coordinates": [[w.lon, w.lat] for w in wps]},
        }
    ]
    for seq, w in enumerate(wps):
        features.append(
            {
                "type": "Feature",
                "properties": {"vessel": vessel, "seq": seq, "step": w.step, "hold_s": w.hold_s},
                "geometry": {"type": "Point", "coordinates": [w.lon, w.lat]},
            }
        )
    return json.dumps({"type": "FeatureCollection", "features": features}, indent=1, allow_nan=False) + "\n"


def _csv(vessel: str, wps: list[Waypoint], speed: float) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(("seq", "step", "lat", "lon", "hold_s"))
    for seq, p in enumerate(wps):
        w.writerow((seq, p.step, f"{p.lat:.8f}", f"{p.lon:.8f}", p.hold_s))
    return buf.getvalue()


_WRITERS = {"qgc-wpl": _wpl, "qgc-plan": _plan, "geojson": _geojson, "csv": _csv}
