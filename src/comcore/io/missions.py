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

**The folder's manifest**, ``missions.json``, says which file is whose, format by format:
``{"comcore_missions": 1, "formats": {FORMAT: {"scenario": NAME, "files": {VESSEL: FILE}}}}``.
A file is named after her id with every character but letters, digits, ``_``, ``.`` and ``-``
made ``_``, its first 120 characters (:data:`NAME_CHARS`: a disk allows 255 bytes a name);
two ids that would share a name — ``boat 1`` and ``boat_1``, or ``Red`` and ``red``, one file
on the case-blind disks of many ground stations — are told apart by ``-2``, ``-3``
… in the order of their ids (the first keeps the plain name), so only the manifest maps such a
vessel to her file. Exported again into the same folder in the same format, the files of the
earlier export's vessels that this one does not write (a vessel dropped, or renamed) are
removed — only files its manifest names, and none that differs from a new one only in letter
case (on a case-blind disk it is the new one) — so that no autopilot is handed a stale mission; other
formats' files and anything comcore did not write are left. A folder exported into before
manifests were written (session 23) keeps its old files: nothing says they are comcore's.
"""

from __future__ import annotations

import csv
import io
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from comcore.errors import InputError, OutputError, SolutionFileError
from comcore.io.atomic import write_text_atomic
from comcore.model.solution import Solution

__all__ = [
    "Waypoint",
    "FORMATS",
    "MANIFEST",
    "Exported",
    "waypoints",
    "export_missions",
    "file_names",
    "not_geographic",
]

FORMATS = ("qgc-wpl", "qgc-plan", "geojson", "csv")
_SUFFIX = {"qgc-wpl": ".waypoints", "qgc-plan": ".plan", "geojson": ".geojson", "csv": ".csv"}
MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_TYPE_SURFACE_BOAT = 11
#: The folder's manifest: which file is whose, format by format (see the module docstring).
MANIFEST = "missions.json"


def not_geographic(source: str) -> SolutionFileError:
    """The error of a solution without ``paths_geo``, naming ``source`` (its file, where known)."""
    return SolutionFileError(
        source, "paths_geo", "not a geographic solution: give the scenario an origin and solve it again"
    )


@dataclass(frozen=True)
class Waypoint:
    step: int  # the plan step she reaches it
    lat: float
    lon: float
    hold_s: float  # how long the plan holds her there


def waypoints(solution: Solution, vessel: str, *, step_s: float, every_cell: bool = False) -> list[Waypoint]:
    """The waypoints of one vessel: start, every course change or hold, goal."""
    if solution.geo is None:
        raise not_geographic(solution.scenario or "solution")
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


#: A file's name keeps at most this many characters of her id: disks allow 255 bytes a name, and
#: the id's characters are ASCII once made safe, so the de-dup suffix and extension always fit.
NAME_CHARS = 120


def _safe_name(vessel: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", vessel)[:NAME_CHARS]


def file_names(vessels: list[str], suffix: str) -> dict[str, str]:
    """Each vessel's file name: her id made safe, and ``-2``, ``-3`` … after it where an earlier id
    (in sorted order) has that name already, letter case aside."""
    taken: set[str] = {MANIFEST.casefold()}
    out = {}
    for vessel in sorted(vessels):
        stem = _safe_name(vessel)
        name, k = f"{stem}{suffix}", 1
        while name.casefold() in taken:  # (bounded: each try takes k one further past the names taken)
            k += 1
            name = f"{stem}-{k}{suffix}"
        taken.add(name.casefold())
        out[vessel] = name
    return out


@dataclass(frozen=True)
class Exported:
    """What :func:`export_missions` did: the mission files written (in the order of the vessels'
    ids), and the earlier export's files it removed."""

    written: list[Path]
    removed: list[Path]


def export_missions(
    solution: Solution, out_dir: str | Path, fmt: str, *, every_cell: bool = False, source: str | None = None
) -> Exported:
    """Write one mission file per vessel into ``out_dir``, and its manifest. The earlier export's
    files in this format that this one does not write are removed (see the module docstring).
    ``source`` names the solution in an error (its file; default: its scenario)."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {FORMATS}")
    if solution.geo is None:
        raise not_geographic(source or solution.scenario or "solution")
    folder = Path(out_dir)
    manifest = _read_manifest(folder / MANIFEST)
    cruise = solution.geo.get("cruise_mps") or {}
    size = float(solution.geo.get("cell_size", 10.0))
    slowest = min(cruise.values()) if cruise else 1.0
    step_s = size / slowest  # the plan's step at the fleet's pace
    names = file_names(list(solution.paths), _SUFFIX[fmt])
    texts = {}
    for vessel, name in names.items():
        wps = waypoints(solution, vessel, step_s=step_s, every_cell=every_cell)
        texts[name] = _WRITERS[fmt](vessel, wps, speed=float(cruise.get(vessel, slowest)))
    for name, text in texts.items():
        write_text_atomic(folder / name, text)
    earlier = manifest["formats"].get(fmt, {}).get("files", {})
    manifest["formats"][fmt] = {"scenario": solution.scenario, "files": dict(sorted(names.items()))}
    write_text_atomic(folder / MANIFEST, json.dumps(manifest, indent=2, allow_nan=False) + "\n")
    removed = []
    kept = {name.casefold() for name in texts} | {MANIFEST.casefold()}  # (one file on a case-blind disk)
    for name in sorted(n for n in set(earlier.values()) if n.casefold() not in kept):
        stale = folder / name  # (a plain name in this folder: _read_manifest checked)
        if stale.is_file() and not stale.is_symlink():
            try:
                stale.unlink()
            except OSError as exc:
                raise OutputError(str(stale), None, f"cannot be removed: {exc.strerror or exc}") from exc
            removed.append(stale)
    return Exported([folder / name for name in texts], removed)


def _read_manifest(path: Path) -> dict[str, Any]:
    """The folder's manifest, or an empty one if there is none; one that is not comcore's, or names
    a file elsewhere than in this folder, is refused (nothing is written)."""
    if not path.exists():
        return {"comcore_missions": 1, "formats": {}}
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise InputError(
            str(path), None, f"cannot be read as comcore's missions manifest ({exc}); move it away"
        ) from None
    formats = doc.get("formats") if isinstance(doc, dict) and doc.get("comcore_missions") == 1 else None
    if not isinstance(formats, dict):
        raise InputError(str(path), "formats", "not comcore's missions manifest; move it away")
    for fmt, entry in formats.items():
        files = entry.get("files") if isinstance(entry, dict) else None
        if not isinstance(files, dict) or not all(_plain(f) for f in files.values()):
            raise InputError(str(path), f"formats.{fmt}.files", "must map vessels to file names in this folder")
    return doc


def _plain(name: Any) -> bool:
    return isinstance(name, str) and name not in ("", ".", "..") and Path(name).name == name and "\\" not in name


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
