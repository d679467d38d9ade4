"""The fleet index as flat arrays, for the compiled space-time search (:mod:`.search_kernel`).

A mirror of a :class:`~comcore.planning.occupancy.FleetIndex`, kept in step with it: per
vessel (by rank, the ids sorted, so the order of the scenario file does not matter) her
cells and courses step by step and her last step; per step and 4 × 4-cell zone, a linked
list of the vessels in the zone at that step (one entry per vessel and step, as in the
index: under ``stay`` a vessel moored on her goal has entries up to the index's horizon,
under ``leave`` none after her last step). An entry is numbered ``rank × cap + step``, and her
row holds her last cell at the steps after her last where she has entries, so the cell arrays
read flat at an entry's number give its cell: the lists are walked without a division by
``cap`` or a look at her last step (``entry_xs``, ``entry_ys``). The index notes which vessels changed
(``FleetIndex.dirty``); :meth:`FleetArrays.sync` re-enters only those, and rebuilds
everything only when the horizon outgrows the arrays (rare: the slack is half again).

Only built when numba is installed (the ``fast`` extra); see :mod:`.search_kernel`.
"""

from __future__ import annotations

import weakref
from itertools import accumulate

import numpy as np
from numba import njit

from comcore.planning.occupancy import FleetIndex
from comcore.planning.quick_checks import water_of

__all__ = ["FleetArrays", "arrays_of", "water_of"]

#: Zones are at least 2**MIN_SHIFT cells a side, and wider while there would be more than
#: ZONES_PER_VESSEL of them per vessel (at least 64): the zone table, one head per zone and step,
#: then stays within 16 heads per vessel-step — memory linear in the plans, not in the grid's
#: area times the horizon. Cells of their own where that allows (session 25; 4 × 4 and 4 per
#: vessel before): whether a cell is taken at a step — four times an expansion — then walks only
#: the vessels in that cell, and the walks of the close-quarters range (5 × 5 cells) are
#: remembered by the search. Measured in one process, the same plans: 100 random vessels on
#: 32 × 32 under stay 48.6 → 45.1 ms (cells of their own; 2 × 2 cells: 46.6 ms), random 1000 on
#: 256 × 256 and transit 500 on 128 × 128 unchanged within the noise (docs/bench.md, Session 25).
MIN_SHIFT = 0
ZONES_PER_VESSEL = 16


def arrays_of(index: FleetIndex, extent: tuple[int, int] = (1, 1)) -> FleetArrays:
    """The index's mirror (made on first use, kept by the index and dropped with it), in step with it; ``extent``
    (the grid's width and height) sizes its zones, else the plans do (grown if a plan goes beyond)."""
    mirror = index.mirror
    if mirror is None:
        mirror = index.mirror = FleetArrays(index, extent)
    elif (
        mirror.x0 > 0 or mirror.y0 > 0 or mirror.x0 + mirror.width < extent[0] or mirror.y0 + mirror.height < extent[1]
    ):
        mirror.width = max(mirror.x0 + mirror.width, extent[0]) - mirror.x0  # made by a reader with no grid:
        mirror.height = max(mirror.y0 + mirror.height, extent[1]) - mirror.y0  # the grid's cells now too
        mirror._build()
    mirror.sync(index)
    return mirror


