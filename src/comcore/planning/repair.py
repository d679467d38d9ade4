"""COMCORE beyond the paper: a solution list that resolves every conflict or says why not.

Each node takes the **earliest problem** (:mod:`~comcore.planning.problems`): a
vertex or swap conflict, or a close-quarters breach. In order of preference:

1. **The paper's manoeuvre** (both vessels untouched by step 2): the insertion
   lists of SPEC §2, or for a swap both altering to starboard around their own
   next cells. It is kept only if it stays on the water, keeps the motion rule and
   moves the earliest problem later in time; otherwise it is not used.
2. **Replanning one vessel** with the COLREGs-aware space-time planner against
   every other vessel's current plan: the give-way vessel first (crossing,
   overtaking, obstruction), either vessel in a head-on (the cheaper). It keeps the
   plan up to a few steps before the encounter and may slow down (hold a cell), go
   wider to starboard, or pass astern; if neither vessel has a plan that keeps the
   rules, the safe plan with fewest breaches is taken and its breaches are reported
   as Rule 2(b) departures. The replanned vessel is then *certified*.
3. **Prioritised planning** of the whole fleet with the same planner, the shortest
   voyages first, restarting with a failed vessel promoted to first, at most once
   per vessel — as soon as a problem has no vessel with a compliant or a soft plan
   within the budgets (:data:`STRICT_BUDGET`, :data:`SOFT_BUDGET`). That is a crowd
   past mending vessel by vessel: before session 23 such a vessel took the last
   resort (the shortest safe plan from her start, the rules left out of the
   search), and a crowd took hundreds of them, most of its time, for hundreds of
   departures — transit 1000 from the borders of 256 × 256: 1 863 departures and
   38 028 steps added in 51 s, where the fleet planned afresh has 4 departures and
   5 509 steps added, found in 0.3 s. The fleet plan is safe; the solution list then
   goes on from it with every vessel uncertified (a new watch), so its breaches are
   mended like any problem (transit 1000: 2 departures left), now with the last
   resorts. If no vessel order gives every vessel a plan, the problem goes back to
   step 2 with the last resorts. Past the fleet plan, a breach that no plan of
   either vessel mends leaves both as they are (certified, the breach reported), as
   long as the plan is safe.

4. **Mending rounds**: when the list ends with breaches, it goes over the fleet once more (the
   watch reopened, every vessel uncertified), each breach's vessels replanned as in step 2 but with no paper
   manoeuvre and no last resort, a breach no replan mends kept; the round is kept only if the plan
   then has fewer departures, else the plan before it is restored. At most :data:`MENDING_ROUNDS`.
   A vessel certified early was planned around the others' plans as they were then: transit traffic
   (160 scenes of 20–100 vessels) 65 → 35 departures, random 229 → 177, harbours 2 396 → 2 009
   (docs/colregs.md, step 4).

Termination: step 1 runs at most ``max_iterations`` times. A certified vessel's
plan never changes again (until step 3), and two certified vessels never have a
problem (the later one was planned around the earlier), so every problem involves
an uncertified vessel and every successful step 2 certifies one: at most one per
vessel. Step 3 runs at most once, with at most ``min(n + 1, FLEET_ORDERS)`` orders of
``n`` bounded searches, and after it every vessel is certified at most once more (by step 2, or
with a breach kept), and so again in each mending round. The whole loop is therefore bounded by
``max_iterations + (2 + MENDING_ROUNDS) n + 2`` nodes; and an iteration that adds no node (a
breach kept, or a replan that finds the vessel's own plan again) certifies a vessel, so there are
at most ``n`` of those between two of these resets.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from itertools import compress
from operator import ne
from typing import Any

from comcore.model.conflict import Conflict, ConflictKind, Path
from comcore.model.geometry import Cell
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.solution import Departure, Encounter, Node, Splice, Unresolved, first_action, first_difference, holds
from comcore.model.vessel import Vessel
from comcore.planning import compiled, path_arrays
from comcore.planning.close_quarters import tracks_for
from comcore.planning.conflicts import earliest_conflict
from comcore.planning.last_resorts import LastResorts
from comcore.planning.moorings import PROVE_AFTER, dead_end
from comcore.planning.occupancy import FleetIndex
from comcore.planning.problems import Problem, Situation, conflict_situation, episode_situation
from comcore.planning.resolve import Resolution, resolve, resolve_swap
from comcore.planning.spacetime import SpaceTimePlanner
from comcore.planning.tracks import Track
from comcore.planning.watch import ProblemWatch, first_problems, first_problems_compiled

__all__ = ["Outcome", "repair", "Work", "SEARCH_LIMIT"]

_LOOKBACK = (2, 4, 8)  # steps before the encounter from which a replan may start
#: Expansions one replan may spend on keeping every rule (all its starts together), then on the
#: fewest breaches at :data:`~comcore.planning.spacetime.PENALTY` steps each, before it settles
#: for the shortest safe plan. See :func:`_replan`.
STRICT_BUDGET = 20_000
SOFT_BUDGET = 20_000
#: The vessel orders a fleet plan may try (:func:`_prioritised`: each failure puts the vessel that
#: failed first). No crowd of the bench or of ``benchmarks/crowd_suite.py`` needs more than 3. A
#: harbour of 200 vessels on 64 × 64 (``traffic.harbour_scene``), which no order plans, tried one
#: order a vessel, 3.5 s each, when up to ``n + 1`` were allowed (627eb9a's solve of it, which
#: reached the fleet plan only past its last resorts, ended unresolved after 796 s); with 8 it
#: ends after 54 s, with the same answer.
FLEET_ORDERS = 8
#: Rounds of mending a finished plan's breaches (step 4): each goes over the fleet once more, every
#: vessel uncertified, and is kept only if the plan then departs from the rules fewer times.
MENDING_ROUNDS = 2


@dataclass
class Outcome:
    paths: dict[str, Path]
    nodes: list[Node]
    encounters: list[Encounter]
    unresolved: list[Unresolved]
    departures: list[Departure]


class Work:
    """The space-time search expansions a solve may still spend: ``limit`` in all (``None``: no
    limit). Counted in expansions, not seconds, so that a limited solve is as deterministic as
    an unlimited one. Once it is spent no choice is made any more (a search may have been cut
    short), so a solve that reaches the limit is unresolved, and one that does not is exactly
    the unlimited solve."""

    def __init__(self, limit: int | None = None, *, compiled_searches: bool = False) -> None:
        self.limit = limit
        self.spent = 0
        #: Run the searches compiled even where the rest of the solution list runs in Python (a
        #: pair's, :data:`~comcore.planning.solver.COMPILED_FROM`): a pair's replan searched in Python
        #: cost more than the fleet arrays it needs (transit on 32×32 with one replan: 0.81 → 0.59 ms).
        self.compiled_searches = compiled_searches
        #: The last-resort answers of the solve's fleet index, kept while they hold (set by `repair`).
        self.last_resorts: LastResorts | None = None
        #: The vessel orders the fleet plan tried (set by `_prioritised`; for the reason of a failure).
        self.orders_tried = 0
        #: The vessels whose searches are worth a proof that she is shut in first (`no_plan`): those
        #: one of whose searches came back empty after `moorings.PROVE_AFTER` expansions or more,
        #: and (set by `repair`, under stay) those whose goal is a dead end.
        self.hard: set[str] = set()

    @property
    def left(self) -> int | None:
        """The expansions still to spend (``None``: no limit)."""
        return None if self.limit is None else max(0, self.limit - self.spent)

    @property
    def out(self) -> bool:
        return self.limit is not None and self.spent >= self.limit

    def search(
        self, planner: SpaceTimePlanner, vessel: Vessel, prefix: Path, *, budget: int | None = None, **kw: Any
    ) -> tuple[Path, int] | None:
        """``planner.plan`` within what is left (and ``budget``), the expansions counted.

        A search asked again on the same plans (the planner's index at the same version) with the
        same arguments gets the answer it had, its expansions counted as spent all over again (so a
        limited solve spends as it would): a search is a function of those (the planner leaves out
        the vessel searched for and reads the rest from the index). Mending rounds ask so where
        a breach no replan mends is kept and the next round finds the fleet as it left it — 40 000
        expansions at a time for a vessel with neither a compliant nor a soft plan (MovingAI
        ``random-32-32-20``, 80 agents: 160 000 of 692 000 expansions, 87 of 387 ms of searches)."""
        left = self.left
        if left is not None:
            budget = left if budget is None else min(budget, left)
        follow = kw.get("follow")
        key = None
        if "reads" not in kw and planner.exclude == vessel.id:
            key = (
                vessel.id, prefix, kw.get("strict", True), kw.get("rules", True), kw.get("after", 0), budget,
                planner.t_static,  # (worked out when the planner was made: every caller's is of these plans)
            )  # fmt: skip
            kept = planner.index.answers().get(key)
            if kept is not None and kept[0] is follow:
                _, found, spent = kept
                planner.expansions += spent
                self.spent += spent
                return found
        before = planner.expansions
        if self.compiled_searches:
            with compiled.within(True):
                found = planner.plan(vessel, prefix, budget=budget, **kw)
        else:
            found = planner.plan(vessel, prefix, budget=budget, **kw)
        spent = planner.expansions - before
        self.spent += spent
        if key is not None:
            planner.index.answers()[key] = (follow, found, spent)
        if found is None and spent >= PROVE_AFTER:
            self.hard.add(vessel.id)
        return found

    def no_plan(self, planner: SpaceTimePlanner, vessel: Vessel, prefixes: Iterable[Path]) -> bool:
        """Whether no search for ``vessel`` from any of ``prefixes`` can find a plan, proven without
        one (:mod:`.moorings`: her goal shut off by the vessels moored on theirs), so that a caller
        who uses only what they find may skip them all. Tried only in a solve with no limit (a
        limited one counts the expansions the searches would spend) and only for the vessels in
        :attr:`hard` (elsewhere the proof costs more than it saves); ``False`` says nothing.

        ``random-32-32-20`` with 80 agents: 8 searches of 20 000 expansions or more skipped for a
        vessel whose only way into her goal's pocket is a goal another moors on."""
        if self.limit is not None or vessel.id not in self.hard or planner.exclude != vessel.id:
            return False
        if self.compiled_searches:
            with compiled.within(True):
                return all(planner.shut_in(vessel, p) for p in prefixes)
        return all(planner.shut_in(vessel, p) for p in prefixes)

    def last_resort(self, planner: SpaceTimePlanner, vessel: Vessel) -> tuple[Path, int] | None:
        """The shortest safe plan from ``vessel``'s start, the rules left out of the search and its
        breaches counted: ``search(planner, vessel, (vessel.start,), strict=False, rules=False)``,
        or the same answer kept from an earlier such search if the fleet it read is unchanged
        (:mod:`.last_resorts`), its expansions counted as spent all the same."""
        memo = self.last_resorts
        if memo is None or memo.index is not planner.index:
            return self.search(planner, vessel, (vessel.start,), strict=False, rules=False)
        left = self.left
        limit = planner.max_expansions if left is None else min(planner.max_expansions, left)
        kept = memo.answer(planner, vessel, limit)
        if kept is not None:
            path, expansions = kept
            planner.expansions += expansions
            self.spent += expansions
            return path, planner.breaches_from_start(vessel, path)
        reads: list = []  # type: ignore[type-arg]
        before = planner.expansions
        found = self.search(planner, vessel, (vessel.start,), strict=False, rules=False, reads=reads)
        if found is not None and reads:
            memo.keep(planner, vessel, found[0], planner.expansions - before, reads[0])
        return found


def repair(
    scenario: Scenario,
    initial: Mapping[str, Path],
    max_iterations: int,
    max_expansions: int | None = None,
    *,
    compiled_searches: bool = False,
    mending_rounds: int | None = None,
) -> Outcome:
    """Run the extended solution list from the phase-1 paths; its searches may spend at most
    ``max_expansions`` expansions in all (``None``: no limit), else the plan is left unresolved.
    With ``compiled_searches`` the space-time searches run compiled whatever the rest does
    (:class:`Work`)."""
    work = Work(max_expansions, compiled_searches=compiled_searches)
    vessels = {v.id: v for v in scenario.vessels}
    if scenario.at_goal is AtGoal.STAY and scenario.grid.obstacles:
        work.hard = {v.id for v in scenario.vessels if dead_end(scenario.grid.is_water, v.goal)}
    paths = dict(initial)
    certified: set[str] = set()
    nodes: list[Node] = []
    encounters: list[Encounter] = []
    shared = _shared_goal(scenario, paths)
    if shared is not None:
        return Outcome(paths, nodes, encounters, [shared], [])
    # Where the solution list runs in Python (a small fleet's does), the watch's first look comes
    # before the index and the watch are built: a calm scene needs neither, and they were a
    # quarter of its phase 2 (two vessels on 7 × 7: 50 → 38 µs). The watch then starts from it.
    # With the loops loaded, that look is compiled (one call) even where the list runs in Python.
    first = None
    if not compiled.on():
        look = first_problems_compiled if compiled_searches else first_problems
        first = look(tracks_for(scenario, paths), scenario.at_goal is AtGoal.STAY)
    if first == {}:
        return Outcome(paths, [Node(0)], encounters, [], [])
    headings = {v.id: v.heading for v in scenario.vessels}
    # Kept in step with `paths` by _apply; its per-step tables are for Python searches only (a pair
    # whose searches run compiled reads the plans directly: building them cost more than the searches).
    index = FleetIndex(scenario.at_goal, headings, paths, tables=False if compiled_searches else None)
    watch = ProblemWatch(index, first)  # and the pairs' problems with the index
    if compiled.on() or compiled_searches:  # (only the compiled searches say what they read)
        work.last_resorts = LastResorts(index, scenario.grid.width, scenario.grid.height)
    splices_used = 0
    prioritised_done = fleet_planned = False
    bound = max_iterations + len(vessels) + 2
    mending = 0  # the rounds of mending a safe plan's breaches begun (step 4), at most `rounds`
    rounds = MENDING_ROUNDS if mending_rounds is None else mending_rounds
    kept: _Kept | None = None  # the plan before the round under way, and its departures
    while len(nodes) < bound:
        problem = watch.earliest(certified)
        if problem is None:
            # With no vessel certified, every pair's problems were eligible and the watch found none.
            found = _departures(watch) if certified else []
            if mending < rounds and found and not _unmended(kept, found):
                kept = _Kept(dict(paths), len(nodes), len(encounters), found)
                mending += 1
                watch.reopen()  # every pair's breaches again, every vessel uncertified
                certified = set()
                bound += len(vessels)  # (each vessel certified once more at most)
                continue
            return _ended(kept, found, paths, index, nodes, encounters)
        local = None
        # (In a round of mending, step 4, no paper manoeuvre: it could bring a conflict back.)
        if not mending and splices_used < max_iterations and not (set(problem.vessels) & certified):
            local = _paper_manoeuvre(scenario, vessels, paths, problem, certified, index, watch)
        if local is not None:
            splices_used += 1  # the manoeuvre is already applied
            _record(nodes, encounters, problem, local.encounter, local.splices)
            continue
        # Last resorts only once the fleet has been planned afresh (below): where a vessel has
        # neither a compliant nor a soft plan, the crowd is past mending vessel by vessel. None in a
        # round of mending: her plan keeps every rule or has fewest breaches, or she keeps hers.
        last_resort = prioritised_done and not mending
        replanned = _replan_one(scenario, vessels, paths, problem, certified, index, work, last_resort=last_resort)
        if replanned is not None:
            vid, new_path, encounter = replanned
            certified.add(vid)
            if encounter is None:
                continue  # her plan as it is was the best the replan found: she keeps it, no manoeuvre made
            splice = Splice(vid, 0, paths[vid], new_path)
            _apply((splice,), paths, index, watch)
            _record(
                nodes, encounters, problem, replace(encounter, mending=mending) if mending else encounter, (splice,)
            )
            continue
        if work.out:
            return _give_up(scenario, paths, nodes, encounters, problem, _spent(work))
        if mending and problem.conflict is None:
            # A round of mending: the plan is safe (every change replans a vessel against the whole
            # fleet), so its problems are breaches; one no replan mends is kept.
            certified.update(problem.vessels)
            continue
        if prioritised_done:
            if problem.conflict is None and earliest_conflict(paths, scenario.at_goal) is None:
                certified.update(problem.vessels)  # a safe plan whose breach no search avoids: reported
                continue
            reason = "no safe plan found after prioritised planning" if fleet_planned else _no_order(work)
            return _give_up(scenario, paths, nodes, encounters, problem, reason)
        prioritised_done = True
        whole = _prioritised(scenario, vessels, work)
        if whole is None:
            if work.out:
                return _give_up(scenario, paths, nodes, encounters, problem, _spent(work))
            continue  # the same problem again, now with the last resorts
        fleet_planned = True
        situation = _situation(index.tracks, problem)
        splices = tuple(Splice(v, 0, paths[v], whole[v]) for v in sorted(whole) if whole[v] != paths[v])
        encounter = _encounter(problem, situation, "replan", paths, whole, departure=False)
        _apply(splices, paths, index, None)  # (no watch: a new one is made below)
        _record(nodes, encounters, problem, encounter, splices)
        # The fresh plan is safe; its breaches are then mended like any (a new watch: the fleet plan
        # was entered without one), each vessel certified once more at most.
        watch = ProblemWatch(index)
        certified = set()
        bound += len(vessels)  # (each vessel certified once more at most: see the module docstring)
    else:
        problem = watch.earliest(certified)
        if problem is not None:
            return _give_up(scenario, paths, nodes, encounters, problem, f"iteration bound reached ({bound} nodes)")
    # (Not reached with a round under way: each round's bound suffices.)
    return _ended(kept, _departures(watch) if certified else [], paths, index, nodes, encounters)


def _unmended(kept: _Kept | None, found: list[Departure]) -> bool:
    """Whether the round under way (``kept``: the plan before it) left no fewer departures than that plan."""
    return kept is not None and len(found) >= len(kept.departures)


def _ended(kept: _Kept | None, found: list[Departure], paths, index: FleetIndex, nodes, encounters) -> Outcome:  # type: ignore[no-untyped-def]
    """The list's answer once it ends with the departures ``found``: the plan before the round under
    way if that round mended nothing on the whole (:func:`_unmended`), else the plan as it is."""
    if _unmended(kept, found):
        assert kept is not None
        return _reverted(kept, paths, index, nodes, encounters)
    return _finished(paths, nodes, encounters, found)


def _finished(paths, nodes, encounters, departures) -> Outcome:  # type: ignore[no-untyped-def]
    nodes.append(Node(len(nodes)))
    return Outcome(paths, nodes, encounters, [], departures)


@dataclass
class _Kept:
    """The plan before a round of mending began: the paths, how many nodes and encounters it had, its departures."""

    paths: dict[str, Path]
    nodes: int
    encounters: int
    departures: list[Departure]


def _reverted(kept: _Kept, paths, index: FleetIndex, nodes, encounters) -> Outcome:  # type: ignore[no-untyped-def]
    """The answer of the plan ``kept``: back to its paths (the index too), its nodes and encounters."""
    back = tuple(Splice(v, 0, paths[v], kept.paths[v]) for v in sorted(paths) if paths[v] != kept.paths[v])
    _apply(back, paths, index, None)
    del nodes[kept.nodes :], encounters[kept.encounters :]
    return _finished(paths, nodes, encounters, kept.departures)


def _no_order(work: Work) -> str:
    n = work.orders_tried
    return f"no vessel order gives every vessel a safe plan ({n} order{'' if n == 1 else 's'} tried)"


#: How the reason of a solve stopped by its ``max_expansions`` begins.
SEARCH_LIMIT = "search limit reached"


def _spent(work: Work) -> str:
    n = work.limit
    return f"{SEARCH_LIMIT} ({n} expansion{'' if n == 1 else 's'} in all): the plan is left as it stands"


def _shared_goal(scenario: Scenario, paths: Mapping[str, Path]) -> Unresolved | None:
    """Under ``stay`` two vessels bound for one cell can never both arrive: say so at once."""
    if scenario.at_goal is not AtGoal.STAY:
        return None
    first: dict[Cell, str] = {}
    for v in scenario.vessels:
        if v.goal in first:
            # Both moored there from the later arrival on: a real vertex conflict of the phase-1 plans.
            when = max(len(paths[first[v.goal]]), len(paths[v.id])) - 1
            c = Conflict.vertex(when, v.goal, first[v.goal], v.id)
            a, b = c.vessels
            reason = f"{a} and {b} are both bound for {list(v.goal)} and at_goal is stay: only one can be there"
            return Unresolved(c, "unclassified", None, None, reason)
        first[v.goal] = v.id
    return None


def _record(nodes, encounters, problem, encounter, splices) -> None:  # type: ignore[no-untyped-def]
    nodes.append(Node(len(nodes), problem.as_conflict(), encounter, tuple(splices)))
    encounters.append(encounter)


def _apply(splices, paths, index: FleetIndex, watch: ProblemWatch | None) -> None:  # type: ignore[no-untyped-def]
    for s in splices:
        _enter({s.vessel: _spliced(paths[s.vessel], s)}, {}, paths, index, watch)


def _enter(
    new: Mapping[str, Path], tracks: Mapping[str, Track], paths, index: FleetIndex, watch: ProblemWatch | None
) -> None:  # type: ignore[no-untyped-def]
    """The plans ``new`` entered in ``paths``, the index and the watch (``None``: a new watch will
    be made), vessel by vessel, with their ``tracks`` where a trial made them already (as the
    index makes them: not worked out again)."""
    for vid, path in new.items():
        old = index.tracks[vid]
        paths[vid] = path
        index.set(vid, path, tracks.get(vid))
        if watch is not None:
            watch.update(vid, old)
        if old.path is not path:
            path_arrays.forget(old.path)  # (its note would keep it alive to the end of the solve)


def _spliced(path: Path, s: Splice) -> Path:
    """``s.apply(path)``, its cell arrays noted from ``path``'s (:mod:`.path_arrays`) if those are."""
    out = s.apply(path)
    path_arrays.note_splice(path, s.start, s.start + len(s.removed), s.inserted, out)
    return out


def _give_up(scenario, paths, nodes, encounters, problem: Problem, reason: str) -> Outcome:  # type: ignore[no-untyped-def]
    """Stop, naming what is left: the earliest unsafe conflict if there is one, else the breach."""
    unsafe = earliest_conflict(paths, scenario.at_goal)
    if unsafe is not None:
        s = conflict_situation(tracks_for(scenario, paths), unsafe)
        conflict = unsafe
    else:
        s = _situation(tracks_for(scenario, paths), problem)
        conflict = problem.conflict or Conflict.close_quarters(
            problem.time, problem.cell, *problem.vessels, problem.describe()
        )
    u = Unresolved(conflict, s.type, s.give_way, s.stand_on, reason)
    return Outcome(paths, nodes, encounters, [u], [])


def _paper_manoeuvre(scenario, vessels, paths, problem: Problem, certified, index, watch) -> Resolution | None:  # type: ignore[no-untyped-def]
    """The paper's manoeuvre for ``problem``: applied and returned if it moves the earliest problem
    later (judged on trial by :meth:`ProblemWatch.earliest_if`, before anything is entered), else
    ``None``."""
    c = problem.conflict
    if c is None:
        return None
    if c.kind is ConflictKind.SWAP:
        outcome = resolve_swap(scenario.grid, vessels, paths, c, scenario.at_goal)
    else:
        r = resolve(scenario.grid, vessels, paths, c, scenario.at_goal)
        outcome = r if isinstance(r, Resolution) else None
    if outcome is None:
        return None
    trial: dict[str, Path] = {}
    for s in outcome.splices:
        trial[s.vessel] = _spliced(trial.get(s.vessel, paths[s.vessel]), s)
    changed = {v: Track(p, index.headings.get(v), scenario.at_goal) for v, p in trial.items()}
    # Judged before it is entered: most manoeuvres of a crowd are refused, and entering one and
    # taking it out again costs two updates of the index and of the watch.
    after = watch.earliest_if(changed, certified, problem.key[0])
    if after is not None and after.key <= problem.key:
        return None
    if len(trial) == len(outcome.splices):  # (a splice a vessel, as the paper's are: entered as tried)
        _enter(trial, changed, paths, index, watch)
    else:
        _apply(outcome.splices, paths, index, watch)
    return outcome


def _situation(tracks: Mapping[str, Track], problem: Problem) -> Situation:
    if problem.conflict is not None:
        return conflict_situation(tracks, problem.conflict)
    assert problem.episode is not None
    return episode_situation(problem.episode)


def _candidates(situation: Situation, problem: Problem, certified: set[str]) -> list[str]:
    if situation.give_way is not None:
        order = [situation.give_way, situation.stand_on or ""]
        if situation.type == "obstruction":
            order = [situation.give_way]
    else:
        order = list(problem.vessels)
    return [v for v in order if v and v not in certified]


def _replan_one(
    scenario, vessels, paths, problem: Problem, certified, index, work, *, last_resort: bool
) -> tuple[str, Path, Encounter | None] | None:  # type: ignore[no-untyped-def]
    """The vessel of ``problem`` to replan, her new plan and its encounter — ``None`` for the
    encounter if the plan found is hers as it stands; ``None`` if no candidate has a plan."""
    situation = _situation(index.tracks, problem)
    entry = problem.time if problem.episode is None else problem.episode.start
    best = None
    candidates = _candidates(situation, problem, certified)
    # First a plan that keeps every rule, vessel by vessel; only if none has one, the fewest
    # breaches (the costly searches of a crowd are not run for a vessel another can spare them).
    for compliant in (True, False):
        for vid in candidates:
            if best is not None and best[0] <= (0, _fewest_cells(vessels[vid])):
                continue  # she cannot beat the plan in hand (no plan of hers is shorter): not searched
            found = _replan(
                scenario, vessels[vid], paths, entry, index, work, compliant=compliant, last_resort=last_resort
            )
            if found is None:
                continue
            new_path, breaches = found
            cost = (breaches, len(new_path))
            if best is None or cost < best[0]:
                best = (cost, vid, new_path, breaches)
            if situation.give_way is not None and breaches == 0:
                break  # the give-way vessel managed alone: the stand-on keeps her course
        if best is not None:
            break
    if best is None or work.out:
        return None  # (with the work spent, a search may have been cut short: the choice is not made)
    _, vid, new_path, breaches = best
    if new_path == paths[vid]:
        # The vessel replanned has no better plan than hers (the breach is the other's to mend, or
        # no one's): she is certified and nothing is recorded — an encounter says what a vessel did.
        return vid, new_path, None
    manoeuvre = _manoeuvre_name(situation, vid, paths[vid], new_path, breaches)
    encounter = _encounter(problem, situation, manoeuvre, paths, {vid: new_path}, departure=breaches > 0)
    return vid, new_path, encounter


def _fewest_cells(vessel: Vessel) -> int:
    """A lower bound on the length of any plan of ``vessel``: one cell a step, start to goal."""
    (sx, sy), (gx, gy) = vessel.start, vessel.goal
    return abs(sx - gx) + abs(sy - gy) + 1


def _replan(
    scenario: Scenario,
    vessel: Vessel,
    paths: Mapping[str, Path],
    entry: int,
    index: FleetIndex,
    work: Work,
    *,
    compliant: bool,
    last_resort: bool = True,
) -> tuple[Path, int] | None:
    """A new plan for ``vessel``: with ``compliant``, one that keeps every rule, from a few steps
    before the encounter (later starts first); without, the safe plan with the fewest breaches.

    Each stage has a budget of expansions. Where every compliant plan is a long wait in dense
    traffic (a vessel boxed in at a crowded corner of the border, say), the strict search would
    otherwise fill the space-time volume in front of her — 1.7 million expansions, 40 s, for one
    such vessel among 1000 on 256 × 256 — and so would the soft one (with a breach costing even
    one step, the open episodes with a crowd multiply the states: 1.7 million expansions again).
    Past both budgets, with ``last_resort`` (once the fleet has been planned afresh: :func:`repair`),
    the vessel takes the shortest safe plan, found with the rules left out of the search (the
    complete last resort), and its breaches are counted and reported as Rule 2(b) departures;
    asked again for the same vessel while the fleet it read is unchanged, it is given again rather
    than searched (:mod:`.last_resorts`: the same plan). Without ``last_resort`` she has no plan
    then. No search of the 300-scene transit suite comes near either budget (the largest takes
    4 929 expansions), so the budgets change no plan there but one scene's, where a vessel has
    no soft plan from her start at all.
    """
    planner = SpaceTimePlanner(scenario.grid, index, index.headings, scenario.at_goal, exclude=vessel.id)
    if not compliant:
        return _fewest_breaches(planner, vessel, work, last_resort=last_resort)
    own = paths[vessel.id]
    starts = _starts(entry, len(own) - 1)
    if work.no_plan(planner, vessel, (own[: t + 1] for t in starts)):
        return None  # (each of the searches below would find nothing)
    for t_from in starts:
        left = STRICT_BUDGET - planner.expansions
        if left <= 0:
            break
        found = work.search(planner, vessel, own[: t_from + 1], strict=True, follow=own, after=entry, budget=left)
        if found is not None:
            return found
    return None


def _starts(entry: int, last: int) -> list[int]:
    """The steps a strict replan may start from, latest first, once each: :data:`_LOOKBACK` steps
    before the encounter at ``entry`` (within the plan's steps ``0..last``), and the start."""
    starts = [0]
    for d in reversed(_LOOKBACK):  # (the earliest first: each later one goes in front)
        t = max(0, min(entry - d, last))
        if t != starts[0]:
            starts.insert(0, t)
    return starts


def _fewest_breaches(
    planner: SpaceTimePlanner, vessel: Vessel, work: Work, *, last_resort: bool = True
) -> tuple[Path, int] | None:
    """From the start: the safe plan with the fewest breaches within :data:`SOFT_BUDGET`, else (with
    ``last_resort``) the shortest safe plan (the rules left out of the search, its breaches counted)."""
    if work.no_plan(planner, vessel, ((vessel.start,),)):
        return None  # (neither search below would find a plan)
    found = work.search(planner, vessel, (vessel.start,), strict=False, budget=SOFT_BUDGET)
    return found or (work.last_resort(planner, vessel) if last_resort else None)


def _prioritised(scenario: Scenario, vessels: Mapping[str, Vessel], work: Work | None = None) -> dict[str, Path] | None:
    """Every vessel from her start, one after another, each around those planned before her (with
    the budgets of :func:`_replan`, and within ``work``): the shortest voyages first (the fewest
    cells a plan of hers can have, start to goal), then by id.

    Shortest first (session 23), against id order, on the 12 crowds of ``benchmarks/crowd_suite.py``
    that plan their fleet afresh: steps added 19 105 → 15 322 (fewer in all 12), departures 147 →
    130 (fewer or as many in 10), 2.5 → 2.4 s; longest first: 25 060 steps, 134 departures, 5.3 s.
    A short voyage is over soon, so it stands in the others' way for few steps."""
    work = work or Work()
    headings = {v.id: v.heading for v in scenario.vessels}
    order = sorted(vessels, key=lambda v: (_fewest_cells(vessels[v]), v))
    tried: set[tuple[str, ...]] = set()
    for _ in range(min(len(order) + 1, FLEET_ORDERS)):
        tried.add(tuple(order))
        work.orders_tried = len(tried)
        planned: dict[str, Path] = {}
        index = FleetIndex(scenario.at_goal, headings)
        failed = None
        for vid in order:
            planner = SpaceTimePlanner(scenario.grid, index, headings, scenario.at_goal, exclude=vid)
            start = (vessels[vid].start,)
            if work.no_plan(planner, vessels[vid], (start,)):
                found = None  # (no search from her start would find a plan)
            else:
                found = work.search(planner, vessels[vid], start, strict=True, budget=STRICT_BUDGET)
                found = found or _fewest_breaches(planner, vessels[vid], work)
            if work.out and found is None:
                return None
            if found is None:
                failed = vid
                break
            planned[vid] = found[0]
            index.set(vid, found[0])
        if failed is None:
            return planned
        order = [failed] + [v for v in order if v != failed]
        if tuple(order) in tried:
            return None
    return None


def _manoeuvre_name(situation: Situation, vid: str, old: Path, new: Path, breaches: int) -> str:
    if breaches:
        return "rule-2b-departure"
    if _same_track(old, new):  # only her holds changed: named by the first change of speed
        return "speed-up" if first_action(old, new) == "speed-up" else "slow-down"
    if situation.type == "head-on":
        return "starboard-detour"
    if situation.type == "crossing" and vid == situation.give_way:
        return "pass-astern"
    if situation.type in ("obstruction", "overtaking"):
        return "keep-clear"
    return "replan"


def _same_track(old: Path, new: Path) -> bool:
    """``_without_holds(old) == _without_holds(new)``: the same cells in the same order, only held
    at other steps. Decided at the first step where they differ if neither holds there (they
    agree up to it, so their tracks part there); else read whole."""
    k = first_difference(old, new)
    if k < len(old) and k < len(new) and (k == 0 or (old[k] != old[k - 1] and new[k] != new[k - 1])):
        return False
    return _without_holds(new) == _without_holds(old)


def _without_holds(path: Path) -> Path:
    return path[:1] + tuple(compress(path[1:], map(ne, path[1:], path)))  # (each run of one cell once)


def _encounter(
    problem: Problem, s: Situation, manoeuvre: str, old: Mapping[str, Path], new: Mapping[str, Path], *, departure: bool
) -> Encounter:
    rules = s.rules
    changed = sorted(v for v in new if new[v] != old[v])
    held = tuple((v, ts) for v in changed if (ts := holds(new[v])))
    if held and "8" not in rules:
        rules = rules + ("8",)
    if departure:
        rules = ("2(b)",) + rules
    added = tuple((v, len(new[v]) - len(old[v])) for v in changed)
    return Encounter(
        problem.time,
        problem.cell,
        problem.vessels,
        s.type,
        s.give_way,
        s.stand_on,
        rules,
        manoeuvre,
        conflict=problem.kind,
        steps_added=added,
        holds=held,
        actions=tuple((v, first_action(old[v], new[v]) or "none") for v in changed),
    )


def _departures(watch: ProblemWatch) -> list[Departure]:
    """Every breach episode of the final plan (the judge's episodes, pair by pair from the watch)."""
    episodes = watch.breaches()
    episodes.sort(key=lambda e: (e.start, e.a, e.b))
    out = []
    for ep in episodes:
        t, rule, what = ep.breaches[0]
        out.append(
            Departure(t, (ep.a, ep.b), ep.type, ep.give_way, ep.stand_on, rule, ep.describe_breach(t, rule, what))
        )
    return out
