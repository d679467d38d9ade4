"""A binary heap in three arrays, for phase 1's compiled A*: keys ``(f, g, n)`` compared as a tuple.

``heapq`` on the Python search's tuple entries pops in the order of the tuples; this pops in
the same order (every entry's ``n`` is unique, so the order is total and the two heaps agree
whatever their shapes). (The space-time search keeps its open list as a bucket queue instead:
``search_kernel._push``.)

Also the compiled loops' one way of growing an array that is full: :func:`grown` (1-d, doubled)
and :func:`grown_rows` (2-d, its first rows kept); and :func:`sorted_unique`, ``np.unique`` of
non-negative integers by radix sort. A large grown array is asked huge pages for before it is
written (:mod:`.huge_pages`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from comcore.planning.huge_pages import ask_huge

__all__ = ["before", "sift_up", "sift_down", "grown", "grown_rows", "sorted_unique"]


@njit(cache=True, inline="always")
def before(f1, g1, n1, f2, g2, n2):  # type: ignore[no-untyped-def]
    """Tuple order of ``(f, -g, node)``, as heapq compares the Python search's entries."""
    return f1 < f2 or (f1 == f2 and (g1 < g2 or (g1 == g2 and n1 < n2)))


@njit(cache=True)
def sift_up(hf, hg, hn, i, f, g, n):  # type: ignore[no-untyped-def]
    while i > 0:
        p = (i - 1) >> 1
        if not before(f, g, n, hf[p], hg[p], hn[p]):
            break
        hf[i], hg[i], hn[i] = hf[p], hg[p], hn[p]
        i = p
    hf[i], hg[i], hn[i] = f, g, n


@njit(cache=True)
def sift_down(hf, hg, hn, size, f, g, n):  # type: ignore[no-untyped-def]
    """Put ``(f, g, n)`` at the root of the heap of ``size`` entries and sift it down."""
    i = 0
    while True:
        c = 2 * i + 1
        if c >= size:
            break
        if c + 1 < size and before(hf[c + 1], hg[c + 1], hn[c + 1], hf[c], hg[c], hn[c]):
            c += 1
        if not before(hf[c], hg[c], hn[c], f, g, n):
            break
        hf[i], hg[i], hn[i] = hf[c], hg[c], hn[c]
        i = c
    hf[i], hg[i], hn[i] = f, g, n


@njit(cache=True)
def grown(a):  # type: ignore[no-untyped-def]
    out = np.empty(2 * a.shape[0], a.dtype)
    ask_huge(out)
    out[: a.shape[0]] = a
    return out


@njit(cache=True)
def grown_rows(a, n, need):  # type: ignore[no-untyped-def]
    """A 2-d array of at least ``need`` rows (twice ``a``'s at least) with ``a``'s first ``n`` rows."""
    out = np.empty((max(2 * a.shape[0], need), a.shape[1]), a.dtype)
    ask_huge(out)
    out[:n] = a[:n]
    return out


#: :func:`sorted_unique` sorts by digits of at most this many bits (a count table of 8 192 rows: 64 KB).
_DIGIT_BITS = 13


@njit(cache=True)
def sorted_unique(a):  # type: ignore[no-untyped-def]
    """``np.unique(a)`` of a 1-d array of non-negative integers: its values sorted, once each — by a
    least-significant-digit radix sort (as few passes as the largest value needs, each of equal
    digits), then one pass for the repeats. A last resort's closed set is millions of keys in hash
    order, and numba's quicksort of them was a sixth of a crowd's solve (transit 500 on 128 × 128
    without land, 15 % of its samples in the sort's partition); 3 million keys sort 4–5 times faster
    this way (docs/bench.md)."""
    n = a.shape[0]
    if n == 0:
        return a.copy()
    hi = a.max()
    bits = 1
    while (hi >> bits) > 0:
        bits += 1
    passes = (bits + _DIGIT_BITS - 1) // _DIGIT_BITS
    digit = (bits + passes - 1) // passes
    mask = (1 << digit) - 1
    src, dst = a.copy(), np.empty_like(a)
    count = np.empty(mask + 2, np.int64)
    for p in range(passes):
        shift = p * digit
        count[:] = 0
        for i in range(n):
            count[((src[i] >> shift) & mask) + 1] += 1
        for d in range(mask + 1):
            count[d + 1] += count[d]
        for i in range(n):
            d = (src[i] >> shift) & mask
            dst[count[d]] = src[i]
            count[d] += 1
        src, dst = dst, src
    m = 0
    for i in range(n):
        if m == 0 or src[i] != dst[m - 1]:
            dst[m] = src[i]
            m += 1
    return dst[:m].copy()
