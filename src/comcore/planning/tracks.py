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
from comcore.model.geometry import HEADING_OF_DELTA, Cell, Heading
from comcore.model.scenario import AtGoal
from comcore.model.solution import first_difference
from comcore.planning import compiled
from comcore.planning.path_arrays import xy_arrays

__all__ = ["Track", "courses_of", "xy_arrays"]

_COURSE = {d: Heading(i) for d, i in HEADING_OF_DELTA.items()}


class Track:
    """Per-step lookups on one path (O(1) each; the courses worked out on first use)."""

    __slots__ = ("path", "stay", "heading", "end", "_courses", "_arrays")

    def __init__(self, path: Path, heading: Heading | None, at_goal: AtGoal) -> None:
        self.path = path
        self.stay = at_goal is AtGoal.STAY
        self.heading = heading
        self.end = len(path) - 1
        # Both made when first read: a compiled solve reads the arrays alone (made by a kernel), a
        # Python one the list, and most tracks of a calm fleet are never asked for either.
        self._courses: list[Heading | None] | None = None
        self._arrays: tuple | None = None  # type: ignore[type-arg]

    @property
    def courses(self) -> list[Heading | None]:
        """The course at each step of the path (see the module docstring)."""
        if self._courses is None:
            self._courses = courses_of(self.path, self.heading)
        return self._courses

    def arrays(self) -> tuple:  # type: ignore[type-arg]
        """``(xs, ys, courses)`` as numpy int64 arrays, a course ``-1`` where it is ``None`` (made once:
        what the compiled loops read; the courses by :func:`look_kernel.courses`, the same rule)."""
        if self._arrays is None:
            self.adopt(*xy_arrays(self.path))
        assert self._arrays is not None
        return self._arrays

    def adopt(self, xs, ys, courses=None) -> None:  # type: ignore[no-untyped-def]
        """Take ``xs, ys`` (this path's cells as int64 arrays, a view of a fleet's arrays, say) and
        their ``courses`` (worked out from them if not given) as :meth:`arrays`."""
        if courses is None:
            look_kernel = compiled.loops().look_kernel  # (numba: imported on first use)
            if self._courses is not None:
                courses = look_kernel.course_array(self._courses)
            else:
                courses = look_kernel.courses(xs, ys, -1 if self.heading is None else int(self.heading))
                if len(xs) and courses[0] == look_kernel.BAD_MOVE:
                    self.courses  # noqa: B018 (not a move of one cell: raises, as the list would)
        self._arrays = (xs, ys, courses)

    def cell(self, t: int) -> Cell | None:
        if t <= self.end:
            return self.path[t]
        return self.path[-1] if self.stay else None

    def course(self, t: int) -> Heading | None:
        t = t if t < self.end else self.end
        if self._courses is not None:
            return self._courses[t]
        # Not worked out for every step: the few steps a judge asks about are read off the path.
        path = self.path
        for s in range(t, 0, -1):  # the last move at or before t
            a, b = path[s - 1], path[s]
            if a != b:
                course = _COURSE.get((b[0] - a[0], b[1] - a[1]))
                return course if course is not None else Heading.between(a, b)  # (raises)
        if self.heading is not None or t == self.end:
            return self.heading
        return self.courses[t]  # before the first move with no heading: the first move's course

    def under_way(self, t: int) -> bool:
        return 0 < self.end and t <= self.end

    def agrees_until(self, other: Track) -> int:
        """A step up to which the two plans put the vessel in the same cells: the first where they
        differ, or where the shorter one ends (at or before the first difference)."""
        return first_difference(self.path, other.path)


def courses_of(path: Path, heading: Heading | None) -> list[Heading | None]:
    """The course at each step of ``path`` from ``heading`` (the module docstring's rule); raises
    ``ValueError`` on a move that is not to a 4-neighbour."""
    courses: list[Heading | None] = []
    cur = heading
    px, py = path[0]
    for x, y in path:
        if x != px or y != py:
            course = _COURSE.get((x - px, y - py))
            cur = course if course is not None else Heading.between((px, py), (x, y))  # (raises)
            if heading is None and courses and courses[0] is None:
                courses = [cur] * len(courses)  # before the first move: the first move's course
            px, py = x, y
        courses.append(cur)
    return courses
