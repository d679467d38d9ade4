"""Plans in words: the short summaries the command line prints."""

from __future__ import annotations

from comcore.model.scenario import Scenario
from comcore.model.solution import Encounter, Solution

__all__ = ["summary_lines", "encounter_line"]


def encounter_line(e: Encounter) -> str:
    """One encounter in words, with its rule and roles."""
    where = f"t={e.time} cell {list(e.cell)}"
    rules = ", ".join(e.rules)
    if e.type == "crossing":
        return f"{where} crossing: {e.give_way} gives way, {e.stand_on} stands on — {e.manoeuvre} (Rules {rules})"
    return f"{where} {e.type}: {' and '.join(e.vessels)} — {e.manoeuvre} (Rule {rules})"


def summary_lines(scenario: Scenario, solution: Solution) -> list[str]:
    """The summary of one solved or unresolved scenario."""
    added = solution.steps_added()
    total_ms = 1000 * sum(solution.timing.values())
    lines = [
        f"{scenario.name}: {solution.status} — {len(scenario.vessels)} vessels, "
        f"{len(solution.encounters)} encounter(s), +{sum(added.values())} step(s), {total_ms:.1f} ms"
    ]
    lines += ["  " + encounter_line(e) for e in solution.encounters]
    for vid, n in added.items():
        if n:
            lines.append(f"  {vid}: +{n} step(s) over its phase-1 path")
    for u in solution.unresolved:
        lines.append(f"  UNRESOLVED: {u.conflict.describe()}: {u.reason}")
    return lines
