"""The compiled space-time search alone: every search of one solve, recorded and replayed.

    python benchmarks/search_replay.py [--instance random-32-n100-stay] [--runs 7] [--variant FILE ...]
                                       [--last-resorts] [--calls N]

Solves a bench instance (``comcore.bench.run.instances``) once with the compiled loops,
recording a copy of the arguments of each call of ``search_kernel.search`` (the fleet arrays
change as the solve goes on, so each call's are copied as they were), then runs those calls
again ``--runs`` times and prints the best time, the expansions and the time per expansion —
the kernel without the Python around it, to compare variants of it (session 7: 49 → 34 ms
for the 108 searches of 100 vessels on 32×32, once the loop stopped counting references).
The replayed answers are checked against the recorded ones: a difference is an error.
``--last-resorts`` records only the searches with the rules left out (the last resorts of
``repair``, run by ``search_reading``: replayed by ``search``), ``--calls N`` only the first
``N`` (the solve is stopped there: a crowd's solve can take minutes, and each call's copy of
the fleet arrays megabytes).

``--variant FILE`` (repeatable): a modified copy of ``src/comcore/planning/search_kernel.py``
saved anywhere under a name of its own (``FILE``'s folder is put on ``sys.path`` and the file
imported by its name: numba's cache needs an importable module; its own ``no_scratch`` gives its
first node arrays, whatever their type). The package's kernel and
each variant are then run in turn, round after round in this one process, each keeping its
best round: on this shared machine that compares two kernels to 1–2 % (a copy of the
package's kernel measured 1.5 % from it), where fresh processes a minute apart differ by
20–50 %. A variant whose answers differ from the recorded ones is reported with its
expansions (a change of search, not an optimisation) instead of stopping the run.
"""

from __future__ import annotations

import argparse
import copy
import importlib
import pickle
import sys
import time
from pathlib import Path

from comcore.bench.run import instances
from comcore.planning import compiled
from comcore.planning.solver import solve


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--instance", default="random-32-n100-stay")
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--variant", action="append", default=[], metavar="FILE")
    ap.add_argument("--last-resorts", action="store_true")
    ap.add_argument("--calls", type=int, default=None)
    ap.add_argument("--keep", metavar="FILE", help="the recorded calls saved to FILE, or read from it if it exists")
    args = ap.parse_args()
    compiled.prefer()
    from comcore.planning import search_kernel

    by_name = {i.name: i for i in instances(False)}
    scenario = by_name[args.instance].make()
    solve(scenario)  # (the loops loaded and compiled before anything is recorded)
    calls, answers = [], []
    search, reading = search_kernel.search, search_kernel.search_reading

    def recorder(kernel):  # type: ignore[no-untyped-def]
        def recording(*call):  # type: ignore[no-untyped-def]
            found = kernel(*call)
            if not args.last_resorts or not call[_RULES]:
                calls.append(copy.deepcopy(call[:-1]))  # (not the scratch arrays: threaded through below)
                answers.append(_comparable(found[:5]))
                if args.calls is not None and len(calls) >= args.calls:
                    raise _Enough
            return found

        return recording

    search_kernel.search, search_kernel.search_reading = recorder(search), recorder(reading)
    if args.keep and Path(args.keep).exists():
        calls, answers = pickle.loads(Path(args.keep).read_bytes())
    else:
        try:
            solve(scenario)
        except _Enough:
            pass
        finally:
            search_kernel.search, search_kernel.search_reading = search, reading
        if args.keep:
            Path(args.keep).write_bytes(pickle.dumps((calls, answers)))
    search_kernel.search, search_kernel.search_reading = search, reading
    if not calls:
        raise SystemExit(f"{args.instance}: no search of that kind to replay")
    kernels = {"package": search}
    fresh = {"package": search_kernel.no_scratch}  # (a variant may keep its nodes in other arrays)
    for file in args.variant:
        path = Path(file).resolve()
        sys.path.insert(0, str(path.parent))
        module = importlib.import_module(path.stem)
        kernels[path.name], fresh[path.name] = module.search, module.no_scratch
    best = dict.fromkeys(kernels, float("inf"))
    expansions = dict.fromkeys(kernels, 0)
    same = dict.fromkeys(kernels, True)
    for name, kernel in kernels.items():  # (each compiled before any round is timed)
        kernel(*calls[0], fresh[name]())
    for _ in range(args.runs):
        for name, kernel in kernels.items():
            t = time.perf_counter()
            replayed = _replayed(kernel, calls, fresh[name]())
            best[name] = min(best[name], time.perf_counter() - t)
            expansions[name] = sum(int(found[4]) for found in replayed)
            if [_comparable(found[:5]) for found in replayed] != answers:
                if name == "package":
                    raise SystemExit("a replayed search answered differently from the recorded one")
                same[name] = False
    for name in kernels:
        n = expansions[name]
        line = (
            f"{args.instance}: {name}: {len(calls)} searches, {n} expansions, best of {args.runs} "
            f"{best[name] * 1e3:.1f} ms, {best[name] / max(1, n) * 1e9:.0f} ns an expansion"
        )
        if name != "package":
            line += f", {best[name] / best['package']:.3f} × the package's"
            line += "" if same[name] else ", ANSWERS DIFFER (a change of search)"
        print(line)


_RULES = 14  # (the position of `rules` among the kernel's arguments)


def _replayed(kernel, calls, scratch):  # type: ignore[no-untyped-def]
    """The calls made in turn, each given the node arrays the one before returned (as the planner does)."""
    out = []
    for call in calls:
        found = kernel(*call, scratch)
        scratch = found[-1]
        out.append(found)
    return out


class _Enough(Exception):
    """The calls wanted are recorded: the solve is stopped."""


def _comparable(found):  # type: ignore[no-untyped-def]
    status, xs, ys, breaches, expansions = found
    return status, xs.tolist(), ys.tolist(), breaches, expansions


if __name__ == "__main__":
    main()
