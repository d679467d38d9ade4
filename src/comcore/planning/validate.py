"""The one validator of plans, used by the solver, ``comcore check``, tests and benchmarks.

A plan is valid when every vessel of the scenario has a path that starts on its
start, ends on its goal, moves one 4-neighbour cell per step, never reverses into
the cell it came from (nor against its initial heading), stays on the grid and on
water, and no two paths have a vertex or swap conflict under the scenario's
``at_goal`` rule. Holding a cell is not a phase-1 move; it is accepted only when
``holds_allowed`` (a resolution that reports it as a speed change).

>>> from comcore.model import Grid, Scenario, Vessel, Heading
>>> sc = Scenario("s", Grid(3, 1), (Vessel("a", (0, 0), (2, 0), Heading.E),))
>>> validate_plan(sc, {"a": ((0, 0), (1, 0), (2, 0))})
[]
>>> [v.kind for v in validate_plan(sc, {"a": ((0, 0), (2, 0))})]
['jump']
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Mapping
from collections.abc import Set as AbstractSet
from dataclasses import dataclass

from comcore.model.conflict import ConflictKind, Path
from comcore.model.geometry import HEADING_OF_DELTA, Heading
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.solution import Splice
from comcore.model.vessel import Vessel
from comcore.planning import compiled
from comcore.planning.conflicts import has_conflict, iter_conflicts
from comcore.planning.path_arrays import xy_arrays

__all__ = ["Violation", "validate_plan", "motion_violations", "motion_kept"]


@dataclass(frozen=True)
class Violation:
    """One thing wrong with a plan."""

    kind: str  # missing, unknown, start, goal, jump, reversal, hold, off-grid, land, vertex, swap
    vessels: tuple[str, ...]
    time: int | None
    message: str


def validate_plan(
    scenario: Scenario,
    paths: Mapping[str, Path],
    *,
    holds_allowed: bool = False,
    reported_holds: Mapping[str, Iterable[int]] | None = None,
) -> list[Violation]:
    """Everything wrong with ``paths`` as a plan for ``scenario``; empty when valid.

    Holds are accepted everywhere with ``holds_allowed``, or exactly at the steps a
    solution reports as speed changes (``reported_holds``: vessel -> steps ``t`` with
    ``path[t] == path[t-1]``).
    """
    if _quickly_valid(scenario, paths, holds_allowed=holds_allowed, reported_holds=reported_holds):
        return []
    reported = {v: set(ts) for v, ts in (reported_holds or {}).items()}
    out: list[Violation] = []
    known = {v.id for v in scenario.vessels}
    for vid in sorted(set(paths) - known):
        out.append(Violation("unknown", (vid,), None, f"{vid}: not a vessel of the scenario"))
    for vessel in scenario.vessels:
        path = paths.get(vessel.id)
        if not path:
            out.append(Violation("missing", (vessel.id,), None, f"{vessel.id}: no path"))
            continue
        out.extend(_endpoint_violations(vessel, path))
        out.extend(_cell_violations(scenario, vessel.id, path))
        out.extend(
            motion_violations(vessel, path, holds_allowed=holds_allowed, reported=reported.get(vessel.id, set()))
        )
    if not any(v.kind in ("missing", "unknown") for v in out) and has_conflict(paths, scenario.at_goal):
        for c in iter_conflicts(paths, scenario.at_goal):
            kind = "swap" if c.kind is ConflictKind.SWAP else "vertex"
            out.append(Violation(kind, c.vessels, c.time, f"conflict: {c.describe()}"))
    return out


#: Path cells from which a plan is first checked whole with numpy (quick_checks), and listed cell by
#: cell only if that finds something — when numpy is loaded already (measured: even near 100 cells;
#: 3 300 cells 2.3 → 0.34 ms; 1000 vessels on 256 × 256, 172 000 cells, 79–130 → 32 ms) ...
QUICK_FROM = 200
#: ... or from this many cells if it is not (importing numpy takes ~90 ms here).
QUICK_IMPORT_FROM = 150_000


def _quickly_valid(
    scenario: Scenario,
    paths: Mapping[str, Path],
    *,
    holds_allowed: bool,
    reported_holds: Mapping[str, Iterable[int]] | None,
) -> bool:
    """``True`` when a large plan is seen to be valid by the vectorised passes of
    :mod:`~comcore.planning.quick_checks`, or a plan of any size by the one compiled pass of
    :mod:`~comcore.planning.quick_kernel` where the loops run compiled (:mod:`.compiled`);
    ``False``: small, or something to list — the loops below then decide. Holds count as moves
    only with ``holds_allowed`` or when none are reported, so that a reported hold is always
    checked against its step by the loops."""
    vessels = sorted(scenario.vessels, key=lambda v: v.id)
    if len(paths) != len(vessels) or any(v.id not in paths for v in vessels):
        return False
    plans = [paths[v.id] for v in vessels]
    fast = compiled.on()  # (then one compiled pass, quicker than the loops at any size)
    if not fast:
        cells = sum(map(len, plans))
        if cells < QUICK_FROM or (cells < QUICK_IMPORT_FROM and "numpy" not in sys.modules):
            return False
    if not all(plans):
        return False
    if any(tuple(p[0]) != v.start or tuple(p[-1]) != v.goal for v, p in zip(vessels, plans, strict=True)):
        return False
    if reported_holds and any(reported_holds.values()) and not holds_allowed:
        return False
    from comcore.planning import quick_checks  # (numpy: imported for large plans only)

    try:
        xs, ys, offsets = quick_checks.flat(plans)
    except (TypeError, ValueError, OverflowError):  # a cell that is not two integers: the loops say what
        return False
    import numpy as np

    headings = np.array([-1 if v.heading is None else int(v.heading) for v in vessels], np.int64)
    if fast:
        water = quick_checks.water_of(scenario.grid)
        stay = scenario.at_goal is AtGoal.STAY
        quick_kernel = compiled.loops().quick_kernel
        return bool(
            quick_kernel.plan_clean(water, xs, ys, offsets, headings, holds_allowed, stay, quick_kernel.STAMP_ROOM)
        )
    if not quick_checks.cells_ok(scenario.grid, xs, ys):
        return False
    if not quick_checks.moves_ok(xs, ys, offsets, headings, holds=holds_allowed):
        return False
    try:
        return not quick_checks.any_conflict(xs, ys, offsets, scenario.at_goal is AtGoal.STAY)
    except OverflowError:
        return False


def _endpoint_violations(vessel: Vessel, path: Path) -> list[Violation]:
    out = []
    if tuple(path[0]) != vessel.start:
        out.append(
            Violation(
                "start",
                (vessel.id,),
                0,
                f"{vessel.id}: starts at {list(path[0])}, not at its start {list(vessel.start)}",
            )
        )
    if tuple(path[-1]) != vessel.goal:
        out.append(
            Violation(
                "goal",
                (vessel.id,),
                len(path) - 1,
                f"{vessel.id}: ends at {list(path[-1])}, not at its goal {list(vessel.goal)}",
            )
        )
    return out


def _cell_violations(scenario: Scenario, vid: str, path: Path) -> list[Violation]:
    out = []
    grid = scenario.grid
    for t, cell in enumerate(path):
        if not grid.contains(cell):
            out.append(Violation("off-grid", (vid,), t, f"{vid}: step {t} at {list(cell)} is off the grid"))
        elif cell in grid.obstacles:
            out.append(Violation("land", (vid,), t, f"{vid}: step {t} at {list(cell)} is on land"))
    return out


def motion_violations(
    vessel: Vessel, path: Path, *, holds_allowed: bool = False, reported: AbstractSet[int] = frozenset()
) -> list[Violation]:
    """Breaches of the motion rule (SPEC §1): jumps, reversals and unreported holds."""
    out = []
    last = None if vessel.heading is None else int(vessel.heading)
    vid = vessel.id
    for t in range(1, len(path)):  # plain ints: the solver validates every plan it returns
        a, b = path[t - 1], path[t]
        if a == b:
            if not holds_allowed and t not in reported:
                out.append(Violation("hold", (vid,), t, f"{vid}: holds {list(a)} at step {t} (not a move)"))
            continue
        heading = HEADING_OF_DELTA.get((b[0] - a[0], b[1] - a[1]))
        if heading is None:
            out.append(Violation("jump", (vid,), t, f"{vid}: jumps from {list(a)} to {list(b)} at step {t}"))
            last = None
            continue
        if last is not None and (heading - last) % 4 == 2:
            was, now = Heading(last).name, Heading(heading).name
            out.append(Violation("reversal", (vid,), t, f"{vid}: reverses from heading {was} to {now} at step {t}"))
        last = heading
    return out


#: A spliced plan of this many cells or more is judged around its splice (:func:`motion_kept`) when
#: the plan it was spliced from keeps the motion rule; a shorter one is read whole.
AROUND_FROM = 48


def motion_kept(vessel: Vessel, path: Path, splice: Splice) -> bool:
    """``not motion_violations(vessel, splice.apply(path))``: whether the spliced plan keeps the
    motion rule (no hold allowed), read around the splice where it can.

    The rule is local once there are no holds (any hold breaks it here): a step breaks it by
    itself (a hold, a jump) or with the move before it (a reversal). So if ``path`` keeps it —
    asked of its cell arrays in one compiled call, where the loops run compiled (the arrays
    noted by the search that made it, mostly) — the spliced plan can break it only from the move
    into the splice to the move after the one out of it, and those few steps are read; otherwise
    the whole plan is. The paper's manoeuvre asks this of every splice it tries: 1000 vessels on
    256 × 256, 363 plans of ~170 cells, took 21 ms read whole.
    """
    heading = None if vessel.heading is None else int(vessel.heading)
    new = splice.apply(path)
    if len(new) < AROUND_FROM or not compiled.on():
        return not _breaks_motion(heading, new)
    xs, ys = xy_arrays(path)
    if not compiled.loops().quick_kernel.moves_clean(xs, ys, -1 if heading is None else heading):
        return not _breaks_motion(heading, new)
    a = max(0, splice.start - 2)  # (from the move before the one into the splice: its course)
    return not _breaks_motion(heading if a == 0 else None, new[a : splice.start + len(splice.inserted) + 2])


def _breaks_motion(heading: int | None, path: Path) -> bool:
    """Whether :func:`motion_violations` would list anything for ``path`` with no hold allowed,
    from the course ``heading`` (``None``: free); the first breach found ends the reading."""
    last = heading
    for a, b in zip(path, path[1:], strict=False):  # (a hold's (0, 0) is no move: it breaks the rule as a jump does)
        h = HEADING_OF_DELTA.get((b[0] - a[0], b[1] - a[1]))
        if h is None or (last is not None and (h - last) % 4 == 2):
            return True
        last = h
    return False
