"""Running the benchmark: every instance in a child process with a time limit, then a table and a plot.

Suites:

- **scaling** — transit traffic (``comcore.traffic.transit_scene``) with and without 10 %
  land: fleets of 2, 10, 50, 100, 200, 500, 1000 vessels on grids of 7, 32, 64, 128, 256
  cells a side, where the borders hold the fleet;
- **open** — open water with vessels anywhere (``comcore.traffic.random_scene``: random
  starts, goals and headings, ``leave``): 100, 500 and 1000 vessels on 256 × 256. Transit
  traffic fills the borders, every vessel entering at once — at 1000 vessels on 256 × 256,
  1000 of the 1016 border cells, four solid walls of vessels marching into each other — so
  the issue's "1000 vessels on open water" target is measured on both;
- **peers** — random distinct starts and goals on an empty grid, ``at_goal: stay`` (the
  multi-agent path finding setting), comcore and pymapf's ``lacam``, ``pibt``, ``cbs``,
  ``wcbs`` side by side on identical instances in the same run;
- **movingai** — the standard MovingAI maps and scenarios, first k agents, ``stay``;
- **paper** — the paper's 7 × 7 scenes shipped with comcore, solved by comcore and by the paper's
  literal method (:data:`LITERAL`).

Every solve — comcore's and the peers' alike — is repeated and the best run kept
(:func:`~comcore.bench.timing.best_of`): under half a second up to 20 times (a second in all), else up to 3 times
while that fits in 15 s. The first run in a fresh process is cold, and on this shared
machine one timing is off by ±20 %. ``bench.md`` opens with the
issue's targets, each worked out from the rows of the same run.

On a peers instance comcore and each peer are timed in turn, :data:`PEER_ROUNDS` rounds, each
one's best round kept, so that a drift of the machine's speed over minutes does not enter their
ratio.

Each run happens in a forked child (so a slow instance is stopped at the time limit and
memory is measured in isolation; the scene is made before, so that the limit is the solver's
alone): the wall time of ``solve``, its phase-1 and phase-2 times, and the peak of Python
allocations (tracemalloc, in a second, traced run when the first took under :data:`TRACED_UNDER_S`).
Before the first child the parent loads every compiled loop a bench solve calls
(:func:`comcore.bench.warm.warm_up`), so that the children inherit them; a row whose timed solves
still loaded one says so in its note.
"""

from __future__ import annotations

import multiprocessing as mp
import signal
import time
import tracemalloc
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from fnmatch import fnmatchcase
from pathlib import Path
from typing import Any

from comcore.bench import stopping
from comcore.bench.lower_bound import cost_ratio, lower_bound
from comcore.bench.machine import machine
from comcore.bench.report import COLUMNS, NO_TARGETS, targets, write, write_csv
from comcore.bench.solvers import LITERAL, OURS, SOLVE_ARGS, TRACED_UNDER_S, UNMENDED
from comcore.bench.timing import best_of
from comcore.errors import InputError
from comcore.io.atomic import make_folder
from comcore.model.scenario import AtGoal, Scenario

__all__ = ["Instance", "instances", "run_bench"]

FLEETS = (2, 10, 50, 100, 200, 500, 1000)
SIDES = (7, 32, 64, 128, 256)


@dataclass(frozen=True)
class Instance:
    suite: str
    name: str
    make: Callable[[], Scenario]
    vessels: int
    side: int
    land: float
    peers: bool = False
    #: A MovingAI instance's map (its file's stem) and family (its map and scenario file: one
    #: family's instances differ in k alone, and a solver that fails one is not run on the larger).
    map: str = ""
    family: str = ""


def _transit(seed: int, side: int, n: int, land: float) -> Callable[[], Scenario]:
    def make() -> Scenario:
        from comcore.traffic import transit_scene

        return transit_scene(seed, width=side, height=side, vessels=n, land=land)

    return make


def _open(seed: int, side: int, n: int) -> Callable[[], Scenario]:
    def make() -> Scenario:
        from comcore.traffic import random_scene

        return random_scene(seed, width=side, height=side, vessels=n)

    return make


