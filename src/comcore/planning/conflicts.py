"""Find conflicts between plans: vertex (same cell, same step) and swap (exchanged cells).

Under ``at_goal: leave`` a vessel occupies its goal at its last step and is then
gone; under ``stay`` it occupies the goal for ever. Conflicts are ordered in time
(see :class:`~comcore.model.conflict.Conflict`); within one instant by cell, then
by the ids, so the earliest conflict never depends on the order of the fleet.
Three or more vessels in one cell give one conflict per pair.

>>> paths = {"red": ((0, 3), (1, 3), (2, 3)), "blue": ((2, 3), (1, 3), (0, 3))}
>>> earliest_conflict(paths).describe()
'blue and red both in cell [1, 3] at step 1'
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from itertools import combinations

from comcore.model.conflict import Conflict, Path
from comcore.model.geometry import Cell
from comcore.model.scenario import AtGoal

__all__ = ["earliest_conflict", "iter_conflicts", "position", "has_conflict"]


def position(path: Path, t: int, at_goal: AtGoal = AtGoal.LEAVE) -> Cell | None:
    """The cell a vessel on ``path`` occupies at step ``t``, or ``None`` once it has left."""
    if t < len(path):
        return path[t]
    return path[-1] if at_goal is AtGoal.STAY else None


def iter_conflicts(paths: Mapping[str, Path], at_goal: AtGoal = AtGoal.LEAVE) -> Iterator[Conflict]:
    """Every conflict, in time order (vertex conflicts at ``t``, then swaps ``t→t+1``)."""
    ids = sorted(paths)
    horizon = max((len(p) for p in paths.values()), default=0)
    for t in range(horizon):
        here: dict[Cell, list[str]] = {}
        for v in ids:
            c = position(paths[v], t, at_goal)
            if c is not None:
                here.setdefault(c, []).append(v)
        for cell in sorted(c for c, vs in here.items() if len(vs) > 1):
            for a, b in combinations(here[cell], 2):
                yield Conflict.vertex(t, cell, a, b)
        yield from _swaps(paths, ids, t, at_goal)


def _swaps(paths: Mapping[str, Path], ids: list[str], t: int, at_goal: AtGoal) -> Iterator[Conflict]:
    moves: dict[tuple[Cell, Cell], list[str]] = {}
    for v in ids:
        a, b = position(paths[v], t, at_goal), position(paths[v], t + 1, at_goal)
        if a is not None and b is not None and a != b:
            moves.setdefault((a, b), []).append(v)
    found = [
        Conflict.swap(t, v, a, w, b) for (a, b), vs in moves.items() for v in vs for w in moves.get((b, a), ()) if v < w
    ]
    yield from sorted(found)


def earliest_conflict(paths: Mapping[str, Path], at_goal: AtGoal = AtGoal.LEAVE) -> Conflict | None:
    """The first conflict in time, or ``None`` when the plans are conflict-free."""
    return next(iter_conflicts(paths, at_goal), None)


def _any_conflict(paths: Mapping[str, Path], pad_to: int) -> bool:
    """The plain test for small plans: one set of occupied ``(t, cell)`` and one of moves, each
    vessel-step looked up once (paths shorter than ``pad_to`` stay on their last cell)."""
    taken: set[tuple[int, Cell]] = set()
    moves: set[tuple[int, Cell, Cell]] = set()
    for path in paths.values():
        last = len(path) - 1
        for t in range(max(last + 1, pad_to)):
            c = path[t] if t <= last else path[last]
            key = (t, c)
            if key in taken:
                return True
            taken.add(key)
            if t < last:
                d = path[t + 1]
                if d != c:
                    if (t, d, c) in moves:
                        return True
                    moves.add((t, c, d))
    return False


_SMALL = 5_000  # vessel-steps below which the plain test is quicker than the arrays (measured: equal near 5 000)


def has_conflict(paths: Mapping[str, Path], at_goal: AtGoal = AtGoal.LEAVE) -> bool:
    """Whether :func:`iter_conflicts` would yield anything — vectorised for large plans (a plan
    without conflict is the common case, and then nothing needs listing)."""
    horizon = max((len(p) for p in paths.values()), default=0)
    cells = sum(len(p) for p in paths.values()) if at_goal is AtGoal.LEAVE else horizon * len(paths)
    if cells <= _SMALL:
        return _any_conflict(paths, horizon if at_goal is AtGoal.STAY else 0)
    from comcore.planning import quick_checks  # (numpy: imported for large plans only)

    xs, ys, offsets = quick_checks.flat(list(paths.values()))
    try:
        return quick_checks.any_conflict(xs, ys, offsets, at_goal is AtGoal.STAY)
    except OverflowError:  # too wide to encode: scan
        return earliest_conflict(paths, at_goal) is not None
