"""The workspace: a ``width`` × ``height`` grid of square cells, some blocked (land)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from comcore.model.geometry import Cell

__all__ = ["Grid", "MAX_SIDE", "cell_size_problem"]

#: Largest grid side accepted, in cells. 4096 × 4096 cells of 10 m is a 41 km square,
#: far beyond a harbour; the bound keeps per-cell tables (A*, plots) in memory.
MAX_SIDE = 4096


def cell_size_problem(size: object) -> str | None:
    """Why ``size`` cannot be a cell's side in metres (it must be a positive, finite number), or
    ``None``: the one rule every reader of a cell size (scenario files, campaign specs, the AIS
    command) applies.

    >>> cell_size_problem(10), cell_size_problem(float("inf"))
    (None, 'must be a positive number of metres, not inf')
    """
    if isinstance(size, bool) or not isinstance(size, (int, float)) or not math.isfinite(size) or size <= 0:
        return f"must be a positive number of metres, not {size!r}"
    return None


@dataclass(frozen=True)
class Grid:
    """A north-up grid; ``(0, 0)`` is the south-west cell (SPEC §1).

    >>> g = Grid(7, 7, obstacles=frozenset({(3, 4)}))
    >>> g.is_water((3, 3)), g.is_water((3, 4)), g.is_water((7, 0))
    (True, False, False)
    >>> g.centre_m((0, 0))
    (5.0, 5.0)
    """

    width: int
    height: int
    cell_size: float = 10.0
    obstacles: frozenset[Cell] = field(default_factory=frozenset)

    def contains(self, cell: Cell) -> bool:
        """Whether ``cell`` lies on the grid (land or water)."""
        x, y = cell
        return 0 <= x < self.width and 0 <= y < self.height

    def is_water(self, cell: Cell) -> bool:
        """Whether ``cell`` is on the grid and not blocked."""
        return self.contains(cell) and cell not in self.obstacles

    def centre_m(self, cell: Cell) -> tuple[float, float]:
        """The cell centre in metres east and north of the grid's south-west corner."""
        return ((cell[0] + 0.5) * self.cell_size, (cell[1] + 0.5) * self.cell_size)
