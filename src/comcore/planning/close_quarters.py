"""Close quarters, judged as a mariner would — the definition comcore implements and tests.

Two vessels are in **close quarters** while both are present and within two cells of
each other (Chebyshev distance ≤ 2). Each maximal run of such steps is an
*episode*, judged by the two courses on entering it (see :class:`~.tracks.Track`):

- **reciprocal courses — head-on** (Rule 14): when they draw abeam, each has the
  other on her **port** side. In the frame of ``a``'s entry course, with ``s`` the
  other's distance ahead and ``c`` her distance to port, drawing abeam is ``s``
  going from positive to zero or below; then ``c`` must be positive (at both steps
  when ``s`` jumps over zero). The frame of ``b`` gives the same numbers.
- **perpendicular courses — crossing**: the give-way vessel is the one with the
  other on her starboard side, i.e. the other's course is her own turned to port.
  The give-way never stands on the stand-on's track line ahead of the stand-on
  (Rule 15), and the stand-on keeps course and speed — one cell per step on her
  entry course, no turn, no hold — while in close quarters (Rule 17).
- **same course** (overtaking) is not judged here.

Only vessels under way are judged: an episode entered with a vessel moored on her
goal (``stay``) is not an encounter but an obstruction to keep clear of, and the
checks stop once either vessel arrives.

The same step rule (:func:`step_violations`) is used by the judge on whole plans and
by the space-time planner while it searches, so what the planner avoids is exactly
what ``comcore check --colregs`` reports.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from comcore.model.conflict import Path
from comcore.model.geometry import DELTAS, Cell
from comcore.model.scenario import Scenario
from comcore.planning.tracks import Track

__all__ = [
    "Episode",
    "HEAD_ON",
    "A_GIVES_WAY",
    "B_GIVES_WAY",
    "NOT_JUDGED",
    "entry_code",
    "CODE_OF_TURN",
    "new_episode",
    "step_violations",
    "judge_plan",
    "sweep",
    "tracks_for",
]

HEAD_ON, A_GIVES_WAY, B_GIVES_WAY, NOT_JUDGED = 0, 1, 2, 3
CQ_RANGE = 2


#: The code of an episode of two vessels under way, by the quarter turns clockwise from a's
#: entry course to b's: the same course is overtaking (judged elsewhere); a half turn head-on;
#: b's course a's turned to port (three quarters) means b comes from a's starboard side, so a
#: keeps out of the way. Indexed directly by the planner's hot loop.
CODE_OF_TURN = (NOT_JUDGED, B_GIVES_WAY, HEAD_ON, A_GIVES_WAY)


def entry_code(ha: int | None, hb: int | None, a_under_way: bool, b_under_way: bool) -> int:
    """How an episode entered on courses ``ha`` and ``hb`` is judged (:data:`CODE_OF_TURN`)."""
    if ha is None or hb is None or not (a_under_way and b_under_way):
        return NOT_JUDGED
    return CODE_OF_TURN[(hb - ha) % 4]


_STARBOARD = (("14", "starboard"),)
_AHEAD = (("15", "ahead"),)
_OFF = (("17", "stand-on"),)
_AHEAD_AND_OFF = _AHEAD + _OFF


def step_violations(
    code: int,
    ha0: int,
    hb0: int,
    a_prev: Cell | None,
    a_now: Cell,
    b_prev: Cell | None,
    b_now: Cell,
) -> tuple[tuple[str, str], ...]:
    """Breaches at one step of an episode, as ``(rule, what)`` pairs.

    ``a_prev``/``b_prev`` are ``None`` at the step the episode is entered. The
    vessels are both under way (the caller checks).
    """
    # Plain arithmetic (this runs for every move the space-time planner weighs): with (ux, uy)
    # a course, the distance ahead of d is d·u and to port d·(-uy, ux), to starboard d·(uy, -ux).
    if code == HEAD_ON:
        ux, uy = DELTAS[ha0]
        dx, dy = b_now[0] - a_now[0], b_now[1] - a_now[1]
        s, c = dx * ux + dy * uy, dy * ux - dx * uy
        if a_prev is None or b_prev is None:
            return _STARBOARD if s == 0 and c <= 0 else ()
        px, py = b_prev[0] - a_prev[0], b_prev[1] - a_prev[1]
        sp, cp = px * ux + py * uy, py * ux - px * uy
        if sp > 0 and s <= 0 and (c <= 0 or (s < 0 and cp <= 0)):
            return _STARBOARD
        return ()
    if code == A_GIVES_WAY or code == B_GIVES_WAY:
        if code == A_GIVES_WAY:
            g_now, s_prev, s_now, hs0 = a_now, b_prev, b_now, hb0
        else:
            g_now, s_prev, s_now, hs0 = b_now, a_prev, a_now, ha0
        ux, uy = DELTAS[hs0]
        dx, dy = g_now[0] - s_now[0], g_now[1] - s_now[1]
        ahead = dx * uy - dy * ux == 0 and dx * ux + dy * uy > 0
        off = s_prev is not None and (s_now[0] - s_prev[0] != ux or s_now[1] - s_prev[1] != uy)
        if ahead:
            return _AHEAD_AND_OFF if off else _AHEAD
        return _OFF if off else ()
    return ()


@dataclass
class Episode:
    """One close-quarters episode of vessels ``a`` and ``b`` (``a < b``), steps ``start..end``."""

    a: str
    b: str
    start: int
    end: int
    type: str  # head-on | crossing | not-judged
    give_way: str | None
    stand_on: str | None
    breaches: list[tuple[int, str, str]] = field(default_factory=list)  # (step, rule, what)

    @property
    def judged(self) -> bool:
        return self.type in ("head-on", "crossing")

    @property
    def compliant(self) -> bool:
        return not self.breaches

    def describe_breach(self, t: int, rule: str, what: str) -> str:
        if what == "starboard":
            return f"{self.a} and {self.b} pass starboard to starboard at step {t} (Rule 14)"
        if what == "ahead":
            return f"{self.give_way} stands on {self.stand_on}'s track ahead of her at step {t} (Rule 15)"
        return f"{self.stand_on}, stand-on, does not keep her course and speed at step {t} (Rule 17)"


def tracks_for(scenario: Scenario, paths: Mapping[str, Path]) -> dict[str, Track]:
    """A :class:`Track` per vessel of ``paths``."""
    return {v.id: Track(paths[v.id], v.heading, scenario.at_goal) for v in scenario.vessels if v.id in paths}


def judge_plan(scenario: Scenario, paths: Mapping[str, Path]) -> list[Episode]:
    """Every close-quarters episode of the plan, judged; in order of start, then ids."""
    tracks = tracks_for(scenario, paths)
    done: list[Episode] = []
    for _, closed, _ in sweep(tracks):
        done.extend(closed)
    done.sort(key=lambda e: (e.start, e.a, e.b))
    return done


def sweep(
    tracks: Mapping[str, Track],
) -> Iterator[tuple[int, list[Episode], list[tuple[Episode, str, str]]]]:
    """Walk the plan step by step: at each step ``t``, the episodes that closed before it (all
    of them, at the end, with ``t = -1``) and the breaches found at ``t`` in pair order.

    Lazy, so that a caller that needs only the earliest breach stops early.
    """
    ids = sorted(tracks)
    horizon = max((tr.end for tr in tracks.values()), default=0) + 1
    open_: dict[tuple[str, str], tuple[Episode, int]] = {}
    for t in range(horizon + 1):
        here: dict[Cell, str] = {}
        for v in ids:
            c = tracks[v].cell(t)
            if c is not None:
                here[c] = v  # a shared cell is a conflict, reported by the validator
        near: set[tuple[str, str]] = set()
        for c, v in here.items():
            for dx in range(-CQ_RANGE, CQ_RANGE + 1):
                for dy in range(-CQ_RANGE, CQ_RANGE + 1):
                    w = here.get((c[0] + dx, c[1] + dy))
                    if w is not None and v < w:
                        near.add((v, w))
        closed = [open_.pop(pair)[0] for pair in sorted(set(open_) - near)]
        found: list[tuple[Episode, str, str]] = []
        for a, b in sorted(near):
            ta, tb = tracks[a], tracks[b]
            entry = (a, b) not in open_
            if entry:
                code = entry_code(ta.course(t), tb.course(t), ta.under_way(t), tb.under_way(t))
                open_[(a, b)] = (new_episode(a, b, t, code), code)
            ep, code = open_[(a, b)]
            ep.end = t
            if code == NOT_JUDGED or not (ta.under_way(t) and tb.under_way(t)):
                continue
            ha0, hb0 = ta.course(ep.start), tb.course(ep.start)
            assert ha0 is not None and hb0 is not None
            prev = (None, None) if entry else (ta.cell(t - 1), tb.cell(t - 1))
            for rule, what in step_violations(code, ha0, hb0, prev[0], ta.cell(t), prev[1], tb.cell(t)):  # type: ignore[arg-type]
                ep.breaches.append((t, rule, what))
                found.append((ep, rule, what))
        yield t, closed, found
    yield -1, [ep for ep, _ in open_.values()], []


def new_episode(a: str, b: str, t: int, code: int) -> Episode:
    """The episode of ``a < b`` entered at step ``t``, judged by its :func:`entry_code`."""
    if code == HEAD_ON:
        return Episode(a, b, t, t, "head-on", None, None)
    if code == A_GIVES_WAY:
        return Episode(a, b, t, t, "crossing", a, b)
    if code == B_GIVES_WAY:
        return Episode(a, b, t, t, "crossing", b, a)
    return Episode(a, b, t, t, "not-judged", None, None)
