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
from comcore.model.conflict import Path as VesselPath
from comcore.model.solution import FORMAT, Encounter, Solution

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
    """A whole solution file back as a :class:`Solution` (without the solution list's nodes)."""
    src = str(path)
    doc, paths = read_solution_paths(path)
    initial = _paths(doc, src, "initial_paths") if "initial_paths" in doc else dict(paths)
    encounters = []
    for k, e in enumerate(doc.get("encounters") or []):
        try:
            encounters.append(
                Encounter(
                    int(e["time"]),
                    (int(e["cell"][0]), int(e["cell"][1])),
                    (str(e["vessels"][0]), str(e["vessels"][1])),
                    str(e["type"]),
                    e.get("give_way"),
                    e.get("stand_on"),
                    tuple(e.get("rules") or ()),
                    str(e.get("manoeuvre") or ""),
                )
            )
        except (KeyError, IndexError, TypeError, ValueError):
            raise SolutionFileError(src, f"encounters[{k}]", "not an encounter record") from None
    geo = {k: doc[k] for k in ("origin", "cell_size", "cruise_mps", "paths_geo") if k in doc} or None
    if geo is not None and not isinstance(geo.get("paths_geo"), dict):
        raise SolutionFileError(src, "paths_geo", "must map vessel ids to lists of [lat, lon]")
    return Solution(
        scenario=str(doc.get("scenario", "")),
        status=str(doc.get("status", "")),
        paths=paths,
        initial_paths=initial,
        encounters=tuple(encounters),
        iterations=int(doc.get("iterations") or 0),
        geo=geo,
    )
