"""Geography: a local azimuthal equidistant frame around the grid's south-west corner.

``x`` is metres east and ``y`` metres north of the origin (WGS84), as SPEC §1 wants.
The projection (pyproj, ``+proj=aeqd``) is exact along every line from the origin and
its inverse is exact, so a round trip is well under a centimetre over 10 km.

>>> f = LocalFrame(23.25, 77.37)
>>> x, y = f.to_xy(23.25, 77.37)
>>> round(x, 6), round(y, 6)
(0.0, 0.0)
>>> lat, lon = f.to_latlon(*f.to_xy(23.3, 77.41))
>>> round(lat, 9), round(lon, 9)
(23.3, 77.41)
"""

from __future__ import annotations

import math
from functools import cached_property
from typing import Any

from comcore.model.geometry import Cell

__all__ = ["LocalFrame", "attach_geo"]


class LocalFrame:
    """Metres east/north of ``(lat0, lon0)`` and back."""

    def __init__(self, lat0: float, lon0: float) -> None:
        self.lat0 = lat0
        self.lon0 = lon0

    @cached_property
    def _fwd(self):  # type: ignore[no-untyped-def]
        from pyproj import Transformer

        proj = f"+proj=aeqd +lat_0={self.lat0} +lon_0={self.lon0} +datum=WGS84 +units=m +no_defs"
        return Transformer.from_crs("EPSG:4326", proj, always_xy=True)

    def to_xy(self, lat: float, lon: float) -> tuple[float, float]:
        x, y = self._fwd.transform(lon, lat)
        return float(x), float(y)

    def to_latlon(self, x: float, y: float) -> tuple[float, float]:
        from pyproj.enums import TransformDirection

        lon, lat = self._fwd.transform(x, y, direction=TransformDirection.INVERSE)
        return float(lat), float(lon)

    def cell_of(self, lat: float, lon: float, cell_size: float) -> Cell:
        """The cell that contains ``(lat, lon)``."""
        x, y = self.to_xy(lat, lon)
        return (math.floor(x / cell_size), math.floor(y / cell_size))

    def cell_centre(self, cell: Cell, cell_size: float) -> tuple[float, float]:
        """``(lat, lon)`` of a cell's centre."""
        return self.to_latlon((cell[0] + 0.5) * cell_size, (cell[1] + 0.5) * cell_size)


def attach_geo(solution: Any, scenario: Any) -> Any:
    """``solution`` with ``paths_geo`` and the geographic frame, if ``scenario`` has an origin."""
    from dataclasses import replace

    if scenario.origin is None:
        return solution
    frame = LocalFrame(*scenario.origin)
    size = scenario.grid.cell_size
    centres: dict[Cell, list[float]] = {}
    paths_geo = {}
    for vid, path in sorted(solution.paths.items()):
        out = []
        for c in path:
            if c not in centres:
                lat, lon = frame.cell_centre(c, size)
                centres[c] = [round(lat, 9), round(lon, 9)]
            out.append(centres[c])
        paths_geo[vid] = out
    geo = {
        "origin": [scenario.origin[0], scenario.origin[1]],
        "cell_size": size,
        "cruise_mps": {v.id: v.speed for v in scenario.vessels},
        "paths_geo": paths_geo,
    }
    return replace(solution, geo=geo)
