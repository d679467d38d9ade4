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

from collections.abc import Iterable, Mapping
from collections.abc import Set as AbstractSet
from dataclasses import dataclass

from comcore.model.conflict import ConflictKind, Path
from comcore.model.geometry import HEADING_OF_DELTA, Heading
from comcore.model.scenario import Scenario
from comcore.model.vessel import Vessel
from comcore.planning.conflicts import has_conflict, iter_conflicts

__all__ = ["Violation", "validate_plan", "motion_violations"]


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
