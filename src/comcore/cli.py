"""The ``comcore`` command: a thin layer over the library.

Exit codes: 0 success; 1 a valid scenario that cannot be solved (or a plan that
fails ``check``); 2 bad input (one line naming the file, the field, the problem).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from comcore import __version__
from comcore.api import solve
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
from comcore.planning.solver import METHODS
from comcore.planning.validate import validate_plan
from comcore.report import explain_encounter, summary_lines
from comcore.viz.formats import ANIMATION_FORMATS, FIGURE_FORMATS, check_outputs

__all__ = ["main"]

EXIT_OK, EXIT_UNSOLVED, EXIT_BAD_INPUT = 0, 1, 2
#: (each round is bounded by the fleet; past a few they mend nothing more: docs/colregs.md, step 4)
MAX_MENDING_ROUNDS = 10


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
        "--max-expansions",
        type=int,
        metavar="N",
        help="bound on the work of conflict resolution: space-time search expansions in all "
        "(about 100 000 a second); past it the plan is reported unresolved (exit 1)",
    )
    s.add_argument(
        "--mending-rounds",
        type=int,
        metavar="N",
        help="rounds of mending a finished plan's Rule 2(b) departures (default 2; 0: none, quicker in "
        "dense traffic, more departures)",
    )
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
    sm.add_argument("--plot", metavar="OUT.png", help="write a figure of the tracks flown (.png, .svg or .pdf)")
    sm.add_argument(
        "--trigger-cells",
        type=float,
        default=3.0,
        metavar="N",
        help="replan when two vessels come within N cells (default 3, the paper's 30 m)",
    )
    sm.add_argument("--dt", type=float, default=0.1, metavar="S", help="time step, seconds (default 0.1)")
    sm.add_argument("--json", action="store_true", help="print the summary as JSON")

    a = sub.add_parser("ais", help="make a scenario from AIS recordings (NMEA or CSV), or list their encounters")
    a.add_argument("files", nargs="+", metavar="FILE")
    a.add_argument("--origin", metavar="LAT,LON", help="the grid's south-west corner")
    a.add_argument("--size", metavar="W,H", help="grid size in cells")
    a.add_argument("--cell", type=float, metavar="METRES", help="cell size in metres")
    a.add_argument("--at", metavar="TIME", help="ISO 8601 or Unix time (default: the last time in the data)")
    a.add_argument(
        "--horizon", type=float, default=900.0, metavar="SECONDS", help="dead reckoning for the goal (default 900 s)"
    )
    a.add_argument("--name", help="scenario name (default: the output file's stem)")
    a.add_argument("-o", "--out", metavar="SCENARIO.yaml")
    a.add_argument("--encounters", action="store_true", help="list vessel pairs with a close, near CPA instead")
    a.add_argument("--dcpa", type=float, default=500.0, metavar="METRES", help="DCPA threshold (default 500 m)")
    a.add_argument("--tcpa", type=float, default=1200.0, metavar="SECONDS", help="TCPA threshold (default 1200 s)")

    x = sub.add_parser("export", help="write autopilot missions (QGC WPL / .plan), GeoJSON or CSV per vessel")
    x.add_argument("solution", metavar="SOLUTION")
    x.add_argument("--format", required=True, choices=("qgc-wpl", "qgc-plan", "geojson", "csv"))
    x.add_argument("-o", "--out", required=True, metavar="DIR")
    x.add_argument("--every-cell", action="store_true", help="a waypoint at every cell, not only at course changes")

    cp = sub.add_parser("campaign", help="run an evaluation campaign (or: campaign report RESULTS_DIR)")
    cp.add_argument("spec", metavar="SPEC.yaml", help="the campaign spec, or the word 'report'")
    cp.add_argument("results", nargs="?", metavar="RESULTS_DIR", help="with 'report': the results folder")
    cp.add_argument("-o", "--out", metavar="RESULTS_DIR", help="where results go (resumed if it holds this campaign)")
    cp.add_argument("--executor", choices=("serial", "process", "dask"), default="process")
    cp.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (or $DASK_SCHEDULER_ADDRESS)")
    cp.add_argument("--workers", type=int, metavar="N", help="worker processes (default: the machine's cores)")

    b = sub.add_parser(
        "bench",
        help="benchmark: scaling, the MAPF peers (pymapf), the MovingAI instances",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="examples:\n"
        "  comcore bench --quick -o results              a run of about a minute\n"
        "  comcore bench --instance random-32-n100-stay  the headline comparison with lacam\n"
        "  comcore bench --instance 'room-*'             one MovingAI map's fleets (--list names them all)\n"
        "  comcore bench --movingai den312d.map scen/den312d-random-*.scen --agents 10,20,40,80 -o den312d\n"
        "  comcore bench --movingai den312d.map scen/den312d-random-*.scen -o den312d --resume\n"
        "                                                finish a run that was stopped\n"
        "docs/bench.md says what each suite, column and target is.",
    )
    b.add_argument("--quick", action="store_true", help="a run of about a minute")
    b.add_argument("-o", "--out", default="comcore-bench", metavar="DIR", help="default ./comcore-bench")
    b.add_argument("--no-peers", action="store_true", help="leave out the pymapf peers")
    b.add_argument("--time-limit", type=float, default=60.0, metavar="S", help="per solver and instance (default 60)")
    b.add_argument(
        "--suite",
        action="append",
        default=[],
        metavar="NAME",
        help="only this suite: scaling, open, paper, peers or movingai (repeatable; default: all)",
    )
    b.add_argument(
        "--instance",
        action="append",
        default=[],
        metavar="NAME",
        help="only this instance, e.g. random-32-n100-stay, or those a shell pattern names, e.g. 'room-*'"
        " (repeatable; default: all; --list names them)",
    )
    b.add_argument(
        "--movingai",
        action="append",
        nargs="+",
        default=[],
        metavar=("MAP", "SCEN"),
        help="a MovingAI map file of yours, then one or more of its scenario files (repeatable, e.g."
        " --movingai den312d.map scen/den312d-random-*.scen): their first k agents for each k of --agents,"
        " instead of the bench's instances",
    )
    b.add_argument(
        "--agents", metavar="K,K,...", help="with --movingai: the fleet sizes, comma-separated (default 10,20,40,80)"
    )
    b.add_argument("--list", action="store_true", help="print the run's instances and stop (nothing is run or written)")
    b.add_argument(
        "--resume",
        action="store_true",
        help="keep the instances DIR/bench.csv holds already (a run stopped before its end) and run the rest",
    )

    pl = sub.add_parser("plot", help="draw a scenario, or a scenario and its solution, as a north-up PNG (or SVG, PDF)")
    pl.add_argument("scenario", metavar="SCENARIO")
    pl.add_argument("solution", nargs="?", metavar="SOLUTION")
    pl.add_argument("-o", "--out", required=True, metavar="FIG.png", help="the figure: .png, .svg or .pdf")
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
    if args.max_expansions is not None and args.max_expansions <= 0:
        raise InputError("--max-expansions", None, f"must be a positive integer, not {args.max_expansions}")
    if args.mending_rounds is not None and not 0 <= args.mending_rounds <= MAX_MENDING_ROUNDS:
        raise InputError("--mending-rounds", None, f"must be from 0 to {MAX_MENDING_ROUNDS}, not {args.mending_rounds}")
    scenarios = [load_scenario(p) for p in args.scenarios]  # all checked before anything is written
    targets = _targets(args.out, scenarios)
    code = EXIT_OK
    for scenario in scenarios:
        try:
            solution = solve(
                scenario,
                method=args.method,
                max_iterations=args.max_iterations,
                max_expansions=args.max_expansions,
                mending_rounds=args.mending_rounds,
            )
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


#: What makes a solution another scenario's (``validate_plan``'s kinds): ``plot`` refuses it.
_FOREIGN = ("missing", "unknown", "start", "goal", "jump", "off-grid", "land")


def _plot(args: argparse.Namespace) -> int:
    from comcore.viz.figure import save_plan_figure

    check_outputs({"-o": (args.out, FIGURE_FORMATS)})
    scenario = load_scenario(args.scenario)
    solution = None
    if args.solution:
        solution = read_solution(args.solution)
        # Drawn whatever its conflicts or reversals (an unresolved plan is what one wants to see), but
        # only on its own scenario: another's vessels, starts or cells would make a figure that lies.
        foreign = [p for p in validate_plan(scenario, solution.paths, holds_allowed=True) if p.kind in _FOREIGN]
        if foreign:
            raise InputError(args.solution, "paths", f"not a plan for {scenario.name}: {foreign[0].message}")
    save_plan_figure(args.out, scenario, solution)
    print(f"wrote {args.out}")
    return EXIT_OK


def _simulate(args: argparse.Namespace) -> int:
    import json

    from comcore.sim.metrics import hulls_touched, summarise
    from comcore.sim.simulator import MIN_DT_S, SimConfig, simulate

    if not MIN_DT_S <= args.dt <= 1.0:  # (a shorter step is a run of billions of samples: it would not end)
        raise InputError("--dt", None, f"must be from {MIN_DT_S} to 1 second, not {args.dt}")
    if not 0 < args.trigger_cells <= 100:
        raise InputError("--trigger-cells", None, f"must be above 0 and at most 100, not {args.trigger_cells}")
    check_outputs(
        {"-o": (args.out, None), "--plot": (args.plot, FIGURE_FORMATS), "--animate": (args.animate, ANIMATION_FORMATS)}
    )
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
        print(json.dumps(summary, indent=2, allow_nan=False))
    else:
        print("\n".join(_simulation_lines(summary)))
    bad = summary["disagreements"] or summary["failed_replans"] or not summary["all_arrived"]
    for e in summary["events"]:
        if not e["agreed"]:
            print(
                f"comcore: error: t={e['t']} s: vessels {', '.join(e['vessels'])} disagree: {e['detail']}",
                file=sys.stderr,
            )
    if hulls_touched(summary):
        print(f"comcore: error: hulls touch at t={summary['min_separation_t']} s", file=sys.stderr)
        bad = True
    return EXIT_UNSOLVED if bad else EXIT_OK


def _simulation_lines(summary: dict) -> list[str]:  # type: ignore[type-arg]
    lines = [
        f"{summary['scenario']}: simulated, step {summary['step_s']} s per cell; "
        f"{summary['replans']} replan(s), {summary['disagreements']} disagreement(s)",
        (
            f"  closest approach {summary['min_separation_m']:.2f} m between "
            f"{' and '.join(summary['min_separation_vessels'])}"
            f" at t={summary['min_separation_t']} s (hull clearance {summary['min_hull_clearance_m']:.2f} m)"
            if summary["min_separation_m"] is not None
            else "  no closest approach: no two vessels at sea at one time"
        ),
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


def _pair(text: str | None, option: str, kind: type) -> tuple:  # type: ignore[type-arg]
    if text is None:
        raise InputError(option, None, "is required to make a scenario (or use --encounters)")
    try:
        a, b = (kind(v) for v in text.split(","))
    except ValueError:
        raise InputError(option, None, f"must be two comma-separated {kind.__name__}s, not {text!r}") from None
    return a, b


def _ais(args: argparse.Namespace) -> int:
    import yaml

    from comcore.io.ais import parse_time, read_reports
    from comcore.io.ais_scenario import encounters, scenario_from_ais
    from comcore.io.atomic import write_text_atomic
    from comcore.io.scenario_file import scenario_to_mapping
    from comcore.model.grid import cell_size_problem

    try:
        at = parse_time(args.at) if args.at else None
    except ValueError as exc:
        raise InputError("--at", None, str(exc)) from None
    for option, value, unit in (("--dcpa", args.dcpa, "metres"), ("--tcpa", args.tcpa, "seconds")):
        if args.encounters and not (math.isfinite(value) and value > 0):
            raise InputError(option, None, f"must be a positive number of {unit}, not {value:g}")
    if not args.encounters and not (math.isfinite(args.horizon) and args.horizon > 0):
        raise InputError("--horizon", None, f"must be a positive number of seconds, not {args.horizon:g}")
    reports, skipped = read_reports(args.files)
    if not reports:
        unread = ", ".join(f"{n} {what}" for what, n in sorted(skipped.items())) or "nothing"
        print(f"comcore: no position report in {', '.join(args.files)} ({unread} skipped)", file=sys.stderr)
        return EXIT_UNSOLVED
    if args.encounters:
        when, found = encounters(reports, at, dcpa_m=args.dcpa, tcpa_s=args.tcpa)
        print(f"{len(found)} encounter(s) with DCPA < {args.dcpa:g} m within {args.tcpa:g} s at {when}")
        for e in found:
            print(f"  {e.a} & {e.b}: range {e.range_m:.0f} m, DCPA {e.dcpa_m:.0f} m in {e.tcpa_s:.0f} s")
        return EXIT_OK
    lat, lon = _pair(args.origin, "--origin", float)
    width, height = _pair(args.size, "--size", int)
    if args.cell is None:
        raise InputError("--cell", None, "is required to make a scenario (or use --encounters)")
    problem = cell_size_problem(args.cell)
    if problem is not None:
        raise InputError("--cell", None, problem)
    if not (-85 <= lat <= 85 and -180 <= lon <= 180):
        raise InputError("--origin", None, f"({lat}, {lon}) is not a usable position")
    if not (0 < width <= 4096 and 0 < height <= 4096):
        raise InputError("--size", None, "each side must be between 1 and 4096 cells")
    if not args.out:
        raise InputError("-o", None, "is required: where to write the scenario")
    name = args.name or Path(args.out).stem
    scenario, sel = scenario_from_ais(
        reports,
        origin=(lat, lon),
        width=width,
        height=height,
        cell_size=args.cell,
        at=at,
        horizon_s=args.horizon,
        name=name,
    )
    when = "each vessel's last report (the recordings carry no times)" if sel.at is None else sel.at
    print(f"{len(reports)} position report(s) from {len({r.mmsi for r in reports})} vessel(s); at {when}")
    for what, n in sorted(skipped.items()):
        print(f"  skipped {n} {what}")
    for reason, mmsis in sorted(sel.dropped.items()):
        print(f"  dropped {len(mmsis)}: {reason}")
    if sel.course_from_heading:
        print(f"  no COG for {', '.join(sel.course_from_heading)}: the heading stands in for the course")
    if not scenario.vessels:
        print(f"comcore: no vessel under way in the area at {when}: nothing written", file=sys.stderr)
        return EXIT_UNSOLVED
    doc = scenario_to_mapping(scenario)
    write_text_atomic(args.out, yaml.safe_dump(doc, sort_keys=False))
    print(f"wrote {args.out}: {len(scenario.vessels)} vessel(s) on a {width}x{height} grid of {args.cell:g} m cells")
    return EXIT_OK


def _export(args: argparse.Namespace) -> int:
    from comcore.io.missions import MANIFEST, export_missions

    solution = read_solution(args.solution)
    done = export_missions(solution, args.out, args.format, every_cell=args.every_cell, source=str(args.solution))
    print(f"wrote {len(done.written)} {args.format} file(s) and {MANIFEST} to {Path(args.out)}/")
    if done.removed:
        names = ", ".join(p.name for p in done.removed)
        print(f"removed {len(done.removed)} file(s) of the earlier export, for vessels not in this plan: {names}")
    return EXIT_OK


def _campaign(args: argparse.Namespace) -> int:
    if args.spec == "report":
        from comcore.campaign.report import write_report

        if not args.results:
            raise InputError("campaign report", None, "needs the results folder: comcore campaign report RESULTS_DIR")
        out = write_report(args.results)
        print(f"wrote {out} (and its plots)")
        return EXIT_OK
    from comcore.campaign.run import run_campaign
    from comcore.campaign.spec import load_spec
    from comcore.io.documents import read_document

    if args.results or not args.out:
        raise InputError("campaign", None, "usage: comcore campaign SPEC.yaml -o RESULTS_DIR")
    if args.workers is not None and not 0 < args.workers <= 1024:
        raise InputError("--workers", None, f"must be between 1 and 1024, not {args.workers}")
    spec = load_spec(args.spec)
    doc = read_document(args.spec)
    try:
        summary = run_campaign(
            doc,
            spec,
            args.out,
            executor=args.executor,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=sys.stderr.isatty(),
        )
    except KeyboardInterrupt:
        print(
            f"comcore: campaign interrupted; finished chunks are kept in {args.out}: run the same command "
            "again to finish it",
            file=sys.stderr,
        )
        return 130
    rate = summary.rows / summary.seconds if summary.seconds > 0 else float("inf")
    print(
        f"{spec.name}: {summary.rows} scene(s) in {summary.chunks} chunk(s) "
        f"({summary.already_done} already done, {summary.ran} run) in {summary.seconds:.1f} s "
        f"with the {args.executor} executor; results in {args.out}/results.parquet and results.csv"
    )
    if summary.ran:
        print(f"  throughput this run: {rate:.0f} scenes/s over the whole table")
    return EXIT_OK


def _bench(args: argparse.Namespace) -> int:
    from comcore.bench.given import AGENTS, given_instances, parse_agents
    from comcore.bench.run import chosen, run_bench

    if not 0 < args.time_limit <= 3600:
        raise InputError("--time-limit", None, f"must be above 0 and at most 3600 seconds, not {args.time_limit}")
    suites, names = tuple(args.suite), tuple(args.instance)
    given = None
    if args.movingai:
        if suites or names or args.quick:
            raise InputError("--movingai", None, "runs the files given alone: not with --suite, --instance or --quick")
        agents = AGENTS if args.agents is None else parse_agents(args.agents)
        if any(len(files) < 2 for files in args.movingai):
            raise InputError("--movingai", None, "give a map file, then one or more of its scenario files")
        pairs = [(files[0], scen) for files in args.movingai for scen in files[1:]]
        given, left_out = given_instances(pairs, agents)
        for said in left_out:
            print(f"comcore bench: {said}")
    elif args.agents is not None:
        raise InputError("--agents", None, "sizes the fleets of --movingai files: give those too")
    try:
        picked = given or chosen(args.quick, suites, names)
    except ValueError as exc:
        field, problem = str(exc).split(": ", 1)
        raise InputError(field, None, problem) from None
    if args.list:
        width = max((len(inst.name) for inst in picked), default=0)
        for inst in picked:
            print(_listed(inst, width))
        return EXIT_OK
    try:
        run_bench(
            args.out,
            quick=args.quick,
            peers=not args.no_peers,
            time_limit=args.time_limit,
            suites=suites,
            names=names,
            given=given,
            resume=args.resume,
        )
    except KeyboardInterrupt:
        if (Path(args.out) / "bench.csv").exists():
            said = (
                f"the instances finished are in {args.out}/bench.csv, bench.md and bench.png (--resume runs the rest)"
            )
        else:  # (stopped while it warmed its compiled loops)
            said = "no instance had been run"
        print(f"comcore: bench interrupted; {said}", file=sys.stderr)
        return 130
    print(f"wrote {Path(args.out)}/bench.csv, bench.md and bench.png")
    return EXIT_OK


def _listed(inst, width: int) -> str:  # type: ignore[no-untyped-def]
    """One instance of ``comcore bench --list``: suite, name (``width`` wide: the longest listed), fleet,
    grid, land, and whether the peers run it."""
    where = f"map {inst.map}" if inst.map else f"{inst.side}x{inst.side}"
    land = f", {inst.land:.0%} land" if inst.land else ""
    peers = "  + peers" if inst.peers else ""
    return f"{inst.suite:<9} {inst.name:<{width}} {inst.vessels:>5} vessels  {where}{land}{peers}"


_COMMANDS = {
    "bench": _bench,
    "campaign": _campaign,
    "solve": _solve,
    "check": _check,
    "demo": _demo,
    "plot": _plot,
    "simulate": _simulate,
    "ais": _ais,
    "export": _export,
}


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
