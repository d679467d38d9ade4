"""CPython's shuffle loop compiled, reading the generator's 32-bit words from an array (:mod:`.shuffling`).

Only built when numba is installed (the ``fast`` extra).
"""

from __future__ import annotations

from numba import njit

__all__ = ["fisher_yates"]


@njit(cache=True)
def fisher_yates(order, words):  # type: ignore[no-untyped-def]
    """Shuffle ``order`` in place as ``random.Random.shuffle`` does, its draws read from ``words``
    (what ``getrandbits(32)`` would give, in turn): for ``i`` from the last index down to 1,
    ``j = randbelow(i + 1)`` — the top ``k`` bits of the next word, ``k`` the bit length of
    ``i + 1``, until they are below ``i + 1`` — and ``order[i]`` swapped with ``order[j]``. Returns
    the words used, or -1 if ``words`` ran out first (``order`` then partly shuffled)."""
    p = 0
    total = words.shape[0]
    k = 0
    while (order.shape[0] >> k) > 0:  # (the bit length of the first i + 1, the length)
        k += 1
    for i in range(order.shape[0] - 1, 0, -1):
        n = i + 1
        while (n >> (k - 1)) == 0:  # (n >= 2: k stays at least 2)
            k -= 1
        while True:
            if p >= total:
                return -1
            j = words[p] >> (32 - k)
            p += 1
            if j < n:
                break
        order[i], order[j] = order[j], order[i]
    return p
