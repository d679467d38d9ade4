"""A crowd past mending vessel by vessel is planned afresh (repair's prioritised planning) before
any last resort is searched, and its fleet plan's breaches are then mended like any.

The searches' budgets are cut (``repair.STRICT_BUDGET`` and ``SOFT_BUDGET``) so that small
scenes reach the point where a vessel has neither a compliant nor a soft plan.
"""

import pytest

from comcore.planning import repair
from comcore.planning.close_quarters import judge_plan
from comcore.planning.solver import solve
from comcore.traffic import transit_scene

from .soundness import assert_sound

SCENES = [transit_scene(s, width=24, height=24, vessels=50) for s in range(3)]


@pytest.fixture
def small_budgets(monkeypatch):
    monkeypatch.setattr(repair, "STRICT_BUDGET", 200)
    monkeypatch.setattr(repair, "SOFT_BUDGET", 200)


@pytest.fixture
def calls(monkeypatch):
    """The solution list's fleet plans and last resorts, in the order they were asked for."""
    made: list[str] = []
    prioritised, last_resort = repair._prioritised, repair.Work.last_resort

    def planned_afresh(*args, **kwargs):
        made.append("prioritised")
        return prioritised(*args, **kwargs)

    def searched(self, planner, vessel):
        made.append("last resort")
        return last_resort(self, planner, vessel)

    monkeypatch.setattr(repair, "_prioritised", planned_afresh)
    monkeypatch.setattr(repair.Work, "last_resort", searched)
    return made


@pytest.mark.parametrize("sc", SCENES, ids=lambda s: s.name)
def test_the_fleet_is_planned_afresh_before_any_last_resort(small_budgets, calls, sc):
    sol = solve(sc)
    assert_sound(sc, sol)
    assert calls and calls[0] == "prioritised"  # (its own vessels may take last resorts after)
    # the fleet plan is one node, every vessel it changed spliced whole
    fleet = [n for n in sol.nodes if len(n.splices) > 1 and n.encounter and n.encounter.manoeuvre == "replan"]
    assert len(fleet) == 1
    assert all(s.start == 0 for s in fleet[0].splices)


def test_the_fleet_plans_breaches_are_then_mended(small_budgets, calls):
    """After the fleet plan the solution list goes on: its breaches are problems again, so some are
    replanned — and the plan ends with fewer breaches than the fleet plan had."""
    mended = 0
    for sc in SCENES:
        sol = solve(sc)
        assert_sound(sc, sol)
        at = next(i for i, n in enumerate(sol.nodes) if len(n.splices) > 1)
        mended += sum(1 for n in sol.nodes[at + 1 :] if n.splices)
        afresh = repair._prioritised(sc, {v.id: v for v in sc.vessels})
        before = [e for e in judge_plan(sc, afresh) if e.judged and not e.compliant]
        assert len(sol.departures) <= len(before)
    assert mended > 0


def test_a_fleet_plan_not_found_sends_the_problem_back_to_the_last_resorts(small_budgets, calls, monkeypatch):
    monkeypatch.setattr(repair, "_prioritised", lambda *a, **kw: calls.append("prioritised") or None)
    for sc in SCENES:
        calls.clear()
        sol = solve(sc)
        assert_sound(sc, sol)
        assert calls[0] == "prioritised" and calls.count("prioritised") == 1 and "last resort" in calls
        assert any(e.manoeuvre == "rule-2b-departure" for e in sol.encounters)


def test_a_breach_no_replan_mends_after_the_fleet_plan_is_reported_not_unresolved(small_budgets, monkeypatch):
    """Past the fleet plan, a breach whose vessels have no plan at all (here: no replan ever succeeds
    once last resorts are allowed) leaves the fleet plan as it is, safe, with the breach reported.
    (Without the rounds of mending after it, step 4, which replan without last resorts.)"""
    monkeypatch.setattr(repair, "MENDING_ROUNDS", 0)
    real = repair._replan_one

    def replan_one(*args, last_resort, **kw):
        return None if last_resort else real(*args, last_resort=last_resort, **kw)

    monkeypatch.setattr(repair, "_replan_one", replan_one)
    reported = 0
    for sc in SCENES:
        sol = solve(sc)
        assert_sound(sc, sol)
        assert sol.paths == repair._prioritised(sc, {v.id: v for v in sc.vessels})
        reported += len(sol.departures)
    assert reported > 0


