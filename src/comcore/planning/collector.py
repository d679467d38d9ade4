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

from comcore.planning.shared_block import SharedBlock

__all__ = ["collector_paused"]

_was_enabled = False


def _pause() -> None:
    global _was_enabled
    _was_enabled = gc.isenabled()
    gc.disable()


def _resume() -> None:
    if _was_enabled:
        gc.enable()


#: Pause the cycle collector for the block; nested and concurrent blocks share one pause.
collector_paused = SharedBlock(_pause, _resume)
