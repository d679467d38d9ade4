"""The simulator: vessels fly grid plans in continuous time; online, they replan with COMCORE.

**Timing.** A grid step lasts ``step_s = cell_size / (0.85 × slowest cruising speed)``:
the plan is synchronous, so every vessel keeps the fleet's schedule, with 15 % of speed
in hand to catch up after a sharp turn (a faster vessel simply cruises below her top
speed). Under the plan a reflex keeps a safe speed: a vessel slows when another is
within three of her lengths ahead, and stops at half of that.

**Offline** (``solution`` given): every vessel flies her path of the solution.

**Online** (the paper's setting, the default): every vessel starts on her own phase-1
path. At every step boundary (``t = k · step_s``) all vessels broadcast position,
course and goal. When two vessels not already planned together are within
``trigger_cells`` cells of each other, the *group* — every vessel linked to them by
such proximity — replans: **each member computes the plan herself**, from her own
view (the broadcast states of the group, listed from her own point of view: herself
first, then by distance), with positions snapped to the cell containing them and
courses to N, E, S or W (the leg of her plan she is on). The simulator compares the
plans; any difference is a *disagreement*, reported as an error, and then each vessel
follows her own. A pair planned together is not triggered again until it has opened
to ``1.5 ×`` the trigger distance, or one of the two has replanned without the other.

Why at step boundaries: then every vessel on a plan is at a cell centre, so snapping
gives the plans' own cells, and every plan keeps the fleet's one clock. Two vessels
outside the trigger distance (more than 3 cells) cannot meet in one cell or swap
before the next boundary, so leaving them to the next replan is safe.

Every loop is bounded: the run stops at ``max_time_s`` (by default four times the
longest phase-1 voyage, plus a minute) whether or not everyone has arrived.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from comcore.errors import ComcoreError
from comcore.model.conflict import Path
from comcore.model.geometry import Cell, Heading
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.solution import Solution
from comcore.model.vessel import Vessel
from comcore.planning import compiled
from comcore.planning.astar import plan_all
from comcore.planning.solver import solve
from comcore.sim.guidance import Guidance, TimedPlan
from comcore.sim.kinematics import ShipState, advance, angle_diff

__all__ = ["SimConfig", "Sample", "ReplanEvent", "SimResult", "simulate"]


#: The schedule runs at this share of the slowest cruising speed, leaving headroom for a vessel
#: that has fallen behind (after a sharp turn) to catch up with her plan.
SCHEDULE_SHARE = 0.85
#: Safe speed (Rule 6): a vessel slows when another is within this many of her lengths ahead
#: (within 60° of her bow), and stops at half of it.
SAFE_SPEED_LENGTHS = 3.0


@dataclass(frozen=True)
class SimConfig:
    dt: float = 0.1  # s, from MIN_DT_S to 1
    trigger_cells: float = 3.0  # the paper: COMCORE starts when two vessels are 3 cells (30 m) apart
    max_time_s: float | None = None
    safe_speed: bool = True  # the safe-speed reflex under the plan


#: An online run of this many vessels or more replans with the compiled loops (when installed): its
#: replans are hundreds of solves (a fresh process, transit traffic: 30 vessels on 32 × 32, 60
#: replans, 3.7 s in Python against 5.0 s with the loops' loading; 50, 99 replans, 15.0 against
#: 7.8 s; 100 on 64 × 64, 255 replans, 52 against 26 s). The plans are the same either way.
ONLINE_COMPILED_FROM = 40

#: The shortest time step: a run is ``max_time / dt`` steps (1 ms: the paper's crossing is 470 000,
#: a few seconds; a nanosecond would be 10¹¹, a run that never ends).
MIN_DT_S = 0.001


@dataclass(frozen=True)
class Sample:
    """One row of the trace."""

    t: float
    vessel: str
    x: float
    y: float
    heading: float
    speed: float
    mode: str  # phase-1 | comcore | offline | holding | arrived | moored
    cell: Cell


@dataclass
class ReplanEvent:
    """A replan of a group: when, who, whether they agreed, and the encounters found."""

    t: float
    vessels: tuple[str, ...]
    agreed: bool
    status: str  # solved | unresolved | failed
    plans: dict[str, Path] = field(default_factory=dict)
    encounters: list[str] = field(default_factory=list)
    detail: str = ""


@dataclass
class SimResult:
    scenario: Scenario
    step_s: float
    samples: list[Sample]
    events: list[ReplanEvent]
    phase1: dict[str, Path]
    plans: dict[str, list[tuple[float, Path]]]  # per vessel, the plans she followed and from when
    arrival_s: dict[str, float | None]
    distance_m: dict[str, float]


def _cell_of(x: float, y: float, size: float) -> Cell:
    return (int(math.floor(x / size)), int(math.floor(y / size)))


def simulate(scenario: Scenario, solution: Solution | None = None, config: SimConfig | None = None) -> SimResult:
    """Fly ``scenario``: offline along ``solution``'s paths, or online with COMCORE replans."""
    cfg = config or SimConfig()
    if not MIN_DT_S <= cfg.dt <= 1.0:
        raise ValueError(f"dt must be from {MIN_DT_S} to 1 second, not {cfg.dt}")
    grid = scenario.grid
    L = grid.cell_size
    vessels = {v.id: v for v in scenario.vessels}
    if solution is None and len(vessels) >= ONLINE_COMPILED_FROM:
        compiled.prefer()  # (the replans: many solves, where loading the compiled loops is soon won back)
    step_s = L / (SCHEDULE_SHARE * min(v.speed for v in scenario.vessels))
    phase1 = plan_all(grid, scenario.vessels)
    paths = dict(solution.paths) if solution is not None else dict(phase1)
    mode = "offline" if solution is not None else "phase-1"
    guides = {vid: Guidance(TimedPlan(paths[vid], 0.0, step_s, L), vessels[vid].speed) for vid in vessels}
    plans = {vid: [(0.0, paths[vid])] for vid in vessels}
    modes = dict.fromkeys(vessels, mode)
    states = {}
    for vid, v in vessels.items():
        first = v.heading if v.heading is not None else _first_heading(paths[vid])
        cx, cy = grid.centre_m(v.start)
        states[vid] = ShipState(cx, cy, float(first.degrees), 0.0)
    horizon = max(len(p) for p in phase1.values()) * step_s
    max_time = cfg.max_time_s if cfg.max_time_s is not None else 4 * horizon + 60.0
    arrival: dict[str, float | None] = dict.fromkeys(vessels)
    distance = dict.fromkeys(vessels, 0.0)
    present = set(vessels)
    near = _Neighbours(max(SAFE_SPEED_LENGTHS * v.length for v in vessels.values()), states, present)
    coordinated: set[tuple[str, str]] = set()
    samples: list[Sample] = []
    events: list[ReplanEvent] = []
    n_steps = int(math.ceil(max_time / cfg.dt))
    # Replans happen on the fleet's clock, at step boundaries: every vessel on a plan is then at
    # a cell centre, so the snapped positions are the plans' own cells and all plans keep one clock.
    boundaries = {round(j * step_s / cfg.dt) for j in range(int(max_time / step_s) + 2)}
    for k in range(n_steps + 1):
        t = k * cfg.dt
        if solution is None and k in boundaries:
            courses = {vid: _course_on_plan(guides[vid].plan, t, L, states[vid]) for vid in present}
            for ev in _triggers(scenario, t, states, courses, present, arrival, coordinated, cfg):
                events.append(ev)
                for vid, path in ev.plans.items():
                    guides[vid] = Guidance(TimedPlan(path, t, step_s, L), vessels[vid].speed)
                    plans[vid].append((t, path))
                    modes[vid] = "comcore"
        for vid in sorted(present):
            s = states[vid]
            samples.append(
                Sample(
                    round(t, 6),
                    vid,
                    s.x,
                    s.y,
                    s.heading,
                    s.speed,
                    _mode(vid, modes, arrival, guides, t),
                    _cell_of(s.x, s.y, L),
                )
            )
        if not present or all(arrival[v] is not None for v in present) and scenario.at_goal is AtGoal.STAY:
            break
        for vid in sorted(present):
            if arrival[vid] is not None:
                continue
            s = states[vid]
            heading, speed, arrived = guides[vid].command(t, s.x, s.y)
            if arrived:
                arrival[vid] = t
                states[vid] = ShipState(s.x, s.y, s.heading, 0.0)
                continue
            v = vessels[vid]
            if cfg.safe_speed:
                speed = min(speed, _safe_speed(vid, s, states, near.around(s), vessels))
            nxt = advance(
                s,
                heading_cmd=s.heading if heading is None else heading,
                speed_cmd=speed,
                dt=cfg.dt,
                turn_rate=v.turn_rate,
            )
            distance[vid] += math.hypot(nxt.x - s.x, nxt.y - s.y)
            states[vid] = nxt
            near.move(vid, nxt)
        if scenario.at_goal is AtGoal.LEAVE:
            gone = {v for v in present if arrival[v] is not None and arrival[v] < t}
            present -= gone
            near.drop(gone)
    return SimResult(scenario, step_s, samples, events, phase1, plans, arrival, distance)


