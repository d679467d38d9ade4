"""Timing a run the way the bench does, for comcore and the peers alike."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

__all__ = ["best_of", "SHORT_S", "REPEATS_WITHIN_S"]

T = TypeVar("T")

_clock = time.perf_counter
#: A run under this many seconds is repeated up to 20 times, within a second in all ...
SHORT_S = 0.5
#: ... and any run up to 3 times while the runs so far and one more fit in this many seconds.
REPEATS_WITHIN_S = 15.0


def best_of(run: Callable[[], T], *, ok: Callable[[T], bool] = lambda _: True) -> tuple[float, T]:
    """The best wall time of ``run()`` and its result, over a few runs: the first run in a fresh
    process is cold, and on a shared machine a single timing is off by ±20 %. Short runs are
    repeated up to 20 times (a second in all), longer ones up to 3 times within
    :data:`REPEATS_WITHIN_S`; a run whose result is not ``ok`` (a peer that failed) is not
    repeated. comcore and the peers are timed by this same rule."""
    t0 = _clock()
    out = run()
    best = spent = _clock() - t0
    runs = 1
    while (
        ok(out) and runs < 20 and ((best < SHORT_S and spent < 1.0) or (runs < 3 and spent + best <= REPEATS_WITHIN_S))
    ):
        t0 = _clock()
        again = run()
        took = _clock() - t0
        spent, runs = spent + took, runs + 1
        if took < best and ok(again):
            best, out = took, again
    return best, out
