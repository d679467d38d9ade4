"""The problem watch's first look at a whole fleet, compiled (numba): one call, not one per pair.

:class:`~comcore.planning.watch.ProblemWatch` starts from every pair of vessels that comes
within close-quarters range, with the steps at which it does, and each pair's first
problem. In Python that look is a vectorised sweep (or plain loops for a small fleet) and
a judgement per pair; compiled it is three kernels over the fleet's plans laid end to end
(``xs``, ``ys``, vessel ``r``'s cells at ``offsets[r]:offsets[r + 1]``, vessels by rank), run
in one call (:func:`fleet_first_look`):

- :func:`fleet_courses`: every plan's courses (:func:`~comcore.planning.tracks.courses_of`'s
  rule, written again — the tests hold the two equal);
- :func:`fleet_in_range`: per step, each vessel into a zone of at least 4 × 4 cells and matched
  with the vessels already entered in the 3 × 3 zones around hers (the close-quarters range is 2
  cells, so no pair is missed and each is found once a step), the pairs then sorted, their
  steps ascending — the answer of :func:`~comcore.planning.watch.in_range_steps`;
- :func:`fleet_first_problems`: :func:`~comcore.planning.search_kernel.pair_problems` on each
  pair's steps.

The work is the fleet's vessel-steps times the few vessels in a neighbourhood — a calm fleet's
look costs about what reading its plans does, which is what lets the solution list of a
conflict-free plan cost less than planning it (issue 5's sparse target).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from comcore.planning.borrowed import borrowed
from comcore.planning.fleet_arrays import zone_shift
from comcore.planning.search_kernel import (
    _CQ,
    _GONE,
    BREACH,
    NO_PROBLEM,
    SWAP,
    _at,
    _borrowed_fleet,
    _cell_at,
    _pair_walk,
    in_range,
    pair_problems,
)

__all__ = [
    "BAD_MOVE",
    "NO_RANKS",
    "course_array",
    "courses",
    "fleet_courses",
    "fleet_first_look",
    "fleet_first_problems",
    "fleet_in_range",
    "pair_breaches",
    "pair_first_look",
    "trial_first_problem",
    "vessel_problems",
]

#: ``courses(...)[0]`` when the plan has a move that is not to a 4-neighbour (``Track`` raises then).
BAD_MOVE = -2


#: No ranks (for a kernel's ``skip``: no vessel left out). Made once; the kernels only read it.
NO_RANKS = np.empty(0, np.int64)


def course_array(courses: list) -> np.ndarray:  # type: ignore[type-arg]
    """A list of courses (``Heading`` or ``None``) as the kernels' int64 array, ``-1`` for ``None``."""
    return np.array([-1 if c is None else int(c) for c in courses], np.int64)


@njit(cache=True)
def courses(xs, ys, heading):  # type: ignore[no-untyped-def]
    """The course at each step of the plan ``xs, ys`` (``courses_of``): the last move's heading,
    ``heading`` before the first move (``-1``, none: the first move's), ``-1`` throughout a plan
    with no move and no heading; ``[BAD_MOVE, ...]`` if a move is not to a 4-neighbour."""
    n = xs.shape[0]
    out = np.empty(n, np.int64)
    cur = heading
    for i in range(n):
        if i and (xs[i] != xs[i - 1] or ys[i] != ys[i - 1]):
            dx, dy = xs[i] - xs[i - 1], ys[i] - ys[i - 1]
            if dx == 0 and dy == 1:
                c = 0
            elif dx == 1 and dy == 0:
                c = 1
            elif dx == 0 and dy == -1:
                c = 2
            elif dx == -1 and dy == 0:
                c = 3
            else:
                out[0] = BAD_MOVE
                return out
            if cur < 0:
                out[:i] = c  # before the first move: the first move's course
            cur = c
        out[i] = cur
    return out