class _Neighbours:
    """The vessels at sea by squares of ``side`` metres, at least the longest safe-speed reach, kept
    as they move: a vessel within reach of another is in one of the nine squares around hers. The
    safe speed read every vessel at sea for each, a run quadratic in the fleet (100 vessels on
    64 × 64 offline: 47 s, a third of it there); it reads those squares' (the same answer: the
    vessels out of reach count for nothing, and the limit is a minimum, in any order)."""

    def __init__(self, side: float, states: Mapping[str, ShipState], present: set[str]) -> None:
        self.side = side
        self.square: dict[str, tuple[int, int]] = {}
        self.members: dict[tuple[int, int], set[str]] = {}
        for vid in present:
            key = self._key(states[vid])
            self.square[vid] = key
            self.members.setdefault(key, set()).add(vid)

    def _key(self, s: ShipState) -> tuple[int, int]:
        return math.floor(s.x / self.side), math.floor(s.y / self.side)

    def move(self, vid: str, s: ShipState) -> None:
        key, old = self._key(s), self.square[vid]
        if key != old:
            self.members[old].discard(vid)
            self.members.setdefault(key, set()).add(vid)
            self.square[vid] = key

    def drop(self, gone: set[str]) -> None:
        for vid in gone:
            self.members[self.square.pop(vid)].discard(vid)

    def around(self, s: ShipState) -> list[str]:
        """The vessels in the nine squares around ``s``: every one within ``side`` of it, and some more."""
        kx, ky = self._key(s)
        out: list[str] = []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                out.extend(self.members.get((kx + dx, ky + dy), ()))
        return out