def _random_stay(seed: int, side: int, n: int) -> Callable[[], Scenario]:
    def make() -> Scenario:
        import random

        from comcore.model.grid import Grid
        from comcore.model.vessel import Vessel

        rng = random.Random(f"bench/{seed}/{side}/{n}")
        cells = [(x, y) for x in range(side) for y in range(side)]
        starts, goals = rng.sample(cells, n), rng.sample(cells, n)
        fleet = tuple(Vessel(f"a{k:04d}", s, g) for k, (s, g) in enumerate(zip(starts, goals, strict=True)))
        return Scenario(f"random-{side}-n{n}", Grid(side, side), fleet, AtGoal.STAY)

    return make


def _paper(name: str) -> Callable[[], Scenario]:
    def make() -> Scenario:
        from comcore.demo import scenario_path
        from comcore.io.scenario_file import load_scenario

        return load_scenario(scenario_path(name))

    return make


def _movingai(map_name: str, scen: str, k: int) -> Callable[[], Scenario]:
    def make() -> Scenario:
        from comcore.bench.movingai import movingai_scenario

        return movingai_scenario(map_name, scen, k)

    return make


#: The fleet sizes of the MovingAI suite on each map (the first k agents of its scenario file).
MOVINGAI_AGENTS = (10, 20, 40, 80)
#: On the benchmark's own two scenario files, on to the crowds published results run them at: where
#: comcore stops keeping up with lacam is part of the comparison (session 33's run: 25 × lacam's time
#: at 320 agents on ``random-32-32-10``; on ``random-32-32-20`` 5 × at 160, and at 320 no vessel order
#: works, where lacam takes 9.5 s). About four minutes of a whole run (docs/bench.md, Session 33).
CROWD_AGENTS = (*MOVINGAI_AGENTS, 160, 320)

#: The MovingAI suite's maps, scenario files and fleet sizes (``data/mapf``): the benchmark's own
#: ``random-1`` of the two maps it came with, then a scenario made the benchmark's way (``-comcore-1``:
#: :mod:`comcore.bench.random_scen`) for each other map of the benchmark the project has — open,
#: rooms and doors, a larger random map, a warehouse's aisles, a game's caves. A quick run takes the
#: first, at 10 and 20 agents.
MOVINGAI = (
    ("random-32-32-10.map", "random-32-32-10-random-1.scen", CROWD_AGENTS),
    ("random-32-32-20.map", "random-32-32-20-random-1.scen", CROWD_AGENTS),
    ("empty-32-32.map", "empty-32-32-comcore-1.scen", MOVINGAI_AGENTS),
    ("room-32-32-4.map", "room-32-32-4-comcore-1.scen", MOVINGAI_AGENTS),
    ("random-64-64-10.map", "random-64-64-10-comcore-1.scen", MOVINGAI_AGENTS),
    ("warehouse-10-20-10-2-1.map", "warehouse-10-20-10-2-1-comcore-1.scen", MOVINGAI_AGENTS),
    ("den312d.map", "den312d-comcore-1.scen", MOVINGAI_AGENTS),
)


