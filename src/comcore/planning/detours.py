"""Insertion lists and splicing (SPEC §2): the manoeuvres drawn on the collision grid.

Each list replaces a vessel's three cells ``v_{t-1}, v_t, v_{t+1}`` of the
collision window.

>>> head_on_insertion((3, 3), (2, 3), (4, 3))     # red, from the west, both to starboard
((2, 3), (2, 2), (3, 2), (4, 2), (4, 3))
>>> give_way_insertion((3, 3), (2, 3), (3, 2), (4, 3))   # red gives way to blue from the south
((2, 3), (2, 2), (3, 2), (3, 3), (4, 3))
>>> splice(((0, 3), (1, 3), (2, 3), (3, 3), (4, 3)), 3, ((2, 3), (2, 2), (3, 2), (4, 2), (4, 3)))
((0, 3), (1, 3), (2, 3), (2, 2), (3, 2), (4, 2), (4, 3))
"""

from __future__ import annotations

from comcore.model.conflict import Path
from comcore.model.geometry import Cell
from comcore.planning.colregs import ring_cell, ring_index

__all__ = ["head_on_insertion", "give_way_insertion", "ring_walk", "splice"]


def ring_walk(centre: Cell, start: Cell, stop: Cell) -> tuple[Cell, ...]:
    """The ring cells anticlockwise from ``start`` to ``stop``, both included."""
    i, j = ring_index(centre, start), ring_index(centre, stop)
    n = (j - i) % 8
    return tuple(ring_cell(centre, i + k) for k in range(n + 1))


def head_on_insertion(centre: Cell, prev: Cell, nxt: Cell) -> tuple[Cell, ...]:
    """Rule 14: walk the ring anticlockwise from ``v_{t-1}`` to ``v_{t+1}``, skipping the centre."""
    return ring_walk(centre, prev, nxt)


def give_way_insertion(centre: Cell, prev_give_way: Cell, prev_stand_on: Cell, nxt_give_way: Cell) -> tuple[Cell, ...]:
    """Rules 15/16: walk anticlockwise from the give-way's ``v_{t-1}`` to the stand-on's
    ``v_{t-1}`` (passing astern); unless that is the give-way's ``v_{t+1}``, then go
    through the centre to ``v_{t+1}``.
    """
    walk = ring_walk(centre, prev_give_way, prev_stand_on)
    if walk[-1] == nxt_give_way:
        return walk
    return walk + (centre, nxt_give_way)


def splice(path: Path, t: int, insertion: tuple[Cell, ...]) -> Path:
    """``path`` with its cells at ``t-1, t, t+1`` replaced by ``insertion``."""
    return path[: t - 1] + tuple(insertion) + path[t + 2 :]
