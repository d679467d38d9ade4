"""Cells and headings on the grid (SPEC §1).

A cell is an ``(x, y)`` tuple of ints: ``x`` grows east, ``y`` grows north and
``(0, 0)`` is the south-west cell. Headings are the four compass points,
numbered clockwise from north like marine bearings.

>>> Heading.E.degrees
90
>>> Heading.N.starboard, Heading.N.port
(<Heading.E: 1>, <Heading.W: 3>)
>>> step((2, 3), Heading.S)
(2, 2)
>>> Heading.between((2, 3), (3, 3))
<Heading.E: 1>
"""

from __future__ import annotations

from enum import IntEnum

__all__ = ["Cell", "Heading", "step", "manhattan", "chebyshev", "DELTAS", "HEADING_OF_DELTA"]

Cell = tuple[int, int]

#: (dx, dy) of one move for each heading, indexed by ``Heading`` value.
DELTAS: tuple[Cell, ...] = ((0, 1), (1, 0), (0, -1), (-1, 0))
#: The heading (0..3, as :class:`Heading`) of each one-cell move ``(dx, dy)``.
HEADING_OF_DELTA: dict[Cell, int] = {d: i for i, d in enumerate(DELTAS)}


class Heading(IntEnum):
    """A compass heading; the value counts quarter turns clockwise from north."""

    N = 0
    E = 1
    S = 2
    W = 3

    @property
    def degrees(self) -> int:
        """Degrees clockwise from north (N=0, E=90, S=180, W=270)."""
        return 90 * self.value

    @property
    def delta(self) -> Cell:
        """The (dx, dy) of one cell moved on this heading."""
        return DELTAS[self.value]

    @property
    def starboard(self) -> Heading:
        """The heading after a 90° turn to starboard (clockwise)."""
        return Heading((self.value + 1) % 4)

    @property
    def port(self) -> Heading:
        """The heading after a 90° turn to port (anticlockwise)."""
        return Heading((self.value + 3) % 4)

    @property
    def reciprocal(self) -> Heading:
        """The opposite heading."""
        return Heading((self.value + 2) % 4)

    @classmethod
    def nearest(cls, degrees: float) -> Heading:
        """The compass point nearest a bearing in degrees clockwise from north (45° rounds to even).

        >>> Heading.nearest(44.0), Heading.nearest(350.0)
        (<Heading.N: 0>, <Heading.N: 0>)
        """
        return cls(round(degrees / 90.0) % 4)

    @classmethod
    def between(cls, a: Cell, b: Cell) -> Heading:
        """The heading of the move from cell ``a`` to the 4-neighbour ``b``.

        Raises ``ValueError`` when ``b`` is not a 4-neighbour of ``a``.
        """
        try:
            return cls(HEADING_OF_DELTA[(b[0] - a[0], b[1] - a[1])])
        except KeyError:
            raise ValueError(f"{b} is not a 4-neighbour of {a}") from None


def step(cell: Cell, heading: Heading) -> Cell:
    """The cell one move from ``cell`` on ``heading``."""
    dx, dy = DELTAS[heading]
    return (cell[0] + dx, cell[1] + dy)


def manhattan(a: Cell, b: Cell) -> int:
    """The 4-connected distance between two cells."""
    return abs(a[0] - b[0]) + abs(a[1] - b[1])


def chebyshev(a: Cell, b: Cell) -> int:
    """The 8-connected (king's move) distance between two cells."""
    return max(abs(a[0] - b[0]), abs(a[1] - b[1]))