@njit(cache=True)
def fleet_courses(xs, ys, offsets, headings):  # type: ignore[no-untyped-def]
    """:func:`courses` of every plan, laid end to end as ``xs``, and ``bad``: the first plan with a bad
    move (-1 for none)."""
    out = np.empty(xs.shape[0], np.int64)
    bad = -1
    for r in range(offsets.shape[0] - 1):
        lo, hi = offsets[r], offsets[r + 1]
        cs = courses(xs[lo:hi], ys[lo:hi], headings[r])
        out[lo:hi] = cs
        if bad < 0 and hi > lo and cs[0] == BAD_MOVE:
            bad = r
    return out, bad


@njit(cache=True)
def fleet_in_range(xs, ys, offsets, stay, last):  # type: ignore[no-untyped-def]
    """Every pair of vessels ``a < b`` (ranks) within close-quarters range at some step ``0..last``:
    ``(pa, pb, cuts, ts)``, pair ``k`` being ``(pa[k], pb[k])`` at steps ``ts[cuts[k]:cuts[k + 1]]``
    (ascending), pairs in order. After her last step a vessel is moored on it (``stay``) or gone."""
    n = offsets.shape[0] - 1
    found = np.empty((3, max(1024, 4 * n)), np.int64)
    m, t = _pairs_by_step(xs, ys, offsets, stay, 0, last, found, 0)
    while t <= last:  # out of room at step t: twice the room, and on from that step (growing the
        bigger = np.empty((3, 2 * found.shape[1]), np.int64)  # array inside the loop made it 8 × slower)
        bigger[:, :m] = found[:, :m]
        found = bigger
        m, t = _pairs_by_step(xs, ys, offsets, stay, t, last, found, m)
    # By pair, each pair's steps ascending: found in step order, so a stable sort by the second
    # vessel then by the first (two counting passes: linear, where a merge sort was a third of this).
    by_b = _stable_by(found[1, :m], np.arange(m), n)
    order = _stable_by(found[0, :m], by_b, n)
    pa_all, pb_all, ts = found[0, :m][order], found[1, :m][order], found[2, :m][order]
    cuts = np.empty(m + 1, np.int64)
    pairs = 0
    for q in range(m):
        if q == 0 or pa_all[q] != pa_all[q - 1] or pb_all[q] != pb_all[q - 1]:
            cuts[pairs] = q
            pairs += 1
    cuts[pairs] = m
    pa, pb = np.empty(pairs, np.int64), np.empty(pairs, np.int64)
    for p in range(pairs):
        pa[p], pb[p] = pa_all[cuts[p]], pb_all[cuts[p]]
    return pa, pb, cuts[: pairs + 1].copy(), ts


@njit(cache=True)
def _stable_by(values, order, n):  # type: ignore[no-untyped-def]
    """``order`` (indices into ``values``, each of ``0..n-1``) rearranged by ``values[order]``,
    stably: a counting sort."""
    start = np.zeros(n + 1, np.int64)
    for q in range(order.shape[0]):
        start[values[order[q]] + 1] += 1
    for v in range(n):
        start[v + 1] += start[v]
    out = np.empty(order.shape[0], np.int64)
    for q in range(order.shape[0]):
        v = values[order[q]]
        out[start[v]] = order[q]
        start[v] += 1
    return out


