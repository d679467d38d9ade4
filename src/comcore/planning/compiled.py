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
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

__all__ = ["AVAILABLE", "ENABLED", "on", "within"]

#: numba is installed.
AVAILABLE = importlib.util.find_spec("numba") is not None
#: The compiled loops are used (read at each use: tests switch it).
ENABLED = AVAILABLE and os.environ.get("COMCORE_PURE_PYTHON", "") != "1"

_WANTED: ContextVar[bool] = ContextVar("comcore_compiled", default=True)


def on() -> bool:
    """Whether the loops run compiled here: :data:`ENABLED`, unless :func:`within` says not."""
    return ENABLED and _WANTED.get()


@contextmanager
def within(wanted: bool) -> Iterator[None]:
    """Run the block compiled only if ``wanted`` (and :data:`ENABLED`); per thread and task."""
    token = _WANTED.set(wanted)
    try:
        yield
    finally:
        _WANTED.reset(token)
