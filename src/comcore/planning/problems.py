"""What the solution list works on beyond the paper: conflicts *and* close-quarters breaches.

A *problem* is a vertex or swap conflict (unsafe) or a breach of the close-quarters
rules (unseamanlike). Problems are ordered in time; at one instant a conflict comes
before a breach. Pairs whose two vessels are both *certified* — planned by the
space-time planner against every other vessel's current plan — are skipped: they
were made consistent with each other when the later of the two was planned.
"""

from __future__ import annotations

from collections.abc import Mapping, Set
from dataclasses import dataclass

from comcore.model.conflict import Conflict, ConflictKind, Path
from comcore.model.geometry import DELTAS, Cell
from comcore.model.scenario import Scenario
from comcore.planning.close_quarters import (
    A_GIVES_WAY,
    B_GIVES_WAY,
    HEAD_ON,
    Episode,
    entry_code,
    sweep,
    tracks_for,
)
from comcore.planning.conflicts import iter_conflicts
from comcore.planning.tracks import Track

__all__ = ["Problem", "Situation", "earliest_problem", "conflict_situation"]


@dataclass(frozen=True)
class Problem:
    """The earliest thing wrong with a plan."""

    key: tuple[int, int, str, str]
    time: int
    cell: Cell
    vessels: tuple[str, str]
    kind: str  # vertex | swap | close-quarters
    conflict: Conflict | None = None
    episode: Episode | None = None
    rule: str | None = None
    what: str | None = None

    def describe(self) -> str:
        if self.conflict is not None:
            return self.conflict.describe()
        assert self.episode is not None and self.rule is not None and self.what is not None
        return self.episode.describe_breach(self.time, self.rule, self.what)

    def as_conflict(self) -> Conflict:
        """The problem as a conflict record (a breach becomes a ``close-quarters`` one)."""
        if self.conflict is not None:
            return self.conflict
        return Conflict.close_quarters(self.time, self.cell, *self.vessels, self.describe())


@dataclass(frozen=True)
class Situation:
    """A COLREGs situation: type, roles and the rules that govern it."""

    type: str  # head-on | crossing | overtaking | obstruction
    give_way: str | None
    stand_on: str | None
    rules: tuple[str, ...]


def earliest_problem(
    scenario: Scenario,
    paths: Mapping[str, Path],
    certified: Set[str],
    tracks: Mapping[str, Track] | None = None,
) -> Problem | None:
    """The first problem in time among pairs with at least one uncertified vessel, by sweeping
    the whole plan — the reference the solver's incremental
    :class:`~comcore.planning.watch.ProblemWatch` is held to (property tests).

    The close-quarters sweep stops at the first step with an eligible breach, and never goes
    past the earliest conflict (at one step a vertex conflict comes first, a swap after).
    """
    best: Problem | None = None
    for c in iter_conflicts(paths, scenario.at_goal):
        if not (c.vessels[0] in certified and c.vessels[1] in certified):
            best = Problem((c.key[0], 0, *c.vessels), c.time, c.cell, c.vessels, c.kind.value, conflict=c)
            break
    for t, _, found in sweep(tracks if tracks is not None else tracks_for(scenario, paths)):
        if t < 0 or (best is not None and (2 * t, 1) > best.key[:2]):
            break
        eligible = [(ep, rule, what) for ep, rule, what in found if not (ep.a in certified and ep.b in certified)]
        if eligible:
            ep, rule, what = min(eligible, key=lambda f: (f[0].a, f[0].b))
            cell = paths[ep.a][min(t, len(paths[ep.a]) - 1)]
            return Problem(
                (2 * t, 1, ep.a, ep.b), t, cell, (ep.a, ep.b), "close-quarters", episode=ep, rule=rule, what=what
            )
    return best


def conflict_situation(tracks: Mapping[str, Track], conflict: Conflict) -> Situation:
    """Classify a conflict by the two courses at the moment it happens."""
    i, j = conflict.vessels
    t = conflict.time + (1 if conflict.kind is ConflictKind.SWAP else 0)
    ti, tj = tracks[i], tracks[j]
    if not ti.under_way(t) or not tj.under_way(t):
        moving = j if not ti.under_way(t) else i
        still = i if moving == j else j
        return Situation("obstruction", moving, still, ("8",))
    hi, hj = ti.course(t), tj.course(t)
    code = entry_code(hi, hj, True, True)
    if code == HEAD_ON:
        return Situation("head-on", None, None, ("14",))
    if code == A_GIVES_WAY:
        return Situation("crossing", i, j, ("15", "16", "17"))
    if code == B_GIVES_WAY:
        return Situation("crossing", j, i, ("15", "16", "17"))
    # Same course: the vessel astern is overtaking and keeps out of the way (Rule 13).
    pi, pj = ti.cell(t - 1) if t else ti.cell(t), tj.cell(t - 1) if t else tj.cell(t)
    astern = i
    if hi is not None and pi is not None and pj is not None:
        ux, uy = DELTAS[hi]
        astern = j if (pi[0] - pj[0]) * ux + (pi[1] - pj[1]) * uy > 0 else i
    return Situation("overtaking", astern, j if astern == i else i, ("13",))


def episode_situation(ep: Episode) -> Situation:
    """The situation of a judged close-quarters episode."""
    if ep.type == "head-on":
        return Situation("head-on", None, None, ("14",))
    return Situation("crossing", ep.give_way, ep.stand_on, ("15", "16", "17"))
