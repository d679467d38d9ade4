"""A space-time occupancy index of the fleet's plans, updated per plan change, not rebuilt.

Per step ``t``: which vessels are in each cell (a swap between ``t`` and ``t + 1`` is
read from it and the plans), and which vessels are within close-quarters range of each
cell (from a coarse table of 4 × 4-cell zones: one entry per vessel and step, so that
changing a plan costs its length, and a query looks at no more than four zones).
Beyond the last step the index holds (``t > horizon``) the world is static: under
``stay`` the vessels are moored on their goals, under ``leave`` they are gone. Replacing
one vessel's plan touches only that vessel's entries, so replanning vessel after vessel
costs the length of the plans changed, not of the whole fleet's.
"""

from __future__ import annotations

from collections.abc import Mapping
from heapq import heappop, heappush
from typing import Any

from comcore.model.conflict import Path
from comcore.model.geometry import Cell, Heading
from comcore.model.scenario import AtGoal
from comcore.planning import compiled
from comcore.planning.close_quarters import CQ_RANGE
from comcore.planning.tracks import Track

__all__ = ["FleetIndex"]

_ZONE = 2  # zones are 2**_ZONE cells a side: a close-quarters neighbourhood touches at most 2 x 2 of them
_INF = float("inf")


class FleetIndex:
    """The plans of a set of vessels, indexed by step."""

    def __init__(
        self,
        at_goal: AtGoal,
        headings: Mapping[str, Heading | None],
        paths: Mapping[str, Path] | None = None,
        *,
        tables: bool | None = None,
    ) -> None:
        self.at_goal = at_goal
        self.stay = at_goal is AtGoal.STAY
        self.headings = dict(headings)
        self.tracks: dict[str, Track] = {}
        self.ends: dict[str, int] = {}
        self.horizon = 0  # steps 0..horizon are stored; later steps look like the horizon
        self.occ: list[dict[Cell, list[str]]] = [{}]
        self.zones: list[dict[Cell, list[tuple[str, Cell]]]] = [{}]  # per step: zone -> (vessel, cell)
        # Under stay, per cell asked about (every plan's last cell, and any other a query names): the
        # last step each vessel is there (infinite on her goal). Kept only for those cells, so that
        # entering a plan costs one set intersection, not a dictionary update per step.
        self.visits: dict[Cell, dict[str, float]] = {}
        self.version = 0  # counts the changes, so that answers remembered elsewhere can be dropped
        self.dirty: set[str] = set()  # the vessels changed since a mirror (fleet_arrays) last read them
        self._built = False  # the horizon, visits and tabled vessels are set on the first query, then kept up to date
        # The per-step dictionaries (occ, zones): kept from the start unless the compiled loops read
        # the plans from arrays instead (compiled.on()); then made only if a Python reader asks.
        self.keep_tables = (not compiled.on()) if tables is None else tables
        self._ready = False  # the dictionaries exist and are up to date
        self._tabled: set[str] = set()  # vessels whose entries are in the tables
        # (-end, vessel) per plan entered, the latest arrival first; stale ones dropped when read (t_static)
        self._by_end: list[tuple[int, str]] = []
        self.mirror: Any = None  # the compiled loops' flat arrays of these plans (fleet_arrays.arrays_of)
        self._answers: dict[Any, Any] = {}  # the searches made on the plans as they are now (answers())
        self._answers_at = 0  # the version they were made at
        for vid in sorted(paths or {}):
            self.set(vid, (paths or {})[vid])

    def answers(self) -> dict[Any, Any]:
        """A memo for answers worked out from the plans as they are now: emptied whenever a plan changes
        (``version`` moves on), so that it holds only answers of this version (``repair.Work.search``)."""
        if self._answers_at != self.version:
            self._answers.clear()
            self._answers_at = self.version
        return self._answers

    def __contains__(self, vid: str) -> bool:
        return vid in self.tracks

    def ids(self) -> list[str]:
        return sorted(self.tracks)

    # -- updates ----------------------------------------------------------------------------
    def set(self, vid: str, path: Path, track: Track | None = None) -> None:
        """Add ``vid``'s plan, or replace it (``track``: its track made already, as this index makes
        them — her heading, the index's ``at_goal`` — so that what it has worked out is kept)."""
        self.dirty.add(vid)
        if vid in self._tabled:
            self._replace(vid, path, track)
            return
        self.version += 1
        if vid in self.tracks:
            self.remove(vid)
        track = track if self._as_made(vid, path, track) else Track(path, self.headings.get(vid), self.at_goal)
        self.tracks[vid] = track
        self.ends[vid] = track.end
        heappush(self._by_end, (-track.end, vid))
        if self._built:
            self._add(vid, track)

    def _add(self, vid: str, track: Track) -> None:
        if track.end + 1 > self.horizon:
            self._extend(track.end + 1)
        self._entries(vid, track, range(self.horizon + 1), add=True)
        self._tabled.add(vid)
        if self.stay:  # only `stay` asks when a cell is visited last (a goal is taken after that)
            self._enter_visits(vid, track.path)

    def _as_made(self, vid: str, path: Path, track: Track | None) -> bool:
        """Whether ``track`` is ``path``'s as this index would make it for ``vid``."""
        return (
            track is not None
            and track.path is path
            and track.heading == self.headings.get(vid)
            and track.stay == self.stay
        )

    def _replace(self, vid: str, path: Path, track: Track | None = None) -> None:
        """Swap a tabled plan for another, editing only the steps where the two differ (a replan keeps
        its prefix, and often resumes the old rest)."""
        self.version += 1
        old = self.tracks[vid]
        new = track if self._as_made(vid, path, track) else Track(path, self.headings.get(vid), self.at_goal)
        if new.end + 1 > self.horizon:
            self._extend(new.end + 1)  # under stay, the old plan's mooring is entered for the new steps too
        self.tracks[vid] = new
        self.ends[vid] = new.end
        heappush(self._by_end, (-new.end, vid))
        # Past both ends the two agree: gone, or moored on the same cell (the goal).
        same_rest = not self.stay or old.path[-1] == new.path[-1]
        last = min(max(old.end, new.end) + 1, self.horizon) if same_rest else self.horizon
        occ, zones = self.occ, self.zones
        for t in range(old.agrees_until(new), last + 1) if self.keep_tables else ():
            a, b = old.cell(t), new.cell(t)
            if a == b:
                continue
            if a is not None:
                _drop(occ[t], a, vid)
                _drop(zones[t], (a[0] >> _ZONE, a[1] >> _ZONE), (vid, a))
            if b is not None:
                occ[t].setdefault(b, []).append(vid)
                zones[t].setdefault((b[0] >> _ZONE, b[1] >> _ZONE), []).append((vid, b))
        if self.stay:
            self._leave_visits(vid, old.path)
            self._enter_visits(vid, new.path)

    def _enter_visits(self, vid: str, path: Path) -> None:
        visits = self.visits
        if path[-1] not in visits:
            self._keep_visits(path[-1])
        for c in visits.keys() & path:  # (her goal among them)
            visits[c][vid] = _last_visit(path, c)

    def _leave_visits(self, vid: str, path: Path) -> None:
        visits = self.visits
        for c in visits.keys() & path:
            visits[c].pop(vid, None)

    def _keep_visits(self, cell: Cell) -> None:
        """Start keeping ``cell``'s visits: read them off the plans entered so far."""
        d = self.visits[cell] = {}
        for vid in self._tabled:
            path = self.tracks[vid].path
            if cell in path:
                d[vid] = _last_visit(path, cell)

    def remove(self, vid: str) -> None:
        self.version += 1
        self.dirty.add(vid)
        track = self.tracks.pop(vid)
        del self.ends[vid]
        if vid not in self._tabled:
            return
        self._tabled.discard(vid)
        self._entries(vid, track, range(self.horizon + 1), add=False)
        if self.stay:
            self._leave_visits(vid, track.path)

    def ensure_built(self) -> None:
        """Enter the plans now (the horizon, the visits, and the tables if kept), if no query has yet."""
        if not self._built:
            self._built = True
            if self.stay:  # every goal's visits kept from the start (entering a plan then reads no other)
                self.visits = {track.path[-1]: {} for track in self.tracks.values()}
            for vid in sorted(self.tracks):
                self._add(vid, self.tracks[vid])
            self._ready = self.keep_tables

    def ensure_tables(self) -> None:
        """Build the per-step tables now, if no query has yet (made now if they were not kept)."""
        if self._ready:
            return
        self.ensure_built()
        if not self.keep_tables:
            self.keep_tables = True
            self.occ = [{} for _ in range(self.horizon + 1)]
            self.zones = [{} for _ in range(self.horizon + 1)]
            for vid in sorted(self._tabled):
                self._entries(vid, self.tracks[vid], range(self.horizon + 1), add=True)
        self._ready = True

    def _extend(self, horizon: int) -> None:
        """Store steps up to ``horizon``; the new steps repeat the static world (moored vessels)."""
        old = self.horizon
        self.horizon = horizon
        if not self.keep_tables:
            return
        for _ in range(old + 1, horizon + 1):
            self.occ.append({})
            self.zones.append({})
        if self.stay:
            for vid in self._tabled:
                self._entries(vid, self.tracks[vid], range(old + 1, horizon + 1), add=True)

    def _entries(self, vid: str, track: Track, steps: range, *, add: bool) -> None:
        if not self.keep_tables:
            return
        occ, zones = self.occ, self.zones
        path, end = track.path, track.end
        if not track.stay and steps.stop > end + 1:
            steps = range(steps.start, end + 1)  # she has left the area after her last step
        for t in steps:  # Track.cell, inline: the first build enters every vessel-step
            c = path[t] if t <= end else path[end]  # (past her end only under stay: moored on her goal)
            zone = (c[0] >> _ZONE, c[1] >> _ZONE)
            if add:
                occ[t].setdefault(c, []).append(vid)
                zones[t].setdefault(zone, []).append((vid, c))
            else:
                _drop(occ[t], c, vid)
                _drop(zones[t], zone, (vid, c))

    # -- queries, leaving one vessel out --------------------------------------------------
    def t_static(self, exclude: str | None) -> int:
        """The first step from which every vessel but ``exclude`` has arrived or left (the latest
        arrival read off a heap of the plans' ends, not a pass over the fleet)."""
        heap, ends = self._by_end, self.ends
        aside = None
        while heap:
            end, vid = heap[0]
            if ends.get(vid) != -end:
                heappop(heap)  # a plan since replaced or removed
            elif vid == exclude:
                aside = heappop(heap)  # (put back below: hers is asked about again)
            else:
                break
        latest = -heap[0][0] if heap else -1
        if aside is not None:
            heappush(heap, aside)
        return latest + 1

    def occupied(self, cell: Cell, t: int, exclude: str | None) -> bool:
        self.ensure_tables()
        vs = self.occ[min(t, self.horizon)].get(cell)
        return bool(vs) and (exclude not in vs or len(vs) > 1)

    def moving(self, a: Cell, b: Cell, t: int, exclude: str | None) -> bool:
        """Whether a vessel other than ``exclude`` moves from ``a`` to ``b`` between ``t`` and ``t + 1``."""
        self.ensure_tables()
        vs = self.occ[min(t, self.horizon)].get(a)
        return a != b and bool(vs) and any(k != exclude and self.tracks[k].cell(t + 1) == b for k in vs)

    def near_of(self, cell: Cell, t: int, exclude: str | None) -> list[str] | None:
        """The vessels within close-quarters range of ``cell`` at ``t``, in id order."""
        if not self._ready:
            self.ensure_tables()
        zones = self.zones[t if t < self.horizon else self.horizon]
        if not zones:
            return None
        keys = _ZONES_AROUND.get(cell)
        if keys is None:
            keys = _ZONES_AROUND[cell] = _zones_around(cell)
        x, y = cell
        found = None
        for key in keys:
            here = zones.get(key)
            if here:
                for v, (cx, cy) in here:
                    if v != exclude and -CQ_RANGE <= cx - x <= CQ_RANGE and -CQ_RANGE <= cy - y <= CQ_RANGE:
                        if found is None:
                            found = [v]
                        else:
                            found.append(v)
        if found is not None and len(found) > 1:
            found.sort()
        return found

    def last_visit(self, cell: Cell, exclude: str | None) -> float:
        """Under ``stay``: the last step a vessel other than ``exclude`` is in ``cell`` (infinite
        on her goal), -1 if none. Only ``stay`` needs it, and only ``stay`` keeps the visits."""
        if not self.stay:
            raise ValueError("last_visit is kept only under at_goal: stay")
        self.ensure_built()
        if cell not in self.visits:
            self._keep_visits(cell)
        return max((t for v, t in self.visits[cell].items() if v != exclude), default=-1)


def _last_visit(path: Path, cell: Cell) -> float:
    """The last step ``path`` is in ``cell`` (one of its cells): infinite on its last cell (moored there)."""
    return _INF if path[-1] == cell else len(path) - 1 - path[::-1].index(cell)


def _drop(table: dict, key: object, item: object) -> None:  # type: ignore[type-arg]
    lst = table[key]
    lst.remove(item)
    if not lst:
        del table[key]


_ZONES_AROUND: dict[Cell, tuple[Cell, ...]] = {}  # cell -> the zones its close-quarters range touches


def _zones_around(cell: Cell) -> tuple[Cell, ...]:
    x, y = cell
    xs = range((x - CQ_RANGE) >> _ZONE, ((x + CQ_RANGE) >> _ZONE) + 1)
    ys = range((y - CQ_RANGE) >> _ZONE, ((y + CQ_RANGE) >> _ZONE) + 1)
    return tuple((zx, zy) for zx in xs for zy in ys)
