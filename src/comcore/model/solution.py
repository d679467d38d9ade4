"""What the planner returns: the paths, the encounters it resolved, and the solution list."""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import compress, count
from operator import eq, ne
from typing import Any

from comcore.model.conflict import Conflict, ConflictKind, Path
from comcore.model.geometry import HEADING_OF_DELTA, Cell

__all__ = [
    "first_action",
    "first_difference",
    "holds",
    "Departure",
    "Encounter",
    "Node",
    "Solution",
    "Splice",
    "Status",
    "Unresolved",
    "FORMAT",
]

FORMAT = "comcore.solution/1"


class Status:
    """The two answers a plan can have."""

    SOLVED = "solved"
    UNRESOLVED = "unresolved"


@dataclass(frozen=True)
class Encounter:
    """A conflict as a COLREGs situation, with the roles and the manoeuvre applied.

    ``type`` is ``head-on`` or ``crossing``; in a crossing ``give_way`` and
    ``stand_on`` name the vessels. ``vessels`` is sorted.
    """

    time: int
    cell: Cell
    vessels: tuple[str, str]
    type: str
    give_way: str | None
    stand_on: str | None
    rules: tuple[str, ...]
    manoeuvre: str
    conflict: str = "vertex"  # vertex | swap | close-quarters: what was found
    steps_added: tuple[tuple[str, int], ...] = ()  # per vessel whose path changed
    holds: tuple[tuple[str, tuple[int, ...]], ...] = ()  # steps each vessel holds (slows down)
    actions: tuple[tuple[str, str], ...] = ()  # per changed vessel, her first deviation: starboard | port | slow-down
    #: 0: found by the solution list's first pass; ``k``: in its ``k``-th round of mending a finished
    #: plan's breaches (step 4, docs/colregs.md). In the file only when not 0.
    mending: int = 0

    @property
    def fleet_replan(self) -> bool:
        """Whether this is the solution list's fleet plan (its step 3: every vessel planned afresh),
        not one vessel's replan: a ``replan`` that changed any number of vessels but one."""
        return self.manoeuvre == "replan" and len(self.steps_added) != 1

    def to_dict(self) -> dict[str, Any]:
        return {
            "time": self.time,
            "cell": list(self.cell),
            "vessels": list(self.vessels),
            "type": self.type,
            "give_way": self.give_way,
            "stand_on": self.stand_on,
            "rules": list(self.rules),
            "manoeuvre": self.manoeuvre,
            "conflict": self.conflict,
            "steps_added": dict(self.steps_added),
            "holds": {v: list(ts) for v, ts in self.holds},
            "actions": dict(self.actions),
        } | ({"mending": self.mending} if self.mending else {})


@dataclass(frozen=True)
class Departure:
    """A close-quarters episode where the plan departs from Rules 14-17 under Rule 2(b)."""

    time: int
    vessels: tuple[str, str]
    type: str
    give_way: str | None
    stand_on: str | None
    rule: str
    reason: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "time": self.time,
            "vessels": list(self.vessels),
            "type": self.type,
            "give_way": self.give_way,
            "stand_on": self.stand_on,
            "rules": ["2(b)", self.rule],
            "reason": self.reason,
        }


@dataclass(frozen=True)
class Unresolved:
    """A conflict the planner could not resolve, and why.

    ``type`` is the situation where it could be classified (``head-on``,
    ``crossing``), else ``unclassified``.
    """

    conflict: Conflict
    type: str
    give_way: str | None
    stand_on: str | None
    reason: str

    def to_dict(self) -> dict[str, Any]:
        c = self.conflict
        out: dict[str, Any] = {
            "time": c.time,
            "cell": list(c.cell),
            "vessels": list(c.vessels),
            "type": self.type,
            "give_way": self.give_way,
            "stand_on": self.stand_on,
            "rules": [],
            "manoeuvre": None,
            "conflict": c.kind.value,
            "reason": self.reason,
        }
        if c.kind is ConflictKind.SWAP:
            out["other_cell"] = list(c.other_cell or ())
        return out


@dataclass(frozen=True)
class Splice:
    """``path[start : start + len(removed)]`` was replaced by ``inserted``."""

    vessel: str
    start: int
    removed: tuple[Cell, ...]
    inserted: tuple[Cell, ...]

    def apply(self, path: Path) -> Path:
        end = self.start + len(self.removed)
        return path[: self.start] + self.inserted + path[end:]


