"""COLREGs on the collision grid: classify a conflict and label the vessels (SPEC §2).

The collision grid is the 3×3 block around the conflict cell ``v``. Its eight
outer cells are numbered **anticlockwise starting east**::

    3 NW   2 N   1 NE
    4 W     v    0 E
    5 SW   6 S   7 SE

The count from vessel *i* to vessel *j* is the number of anticlockwise steps along
that ring from ``v_{i,t-1}`` to ``v_{j,t-1}``:

========  =========  ========  ========
count     situation  i         j
========  =========  ========  ========
4         head-on    —         —
2         crossing   give-way  stand-on
6         crossing   stand-on  give-way
========  =========  ========  ========

With count 2, *j* comes from two steps anticlockwise of *i*: on *i*'s starboard
side, so *i* keeps out of the way (Rule 15).

>>> ring_count((3, 3), (2, 3), (3, 2))   # red from the west, blue from the south
2
>>> classify("red", (2, 3), "blue", (3, 2), (3, 3))
Situation(type='crossing', give_way='red', stand_on='blue')
"""

from __future__ import annotations

from dataclasses import dataclass

from comcore.model.geometry import Cell

__all__ = ["RING", "Situation", "classify", "ring_count", "ring_index", "ring_cell"]

#: The collision grid's outer cells as offsets from the centre, anticlockwise from east.
RING: tuple[Cell, ...] = ((1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1))
_RING_INDEX = {d: i for i, d in enumerate(RING)}

HEAD_ON = "head-on"
CROSSING = "crossing"


@dataclass(frozen=True)
class Situation:
    """A classified encounter; roles are ``None`` in a head-on."""

    type: str
    give_way: str | None = None
    stand_on: str | None = None


def ring_index(centre: Cell, cell: Cell) -> int:
    """Position of ``cell`` on the ring around ``centre`` (``ValueError`` if not on it)."""
    try:
        return _RING_INDEX[(cell[0] - centre[0], cell[1] - centre[1])]
    except KeyError:
        raise ValueError(f"{cell} is not on the collision grid around {centre}") from None


def ring_cell(centre: Cell, index: int) -> Cell:
    """The ring cell at ``index`` (taken modulo 8) around ``centre``."""
    dx, dy = RING[index % 8]
    return (centre[0] + dx, centre[1] + dy)


def ring_count(centre: Cell, a: Cell, b: Cell) -> int:
    """Anticlockwise steps along the ring from ``a`` to ``b``."""
    return (ring_index(centre, b) - ring_index(centre, a)) % 8


def classify(i: str, prev_i: Cell, j: str, prev_j: Cell, centre: Cell) -> Situation | None:
    """The situation of vessels ``i`` and ``j`` arriving at ``centre`` from ``prev_i``
    and ``prev_j`` (edge cells of the collision grid); ``None`` when the count is not
    one of the table's (the two come from the same cell).
    """
    count = ring_count(centre, prev_i, prev_j)
    if count == 4:
        return Situation(HEAD_ON)
    if count == 2:
        return Situation(CROSSING, give_way=i, stand_on=j)
    if count == 6:
        return Situation(CROSSING, give_way=j, stand_on=i)
    return None
