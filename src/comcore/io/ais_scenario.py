"""From AIS reports to a scenario, and the real encounters in a recording (CPA).

Each MMSI's latest report at or before the chosen time is kept; then, with the reason
printed for each: positions not available (lat 91, lon 181), SOG not available
(102.3) or below ``min_sog`` knots, status at anchor / moored / aground, no course
(COG 360 and heading 511; where COG is missing the heading stands in, and the output
says so), outside the area, on land, or in a cell another vessel already holds. The
start is the cell containing the position, the heading the course rounded to the
nearest of N, E, S, W, and the goal the dead-reckoned position after ``horizon``
seconds along the true course at SOG, clipped to the grid (and drawn back off land).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import datetime
from types import MappingProxyType

from comcore.io.ais import NOT_UNDER_WAY_STATUS, AisReport
from comcore.io.geo import LocalFrame
from comcore.model.geometry import Cell, Heading
from comcore.model.grid import Grid
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.vessel import DEFAULT_SPEED_MPS, Vessel

__all__ = ["Selection", "select_reports", "scenario_from_ais", "Encounter", "encounters", "KNOT"]

KNOT = 1852 / 3600  # m/s


@dataclass
class Selection:
    at: datetime | None
    kept: list[AisReport] = field(default_factory=list)
    dropped: dict[str, list[str]] = field(default_factory=dict)  # reason -> MMSIs
    course_from_heading: list[str] = field(default_factory=list)

    def drop(self, reason: str, mmsi: str) -> None:
        self.dropped.setdefault(reason, []).append(mmsi)


def latest(reports: Sequence[AisReport], at: datetime | None) -> tuple[datetime | None, dict[str, AisReport]]:
    """Each MMSI's last report at or before ``at`` (default: the last time in the data)."""
    times = [r.time for r in reports if r.time is not None]
    if at is None and times:
        at = max(times)
    out: dict[str, AisReport] = {}
    for r in reports:  # in file order: a later line wins a tie, as it was received later
        if at is not None and r.time is not None and r.time > at:
            continue
        old = out.get(r.mmsi)
        if old is None or old.time is None or r.time is None or r.time >= old.time:
            out[r.mmsi] = r
    return at, out


def _course(r: AisReport) -> tuple[float | None, bool]:
    if r.cog is not None and 0 <= r.cog < 360:
        return r.cog, False
    if r.heading is not None and 0 <= r.heading < 360:
        return r.heading, True
    return None, False


def select_reports(reports: Sequence[AisReport], at: datetime | None, *, min_sog: float = 0.5) -> Selection:
    """Usable reports of vessels under way (area checks come with the grid)."""
    when, last = latest(reports, at)
    sel = Selection(when)
    for mmsi in sorted(last):
        r = last[mmsi]
        if not (-90 <= r.lat <= 90) or not (-180 <= r.lon <= 180):
            sel.drop("position not available (lat 91 / lon 181)", mmsi)
        elif r.sog is None or r.sog >= 102.2:
            sel.drop("speed not available (SOG 102.3)", mmsi)
        elif r.status in NOT_UNDER_WAY_STATUS or r.sog < min_sog:
            sel.drop(f"not under way (at anchor, moored, aground, or SOG below {min_sog} kn)", mmsi)
        else:
            course, from_heading = _course(r)
            if course is None:
                sel.drop("course not available (COG 360 and heading 511)", mmsi)
                continue
            if from_heading:
                sel.course_from_heading.append(mmsi)
            sel.kept.append(r)
    return sel


def scenario_from_ais(
    reports: Sequence[AisReport],
    *,
    origin: tuple[float, float],
    width: int,
    height: int,
    cell_size: float,
    at: datetime | None = None,
    horizon_s: float = 900.0,
    name: str = "ais",
    obstacles: frozenset[Cell] = frozenset(),
    at_goal: AtGoal = AtGoal.LEAVE,
) -> tuple[Scenario, Selection]:
    """A scenario of the vessels under way in the area at ``at``."""
    sel = select_reports(reports, at)
    frame = LocalFrame(*origin)
    grid = Grid(width, height, cell_size, obstacles)
    fleet: list[Vessel] = []
    taken: dict[Cell, str] = {}
    kept = []
    for r in sel.kept:
        x, y = frame.to_xy(r.lat, r.lon)
        cell = (math.floor(x / cell_size), math.floor(y / cell_size))
        if not grid.contains(cell):
            sel.drop("outside the area", r.mmsi)
            continue
        if cell in obstacles:
            sel.drop("on land", r.mmsi)
            continue
        if cell in taken:
            sel.drop(f"in a cell another vessel already holds ({taken[cell]})", r.mmsi)
            continue
        course, _ = _course(r)
        assert course is not None and r.sog is not None
        goal = _dead_reckoning(x, y, course, r.sog * KNOT * horizon_s, grid)
        taken[cell] = r.mmsi
        kept.append(r)
        meta = {
            "lat": r.lat,
            "lon": r.lon,
            "sog_kn": r.sog,
            "cog_deg": r.cog,
            "heading_deg": r.heading,
            "time": r.time.isoformat() if r.time else None,
            "course_from": "heading" if r.mmsi in sel.course_from_heading else "cog",
        }
        speed = r.sog * KNOT if r.sog * KNOT <= 50 else DEFAULT_SPEED_MPS
        fleet.append(Vessel(r.mmsi, cell, goal, Heading.nearest(course), MappingProxyType(meta), speed=max(speed, 0.1)))
    sel.kept = kept
    return Scenario(name, grid, tuple(fleet), at_goal, origin=origin), sel


