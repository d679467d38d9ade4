"""Following a grid plan in time: line-of-sight steering and speed kept to the schedule.

A :class:`TimedPlan` is a vessel's cells with the time she is due in each: cell ``k``
at ``t0 + k · step_s``. A held cell (the same cell twice) is a scheduled stop.

Steering is lookahead line-of-sight guidance along the polyline of cell centres:
aim at the point ``lookahead`` metres further along the path than the vessel's
projection on her current leg; a leg ends when she comes within ``acceptance``
metres of its end waypoint (or passes it). Speed keeps her on schedule:
``u = u_schedule + gain · (s_due − s)``, between 0 and her cruising speed, where ``s``
is the distance made good along the path and ``s_due`` where the schedule wants her.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

from comcore.model.conflict import Path

__all__ = ["TimedPlan", "Guidance", "LOOKAHEAD_CELLS", "ACCEPTANCE_CELLS", "SPEED_GAIN"]

LOOKAHEAD_CELLS = 0.25  # lookahead distance, in cells (2.5 m on 10 m cells)
ACCEPTANCE_CELLS = 0.15  # acceptance radius of a waypoint, in cells (1.5 m on 10 m cells)
SPEED_GAIN = 0.5  # 1/s: how hard the speed pulls her back on schedule


@dataclass(frozen=True)
class TimedPlan:
    """Cells and their schedule."""

    cells: Path
    t0: float
    step_s: float
    cell_size: float

    def due(self, t: float) -> tuple[float, bool]:
        """Distance along the path (m) the schedule wants at ``t``, and whether she should be moving."""
        k = (t - self.t0) / self.step_s
        if k <= 0:
            return 0.0, len(self.cells) > 1 and self.cells[1] != self.cells[0]
        last = len(self.cells) - 1
        if k >= last:
            return self.length_m(), False
        i = int(k)
        moves_done = self._moves_before[i]
        moving = self.cells[i + 1] != self.cells[i]
        return (moves_done + ((k - i) if moving else 0.0)) * self.cell_size, moving

    @cached_property
    def _moves_before(self) -> list[int]:
        """How many of the steps before step ``i`` move (not holds), for every ``i``: ``due`` asks at
        every sample, and counting them afresh each time made a run quadratic in the path's length."""
        out, n = [0], 0
        for a, b in zip(self.cells, self.cells[1:], strict=False):
            n += a != b
            out.append(n)
        return out

    def waypoints(self) -> list[tuple[float, float]]:
        """Cell centres in metres, holds removed (a new list each call: the caller's to keep)."""
        return list(self._waypoints)

    @cached_property
    def _waypoints(self) -> tuple[tuple[float, float], ...]:
        out: list[tuple[float, float]] = []
        for k, (x, y) in enumerate(self.cells):
            if k == 0 or self.cells[k - 1] != (x, y):
                out.append(((x + 0.5) * self.cell_size, (y + 0.5) * self.cell_size))
        return tuple(out)

    def length_m(self) -> float:
        return (len(self._waypoints) - 1) * self.cell_size


@dataclass
class Guidance:
    """Line-of-sight guidance for one vessel on one plan."""

    plan: TimedPlan
    cruise: float
    leg: int = 0
    _wps: list[tuple[float, float]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._wps = self.plan.waypoints()

    @property
    def finished_legs(self) -> bool:
        return self.leg >= len(self._wps) - 1

    def progress(self, x: float, y: float) -> float:
        """Distance made good along the path: legs done plus the projection on the current leg."""
        if self.finished_legs:
            return self.plan.length_m()
        (ax, ay), (bx, by) = self._wps[self.leg], self._wps[self.leg + 1]
        L = self.plan.cell_size
        along = ((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / L
        return self.leg * L + max(-L, min(L, along))

    def command(self, t: float, x: float, y: float) -> tuple[float | None, float, bool]:
        """``(heading to steer or None, speed, arrived)`` at time ``t`` for a vessel at ``(x, y)``."""
        L = self.plan.cell_size
        while not self.finished_legs:
            bx, by = self._wps[self.leg + 1]
            if math.hypot(bx - x, by - y) <= ACCEPTANCE_CELLS * L or self.progress(x, y) >= (self.leg + 1) * L:
                self.leg += 1
            else:
                break
        due, moving = self.plan.due(t)
        s = self.progress(x, y)
        if self.finished_legs:
            gx, gy = self._wps[-1]
            dist = math.hypot(gx - x, gy - y)
            if due >= self.plan.length_m() and not moving and dist <= ACCEPTANCE_CELLS * L:
                return None, 0.0, True
            heading = math.degrees(math.atan2(gx - x, gy - y)) % 360.0 if dist > 1e-6 else None
            return heading, min(self.cruise, SPEED_GAIN * dist), False
        target = self._point_at(s + LOOKAHEAD_CELLS * L)
        heading = math.degrees(math.atan2(target[0] - x, target[1] - y)) % 360.0
        nominal = L / self.plan.step_s if moving else 0.0
        speed = max(0.0, min(self.cruise, nominal + SPEED_GAIN * (due - s)))
        return heading, speed, False

    def _point_at(self, s: float) -> tuple[float, float]:
        L = self.plan.cell_size
        i = max(0, min(len(self._wps) - 2, int(s // L)))
        f = max(0.0, min(1.0, (s - i * L) / L))
        (ax, ay), (bx, by) = self._wps[i], self._wps[i + 1]
        return ax + f * (bx - ax), ay + f * (by - ay)
