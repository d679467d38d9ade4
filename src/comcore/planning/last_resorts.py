"""Last-resort searches remembered while the fleet they read stays as it was.

When neither a compliant nor a soft plan is found for a vessel once the fleet has been planned
afresh, the solution list falls back on the shortest safe plan from her start with the rules
left out (:func:`.repair._replan`). Until session 23 a crowd took that search before planning
the fleet afresh, and it was most of the solve — transit 500 on 128 × 128 without land: 260 of
them, 63 of its 74 s — and a fifth of them (54, with 31 % of their expansions) were asked
again, the same vessel after one other vessel's change, with the same answer: in the
non-compliant round both vessels of an encounter are searched and one plan is taken, and the
other vessel meets the next problem with the fleet around her as it was. Now a crowd makes
few (transit 500 on 128 × 128: none; with 10 % land: 1; the crowd suite: none), but they are repeated the same way.

A search reads the fleet only about the moves out of the states it expands: whether the cell
at the next step is taken, whether a move would swap cells with another vessel; and the step
from which the fleet stands still (``t_static``) and, under ``stay``, the goal's last visit.
So :class:`LastResorts` keeps each answer with the cell-steps its search expanded
(:func:`~comcore.planning.search_kernel.search_reading`) and the fleet's plans then, and gives
it again only if those two numbers are unchanged and every other vessel's plan that changed
since differs only at cell-steps ``(c, t)`` with no expanded state at step ``t - 1`` or ``t``
within one cell of ``c`` — what a move out of such a state reads. Every question the search
asked then has the same answer now, so it would run the same, expansion for expansion, to the
same plan; the plan's breaches are counted again on the fleet as it is
(:meth:`~comcore.planning.spacetime.SpaceTimePlanner.breaches_from_start`), and its
expansions are counted as spent, so a solve with ``max_expansions`` is the same too. Only
the compiled searches say what they read; in pure Python nothing is kept.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from comcore.model.conflict import Path
from comcore.model.vessel import Vessel
from comcore.planning.occupancy import FleetIndex
from comcore.planning.spacetime import SpaceTimePlanner
from comcore.planning.tracks import Track

__all__ = ["LastResorts"]

#: The answers kept at once (the repeats come at the next problems, not much later; each keeps
#: its cell-steps: 8 bytes a state expanded, 7 MB for the largest seen, 884 000 states).
KEPT = 8


@dataclass
class _Kept:
    tracks: dict[str, Track]  # the fleet's plans when it was found
    t_static: int
    last_visit: int | None
    expansions: int
    path: Path
    reads: Any  # the expanded cell-steps, sorted (numpy)


class LastResorts:
    """The last-resort answers of one fleet index (see the module docstring)."""

    def __init__(self, index: FleetIndex, width: int, height: int) -> None:
        self.index = index
        self.width, self.height = width, height
        self._kept: dict[str, _Kept] = {}
        self.hits = 0  # (answers given again: for the tests and the bench notes)

    def answer(self, planner: SpaceTimePlanner, vessel: Vessel, limit: int) -> tuple[Path, int] | None:
        """``(plan, expansions)`` the search from ``vessel``'s start with the rules left out would give
        now within ``limit`` expansions, if a kept answer still holds; else ``None``."""
        kept = self._kept.get(vessel.id)
        if kept is None:
            return None
        if (
            kept.expansions > limit
            or kept.t_static != planner.t_static
            or kept.last_visit != self._last_visit(planner, vessel)
            or not self._unread(kept, vessel.id)
        ):
            del self._kept[vessel.id]
            return None
        kept.tracks = dict(self.index.tracks)  # (the same answer for this fleet too)
        self.hits += 1
        return kept.path, kept.expansions

    def keep(self, planner: SpaceTimePlanner, vessel: Vessel, path: Path, expansions: int, reads: Any) -> None:
        """Keep the answer of a search just made (``reads``: its expanded cell-steps)."""
        self._kept.pop(vessel.id, None)
        while len(self._kept) >= KEPT:
            del self._kept[next(iter(self._kept))]  # (the oldest)
        self._kept[vessel.id] = _Kept(
            dict(self.index.tracks), planner.t_static, self._last_visit(planner, vessel), expansions, path, reads
        )

    def _last_visit(self, planner: SpaceTimePlanner, vessel: Vessel) -> int | None:
        return self.index.last_visit(vessel.goal, vessel.id) if planner.stay else None

    def _unread(self, kept: _Kept, me: str) -> bool:
        """Whether every plan but ``me``'s that changed since ``kept`` changed only where its search
        did not read."""
        import numpy as np  # (on use: the command line starts without numpy, tests/test_cli.py)

        now = self.index.tracks
        if now.keys() != kept.tracks.keys():
            return False
        probes = []
        for vid, tr in now.items():
            old = kept.tracks[vid]
            if tr is old or vid == me or tr.path == old.path:
                continue
            probes.append(self._probes(old, tr, kept.t_static))
        if not probes:
            return True
        keys, reads = np.concatenate(probes), kept.reads
        if not len(reads):
            return True
        at = np.minimum(np.searchsorted(reads, keys), len(reads) - 1)
        return not (reads[at] == keys).any()

    def _probes(self, old: Track, new: Track, t_static: int) -> Any:
        """The cell-steps a search must not have expanded for the change ``old -> new`` to leave it
        unread: for each step ``t`` where the two put the vessel in different cells (or one has her
        gone), her cells then, at steps ``t - 1`` and ``t`` (capped at ``t_static``, as the search
        folds them), and their four neighbours (a probe off the grid names another cell-step: a
        needless refusal at worst)."""
        import numpy as np

        w, h = self.width, self.height
        last = max(old.end, new.end)
        ts = np.arange(last + 1)
        cells = []
        for tr in (old, new):
            xs, ys, _ = tr.arrays()
            pad = last + 1 - len(xs)
            if tr.stay:  # moored on her goal after her end
                xs, ys = np.pad(xs, (0, pad), mode="edge"), np.pad(ys, (0, pad), mode="edge")
            else:  # gone
                xs, ys = np.pad(xs, (0, pad), constant_values=-(1 << 30)), np.pad(ys, (0, pad), constant_values=0)
            cells.append((xs, ys))
        (ox, oy), (nx, ny) = cells
        changed = (ox != nx) | (oy != ny)
        out = []
        for xs, ys in cells:
            here = changed & (xs > -(1 << 29))
            cx, cy, ct = xs[here], ys[here], ts[here]
            for dt in (1, 0):
                tt = np.minimum(np.maximum(ct - dt, 0), t_static)
                for dx, dy in ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)):
                    out.append((tt * h + (cy + dy)) * w + (cx + dx))
        return np.concatenate(out) if out else np.empty(0, np.int64)
