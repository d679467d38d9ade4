"""A COLREGs-aware space-time A* for one vessel among others whose plans are fixed.

This is the complete fallback of the solution list (and the engine of its
prioritised restart). States are ``(cell, course, t, episodes)``: moves forward, to
starboard or to port, or **holding** the cell for a step (slowing down: a speed
change, reported). A move is refused when it would

- leave the water, share a cell with another vessel, or swap cells with one;
- in ``strict`` mode, break the close-quarters rules with any vessel under way
  (:func:`~comcore.planning.close_quarters.step_violations`, the judge's own rule),
  which is why ``episodes`` — the open close-quarters episodes and their entry
  courses — is part of the state. In soft mode a breach costs :data:`PENALTY`
  steps instead: the plan is safe, and the breaches are reported as departures.

Under ``stay`` the goal is accepted only once no other vessel enters it again.

The heuristic is the Manhattan distance to the goal — or, under ``stay``, the wait
until the goal is free if that is longer — and it is **weighted** (:data:`WEIGHT`):
nodes are ordered by ``g + WEIGHT × h``, then the deeper first. Unweighted, a vessel
whose every shortest plan is blocked near its goal (a crossing at the last steps)
makes the search exhaust every equally short plan across open water before it tries a
hold or a detour — hundreds of thousands of expansions on a 256 × 256 grid; weighted,
it tries them near where the block is. The price is optimality: a plan the search finds
to the goal costs at most ``WEIGHT`` times the best one (the heuristic is consistent); a
plan that resumes the vessel's old one (``follow``) is that manoeuvre plus the old rest. Measured on the
300-scene transit suite (``benchmarks/transit_suite.py``), against the unweighted search:
steps added 19.0 % → 20.8 % of the phase-1 steps (resuming plans included), compliance
98.4 % → 98.3 %, for a search up to ten times faster on large grids (docs/bench.md).

Termination and completeness: once every other vessel has arrived or left (step
``T_s``), the world no longer changes, so time is folded into ``min(t, T_s)`` and
the state space is finite. ``max_expansions`` bounds the work further.

**Redundant states.** At one cell and step the vessels in range are the same whatever the way
there, so two states with the same cell, course and step differ only in how their open
episodes are judged. An episode that is not judged, or judged no more (the other vessel has
arrived), can never breach again and is kept without its entry courses (:meth:`_step`), so
that such states are one. And a state is not expanded when one closed at the same cell,
course and step has episodes that bind no more — each not judged, or the same
(:func:`_dominates`): every move the later state could make, the earlier one can make too,
with no more breaches, from a cost no higher (it was taken first, with the same heuristic).
So dropping it loses no plan; it can change which of two plans is found only where its moves
would have spent a tail check (:data:`TAIL_CHECKS`) or the budget first — on none of the
frozen, bench or transit-suite scenes (docs/bench.md). 100 on 32 × 32 under ``stay``: 26 838
→ 20 923 expansions.
"""

from __future__ import annotations

from collections.abc import Mapping
from heapq import heappop, heappush
from weakref import WeakKeyDictionary

from comcore.model.conflict import Path
from comcore.model.geometry import DELTAS, HEADING_OF_DELTA, Cell, Heading
from comcore.model.grid import Grid
from comcore.model.scenario import AtGoal
from comcore.model.vessel import Vessel
from comcore.planning import compiled, moorings, path_arrays
from comcore.planning.close_quarters import CODE_OF_TURN, NOT_JUDGED, step_violations
from comcore.planning.occupancy import FleetIndex
from comcore.planning.tracks import Track, xy_arrays

__all__ = ["SpaceTimePlanner", "PENALTY"]