class FleetArrays:
    """Flat arrays of the plans in a :class:`FleetIndex` (see the module docstring)."""

    def __init__(self, index: FleetIndex, extent: tuple[int, int]) -> None:
        self._index = weakref.ref(index)  # (held by the index: a strong reference back would keep both alive)
        self.x0, self.y0 = 0, 0  # the zones cover x0 .. x0 + width - 1, y0 .. y0 + height - 1
        self.width, self.height = extent
        self.ids = sorted(set(index.headings) | set(index.tracks))
        self.rank = {v: i for i, v in enumerate(self.ids)}
        self.stay = index.stay
        #: The node arrays of the last search on this fleet, for the next to work in
        #: (:func:`~comcore.planning.search_kernel.search`'s ``scratch``; ``None``: no search yet).
        #: They go with the index.
        self.scratch: tuple | None = None  # type: ignore[type-arg]
        index.ensure_built()  # (the horizon: entering the plans sets it)
        self._build()

    @property
    def index(self) -> FleetIndex:
        index = self._index()
        assert index is not None, "the fleet index of these arrays is gone"
        return index

    def _build(self) -> None:
        index = self.index
        index.dirty.clear()
        # Every plan end to end, by rank, then the box, the zones and every array made and entered in
        # one compiled call (ten numpy allocations and three calls from Python cost a small fleet's
        # replan more than its search: a pair on 32 × 32, ~100 µs).
        ids = sorted(index.tracks)
        arrays = [index.tracks[v].arrays() for v in ids]
        # (int64 throughout, whatever the plans hold — a course array is int8 where it is a view of
        # other fleet arrays: one compiled ``_made``, not one per mix of types)
        flat = [
            np.concatenate([a[k] for a in arrays], dtype=np.int64) if arrays else np.empty(0, np.int64)
            for k in range(3)
        ]
        offsets = np.array([0, *accumulate(len(a[0]) for a in arrays)], np.int64)
        ranks = np.array([self.rank[v] for v in ids], np.int64)
        box = (self.x0, self.y0, self.x0 + self.width, self.y0 + self.height)
        made = _made(
            *flat, offsets, ranks, len(self.ids), *box, index.horizon, self.stay, MIN_SHIFT, ZONES_PER_VESSEL
        )  # fmt: skip
        self.xs, self.ys, self.courses, self.ends, self.next, self.head = made[:6]
        self.x0, self.y0, x1, y1, self.shift, self.zones_x, self.zones, self.cap = made[6:]
        self.width, self.height = x1 - self.x0, y1 - self.y0
        # The same, flat: an entry's cell, read by its number (entry r * cap + t: row r, step t).
        self.entry_xs, self.entry_ys = self.xs.reshape(-1), self.ys.reshape(-1)
        self.horizon = index.horizon

    def sync(self, index: FleetIndex | None = None) -> None:
        """Bring the arrays in step with the index (``index``: it, if the caller holds it — not read
        through the weak reference then): re-enter the vessels it changed."""
        index = self.index if index is None else index
        index.ensure_built()
        if not index.dirty and index.horizon == self.horizon:
            return  # (nothing changed since the last sync: most calls)
        if index.horizon + 1 > self.cap:
            self._build()
            return
        dirty = sorted(index.dirty)
        if any(v not in self.rank for v in dirty):  # a vessel the index did not know when made
            self.__init__(index, (self.width, self.height))  # type: ignore[misc]
            return
        if index.horizon > self.horizon:
            old, self.horizon = self.horizon, index.horizon
            if self.stay:  # the moored vessels' entries for the new steps (a changed one's are taken out below)
                _link_moored(self.kernel_args(), self.kernel_sizes(), old + 1, self.horizon)
        # Each changed vessel out and in again, in one compiled call.
        args, sizes = self.kernel_args(), self.kernel_sizes()
        box = (self.x0, self.y0, self.x0 + self.width, self.y0 + self.height)
        for vid in dirty:
            tr = index.tracks.get(vid)
            if tr is None:
                _take_out(args, sizes, self.rank[vid], self.stay)
            elif not _reenter(args, sizes, self.rank[vid], *tr.arrays(), self.stay, *box):
                self._grow()  # (rebuilt from the index: what was re-entered before it does not matter)
                return
        index.dirty.clear()

    def _grow(self) -> None:
        """Zones for a plan beyond the box: grown by half a side each way (rebuilt rarely)."""
        self.x0, self.y0 = self.x0 - self.width // 2, self.y0 - self.height // 2
        self.width, self.height = 2 * self.width, 2 * self.height
        self._build()

    def kernel_args(self) -> tuple:  # type: ignore[type-arg]
        """What the compiled search reads, in its order."""
        return (self.xs, self.ys, self.courses, self.ends, self.next, self.head, self.entry_xs, self.entry_ys)

    def kernel_sizes(self) -> tuple[int, int, int, int, int, int, int]:
        return (self.zones, self.zones_x, self.cap, self.horizon, self.x0, self.y0, self.shift)


