"""Solution files: ``comcore.solution/1`` JSON (a contract other tools read).

Writing is atomic. Reading checks the format and the paths; it is what
``comcore check`` uses to validate a plan made by any tool.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from comcore.errors import SolutionFileError
from comcore.io.atomic import write_text_atomic
from comcore.io.documents import read_document
from comcore.model.conflict import Conflict, ConflictKind
from comcore.model.conflict import Path as VesselPath
from comcore.model.solution import FORMAT, Departure, Encounter, Solution, Status, Unresolved

__all__ = ["write_solution", "solution_json", "read_solution", "read_solution_paths", "reported_speed_changes"]


def solution_json(solution: Solution) -> str:
    """The solution file's text."""
    return json.dumps(solution.to_dict(), indent=2, allow_nan=False) + "\n"


def write_solution(solution: Solution, path: str | Path) -> None:
    """Write the solution file atomically."""
    write_text_atomic(path, solution_json(solution))


def read_solution_paths(path: str | Path) -> tuple[dict[str, Any], dict[str, VesselPath]]:
    """The document and its ``paths`` as cell tuples; :class:`SolutionFileError` if unusable."""
    src = str(path)
    doc = read_document(path, error=SolutionFileError)
    if not isinstance(doc, dict):
        raise SolutionFileError(src, None, "must be a JSON object")
    if doc.get("format") != FORMAT:
        raise SolutionFileError(src, "format", f"must be {FORMAT!r}, not {doc.get('format')!r}")
    return doc, _paths(doc, src, "paths")


def _paths(doc: dict[str, Any], src: str, key: str) -> dict[str, VesselPath]:
    raw = doc.get(key)
    if not isinstance(raw, dict):
        raise SolutionFileError(src, key, "missing or not a mapping of vessel id to cells")
    paths: dict[str, VesselPath] = {}
    for vid, cells in raw.items():
        if not isinstance(cells, list) or not cells:
            raise SolutionFileError(src, f"{key}.{vid}", "must be a non-empty list of [x, y] cells")
        out = []
        for t, c in enumerate(cells):
            if not isinstance(c, list) or len(c) != 2 or any(isinstance(v, bool) or not isinstance(v, int) for v in c):
                raise SolutionFileError(src, f"{key}.{vid}[{t}]", f"must be two integers [x, y], not {c!r}")
            out.append((c[0], c[1]))
        paths[str(vid)] = tuple(out)
    return paths


def reported_speed_changes(doc: dict[str, Any], src: str | Path) -> dict[str, list[int]]:
    """The ``speed_changes`` a solution file reports (vessel -> steps it holds a cell)."""
    raw = doc.get("speed_changes") or {}
    if not isinstance(raw, dict) or not all(
        isinstance(ts, list) and all(isinstance(t, int) and not isinstance(t, bool) for t in ts) for ts in raw.values()
    ):
        raise SolutionFileError(str(src), "speed_changes", "must map vessel ids to lists of steps")
    return {str(v): ts for v, ts in raw.items()}


def read_solution(path: str | Path) -> Solution:
    """A whole solution file back as a :class:`Solution` (without the solution list's nodes): what
    :meth:`Solution.to_dict` wrote, encounters, departures and what is unresolved included, so that
    a plan drawn or exported from its file is the plan solved (a close-quarters conflict left
    unresolved comes back described in plain words: the file keeps its reason, not its note)."""
    src = str(path)
    doc, paths = read_solution_paths(path)
    initial = _paths(doc, src, "initial_paths") if "initial_paths" in doc else dict(paths)
    encounters = tuple(_records(doc, src, "encounters", _encounter))
    departures = tuple(_records(doc, src, "departures", _departure))
    unresolved = tuple(_records(doc, src, "unresolved", _unresolved))
    timing = doc.get("timing") or {}
    if not isinstance(timing, dict) or not all(_number(v) for v in timing.values()):
        raise SolutionFileError(src, "timing", "must map names to seconds")
    status = doc.get("status", "")
    if status not in ("", Status.SOLVED, Status.UNRESOLVED):  # ("": a plan another tool wrote, with none)
        raise SolutionFileError(src, "status", f"must be {Status.SOLVED!r} or {Status.UNRESOLVED!r}, not {status!r}")
    geo = {k: doc[k] for k in ("origin", "cell_size", "cruise_mps", "paths_geo") if k in doc} or None
    if geo is not None and not isinstance(geo.get("paths_geo"), dict):
        raise SolutionFileError(src, "paths_geo", "must map vessel ids to lists of [lat, lon]")
    return Solution(
        scenario=str(doc.get("scenario", "")),
        status=status,
        paths=paths,
        initial_paths=initial,
        encounters=encounters,
        unresolved=unresolved,
        iterations=_count(doc, src, "iterations"),
        timing={str(k): v for k, v in timing.items()},
        departures=departures,
        method=str(doc.get("method") or "comcore"),
        geo=geo,
    )


