"""The earliest problem of a fleet's plan, kept up to date per plan change instead of re-swept.

Every problem — a vertex or swap conflict, or a close-quarters breach — belongs to one
pair of vessels, and a pair can only have one while the two are within close-quarters
range (a vertex conflict shares a cell, a swap is between adjacent cells). So the watch
keeps, for each pair that ever comes within range, the steps at which it does and the
pair's earliest problem, computed from the two plans alone; the fleet's earliest problem
is the least of the pairs', kept in a heap. Replacing one vessel's plan recomputes only
the pairs of that vessel: the cost of a change is the length of the plan changed, not
the size of the fleet.

The answers are those of :func:`~comcore.planning.problems.earliest_problem` (the whole
sweep), problem for problem: episodes are the maximal runs of in-range steps of a pair,
judged by the courses on entering them, and at one step a vertex conflict comes first,
then a breach, then a swap towards the next step (a property test holds the two
together). The one place the sweep and the pairwise reading could differ — two vessels
in one cell hiding one of them from the sweep at that step — never decides the answer:
that step's vertex conflict comes before every breach from it on.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Set
from heapq import heapify, heappop, heappush
from itertools import accumulate

from comcore.model.conflict import Conflict
from comcore.model.geometry import Cell
from comcore.planning import compiled
from comcore.planning.close_quarters import CQ_RANGE, NOT_JUDGED, Episode, entry_code, new_episode, step_violations
from comcore.planning.occupancy import FleetIndex
from comcore.planning.path_arrays import xy_arrays
from comcore.planning.problems import Problem
from comcore.planning.tracks import Track

__all__ = ["ProblemWatch", "judge_pair", "first_problem", "first_problems", "first_breaches"]

Pair = tuple[str, str]


class ProblemWatch:
    """The problems of the plans held by a :class:`FleetIndex`, pair by pair.

    Call :meth:`update` after every ``index.set(vid, ...)``. Only the pairs with a problem are
    kept (most pairs in range have none): a change rescans the changed vessel's plan from where it
    changed against the others — one compiled call — and touches only the pairs that had or have
    one.
    """

    def __init__(self, index: FleetIndex, first: Mapping[Pair, Problem] | None = None) -> None:
        """``first``: each pair's first problem in the index's plans, pairs without one left out,
        if the caller has looked already (as the Python look below would find them)."""
        self.index = index
        self.best: dict[Pair, Problem] = {}
        self._rows: dict[Pair, list[int]] = {}  # pairs' first problems as compiled rows, made Problems when read
        self._with: dict[str, set[str]] = {}  # the vessels each has a problem with
        self._at: dict[Pair, int] = {}  # the last step each pair's first problem reads (a swap's: the next)
        self._version: dict[Pair, int] = {}  # moved on whenever a pair's problem is entered or dropped
        self._heap: list[tuple[tuple, Pair, int]] = []  # type: ignore[type-arg]
        # The first look at the whole fleet is vectorised or compiled (and needs none of the
        # index's tables, which a plan without conflicts never builds); changes then use them.
        if first is None and compiled.on() and len(index.tracks) > 1:
            self._record_first(_first_look_compiled(index.tracks, index.stay))
            return
        for pair, problem in (first_problems(index.tracks, index.stay) if first is None else first).items():
            self._record(pair, problem)

    def update(self, vid: str, old: Track | None = None) -> None:
        """Recompute the pairs of ``vid``, whose plan has just changed in the index.

        With ``old`` (her plan before the change) only the rest of the new plan from the first step
        where the two differ is scanned (a replan keeps a prefix): a pair whose first problem reads
        only steps before that one keeps it (nothing before it changed either), and a pair in
        range at that step is judged from the entry of its episode."""
        tr = self.index.tracks.get(vid)
        first = _unchanged_until(old, tr) if old is not None and tr is not None else 0
        keep = set()
        for w in self._with.pop(vid, ()):
            pair = (vid, w) if vid < w else (w, vid)
            if self._at[pair] < first:
                keep.add(w)  # (still the pair's first problem)
                continue
            self._with[w].discard(vid)
            self.best.pop(pair, None)
            self._rows.pop(pair, None)
            del self._at[pair]
            self._version[pair] += 1
        if keep:
            self._with[vid] = keep
        if tr is not None:
            self._scan(vid, first, keep)

    def earliest(self, certified: Set[str]) -> Problem | None:
        """The first problem in time among pairs with at least one uncertified vessel.

        A pair found with both vessels certified is dropped for good: certification only
        grows, and a certified vessel's plan no longer changes.
        """
        heap = self._heap
        while heap:
            _, pair, version = heap[0]
            if self._version.get(pair) != version or (pair[0] in certified and pair[1] in certified):
                heappop(heap)
                continue
            return self._problem(pair)
        return None

    def reopen(self) -> None:
        """Every pair's problem eligible again, as in a watch started now on the index's plans: the
        heap made afresh from the pairs' problems it keeps (:meth:`earliest` drops a pair of two
        certified vessels from the heap, not its problem). A round of mending (``repair``, step 4)
        starts so, with every vessel uncertified: a new watch's first look at the whole fleet
        found the same pairs and problems, at a fleet's cost (100 vessels on 32 × 32: ~1.5 ms)."""
        tracks = self.index.tracks
        heap = [(_order(p), pair, self._version[pair]) for pair, p in self.best.items()]
        heap += [
            (_row_order(*pair, tracks[pair[0]], row), pair, self._version[pair]) for pair, row in self._rows.items()
        ]
        heapify(heap)
        self._heap = heap

    def problems(self) -> dict[Pair, Problem]:
        """Every pair's first problem (pairs without one left out)."""
        return {pair: self._problem(pair) for pair in sorted(self.best.keys() | self._rows.keys())}

    def _problem(self, pair: Pair) -> Problem:
        problem = self.best.get(pair)
        if problem is None:  # (judged compiled: made now)
            a, b = pair
            tracks = self.index.tracks
            problem = _problem_of_row(a, b, tracks[a], tracks[b], self._rows.pop(pair))
            assert problem is not None
            self.best[pair] = problem
        return problem

    def earliest_if(self, changed: Mapping[str, Track], certified: Set[str], until: int) -> Problem | None:
        """What :meth:`earliest` would answer if the vessels of ``changed`` had those tracks — when
        that problem's ``key[0]`` is at most ``until``; else ``None``. Nothing is changed: a trial
        plan that brings a problem earlier is refused without being entered (and taken out again).

        The pairs of the changed vessels are judged on their steps up to ``until // 2`` only (a
        problem at step ``t`` has ``key[0]`` of ``2t`` or ``2t + 1``); the other pairs' earliest
        problem is read from the heap.
        """
        index, heap = self.index, self._heap
        index.ensure_built()
        # The other pairs: the first live entry of the heap not of a changed vessel.
        aside = []
        other: Problem | None = None
        while heap:
            entry = heap[0]
            _, pair, version = entry
            if self._version.get(pair) != version or (pair[0] in certified and pair[1] in certified):
                heappop(heap)  # dead for good, as in `earliest`
                continue
            if pair[0] in changed or pair[1] in changed:
                aside.append(heappop(heap))
                continue
            other = self._problem(pair)
            break
        for entry in aside:
            heappush(heap, entry)
        found = [] if other is None else [other]
        # The changed vessels' pairs, judged anew on the steps that matter.
        last_step = until // 2
        tracks = index.tracks
        movers = sorted(changed)
        # Under stay a moored vessel is there to the fleet's horizon — with the trial entered, that
        # takes in every changed plan's end, the other movers' too (a mover moored early is met by
        # one that arrives later: judged to her own horizon only, that meeting was missed).
        moored_to = max([index.horizon, *(tr.end + 1 for tr in changed.values())]) if index.stay else None
        lasts = [min(changed[v].end if moored_to is None else moored_to, last_step) for v in movers]
        if movers and compiled.on() and all(v in tracks for v in movers):
            problem = self._trial_compiled(changed, movers, certified, lasts)
            if problem is not None:
                found.append(problem)
        else:
            found.extend(self._trial_python(changed, movers, certified, lasts))
        if not found:
            return None
        best = min(found, key=_order)
        return best if best.key[0] <= until else None

    def _trial_python(
        self, changed: Mapping[str, Track], movers: list[str], certified: Set[str], lasts: list[int]
    ) -> Iterator[Problem]:
        """For :meth:`earliest_if`: each pair's first problem of the changed vessels (``movers``, in
        order) on their trial tracks, mover ``i`` up to her step ``lasts[i]`` — with the others as
        they are, and with each other as they would be (not two certified ones)."""
        index = self.index
        tracks = index.tracks
        for i, v in enumerate(movers):
            tr = changed[v]
            window = range(lasts[i] + 1)
            steps = _in_range_steps_of(index, v, tr, window, {}, skip=changed)  # the others as they are
            for t in window:  # and the other changed vessels as they would be
                c = tr.cell(t)
                if c is None:
                    continue
                for w in movers[i + 1 :]:
                    d = changed[w].cell(t)
                    if d is not None and abs(c[0] - d[0]) <= CQ_RANGE and abs(c[1] - d[1]) <= CQ_RANGE:
                        steps.setdefault(w, []).append(t)
            for w, ts in steps.items():  # (each in step order)
                if v in certified and w in certified:
                    continue
                a, b = (v, w) if v < w else (w, v)
                problem = first_problem(a, b, changed.get(a) or tracks[a], changed.get(b) or tracks[b], ts)
                if problem is not None:
                    yield problem

    def _trial_compiled(
        self, changed: Mapping[str, Track], movers: list[str], certified: Set[str], lasts: list[int]
    ) -> Problem | None:
        """For :meth:`earliest_if`: the first problem of the pairs :meth:`_trial_python` judges, in one
        compiled call (:func:`look_kernel.trial_first_problem`)."""
        k = compiled.loops()  # (numba: imported on first use)
        np, index = k.np, self.index
        fleet = k.fleet_arrays.arrays_of(index)
        trials = [changed[v] for v in movers]
        arrays = [tr.arrays() for tr in trials]
        xs, ys, cs = (np.concatenate([a[i] for a in arrays]) for i in range(3))
        offsets = np.array([0, *accumulate(tr.end + 1 for tr in trials)], np.int64)
        movers_certified = [v in certified for v in movers]
        # The certified ranks are read only for a certified mover: the paper's manoeuvre, the one
        # caller, is tried on uncertified vessels alone, and a crowd certifies hundreds.
        ranks = sorted(fleet.rank[v] for v in certified if v in fleet.rank) if any(movers_certified) else []
        found, a, b, row = k.look_kernel.trial_first_problem(
            fleet.kernel_args(), fleet.kernel_sizes(), index.stay, np.array([fleet.rank[v] for v in movers], np.int64),
            xs, ys, cs, offsets, np.array(lasts, np.int64), np.array(movers_certified, np.bool_),
            np.array(ranks, np.int64),
        )  # fmt: skip
        if not found:
            return None
        ida, idb = fleet.ids[a], fleet.ids[b]
        tracks = index.tracks
        return _problem_of_row(ida, idb, changed.get(ida) or tracks[ida], changed.get(idb) or tracks[idb], row.tolist())

    def pairs(self) -> list[tuple[Pair, list[int]]]:
        """Every pair that comes within range in the index's plans now, with its in-range steps, in
        pair order (a look at the whole fleet: the watch keeps only the pairs with a problem)."""
        tracks = self.index.tracks
        if compiled.on() and len(tracks) > 1:
            ids, _, (pa, pb, cuts, ts) = _fleet_in_range_compiled(tracks, self.index.stay)
            steps, at = ts.tolist(), cuts.tolist()
            return [
                ((ids[a], ids[b]), steps[at[k] : at[k + 1]])
                for k, (a, b) in enumerate(zip(pa.tolist(), pb.tolist(), strict=True))
            ]
        return sorted(in_range_steps(tracks, self.index.stay).items())

    def breaches(self) -> list[Episode]:
        """The first breach of each episode with one, of every pair in the index's plans now
        (:func:`first_breaches` of every pair of :meth:`pairs`, in pair order). Only the pairs the
        watch holds a problem for are judged: a pair with a breach has a first problem."""
        tracks, stay = self.index.tracks, self.index.stay
        last = max(tr.end for tr in tracks.values()) + 1 if tracks else 0  # (under stay: as `pairs`)
        out = []
        held = sorted(self.best.keys() | self._rows.keys())
        if compiled.on():  # each pair's steps in range and its walk in one call
            pair_breaches = compiled.loops().look_kernel.pair_breaches
            for a, b in held:
                ta, tb = tracks[a], tracks[b]
                rows = pair_breaches(*ta.arrays(), ta.end, *tb.arrays(), tb.end, stay, last)
                out.extend(_episode_of_row(a, b, row) for row in rows.tolist())
            return out
        for a, b in held:
            steps = _in_range_steps_small(tracks, [a, b], stay, last).get((a, b), [])
            out.extend(first_breaches(a, b, tracks[a], tracks[b], steps))
        return out

    def _scan(self, v: str, first: int = 0, keep: Set[str] = frozenset()) -> None:
        """Judge ``v``'s pairs on her plan from step ``first`` on (see :meth:`update`), but those with
        the vessels of ``keep``."""
        index = self.index
        index.ensure_built()  # (before the horizon is read: entering the plans sets it)
        tr = index.tracks[v]
        last = index.horizon if index.stay else tr.end  # moored (stay): present to the horizon and beyond
        if compiled.on():  # the scan and every pair's judgement in one call
            self._scan_compiled(v, first, last, keep)
            return
        tracks = index.tracks
        for w, steps in _in_range_steps_of(index, v, tr, range(first, last + 1), {}, skip=keep).items():
            if first and steps[0] == first:
                steps = _run_before(tr, tracks[w], first) + steps
            a, b = (v, w) if v < w else (w, v)
            problem = first_problem(a, b, tracks[a], tracks[b], steps)
            if problem is not None:
                self._record((a, b), problem)

    def _scan_compiled(self, v: str, first: int, last: int, keep: Set[str]) -> None:
        """:meth:`_scan` by :func:`look_kernel.vessel_problems` on the fleet arrays."""
        for pair, row in self._rows_of(v, self.index.tracks[v], first, last, keep):
            self._record(pair, row)

    def _rows_of(self, v: str, tr: Track, first: int, last: int, skip: Set[str]) -> Iterator[tuple[Pair, list[int]]]:
        """The pairs of ``v`` on track ``tr`` (hers in the index, or a trial) with a problem at steps
        ``first..last`` (see :meth:`update`), but those with the vessels of ``skip``, and each one's
        first problem as a row: :func:`look_kernel.vessel_problems` on the fleet arrays, one call."""
        k = compiled.loops()  # (numba: imported on first use)
        fleet = k.fleet_arrays.arrays_of(self.index)
        ids, rank = fleet.ids, fleet.rank
        skipped = k.np.array([rank[w] for w in skip if w in rank], k.np.int64) if skip else k.look_kernel.NO_RANKS
        partners, rows = k.look_kernel.vessel_problems(
            fleet.kernel_args(), fleet.kernel_sizes(), self.index.stay, rank[v], *tr.arrays(), tr.end, first, last,
            skipped,
        )  # fmt: skip
        for w, row in zip(partners.tolist(), rows.tolist(), strict=True):
            wid = ids[w]
            yield ((v, wid) if v < wid else (wid, v)), row

    def _record_first(self, found: Iterable[tuple[Pair, list[int]]]) -> None:
        """:meth:`_record` of every pair's first problem (as a compiled row) of the first look, into
        an empty watch: the heap made at once (a crowd has hundreds)."""
        self._heap.extend(self._entered(pair, row) for pair, row in found)
        heapify(self._heap)

    def _record(self, pair: Pair, problem: Problem | list[int]) -> None:
        """Enter ``pair``'s first problem: a :class:`Problem`, or a row of the compiled judgement
        (:func:`search_kernel.pair_problems`), made a problem only if it is read (most are not)."""
        heappush(self._heap, self._entered(pair, problem))

    def _entered(self, pair: Pair, problem: Problem | list[int]) -> tuple[tuple, Pair, int]:  # type: ignore[type-arg]
        """:meth:`_record` but the heap: the pair's problem entered, and its heap entry returned."""
        a, b = pair
        self._with.setdefault(a, set()).add(b)
        self._with.setdefault(b, set()).add(a)
        version = self._version.get(pair, 0) + 1
        self._version[pair] = version
        if isinstance(problem, Problem):
            self.best[pair] = problem
            self._at[pair] = (problem.key[0] + 1) // 2  # (key[0]: 2t, or 2t + 1 for a swap from t to t + 1)
            return (_order(problem), pair, version)
        self._rows[pair] = problem
        self._at[pair] = problem[1] + (problem[0] == SWAP)
        return (_row_order(a, b, self.index.tracks[a], problem), pair, version)