def _safe_speed(
    vid: str, s: ShipState, states: Mapping[str, ShipState], nearby: Iterable[str], vessels: Mapping[str, Vessel]
) -> float:
    """The speed limit a vessel close ahead imposes: none beyond ``SAFE_SPEED_LENGTHS`` lengths,
    falling to zero at half of that (a last-resort reflex under the plan, Rules 6 and 8(e)).
    When each is ahead of the other, only the vessel with the later id yields, so two
    vessels never wait for each other for ever. ``nearby`` holds at least every vessel at sea
    within that reach (:class:`_Neighbours`)."""
    reach = SAFE_SPEED_LENGTHS * vessels[vid].length
    limit = math.inf
    for other in nearby:
        if other == vid:
            continue
        o = states[other]
        d = math.hypot(o.x - s.x, o.y - s.y)
        if d >= reach or d == 0 or not _ahead(s, o):
            continue
        if _ahead(o, s) and vid < other:
            continue
        limit = min(limit, vessels[vid].speed * max(0.0, (d - reach / 2) / (reach / 2)))
    return limit


def _ahead(a: ShipState, b: ShipState) -> bool:
    """Whether ``b`` lies within 60° of ``a``'s bow."""
    bearing = math.degrees(math.atan2(b.x - a.x, b.y - a.y)) % 360.0
    return abs(angle_diff(bearing, a.heading)) <= 60.0


