"""``random.Random.shuffle``, fast on long runs: the same permutation, the generator left where its own
shuffle leaves it.

The scene generators (:mod:`comcore.traffic`) draw every instance from one ``random.Random`` seeded
by the instance's name, so a scene is its random stream: the bench's rows, a campaign's families and
the frozen plans of the tests are all fixed by it. ``random_scene`` reshuffles every water cell after
each vessel (65 536 cells and 1000 vessels on 256 × 256: 30–90 s of CPython's shuffle loop). For such
runs :func:`shuffle` gives exactly ``rng.shuffle``'s answer faster: the Mersenne Twister's 32-bit words
are drawn by numpy's ``MT19937`` from the generator's own state (the same algorithm and the same
words), the Fisher–Yates loop of CPython's ``shuffle`` — for ``i`` from the last index down to 1, swap
``x[i]`` with ``x[j]``, ``j = randbelow(i + 1)``, where ``randbelow(n)`` takes the top
``n.bit_length()`` bits of a word until they are below ``n`` — runs compiled (numba, the ``fast``
extra), and the generator's state is then moved on by the words used. A property test holds it to
``rng.shuffle`` (lengths, states, lists and arrays), so a change of CPython's loop would show there.

Loading the compiled loops costs a process about half a second, so the fast way is taken only when
the loops run compiled already (:func:`comcore.planning.compiled.on`) or the caller's run of shuffles
is long enough to win that back (``work``); otherwise, and without numba (or with
``COMCORE_PURE_PYTHON=1``), ``rng.shuffle`` itself.
"""

from __future__ import annotations

import random
from typing import Any

from comcore.planning import compiled

__all__ = ["shuffle", "COMPILED_FROM"]

#: A run of shuffles moving at least this many items in all (CPython's loop: ~0.6 µs an item, so
#: about a second) takes the compiled loop even before the loops are loaded.
COMPILED_FROM = 2_000_000
#: Shorter lists than this always take ``rng.shuffle`` (the words and the state cost ~0.1 ms).
_SHORTEST = 512


def shuffle(rng: random.Random, x: Any, *, work: int = 0) -> None:
    """``rng.shuffle(x)`` for a list or a one-dimensional numpy array ``x``, in place; ``work``: the
    items the caller's whole run of shuffles will move (see the module docstring)."""
    n = len(x)
    if (
        type(rng) is not random.Random  # (a subclass may draw otherwise)
        or n < _SHORTEST
        or not compiled.ENABLED
        or not (compiled.on() or work >= COMPILED_FROM)
    ):
        rng.shuffle(x)
        return
    import numpy as np

    order = _permutation(rng, n)
    if isinstance(x, np.ndarray):
        x[:] = x[order]
    else:
        x[:] = [x[j] for j in order.tolist()]


def _first_words(n: int) -> int:
    """The words drawn for a shuffle of ``n`` at first (doubled while too few): ``randbelow(m)`` takes
    a word with a chance of ``m / 2**m.bit_length()``, over one half, so a shuffle takes about 1.4 n
    words on the average, and 1.5 n plus a margin are almost always enough."""
    return n + n // 2 + 1024


def _permutation(rng: random.Random, n: int) -> Any:
    """The order ``rng.shuffle`` would put ``n`` items in (``range(n)`` shuffled), and ``rng`` moved on
    as that shuffle moves it."""
    import numpy as np

    from comcore import shuffle_kernel

    version, words, gauss = rng.getstate()
    state = {"bit_generator": "MT19937", "state": {"key": np.array(words[:-1], np.uint32), "pos": words[-1]}}
    bits = np.random.MT19937()
    want = _first_words(n)
    for _ in range(64):  # (each round doubles the words: bounded)
        bits.state = state
        order = np.arange(n, dtype=np.int64)
        used = shuffle_kernel.fisher_yates(order, bits.random_raw(want).view(np.int64))  # (words below 2**32)
        if used >= 0:
            break
        want *= 2
    else:  # pragma: no cover - would take 2**64 times the words
        raise RuntimeError("shuffle: ran out of words")
    bits.state = state
    bits.random_raw(used, output=False)  # (the state after exactly the words the shuffle took)
    after = bits.state["state"]
    rng.setstate((version, (*after["key"].tolist(), int(after["pos"])), gauss))
    return order
