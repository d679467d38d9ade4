"""``resolve()`` of the paper: one conflict in, the spliced paths (or why not) out.

This is the literal method of SPEC §2. A conflict it cannot handle — a swap, no
collision window, a ring cell off the water, a splice that would reverse a
vessel's course — comes back as :class:`~comcore.model.solution.Unresolved`
naming the conflict and the reason (SPEC §3 lists them).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from comcore.model.conflict import Conflict, ConflictKind, Path
from comcore.model.geometry import Cell
from comcore.model.grid import Grid
from comcore.model.scenario import AtGoal
from comcore.model.solution import Encounter, Splice, Unresolved
from comcore.model.vessel import Vessel
from comcore.planning.colregs import HEAD_ON, Situation, classify
from comcore.planning.conflicts import position
from comcore.planning.detours import give_way_insertion, head_on_insertion
from comcore.planning.validate import motion_kept, motion_violations

__all__ = ["Resolution", "collision_window", "resolve"]

UNCLASSIFIED = "unclassified"
HEAD_ON_RULES = ("14",)
CROSSING_RULES = ("15", "16", "17")
HEAD_ON_MANOEUVRE = "both alter to starboard"
GIVE_WAY_MANOEUVRE = "pass-astern"


@dataclass(frozen=True)
class Resolution:
    """The encounter a conflict was judged to be and the splices that resolve it."""

    encounter: Encounter
    splices: tuple[Splice, ...]


def collision_window(path: Path, t: int, at_goal: AtGoal) -> tuple[Cell, Cell, Cell] | None:
    """``(v_{t-1}, v_t, v_{t+1})`` of a vessel moving through step ``t``, else ``None``
    (at its start, at its goal, or holding: no ring geometry)."""
    if t < 1:
        return None
    prev, here, nxt = (position(path, k, at_goal) for k in (t - 1, t, t + 1))
    if prev is None or here is None or nxt is None or prev == here or here == nxt:
        return None
    return prev, here, nxt


def resolve(
    grid: Grid,
    vessels: Mapping[str, Vessel],
    paths: Mapping[str, Path],
    conflict: Conflict,
    at_goal: AtGoal,
) -> Resolution | Unresolved:
    """Resolve ``conflict`` by the paper's rules, or say why they cannot."""
    if conflict.kind is ConflictKind.SWAP:
        return Unresolved(conflict, UNCLASSIFIED, None, None, "swap conflict: the paper's rules see only shared cells")
    i, j = conflict.vessels
    t, centre = conflict.time, conflict.cell
    wi = collision_window(paths[i], t, at_goal)
    wj = collision_window(paths[j], t, at_goal)
    for vid, w in ((i, wi), (j, wj)):
        if w is None:
            return Unresolved(
                conflict, UNCLASSIFIED, None, None, f"no collision window: {vid} is not moving through step {t}"
            )
    assert wi is not None and wj is not None
    situation = classify(i, wi[0], j, wj[0], centre)
    if situation is None:
        return Unresolved(conflict, UNCLASSIFIED, None, None, "both vessels come from the same cell")
    insertions = _insertions(situation, i, wi, j, wj, centre)
    for vid, cells in insertions.items():
        for cell in cells:
            if not grid.is_water(cell):
                where = "off the grid" if not grid.contains(cell) else "on land"
                return _unresolved(conflict, situation, f"no sea room: {vid}'s detour cell {list(cell)} is {where}")
    splices = tuple(Splice(vid, t - 1, paths[vid][t - 1 : t + 2], cells) for vid, cells in insertions.items())
    for s in splices:
        if not motion_kept(vessels[s.vessel], paths[s.vessel], s):
            bad = motion_violations(vessels[s.vessel], s.apply(paths[s.vessel]))
            return _unresolved(conflict, situation, f"the splice breaks the motion rule: {bad[0].message}")
    return Resolution(_encounter(conflict, situation, splices), splices)


def _insertions(
    s: Situation, i: str, wi: tuple[Cell, Cell, Cell], j: str, wj: tuple[Cell, Cell, Cell], centre: Cell
) -> dict[str, tuple[Cell, ...]]:
    if s.type == HEAD_ON:
        return {i: head_on_insertion(centre, wi[0], wi[2]), j: head_on_insertion(centre, wj[0], wj[2])}
    wg, ws = (wi, wj) if s.give_way == i else (wj, wi)
    assert s.give_way is not None
    return {s.give_way: give_way_insertion(centre, wg[0], ws[0], wg[2])}


def _added(splices: tuple[Splice, ...]) -> tuple[tuple[str, int], ...]:
    return tuple(sorted((s.vessel, len(s.inserted) - len(s.removed)) for s in splices))


def _actions(splices: tuple[Splice, ...]) -> tuple[tuple[str, str], ...]:
    # Every ring walk of the paper turns to starboard first: anticlockwise on the ring is to starboard.
    return tuple(sorted((s.vessel, "starboard") for s in splices))


def _encounter(c: Conflict, s: Situation, splices: tuple[Splice, ...]) -> Encounter:
    if s.type == HEAD_ON:
        return Encounter(
            c.time,
            c.cell,
            c.vessels,
            s.type,
            None,
            None,
            HEAD_ON_RULES,
            HEAD_ON_MANOEUVRE,
            steps_added=_added(splices),
            actions=_actions(splices),
        )
    return Encounter(
        c.time,
        c.cell,
        c.vessels,
        s.type,
        s.give_way,
        s.stand_on,
        CROSSING_RULES,
        GIVE_WAY_MANOEUVRE,
        steps_added=_added(splices),
        actions=_actions(splices),
    )


def _unresolved(c: Conflict, s: Situation, reason: str) -> Unresolved:
    return Unresolved(c, s.type, s.give_way, s.stand_on, reason)


def resolve_swap(
    grid: Grid,
    vessels: Mapping[str, Vessel],
    paths: Mapping[str, Path],
    conflict: Conflict,
    at_goal: AtGoal,
) -> Resolution | None:
    """A swap as the head-on situation it is (SPEC §3.1): both alter to starboard.

    Each vessel treats the cell she was about to enter as the centre of her own
    collision grid and walks its ring anticlockwise (to starboard) from her cell at
    ``t`` to her cell at ``t + 2``, so they pass port to port. ``None`` when a
    window, the water or the motion rule does not allow it.
    """
    t = conflict.time + 1
    splices = []
    for vid in conflict.vessels:
        w = collision_window(paths[vid], t, at_goal)
        if w is None:
            return None
        cells = head_on_insertion(w[1], w[0], w[2])
        if not all(grid.is_water(c) for c in cells):
            return None
        s = Splice(vid, t - 1, paths[vid][t - 1 : t + 2], cells)
        if not motion_kept(vessels[vid], paths[vid], s):
            return None
        splices.append(s)
    e = Encounter(
        conflict.time,
        conflict.cell,
        conflict.vessels,
        HEAD_ON,
        None,
        None,
        HEAD_ON_RULES,
        HEAD_ON_MANOEUVRE,
        conflict="swap",
        steps_added=_added(tuple(splices)),
        actions=_actions(tuple(splices)),
    )
    return Resolution(e, tuple(splices))