def _first_heading(path: Path) -> Heading:
    for a, b in zip(path, path[1:], strict=False):
        if a != b:
            return Heading.between(a, b)
    return Heading.N


def _mode(
    vid: str, modes: Mapping[str, str], arrival: Mapping[str, float | None], guides: Mapping[str, Guidance], t: float
) -> str:
    if arrival[vid] is not None:
        return "arrived" if arrival[vid] == t else "moored"
    _, moving = guides[vid].plan.due(t)
    return modes[vid] if moving or guides[vid].plan.due(t)[0] >= guides[vid].plan.length_m() else "holding"


def _triggers(
    scenario: Scenario,
    t: float,
    states: Mapping[str, ShipState],
    courses: Mapping[str, Heading],
    present: set[str],
    arrival: Mapping[str, float | None],
    coordinated: set[tuple[str, str]],
    cfg: SimConfig,
) -> list[ReplanEvent]:
    L = scenario.grid.cell_size
    ids = sorted(present)
    reach = cfg.trigger_cells * L
    near: dict[str, set[str]] = {v: set() for v in ids}
    fresh = []
    for i, a in enumerate(ids):
        for b in ids[i + 1 :]:
            d = math.hypot(states[a].x - states[b].x, states[a].y - states[b].y)
            if d <= reach:
                near[a].add(b)
                near[b].add(a)
                if (a, b) not in coordinated:
                    fresh.append((a, b))
            elif d > 1.5 * reach:
                coordinated.discard((a, b))
    events = []
    done: set[str] = set()
    for a, _ in fresh:
        if a in done:
            continue
        group = _component(a, near)
        done |= group
        members = tuple(sorted(group))
        events.append(_replan_group(scenario, t, members, states, courses, arrival))
        # The members' plans are new: only the group's own pairs are planned together now.
        coordinated.difference_update({p for p in coordinated if (p[0] in group) != (p[1] in group)})
        coordinated.update((x, y) for x in members for y in members if x < y)
    return events


def _course_on_plan(plan: TimedPlan, t: float, size: float, state: ShipState) -> Heading:
    """The course a vessel broadcasts: the leg of her plan she is on, if she is where the plan
    has her (at a step boundary, mid-turn, her compass heading is ambiguous), else her
    compass heading rounded to the nearest of N, E, S, W.

    On her plan, the leg is the one into her cell — or the next one, out of it, once she has
    swung nearer to it (guidance begins a turn before the cell's centre); and if she is more
    than 45° off both (she stopped before a turn was done), her compass. Until session 25 it was
    always the leg in: a group replanned while she was swinging could be given a first move that,
    on her real heading, was nearly a reversal, and while she came about another vessel entered
    the cell she was leaving. Over 300 online runs of ten-vessel transit traffic (7 × 7, 10 × 10
    and 15 × 15, seeds 0–99) the smallest hull clearance went from 0.91 m (three runs under a
    2.4 m hull length) to 3.26 m, with no disagreement and every vessel arriving."""
    k = int(round((t - plan.t0) / plan.step_s))
    cell = _cell_of(state.x, state.y, size)
    if 0 <= k < len(plan.cells) and plan.cells[k] == cell:
        for j in range(k, 0, -1):
            if plan.cells[j] != plan.cells[j - 1]:
                leg = Heading.between(plan.cells[j - 1], plan.cells[j])  # the leg in
                if k + 1 < len(plan.cells) and plan.cells[k + 1] != cell:
                    goes = Heading.between(cell, plan.cells[k + 1])  # the next (a tie keeps the leg in)
                    if _off(state, goes) < _off(state, leg):
                        leg = goes
                if _off(state, leg) <= 45.0:
                    return leg
                break  # (far off both, as when she stopped before her turn was done: her compass)
    return Heading.nearest(state.heading)


