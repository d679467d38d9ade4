"""``comcore demo``: the paper's scenarios, solved, summarised and drawn."""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path

from comcore.api import solve
from comcore.io.atomic import make_folder
from comcore.io.scenario_file import load_scenario
from comcore.io.solution_file import write_solution
from comcore.report import summary_lines

__all__ = ["DEMO_SCENARIOS", "scenario_path", "run_demo"]

#: The scenarios shipped in the package, in the order the demo runs them.
DEMO_SCENARIOS = (
    "paper-head-on",
    "paper-crossing",
    "paper-head-on-one-step",
    "paper-crossing-one-step",
    "paper-ten-vessels",
)


def scenario_path(name: str) -> Path:
    """The path of a scenario shipped with comcore (``paper-head-on``, ...)."""
    ref = resources.files("comcore") / "data" / "scenarios" / f"{name}.yaml"
    return Path(str(ref))


#: The paper's lake setting (70 m × 70 m, 10 m cells, COMCORE triggered at 30 m), flown online.
LAKE_RUNS = ("paper-head-on", "paper-crossing")
ANIMATED = "paper-head-on"


def run_demo(out_dir: Path, echo: Callable[[str], None] = print, *, animate: bool = True) -> int:
    """Solve, summarise and draw every demo scenario, then fly the lake runs online.

    Returns the number of problems (unresolved scenarios, disagreeing or unsafe runs).
    """
    from comcore.io.trace_file import write_trace
    from comcore.sim.metrics import hulls_touched, summarise
    from comcore.sim.simulator import SimConfig, simulate
    from comcore.viz.figure import save_plan_figure
    from comcore.viz.motion import save_animation, save_run_figure

    make_folder(out_dir)
    failures = 0
    for name in DEMO_SCENARIOS:
        scenario = load_scenario(scenario_path(name))
        solution = solve(scenario)
        failures += not solution.solved
        for line in summary_lines(scenario, solution):
            echo(line)
        write_solution(solution, out_dir / f"{name}.json")
        save_plan_figure(out_dir / f"{name}-before.png", scenario, solution, before=True)
        save_plan_figure(out_dir / f"{name}.png", scenario, solution)
    echo("")
    echo("The lake setting (70 m x 70 m, 10 m cells, 2 knots), flown online: COMCORE starts at 30 m")
    for name in LAKE_RUNS:
        scenario = load_scenario(scenario_path(name))
        result = simulate(scenario, None, SimConfig(trigger_cells=3.0))
        summary = summarise(result)
        failures += bool(summary["disagreements"] or hulls_touched(summary) or not summary["all_arrived"])
        events = "; ".join(f"t={e['t']:.0f} s {', '.join(e['encounters'])}" for e in summary["events"])
        echo(
            f"{name}: {summary['replans']} replan(s) [{events}], {summary['disagreements']} disagreement(s); "
            f"closest approach {summary['min_separation_m']:.1f} m"
        )
        write_trace(result.samples, out_dir / f"{name}-trace.csv")
        save_run_figure(out_dir / f"{name}-sim.png", result)
        if animate and name == ANIMATED:
            save_animation(out_dir / f"{name}.gif", result)
    failures += _geographic(out_dir, echo)
    echo(f"figures, animation, traces, missions and solution files written to {out_dir}/")
    return failures


GEOGRAPHIC = "lake-geo"


def _geographic(out_dir: Path, echo: Callable[[str], None]) -> int:
    """The lake on real coordinates, with land from a GeoJSON chart, solved and exported as missions."""
    from comcore.io.missions import FORMATS, export_missions
    from comcore.viz.figure import save_plan_figure

    scenario = load_scenario(scenario_path(GEOGRAPHIC))
    solution = solve(scenario)
    echo("")
    echo(f"The lake on real coordinates (south-west corner {scenario.origin}), land from lake-shore.geojson:")
    for line in summary_lines(scenario, solution):
        echo(line)
    write_solution(solution, out_dir / f"{GEOGRAPHIC}.json")
    save_plan_figure(out_dir / f"{GEOGRAPHIC}.png", scenario, solution)
    for fmt in FORMATS:
        export_missions(solution, out_dir / "missions" / fmt, fmt)
    echo(f"missions for {len(solution.paths)} vessels in {', '.join(FORMATS)}: {out_dir / 'missions'}/")
    return 0 if solution.solved else 1
