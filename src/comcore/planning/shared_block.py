"""A block that nested and concurrent callers share: the first one in starts it, the last one out ends it.

``solve`` runs in two such blocks (:mod:`.collector`: Python's cycle collector paused;
:mod:`.path_arrays`: the kernels' path arrays kept), and a solve may run inside another's
(prioritised planning, the bench, a campaign's threads): only the outermost entry and exit count.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

__all__ = ["SharedBlock"]


class SharedBlock:
    """``start()`` when the first caller enters, ``end()`` when the last one leaves (under ``lock``,
    which the owner may also take for its own state)."""

    def __init__(self, start: Callable[[], None], end: Callable[[], None]) -> None:
        self._start, self._end = start, end
        self.lock = threading.Lock()
        self.depth = 0  # callers inside now

    @contextmanager
    def __call__(self) -> Iterator[None]:
        with self.lock:
            if self.depth == 0:
                self._start()
            self.depth += 1
        try:
            yield
        finally:
            with self.lock:
                self.depth -= 1
                if self.depth == 0:
                    self._end()
