"""Python's cycle collector, paused while a plan is computed.

A plan allocates millions of small tuples and lists (search nodes, index entries) beside a
large, long-lived index; every few hundred allocations the collector walks the young
objects, and now and then the whole heap, to find reference cycles the planner does not
make. Measured on 1000 vessels on 256 × 256 (random traffic): 5.2 s of process time with the
collector running, 4.0 s with it paused — the same plan. Reference counting still frees
everything the planner drops; the collector is switched back on (if it was on) when the
outermost plan returns or raises, in whatever thread.
"""

from __future__ import annotations

import gc
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["collector_paused"]

_lock = threading.Lock()
_depth = 0
_was_enabled = False


@contextmanager
def collector_paused() -> Iterator[None]:
    """Pause the cycle collector for the block; nested and concurrent blocks share one pause."""
    global _depth, _was_enabled
    with _lock:
        if _depth == 0:
            _was_enabled = gc.isenabled()
            gc.disable()
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0 and _was_enabled:
                gc.enable()
