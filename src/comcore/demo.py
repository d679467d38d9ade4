"""``comcore demo``: the paper's scenarios, solved, summarised and drawn."""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path

from comcore.io.scenario_file import load_scenario
from comcore.io.solution_file import write_solution
from comcore.planning.solver import solve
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


def run_demo(out_dir: Path, echo: Callable[[str], None] = print) -> int:
    """Solve, summarise and draw every demo scenario; the number left unresolved."""
    from comcore.viz.figure import save_plan_figure

    out_dir.mkdir(parents=True, exist_ok=True)
    failures = 0
    for name in DEMO_SCENARIOS:
        scenario = load_scenario(scenario_path(name))
        solution = solve(scenario)
        failures += not solution.solved
        for line in summary_lines(scenario, solution):
            echo(line)
        write_solution(solution, out_dir / f"{name}.json")
        save_plan_figure(out_dir / f"{name}.png", scenario, solution)
    echo(f"figures and solution files written to {out_dir}/")
    return failures