_RECORD = {"encounters": "an encounter", "departures": "a departure", "unresolved": "an unresolved"}


def _records(doc: dict[str, Any], src: str, key: str, make: Any) -> list[Any]:
    raw = doc.get(key) or []
    if not isinstance(raw, list):
        raise SolutionFileError(src, key, "must be a list of records")
    out = []
    for k, r in enumerate(raw):
        try:
            out.append(make(r))
        except (KeyError, IndexError, TypeError, ValueError, AttributeError):
            raise SolutionFileError(src, f"{key}[{k}]", f"not {_RECORD[key]} record") from None
    return out


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _whole(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= 0


def _count(doc: dict[str, Any], src: str, key: str) -> int:
    n = doc.get(key) or 0
    if not _whole(n):
        raise SolutionFileError(src, key, f"must be a whole number, not {n!r}")
    return n


def _pair(raw: Any) -> tuple[str, str]:
    a, b = raw
    return str(a), str(b)


def _cell(raw: Any) -> tuple[int, int]:
    x, y = raw
    if isinstance(x, bool) or isinstance(y, bool) or not isinstance(x, int) or not isinstance(y, int):
        raise ValueError("a cell is two integers")
    return x, y


def _encounter(e: dict[str, Any]) -> Encounter:
    return Encounter(
        int(e["time"]),
        _cell(e["cell"]),
        _pair(e["vessels"]),
        str(e["type"]),
        e.get("give_way"),
        e.get("stand_on"),
        tuple(str(r) for r in e.get("rules") or ()),
        str(e.get("manoeuvre") or ""),
        conflict=str(e.get("conflict") or "vertex"),
        steps_added=tuple((str(v), int(n)) for v, n in (e.get("steps_added") or {}).items()),
        holds=tuple((str(v), tuple(int(t) for t in ts)) for v, ts in (e.get("holds") or {}).items()),
        actions=tuple((str(v), str(a)) for v, a in (e.get("actions") or {}).items()),
        mending=_round(e.get("mending", 0)),
    )


def _round(n: Any) -> int:
    if not _whole(n):
        raise ValueError("mending is a round number")
    return n


def _departure(d: dict[str, Any]) -> Departure:
    rules = d["rules"]
    if not isinstance(rules, list) or len(rules) != 2:
        raise ValueError("rules is ['2(b)', rule]")
    return Departure(
        int(d["time"]), _pair(d["vessels"]), str(d["type"]), d.get("give_way"), d.get("stand_on"), str(rules[1]),
        str(d.get("reason") or ""),
    )  # fmt: skip


def _unresolved(u: dict[str, Any]) -> Unresolved:
    t, (a, b), kind = int(u["time"]), _pair(u["vessels"]), ConflictKind(u.get("conflict") or "vertex")
    cell = _cell(u["cell"])
    if kind is ConflictKind.SWAP:
        conflict = Conflict.swap(t, a, cell, b, _cell(u["other_cell"]))
    elif kind is ConflictKind.CLOSE_QUARTERS:
        conflict = Conflict.close_quarters(t, cell, a, b, f"{a} and {b} in close quarters at step {t}")
    else:
        conflict = Conflict.vertex(t, cell, a, b)
    return Unresolved(conflict, str(u["type"]), u.get("give_way"), u.get("stand_on"), str(u.get("reason") or ""))
