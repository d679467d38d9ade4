"""The cell arrays of the paths the compiled searches make, kept beside them while a solve runs.

A compiled search (phase 1's A*, the space-time search) finds a path as arrays of cells and
hands it on as a tuple of cells, the planner's currency; the fleet arrays, the watch's first
look and the validator then need those cells as arrays again, and laying a tuple of tuples
out in numpy costs ~30 ns a cell of Python iteration: 7 % of a solve of 1000 vessels on
256 × 256 and 10–15 % of ten vessels on 64 × 64 or 128 × 128 (measured, docs/bench.md). So
while a solve runs (``with kept():``), a kernel notes each path it makes with its arrays
(:func:`note`), and :func:`xy_arrays` answers from the note when asked about that very
object.

The notes are keyed by the path's identity and checked with ``is`` (an entry holds its path,
so the id cannot be reused while it is there); the arrays are read, never written. They are
bounded (:data:`MOST_CELLS` cells, the oldest dropped first) and emptied when the outermost
solve returns, in whatever thread: a speed-up only — a path without a note is laid out as
before, to the same arrays.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import chain
from typing import Any

from comcore.model.conflict import Path
from comcore.planning.shared_block import SharedBlock

__all__ = ["kept", "note", "note_splice", "forget", "xy_arrays", "flat_arrays", "MOST_CELLS"]

#: The notes hold at most this many cells in all (a path counts its length): beyond, the oldest go.
MOST_CELLS = 1 << 21

#: A spliced plan of fewer cells than this is laid out whole rather than spliced from the arrays of
#: the plan before (measured: 16 cells 8.9 against 14.5 µs, 64 cells 17.1 against 14.9 µs).
SPLICED_FROM = 48

_notes: dict[int, tuple[Path, Any, Any]] = {}  # id(path) -> (path, xs, ys), oldest first
_cells = 0


def _emptied() -> None:
    global _cells
    _notes.clear()
    _cells = 0


#: Keep the notes of the paths made in the block (nested and concurrent blocks share them).
kept = SharedBlock(lambda: None, _emptied)
_lock = kept.lock  # (the notes are changed under the block's own lock)


def note(path: Path, xs: Any, ys: Any) -> None:
    """``xs, ys`` (contiguous int64 arrays, not to be written to) are ``path``'s cells: note them
    if a solve is under way (:func:`kept`)."""
    global _cells
    if not kept.depth:
        return
    with _lock:
        if not kept.depth:
            return
        old = _notes.pop(id(path), None)
        if old is not None:
            _cells -= len(old[0])
        _notes[id(path)] = (path, xs, ys)
        _cells += len(path)
        while _cells > MOST_CELLS and len(_notes) > 1:
            oldest = _notes.pop(next(iter(_notes)))
            _cells -= len(oldest[0])


def note_splice(before: Path, start: int, end: int, inserted: Path, after: Path) -> None:
    """``after`` is ``before[:start] + inserted + before[end:]``: note its arrays, made from
    ``before``'s, if those are noted (a plan the paper's manoeuvre changes is mostly a kernel's)."""
    found = _noted(before) if kept.depth else None
    if found is None or _noted(after) is not None:  # (a whole plan replaced: `after` is the kernel's)
        return
    if len(after) < SPLICED_FROM:
        note(after, *_laid_out((after,)))
        return
    import numpy as np

    (xs, ys), (ixs, iys) = found, xy_arrays(inserted)
    note(after, np.concatenate((xs[:start], ixs, xs[end:])), np.concatenate((ys[:start], iys, ys[end:])))


def forget(path: Path) -> None:
    """Drop ``path``'s note, if it has one: a plan replaced in the fleet is not read again."""
    global _cells
    if not kept.depth or id(path) not in _notes:
        return
    with _lock:
        entry = _notes.get(id(path))
        if entry is not None and entry[0] is path:
            del _notes[id(path)]
            _cells -= len(path)


def _noted(path: Path) -> tuple[Any, Any] | None:
    entry = _notes.get(id(path))
    return (entry[1], entry[2]) if entry is not None and entry[0] is path else None


def xy_arrays(path: Path) -> tuple[Any, Any]:
    """``(xs, ys)`` of a path as contiguous numpy int64 arrays: the noted ones, else laid out now
    (numpy imported here, not with comcore)."""
    found = _noted(path)
    if found is not None:
        return found
    if not path:  # (a search with no plan to resume asks for this one: made once)
        if not _EMPTY:
            _EMPTY.extend(_laid_out(((),)))
        return _EMPTY[0], _EMPTY[1]
    return _laid_out((path,))


_EMPTY: list = []  # type: ignore[type-arg]  # the empty path's arrays, once made (read, never written)


def _laid_out(paths: Sequence[Path]) -> tuple[Any, Any]:
    """``(xs, ys)`` of ``paths`` end to end, from the tuples (one pass of Python iteration)."""
    import numpy as np

    cells = np.fromiter(chain.from_iterable(chain.from_iterable(paths)), np.int64, 2 * sum(map(len, paths)))
    return cells[0::2].copy(), cells[1::2].copy()


def flat_arrays(paths: Sequence[Path]) -> tuple[Any, Any]:
    """``(xs, ys)`` of ``paths`` laid end to end: from the notes where most paths have one, else in
    one pass (a call per path costs more than it saves on short paths)."""
    import numpy as np

    found = [_noted(p) for p in paths]
    missing = sum(f is None for f in found)
    if missing * 2 > len(paths):
        return _laid_out(paths)
    pairs = [f if f is not None else xy_arrays(p) for f, p in zip(found, paths, strict=True)]
    if not pairs:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    return np.concatenate([xs for xs, _ in pairs]), np.concatenate([ys for _, ys in pairs])