def _unchanged_until(old: Track, new: Track) -> int:
    """A step before which ``new`` reads as ``old`` to a judge — the same cells, the same courses
    (with no initial heading, a vessel's course before her first move is that move's: unchanged
    only if she made it before the plans differ), under way alike (a plan of one cell never is)."""
    if old.end == 0 or new.end == 0:
        return 0
    first = old.agrees_until(new)
    if old.heading is None:
        path = old.path
        moved = next((t for t in range(1, first) if path[t] != path[t - 1]), None)
        if moved is None:
            return 0
    return first


def _run_before(ta: Track, tb: Track, first: int) -> list[int]:
    """The steps just before ``first`` at which the two are within range, back to the first of the run."""
    t = first - 1
    while t >= 0:
        ca, cb = ta.cell(t), tb.cell(t)
        if ca is None or cb is None or abs(ca[0] - cb[0]) > CQ_RANGE or abs(ca[1] - cb[1]) > CQ_RANGE:
            break
        t -= 1
    return list(range(t + 1, first))


def _in_range_steps_of(
    index: FleetIndex, v: str, tr: Track, steps: range, found: dict[str, list[int]], skip: Set[str] = frozenset()
) -> dict[str, list[int]]:
    """``found``, with the ``steps`` at which each other vessel (but those in ``skip``) is within range
    of ``v`` on track ``tr``, appended in order (compiled if it may: :func:`search_kernel.in_range`)."""
    if compiled.on():
        return _in_range_steps_compiled(index, v, tr, steps, found, skip)
    if not index.keep_tables:  # (a pair whose searches run compiled: the plans read, no tables built)
        return _in_range_steps_direct(index.tracks, v, tr, steps, found, skip)
    near_of = index.near_of
    for t in steps:
        c = tr.cell(t)
        if c is None:
            continue
        ws = near_of(c, t, v)
        if ws:
            for w in ws:
                if w not in skip:
                    found.setdefault(w, []).append(t)
    return found