def instances(quick: bool) -> Iterator[Instance]:
    from comcore.traffic import border_entries

    sides = (7, 32) if quick else SIDES
    fleets = (2, 10, 50) if quick else FLEETS
    for side in sides:
        for n in fleets:
            if n > len(border_entries(side, side)):
                continue
            for land in (0.0,) if quick and side > 32 else (0.0, 0.1):
                yield Instance(
                    "scaling", f"transit-{side}-n{n}-l{int(100 * land)}", _transit(1, side, n, land), n, side, land
                )
    if not quick:  # a 1000-vessel solve, and its traced run for memory, would double a quick run
        for n in (100, 500, 1000):
            yield Instance("open", f"random-256-n{n}-leave", _open(1, 256, n), n, 256, 0.0)
    from comcore.demo import DEMO_SCENARIOS

    for name in (n for n in DEMO_SCENARIOS if n.startswith("paper-")):
        yield Instance("paper", name, _paper(name), len(_paper(name)().vessels), 7, 0.0)
    for n in (10, 25, 100) if quick else (10, 25, 50, 100):
        yield Instance("peers", f"random-32-n{n}-stay", _random_stay(1, 32, n), n, 32, 0.0, peers=True)
    from comcore.bench.movingai import blocked_share, data_path, read_map

    for map_name, scen, agents in MOVINGAI[:1] if quick else MOVINGAI:
        stem, grid = Path(map_name).stem, read_map(data_path(map_name))
        side, land = max(grid.width, grid.height), blocked_share(grid)
        named = stem if scen.endswith("-random-1.scen") else Path(scen).stem  # (a made one says so)
        for k in (10, 20) if quick else agents:
            yield Instance(
                "movingai",
                f"{named}-k{k}",
                _movingai(map_name, scen, k),
                k,
                side,
                land,
                peers=True,
                map=stem,
                family=named,
            )


def _ours(sc: Scenario, solver: str, queue: Any) -> None:
    """Time ``solver`` (one of :data:`OURS`) on ``sc`` and put its row on ``queue``."""
    from comcore.bench.warm import loaded_loops
    from comcore.errors import NoPathError
    from comcore.planning.solver import solve
    from comcore.planning.validate import validate_plan

    how = SOLVE_ARGS[solver]
    before = loaded_loops()
    try:
        total, sol = best_of(lambda: solve(sc, **how))
    except NoPathError as exc:
        queue.put({"solved": False, "note": f"no path: {exc}"})
        return
    loaded = loaded_loops() - before
    notes = [] if sol.solved else [sol.unresolved[0].reason]
    if loaded:  # (the parent's warm-up missed a loop: its loading, or compiling, is in this timing)
        notes.append(f"{loaded} compiled loop{'s' if loaded > 1 else ''} loaded while timed")
    row: dict[str, Any] = {
        "solved": sol.solved,
        "total_s": total,
        "phase1_s": sol.timing["phase1_s"],
        "phase2_s": sol.timing["phase2_s"],
        "iterations": sol.iterations,
        "steps_added": sum(sol.steps_added().values()),
        "departures": None if solver == LITERAL else len(sol.departures),  # (the literal method looks for none)
        "path_cells": sum(len(p) for p in sol.paths.values()),
        "makespan": max((len(p) - 1 for p in sol.paths.values()), default=0),  # (the step the last one arrives)
        "conflict_free": sol.solved and not validate_plan(sc, sol.paths, reported_holds=sol.speed_changes()),
        "motion_valid": sol.solved,
        "note": "; ".join(notes),
    }
    traced = total < TRACED_UNDER_S
    queue.put({**row, "more": traced})  # the timing is safe even if the traced run below is stopped
    if traced:
        tracemalloc.start()
        solve(sc, **how)
        row["peak_mb"] = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        queue.put(row)


def _peer(name: str, sc: Scenario, limit: float, queue: Any) -> None:
    from comcore.bench.peers import run_peer

    queue.put(run_peer(name, sc, limit))


def _in_child(target: Callable[..., None], args: tuple[Any, ...], limit: float) -> dict[str, Any]:
    """Run ``target`` in a forked child; its first message within ``limit`` seconds is the result, and
    when it says ``more``, a second one (the same row with ``peak_mb``) is waited for a little longer."""
    import queue as queues

    ctx = mp.get_context("fork")
    q = ctx.Queue()
    proc = ctx.Process(target=_deaf_to_interrupts, args=(target, *args, q), daemon=True)
    proc.start()
    result: dict[str, Any] | None = None
    try:
        result = _got(q, limit)
        if result.pop("more", False):
            result = _got(q, min(60.0, 3 * limit))
    except queues.Empty:
        pass
    finally:
        proc.kill()
        proc.join()
    if result is None:
        return {"solved": False, "total_s": None, "note": f"stopped at the {limit:g} s limit"}
    return result


