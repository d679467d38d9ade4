"""The space-time search of :mod:`.spacetime`, compiled (numba): the same search, move for move.

:meth:`SpaceTimePlanner.plan <comcore.planning.spacetime.SpaceTimePlanner.plan>` prepares a
search (the prefix, its course and open episodes, the goal's last visit) and runs this
kernel when numba is installed (the ``fast`` extra), else its own loop. The two are one
algorithm written twice: the same states (cell, course, step, open episodes), the same
order (``g + WEIGHT × h``, the deeper first, then the order of creation), the same lazy
judging of strict moves, the same resuming of the old plan, the same budget counted in the
same expansions — so the plans are identical, which ``tests/planning/test_search_kernel.py``
holds on random traffic against the Python loop. Python reads the fleet from
:class:`~comcore.planning.fleet_arrays.FleetArrays`; episodes are 4 integers (the other
vessel's rank, the code, the two entry courses) in a pool, and the closed set keeps, for each
(cell, course, step), the chain of the nodes closed there, whose episodes a new one is
compared with (:func:`_dominates`).

The close-quarters step rule here is :func:`~comcore.planning.close_quarters.step_violations`,
counted; the same tests hold the two equal on every case of the small grid.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from comcore.planning.array_heap import grown, grown_rows, sorted_unique
from comcore.planning.borrowed import borrowed
from comcore.planning.fleet_arrays import zone_of
from comcore.planning.huge_pages import ask_huge
from comcore.planning.prefetch import prefetch

__all__ = ["search", "search_reading", "breaches_from", "no_scratch", "violations"]

_HEAD_ON, _A_GIVES_WAY, _B_GIVES_WAY, _NOT_JUDGED = 0, 1, 2, 3
_FREE, _HOLD = 4, 5
_DX = (0, 1, 0, -1)  # DELTAS: N, E, S, W
_DY = (1, 0, -1, 0)
_CODE_OF_TURN = (3, 2, 0, 1)  # close_quarters.CODE_OF_TURN
_CQ = 2  # close_quarters.CQ_RANGE
_GONE = -(1 << 30)  # the cell of a vessel that has left (no cell is that far west or south)
FOUND_GOAL, FOUND_RESUME = 1, 2


#: The breaches at one step, as bits: Rule 14 (starboard to starboard), Rule 15 (ahead of the
#: stand-on), Rule 17 (the stand-on off her course and speed) — step_violations' order.
STARBOARD, AHEAD, OFF = 1, 2, 4


@njit(cache=True, inline="always")
def violation_bits(code, ha0, hb0, first, ax, ay, apx, apy, bx, by, bpx, bpy):  # type: ignore[no-untyped-def]
    """:func:`step_violations` as bits (``first``: the episode's entry step, no previous cells)."""
    if code == _HEAD_ON:
        ux, uy = _DX[ha0], _DY[ha0]
        dx, dy = bx - ax, by - ay
        s, c = dx * ux + dy * uy, dy * ux - dx * uy
        if first:
            return STARBOARD if s == 0 and c <= 0 else 0
        px, py = bpx - apx, bpy - apy
        sp, cp = px * ux + py * uy, py * ux - px * uy
        return STARBOARD if sp > 0 and s <= 0 and (c <= 0 or (s < 0 and cp <= 0)) else 0
    if code == _A_GIVES_WAY or code == _B_GIVES_WAY:
        if code == _A_GIVES_WAY:
            gx, gy, sx, sy, spx, spy, hs0 = ax, ay, bx, by, bpx, bpy, hb0
        else:
            gx, gy, sx, sy, spx, spy, hs0 = bx, by, ax, ay, apx, apy, ha0
        ux, uy = _DX[hs0], _DY[hs0]
        dx, dy = gx - sx, gy - sy
        bits = AHEAD if dx * uy - dy * ux == 0 and dx * ux + dy * uy > 0 else 0
        if not first and (sx - spx != ux or sy - spy != uy):
            bits |= OFF
        return bits
    return 0


@njit(cache=True, inline="always")
def violations(code, ha0, hb0, first, ax, ay, apx, apy, bx, by, bpx, bpy):  # type: ignore[no-untyped-def]
    """The number of breaches :func:`step_violations` returns."""
    bits = violation_bits(code, ha0, hb0, first, ax, ay, apx, apy, bx, by, bpx, bpy)
    return (bits & 1) + ((bits >> 1) & 1) + ((bits >> 2) & 1)


@njit(cache=True, inline="always")
def _cell_at(xs, ys, ends, stay, r, t):  # type: ignore[no-untyped-def]
    """Vessel ``r``'s cell at step ``t`` (Track.cell), ``(_GONE, _GONE)`` once she has left."""
    end = ends[r]
    if t <= end:
        return xs[r, t], ys[r, t]
    if stay:
        return xs[r, end], ys[r, end]
    return _GONE, _GONE


@njit(cache=True, inline="always")
def heading_of(dx, dy):  # type: ignore[no-untyped-def]
    """The heading of a move by ``(dx, dy)`` to a 4-neighbour (N 0, E 1, S 2, W 3; ``HEADING_OF_DELTA``)."""
    return 0 if dy == 1 else (1 if dx == 1 else (2 if dy == -1 else 3))


@njit(cache=True, inline="always")
def _at(xs, ys, end, stay, t):  # type: ignore[no-untyped-def]
    """:func:`_cell_at` for one plan's own arrays (a row of the fleet's would be a slice per call in
    the search's hot path, so the rule is written for both)."""
    if t <= end:
        return xs[t], ys[t]
    if stay:
        return xs[end], ys[end]
    return _GONE, _GONE


@njit(cache=True, inline="always")
def _occupied(fleet, sizes, stay, me, x, y, t):  # type: ignore[no-untyped-def]
    """Whether a vessel other than ``me`` is in ``(x, y)`` at step ``t``."""
    return _there(fleet, sizes, stay, me, x, y, t, False, 0, 0)


@njit(cache=True, inline="always")
def _swapping(fleet, sizes, stay, me, x, y, nx, ny, t):  # type: ignore[no-untyped-def]
    """Whether a vessel other than ``me`` moves from ``(nx, ny)`` to ``(x, y)`` between ``t`` and ``t + 1``."""
    return _there(fleet, sizes, stay, me, nx, ny, t, True, x, y)


@njit(cache=True, inline="always")
def _there(fleet, sizes, stay, me, x, y, t, then, tx, ty):  # type: ignore[no-untyped-def]
    """Whether a vessel other than ``me`` is in ``(x, y)`` at step ``t`` — and, with ``then``, in
    ``(tx, ty)`` at ``t + 1``. ``(x, y)`` is a cell of the arrays' box (the grid's are: no check
    here, it would cost a tenth of the search)."""
    xs, ys, courses, ends, nxt, head, entry_xs, entry_ys = fleet
    cap, horizon = sizes[2], sizes[3]
    tt = t if t < horizon else horizon
    mine = me * cap  # her entries: mine .. mine + cap - 1 (an entry's cell is at its number: no division)
    e = head[zone_of(sizes, x, y, tt)]
    while e >= 0:
        if entry_xs[e] == x and entry_ys[e] == y and (e < mine or e >= mine + cap):
            if not then:
                return True
            ax, ay = _cell_at(xs, ys, ends, stay, e // cap, t + 1)
            if ax == tx and ay == ty:
                return True
        e = nxt[e]
    return False


@njit(cache=True, inline="always")
def _near(fleet, sizes, me, x, y, t, out):  # type: ignore[no-untyped-def]
    """The vessels within close-quarters range of ``(x, y)`` at ``t`` into ``out`` (room for the whole
    fleet), in rank order; how many."""
    nxt, head, entry_xs, entry_ys = fleet[4], fleet[5], fleet[6], fleet[7]
    zones, zones_x, cap, horizon, x0, y0, shift = sizes
    tt = t if t < horizon else horizon
    mine = me * cap  # her entries (see _there)
    n = 0
    zones_y = zones // zones_x
    for zy in range(max(0, (y - y0 - _CQ) >> shift), min(zones_y - 1, (y - y0 + _CQ) >> shift) + 1):
        for zx in range(max(0, (x - x0 - _CQ) >> shift), min(zones_x - 1, (x - x0 + _CQ) >> shift) + 1):
            e = head[tt * zones + zy * zones_x + zx]
            while e >= 0:
                if -_CQ <= entry_xs[e] - x <= _CQ and -_CQ <= entry_ys[e] - y <= _CQ and (e < mine or e >= mine + cap):
                    out[n] = e // cap
                    n += 1
                e = nxt[e]
    for i in range(1, n):  # insertion sort: a handful
        v = out[i]
        j = i - 1
        while j >= 0 and out[j] > v:
            out[j + 1] = out[j]
            j -= 1
        out[j + 1] = v
    return n


@njit(cache=True, inline="always")
def _step(fleet, sizes, me, pool, top, e0, n_eps, x, y, h, nx, ny, t, near):  # type: ignore[no-untyped-def]
    """SpaceTimePlanner._step: the episodes open after moving ``(x, y) -> (nx, ny)`` on course ``h`` at
    step ``t`` (those at ``pool[e0 : e0 + n_eps]`` open before), written at ``pool[top:]`` (room for
    the whole fleet there: :func:`_room`). Returns ``(how many, breaches)``."""
    m = _near(fleet, sizes, me, nx, ny, t, near)
    return _merged(fleet, pool, top, e0, n_eps, x, y, h, nx, ny, t, near, 0, m)


@njit(cache=True, inline="always")
def _near_memo(fleet, sizes, me, x, y, t, near, memo, n_memo, store, store_top, width, height):  # type: ignore[no-untyped-def]
    """:func:`_near` remembered for the search: ``(offset, how many, n_memo, store_top)``, the vessels
    within range of ``(x, y)`` at ``t`` being ``store[offset : offset + how many]`` (then the memo's
    rows and the store's length). A search asks again and again about the same cell and step (other
    courses, other parents: two calls in three on 100 vessels on 32 × 32, counted in the Python
    search, which remembers them too), and the answer depends on nothing else: ``memo`` maps the
    cell and step (the horizon's for later steps, as the walk reads them) to where the answer is in
    ``store`` (room for the whole fleet after ``store_top``: :func:`_expand` sees to it)."""
    horizon = sizes[3]
    tt = t if t < horizon else horizon
    key = (tt * height + y) * width + x
    row = _slot(memo, key)
    value = memo[row, 1]
    if value >= 0:
        return value >> _COUNT_BITS, value & _COUNT_MASK, n_memo, store_top
    m = _near(fleet, sizes, me, x, y, t, near)
    for j in range(m):
        store[store_top + j] = near[j]
    memo[row, 0], memo[row, 1] = key, (store_top << _COUNT_BITS) | m
    return store_top, m, n_memo + 1, store_top + m


@njit(cache=True, inline="always")
def _step_memo(
    fleet, sizes, me, pool, top, e0, n_eps, x, y, h, nx, ny, t, near, memo, n_memo, store, store_top, width, height
):  # type: ignore[no-untyped-def]
    """:func:`_step` with the vessels in range from :func:`_near_memo`: ``(how many, breaches,
    n_memo, store_top)``."""
    at, m, n_memo, store_top = _near_memo(
        fleet, sizes, me, nx, ny, t, near, memo, n_memo, store, store_top, width, height
    )
    m, breaches = _merged(fleet, pool, top, e0, n_eps, x, y, h, nx, ny, t, store, at, m)
    return m, breaches, n_memo, store_top


@njit(cache=True, inline="always")
def _merged(fleet, pool, top, e0, n_eps, x, y, h, nx, ny, t, near, at, m):  # type: ignore[no-untyped-def]
    """The rest of :func:`_step`, given the vessels within range of ``(nx, ny)`` at ``t``:
    ``near[at : at + m]``, in rank order."""
    xs, ys, courses, ends = fleet[0], fleet[1], fleet[2], fleet[3]
    if m == 0:
        return 0, 0
    breaches = 0
    i = 0
    for j in range(m):
        k = near[at + j]
        while i < n_eps and pool[e0 + i, 0] < k:
            i += 1
        end = ends[k]
        under_way = 0 < end and t <= end
        o = top + j
        if i < n_eps and pool[e0 + i, 0] == k:
            code = pool[e0 + i, 1]
            if code == _NOT_JUDGED or not under_way:  # (see SpaceTimePlanner._step: judged no more)
                pool[o, 0], pool[o, 1], pool[o, 2], pool[o, 3] = k, _NOT_JUDGED, 0, 0
                continue
            ha0, hb0 = pool[e0 + i, 2], pool[e0 + i, 3]
            pool[o, 0], pool[o, 1], pool[o, 2], pool[o, 3] = k, code, ha0, hb0
            breaches += violations(code, ha0, hb0, False, nx, ny, x, y, xs[k, t], ys[k, t], xs[k, t - 1], ys[k, t - 1])
            continue
        hk = courses[k, t if t < end else end]
        code = _CODE_OF_TURN[(hk - h) % 4] if under_way and hk >= 0 else _NOT_JUDGED
        if code == _NOT_JUDGED:
            pool[o, 0], pool[o, 1], pool[o, 2], pool[o, 3] = k, _NOT_JUDGED, 0, 0
            continue
        pool[o, 0], pool[o, 1], pool[o, 2], pool[o, 3] = k, code, h, hk
        breaches += violations(code, h, hk, True, nx, ny, 0, 0, xs[k, t], ys[k, t], 0, 0)
    return m, breaches


@njit(cache=True)
def _room(pool, top, fleet_size):  # type: ignore[no-untyped-def]
    """``pool``, grown if it has no room for a step's episodes (one per vessel at most) after ``top``."""
    return pool if top + fleet_size <= pool.shape[0] else grown_rows(pool, top, top + fleet_size)


@njit(cache=True)
def _walk_pool(eps, fleet_size):  # type: ignore[no-untyped-def]
    """A pool for walking a plan step by step from the open episodes ``eps`` (first in it), with room
    for the steps' episodes after them, whatever the step, once :func:`_rewound` keeps it so."""
    pool = np.empty((eps.shape[0] + 2 * fleet_size + 8, 4), np.int32)
    pool[: eps.shape[0]] = eps
    return pool


@njit(cache=True, inline="always")
def _rewound(pool, e0, n_eps, top, fleet_size):  # type: ignore[no-untyped-def]
    """``(e0, top)`` with room after ``top`` for a step's episodes (one per vessel at most): the open
    ones moved to the front of the pool when short (a walk keeps no earlier step's)."""
    if top + fleet_size > pool.shape[0]:
        pool[:n_eps] = pool[e0 : e0 + n_eps].copy()
        return 0, n_eps
    return e0, top


@njit(cache=True)
def _tail_clear(fleet, sizes, stay, me, eps, x, y, h, t, fx, fy, k0, goal_ok_after, strict, near):  # type: ignore[no-untyped-def]
    """SpaceTimePlanner._tail_clear along ``follow[k0:]`` from the episodes ``eps``: ``(breaches, stop)``.
    (Its steps' episodes are not kept: it works in a pool of its own.)"""
    pool = _walk_pool(eps, near.shape[0])
    e0, n_eps, top = 0, eps.shape[0], eps.shape[0]
    total = 0
    n = fx.shape[0]
    for j in range(n - k0):
        nx, ny = fx[k0 + j], fy[k0 + j]
        if nx == x and ny == y:
            nh = h
        else:
            nh = heading_of(nx - x, ny - y)
            if h != _FREE and nh != h and nh != (h + 1) % 4 and nh != (h + 3) % 4:
                return 0, j  # would turn back on the new course
        if _occupied(fleet, sizes, stay, me, nx, ny, t + 1):
            return 0, j
        if (nx != x or ny != y) and _swapping(fleet, sizes, stay, me, x, y, nx, ny, t):
            return 0, j
        e0, top = _rewound(pool, e0, n_eps, top, near.shape[0])
        m, breaches = _step(fleet, sizes, me, pool, top, e0, n_eps, x, y, nh, nx, ny, t + 1, near)
        if breaches and strict:
            return 0, j
        total += breaches
        e0, n_eps, top = top, m, top + m
        x, y, h, t = nx, ny, nh, t + 1
    if goal_ok_after < t:
        return total, -1
    return 0, n - k0


@njit(cache=True)
def _dominates(pool, nodes, m, e0, n_key):  # type: ignore[no-untyped-def]
    """spacetime._dominates: whether node ``m``'s open episodes bind no more than ``pool[e0 : e0 + n_key]``."""
    if nodes[m, 8] != n_key:
        return False
    m0 = nodes[m, 6]
    for i in range(n_key):
        if pool[m0 + i, 1] == _NOT_JUDGED and pool[m0 + i, 0] == pool[e0 + i, 0]:
            continue
        for c in range(4):
            if pool[m0 + i, c] != pool[e0 + i, c]:
                return False
    return True


@njit(cache=True, inline="always")
def _slot(table, key):  # type: ignore[no-untyped-def]
    """The row of ``key`` in an open-addressing table of ``(key, value)`` rows (value -1: a free row), or
    the free row where it would go. The table's length is a power of two, never more than half full."""
    mask = table.shape[0] - 1
    i = _first_row(table, key)
    while table[i, 1] >= 0 and table[i, 0] != key:
        i = (i + 1) & mask
    return i


@njit(cache=True, inline="always")
def _first_row(table, key):  # type: ignore[no-untyped-def]
    """The row where :func:`_slot`'s probe for ``key`` starts. Fibonacci hashing: the keys are dense
    (neighbouring cells and steps), which linear probing would crowd into runs; the product's high
    bits spread them (unsigned, so that it wraps)."""
    return np.int64((np.uint64(key) * np.uint64(0x9E3779B97F4A7C15)) >> np.uint64(32)) & (table.shape[0] - 1)


@njit(cache=True)
def _rehashed(table):  # type: ignore[no-untyped-def]
    """An open-addressing table twice the size, with the same rows."""
    bigger = np.empty((2 * table.shape[0], 2), np.int64)
    ask_huge(bigger)  # (before it is written: :mod:`.huge_pages`)
    bigger[:] = -1
    for i in range(table.shape[0]):
        if table[i, 1] >= 0:
            j = _slot(bigger, table[i, 0])
            bigger[j, 0], bigger[j, 1] = table[i, 0], table[i, 1]
    return bigger


# The search's counters between runs of its loop (`_expand`), kept in one array.
_SIZE, _COUNT, _TOP, _EXPANSIONS, _CHECKS, _BLOCKED_TO, _CLOSED = 0, 1, 2, 3, 4, 5, 6
_CURSOR, _LAST_BUCKET, _FREE_RUN, _RUNS = 7, 8, 9, 10
_STORE_TOP, _MEMO, _BIT_CLOSED, _TAG = 11, 12, 13, 14
_STATE_SIZE = 15
_NEED_ROOM = -1
_COUNT_BITS = 24  # a memo's value: the offset of its vessels in the store, then how many (< 2**24)
_COUNT_MASK = (1 << _COUNT_BITS) - 1
# The nodes' columns: x, y, course, t, penalty, parent, eps start, eps count (-1: not judged yet),
# episodes in the key, the next node in its run of the open list (-1: the last). int32, as the chain
# of the closed set: 40 bytes a node (a crowd's last resort makes millions). A search stops, with
# no plan, before it would number a node beyond int32 (:data:`_MOST_NODES`: 2**31 rows, 80 GB).
_NODE_COLUMNS, _NEXT = 10, 9
_MOST_NODES = 1 << 31
#: From a closed set of this many rows (512 KB: beyond the core's own caches) the search asks for the
#: memory of the nodes it will pop next ahead of time (:mod:`.prefetch`; see :func:`_expand`).
_PREFETCH_FROM = 1 << 15
#: The rows the closed set and the near-vessel memo start with (grown as they fill; neither is read
#: in slot order). They started at 1 024 until session 25: 32 KB filled a search, most of a small
#: search's cost in situ (1–10 expansions: 33 → 27 µs on 100 vessels on 32 × 32; docs/bench.md).
_FIRST_ROWS = 64
#: A search with the rules left out keeps, once its closed set takes an eighth as many bytes (16 a row),
#: a bit for each key ``(cell, course, step)`` closed by a state with no open episodes (all of them but
#: the start's): one byte a cell and step up to the fleet's standing still (256 × 256 cells and 600
#: steps: 39 MB, kept from 2**19 rows, some 250 000 states, whose nodes take 40 MB). A move into such a
#: state is not made at all — its pop would drop it — and a pop of one is dropped without probing the
#: closed set (:func:`_expand`).
#:
#: From then on, too, a state before ``t_static`` is closed in the bits alone, not entered in the
#: table, and a second set of bits (``pushed``, as many) marks each key moved into: with the rules
#: left out every node of a key before ``t_static`` has the same ``g`` (its step: no penalties) and
#: the same ``h``, so the same place in the open list, first in first out — the first move into it
#: is the one popped and closed, and a later one would only be dropped at its pop, so it is not
#: made. Those later moves were more than half of a crowd's (12 last resorts of transit 500 on
#: 128 × 128: 987 000 of 1.78 million in the largest), and the table's probes and growth were a
#: quarter of its time; without them, the same pops close the same states in the same order
#: (replayed: 0.76 × for the moves, then 0.44 × for the table; docs/bench.md). The table keeps what
#: was closed before the bits and from ``t_static`` on (whose keys are one for many steps and many
#: ``g``), and what a search read is the cell-steps of both (:func:`_cell_steps`).
#:
#: The two sets of bits are kept with the node arrays (``scratch``) from search to search: made
#: fresh, 39 MB took 38.6 ms in numba here, twice a search (the pages faulted in one by one; a
#: crowd's last resorts on 256 × 256 spent a sixth of their time so). Each byte is a cell-step:
#: its low five bits the courses (0-3, and 4: free), its high three the tag of the search that
#: set them (1 to :data:`_TAGS`, taken in turn; a byte of another tag reads as empty), and the
#: bytes are cleared only when the tags start again.
_DENSE_SHARE = 8  # (the bits' bytes at most this many times the closed set's)
_TAGS = 7
# A closed set's row: (key, node | episodes in the node's key << 32), the node the last one closed
# with that key: a state with no open episodes is dominated by that one if hers are none too,
# without reading her row (a crowd's searches: a node read from memory far away at most pops).
_NODE_BITS = 32
_NODE_MASK = (1 << _NODE_BITS) - 1


@njit(cache=True, inline="always")
def _push(buckets, hints, runs, nodes, state, b, sub, c):  # type: ignore[no-untyped-def]
    """Node ``c`` into the open list with the key ``(b, sub)``, after the nodes of the same key.

    The open list is a bucket queue: ``buckets[b]`` (``b``: twice ``f``, less the search's lowest)
    is the first of the bucket's runs, in ``sub`` order (``runs`` rows: sub, first node, last
    node, next run), each run the bucket's nodes of one ``sub``, first in first out through the
    nodes' ``_NEXT`` column. The buckets after ``state[_LAST_BUCKET]`` are not cleared yet.

    ``hints[b]`` is the run of bucket ``b`` pushed to last (-1: none; :func:`_pop` clears it when
    that run goes): the walk to the key's place starts there when its ``sub`` is not above the
    key's. A crowd's buckets hold dozens of runs, and the walk from the first took 2.25 steps a
    push on transit 200 on 64 × 64 (0.09 from the hint); the runs and their order are the same."""
    last = state[_LAST_BUCKET]
    if b > last:
        for q in range(last + 1, b + 1):
            buckets[q] = -1
            hints[q] = -1
        state[_LAST_BUCKET] = b
    if b < state[_CURSOR]:
        state[_CURSOR] = b
    nodes[c, _NEXT] = -1
    prev, s = -1, buckets[b]
    hint = hints[b]
    if hint >= 0 and runs[hint, 0] <= sub:
        if runs[hint, 0] == sub:
            s = hint
        else:
            prev, s = hint, runs[hint, 3]
    while s >= 0 and runs[s, 0] < sub:
        prev, s = s, runs[s, 3]
    if s >= 0 and runs[s, 0] == sub:
        nodes[runs[s, 2], _NEXT] = c
        runs[s, 2] = c
        hints[b] = s
    else:
        r = state[_FREE_RUN]
        if r >= 0:
            state[_FREE_RUN] = runs[r, 3]
        else:
            r = state[_RUNS]
            state[_RUNS] = r + 1
        runs[r, 0], runs[r, 1], runs[r, 2], runs[r, 3] = sub, c, c, s
        if prev < 0:
            buckets[b] = r
        else:
            runs[prev, 3] = r
        hints[b] = r


@njit(cache=True, inline="always")
def _pop(buckets, hints, runs, nodes, state):  # type: ignore[no-untyped-def]
    """The first node of the open list (not empty), taken out."""
    b = state[_CURSOR]
    while buckets[b] < 0:  # (a bucket up to the last one is not empty)
        b += 1
    state[_CURSOR] = b
    s = buckets[b]
    n = runs[s, 1]
    if n == runs[s, 2]:  # the run's last node: the run goes
        buckets[b] = runs[s, 3]
        if hints[b] == s:
            hints[b] = -1
        runs[s, 3] = state[_FREE_RUN]
        state[_FREE_RUN] = s
    else:
        runs[s, 1] = nodes[n, _NEXT]
    return n


@njit(cache=True)
def _grown_buckets(buckets, last, need):  # type: ignore[no-untyped-def]
    """Room for at least ``need`` buckets, the first ``last + 1`` kept."""
    out = np.empty(max(2 * buckets.shape[0], need), np.int64)
    out[: last + 1] = buckets[: last + 1]
    return out


def no_scratch() -> tuple:  # type: ignore[type-arg]
    """The ``scratch`` of a first search: none yet (:func:`_search` makes its own). The node arrays
    of a scratch may hold anything; its bits must be a search's (see :data:`_DENSE_SHARE`)."""
    return (
        np.empty((0, _NODE_COLUMNS), np.int32),
        np.empty(0, np.int32),
        np.zeros(1, np.uint8),
        np.zeros(1, np.uint8),
        np.zeros(1, np.int64),
    )


@njit(cache=True)
def search(  # type: ignore[no-untyped-def]
    fleet, sizes, water, stay, me, t_static, oxs, oys, ocourses, t0, course0, goal, last_visit, strict, rules,
    fx, fy, after, limit, tail_checks, penalty, weight2, scratch,
):  # fmt: skip
    """``SpaceTimePlanner.plan``'s compiled search, in one call: from step ``t0`` of the own plan
    ``oxs, oys`` (courses ``ocourses``; her prefix is its first ``t0 + 1`` cells) on course
    ``course0`` (4: free), her open episodes there (:func:`episodes_along`), the search
    (:func:`_search`, which says what the other arguments are), the plan found laid out whole,
    and its breaches.

    Returns ``(found, xs, ys, breaches, expansions, scratch)``: ``found`` 0 (no plan within
    ``limit``; the arrays empty), :data:`FOUND_GOAL` or :data:`FOUND_RESUME`; ``xs, ys`` the whole
    plan's cells — the prefix, the moves found, and for a resumed plan the rest of ``fx, fy``
    after the step it resumes; ``breaches`` the plan's after the prefix (the search's count, or
    with ``rules`` off, counted along it: :func:`breaches_along`). ``scratch`` is the search's
    node arrays ``(nodes, chain)``, given to the next search to work in (:func:`_search`).
    """
    found, xs, ys, breaches, expansions, _, scratch = _laid_out_search(
        fleet, sizes, water, stay, me, t_static, oxs, oys, ocourses, t0, course0, goal, last_visit, strict, rules,
        fx, fy, after, limit, tail_checks, penalty, weight2, scratch, False,
    )  # fmt: skip
    return found, xs, ys, breaches, expansions, scratch


@njit(cache=True)
def search_reading(  # type: ignore[no-untyped-def]
    fleet, sizes, water, stay, me, t_static, oxs, oys, ocourses, t0, course0, goal, last_visit, strict, rules,
    fx, fy, after, limit, tail_checks, penalty, weight2, scratch,
):  # fmt: skip
    """:func:`search`, and what it read of the fleet: the cell-steps ``(t × height + y) × width + x``
    of the states it expanded, sorted, once each (``t`` capped at ``t_static``, as its closed set
    keeps them). The search asks the fleet only about the moves out of those states — the cells
    at the next step, the swaps — and, in the soft and strict modes, the vessels within range of
    them; so a change of the fleet away from them leaves its answer as it was
    (:mod:`.last_resorts`). Returns :func:`search`'s answer with the cell-steps before ``scratch``."""
    return _laid_out_search(
        fleet, sizes, water, stay, me, t_static, oxs, oys, ocourses, t0, course0, goal, last_visit, strict, rules,
        fx, fy, after, limit, tail_checks, penalty, weight2, scratch, True,
    )  # fmt: skip


@njit(cache=True)
def _laid_out_search(  # type: ignore[no-untyped-def]
    fleet, sizes, water, stay, me, t_static, oxs, oys, ocourses, t0, course0, goal, last_visit, strict, rules,
    fx, fy, after, limit, tail_checks, penalty, weight2, scratch, reading,
):  # fmt: skip
    """:func:`search`'s body, with the cell-steps read (:func:`search_reading`) if ``reading`` (else empty).
    The fleet and the plans, held by the caller, are read through borrowed views (:func:`_borrowed_fleet`)."""
    fleet, water = _borrowed_fleet(fleet), borrowed(water)
    oxs, oys, ocourses, fx, fy = borrowed(oxs), borrowed(oys), borrowed(ocourses), borrowed(fx), borrowed(fy)
    eps = _start_episodes(fleet, sizes, me, oxs, oys, ocourses, t0, course0)
    found, cells, k, npen, more, expansions, closed, bit_closed, scratch = _search(
        fleet, sizes, water, stay, me, t_static, (oxs[t0], oys[t0], course0, t0), goal, eps, last_visit, strict,
        rules, fx, fy, after, limit, tail_checks, penalty, weight2, scratch,
    )  # fmt: skip
    read = _cell_steps(closed, bit_closed) if reading else np.empty(0, np.int64)
    if not found:
        return 0, np.empty(0, np.int64), np.empty(0, np.int64), 0, expansions, read, scratch
    m = cells.shape[0]
    rest = fx.shape[0] - (k + 1) if found == FOUND_RESUME else 0
    xs, ys = np.empty(t0 + 1 + m + rest, np.int64), np.empty(t0 + 1 + m + rest, np.int64)
    xs[: t0 + 1], ys[: t0 + 1] = oxs[: t0 + 1], oys[: t0 + 1]
    xs[t0 + 1 : t0 + 1 + m], ys[t0 + 1 : t0 + 1 + m] = cells[:, 0], cells[:, 1]
    if rest:
        xs[t0 + 1 + m :], ys[t0 + 1 + m :] = fx[k + 1 :], fy[k + 1 :]
    if found == FOUND_RESUME:
        return found, xs, ys, npen // penalty + more, expansions, read, scratch
    if rules:
        return found, xs, ys, npen // penalty, expansions, read, scratch
    return found, xs, ys, breaches_along(fleet, sizes, me, xs, ys, t0, course0, eps), expansions, read, scratch


@njit(cache=True)
def breaches_from(fleet, sizes, me, oxs, oys, ocourses, t0, course0, xs, ys):  # type: ignore[no-untyped-def]
    """The breaches :func:`search` with ``rules`` off counts along its plan ``xs, ys`` from step ``t0`` of
    the own plan ``oxs, oys`` (courses ``ocourses``) on course ``course0``: the same count, on the fleet
    as it is now."""
    fleet, oxs, oys, ocourses = _borrowed_fleet(fleet), borrowed(oxs), borrowed(oys), borrowed(ocourses)
    xs, ys = borrowed(xs), borrowed(ys)
    eps = _start_episodes(fleet, sizes, me, oxs, oys, ocourses, t0, course0)
    return breaches_along(fleet, sizes, me, xs, ys, t0, course0, eps)


@njit(cache=True)
def _start_episodes(fleet, sizes, me, oxs, oys, ocourses, t0, course0):  # type: ignore[no-untyped-def]
    """Her open episodes at step ``t0`` of her plan (:func:`episodes_along`; none on a free course)."""
    if course0 == _FREE:
        return np.empty((0, 4), np.int32)
    return episodes_along(fleet, sizes, me, oxs, oys, ocourses, t0)


@njit(cache=True)
def _cell_steps(closed, bit_closed):  # type: ignore[no-untyped-def]
    """The cell-steps of the keys of a closed set ((cell-step) × 8 + course) and ``bit_closed``, those
    of the states closed in its bits alone (:data:`_DENSE_SHARE`), sorted, once each."""
    used = closed[:, 1] >= 0
    return sorted_unique(np.concatenate((closed[used, 0] >> 3, bit_closed)))


@njit(cache=True)
def _search(  # type: ignore[no-untyped-def]
    fleet, sizes, water, stay, me, t_static, start, goal, start_eps, last_visit, strict, rules, fx, fy, after,
    limit, tail_checks, penalty, weight2, scratch,
):  # fmt: skip
    """The search of ``SpaceTimePlanner.plan`` from ``start = (x, y, course, t0)`` (course 4: free).

    Returns ``(found, cells, k, penalty, more, expansions, closed, bit_closed, scratch)``: ``found`` 0 (no plan within
    ``limit``), 1 (the goal: ``cells`` are the moves after the start) or 2 (the old plan
    ``fx, fy`` resumed after ``cells`` from its step ``k + 1``, ``more`` breaches along it).
    ``last_visit`` is the goal's last visit by another vessel (``goal_ok``: after it; infinite:
    never). ``weight2`` is twice the heuristic's weight, an integer (``WEIGHT`` is 1.5).

    The open list is in the Python search's order, ``(f, -g, node)`` with ``f = g + WEIGHT × h``,
    kept as a bucket queue (:func:`_push`, :func:`_pop`) rather than a heap: ``2f`` is an integer
    (``2g + weight2 × h``), and for one ``f`` a deeper node has a smaller ``h``, so the key
    ``(2f, h)`` then the order of creation is the same order. A bucket per ``2f`` from the lowest
    any node of the search can have (``2 × (t0 + the start's distance)``: ``g`` grows by at least
    one a step, ``h`` falls by at most one), its runs of one ``h`` in ``h`` order — a few per
    bucket — each first in first out. (The heap's sifting was a fifth of the search's time.)
    When the goal is taken only after a visit that never ends, every ``f`` is infinite and the
    order is ``(-g, node)``: one bucket, runs by ``-g``.

    The vessels within range of a cell at a step — what judging a move there starts from — are
    remembered for the search (:func:`_near_memo`): two in three judgements ask about a cell and
    step asked about before (another course, another parent), and the zone walk that answers
    them was a quarter of the search's time.

    Its nodes are kept in ``scratch = (nodes, chain, ...)``, the arrays of an earlier search (their rows
    are all written before they are read: what is left in them does not matter), grown if it
    runs out of them and returned for the next. A crowd's last resorts make a million nodes,
    80 bytes each then (40 now), and fresh arrays of that size every search — the memory faulted in from the
    system page by page, then copied as they doubled — were a third of their time (12 searches
    of transit 500 on 128 × 128: 38 % of their samples in the kernel's page faults). The scratch's
    bits and their last tag (``dense, pushed, tags``) are kept the same way (:data:`_DENSE_SHARE`).

    The loop itself is :func:`_expand`; this makes its arrays and grows them between its runs
    (it stops before an expansion that might not have the room). No array is reassigned inside
    the loop, on purpose: numba counts the references of an array variable reassigned in a
    loop at every turn (atomic operations), which took a third of the search's time.
    """
    width = water.shape[0]
    sx, sy, course0, t0 = start
    tx, ty = goal
    fleet_size = fleet[3].shape[0]
    nodes, chain, dense, pushed, tags = scratch  # chain: the node closed before with the same key (-1: none)
    if nodes.shape[0] < 1024 or chain.shape[0] != nodes.shape[0]:
        nodes, chain = np.empty((1024, _NODE_COLUMNS), np.int32), np.empty(1024, np.int32)
    n_start = start_eps.shape[0]
    pool = np.empty((max(1024, 2 * n_start + 6 * fleet_size), 4), np.int32)
    pool[:n_start] = start_eps
    near = np.empty(max(1, fleet_size), np.int32)
    nodes[0, 0], nodes[0, 1], nodes[0, 2], nodes[0, 3], nodes[0, 4], nodes[0, 5] = sx, sy, course0, t0, 0, -1
    nodes[0, 6], nodes[0, 7] = 0, n_start
    endless = stay and last_visit == np.inf  # the goal is never free: every f infinite
    t_min = int(last_visit) + 1 if stay and not endless else 0
    d0 = abs(sx - tx) + abs(sy - ty)
    h0 = max(d0, t_min - t0)
    low = 2 * (t0 + d0)  # the lowest 2f of any node (see above)
    # The most 2f grows in an expansion: a step, a step away, and (soft) the penalties of a step's breaches.
    rise = 2 + weight2 + (6 * penalty * fleet_size if rules and not strict else 0)
    b0, sub0 = (0, -t0) if endless else (2 * t0 + weight2 * h0 - low, h0)
    buckets = np.empty(2 * (b0 + rise + 1), np.int64)
    hints = np.empty(buckets.shape[0], np.int64)
    runs = np.empty((64, 4), np.int64)  # (small: a handful live in a bucket; grown when short)
    # The closed set: (cell, course, step) -> the last node closed there (and how many episodes are
    # in her key: _NODE_BITS).
    closed = np.full((_FIRST_ROWS, 2), -1, np.int64)
    # the old plan's steps after `after` (and t0) by cell, to resume it: first step of each cell, then a chain
    rows = 8
    while rows < 2 * fx.shape[0]:
        rows *= 2
    resume_at = np.full((rows, 2), -1, np.int64)
    resume_next = np.full(fx.shape[0], -1, np.int64)
    n_resume = _resume_tables(fx, fy, max(after, t0), width, resume_at, resume_next)
    memo = np.full((_FIRST_ROWS, 2), -1, np.int64)  # (cell, step) -> the vessels within range there (_near_memo)
    store = np.empty(max(1024, 12 * fleet_size), np.int32)
    bit_closed = np.empty(1024, np.int64)  # the cell-steps of the states closed in the bits alone
    dense_size = max(2, ((t_static + 1) * water.shape[1] * width * 8 + 7) >> 3)
    state = np.zeros(_STATE_SIZE, np.int64)
    state[_COUNT], state[_TOP] = 1, n_start
    state[_CURSOR], state[_LAST_BUCKET], state[_FREE_RUN], state[_RUNS] = b0, -1, -1, 0
    _push(buckets, hints, runs, nodes, state, b0, sub0, 0)
    state[_SIZE] = 1
    state[_CHECKS] = tail_checks if n_resume > 0 and rules else 0
    state[_BLOCKED_TO] = after
    while True:  # (its arrays lent to the loop: see _resume_tables)
        found, c, best, npen, more = _expand(
            fleet, sizes, water, stay, me, t_static, tx, ty, t_min, endless, low, rise, last_visit, strict, rules,
            fx, fy, limit, penalty, weight2, borrowed(nodes), borrowed(chain), borrowed(pool), borrowed(near),
            borrowed(buckets), borrowed(hints), borrowed(runs), borrowed(closed), borrowed(resume_at),
            borrowed(resume_next), borrowed(memo), borrowed(store), borrowed(dense), borrowed(pushed),
            borrowed(bit_closed), borrowed(state),
        )  # fmt: skip
        if found != _NEED_ROOM:
            break
        if state[_COUNT] + 5 > nodes.shape[0]:
            if nodes.shape[0] >= _MOST_NODES:  # (no node number left in int32: no plan)
                found = 0
                break
            nodes, chain = grown_rows(nodes, state[_COUNT], 0), grown(chain)
        if state[_RUNS] + 5 > runs.shape[0]:
            runs = grown_rows(runs, state[_RUNS], 0)
        if state[_LAST_BUCKET] + rise + 1 > buckets.shape[0]:
            buckets = _grown_buckets(buckets, state[_LAST_BUCKET], state[_LAST_BUCKET] + rise + 1)
            hints = _grown_buckets(hints, state[_LAST_BUCKET], buckets.shape[0])
        if state[_TOP] + 6 * fleet_size > pool.shape[0]:
            pool = _room(pool, state[_TOP], 6 * fleet_size)
        if 2 * (state[_CLOSED] + 1) > closed.shape[0]:
            closed = _rehashed(closed)
            if not rules and state[_TAG] == 0 and closed.shape[0] * closed.strides[0] * _DENSE_SHARE >= dense_size:
                dense, pushed, tag = _tagged(dense, pushed, tags, dense_size)
                _dense_fill(dense, np.uint8(tag), closed, nodes, chain)
                state[_TAG] = tag
        if state[_STORE_TOP] + 6 * fleet_size > store.shape[0]:
            store = grown(store)
        if 2 * (state[_MEMO] + 6) > memo.shape[0]:
            memo = _rehashed(memo)
        if state[_BIT_CLOSED] + 1 > bit_closed.shape[0]:
            bit_closed = grown(bit_closed)
    read = bit_closed[: state[_BIT_CLOSED]]
    if found == 0:
        return (
            0,
            np.empty((0, 2), np.int64),
            -1,
            0,
            0,
            state[_EXPANSIONS],
            closed,
            read,
            (nodes, chain, dense, pushed, tags),
        )
    return (
        found,
        _cells(nodes, c),
        best,
        npen,
        more,
        state[_EXPANSIONS],
        closed,
        read,
        (nodes, chain, dense, pushed, tags),
    )


@njit(cache=True)
def _resume_tables(fx, fy, after, width, resume_at, resume_next):  # type: ignore[no-untyped-def]
    """Fill the old plan's steps after ``after`` by cell (``resume_at``: each cell's first step, then
    ``resume_next``'s chain), to resume it: how many. On borrowed views of its arguments: numba
    counts an array's references at every call of an inlined helper that receives it (``_slot``,
    a step of the plan here), two atomic operations a call on an owned array (:mod:`.borrowed`); the
    arrays :func:`_search` makes are lent to :func:`_expand` so too, at each of its runs."""
    fx, fy, resume_at, resume_next = borrowed(fx), borrowed(fy), borrowed(resume_at), borrowed(resume_next)
    n = 0
    for k in range(fx.shape[0] - 2, after, -1):
        key = fy[k] * width + fx[k]
        i = _slot(resume_at, key)
        resume_next[k] = resume_at[i, 1]
        resume_at[i, 0], resume_at[i, 1] = key, k
        n += 1
    return n


@njit(cache=True)
def _expand(  # type: ignore[no-untyped-def]
    fleet, sizes, water, stay, me, t_static, tx, ty, t_min, endless, low, rise, last_visit, strict, rules, fx, fy,
    limit, penalty, weight2, nodes, chain, pool, near, buckets, hints, runs, closed, resume_at, resume_next, memo,
    store, dense, pushed, bit_closed, state,
):  # fmt: skip
    """The loop of :func:`search`, from its counters in ``state`` (saved back at every exit): returns
    ``(found, node, k, penalty, more)``, ``found`` as ``search``'s or ``_NEED_ROOM`` when an array has
    no room for one more expansion (before it starts: ``search`` grows them and runs this again).
    It works on borrowed views of its arrays (:mod:`.borrowed`: its caller holds them)."""
    fleet = _borrowed_fleet(fleet)
    water, fx, fy, near, pool = borrowed(water), borrowed(fx), borrowed(fy), borrowed(near), borrowed(pool)
    nodes, chain, closed, state = borrowed(nodes), borrowed(chain), borrowed(closed), borrowed(state)
    buckets, hints, runs = borrowed(buckets), borrowed(hints), borrowed(runs)
    resume_at, resume_next = borrowed(resume_at), borrowed(resume_next)
    memo, store, dense, pushed = borrowed(memo), borrowed(store), borrowed(dense), borrowed(pushed)
    bit_closed = borrowed(bit_closed)
    tag = np.uint8(state[_TAG])  # (0: no bits kept; rules off, a large search: _DENSE_SHARE)
    dense_on = tag > 0
    width, height = water.shape
    fleet_size = fleet[3].shape[0]
    size, count, top = state[_SIZE], state[_COUNT], state[_TOP]
    expansions, checks, blocked_to, n_closed = state[_EXPANSIONS], state[_CHECKS], state[_BLOCKED_TO], state[_CLOSED]
    store_top, n_memo, n_bit_closed = state[_STORE_TOP], state[_MEMO], state[_BIT_CLOSED]
    found, found_node, found_k, found_pen, found_more = 0, -1, -1, 0, 0
    ahead = closed.shape[0] >= _PREFETCH_FROM  # (a small search's tables are in the cache already)
    node_base, node_row, closed_base = nodes.ctypes.data, nodes.strides[0], closed.ctypes.data
    head_base, head_item, horizon = fleet[5].ctypes.data, fleet[5].itemsize, sizes[3]
    while size > 0 and expansions < limit:
        if (
            count + 5 > nodes.shape[0]
            or state[_RUNS] + 5 > runs.shape[0]
            or state[_LAST_BUCKET] + rise + 1 > buckets.shape[0]
            or top + 6 * fleet_size > pool.shape[0]
            or 2 * (n_closed + 1) > closed.shape[0]
            or store_top + 6 * fleet_size > store.shape[0]
            or 2 * (n_memo + 6) > memo.shape[0]
            or n_bit_closed + 1 > bit_closed.shape[0]
        ):
            found = _NEED_ROOM
            break
        n = _pop(buckets, hints, runs, nodes, state)
        size -= 1
        if ahead:  # the nodes after it in its run, mostly the next to pop: see _ask_ahead
            _ask_ahead(nodes, n, node_base, node_row, closed, closed_base, head_base, head_item, sizes, horizon,
                       t_static, width, height)  # fmt: skip
        x, y, h, t, pen, parent = nodes[n, 0], nodes[n, 1], nodes[n, 2], nodes[n, 3], nodes[n, 4], nodes[n, 5]
        if nodes[n, 7] < 0:  # a move whose rules were left until now (strict mode): judge it
            p = parent
            m, breaches, n_memo, store_top = _step_memo(
                fleet, sizes, me, pool, top, nodes[p, 6], nodes[p, 7], nodes[p, 0], nodes[p, 1], h, x, y, t, near,
                memo, n_memo, store, store_top, width, height,
            )  # fmt: skip
            if breaches:
                continue
            nodes[n, 6], nodes[n, 7] = top, m
            top += m
        e0, n_eps = nodes[n, 6], nodes[n, 7]
        n_key = n_eps if t < t_static else 0
        skey = _state_key(x, y, h, t, t_static, width, height)
        nodes[n, 8] = n_key
        if dense_on and n_key == 0 and _bit(dense, skey, tag):
            continue  # closed by a state with no open episodes: dominated (as the walk below would find)
        if dense_on and n_key == 0 and t < t_static:
            _set_bit(dense, skey, tag)  # closed in the bits alone (its cell-step noted: what was read)
            bit_closed[n_bit_closed] = skey >> 3
            n_bit_closed += 1
        else:
            row = _slot(closed, skey)
            packed = closed[row, 1]
            first_m = packed & _NODE_MASK if packed >= 0 else -1
            # The states closed with this key: one that binds no more makes this one redundant. With no
            # open episodes both, the last one does, unread (_dominates: equal counts and no episode).
            dup = packed >= 0 and n_key == 0 and (packed >> _NODE_BITS) == 0
            m = -1 if dup else first_m
            while m >= 0:
                if _dominates(pool, nodes, m, e0, n_key):
                    dup = True
                    break
                m = chain[m]
            if dup:
                continue
            chain[n] = first_m
            if first_m < 0:
                n_closed += 1
            closed[row, 0], closed[row, 1] = skey, n | (n_key << _NODE_BITS)
            if dense_on and n_key == 0:
                _set_bit(dense, skey, tag)
        expansions += 1
        for o in range(5):
            if h == _FREE:
                nh = o if o < 4 else _HOLD
            else:
                nh = (
                    h if o == 0 else ((h + 1) % 4 if o == 1 else ((h + 3) % 4 if o == 2 else (_HOLD if o == 3 else -1)))
                )
            if nh < 0:
                break
            if nh == _HOLD:
                nh, nx, ny = h, x, y
            else:
                nx, ny = x + _DX[nh], y + _DY[nh]
                if nx < 0 or ny < 0 or nx >= width or ny >= height or not water[nx, ny]:
                    continue
            if _occupied(fleet, sizes, stay, me, nx, ny, t + 1):
                continue
            moved = nx != x or ny != y
            if moved and _swapping(fleet, sizes, stay, me, x, y, nx, ny, t):
                continue
            at_goal = nx == tx and ny == ty
            key = ny * width + nx
            resumable, resume_row = False, -1
            if checks > 0:
                resume_row = _slot(resume_at, key)
                resumable = resume_at[resume_row, 1] >= 0
            judged, m, breaches = True, 0, 0
            if nh == _FREE or not rules:
                pass
            elif not strict or at_goal or resumable:
                m, breaches, n_memo, store_top = _step_memo(
                    fleet, sizes, me, pool, top, e0, n_eps, x, y, nh, nx, ny, t + 1, near,
                    memo, n_memo, store, store_top, width, height,
                )  # fmt: skip
                if breaches and strict:
                    continue
            else:
                judged = False
            npen = pen + penalty * breaches
            c = count
            nodes[c, 0], nodes[c, 1], nodes[c, 2], nodes[c, 3], nodes[c, 4], nodes[c, 5] = nx, ny, nh, t + 1, npen, n
            nodes[c, 6], nodes[c, 7] = top, (m if judged else -1)
            if judged:
                top += m
            if at_goal and nh != _FREE and (not stay or last_visit < t + 1):
                found, found_node, found_pen = FOUND_GOAL, c, npen
                break
            if resumable and nh != _FREE:
                best = -1
                k = resume_at[resume_row, 1]
                while k >= 0:
                    if k > blocked_to and (best < 0 or abs(t + 1 - k) < abs(t + 1 - best)):
                        best = k  # ascending, so a tie keeps the earlier
                    k = resume_next[k]
                if best >= 0:
                    checks -= 1
                    more, stop = _tail_clear(
                        fleet,
                        sizes,
                        stay,
                        me,
                        pool[top - m : top],
                        nx,
                        ny,
                        nh,
                        t + 1,
                        fx,
                        fy,
                        best + 1,
                        last_visit if stay else -1.0,
                        strict,
                        near,
                    )
                    if stop < 0:
                        found, found_node, found_k, found_pen, found_more = FOUND_RESUME, c, best, npen, more
                        break
                    blocked_to = max(blocked_to, best + stop)
            # (rules off: the move's state has no episodes) closed already, or (before t_static) moved
            # into already: its pop would drop it (_DENSE_SHARE)
            if dense_on:
                moved_key = _state_key(nx, ny, nh, t + 1, t_static, width, height)
                if _bit(dense, moved_key, tag):
                    continue
                if t + 1 < t_static:
                    if _bit(pushed, moved_key, tag):
                        continue
                    _set_bit(pushed, moved_key, tag)
            count += 1
            g = t + 1 + npen
            if endless:
                _push(buckets, hints, runs, nodes, state, 0, -g, c)
            else:
                hh = max(abs(nx - tx) + abs(ny - ty), t_min - t - 1)
                _push(buckets, hints, runs, nodes, state, 2 * g + weight2 * hh - low, hh, c)
            size += 1
        if found > 0:
            break
    state[_SIZE], state[_COUNT], state[_TOP] = size, count, top
    state[_EXPANSIONS], state[_CHECKS], state[_BLOCKED_TO], state[_CLOSED] = expansions, checks, blocked_to, n_closed
    state[_STORE_TOP], state[_MEMO], state[_BIT_CLOSED] = store_top, n_memo, n_bit_closed
    return found, found_node, found_k, found_pen, found_more


@njit(cache=True, inline="always")
def _ask_ahead(
    nodes, n, node_base, node_row, closed, closed_base, head_base, head_item, sizes, horizon, t_static, width, height
):  # type: ignore[no-untyped-def]
    """Just after node ``n`` is popped: ask for the memory of the nodes after it in its run (mostly
    the next to pop, unless a push comes before them) — the row of the third after it, and for the
    second, whose row was asked for two pops ago, the row of the closed set where her probe starts
    and the head of her cell's zone list at her next step (what judging her moves reads first). A
    crowd's search reads those from memory, not cache, at every pop; asked for ahead they arrive
    while the pops before them work (12 last resorts of transit 500 on 128 × 128: 0.84 × the time;
    docs/bench.md). Nothing is read but the rows of ``n`` and of the two after it, in cache by then."""
    a = nodes[n, _NEXT]
    if a >= 0:
        a = nodes[a, _NEXT]
    if a < 0:
        return
    b = nodes[a, _NEXT]
    if b < 0:
        return
    c = nodes[b, _NEXT]
    if c >= 0:
        prefetch(node_base + c * node_row)
    bx, by, bt = nodes[b, 0], nodes[b, 1], nodes[b, 3]
    row = _first_row(closed, _state_key(bx, by, nodes[b, 2], bt, t_static, width, height))
    prefetch(closed_base + row * closed.strides[0])
    prefetch(head_base + zone_of(sizes, bx, by, bt + 1 if bt + 1 < horizon else horizon) * head_item)


@njit(cache=True, inline="always")
def _state_key(x, y, h, t, t_static, width, height):  # type: ignore[no-untyped-def]
    """A state's key in the closed set (and its bit in the dense bits): ``(cell, course, step)`` — the
    steps from ``t_static`` on as one, the fleet standing still — as ``cell-step × 8 + course``
    (:func:`_cell_steps` reads the cell-step back)."""
    tf = t if t < t_static else t_static
    return ((tf * height + y) * width + x) * 8 + h


@njit(cache=True, inline="always")
def _bit(bits, k, tag):  # type: ignore[no-untyped-def]
    """Bit ``k`` of a byte array of tagged bits (:data:`_DENSE_SHARE`): set by the search of ``tag``."""
    b = bits[k >> 3]
    return (b >> 5) == tag and ((b >> (k & 7)) & 1) == 1


@njit(cache=True, inline="always")
def _set_bit(bits, k, tag):  # type: ignore[no-untyped-def]
    i = k >> 3
    b = bits[i]
    if (b >> 5) != tag:  # (a byte of an earlier search: none of its bits are this one's)
        b = tag << 5
    bits[i] = b | np.uint8(1 << (k & 7))


@njit(cache=True)
def _tagged(dense, pushed, tags, size):  # type: ignore[no-untyped-def]
    """``(dense, pushed, tag)`` for a search that starts keeping its bits (:data:`_DENSE_SHARE`): the
    scratch's under the next tag after ``tags[0]`` (noted there), cleared first when the tags start
    again — or fresh ones, if those have fewer than ``size`` bytes."""
    if dense.shape[0] < size or pushed.shape[0] < size:
        tags[0] = 1
        fresh = np.empty(size, np.uint8), np.empty(size, np.uint8)
        for bits in fresh:
            ask_huge(bits)  # (before they are written: :mod:`.huge_pages`)
            bits[:] = 0
        return fresh[0], fresh[1], 1
    tag = tags[0] % _TAGS + 1
    if tag == 1:  # (the bytes of the searches before carry every other tag)
        dense[:] = 0
        pushed[:] = 0
    tags[0] = tag
    return dense, pushed, tag


@njit(cache=True)
def _dense_fill(dense, tag, closed, nodes, chain):  # type: ignore[no-untyped-def]
    """Set the bits of :data:`_DENSE_SHARE` (tagged ``tag``): one for each key of ``closed`` that a
    state with no open episodes closed (the chain walked)."""
    for i in range(closed.shape[0]):
        if closed[i, 1] < 0:
            continue
        key, m = closed[i, 0], closed[i, 1] & _NODE_MASK
        while m >= 0:
            if nodes[m, 8] == 0:
                _set_bit(dense, key, tag)
                break
            m = chain[m]


@njit(cache=True)
def _cells(nodes, n):  # type: ignore[no-untyped-def]
    """The cells of the moves from the start node to node ``n``."""
    k, m = n, 0
    while nodes[k, 5] != -1:
        m += 1
        k = nodes[k, 5]
    out = np.empty((m, 2), np.int64)
    k = n
    for i in range(m - 1, -1, -1):
        out[i, 0], out[i, 1] = nodes[k, 0], nodes[k, 1]
        k = nodes[k, 5]
    return out


@njit(cache=True)
def episodes_along(fleet, sizes, me, oxs, oys, ocourses, t_end):  # type: ignore[no-untyped-def]
    """SpaceTimePlanner._episodes_along: the open episodes at ``t_end`` of the own plan ``oxs, oys``
    (courses ``ocourses``, -1 for none), as rows of the pool (``(0, 4)``: none)."""
    near = np.empty(max(1, fleet[3].shape[0]), np.int32)
    first = 0
    for s in range(t_end, -1, -1):
        m = _near(fleet, sizes, me, oxs[s], oys[s], s, near)
        if m == 0:
            first = s + 1
            break
    pool = np.empty((64, 4), np.int32)
    e0, n_eps, top = 0, 0, 0  # (each step's episodes after the last's: a prefix is short)
    for t in range(first, t_end + 1):
        h = ocourses[t]
        if h < 0:
            return np.empty((0, 4), np.int32)
        px, py = (oxs[t - 1], oys[t - 1]) if t else (oxs[t], oys[t])
        pool = _room(pool, top, near.shape[0])
        m, _ = _step(fleet, sizes, me, pool, top, e0, n_eps, px, py, h, oxs[t], oys[t], t, near)
        e0, n_eps, top = top, m, top + m
    return pool[e0 : e0 + n_eps].copy()


@njit(cache=True)
def breaches_along(fleet, sizes, me, pxs, pys, t0, course, eps):  # type: ignore[no-untyped-def]
    """SpaceTimePlanner._breaches: the breaches of the plan ``pxs, pys`` after step ``t0``."""
    near = np.empty(max(1, fleet[3].shape[0]), np.int32)
    pool = _walk_pool(eps, near.shape[0])
    e0, n_eps, top = 0, eps.shape[0], eps.shape[0]
    total = 0
    for t in range(t0 + 1, pxs.shape[0]):
        x, y, nx, ny = pxs[t - 1], pys[t - 1], pxs[t], pys[t]
        if nx != x or ny != y:
            course = heading_of(nx - x, ny - y)
        elif course == _FREE:
            continue
        e0, top = _rewound(pool, e0, n_eps, top, near.shape[0])
        m, breaches = _step(fleet, sizes, me, pool, top, e0, n_eps, x, y, course, nx, ny, t, near)
        e0, n_eps, top = top, m, top + m
        total += breaches
    return total


@njit(cache=True, inline="always")
def _borrowed_fleet(fleet):  # type: ignore[no-untyped-def]
    """The fleet arrays as borrowed views (:mod:`.borrowed`), for a kernel whose caller holds them.

    numba counts an array's references each time an inlined helper (``_at``, ``_near``) receives it:
    two atomic operations an array and a call, on memory the other arrays' reads have pushed out of
    the cache. In the watch's kernels (``in_range``, ``pair_problems``) those were most of the
    ``NRT_incref``/``NRT_decref`` calls that perf counts at ~8 % of a solve of 100 vessels on 32 × 32
    (docs/bench.md, session 29)."""
    xs, ys, courses, ends, nxt, head, entry_xs, entry_ys = fleet
    return (
        borrowed(xs), borrowed(ys), borrowed(courses), borrowed(ends), borrowed(nxt), borrowed(head),
        borrowed(entry_xs), borrowed(entry_ys),
    )  # fmt: skip


@njit(cache=True)
def in_range(fleet, sizes, stay, me, oxs, oys, own_end, first, last):  # type: ignore[no-untyped-def]
    """The watch's scan: ``(others, steps)``, every other vessel within range of ``me`` on the plan
    ``oxs, oys`` (last step ``own_end``; after it moored under ``stay``, gone under ``leave``) at
    steps ``first..last``, in step order, then rank order. The walk is :func:`_in_range_walk`'s,
    into arrays made here (larger, and the walk again, if it finds more)."""
    near = np.empty(max(1, fleet[3].shape[0]), np.int32)
    room = 256
    while True:  # (bounded: the room doubles until it holds every vessel at every step)
        out_w, out_t = np.empty(room, np.int64), np.empty(room, np.int64)
        n = _in_range_walk(fleet, sizes, stay, me, oxs, oys, own_end, first, last, near, out_w, out_t)
        if n >= 0:
            return out_w[:n], out_t[:n]
        room *= 2


@njit(cache=True)
def _in_range_walk(fleet, sizes, stay, me, oxs, oys, own_end, first, last, near, out_w, out_t):  # type: ignore[no-untyped-def]
    """:func:`in_range`'s walk into ``out_w, out_t``: how many it found, or -1 if they have no room for
    them. On borrowed views of its arguments, writing into arrays it does not reassign (see
    :func:`_pair_walk`: numba's reference counts, a step's ``_at`` and ``_near`` calls)."""
    fleet, oxs, oys, near = _borrowed_fleet(fleet), borrowed(oxs), borrowed(oys), borrowed(near)
    out_w, out_t = borrowed(out_w), borrowed(out_t)
    n = 0
    for t in range(first, last + 1):
        x, y = _at(oxs, oys, own_end, stay, t)
        if x == _GONE:
            continue  # she has left
        m = _near(fleet, sizes, me, x, y, t, near)
        if n + m > out_w.shape[0]:
            return -1
        for j in range(m):
            out_w[n], out_t[n] = near[j], t
            n += 1
    return n


NO_PROBLEM, VERTEX, BREACH, SWAP = 0, 1, 2, 3


@njit(cache=True)
def pair_problems(xa, ya, ca, end_a, xb, yb, cb, end_b, stay, steps, first_only):  # type: ignore[no-untyped-def]
    """watch.judge_pair on two plans over their in-range ``steps``: rows ``(kind, t, episode start,
    code, breach bits, episode end)``. With ``first_only`` the pair's first problem alone (none: no
    row), the walk stopping there; else the first breach of every episode that has one (``BREACH``
    rows). The walk is :func:`_pair_walk`'s, into rows made here (more, and the walk again, if an
    8th episode with a breach needs them)."""
    rows = 1 if first_only else 8
    while True:  # (bounded: the rows double until they hold one row a step)
        out = np.empty((rows, 6), np.int64)
        n = _pair_walk(xa, ya, ca, end_a, xb, yb, cb, end_b, stay, steps, first_only, out)
        if n >= 0:
            return out[:n]
        rows *= 2


@njit(cache=True)
def _pair_walk(xa, ya, ca, end_a, xb, yb, cb, end_b, stay, steps, first_only, out):  # type: ignore[no-untyped-def]
    """:func:`pair_problems`' walk, its rows written into ``out``: how many, or -1 if ``out`` has
    no room for the next. On borrowed views of its arguments (:mod:`.borrowed`), and writing into
    rows it does not reassign: numba counts the references of an array at every call of an inlined
    helper that receives it (``_at``, three a step here) and of one reassigned in a loop at every
    turn — atomic operations that were, with :func:`in_range`'s, most of the ~8 % of a solve of
    100 vessels on 32 × 32 that perf counts in ``NRT_incref``/``NRT_decref`` (docs/bench.md,
    session 29); the watch walks every pair in range."""
    xa, ya, ca, xb, yb, cb = borrowed(xa), borrowed(ya), borrowed(ca), borrowed(xb), borrowed(yb), borrowed(cb)
    steps, out = borrowed(steps), borrowed(out)
    n = 0
    prev_t = -2
    code, start = _NOT_JUDGED, -1
    breached = False
    for i in range(steps.shape[0]):
        t = steps[i]
        ax, ay = _at(xa, ya, end_a, stay, t)
        bx, by = _at(xb, yb, end_b, stay, t)
        if first_only and ax == bx and ay == by:
            out[0, 0], out[0, 1] = VERTEX, t
            return 1
        entry = t != prev_t + 1
        prev_t = t
        a_under_way = 0 < end_a and t <= end_a
        b_under_way = 0 < end_b and t <= end_b
        if entry or start < 0:
            ha, hb = ca[t if t < end_a else end_a], cb[t if t < end_b else end_b]
            if ha < 0 or hb < 0 or not (a_under_way and b_under_way):
                code = _NOT_JUDGED
            else:
                code = _CODE_OF_TURN[(hb - ha) % 4]
            start, breached = t, False
        elif breached:
            out[n - 1, 5] = t  # the episode with a breach goes on
        if code != _NOT_JUDGED and a_under_way and b_under_way:
            ha0, hb0 = ca[start if start < end_a else end_a], cb[start if start < end_b else end_b]
            if entry:
                bits = violation_bits(code, ha0, hb0, True, ax, ay, 0, 0, bx, by, 0, 0)
            else:
                pax, pay = _at(xa, ya, end_a, stay, t - 1)
                pbx, pby = _at(xb, yb, end_b, stay, t - 1)
                bits = violation_bits(code, ha0, hb0, False, ax, ay, pax, pay, bx, by, pbx, pby)
            if bits and not breached:
                breached = True
                if n == out.shape[0]:
                    return -1  # (no room: the caller runs the walk again with more)
                out[n, 0], out[n, 1], out[n, 2], out[n, 3], out[n, 4], out[n, 5] = BREACH, t, start, code, bits, t
                n += 1
                if first_only:
                    return n
        if first_only:
            nax, nay = _at(xa, ya, end_a, stay, t + 1)
            nbx, nby = _at(xb, yb, end_b, stay, t + 1)
            if nax != _GONE and (nax != ax or nay != ay) and nax == bx and nay == by and nbx == ax and nby == ay:
                out[0, 0], out[0, 1] = SWAP, t
                return 1
    return n