def holds(path: Path) -> tuple[int, ...]:
    """The steps ``t`` at which a vessel holds her cell (``path[t] == path[t-1]``): speed changes."""
    return tuple(compress(count(1), map(eq, path[1:], path)))  # (the loop in C: a plan is read whole)


def first_difference(a: Path, b: Path) -> int:
    """The first step at which the two plans are in different cells, or the shorter one's length if
    they agree all along it (found in C: plans mostly agree for most of their length)."""
    return next(compress(count(), map(ne, a, b)), min(len(a), len(b)))


def first_action(old: Path, new: Path) -> str | None:
    """How ``new`` first departs from ``old``: ``starboard``, ``port`` or ``slow-down`` (``None``: same path)."""
    # The first step after the start where they differ (found in C: they agree for most of their length).
    for k in compress(count(1), map(ne, old[1:], new[1:])):
        if new[k] == new[k - 1]:
            return "slow-down"
        if old[k] == old[k - 1]:
            return "speed-up"
        was, now = _heading(old[k - 1], old[k]), _heading(new[k - 1], new[k])
        turn = (now - was) % 4  # (headings clockwise from north: a quarter to starboard is +1)
        return "starboard" if turn == 1 else "port" if turn == 3 else "other"
    return None if old == new else "other"


def _heading(a: Cell, b: Cell) -> int:
    """``Heading.between(a, b)`` as its number (raises the same ``ValueError`` on a move that is not one cell)."""
    h = HEADING_OF_DELTA.get((b[0] - a[0], b[1] - a[1]))
    if h is None:
        from comcore.model.geometry import Heading

        return int(Heading.between(a, b))  # (raises)
    return h


@dataclass(frozen=True)
class Node:
    """One node of the solution list: the conflict its paths hold and how it was resolved.

    Node 0 holds the phase-1 paths; applying node ``k``'s ``splices`` to its paths
    gives node ``k+1``'s. The goal node has ``conflict=None`` and no splices.
    """

    index: int
    conflict: Conflict | None = None
    encounter: Encounter | None = None
    splices: tuple[Splice, ...] = ()


@dataclass(frozen=True)
class Solution:
    """The answer for one scenario. ``to_dict()`` is the ``comcore.solution/1`` JSON."""

    scenario: str
    status: str
    paths: dict[str, Path]
    initial_paths: dict[str, Path]
    encounters: tuple[Encounter, ...] = ()
    unresolved: tuple[Unresolved, ...] = ()
    iterations: int = 0
    timing: dict[str, float] = field(default_factory=dict)
    nodes: tuple[Node, ...] = ()
    departures: tuple[Departure, ...] = ()
    method: str = "comcore"
    #: For a geographic scenario: ``origin`` [lat, lon], ``cell_size``, ``cruise_mps`` per vessel
    #: and ``paths_geo`` ([lat, lon] of each cell centre, per step). Attached by the I/O layer.
    geo: dict[str, Any] | None = None

    def speed_changes(self) -> dict[str, tuple[int, ...]]:
        """Per vessel that holds a cell, the steps ``t`` with ``path[t] == path[t-1]``."""
        out = {}
        for v, p in sorted(self.paths.items()):
            ts = holds(p)
            if ts:
                out[v] = ts
        return out

    @property
    def solved(self) -> bool:
        return self.status == Status.SOLVED

    def steps_added(self) -> dict[str, int]:
        """Per vessel, how many steps the resolved path is longer than its phase-1 path."""
        return {v: len(p) - len(self.initial_paths[v]) for v, p in self.paths.items()}

    def node_paths(self, index: int) -> dict[str, Path]:
        """The paths held by solution-list node ``index`` (replayed from node 0)."""
        paths = dict(self.initial_paths)
        for node in self.nodes[:index]:
            for s in node.splices:
                paths[s.vessel] = s.apply(paths[s.vessel])
        return paths

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "scenario": self.scenario,
            "status": self.status,
            "paths": _paths_json(self.paths),
            "initial_paths": _paths_json(self.initial_paths),
            "encounters": [e.to_dict() for e in self.encounters],
            "unresolved": [u.to_dict() for u in self.unresolved],
            "iterations": self.iterations,
            "timing": dict(self.timing),
            "method": self.method,
            "speed_changes": {v: list(ts) for v, ts in self.speed_changes().items()},
            "departures": [d.to_dict() for d in self.departures],
            **(self.geo or {}),
        }


def _paths_json(paths: dict[str, Path]) -> dict[str, list[list[int]]]:
    return {v: [list(c) for c in p] for v, p in sorted(paths.items())}
