"""Conflicts between two vessels' plans: the same cell at one step, or a swap."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from comcore.model.geometry import Cell

__all__ = ["Conflict", "ConflictKind", "Path"]

#: A vessel's plan: ``path[t]`` is the cell it occupies at step ``t`` (SPEC §1).
Path = tuple[Cell, ...]


class ConflictKind(StrEnum):
    """How two plans collide."""

    VERTEX = "vertex"  # both in one cell at one step
    SWAP = "swap"  # they exchange adjacent cells between two steps (hulls pass through)
    CLOSE_QUARTERS = "close-quarters"  # no contact, but the close-quarters rules are broken


@dataclass(frozen=True, order=True)
class Conflict:
    """``(a_i, a_j, v, t, kind)`` of the paper, with the ids in sorted order.

    A vertex conflict has both vessels in ``cell`` at step ``time``. A swap conflict
    has ``vessels[0]`` in ``cell`` and ``vessels[1]`` in ``other_cell`` at step
    ``time`` and the two exchanged at ``time + 1``. ``key`` orders conflicts in
    time: a swap between ``t`` and ``t+1`` comes after the vertex conflicts at ``t``
    and before those at ``t+1``.
    """

    key: tuple[int, Cell, str, str]
    kind: ConflictKind
    time: int
    cell: Cell
    vessels: tuple[str, str]
    other_cell: Cell | None = None
    note: str = ""

    @classmethod
    def vertex(cls, time: int, cell: Cell, a: str, b: str) -> Conflict:
        """A vertex conflict of vessels ``a`` and ``b`` in ``cell`` at ``time``."""
        i, j = sorted((a, b))
        return cls((2 * time, cell, i, j), ConflictKind.VERTEX, time, cell, (i, j))

    @classmethod
    def swap(cls, time: int, a: str, a_cell: Cell, b: str, b_cell: Cell) -> Conflict:
        """``a`` in ``a_cell`` and ``b`` in ``b_cell`` at ``time``, exchanged at ``time+1``."""
        if b < a:
            a, a_cell, b, b_cell = b, b_cell, a, a_cell
        return cls((2 * time + 1, a_cell, a, b), ConflictKind.SWAP, time, a_cell, (a, b), b_cell)

    @classmethod
    def close_quarters(cls, time: int, cell: Cell, a: str, b: str, note: str) -> Conflict:
        """A close-quarters breach of ``a`` and ``b`` at ``time``, described by ``note``."""
        i, j = sorted((a, b))
        return cls((2 * time, cell, i, j), ConflictKind.CLOSE_QUARTERS, time, cell, (i, j), None, note)

    def describe(self) -> str:
        """One line in words."""
        if self.note:
            return self.note
        i, j = self.vessels
        if self.kind is ConflictKind.SWAP:
            return (
                f"{i} and {j} swap cells {list(self.cell)} and {list(self.other_cell or ())} "
                f"between steps {self.time} and {self.time + 1}"
            )
        return f"{i} and {j} both in cell {list(self.cell)} at step {self.time}"
