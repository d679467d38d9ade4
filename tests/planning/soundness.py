"""The checks the solution-list tests share: a plan solved, valid, safe, and honest about its breaches;
and what a solve answered, to compare two ways of reaching it."""

from comcore.planning.close_quarters import judge_plan
from comcore.planning.conflicts import iter_conflicts
from comcore.planning.validate import validate_plan


def assert_sound(sc, sol):
    """Solved; valid, its holds reported; safe; every breach left reported as a departure; and every
    encounter of the list a manoeuvre made (a plan changed), not a replan that kept the plans."""
    assert sol.solved, sol.unresolved
    assert validate_plan(sc, sol.paths, reported_holds=sol.speed_changes()) == []
    assert not list(iter_conflicts(sol.paths, sc.at_goal))
    breached = [e for e in judge_plan(sc, sol.paths) if e.judged and not e.compliant]
    assert len(sol.departures) == len(breached)
    assert all(any(s.removed != s.inserted for s in n.splices) for n in sol.nodes if n.encounter is not None)


def answer_of(solution):
    """What a solve answered, whole: its status, plans, encounters, departures and reasons."""
    return (
        solution.status,
        solution.paths,
        [e.to_dict() for e in solution.encounters],
        [d.to_dict() for d in solution.departures],
        [u.to_dict() for u in solution.unresolved],
    )