def _dead_reckoning(x: float, y: float, course: float, distance: float, grid: Grid) -> Cell:
    """The cell reached along ``course``, clipped to the grid, drawn back along the line off land."""
    L = grid.cell_size
    rad = math.radians(course)
    dx, dy = math.sin(rad), math.cos(rad)
    # Clip the run to the grid's rectangle.
    run = distance
    for pos, d, size in ((x, dx, grid.width * L), (y, dy, grid.height * L)):
        if d > 1e-12:
            run = min(run, (size - 1e-6 - pos) / d)
        elif d < -1e-12:
            run = min(run, (pos - 1e-6) / -d)
    run = max(0.0, run)
    steps = max(1, int(run / (L / 4)))
    for k in range(steps, -1, -1):  # from the far end back towards the start, a quarter cell at a time
        px, py = x + dx * run * k / steps, y + dy * run * k / steps
        cell = (min(grid.width - 1, max(0, math.floor(px / L))), min(grid.height - 1, max(0, math.floor(py / L))))
        if cell not in grid.obstacles:
            return cell
    return (math.floor(x / L), math.floor(y / L))


@dataclass(frozen=True)
class Encounter:
    """A pair whose closest point of approach is close and soon."""

    a: str
    b: str
    range_m: float
    dcpa_m: float
    tcpa_s: float


def encounters(
    reports: Sequence[AisReport],
    at: datetime | None,
    *,
    dcpa_m: float,
    tcpa_s: float,
) -> tuple[datetime | None, list[Encounter]]:
    """Pairs of vessels under way with DCPA under ``dcpa_m`` within ``tcpa_s`` seconds, soonest first.

    Straight-line motion at SOG along COG from each vessel's latest report, in a local
    frame around the traffic; reports are projected to a common time ``at``.
    """
    import numpy as np

    sel = select_reports(reports, at)
    if len(sel.kept) < 2:
        return sel.at, []
    lat0 = float(np.mean([r.lat for r in sel.kept]))
    lon0 = float(np.mean([r.lon for r in sel.kept]))
    frame = LocalFrame(lat0, lon0)
    pos, vel, ids = [], [], []
    for r in sel.kept:
        course, _ = _course(r)
        assert course is not None and r.sog is not None
        x, y = frame.to_xy(r.lat, r.lon)
        v = r.sog * KNOT
        vx, vy = v * math.sin(math.radians(course)), v * math.cos(math.radians(course))
        lag = (sel.at - r.time).total_seconds() if (sel.at and r.time) else 0.0
        pos.append((x + vx * lag, y + vy * lag))
        vel.append((vx, vy))
        ids.append(r.mmsi)
    p, v = np.array(pos), np.array(vel)
    dp = p[None, :, :] - p[:, None, :]
    dv = v[None, :, :] - v[:, None, :]
    dv2 = (dv**2).sum(-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dv2 > 1e-9, -(dp * dv).sum(-1) / dv2, 0.0)
    closest = dp + dv * t[..., None]
    d = np.sqrt((closest**2).sum(-1))
    rng = np.sqrt((dp**2).sum(-1))
    out = []
    ii, jj = np.nonzero(np.triu((d < dcpa_m) & (t >= 0) & (t <= tcpa_s), k=1))
    for i, j in zip(ii.tolist(), jj.tolist(), strict=True):
        a, b = sorted((ids[i], ids[j]))
        out.append(Encounter(a, b, float(rng[i, j]), float(d[i, j]), float(t[i, j])))
    out.sort(key=lambda e: (e.tcpa_s, e.a, e.b))
    return sel.at, out