@njit(cache=True)
def _pairs_by_step(xs, ys, offsets, stay, first, last, found, m):  # type: ignore[no-untyped-def]
    """The pairs within range, step by step from ``first``: ``(a, b, t)`` into the columns of ``found``
    after its first ``m``. Returns ``(m, t)``: how many there are then, and ``last + 1`` — or, when
    ``found`` is full, those of the steps before ``t`` and the step ``t`` to go on from."""
    n = offsets.shape[0] - 1
    cap = found.shape[1]
    x0, y0 = xs.min(), ys.min()
    width, height = xs.max() - x0 + 1, ys.max() - y0 + 1
    shift = zone_shift(width, height, n, 2)  # zones as the fleet arrays size them, 4 × 4 cells at least
    zx, zy = ((width - 1) >> shift) + 1, ((height - 1) >> shift) + 1
    head = np.full(zx * zy, -1, np.int64)
    stamp = np.full(zx * zy, -1, np.int64)  # the step a zone's list is of (older lists are empty)
    nxt = np.empty(n, np.int64)
    cx, cy = np.empty(n, np.int64), np.empty(n, np.int64)
    for t in range(first, last + 1):
        m_before = m
        for i in range(n):
            lo, hi = offsets[i], offsets[i + 1]
            if lo + t < hi:
                k = lo + t
            elif stay:
                k = hi - 1
            else:
                continue  # she has left
            x, y = xs[k], ys[k]
            cx[i], cy[i] = x, y
            gx, gy = (x - x0) >> shift, (y - y0) >> shift
            # (the zones the range reaches: two a side at most, zones being four cells at least)
            for qy in range(max(0, (y - y0 - _CQ) >> shift), min(zy - 1, (y - y0 + _CQ) >> shift) + 1):
                for qx in range(max(0, (x - x0 - _CQ) >> shift), min(zx - 1, (x - x0 + _CQ) >> shift) + 1):
                    z = qy * zx + qx
                    if stamp[z] != t:
                        continue
                    j = head[z]
                    while j >= 0:
                        if abs(cx[j] - x) <= _CQ and abs(cy[j] - y) <= _CQ:
                            if m == cap:
                                return m_before, t
                            found[0, m], found[1, m], found[2, m] = j, i, t
                            m += 1
                        j = nxt[j]
            z = gy * zx + gx
            if stamp[z] != t:
                stamp[z], head[z] = t, -1
            nxt[i], head[z] = head[z], i
    return m, last + 1


@njit(cache=True)
def fleet_first_problems(xs, ys, cs, offsets, stay, pa, pb, cuts, ts):  # type: ignore[no-untyped-def]
    """Each pair's first problem (``pair_problems``' row: kind, t, episode start, code, bits, end;
    kind ``NO_PROBLEM``, 0, for none) over its in-range steps from :func:`fleet_in_range`. The plans,
    held by the caller, are sliced from borrowed views (:mod:`~comcore.planning.borrowed`)."""
    xs, ys, cs, offsets, ts = borrowed(xs), borrowed(ys), borrowed(cs), borrowed(offsets), borrowed(ts)
    out = np.zeros((pa.shape[0], 6), np.int64)
    one = np.empty((1, 6), np.int64)  # (a pair's first problem: written here, not a new array a pair)
    for k in range(pa.shape[0]):
        a, b = pa[k], pb[k]
        la, ha, lb, hb = offsets[a], offsets[a + 1], offsets[b], offsets[b + 1]
        found = _pair_walk(
            xs[la:ha], ys[la:ha], cs[la:ha], ha - la - 1,
            xs[lb:hb], ys[lb:hb], cs[lb:hb], hb - lb - 1,
            stay, ts[cuts[k] : cuts[k + 1]], True, one,
        )  # fmt: skip
        if found:
            out[k] = one[0]
    return out


@njit(cache=True)
def fleet_first_look(xs, ys, offsets, headings, stay):  # type: ignore[no-untyped-def]
    """The three kernels in one call (a numba call costs ~2.5 µs and ~1 µs a returned array: a small
    fleet's look was mostly that): :func:`fleet_courses`, :func:`fleet_in_range` to the step after
    the last arrival, and :func:`fleet_first_problems`. Returns ``(courses, bad, pa, pb, rows)``,
    the pairs with a problem only (``pa[k] < pb[k]``, in pair order) and ``rows[k]`` the first
    problem of pair ``k``; ``bad`` the first plan with a bad move, and then no pairs (else -1)."""
    cs, bad = fleet_courses(xs, ys, offsets, headings)
    n = offsets.shape[0] - 1
    if n < 2 or bad >= 0:
        none = np.empty(0, np.int64)
        return cs, bad, none, none, np.empty((0, 6), np.int64)
    last = 0
    for r in range(n):
        last = max(last, offsets[r + 1] - offsets[r])  # (the last step of the longest plan, plus one)
    pa, pb, cuts, ts = fleet_in_range(xs, ys, offsets, stay, last)
    rows = fleet_first_problems(xs, ys, cs, offsets, stay, pa, pb, cuts, ts)
    keep = rows[:, 0] != NO_PROBLEM
    return cs, bad, pa[keep], pb[keep], rows[keep]


