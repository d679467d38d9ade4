""":func:`comcore.planning.moorings.shut_in`, compiled, on the fleet arrays (:mod:`.fleet_arrays`).

The same walk as the reference: the moorings' closing steps from each vessel's row (her last
cell at her last step, ``ends``), then breadth first from the start, each cell seen once, at her
earliest step. Only built when numba is installed (the ``fast`` extra).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from comcore.model.geometry import DELTAS

__all__ = ["shut_in"]

_OPEN = np.iinfo(np.int32).max  # (a cell no mooring closes)
_DX, _DY = tuple(dx for dx, _ in DELTAS), tuple(dy for _, dy in DELTAS)


@njit(cache=True)
def shut_in(water, xs, ys, ends, me, sx, sy, t0, gx, gy):  # type: ignore[no-untyped-def]
    """Whether the vessel of rank ``me`` (-1: none of them) cannot reach ``(gx, gy)`` from
    ``(sx, sy)`` at step ``t0`` past the moorings of the others (rows ``xs, ys`` to step ``ends``;
    -1: not in the fleet) on ``water`` (booleans ``[x, y]``)."""
    if sx == gx and sy == gy:
        return False
    width, height = water.shape
    close = np.full(width * height, _OPEN, np.int32)
    for r in range(ends.shape[0]):
        e = ends[r]
        if r == me or e < 0:
            continue
        x, y = xs[r, e], ys[r, e]
        if 0 <= x < width and 0 <= y < height and e < close[y * width + x]:
            close[y * width + x] = e
    seen = np.zeros(width * height, np.bool_)
    queue = np.empty(width * height, np.int64)  # cell numbers, with their steps beside
    steps = np.empty(width * height, np.int64)
    seen[sy * width + sx] = True
    queue[0], steps[0] = sy * width + sx, t0
    head, tail = 0, 1
    while head < tail:  # (each cell is queued once at most)
        k, t = queue[head], steps[head] + 1
        head += 1
        x, y = k % width, k // width
        for d in range(4):
            nx, ny = x + _DX[d], y + _DY[d]
            if nx < 0 or ny < 0 or nx >= width or ny >= height or not water[nx, ny]:
                continue
            n = ny * width + nx
            if seen[n]:
                continue
            seen[n] = True  # (first seen at her earliest step: if it is closed then, it stays closed)
            if t >= close[n]:
                continue
            if nx == gx and ny == gy:
                return False
            queue[tail], steps[tail] = n, t
            tail += 1
    return True
