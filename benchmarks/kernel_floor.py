"""How fast a solve could be with no Python at all between its compiled calls: each phase's floor.

    python benchmarks/kernel_floor.py [--instance NAME ...] [--runs 20]

Issue 5 asks for the paper's ten vessels on 7 × 7 in under 1 ms, and for phase 2 to take no longer
than phase 1 on sparse traffic. Both are measured by ``comcore bench``; this script asks what the
present design could reach at best. It solves each bench instance (``comcore.bench.run.instances``;
by default the paper's ten vessels and the scaling suite's fleets of 2 and 10) with the compiled
loops, records a copy of the arguments of every call from Python into a compiled kernel (phase 1's
A*, phase 2's searches, looks and fleet-array updates, and the validation after both), then calls
each again on fresh copies of its arguments, hot, best of ``--runs``, and sums the times by phase.

That sum is a floor for any rearrangement of the Python around those kernels: the same searches
and looks, none of the objects, dictionaries and records between them, and every kernel's memory
warm (in a solve the Python between two calls evicts it: the paper's ten vessels spend ~0.7 ms in
their 22 searches, which take ~0.37 ms replayed hot). Each replayed call still includes its call
from Python (~2–5 µs: the arguments unboxed, the answer boxed); a solution list compiled whole
would save that too, but would still make the same searches.

Prints, per instance: the solve's best phase times, and each phase's floor with its number of
kernel calls. Where phase 2's floor is above phase 1's measured time, phase 2 cannot come down to
phase 1 without making fewer or cheaper searches — with the same plans, by no rearrangement of the
code around them.
"""

from __future__ import annotations

import argparse
import copy
import time
from collections import defaultdict
from typing import Any

from comcore.bench.run import instances
from comcore.planning import compiled

_DEFAULT = ("paper-ten-vessels",) + tuple(
    f"transit-{side}-n{n}-l{land}" for side in (7, 32, 64, 128, 256) for n in (2, 10) for land in (0, 10)
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--instance", action="append", help="a bench instance (repeatable; default: see the docstring)")
    ap.add_argument("--runs", type=int, default=20, help="timed runs of each solve and of each replayed call")
    args = ap.parse_args()
    compiled.prefer()
    if not compiled.ENABLED:
        raise SystemExit("kernel_floor: the compiled loops are not installed (pip install 'comcore[fast]')")
    wanted = tuple(args.instance or _DEFAULT)
    found = {i.name: i for i in instances(False) if i.name in wanted}
    missing = [name for name in wanted if name not in found]
    if missing:
        raise SystemExit(f"kernel_floor: no bench instance named {missing[0]!r}")
    print(
        f"{'instance':<24} {'phase 1':>9} {'floor':>9} {'calls':>5}   {'phase 2':>9} {'floor':>9} {'calls':>5}"
        f"   {'validation floor':>16}"
    )
    for name in wanted:
        scene = found[name].make()
        measured, calls = _solve_and_record(scene, args.runs)
        floors = {phase: sum(_hot(kernel, call, args.runs) for kernel, call in made) for phase, made in calls.items()}
        print(
            f"{name:<24} {_ms(measured['phase1_s'])} {_ms(floors.get('phase 1', 0.0))} {len(calls['phase 1']):>5}   "
            f"{_ms(measured['phase2_s'])} {_ms(floors.get('phase 2', 0.0))} {len(calls['phase 2']):>5}"
            f"   {_ms(floors.get('other', 0.0)):>16}"
        )


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:6.3f} ms"


def _solve_and_record(scene: Any, runs: int) -> tuple[dict[str, float], dict[str, list[tuple[Any, tuple]]]]:  # type: ignore[type-arg]
    """The solve's best phase times over ``runs`` solves, and the compiled calls of one more, by phase."""
    from comcore.planning import solver

    for _ in range(3):
        solver.solve(scene)  # (compiled, warm)
    best = {"phase1_s": float("inf"), "phase2_s": float("inf")}
    for _ in range(runs):
        timing = solver.solve(scene).timing
        best = {k: min(best[k], timing[k]) for k in best}
    calls: dict[str, list[tuple[Any, tuple]]] = defaultdict(list)  # type: ignore[type-arg]
    phase = ["other"]
    undo = []

    def in_phase(name: str, fn: Any) -> Any:
        def run(*a: Any, **kw: Any) -> Any:
            phase[0] = name
            try:
                return fn(*a, **kw)
            finally:
                phase[0] = "other"

        return run

    def recording(kernel: Any) -> Any:
        def run(*a: Any) -> Any:
            calls[phase[0]].append((kernel, copy.deepcopy(a)))  # (before the call: kernels write to their arrays)
            return kernel(*a)

        return run

    for attr, name in (("plan_all", "phase 1"), ("repair", "phase 2")):
        fn = getattr(solver, attr)
        undo.append((solver, attr, fn))
        setattr(solver, attr, in_phase(name, fn))
    for module in vars(compiled.loops()).values():
        for attr, obj in list(vars(module).items()) if hasattr(module, "__dict__") else ():
            if type(obj).__name__ == "CPUDispatcher" and getattr(obj, "__module__", "") == module.__name__:
                undo.append((module, attr, obj))
                setattr(module, attr, recording(obj))
    try:
        solver.solve(scene)
    finally:
        for module, attr, obj in reversed(undo):
            setattr(module, attr, obj)
    calls.setdefault("phase 1", [])
    calls.setdefault("phase 2", [])
    return best, calls


def _hot(kernel: Any, call: tuple, runs: int) -> float:  # type: ignore[type-arg]
    """The best time of ``kernel(*call)`` over ``runs`` calls, each on a fresh copy of the arguments."""
    best = float("inf")
    for _ in range(runs):
        fresh = copy.deepcopy(call)
        t = time.perf_counter()
        kernel(*fresh)
        best = min(best, time.perf_counter() - t)
    return best


if __name__ == "__main__":
    main()