@njit(cache=True)
def pair_first_look(xa, ya, ha, xb, yb, hb, stay):  # type: ignore[no-untyped-def]
    """:func:`fleet_first_look` of two plans ``a < b`` (initial headings ``ha``, ``hb``; -1 for none),
    read where they are rather than laid end to end (the lay-out cost a pair's look more than its
    judgement), their courses not returned (a look of its own: its tracks are not kept). Returns
    ``(bad, row)``: the pair's first problem (kind ``NO_PROBLEM`` for none), and ``bad`` 1 or 2 if
    plan ``a`` or ``b`` has a move that is not to a 4-neighbour (then no problem), else 0."""
    ca, cb = courses(xa, ya, ha), courses(xb, yb, hb)
    row = np.zeros(6, np.int64)
    if ca.shape[0] and ca[0] == BAD_MOVE:
        return 1, row
    if cb.shape[0] and cb[0] == BAD_MOVE:
        return 2, row
    end_a, end_b = xa.shape[0] - 1, xb.shape[0] - 1
    steps = _steps_in_range(xa, ya, end_a, xb, yb, end_b, stay, max(end_a, end_b) + 1)  # (as fleet_in_range)
    if steps.shape[0]:
        rows = pair_problems(xa, ya, ca, end_a, xb, yb, cb, end_b, stay, steps, True)
        if rows.shape[0]:
            row[:] = rows[0]
    return 0, row


@njit(cache=True)
def pair_breaches(xa, ya, ca, end_a, xb, yb, cb, end_b, stay, last):  # type: ignore[no-untyped-def]
    """:func:`~comcore.planning.search_kernel.pair_problems` of every episode's first breach of two plans
    (courses ``ca``, ``cb``), over their steps in range up to ``last``: the departures report's look at a
    pair in one call (``ProblemWatch.breaches``; its steps found in Python were ~15 µs a pair, a plan
    padded to the horizon and read cell by cell)."""
    steps = _steps_in_range(xa, ya, end_a, xb, yb, end_b, stay, last)
    return pair_problems(xa, ya, ca, end_a, xb, yb, cb, end_b, stay, steps, False)


@njit(cache=True)
def _steps_in_range(xa, ya, end_a, xb, yb, end_b, stay, last):  # type: ignore[no-untyped-def]
    """The steps ``0..last`` at which two plans (last steps ``end_a``, ``end_b``) are within range;
    after her last step a vessel is moored on it (``stay``) or gone. On borrowed views of the plans
    (:mod:`~comcore.planning.borrowed`: the caller holds them; ``_at`` would count their references
    at every step)."""
    xa, ya, xb, yb = borrowed(xa), borrowed(ya), borrowed(xb), borrowed(yb)
    steps = np.empty(last + 1, np.int64)
    m = 0
    for t in range(last + 1):
        ax, ay = _at(xa, ya, end_a, stay, t)
        bx, by = _at(xb, yb, end_b, stay, t)
        if _close(ax, ay, bx, by):
            steps[m] = t
            m += 1
    return steps[:m]