#: Cost, in steps, of one close-quarters breach in soft mode.
PENALTY = 50
#: Weight of the heuristic: plans cost at most this times the best (see the module docstring).
WEIGHT = 1.5
#: Twice the weight: the compiled search's order is on ``2f = 2g + 3h``, an integer (search_kernel).
_WEIGHT2 = round(2 * WEIGHT)
assert _WEIGHT2 == 2 * WEIGHT and WEIGHT >= 1, "the compiled search's buckets need 2 × WEIGHT an integer, WEIGHT >= 1"
#: How many times one search may check the rest of the current plan for resuming it.
TAIL_CHECKS = 8
_FREE = 4
_MOVES = tuple((h, (h + 1) % 4, (h + 3) % 4) for h in range(4)) + ((0, 1, 2, 3),)
_HOLD = 5
#: Per fleet index (so per solve, and dropped with it), filled as the searches reach cells: the
#: water cells one step north, east, south and west of a cell (``None`` for land or off the grid).
_WATER: WeakKeyDictionary[FleetIndex, dict[Cell, tuple[Cell | None, ...]]] = WeakKeyDictionary()
_OPTIONS = tuple(m + (_HOLD,) for m in _MOVES)  # the moves from each course, then the hold

Episodes = tuple[tuple[str, int, int, int], ...]  # (other vessel, code, own entry course, other's entry course)


