"""The ``comcore`` command: a thin layer over the library.

Exit codes: 0 success; 1 a valid scenario that cannot be solved (or a plan that
fails ``check``); 2 bad input (one line naming the file, the field, the problem).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from comcore import __version__
from comcore.errors import ComcoreError, InputError, NoPathError
from comcore.io.scenario_file import load_scenario
from comcore.io.solution_file import (
    read_solution,
    read_solution_paths,
    reported_speed_changes,
    solution_json,
    write_solution,
)
from comcore.model.scenario import Scenario
from comcore.planning.solver import METHODS, solve
from comcore.planning.validate import validate_plan
from comcore.report import explain_encounter, summary_lines

__all__ = ["main"]

EXIT_OK, EXIT_UNSOLVED, EXIT_BAD_INPUT = 0, 1, 2


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="comcore", description="COLREGs-compliant conflict resolution for ASV fleets.")
    p.add_argument("--version", action="version", version=f"comcore {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    s = sub.add_parser("solve", help="plan scenario files and write comcore.solution/1 JSON")
    s.add_argument("scenarios", nargs="+", metavar="SCENARIO")
    s.add_argument("-o", "--out", metavar="OUT", help="a file for one scenario, a folder for several")
    s.add_argument("--json", action="store_true", help="print the solution JSON instead of a summary")
    s.add_argument("--max-iterations", type=int, metavar="N", help="bound on the paper's manoeuvres (nodes)")
    s.add_argument(
        "--method",
        choices=METHODS,
        default="comcore",
        help="comcore (default): resolve everything the paper cannot; paper: the literal method",
    )
    s.add_argument("--explain", action="store_true", help="print every encounter in words")

    c = sub.add_parser("check", help="validate a solution file against its scenario")
    c.add_argument("scenario", metavar="SCENARIO")
    c.add_argument("solution", metavar="SOLUTION")
    c.add_argument("--colregs", action="store_true", help="also judge every close-quarters encounter (Rules 14-17)")

    d = sub.add_parser("demo", help="solve and draw the paper's scenarios")
    d.add_argument("--out", default="comcore-demo", metavar="DIR", help="folder for figures (default ./comcore-demo)")

    sm = sub.add_parser("simulate", help="fly a scenario in continuous time (online COMCORE, or a given solution)")
    sm.add_argument("scenario", metavar="SCENARIO")
    sm.add_argument("--solution", metavar="FILE", help="fly this solution (offline) instead of replanning online")
    sm.add_argument("-o", "--out", metavar="TRACE.csv", help="write the trace: one row per vessel per sample")
    sm.add_argument("--animate", metavar="OUT.gif", help="write an animated GIF")
    sm.add_argument("--plot", metavar="OUT.png", help="write a figure of the tracks flown")
    sm.add_argument(
        "--trigger-cells",
        type=float,
        default=3.0,
        metavar="N",
        help="replan when two vessels come within N cells (default 3, the paper's 30 m)",
    )
    sm.add_argument("--dt", type=float, default=0.1, metavar="S", help="time step, seconds (default 0.1)")
    sm.add_argument("--json", action="store_true", help="print the summary as JSON")

    pl = sub.add_parser("plot", help="draw a scenario, or a scenario and its solution, as a north-up PNG")
    pl.add_argument("scenario", metavar="SCENARIO")
    pl.add_argument("solution", nargs="?", metavar="SOLUTION")
    pl.add_argument("-o", "--out", required=True, metavar="FIG.png")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return int(_COMMANDS[args.command](args))
    except BrokenPipeError:  # output piped into `head`: not an error of ours
        sys.stderr.close()
        return EXIT_OK
    except InputError as exc:
        print(f"comcore: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ComcoreError as exc:
        print(f"comcore: {exc}", file=sys.stderr)
        return EXIT_UNSOLVED


def _solve(args: argparse.Namespace) -> int:
    if args.max_iterations is not None and args.max_iterations < 0:
        raise InputError("--max-iterations", None, "must be a non-negative integer")
    scenarios = [load_scenario(p) for p in args.scenarios]  # all checked before anything is written
    targets = _targets(args.out, scenarios)
    code = EXIT_OK
    for scenario in scenarios:
        try:
            solution = solve(scenario, method=args.method, max_iterations=args.max_iterations)
        except NoPathError as exc:
            print(f"comcore: {scenario.name}: unsolvable: {exc}", file=sys.stderr)
            code = EXIT_UNSOLVED
            continue
        if scenario.name in targets:
            write_solution(solution, targets[scenario.name])
        if args.json:
            sys.stdout.write(solution_json(solution))
        elif args.explain:
            print("\n".join(summary_lines(scenario, solution)[:1]))
            for e in solution.encounters:
                print("  " + explain_encounter(e))
            for d in solution.departures:
                print(f"  departure under Rule 2(b): {d.reason}")
            for u in solution.unresolved:
                print(f"  UNRESOLVED: {u.conflict.describe()}: {u.reason}")
        else:
            print("\n".join(summary_lines(scenario, solution)))
        if not solution.solved:
            for u in solution.unresolved:
                print(f"comcore: {scenario.name}: unresolved: {u.conflict.describe()}: {u.reason}", file=sys.stderr)
            code = EXIT_UNSOLVED
    return code


def _targets(out: str | None, scenarios: list[Scenario]) -> dict[str, Path]:
    if out is None:
        return {}
    target = Path(out)
    if len(scenarios) == 1 and not target.is_dir() and not out.endswith(("/", "\\")):
        return {scenarios[0].name: target}
    if target.exists() and not target.is_dir():
        raise InputError(out, None, "must be a folder when several scenarios are solved")
    names: dict[str, Path] = {}
    for sc in scenarios:
        if sc.name in names:
            raise InputError(out, None, f"two scenarios are named {sc.name!r}; their solution files would collide")
        names[sc.name] = target / f"{sc.name}.json"
    return names


def _check(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    doc, paths = read_solution_paths(args.solution)
    problems = validate_plan(scenario, paths, reported_holds=reported_speed_changes(doc, args.solution))
    code = EXIT_OK
    if problems:
        print(f"{args.solution}: INVALID plan for {scenario.name}: {len(problems)} problem(s)")
        for p in problems:
            print(f"  {p.message}")
        code = EXIT_UNSOLVED
    else:
        print(f"{args.solution}: valid plan for {scenario.name} ({len(paths)} vessels)")
    if args.colregs and not any(p.kind in ("missing", "unknown") for p in problems):
        code = max(code, _check_colregs(scenario, paths, doc))
    return code


def _check_colregs(scenario: Scenario, paths: dict, doc: dict) -> int:  # type: ignore[type-arg]
    from comcore.planning.close_quarters import judge_plan

    reported = {tuple(sorted(d.get("vessels", []))) for d in doc.get("departures") or [] if isinstance(d, dict)}
    judged = [e for e in judge_plan(scenario, paths) if e.judged]
    bad = [e for e in judged if not e.compliant]
    unreported = [e for e in bad if (e.a, e.b) not in reported]
    print(
        f"close quarters: {len(judged)} encounter(s) judged, {len(judged) - len(bad)} compliant, "
        f"{len(bad) - len(unreported)} departure(s) reported under Rule 2(b), {len(unreported)} breach(es)"
    )
    for e in judged:
        roles = f" ({e.give_way} gives way, {e.stand_on} stands on)" if e.type == "crossing" else ""
        verdict = "compliant" if e.compliant else "; ".join(e.describe_breach(*b) for b in e.breaches[:2])
        if not e.compliant and (e.a, e.b) in reported:
            verdict += " [reported departure]"
        print(f"  steps {e.start}-{e.end} {e.type} {e.a} & {e.b}{roles}: {verdict}")
    return EXIT_UNSOLVED if unreported else EXIT_OK


def _demo(args: argparse.Namespace) -> int:
    from comcore.demo import run_demo

    return EXIT_UNSOLVED if run_demo(Path(args.out)) else EXIT_OK


def _plot(args: argparse.Namespace) -> int:
    from comcore.viz.figure import save_plan_figure

    scenario = load_scenario(args.scenario)
    solution = None
    if args.solution:
        solution = read_solution(args.solution)
    save_plan_figure(args.out, scenario, solution)
    print(f"wrote {args.out}")
    return EXIT_OK


def _simulate(args: argparse.Namespace) -> int:
    import json

    from comcore.sim.metrics import summarise
    from comcore.sim.simulator import SimConfig, simulate

    if not 0 < args.dt <= 1.0:
        raise InputError("--dt", None, f"must be above 0 and at most 1 second, not {args.dt}")
    if not 0 < args.trigger_cells <= 100:
        raise InputError("--trigger-cells", None, f"must be above 0 and at most 100, not {args.trigger_cells}")
    scenario = load_scenario(args.scenario)
    solution = read_solution(args.solution) if args.solution else None
    if solution is not None:
        problems = validate_plan(scenario, solution.paths, holds_allowed=True)
        if problems:
            raise InputError(args.solution, "paths", f"not a plan for {scenario.name}: {problems[0].message}")
    result = simulate(scenario, solution, SimConfig(dt=args.dt, trigger_cells=args.trigger_cells))
    summary = summarise(result)
    if args.out:
        from comcore.io.trace_file import write_trace

        write_trace(result.samples, args.out)
    if args.plot:
        from comcore.viz.motion import save_run_figure

        save_run_figure(args.plot, result)
    if args.animate:
        from comcore.viz.motion import save_animation

        save_animation(args.animate, result, progress=sys.stderr.isatty())
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print("\n".join(_simulation_lines(summary)))
    bad = summary["disagreements"] or summary["failed_replans"] or not summary["all_arrived"]
    for e in summary["events"]:
        if not e["agreed"]:
            print(
                f"comcore: error: t={e['t']} s: vessels {', '.join(e['vessels'])} disagree: {e['detail']}",
                file=sys.stderr,
            )
    if summary["min_hull_clearance_m"] < 0:
        print(f"comcore: error: hulls touch at t={summary['min_separation_t']} s", file=sys.stderr)
        bad = True
    return EXIT_UNSOLVED if bad else EXIT_OK


def _simulation_lines(summary: dict) -> list[str]:  # type: ignore[type-arg]
    lines = [
        f"{summary['scenario']}: simulated, step {summary['step_s']} s per cell; "
        f"{summary['replans']} replan(s), {summary['disagreements']} disagreement(s)",
        f"  closest approach {summary['min_separation_m']:.2f} m between "
        f"{' and '.join(summary['min_separation_vessels'] or [])}"
        f" at t={summary['min_separation_t']} s (hull clearance {summary['min_hull_clearance_m']:.2f} m)",
    ]
    for e in summary["events"]:
        agreed = "agreed" if e["agreed"] else "DISAGREED"
        lines.append(
            f"  t={e['t']} s replan of {', '.join(e['vessels'])}: {e['status']}, {agreed}"
            + (f"; {'; '.join(e['encounters'][:4])}" if e["encounters"] else "")
        )
    for vid, v in summary["vessels"].items():
        when = f"arrived at {v['time_s']} s (phase 1: {v['phase1_time_s']} s)" if v["arrived"] else "DID NOT ARRIVE"
        lines.append(f"  {vid}: {when}; sailed {v['distance_m']} m (phase 1: {v['phase1_distance_m']} m)")
    return lines


_COMMANDS = {"solve": _solve, "check": _check, "demo": _demo, "plot": _plot, "simulate": _simulate}


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