_FINGERPRINT = """
import hashlib
from comcore.planning import repair
from comcore.planning.solver import solve
from comcore.traffic import transit_scene
repair.STRICT_BUDGET = repair.SOFT_BUDGET = 200
sol = solve(transit_scene(0, width=24, height=24, vessels=50))
assert any(len(n.splices) > 1 for n in sol.nodes)  # (planned afresh)
print(hashlib.sha1(repr((sorted(sol.paths.items()), sol.encounters, sol.departures)).encode()).hexdigest())
"""


def test_a_crowd_planned_afresh_gives_the_same_plan_whatever_the_hash_seed():
    import os
    import subprocess
    import sys

    outs = {
        subprocess.run(
            [sys.executable, "-c", _FINGERPRINT],
            check=True,
            capture_output=True,
            text=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
        ).stdout
        for seed in ("0", "1", "12345")
    }
    assert len(outs) == 1


def test_the_fleet_plan_is_explained_in_one_line_of_bounded_length(small_budgets):
    from comcore.report import explain_encounter

    sol = solve(SCENES[0])
    fleet = next(n.encounter for n in sol.nodes if len(n.splices) > 1)
    changed = len(fleet.steps_added)
    assert changed > 8
    words = explain_encounter(fleet)
    assert "the fleet is planned afresh" in words and "\n" not in words
    assert f"{changed} vessel(s) changed" in words and f"… and {changed - 8} more" in words
    assert len(words) < 600  # (eight vessels named, whatever the fleet's size)


def test_the_plan_figure_lists_the_fleet_plan_as_one(small_budgets, tmp_path):
    from comcore.io.solution_file import read_solution, write_solution
    from comcore.viz.figure import _encounter_label

    sol = solve(SCENES[0])
    write_solution(sol, tmp_path / "s.json")
    back = read_solution(tmp_path / "s.json")  # (as `comcore plot` reads it)
    k, fleet = next((k, e) for k, e in enumerate(back.encounters, 1) if len(e.steps_added) > 1)
    assert _encounter_label(k, fleet).endswith(f"fleet replanned ({len(fleet.steps_added)} vessels)")
    others = [_encounter_label(j, e) for j, e in enumerate(back.encounters, 1) if j != k]
    assert others and not any("fleet replanned" in label for label in others)


def test_a_fleet_no_order_can_plan_is_unresolved_and_says_so():
    """Two vessels head-on in a one-cell-wide channel cannot pass: no replan, no fleet plan in
    either order, no last resort; the answer names that, not a later step's failure."""
    from comcore.model import Grid, Heading, Scenario, Vessel

    channel = Scenario(
        "channel", Grid(5, 1), (Vessel("a", (0, 0), (4, 0), Heading.E), Vessel("b", (4, 0), (0, 0), Heading.W))
    )
    sol = solve(channel)
    assert not sol.solved
    assert [u.reason for u in sol.unresolved] == ["no vessel order gives every vessel a safe plan (2 orders tried)"]


def test_a_fleet_plan_tries_at_most_its_orders(monkeypatch):
    """Five vessels in a one-cell channel, two of them head-on: every order fails, and the fleet
    plan stops at ``FLEET_ORDERS`` (a harbour of 200 vessels tried one order a vessel: 796 s)."""
    from comcore.model import Grid, Heading, Scenario, Vessel

    e, w = Heading.E, Heading.W
    fleet = [Vessel("a", (0, 0), (10, 0), e), Vessel("b", (10, 0), (0, 0), w)]
    fleet += [Vessel(f"c{k}", (2 + 2 * k, 0), (3 + 2 * k, 0), e) for k in range(3)]
    channel = Scenario("channel", Grid(11, 1), tuple(fleet))
    orders = []
    real = repair.FleetIndex

    def counted(*args, **kwargs):
        orders.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(repair, "FLEET_ORDERS", 3)
    monkeypatch.setattr(repair, "FleetIndex", counted)
    sol = solve(channel)
    assert [u.reason for u in sol.unresolved] == ["no vessel order gives every vessel a safe plan (3 orders tried)"]
    assert len(orders) == 1 + 3  # (the solution list's own index, then one an order)


def test_the_summary_names_the_fleet_plan_as_such(small_budgets):
    from comcore.report import encounter_line, summary_lines

    sc = SCENES[0]
    sol = solve(sc)
    fleet = next(e for e in sol.encounters if e.fleet_replan)
    line = encounter_line(fleet)
    assert line.endswith(f"— fleet planned afresh, {len(fleet.steps_added)} vessel(s) changed")
    assert "gives way" not in line  # (no vessel of the pair made it alone)
    assert sum("fleet planned afresh" in ln for ln in summary_lines(sc, sol)) == 1