class SpaceTimePlanner:
    """Plans one vessel at a time against the plans of the others.

    ``fixed`` is either the others' plans or a :class:`~comcore.planning.occupancy.FleetIndex`
    of the fleet; ``exclude`` names the vessel being planned, whose own entries in the index
    are ignored.
    """

    def __init__(
        self,
        grid: Grid,
        fixed: Mapping[str, Path] | FleetIndex,
        headings: Mapping[str, Heading | None],
        at_goal: AtGoal,
        *,
        exclude: str | None = None,
        max_expansions: int | None = None,
    ) -> None:
        self.grid = grid
        self.at_goal = at_goal
        self.index = fixed if isinstance(fixed, FleetIndex) else FleetIndex(at_goal, headings, fixed)
        self.exclude = exclude
        self.t_static = self.index.t_static(exclude)
        cells = grid.width * grid.height
        self.max_expansions = max_expansions or max(200_000, 60 * cells)
        self._near_memo: dict[tuple[Cell, int], list[str] | None] = {}  # near_of answers at index version:
        self._memo_version = self.index.version
        #: Expansions made by this planner so far, over all its searches (budgets are counted in these).
        self.expansions = 0

    @property
    def stay(self) -> bool:
        return self.at_goal is AtGoal.STAY

    def plan(
        self,
        vessel: Vessel,
        prefix: Path,
        *,
        strict: bool = True,
        follow: Path | None = None,
        after: int = 0,
        budget: int | None = None,
        rules: bool = True,
        reads: list | None = None,  # type: ignore[type-arg]
    ) -> tuple[Path, int] | None:
        """A plan that keeps ``prefix`` (``path[0..t0]``) and reaches the goal, found by the
        weighted search (see the module docstring).

        With ``follow`` (the vessel's current plan) the search may end early: on coming back
        to a cell ``follow[k]`` with ``k > after`` on a course from which the rest of that
        plan can be followed, it checks the rest — ``follow[k + 1:]``, later or earlier by
        as many steps as the manoeuvre cost — against the others with the same rules as the
        search (at most :data:`TAIL_CHECKS` times a search). If the rest is clear, the plan is
        the manoeuvre and then the rest: a vessel resumes her course once clear instead of
        the search planning anew all the way to the goal.

        ``budget`` bounds the expansions of this search (else ``max_expansions`` does). With
        ``rules=False`` the search weighs safety alone — the water, the cells, no swaps — and
        the breaches of the plan it finds are counted afterwards: the last resort where even
        the soft search would drown in the open episodes of a crowd (no ``follow`` then).

        Returns ``(path, breaches)`` — ``breaches`` is 0 in strict mode — or ``None`` (no plan,
        or the budget spent). With ``reads`` (a list) the search appends to it what it read of the
        fleet: the cell-steps of the states it expanded (:func:`~comcore.planning.search_kernel.search_reading`,
        and :meth:`_cell_steps` for this loop: the same array).
        """
        grid, goal = self.grid, vessel.goal
        if self._memo_version != self.index.version:
            self._near_memo.clear()
            self._memo_version = self.index.version
        t0 = len(prefix) - 1
        own, course = self._own(vessel, prefix)
        limit = self.max_expansions if budget is None else min(budget, self.max_expansions)
        if compiled.on():  # the same search, move for move (search_kernel)
            return self._compiled(vessel, prefix, own, course, strict, follow, after, limit, rules, reads)
        start_eps = self._episodes_along(own, t0) if course is not None else ()
        if prefix[-1] == goal and self._goal_ok(goal, t0):
            return prefix, 0
        # Under `stay` the goal is taken only after the last visit of another vessel: the
        # heuristic counts that wait too (consistent: it falls by at most one a step).
        t_min = self.index.last_visit(goal, self.exclude) + 1 if self.stay else 0
        tx, ty = goal
        # node: (cell, course, t, penalty, parent index)
        nodes: list[tuple[Cell, int, int, int, int]] = [
            (prefix[-1], _FREE if course is None else int(course), t0, 0, -1)
        ]
        eps_of: list[Episodes | None] = [start_eps]
        h0 = max(_manhattan(prefix[-1], goal), t_min - t0)
        w = WEIGHT
        heap = [(t0 + w * h0, -t0, 0)]
        closed: dict[tuple[Cell, int, int], list[Episodes]] = {}
        index, me = self.index, self.exclude
        index.ensure_tables()
        water_around = _WATER.setdefault(index, {})
        occ_tables, horizon, tracks = index.occ, index.horizon, index.tracks
        expansions = 0
        resume: dict[Cell, list[int]] = {}
        if follow is not None:
            for k in range(max(after, t0) + 1, len(follow) - 1):
                resume.setdefault(follow[k], []).append(k)
        checks = TAIL_CHECKS if resume and rules else 0
        blocked_to = after
        while heap and expansions < limit:
            _, _, n = heappop(heap)
            cell, h, t, pen, parent = nodes[n]
            eps = eps_of[n]
            if eps is None:  # a move whose rules were left until now (strict mode): judge it
                eps, breaches = self._step(eps_of[parent], nodes[parent][0], h, cell, t)
                if breaches:
                    continue
                eps_of[n] = eps
            key = (cell, h, min(t, self.t_static))
            e_key = eps if t < self.t_static else ()
            group = closed.get(key)
            if group is None:
                closed[key] = [e_key]
            else:
                if any(_dominates(d, e_key) for d in group):
                    continue
                group.append(e_key)
            expansions += 1
            # The index's tables, looked up inline (this loop is the planner's hot path).
            occ_next = occ_tables[t + 1 if t + 1 < horizon else horizon]
            occ_now = occ_tables[t if t < horizon else horizon]
            nb = water_around.get(cell)
            if nb is None:
                nb = water_around[cell] = _water_around(grid, cell)
            for nh in _OPTIONS[h]:
                if nh == _HOLD:
                    nh, nxt = h, cell  # hold: slow down, keep the course
                else:
                    nxt = nb[nh]
                    if nxt is None:
                        continue  # land, or off the grid
                vs = occ_next.get(nxt)
                if vs and (me not in vs or len(vs) > 1):
                    continue  # another vessel is there
                if nxt != cell:
                    vs = occ_now.get(nxt)
                    if vs and any(k != me and tracks[k].cell(t + 1) == cell for k in vs):
                        continue  # a swap: the hulls would pass through each other
                new_eps: Episodes | None
                if nh == _FREE or not rules:  # holding before a first move (course still open), or safety alone
                    new_eps, breaches = (), 0
                elif not strict or nxt == goal or (checks and nxt in resume):
                    new_eps, breaches = self._step(eps, cell, nh, nxt, t + 1)
                    if breaches and strict:
                        continue
                else:
                    # Strict: a breach only removes the move, so judging it waits until the node
                    # is expanded — most are never (the order of the search is the same).
                    new_eps, breaches = None, 0
                npen = pen + PENALTY * breaches
                if nxt == goal and nh != _FREE and self._goal_ok(goal, t + 1):
                    nodes.append((nxt, nh, t + 1, npen, n))
                    self.expansions += expansions
                    path = self._path(nodes, len(nodes) - 1, prefix)
                    if reads is not None:
                        reads.append(self._cell_steps(closed))
                    return path, (npen // PENALTY if rules else self._breaches(path, t0, nodes[0][1], start_eps))
                if checks and nh != _FREE and nxt in resume:
                    assert follow is not None
                    ks = [k for k in resume[nxt] if k > blocked_to]
                    if ks:
                        k = min(ks, key=lambda k: (abs(t + 1 - k), k))
                        checks -= 1
                        assert new_eps is not None
                        more, stop = self._tail_clear(new_eps, nxt, nh, t + 1, follow[k + 1 :], goal, strict)
                        if stop < 0:
                            nodes.append((nxt, nh, t + 1, npen, n))
                            self.expansions += expansions
                            path = self._path(nodes, len(nodes) - 1, prefix) + follow[k + 1 :]
                            if reads is not None:
                                reads.append(self._cell_steps(closed))
                            return path, npen // PENALTY + more
                        # Resuming before where the rest was blocked would meet the same block.
                        blocked_to = max(blocked_to, k + stop)
                nodes.append((nxt, nh, t + 1, npen, n))
                eps_of.append(new_eps)
                g = t + 1 + npen
                hh = abs(nxt[0] - tx) + abs(nxt[1] - ty)
                if t_min - t - 1 > hh:
                    hh = t_min - t - 1
                heappush(heap, (g + w * hh, -g, len(nodes) - 1))
        self.expansions += expansions
        if reads is not None:
            reads.append(self._cell_steps(closed))
        return None

    def _cell_steps(self, closed: Mapping[tuple[Cell, int, int], object]):  # type: ignore[no-untyped-def]
        """The cell-steps ``(t × height + y) × width + x`` of the keys of ``closed`` (``t`` capped at
        ``t_static``), sorted, once each: what the compiled search reads back from its closed set."""
        import numpy as np

        w, h = self.grid.width, self.grid.height
        steps = sorted({(t * h + y) * w + x for (x, y), _, t in closed})
        return np.array(steps, np.int64)

    def _compiled(
        self,
        vessel: Vessel,
        prefix: Path,
        own: Track,
        course: Heading | None,
        strict: bool,
        follow: Path | None,
        after: int,
        limit: int,
        rules: bool,
        reads: list | None = None,  # type: ignore[type-arg]
    ) -> tuple[Path, int] | None:
        """The search of :meth:`plan`, run by :func:`~comcore.planning.search_kernel.search` (or
        ``search_reading``, for ``reads``)."""
        k = compiled.loops()  # (numba: imported on the first search)
        search_kernel, fleet_arrays = k.search_kernel, k.fleet_arrays
        t0 = len(prefix) - 1
        if prefix[-1] == vessel.goal and self._goal_ok(vessel.goal, t0):
            return prefix, 0
        fleet = fleet_arrays.arrays_of(self.index, (self.grid.width, self.grid.height))
        oxs, oys, ocourses = own.arrays()  # (`own.path` begins with the prefix)
        fx, fy = (oxs, oys) if follow is own.path else xy_arrays(follow if follow is not None else ())
        run = search_kernel.search if reads is None else search_kernel.search_reading
        found, xs, ys, breaches, expansions, *read, fleet.scratch = run(
            fleet.kernel_args(),
            fleet.kernel_sizes(),
            fleet_arrays.water_of(self.grid),
            self.stay,
            fleet.rank[self.exclude] if self.exclude is not None else -1,
            self.t_static,
            oxs,
            oys,
            ocourses,
            t0,
            _FREE if course is None else int(course),
            vessel.goal,
            float(self.index.last_visit(vessel.goal, self.exclude)) if self.stay else -1.0,
            strict,
            rules,
            fx,
            fy,
            after,
            limit,
            TAIL_CHECKS,
            PENALTY,
            _WEIGHT2,
            fleet.scratch if fleet.scratch is not None else search_kernel.no_scratch(),
        )
        self.expansions += expansions
        if reads is not None:
            reads.extend(read)
        if not found:
            return None
        path = prefix + tuple(zip(xs[t0 + 1 :].tolist(), ys[t0 + 1 :].tolist(), strict=True))  # (tuples made in C)
        path_arrays.note(path, xs, ys)  # (the index and the watch read them next)
        return path, int(breaches)

    def shut_in(self, vessel: Vessel, prefix: Path) -> bool:
        """Whether no search from the end of ``prefix`` can find ``vessel`` a plan, whatever its
        rules and budget, because the vessels moored on their goals (under ``stay``) shut her goal
        off (:mod:`.moorings`; ``False`` says nothing). Compiled where the searches are."""
        if not self.stay:
            return False
        (sx, sy), t0, (gx, gy) = prefix[-1], len(prefix) - 1, vessel.goal
        if compiled.on():
            k = compiled.loops()
            fleet = k.fleet_arrays.arrays_of(self.index, (self.grid.width, self.grid.height))
            me = fleet.rank[self.exclude] if self.exclude is not None else -1
            water = k.fleet_arrays.water_of(self.grid)
            return bool(k.moorings_kernel.shut_in(water, fleet.xs, fleet.ys, fleet.ends, me, sx, sy, t0, gx, gy))
        close = moorings.closures({v: tr.path for v, tr in self.index.tracks.items()}, self.exclude)
        return moorings.shut_in(self.grid.is_water, close, (sx, sy), t0, (gx, gy))

    def breaches_from_start(self, vessel: Vessel, path: Path) -> int:
        """The breaches a search from ``vessel``'s start with the rules left out counts along its plan
        ``path``, on the fleet as it is now (compiled: :func:`~comcore.planning.search_kernel.breaches_from`)."""
        k = compiled.loops()
        fleet = k.fleet_arrays.arrays_of(self.index, (self.grid.width, self.grid.height))
        own, course = self._own(vessel, path[:1])
        xs, ys = xy_arrays(path)
        return int(
            k.search_kernel.breaches_from(
                fleet.kernel_args(),
                fleet.kernel_sizes(),
                fleet.rank[self.exclude] if self.exclude is not None else -1,
                *own.arrays(),
                0,
                _FREE if course is None else int(course),
                xs,
                ys,
            )  # fmt: skip
        )

    def _own(self, vessel: Vessel, prefix: Path) -> tuple[Track, Heading | None]:
        """Her plan as the search starts from it — her current one if it begins with ``prefix`` (its
        courses up to the prefix's end are the same), else the prefix alone — and her course at
        the prefix's end (``None``: free, a start with no heading)."""
        t0 = len(prefix) - 1
        mine = self.index.tracks.get(self.exclude) if self.exclude is not None else None
        own = (
            mine if mine is not None and mine.path[: t0 + 1] == prefix else Track(prefix, vessel.heading, self.at_goal)
        )
        return own, (own.course(t0) if (t0 > 0 or vessel.heading is not None) else None)

    def _tail_clear(
        self, eps: Episodes, cell: Cell, h: int, t: int, tail: Path, goal: Cell, strict: bool
    ) -> tuple[int, int]:
        """``(breaches, -1)`` along ``tail`` followed from ``cell`` on course ``h`` at step ``t``,
        or ``(0, j)`` if its ``j``-th move turns back, is blocked, or (strict) breaks a rule."""
        index, me = self.index, self.exclude
        occ_tables, horizon, tracks = index.occ, index.horizon, index.tracks
        total = 0
        for j, nxt in enumerate(tail):
            if nxt == cell:
                nh = h
            else:
                nh = HEADING_OF_DELTA[(nxt[0] - cell[0], nxt[1] - cell[1])]
                if nh not in _MOVES[h]:
                    return 0, j  # would turn back on the new course
            vs = occ_tables[t + 1 if t + 1 < horizon else horizon].get(nxt)
            if vs and (me not in vs or len(vs) > 1):
                return 0, j
            if nxt != cell:
                vs = occ_tables[t if t < horizon else horizon].get(nxt)
                if vs and any(k != me and tracks[k].cell(t + 1) == cell for k in vs):
                    return 0, j
            eps, breaches = self._step(eps, cell, nh, nxt, t + 1)
            if breaches and strict:
                return 0, j
            total += breaches
            cell, h, t = nxt, nh, t + 1
        return (total, -1) if self._goal_ok(goal, t) else (0, len(tail))

    def _breaches(self, path: Path, t0: int, course: int, eps: Episodes) -> int:
        """The breaches of ``path`` after step ``t0`` (course and open episodes there), judged as the
        search judges its moves."""
        total = 0
        for t in range(t0 + 1, len(path)):
            cell, nxt = path[t - 1], path[t]
            if nxt != cell:
                course = HEADING_OF_DELTA[(nxt[0] - cell[0], nxt[1] - cell[1])]
            elif course == _FREE:
                continue  # holding before a first move: no course yet
            eps, breaches = self._step(eps, cell, course, nxt, t)
            total += breaches
        return total

    def _goal_ok(self, goal: Cell, t: int) -> bool:
        return not self.stay or self.index.last_visit(goal, self.exclude) < t

    def _step(self, eps: Episodes, cell: Cell, h: int, nxt: Cell, t: int) -> tuple[Episodes, int]:
        """The episodes open after moving ``cell -> nxt`` on course ``h`` at step ``t``, and the breaches.

        An episode that is not judged — entered on the same course, or with the other vessel not
        under way — or that is judged no more (she has arrived: under way is lost for good, ``t``
        only grows) can never breach again; it is kept as ``(k, NOT_JUDGED, 0, 0)``, its entry
        courses dropped, so that two states differing only in those are one state of the search
        (the same future: their moves, judgements and goals are the same)."""
        key = (nxt, t)
        memo = self._near_memo
        near = memo.get(key, False)
        if near is False:
            near = memo[key] = self.index.near_of(nxt, t, self.exclude)
        if near is None:
            return (), 0
        tracks = self.index.tracks
        out = []
        breaches = 0
        i, n_eps = 0, len(eps)
        for k in near:  # both in id order: walked together, so the episodes come out in id order too
            while i < n_eps and eps[i][0] < k:
                i += 1  # an episode with a vessel no longer in range: closed
            tr = tracks[k]
            end = tr.end
            under_way = 0 < end and t <= end  # Track.under_way, inline (hot path)
            if i < n_eps and eps[i][0] == k:
                e = eps[i]
                if e[1] == NOT_JUDGED or not under_way:
                    out.append((k, NOT_JUDGED, 0, 0))  # judged no more (under way is lost for good: t only grows)
                    continue
                out.append(e)
                path = tr.path
                breaches += len(step_violations(e[1], e[2], e[3], cell, nxt, path[t - 1], path[t]))
                continue
            hk = tr.courses[t if t < end else end]
            # entry_code, own vessel under way
            code = CODE_OF_TURN[(hk - h) % 4] if hk is not None and under_way else NOT_JUDGED
            if code == NOT_JUDGED:
                out.append((k, NOT_JUDGED, 0, 0))
                continue
            out.append((k, code, h, int(hk)))
            breaches += len(step_violations(code, h, int(hk), None, nxt, None, tr.path[t]))
        return tuple(out), breaches

    def _episodes_along(self, own: Track, t_end: int) -> Episodes:
        """The open episodes at ``t_end`` of a fixed prefix (entry courses as the judge sees them)."""
        # A step with no one in range closes every episode: walk only from the last such step.
        near_of, first = self.index.near_of, 0
        for s in range(t_end, -1, -1):
            c = own.cell(s)
            if c is not None and near_of(c, s, self.exclude) is None:
                first = s + 1
                break
        eps: Episodes = ()
        for t in range(first, t_end + 1):
            c = own.cell(t)
            h = own.course(t)
            if c is None or h is None:
                return ()
            prev_cell = own.cell(t - 1) if t else c
            eps, _ = self._step(eps, prev_cell if prev_cell is not None else c, int(h), c, t)
        return eps

    @staticmethod
    def _path(nodes: list[tuple[Cell, int, int, int, int]], n: int, prefix: Path) -> Path:
        tail = []
        while nodes[n][4] != -1:
            tail.append(nodes[n][0])
            n = nodes[n][4]
        return prefix + tuple(reversed(tail))


def _water_around(grid: Grid, cell: Cell) -> tuple[Cell | None, ...]:
    x, y = cell
    out = []
    for dx, dy in DELTAS:
        c = (x + dx, y + dy)
        out.append(c if grid.is_water(c) else None)
    return tuple(out)


def _dominates(d: Episodes, e: Episodes) -> bool:
    """Whether open episodes ``d`` bind no more than ``e``: the same vessels in range (they are, at one
    cell and step), each of ``d``'s episodes not judged or as ``e``'s."""
    if len(d) != len(e):
        return False
    for a, b in zip(d, e, strict=True):
        if a != b and (a[1] != NOT_JUDGED or a[0] != b[0]):
            return False
    return True


def _manhattan(a: Cell, b: Cell) -> int:
    return abs(a[0] - b[0]) + abs(a[1] - b[1])