@njit(cache=True)
def vessel_problems(fleet, sizes, stay, me, oxs, oys, ocs, own_end, first, last, skip):  # type: ignore[no-untyped-def]
    """The pairs of the vessel of rank ``me`` on the plan ``oxs, oys`` (courses ``ocs``, last step
    ``own_end``: her row of the fleet arrays, or a trial in its place) from step ``first`` on, in one
    call: every other vessel within range of her at some step ``first..last``
    (``search_kernel.in_range``'s answer) but those of ``skip`` (ranks), and each such pair's first
    problem (``pair_problems``) on its in-range steps from there — with, for a pair in range at
    ``first``, the run of steps in range just before it (walked back on the two plans), so that
    the episode is judged from its entry.

    Returns ``(partners, rows)``: the ranks of the other vessels whose pair with her has a problem,
    ascending, and ``rows[k]`` partner ``k``'s first problem. The fleet and her plan, held by the
    caller, are read through borrowed views (``search_kernel._borrowed_fleet``)."""
    fleet, oxs, oys, ocs = _borrowed_fleet(fleet), borrowed(oxs), borrowed(oys), borrowed(ocs)
    xs, ys, courses, ends = fleet[0], fleet[1], fleet[2], fleet[3]
    found_w, found_t = in_range(fleet, sizes, stay, me, oxs, oys, own_end, first, last)
    near, cuts, steps = _grouped(found_w, found_t, ends.shape[0])
    skipped = np.zeros(ends.shape[0], np.bool_)
    for i in range(skip.shape[0]):
        skipped[skip[i]] = True
    partners = np.empty(near.shape[0], np.int64)
    rows = np.empty((near.shape[0], 6), np.int64)
    one = np.empty((1, 6), np.int64)  # (a pair's first problem: written here, not a new array a pair)
    n = 0
    for k in range(near.shape[0]):
        w = near[k]
        if skipped[w]:
            continue
        ts = steps[cuts[k] : cuts[k + 1]]
        if first > 0 and ts[0] == first:
            t = first - 1
            while t >= 0 and _within(oxs, oys, own_end, xs, ys, ends, stay, w, t):
                t -= 1
            run = first - 1 - t  # in range at t + 1 .. first - 1 too
            if run > 0:
                longer = np.empty(run + ts.shape[0], np.int64)
                for i in range(run):
                    longer[i] = t + 1 + i
                longer[run:] = ts
                ts = longer
        if w < me:  # (ranks in id order: the pair's first vessel first)
            found = _pair_walk(xs[w], ys[w], courses[w], ends[w], oxs, oys, ocs, own_end, stay, ts, True, one)
        else:
            found = _pair_walk(oxs, oys, ocs, own_end, xs[w], ys[w], courses[w], ends[w], stay, ts, True, one)
        if found:
            partners[n] = w
            rows[n] = one[0]
            n += 1
    return partners[:n], rows[:n]


@njit(cache=True)
def trial_first_problem(  # type: ignore[no-untyped-def]
    fleet, sizes, stay, movers, txs, tys, tcs, offsets, lasts, mover_certified, certified
):
    """``ProblemWatch.earliest_if``'s look at a trial, in one call: the first problem, in the
    fleet-wide order (``watch._row_order``'s), among the pairs of the vessels that move (ranks
    ``movers``, ascending; mover ``k``'s trial plan at ``offsets[k]:offsets[k + 1]`` of ``txs, tys,
    tcs``, judged on her steps up to ``lasts[k]``) — with each vessel that does not move (as
    :func:`vessel_problems` finds them; not with the ``certified`` ranks if she is certified too)
    and with each other mover after her (not if both are certified), on her steps.

    Returns ``(found, a, b, row)``: whether there is one, its pair's ranks ``a < b``, and its row
    (``pair_problems``')."""
    xs, ys, ends = fleet[0], fleet[1], fleet[3]
    n_movers = movers.shape[0]
    zero = np.int64(0)
    best = (zero, zero, zero, zero, zero, zero)
    best_row = np.zeros(6, np.int64)
    found = False
    for k in range(n_movers):
        me, lo, hi = movers[k], offsets[k], offsets[k + 1]
        oxs, oys, ocs, own_end = txs[lo:hi], tys[lo:hi], tcs[lo:hi], hi - lo - 1
        skip = np.concatenate((movers, certified)) if mover_certified[k] else movers
        partners, rows = vessel_problems(fleet, sizes, stay, me, oxs, oys, ocs, own_end, 0, lasts[k], skip)
        for i in range(partners.shape[0]):
            w, t = partners[i], rows[i, 1]
            if w < me:
                ax, ay = _cell_at(xs, ys, ends, stay, w, t)
                key = _order_of(rows[i, 0], t, ax, ay, w, me)
            else:
                ax, ay = _at(oxs, oys, own_end, stay, t)
                key = _order_of(rows[i, 0], t, ax, ay, me, w)
            if not found or key < best:
                found, best = True, key
                best_row[:] = rows[i]
        for j in range(k + 1, n_movers):
            if mover_certified[k] and mover_certified[j]:
                continue
            lo2, hi2 = offsets[j], offsets[j + 1]
            pxs, pys, pcs, p_end = txs[lo2:hi2], tys[lo2:hi2], tcs[lo2:hi2], hi2 - lo2 - 1
            steps = np.empty(lasts[k] + 1, np.int64)
            m = 0
            for t in range(lasts[k] + 1):
                cx, cy = _at(oxs, oys, own_end, stay, t)
                dx, dy = _at(pxs, pys, p_end, stay, t)
                if _close(cx, cy, dx, dy):
                    steps[m] = t
                    m += 1
            if m == 0:
                continue
            out = pair_problems(oxs, oys, ocs, own_end, pxs, pys, pcs, p_end, stay, steps[:m], True)
            if out.shape[0]:
                ax, ay = _at(oxs, oys, own_end, stay, out[0, 1])
                key = _order_of(out[0, 0], out[0, 1], ax, ay, me, movers[j])
                if not found or key < best:
                    found, best = True, key
                    best_row[:] = out[0]
    return found, best[4], best[5], best_row