def _in_range_steps_direct(
    tracks: Mapping[str, Track], v: str, tr: Track, steps: range, found: dict[str, list[int]], skip: Set[str]
) -> dict[str, list[int]]:
    """:func:`_in_range_steps_of` read off the other plans themselves, step by step (the index's
    ``near_of`` without its tables: a vessel is in her last cell after it under ``stay``, gone under
    ``leave``, as there; the answer in the same order). Cheaper than building the tables for a
    few vessels."""
    others = [(w, tracks[w]) for w in sorted(tracks) if w != v and w not in skip]
    r = CQ_RANGE
    for t in steps:
        c = tr.cell(t)
        if c is None:
            continue
        x, y = c
        for w, tw in others:
            d = tw.cell(t)
            if d is not None and -r <= d[0] - x <= r and -r <= d[1] - y <= r:
                found.setdefault(w, []).append(t)
    return found


def _in_range_steps_compiled(
    index: FleetIndex, v: str, tr: Track, steps: range, found: dict[str, list[int]], skip: Set[str]
) -> dict[str, list[int]]:
    if not steps:
        return found
    k = compiled.loops()  # (numba: imported on first use)
    fleet = k.fleet_arrays.arrays_of(index)
    xs, ys, _ = tr.arrays()
    ws, ts = k.search_kernel.in_range(
        fleet.kernel_args(),
        fleet.kernel_sizes(),
        index.stay,
        fleet.rank.get(v, -1),
        xs,
        ys,
        tr.end,
        steps[0],
        steps[-1],
    )
    ids = fleet.ids
    for w, t in zip(ws.tolist(), ts.tolist(), strict=True):
        wid = ids[w]
        if wid not in skip:
            found.setdefault(wid, []).append(t)
    return found


