"""Plans in words: the short summaries the command line prints."""

from __future__ import annotations

from comcore.model.scenario import Scenario
from comcore.model.solution import Encounter, Solution

__all__ = ["summary_lines", "encounter_line", "explain_encounter"]


def encounter_line(e: Encounter) -> str:
    """One encounter in words, with its rule and roles."""
    where = f"t={e.time} cell {list(e.cell)}"
    rules = ", ".join(e.rules)
    if e.fleet_replan:  # (not one vessel's manoeuvre: explain_encounter says why)
        pair, n = " and ".join(e.vessels), len(e.steps_added)
        return f"{where} {e.type}: {pair} — fleet planned afresh, {n} vessel(s) changed"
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


def _steps(n: int) -> str:
    return f"{n:+d} step{'s' if abs(n) != 1 else ''}"


def _holds(e: Encounter, vid: str) -> str:
    ts = dict(e.holds).get(vid, ())
    return f"holds at step{'s' if len(ts) > 1 else ''} {', '.join(map(str, ts))}" if ts else ""


_ACTION_WORDS = {
    "starboard": "alters to starboard",
    "port": "alters to port",
    "slow-down": "slows down",
    "speed-up": "holds less",
    "other": "changes her route",
    "none": "keeps her route",
}


def _action(e: Encounter, vid: str) -> str:
    words = _ACTION_WORDS.get(dict(e.actions).get(vid, "other"), "changes her route")
    holds = _holds(e, vid)
    if holds and not words.startswith("slows"):
        words += f" and {holds.replace('holds', 'slows down, holding')}"
    elif holds:
        words += f" ({holds}; Rules 8(e), 16)"
    return words


#: The vessels a fleet plan's explanation names (a crowd's changes them by the hundred).
_FLEET_LISTED = 8


def explain_encounter(e: Encounter) -> str:
    """The encounter in words, as ``comcore solve --explain`` prints it."""
    added = dict(e.steps_added)
    acting = sorted(added)
    other = {e.vessels[0]: e.vessels[1], e.vessels[1]: e.vessels[0]}
    at = f"t={e.time} {list(e.cell)}"
    if e.manoeuvre == "both alter to starboard":
        parts = ", ".join(f"{v} {_steps(added[v])}" for v in acting)
        both = " and ".join(e.vessels)
        return f"{at}: {both}, head-on under Rule 14, both alter to starboard and pass port to port: {parts}"
    if e.fleet_replan:
        changed = sorted(added.items())
        parts = ", ".join(f"{v} {_steps(n)}" for v, n in changed[:_FLEET_LISTED])
        if len(changed) > _FLEET_LISTED:
            parts += f" … and {len(changed) - _FLEET_LISTED} more"
        return (
            f"{at}: {e.type} of {' and '.join(e.vessels)}, where neither has a compliant or a soft plan "
            f"within the search budgets: the fleet is planned afresh, vessel after vessel, the shortest "
            f"voyages first, keeping the close-quarters rules where it can (the breaches left are mended after): "
            f"{len(changed)} vessel(s) changed, {_steps(sum(added.values()))} in all" + (f": {parts}" if parts else "")
        )
    lines = []
    for v in acting or [e.give_way or e.vessels[0]]:
        n = _steps(added.get(v, 0))
        how = _action(e, v)
        if e.manoeuvre == "rule-2b-departure":
            lines.append(
                f"{v} {how}, departing from the steering rules under Rule 2(b) (no plan keeps them "
                f"here; the safe one is taken): {n}"
            )
        elif e.type == "crossing" and v == e.give_way:
            lines.append(f"{v}, give-way under Rule 15, {how} and passes astern of {e.stand_on}: {n}")
        elif e.type == "crossing":
            lines.append(
                f"{v}, stand-on, {how} under Rule 17(b), as the give-way {e.give_way} alone cannot keep clear: {n}"
            )
        elif e.type == "head-on":
            lines.append(f"{v}, head-on under Rule 14, {how} and passes {other[v]} port to port: {n}")
        elif e.type == "overtaking":
            lines.append(f"{v}, overtaking under Rule 13, {how} and keeps out of the way of {other[v]}: {n}")
        else:
            lines.append(f"{v} {how} and keeps clear of {other[v]}, which is not under way (Rule 8): {n}")
    if e.type == "crossing" and e.stand_on not in added:
        lines.append(f"{e.stand_on}, stand-on under Rule 17, keeps her course and speed")
    what = "" if e.conflict == "vertex" else f" ({e.conflict})"
    if e.mending:
        what += f", mending round {e.mending} over the finished plan"
    return f"{at}{what}: " + "; ".join(lines)