@njit(cache=True, inline="always")
def _order_of(kind, t, ax, ay, a, b):  # type: ignore[no-untyped-def]
    """``watch._row_order`` of a row of pair ``a < b`` (ranks: in id order), ``a`` in ``(ax, ay)`` at
    its step ``t``, as six integers: a breach has no cell (it is never compared with a conflict's)."""
    i64 = np.int64
    if kind == BREACH:
        return (i64(2 * t), i64(1), i64(0), i64(0), i64(a), i64(b))
    return (i64(2 * t + (kind == SWAP)), i64(0), i64(ax), i64(ay), i64(a), i64(b))


@njit(cache=True, inline="always")
def _within(oxs, oys, own_end, xs, ys, ends, stay, b, t):  # type: ignore[no-untyped-def]
    """Whether the vessel on ``oxs, oys`` and vessel ``b`` are both there and within close-quarters
    range at step ``t``."""
    ax, ay = _at(oxs, oys, own_end, stay, t)
    bx, by = _cell_at(xs, ys, ends, stay, b, t)
    return _close(ax, ay, bx, by)


@njit(cache=True, inline="always")
def _close(ax, ay, bx, by):  # type: ignore[no-untyped-def]
    """Whether two vessels at these cells (``_GONE``: left) are both there and within close-quarters range."""
    return ax != _GONE and bx != _GONE and -_CQ <= ax - bx <= _CQ and -_CQ <= ay - by <= _CQ


@njit(cache=True)
def _grouped(found_w, found_t, n_fleet):  # type: ignore[no-untyped-def]
    """``in_range``'s ``(others, steps)`` by vessel: ``(near, cuts, steps)``, the vessels ascending and
    vessel ``near[k]``'s steps ``steps[cuts[k]:cuts[k + 1]]`` ascending."""
    counts = np.zeros(n_fleet + 1, np.int64)
    for i in range(found_w.shape[0]):
        counts[found_w[i]] += 1
    near = np.flatnonzero(counts[:n_fleet])
    cuts = np.zeros(near.shape[0] + 1, np.int64)
    at = np.full(n_fleet, -1, np.int64)  # a partner's next free place in `steps`
    for k in range(near.shape[0]):
        cuts[k + 1] = cuts[k] + counts[near[k]]
        at[near[k]] = cuts[k]
    steps = np.empty(cuts[-1], np.int64)
    for i in range(found_w.shape[0]):  # (found in step order: each partner's steps ascend)
        w = found_w[i]
        steps[at[w]] = found_t[i]
        at[w] += 1
    return near, cuts, steps