def _first_look_compiled(tracks: Mapping[str, Track], stay: bool) -> list[tuple[Pair, list[int]]]:
    """Every pair with a problem, and its first problem's row — the answers of
    :func:`in_range_steps` and :func:`first_problem`, from :func:`look_kernel.fleet_first_look` in
    one call for the fleet. The tracks that had no arrays take views of the fleet's."""
    k = compiled.loops()  # (numba: imported on first use)
    ids, fleet, (xs, ys, offsets, headings) = _laid_out(tracks)
    cs, bad, pa, pb, rows = k.look_kernel.fleet_first_look(xs, ys, offsets, headings, stay)
    _adopted(fleet, xs, ys, cs, offsets, bad)
    return [((ids[a], ids[b]), row) for a, b, row in zip(pa.tolist(), pb.tolist(), rows.tolist(), strict=True)]


def _fleet_in_range_compiled(tracks: Mapping[str, Track], stay: bool):  # type: ignore[no-untyped-def]
    """``(ids, (xs, ys, courses, offsets), (pa, pb, cuts, ts))``: the fleet's plans laid end to end
    and :func:`look_kernel.fleet_in_range` on them (``in_range_steps``' answer, by rank)."""
    look_kernel = compiled.loops().look_kernel  # (numba: imported on first use)
    ids, fleet, (xs, ys, offsets, headings) = _laid_out(tracks)
    cs, bad = look_kernel.fleet_courses(xs, ys, offsets, headings)
    _adopted(fleet, xs, ys, cs, offsets, bad)
    last = max(tr.end for tr in fleet) + 1
    return ids, (xs, ys, cs, offsets), look_kernel.fleet_in_range(xs, ys, offsets, stay, last)