@njit(cache=True)
def _link_steps(fleet, sizes, r, first, last, add):  # type: ignore[no-untyped-def]
    """Enter (or take out) vessel ``r``'s entries for steps ``first..last``. An entered step after her
    last (moored) gets her last cell in her row too: an entry's cell is then her row at its step."""
    xs, ys, courses, ends, nxt, head, _, _ = fleet
    cap = sizes[2]
    end = ends[r]
    for t in range(first, last + 1):
        s = t if t <= end else end
        z = zone_of(sizes, xs[r, s], ys[r, s], t)
        e = r * cap + t
        if add:
            if t > end:
                xs[r, t], ys[r, t] = xs[r, end], ys[r, end]
            nxt[e] = head[z]
            head[z] = e
        else:
            p = head[z]
            if p == e:
                head[z] = nxt[e]
            else:
                while nxt[p] != e:
                    p = nxt[p]
                nxt[p] = nxt[e]
            nxt[e] = -1


@njit(cache=True)
def _made(xs, ys, courses, offsets, ranks, n, x0, y0, x1, y1, horizon, stay, least, per_vessel):  # type: ignore[no-untyped-def]
    """The arrays of :meth:`FleetArrays._build` for ``n`` vessels, made and filled: the box
    ``x0 <= x < x1``, ``y0 <= y < y1`` grown to hold every cell, its zones (:func:`zone_shift`),
    rows for ``horizon`` steps and half again, and plan ``k`` (cells ``offsets[k]:offsets[k + 1]``
    of ``xs, ys, courses``) entered as vessel ``ranks[k]``, in order: its cells, courses and last
    step, then its entries up to the horizon (under ``leave``, up to its last step). Returns the
    six arrays of :meth:`FleetArrays.kernel_args` (the flat views made by the caller) and
    ``x0, y0, x1, y1, shift, zones_x, zones, cap``."""
    x0, y0, x1, y1 = _box(xs, ys, x0, y0, x1, y1)
    width, height = x1 - x0, y1 - y0
    shift = zone_shift(width, height, n, least, per_vessel)
    zones_x = ((width - 1) >> shift) + 1
    zones = zones_x * (((height - 1) >> shift) + 1)
    longest = 1
    for k in range(ranks.shape[0]):
        longest = max(longest, offsets[k + 1] - offsets[k])
    cap = max(horizon + 1, longest) * 3 // 2 + 8
    fxs = np.zeros((n, cap), np.int32)
    fys = np.zeros((n, cap), np.int32)
    fleet = (fxs, fys, np.full((n, cap), -1, np.int8), np.full(n, -1, np.int32), np.full(n * cap, -1, np.int32),
             np.full(cap * zones, -1, np.int32), fxs.reshape(-1), fys.reshape(-1))  # fmt: skip
    sizes = (zones, zones_x, cap, horizon, x0, y0, shift)
    for k in range(ranks.shape[0]):
        _enter_row(fleet, sizes, ranks[k], xs, ys, courses, offsets[k], offsets[k + 1], 0, stay)
    return fleet[:6] + (x0, y0, x1, y1, shift, zones_x, zones, cap)


@njit(cache=True, inline="always")
def _last_entry(end, horizon, stay):  # type: ignore[no-untyped-def]
    """The last step with an entry of a plan ending at ``end``: the horizon (moored) or her end."""
    return horizon if stay else min(end, horizon)


@njit(cache=True)
def _enter_row(fleet, sizes, r, xs, ys, courses, lo, hi, first, stay):  # type: ignore[no-untyped-def]
    """Cells ``lo:hi`` of ``xs, ys, courses`` made vessel ``r``'s row and last step, and her entries
    linked from step ``first`` on (those before it are in the lists already)."""
    fxs, fys, fcourses, ends = fleet[0], fleet[1], fleet[2], fleet[3]
    end = hi - lo - 1
    for i in range(end + 1):
        fxs[r, i], fys[r, i], fcourses[r, i] = xs[lo + i], ys[lo + i], courses[lo + i]
    ends[r] = end
    _link_steps(fleet, sizes, r, first, _last_entry(end, sizes[3], stay), True)


