"""Whether the planner's hot loops run compiled.

With numba installed (the ``fast`` extra) the space-time search, the scans of the fleet
index and the watch's in-range scan run compiled (:mod:`.search_kernel`, reading the plans
from the flat arrays of :mod:`.fleet_arrays`); the fleet index then keeps no dictionary
tables of its own unless a Python reader asks for them. The compiled loops are the Python
ones written a second time — the same answers, held equal by tests — so this switch changes
speed only. The environment variable ``COMCORE_PURE_PYTHON=1`` switches it off; numba is
imported on the first compiled call, not with comcore. A caller may also run a block in
Python (:func:`within`): ``solve`` does so for the solution list of a two-vessel fleet,
where setting up the arrays costs more than it saves.

Loading the loops costs a process about half a second (numba's import, then each loop's
machine code from its cache; after installing, the first load compiles them: about 15 s).
A one-off solve of a small fleet — ``comcore solve`` on a ten-vessel scene, a new process
each time — would pay that for a few milliseconds saved, so ``solve`` runs compiled only
once they are loaded or when the fleet is large enough to win the load back in one solve
(:func:`consider`, :data:`ONE_OFF_FROM`); a process that will solve many scenes (the bench, a
campaign's workers, the tests) says so with :func:`prefer`. Once wanted, every loop of the
process runs compiled (phase 1's A* in the scene generators too), small fleets included.
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from functools import cache
from types import SimpleNamespace

__all__ = ["AVAILABLE", "ENABLED", "ONE_OFF_FROM", "on", "consider", "prefer", "within", "loops"]

#: numba is installed.
AVAILABLE = importlib.util.find_spec("numba") is not None
#: The compiled loops are used (read at each use: tests switch it).
ENABLED = AVAILABLE and os.environ.get("COMCORE_PURE_PYTHON", "") != "1"

_WANTED: ContextVar[bool] = ContextVar("comcore_compiled", default=True)

#: Fleets of this many vessels or more are solved compiled even before the loops are loaded: one
#: such solve wins their loading back (measured, docs/bench.md: 100 vessels on 32 × 32, 0.40 s in
#: Python against 0.12 s compiled plus 0.5 s of loading; 500 on 256 × 256, 6.3 s against 1.7 s).
ONE_OFF_FROM = 200
_loaded = False  # the loops are wanted in this process: a large solve, or prefer()


def on() -> bool:
    """Whether the loops run compiled here: :data:`ENABLED`, once they are wanted in this process
    (:func:`consider`, :func:`prefer`), unless :func:`within` says not."""
    return ENABLED and _loaded and _WANTED.get()


@contextmanager
def within(wanted: bool) -> Iterator[None]:
    """Run the block compiled only if ``wanted`` (and :data:`ENABLED`); per thread and task."""
    token = _WANTED.set(wanted)
    try:
        yield
    finally:
        _WANTED.reset(token)


def consider(vessels: int) -> None:
    """Before a solve of ``vessels`` vessels: from a fleet of :data:`ONE_OFF_FROM` vessels on, the
    loops are wanted (loaded by this solve) — and then for every later solve of the process."""
    global _loaded
    if vessels >= ONE_OFF_FROM:
        _loaded = True


def prefer(wanted: bool = True) -> None:
    """Run the loops compiled from now on in this process (when :data:`ENABLED`), small fleets too:
    for a process that will solve many scenes, where loading the loops once is soon won back."""
    global _loaded
    _loaded = wanted


@cache
def loops() -> SimpleNamespace:
    """The compiled loops' modules, imported on the first call (numba with them), then kept: a
    function-level ``from comcore.planning import search_kernel`` costs 0.6–2 µs at every call, and
    the hot callers run it tens of times a small solve (the paper's ten vessels: ~2 %)."""
    import numpy as np

    from comcore.planning import (
        astar_kernel,
        fleet_arrays,
        look_kernel,
        moorings_kernel,
        quick_checks,
        quick_kernel,
        search_kernel,
    )

    return SimpleNamespace(
        np=np,
        astar_kernel=astar_kernel,
        fleet_arrays=fleet_arrays,
        look_kernel=look_kernel,
        moorings_kernel=moorings_kernel,
        quick_checks=quick_checks,
        quick_kernel=quick_kernel,
        search_kernel=search_kernel,
    )