def _laid_out(tracks: Mapping[str, Track]):  # type: ignore[no-untyped-def]
    """``(ids, fleet, (xs, ys, offsets, headings))``: the tracks by rank (the ids sorted), their plans
    laid end to end and their initial headings (-1 for none), as the look kernels read them."""
    k = compiled.loops()
    ids = sorted(tracks)
    fleet = [tracks[v] for v in ids]
    xs, ys, offsets = k.quick_checks.flat([tr.path for tr in fleet])
    headings = k.np.array([-1 if tr.heading is None else int(tr.heading) for tr in fleet], k.np.int64)
    return ids, fleet, (xs, ys, offsets, headings)


def _adopted(fleet: list[Track], xs, ys, cs, offsets, bad: int) -> None:  # type: ignore[no-untyped-def]
    """The tracks without arrays given views of the fleet's; if plan ``bad`` (>= 0) has a move that is
    not to a 4-neighbour, raised as the Python look would."""
    if bad >= 0:
        fleet[bad].courses  # noqa: B018 (raises)
    bounds = offsets.tolist()
    for tr, lo, hi in zip(fleet, bounds, bounds[1:], strict=False):
        if tr._arrays is None:
            tr.adopt(xs[lo:hi], ys[lo:hi], cs[lo:hi])


def in_range_steps(tracks: Mapping[str, Track], stay: bool) -> dict[Pair, list[int]]:
    """Every pair of vessels that come within close-quarters range, with the steps they do.

    Vectorised: every (step, cell) of every plan goes into 4 × 4-cell zones, and each is
    matched with those in its own zone and the four zones after it (so each pair of zones
    once). Under ``stay`` a vessel is present on her goal up to the step after the last
    vessel arrives (later, nothing changes)."""
    ids = sorted(tracks)
    if len(ids) < 2:
        return {}
    last = max(tracks[v].end for v in ids) + 1
    if len(ids) * (len(ids) - 1) // 2 * (last + 1) <= _SMALL:  # pairs × steps: the plain loops' work
        return _in_range_steps_small(tracks, ids, stay, last)
    import numpy as np

    rows = []
    for i, v in enumerate(ids):
        tr = tracks[v]
        cells = np.asarray(tr.path, dtype=np.int64).reshape(-1, 2)
        if stay:
            cells = np.concatenate([cells, np.repeat(cells[-1:], last - tr.end, axis=0)])
        n = len(cells)
        rows.append(np.column_stack([np.arange(n), cells, np.full(n, i)]))
    t, x, y, who = np.concatenate(rows).T
    zx, zy = (x >> 2) + 1, (y >> 2) + 1  # zones, shifted so that a neighbour's index is never negative
    nzy = int(zy.max()) + 2
    nzx = int(zx.max()) + 2
    key = (t * nzx + zx) * nzy + zy
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    found_t, found_a, found_b = [], [], []
    for ox, oy in ((0, 0), (0, 1), (1, -1), (1, 0), (1, 1)):
        q = key + ox * nzy + oy
        lo = np.searchsorted(sorted_key, q, "left")
        count = np.searchsorted(sorted_key, q, "right") - lo
        total = int(count.sum())
        if total == 0:
            continue
        src = np.repeat(np.arange(len(key)), count)
        first = np.repeat(lo - (np.cumsum(count) - count), count)
        dst = order[first + np.arange(total)]
        ok = (np.abs(x[src] - x[dst]) <= CQ_RANGE) & (np.abs(y[src] - y[dst]) <= CQ_RANGE)
        ok &= who[src] < who[dst] if (ox, oy) == (0, 0) else who[src] != who[dst]
        src, dst = src[ok], dst[ok]
        found_t.append(t[src])
        found_a.append(np.minimum(who[src], who[dst]))
        found_b.append(np.maximum(who[src], who[dst]))
    if not found_t:
        return {}
    ts, a_s, b_s = np.concatenate(found_t), np.concatenate(found_a), np.concatenate(found_b)
    if not len(ts):
        return {}
    pair_key = a_s * len(ids) + b_s
    order = np.lexsort((ts, pair_key))
    pair_key, ts = pair_key[order], ts[order]
    cuts = np.flatnonzero(np.diff(pair_key)) + 1
    out: dict[Pair, list[int]] = {}
    for keys, steps in zip(np.split(pair_key, cuts), np.split(ts, cuts), strict=True):
        a, b = divmod(int(keys[0]), len(ids))
        out[(ids[a], ids[b])] = steps.tolist()
    return out