def _off(state: ShipState, course: Heading) -> float:
    """How many degrees her heading is off ``course``."""
    return abs(angle_diff(state.heading, course.degrees))


def _component(start: str, near: Mapping[str, set[str]]) -> set[str]:
    seen, todo = {start}, [start]
    while todo:
        for w in near[todo.pop()]:
            if w not in seen:
                seen.add(w)
                todo.append(w)
    return seen


def _replan_group(
    scenario: Scenario,
    t: float,
    members: tuple[str, ...],
    states: Mapping[str, ShipState],
    courses: Mapping[str, Heading],
    arrival: Mapping[str, float | None],
) -> ReplanEvent:
    """Every member plans the group from her own view; the plans are compared."""
    results: dict[str, dict[str, Path] | str] = {}
    solutions: dict[str, Solution] = {}
    for me in members:
        try:
            view = _view(scenario, me, members, states, courses, arrival)
            sol = solve(view)
        except ComcoreError as exc:
            results[me] = f"{type(exc).__name__}: {exc}"
            continue
        results[me] = dict(sol.paths) if sol.solved else f"unresolved: {sol.unresolved[0].reason}"
        solutions[me] = sol
    reference = results[members[0]]
    failed = [not isinstance(r, dict) for r in results.values()]
    # Plans must be identical; failures agree when every member failed (their messages may list
    # the vessels in her own order).
    agreed = all(failed) or (not any(failed) and all(r == reference for r in results.values()))
    if any(failed):
        detail = "; ".join(f"{v}: {r}" for v, r in results.items() if not isinstance(r, dict))
        return ReplanEvent(t, members, agreed, "failed", {}, [], detail)
    plans = {me: results[me][me] for me in members}  # type: ignore[index]
    sol = solutions[members[0]]
    words = [f"{e.type} {' & '.join(e.vessels)}: {e.manoeuvre}" for e in sol.encounters]
    detail = "" if agreed else "plans differ: " + ", ".join(m for m in members if results[m] != reference)
    return ReplanEvent(t, members, agreed, "solved", plans, words, detail)


def _view(
    scenario: Scenario,
    me: str,
    members: tuple[str, ...],
    states: Mapping[str, ShipState],
    courses: Mapping[str, Heading],
    arrival: Mapping[str, float | None],
) -> Scenario:
    """The scenario as vessel ``me`` sees it: the group from the broadcasts, herself first."""
    L = scenario.grid.cell_size
    own = states[me]
    order = sorted(members, key=lambda v: (v != me, math.hypot(states[v].x - own.x, states[v].y - own.y)))
    fleet = []
    for vid in order:
        v = scenario.vessel(vid)
        s = states[vid]
        cell = _cell_of(s.x, s.y, L)
        heading = None if arrival[vid] is not None else courses[vid]
        start = v.goal if arrival[vid] is not None else cell
        fleet.append(Vessel(vid, start, v.goal, heading, v.meta, v.speed, v.length, v.turn_rate))
    _check_view(scenario, fleet)
    # Named for the vessel that computes it: nothing about the viewer may change the answer.
    return Scenario(f"{scenario.name}@{me}", scenario.grid, tuple(fleet), scenario.at_goal)


def _check_view(scenario: Scenario, fleet: list[Vessel]) -> None:
    starts: dict[Cell, str] = {}
    for v in fleet:
        if not scenario.grid.is_water(v.start):
            raise ComcoreError(f"{v.id} is in cell {list(v.start)}, which is not open water")
        if v.start in starts:
            raise ComcoreError(f"{starts[v.start]} and {v.id} are both in cell {list(v.start)}")
        starts[v.start] = v.id
