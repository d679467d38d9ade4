"""Where a solve's space-time searches go: by stage of the solution list, mode and outcome.

    python benchmarks/search_census.py [--instance random-32-n100-stay ...] [--mending-rounds N]

Solves each bench instance (``comcore.bench.run.instances``, the built-in suite's names: ``comcore
bench --list``) once with the compiled loops, counting every call of the compiled search
(``search_kernel.search``, and ``search_reading`` for the last resorts): the stage of the solution
list it came from — its first pass (replans vessel by vessel), the fleet plan (``repair._prioritised``:
every vessel from her start, one after another) or after it (the fleet plan's breaches mended) — its
mode (strict: every rule kept; soft: the fewest breaches; rules off: the last resort), whether it
found a plan, and whether it spent its whole budget. Prints one table an instance: searches,
expansions and kernel time for each kind, beside the solve's time.

Session 33 found with it where a crowd's time goes: 320 agents of MovingAI ``random-32-32-10``
(``--instance random-32-32-10-k320 --mending-rounds 0``) spend 3.8 of their 8.0 s in 291 soft
searches that come back empty after their whole budget of 20 000 expansions, in the fleet plan and
after it (docs/bench.md, Session 33).
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from typing import Any

from comcore.bench.run import instances
from comcore.planning import compiled, repair
from comcore.planning.solver import solve

_STAGES = ("first pass", "fleet plan", "after the fleet plan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--instance", action="append", help="a bench instance (repeatable; default: the headline's)")
    ap.add_argument("--mending-rounds", type=int, default=None, help="as comcore solve's (default: its own)")
    args = ap.parse_args()
    compiled.prefer()
    if not compiled.ENABLED:
        raise SystemExit("search_census: the compiled loops are not installed (pip install 'comcore[fast]')")
    wanted = tuple(args.instance or ("random-32-n100-stay",))
    found = {i.name: i for i in instances(False) if i.name in wanted}
    missing = [name for name in wanted if name not in found]
    if missing:
        raise SystemExit(f"search_census: no bench instance named {missing[0]!r} (comcore bench --list)")
    for name in wanted:
        scene = found[name].make()
        solve(scene, mending_rounds=args.mending_rounds)  # (the loops loaded, and warm)
        seconds, counts = _census(scene, args.mending_rounds)
        total = [sum(v[i] for v in counts.values()) for i in range(3)]
        print(
            f"{name}: solve {seconds * 1e3:.0f} ms; {total[0]} searches, {total[1]} expansions, "
            f"kernel {total[2] * 1e3:.0f} ms"
        )
        print(f"  {'stage':<21} {'mode':<9} {'outcome':<20} {'searches':>8} {'expansions':>11} {'kernel':>10}")
        for (stage, mode, outcome), (n, expansions, kernel) in sorted(
            counts.items(), key=lambda kv: (_STAGES.index(kv[0][0]), kv[0][1:])
        ):
            print(f"  {stage:<21} {mode:<9} {outcome:<20} {n:>8} {expansions:>11} {kernel * 1e3:>7.1f} ms")


def _census(scene: Any, mending_rounds: int | None) -> tuple[float, dict[tuple[str, str, str], list[float]]]:
    """One solve of ``scene``, its searches counted: ``(seconds, {(stage, mode, outcome): [n, expansions, s]})``."""
    kernels = compiled.loops().search_kernel
    counts: dict[tuple[str, str, str], list[float]] = defaultdict(lambda: [0, 0, 0.0])
    stage = [_STAGES[0]]
    undo: list[tuple[Any, str, Any]] = []

    def staged(fn: Any) -> Any:
        def run(*a: Any, **kw: Any) -> Any:
            stage[0] = _STAGES[1]
            try:
                return fn(*a, **kw)
            finally:
                stage[0] = _STAGES[2]

        return run

    def counted(fn: Any) -> Any:
        def run(*a: Any) -> Any:
            t = time.perf_counter()
            out = fn(*a)
            elapsed = time.perf_counter() - t
            strict, rules, limit, got, expansions = a[13], a[14], a[18], out[0], out[4]
            mode = "rules off" if not rules else ("strict" if strict else "soft")
            outcome = "found" if got else ("budget spent" if expansions >= limit else "none: no state left")
            row = counts[stage[0], mode, outcome]
            row[0] += 1
            row[1] += expansions
            row[2] += elapsed
            return out

        return run

    undo.append((repair, "_prioritised", repair._prioritised))
    repair._prioritised = staged(repair._prioritised)
    for attr in ("search", "search_reading"):
        undo.append((kernels, attr, getattr(kernels, attr)))
        setattr(kernels, attr, counted(getattr(kernels, attr)))
    try:
        t = time.perf_counter()
        solve(scene, mending_rounds=mending_rounds)
        seconds = time.perf_counter() - t
    finally:
        for owner, attr, fn in reversed(undo):
            setattr(owner, attr, fn)
    return seconds, dict(counts)


if __name__ == "__main__":
    main()