def _order(p: Problem) -> tuple:  # type: ignore[type-arg]
    """The fleet-wide order of problems (that of the sweep): conflicts by their key, a breach at
    ``t`` after the vertex conflicts at ``t`` and before the swaps towards ``t + 1``."""
    if p.conflict is not None:
        c = p.conflict
        return (c.key[0], 0, c.key[1], c.key[2], c.key[3])
    return (p.key[0], 1, p.key[2], p.key[3])


# The kinds of search_kernel.pair_problems' rows (that module imports numba: not imported here).
NO_PROBLEM, VERTEX, BREACH, SWAP = 0, 1, 2, 3
_RULES = ((1, "14", "starboard"), (2, "15", "ahead"), (4, "17", "stand-on"))  # search_kernel's breach bits


def first_problems(tracks: Mapping[str, Track], stay: bool) -> dict[Pair, Problem]:
    """Each pair's first problem in the plans of ``tracks``, pairs without one left out (the
    watch's first look as it runs in Python)."""
    found = {}
    for (a, b), steps in in_range_steps(tracks, stay).items():
        problem = first_problem(a, b, tracks[a], tracks[b], steps)
        if problem is not None:
            found[(a, b)] = problem
    return found


def first_problems_compiled(tracks: Mapping[str, Track], stay: bool) -> dict[Pair, Problem]:
    """:func:`first_problems` by the compiled first look, whether or not the loops run compiled here
    (a pair's solution list runs in Python, its look in one kernel call on the two plans' arrays:
    :func:`look_kernel.pair_first_look`; a pair's tracks are left without arrays)."""
    if len(tracks) != 2:
        return {
            (a, b): _problem_of_row(a, b, tracks[a], tracks[b], row)
            for (a, b), row in _first_look_compiled(tracks, stay)
        }  # type: ignore[misc]
    a, b = sorted(tracks)
    ta, tb = tracks[a], tracks[b]
    (xa, ya), (xb, yb) = xy_arrays(ta.path), xy_arrays(tb.path)
    ha, hb = -1 if ta.heading is None else int(ta.heading), -1 if tb.heading is None else int(tb.heading)
    bad, row = compiled.loops().look_kernel.pair_first_look(xa, ya, ha, xb, yb, hb, stay)
    if bad:
        (ta, tb)[bad - 1].courses  # noqa: B018 (not a move of one cell: raises, as the Python look would)
    problem = _problem_of_row(a, b, ta, tb, row.tolist())
    return {} if problem is None else {(a, b): problem}


