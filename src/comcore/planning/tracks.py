"""A vessel's plan as a function of time: where it is, its course, whether it is under way.

Shared by the close-quarters judge and the space-time planner so that both read a
plan the same way.

- ``cell(t)``: ``path[t]``; after the last step the goal (``stay``) or ``None``
  (``leave``: the vessel has left the area).
- ``course(t)``: the heading of the last move made at or before ``t``; before any
  move, the initial heading, else the heading of the first move. A vessel holding
  a cell keeps her course (she has slowed down, not turned).
- ``under_way(t)``: moving along her plan, holding included, up to and including
  the step she arrives; a vessel moored on her goal (``stay``), or one whose plan is
  a single cell, is not under way.

>>> from comcore.model import AtGoal, Heading
>>> tr = Track(((0, 0), (1, 0), (1, 0), (1, 1)), Heading.E, AtGoal.STAY)
>>> [tr.course(t).name for t in range(5)], tr.under_way(3), tr.under_way(4), tr.cell(9)
(['E', 'E', 'E', 'N', 'N'], True, False, (1, 1))
"""

from __future__ import annotations

from comcore.model.conflict import Path
from comcore.model.geometry import Cell, Heading
from comcore.model.scenario import AtGoal

__all__ = ["Track"]


class Track:
    """Per-step lookups on one path (precomputed: O(1) each)."""

    __slots__ = ("path", "stay", "courses", "end")

    def __init__(self, path: Path, heading: Heading | None, at_goal: AtGoal) -> None:
        self.path = path
        self.stay = at_goal is AtGoal.STAY
        self.end = len(path) - 1
        first = next((Heading.between(a, b) for a, b in zip(path, path[1:], strict=False) if a != b), None)
        cur = heading if heading is not None else first
        courses: list[Heading | None] = []
        for t in range(len(path)):
            if t and path[t] != path[t - 1]:
                cur = Heading.between(path[t - 1], path[t])
            courses.append(cur)
        self.courses = courses

    def cell(self, t: int) -> Cell | None:
        if t <= self.end:
            return self.path[t]
        return self.path[-1] if self.stay else None

    def course(self, t: int) -> Heading | None:
        return self.courses[min(t, self.end)]

    def under_way(self, t: int) -> bool:
        return 0 < self.end and t <= self.end