def _got(q: Any, limit: float) -> dict[str, Any]:
    """The next message on ``q`` within ``limit`` seconds (else ``queue.Empty``), looking every
    :data:`~comcore.bench.stopping.POLL_S` whether Ctrl-C asked the run to stop."""
    import queue as queues

    deadline = time.monotonic() + limit
    while True:
        stopping.check()
        left = deadline - time.monotonic()
        if left <= 0:
            raise queues.Empty
        try:
            return q.get(timeout=min(stopping.POLL_S, left))  # type: ignore[no-any-return]
        except queues.Empty:
            continue


def _deaf_to_interrupts(target: Callable[..., None], *args: Any) -> None:
    """``target(*args)`` in a child that ignores Ctrl-C: the interrupt is the parent's, which writes what
    was measured and stops the child (the terminal sends it to both; the child would print a traceback)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    target(*args)


#: The suites, in the order a run takes them (see the module docstring).
SUITES = ("scaling", "open", "paper", "peers", "movingai")


def chosen(quick: bool, suites: tuple[str, ...] = (), names: tuple[str, ...] = ()) -> list[Instance]:
    """The instances of a run: those of ``instances(quick)`` in the ``suites`` named (all if none), and
    of those the ones ``names`` names (all if none). Raises ``ValueError`` naming what matches nothing:
    a suite not in :data:`SUITES`, or an instance that is in none of the suites chosen."""
    return _picked(list(instances(quick)), quick, suites, names)


def _picked(every: list[Instance], quick: bool, suites: tuple[str, ...], names: tuple[str, ...]) -> list[Instance]:
    """:func:`chosen` from ``every`` instance of the run."""
    for suite in suites:
        if suite not in SUITES:
            raise ValueError(f"--suite: no suite {suite!r} (the suites: {', '.join(SUITES)})")
    picked = [i for i in every if not suites or i.suite in suites]
    for name in names:
        if not any(_named(i, name) for i in picked):
            run = "a quick run" if quick else "a run"
            where = f"the {' or '.join(suites)} suite{'s' if len(suites) > 1 else ''} of {run}" if suites else run
            raise ValueError(f"--instance: no instance {name!r} in {where} (--list names them)")
    return [i for i in picked if not names or any(_named(i, name) for name in names)]


def _named(inst: Instance, name: str) -> bool:
    """Whether ``--instance name`` names ``inst``: its name, or a shell pattern of names (``*``, ``?``,
    ``[...]``: ``'room-*'`` for every fleet on that map), matched whole and case-sensitively."""
    return inst.name == name or fnmatchcase(inst.name, name)


def run_bench(
    out_dir: str | Path,
    *,
    quick: bool = False,
    peers: bool = True,
    time_limit: float = 60.0,
    echo: Callable[[str], None] = print,
    suites: tuple[str, ...] = (),
    names: tuple[str, ...] = (),
    given: list[Instance] | None = None,
    resume: bool = False,
) -> list[dict[str, Any]]:
    """Run every instance (comcore, and the peers where the suite has them) — or those of the ``suites``
    and instance ``names`` given (:func:`chosen`), or the ``given`` ones alone (a user's MovingAI files:
    :mod:`comcore.bench.given`) — and write CSV, markdown, plot. With ``resume``, the instances whose
    rows ``out_dir/bench.csv`` holds already are taken from it, not run again (:mod:`comcore.bench.kept`)."""
    every = list(instances(quick)) if given is None else given
    picked = _picked(every, quick, suites, names)  # (a name that matches nothing is said before anything is made)
    out = Path(out_dir)
    kept: dict[str, list[dict[str, Any]]] = {}  # instance -> its rows in the CSV, in the CSV's order
    if resume:  # (read, and checked, before anything is written)
        from comcore.bench.kept import kept_rows

        for r in kept_rows(out / "bench.csv", COLUMNS):
            kept.setdefault(r["instance"], []).append(r)
        strangers = sorted(set(kept) - {i.name for i in picked})
        if strangers:  # (resuming would drop their rows: another run's folder)
            raise InputError(
                str(out / "bench.csv"),
                None,
                f"holds instances this run does not have (e.g. {strangers[0]}): resume with the run's own arguments",
            )
    make_folder(out)  # (a place that cannot be written is said before the minutes of the run, not after)
    rows: list[dict[str, Any]] = []
    peer_names: tuple[str, ...] = ()
    # Imported here, once: the forked children inherit them, so no import is timed as solving.
    import numpy  # noqa: F401

    import comcore.planning.solver  # noqa: F401
    from comcore.planning import compiled

    echo(f"machine: {machine()}")
    echo(f"compiled loops (numba, extra 'fast'): {'on' if compiled.ENABLED else 'off'}")
    if compiled.ENABLED:  # load (the first time: compile) the compiled loops here, once: the children inherit them
        from comcore.bench.warm import warm_up

        echo("warming the compiled loops (the first run after installing compiles them: about a minute and a half)")
        compiled.prefer()  # (and every solve of the bench runs compiled, small ones too)
        warm_up()
    if peers:
        try:
            import pymapf  # noqa: F401

            from comcore.bench.peers import PEERS

            peer_names = PEERS
        except ImportError:
            echo("pymapf is not installed (pip install 'comcore[bench]'): the peers are left out")
    failed: dict[tuple[str, str], int] = {}  # (family, solver) -> the fleet size it failed at
    # An instance is there already if the CSV has a row of each solver this run times on it; its rows are
    # then kept as they are, those of solvers this run leaves out (--no-peers) too.
    there = {i.name for i in picked if set(_solvers(i, peer_names)) <= {r["solver"] for r in kept.get(i.name, ())}}
    if resume:
        echo(f"resuming {out / 'bench.csv'}: {len(there)} of {len(picked)} instances there already, not run again")
    width = max([_NAME_WIDTH, *(len(i.name) for i in picked)])  # (the progress lines' name column: one width)
    try:
        with stopping.interruptible():
            for inst in picked:
                stopping.check()
                if inst.name in there:  # (a resumed run: its rows as the CSV had them)
                    measured = [{**r, "map": inst.map, "family": inst.family, "kept": True} for r in kept[inst.name]]
                    for row in measured:
                        _note_failure(inst, row, failed)
                else:
                    measured = _measured(inst, _solvers(inst, peer_names), failed, time_limit)
                for row in measured:
                    rows.append(row)
                    echo(_line(row, width))
                write_csv(out, rows)  # (kept as they are measured: a run stopped later, or killed, keeps these)
    except KeyboardInterrupt:  # (Ctrl-C: what was measured is written, then the interrupt goes on)
        done = len({r["instance"] for r in rows})
        write(out, rows, True, stopped=f"{done} of {len(picked)}")
        raise
    partial = len(picked) < len(every)
    write(out, rows, partial)
    found = targets(rows, partial=partial)
    for target, measured, verdict in found:
        echo(f"target: {target}: {measured} ({verdict})")
    if not found:
        echo(f"targets: {NO_TARGETS[0].lower()}{NO_TARGETS[1:]}")
    return rows


#: On a peers instance comcore and each peer are timed in turn, this many rounds, and each one's best
#: round kept: this machine's speed drifts over minutes (pymapf lacam on 100 agents: 0.66 s in one
#: hour, 1.08 s in one bench run of the next, where comcore's solve had been timed a minute
#: before), and a ratio of two solvers timed minutes apart would carry the drift.
PEER_ROUNDS = 3
#: A solver whose best so far is longer than this is not timed again (CBS near its limit).
ROUND_AGAIN_S = 5.0


def _ours_on(inst: Instance) -> tuple[str, ...]:
    """comcore's solvers run on an instance: the peers' instances are also solved without the rounds
    of mending, the paper's scenes by the paper's literal method."""
    if inst.peers:
        return ("comcore", UNMENDED)
    return ("comcore", LITERAL) if inst.suite == "paper" else ("comcore",)


def _in_turns(inst: Instance, sc: Scenario, solvers: tuple[str, ...], limit: float) -> dict[str, dict[str, Any]]:
    """Each of ``solvers`` on ``inst``'s scene ``sc`` in a child, in turn, :data:`PEER_ROUNDS` rounds
    when there are peers; each one's best round (a failed or slow one is not run again)."""
    best: dict[str, dict[str, Any]] = {}
    for _ in range(PEER_ROUNDS if len(solvers) > 1 else 1):
        for name in solvers:
            if name in ("cbs", "wcbs") and inst.vessels > 50:
                best[name] = {"solved": False, "note": "not run: CBS beyond 50 agents"}
                continue
            kept = best.get(name)
            if kept is not None and not (kept.get("solved") and kept["total_s"] < ROUND_AGAIN_S):
                continue
            if name in OURS:
                result = _in_child(_ours, (sc, name), limit)
            else:
                result = _in_child(_peer, (name, sc, limit), limit)
            if kept is None or (result.get("solved") and result["total_s"] < kept["total_s"]):
                best[name] = result
    return best