def first_problem(a: str, b: str, ta: Track, tb: Track, steps: list[int]) -> Problem | None:
    """``judge_pair(a, b, ta, tb, steps, first_only=True)[1]`` — compiled if it may
    (:func:`search_kernel.pair_problems`, the same walk)."""
    if not compiled.on():
        return judge_pair(a, b, ta, tb, steps, first_only=True)[1]
    rows = _pair_rows(ta, tb, steps, first_only=True)
    return _problem_of_row(a, b, ta, tb, rows[0].tolist()) if len(rows) else None


def _row_order(a: str, b: str, ta: Track, row: list[int]) -> tuple:  # type: ignore[type-arg]
    """``_order(_problem_of_row(a, b, ta, tb, row))``, without making the problem."""
    kind, t = row[0], row[1]
    if kind == BREACH:
        return (2 * t, 1, a, b)
    return (2 * t + (kind == SWAP), 0, ta.cell(t), a, b)


def _problem_of_row(a: str, b: str, ta: Track, tb: Track, row: list[int]) -> Problem | None:
    """The problem of a row of :func:`search_kernel.pair_problems` (``None`` for ``NO_PROBLEM``)."""
    kind, t, start, code, bits, _ = row
    if kind == NO_PROBLEM:
        return None
    ca, cb = ta.cell(t), tb.cell(t)
    assert ca is not None and cb is not None
    if kind == VERTEX:
        return _vertex_problem(a, b, t, ca)
    if kind == BREACH:
        ep = new_episode(a, b, start, code)
        ep.end = t
        ep.breaches = [(t, rule, what) for bit, rule, what in _RULES if bits & bit]
        return _breach_problem(a, b, t, ta, ep, *ep.breaches[0][1:])
    return _swap_problem(a, b, t, ca, cb)


def _vertex_problem(a: str, b: str, t: int, cell: Cell) -> Problem:
    c = Conflict.vertex(t, cell, a, b)
    return Problem((c.key[0], 0, a, b), t, cell, (a, b), c.kind.value, conflict=c)


def _swap_problem(a: str, b: str, t: int, ca: Cell, cb: Cell) -> Problem:
    c = Conflict.swap(t, a, ca, b, cb)
    return Problem((c.key[0], 0, a, b), t, c.cell, (a, b), c.kind.value, conflict=c)


def _breach_problem(a: str, b: str, t: int, ta: Track, ep: Episode, rule: str, what: str) -> Problem:
    """A close-quarters breach at ``t`` in episode ``ep``, placed at ``a``'s cell."""
    return Problem(
        (2 * t, 1, a, b), t, ta.path[min(t, ta.end)], (a, b), "close-quarters", episode=ep, rule=rule, what=what
    )


def first_breaches(a: str, b: str, ta: Track, tb: Track, steps: list[int]) -> list[Episode]:
    """The judged episodes of ``judge_pair(a, b, ta, tb, steps, first_only=False)`` that have a breach,
    each with her first breach alone (all a report of departures needs) — compiled if it may."""
    if not compiled.on():
        episodes = [ep for ep in judge_pair(a, b, ta, tb, steps, first_only=False)[0] if ep.judged and not ep.compliant]
        for ep in episodes:
            del ep.breaches[1:]
        return episodes
    return [_episode_of_row(a, b, row) for row in _pair_rows(ta, tb, steps, first_only=False).tolist()]


