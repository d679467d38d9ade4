"""Land from charts: GeoJSON polygons (WGS84) rasterised into blocked cells with shapely.

A cell is blocked when its square *touches* land (``cells: touching``, the default
and the safe choice), or only when its centre is on land (``cells: centre``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from comcore.errors import ScenarioError
from comcore.io.geo import LocalFrame
from comcore.model.geometry import Cell

__all__ = ["land_cells", "RULES"]

RULES = ("touching", "centre")


def _polygons(doc: Any, source: str) -> list[Any]:
    from shapely.geometry import shape

    if not isinstance(doc, dict) or "type" not in doc:
        raise ScenarioError(source, None, "not a GeoJSON object")
    if doc["type"] == "FeatureCollection":
        geoms = [f.get("geometry") for f in doc.get("features") or []]
    elif doc["type"] == "Feature":
        geoms = [doc.get("geometry")]
    else:
        geoms = [doc]
    out = []
    for k, g in enumerate(geoms):
        if not g:
            continue
        if g.get("type") not in ("Polygon", "MultiPolygon"):
            raise ScenarioError(source, f"features[{k}]", f"must be a Polygon or MultiPolygon, not {g.get('type')!r}")
        try:
            out.append(shape(g))
        except (ValueError, TypeError, KeyError) as exc:
            raise ScenarioError(source, f"features[{k}]", f"not a valid polygon: {exc}") from None
    return out


def land_cells(
    path: Path, frame: LocalFrame, width: int, height: int, cell_size: float, rule: str = "touching"
) -> frozenset[Cell]:
    """The cells of a ``width`` × ``height`` grid blocked by the land in a GeoJSON file."""
    from shapely.geometry import Point, Polygon, box
    from shapely.prepared import prep

    source = str(path)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScenarioError(source, None, "no such file") from None
    except (ValueError, UnicodeDecodeError) as exc:
        raise ScenarioError(source, None, f"not valid GeoJSON: {exc}") from None
    blocked: set[Cell] = set()
    for poly in _polygons(doc, source):
        parts = list(poly.geoms) if poly.geom_type == "MultiPolygon" else [poly]
        for part in parts:
            shell = [frame.to_xy(lat, lon) for lon, lat, *_ in part.exterior.coords]
            holes = [[frame.to_xy(lat, lon) for lon, lat, *_ in r.coords] for r in part.interiors]
            local = prep(Polygon(shell, holes))
            minx, miny, maxx, maxy = Polygon(shell).bounds
            for cx in range(max(0, int(minx // cell_size)), min(width, int(maxx // cell_size) + 1)):
                for cy in range(max(0, int(miny // cell_size)), min(height, int(maxy // cell_size) + 1)):
                    if rule == "centre":
                        hit = local.contains(Point((cx + 0.5) * cell_size, (cy + 0.5) * cell_size))
                    else:
                        hit = local.intersects(
                            box(cx * cell_size, cy * cell_size, (cx + 1) * cell_size, (cy + 1) * cell_size)
                        )
                    if hit:
                        blocked.add((cx, cy))
    return frozenset(blocked)