#: The progress lines' name column at least (the built-in suite's names fit); a run's longest name widens it.
_NAME_WIDTH = 28


def _line(r: dict[str, Any], width: int = _NAME_WIDTH) -> str:
    """A row's progress line, its instance name in a column ``width`` wide."""
    t = r.get("total_s")
    return (
        f"  {r['suite']:<9} {r['instance']:<{width}} {r['solver']:<16} "
        f"{'solved' if r.get('solved') else 'FAILED'} {'' if t is None else f'{t * 1000:9.1f} ms'} {r.get('note', '')}"
    )


def _solvers(inst: Instance, peer_names: tuple[str, ...]) -> tuple[str, ...]:
    """The solvers a run times on ``inst``: comcore's, and the peers where it has them."""
    return (*_ours_on(inst), *(peer_names if inst.peers else ()))


def _note_failure(inst: Instance, row: dict[str, Any], failed: dict[tuple[str, str], int]) -> None:
    """Note in ``failed`` a solver that failed ``inst`` (not solved, and run): not run on its family's larger k."""
    if inst.family and not row.get("solved") and not (row.get("note") or "").startswith("not run"):
        failed.setdefault((inst.family, row["solver"]), inst.vessels)


def _measured(
    inst: Instance, solvers: tuple[str, ...], failed: dict[tuple[str, str], int], time_limit: float
) -> list[dict[str, Any]]:
    """The rows of ``inst`` by ``solvers``, each in a child — but a solver that ``failed`` the instance's
    MovingAI family at a smaller k (noted there when one fails)."""
    base = {
        "suite": inst.suite,
        "instance": inst.name,
        "vessels": inst.vessels,
        "side": inst.side,
        "land": inst.land,
        "map": inst.map,  # (the MovingAI table and panel's; not columns of the CSV)
        "family": inst.family,
    }
    skipped = {s: failed[inst.family, s] for s in solvers if inst.family and (inst.family, s) in failed}
    run = tuple(s for s in solvers if s not in skipped)
    # The scene is made here, once, before any child is forked: the limit is the solver's, and making
    # 1000 random vessels on 256 × 256 takes 30–90 s (the generator reshuffles the water after each
    # one). The solvers and the lower bound read the same scene.
    sc = inst.make() if run else None
    results = _in_turns(inst, sc, run, time_limit) if sc is not None else {}
    # Where solvers are compared (the peers' instances), each plan's sum of costs over the bound.
    bound = (
        lower_bound(sc)
        if sc is not None and inst.peers and any(r.get("path_cells") for r in results.values())
        else None
    )
    out = []
    for name in solvers:
        if name in skipped:
            result = {"solved": False, "note": f"not run: failed at k={skipped[name]} on this map and scenario"}
        else:
            result = results[name]
            if bound is not None and result.get("solved") and result.get("path_cells"):
                result = {**result, "cost_ratio": cost_ratio(result["path_cells"], inst.vessels, bound)}
        out.append({**base, "solver": name, **result})
        if name not in skipped:
            _note_failure(inst, out[-1], failed)
    return out