def _episode_of_row(a: str, b: str, row: list[int]) -> Episode:
    """The breach episode of a ``BREACH`` row of :func:`search_kernel.pair_problems`, her first breach alone."""
    _, t, start, code, bits, end = row
    ep = new_episode(a, b, start, code)
    ep.end = end
    _, rule, what = next(r for r in _RULES if bits & r[0])
    ep.breaches = [(t, rule, what)]
    return ep


def _pair_rows(ta: Track, tb: Track, steps: list[int], *, first_only: bool):  # type: ignore[no-untyped-def]
    k = compiled.loops()  # (numba: imported on first use)
    xa, ya, ca = ta.arrays()
    xb, yb, cb = tb.arrays()
    return k.search_kernel.pair_problems(
        xa, ya, ca, ta.end, xb, yb, cb, tb.end, ta.stay, k.np.asarray(steps, k.np.int64), first_only
    )


def judge_pair(
    a: str, b: str, ta: Track, tb: Track, steps: list[int], *, first_only: bool
) -> tuple[list[Episode], Problem | None]:
    """The close-quarters episodes of ``a < b`` over their in-range ``steps``, and the pair's
    first problem. With ``first_only`` the walk stops at that problem and keeps no episodes (the
    list is empty; a breach's problem carries its episode as far as it went)."""
    episodes: list[Episode] = []
    first: Problem | None = None
    ep: Episode | None = None  # the episode walked (with first_only none is kept: one is made for a breach)
    start = -1  # its first step
    code = NOT_JUDGED
    ha0 = hb0 = None  # the courses on entering it
    prev_t = -2
    end_a, end_b = ta.end, tb.end
    for t in steps:
        ca, cb = ta.cell(t), tb.cell(t)
        assert ca is not None and cb is not None
        if ca == cb and first is None:
            first = _vertex_problem(a, b, t, ca)
            if first_only:
                return episodes, first
        entry = t != prev_t + 1
        prev_t = t
        under_way = 0 < end_a and t <= end_a and 0 < end_b and t <= end_b  # (both: Track.under_way)
        if entry or start < 0:
            ha0, hb0 = ta.course(t), tb.course(t)
            code = entry_code(ha0, hb0, under_way, under_way)
            start = t
            if not first_only:
                ep = new_episode(a, b, t, code)
                episodes.append(ep)
        if ep is not None:
            ep.end = t
        if code != NOT_JUDGED and under_way:
            assert ha0 is not None and hb0 is not None
            if entry:
                found = step_violations(code, ha0, hb0, None, ca, None, cb)
            else:
                found = step_violations(code, ha0, hb0, ta.cell(t - 1), ca, tb.cell(t - 1), cb)
            if found:
                breached = ep
                if breached is None:  # (first_only: the episode as far as it goes, for the problem)
                    breached = new_episode(a, b, start, code)
                    breached.end = t
                for rule, what in found:
                    breached.breaches.append((t, rule, what))
                if first is None:
                    first = _breach_problem(a, b, t, ta, breached, *found[0])
                    if first_only:
                        return episodes, first
        na, nb = ta.cell(t + 1), tb.cell(t + 1)
        if first is None and na is not None and na != ca and na == cb and nb == ca:
            first = _swap_problem(a, b, t, ca, cb)
            if first_only:
                return episodes, first
    return episodes, first


# Pair-steps below which the plain pairwise loops beat the vectorised set-up (measured: ten
# vessels on 256 × 256, 15 000 pair-steps, 0.84 ms against 1.06 ms; fifty on 32 × 32, 51 000,
# 3.5 ms against 1.8 ms).
_SMALL = 20_000


def _in_range_steps_small(tracks: Mapping[str, Track], ids: list[str], stay: bool, last: int) -> dict[Pair, list[int]]:
    plans = {v: tracks[v].path + (tracks[v].path[-1:] * (last - tracks[v].end) if stay else ()) for v in ids}
    out: dict[Pair, list[int]] = {}
    r = CQ_RANGE
    for i, v in enumerate(ids):
        pv = plans[v]
        for w in ids[i + 1 :]:
            steps = [
                t
                for t, (a, b) in enumerate(zip(pv, plans[w], strict=False))
                if -r <= a[0] - b[0] <= r and -r <= a[1] - b[1] <= r
            ]
            if steps:
                out[(v, w)] = steps
    return out