@njit(cache=True)
def _take_out(fleet, sizes, r, stay):  # type: ignore[no-untyped-def]
    """Vessel ``r``'s entries taken out, if she has any."""
    ends = fleet[3]
    if ends[r] >= 0:
        _link_steps(fleet, sizes, r, 0, _last_entry(ends[r], sizes[3], stay), False)
        ends[r] = -1


@njit(cache=True)
def _link_moored(fleet, sizes, first, last):  # type: ignore[no-untyped-def]
    """Every entered vessel's entries for steps ``first..last`` (under ``stay``: the horizon grew)."""
    ends = fleet[3]
    for r in range(ends.shape[0]):
        if ends[r] >= 0:
            _link_steps(fleet, sizes, r, first, last, True)


@njit(cache=True)
def _reenter(fleet, sizes, r, xs, ys, courses, stay, x0, y0, x1, y1):  # type: ignore[no-untyped-def]
    """The plan ``xs, ys, courses`` entered as vessel ``r``'s in place of hers — if its cells lie in the
    box ``x0 <= x < x1``, ``y0 <= y < y1``; else nothing is changed and the answer is ``False``.

    Only the entries from the first step where the two plans' cells differ are taken out and
    entered again (an entry at step ``t`` is the cell at ``min(t, end)``: before that step they
    are the same); a replan keeps a prefix."""
    for i in range(xs.shape[0]):
        if xs[i] < x0 or xs[i] >= x1 or ys[i] < y0 or ys[i] >= y1:
            return False
    fxs, fys, ends = fleet[0], fleet[1], fleet[3]
    horizon = sizes[3]
    old_end, new_end = ends[r], xs.shape[0] - 1
    d = 0
    if old_end >= 0:
        common = min(old_end, new_end)
        while d <= common and fxs[r, d] == xs[d] and fys[r, d] == ys[d]:
            d += 1
        if d > common and old_end == new_end:
            d = horizon + 1  # the same cells at every step: no entry changes
        _link_steps(fleet, sizes, r, d, _last_entry(old_end, horizon, stay), False)
    _enter_row(fleet, sizes, r, xs, ys, courses, 0, xs.shape[0], d, stay)
    return True


@njit(cache=True)
def _box(xs, ys, x0, y0, x1, y1):  # type: ignore[no-untyped-def]
    """The box ``x0 <= x < x1``, ``y0 <= y < y1`` grown to hold every cell ``(xs[i], ys[i])`` (one
    compiled pass: four numpy reductions of a short plan cost ten times more)."""
    for i in range(xs.shape[0]):
        x0, x1 = min(x0, xs[i]), max(x1, xs[i] + 1)
        y0, y1 = min(y0, ys[i]), max(y1, ys[i] + 1)
    return x0, y0, x1, y1


@njit(cache=True)
def zone_shift(width, height, vessels, least, per_vessel=ZONES_PER_VESSEL):  # type: ignore[no-untyped-def]
    """The zones' side, ``2**shift`` cells (at least ``2**least``: MIN_SHIFT, read by the caller so that
    tests may change it), for plans spanning ``width`` × ``height`` cells: widened while there would
    be more than ``per_vessel`` zones per vessel (at least 64)."""
    shift, most = least, max(64, per_vessel * vessels)
    while (((width - 1) >> shift) + 1) * (((height - 1) >> shift) + 1) > most:
        shift += 1
    return shift


@njit(cache=True, inline="always")
def zone_of(sizes, x, y, t):  # type: ignore[no-untyped-def]
    """The head of the list of cell ``(x, y)``'s zone at stored step ``t`` (``kernel_sizes``)."""
    zones, zones_x, cap, horizon, x0, y0, shift = sizes
    return t * zones + ((y - y0) >> shift) * zones_x + ((x - x0) >> shift)
