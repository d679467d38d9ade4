"""Vessels in motion: the paper's scenarios and random traffic, online and offline."""

import math
from collections import defaultdict

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.demo import scenario_path
from comcore.io.scenario_file import load_scenario
from comcore.planning.solver import solve
from comcore.sim.metrics import summarise
from comcore.sim.simulator import SimConfig, simulate
from comcore.traffic import transit_scene


def check_trace(result):
    """Invariants of every trace: headings in [0, 360), speeds within limits, turns within the
    turn-rate limit, positions consistent with speed and heading, everyone arrives."""
    vessels = {v.id: v for v in result.scenario.vessels}
    by_vessel = defaultdict(list)
    for s in result.samples:
        assert 0 <= s.heading < 360
        assert 0 <= s.speed <= vessels[s.vessel].speed + 1e-9
        by_vessel[s.vessel].append(s)
    for vid, rows in by_vessel.items():
        for a, b in zip(rows, rows[1:], strict=False):
            dt = b.t - a.t
            turn = abs((b.heading - a.heading + 180) % 360 - 180)
            assert turn <= vessels[vid].turn_rate * dt + 1e-6
            assert math.hypot(b.x - a.x, b.y - a.y) <= vessels[vid].speed * dt + 1e-6
    assert all(t is not None for t in result.arrival_s.values())


def test_paper_head_on_online():
    sc = load_scenario(scenario_path("paper-head-on"))
    result = simulate(sc)
    check_trace(result)
    summary = summarise(result)
    assert summary["replans"] == 1 and summary["disagreements"] == 0
    (event,) = summary["events"]
    assert event["encounters"] == ["head-on blue & red: both alter to starboard"]
    # They start 60 m apart and COMCORE starts once they are within 30 m.
    assert 20.0 <= event["t"] <= 25.0
    # They pass about two cells apart (the paper's detours take each one cell to starboard).
    assert 15.0 <= summary["min_separation_m"] <= 25.0
    red = [s for s in result.samples if s.vessel == "red"]
    assert min(s.y for s in red) < 30.0  # red (eastbound) passed south of the track: her starboard


def test_paper_crossing_online_the_stand_on_keeps_her_course():
    sc = load_scenario(scenario_path("paper-crossing"))
    result = simulate(sc)
    check_trace(result)
    summary = summarise(result)
    assert summary["disagreements"] == 0 and summary["min_hull_clearance_m"] > 2.4
    blue = [s for s in result.samples if s.vessel == "blue"]
    assert max(abs(s.x - 35.0) for s in blue) < 0.5  # blue, stand-on, never leaves x = 35 m


@pytest.mark.parametrize(
    "name",
    ["paper-head-on", "paper-crossing", "paper-head-on-one-step", "paper-crossing-one-step", "paper-ten-vessels"],
)
def test_paper_scenarios_offline_and_online_never_bring_hulls_within_a_length(name):
    sc = load_scenario(scenario_path(name))
    length = max(v.length for v in sc.vessels)
    for result in (simulate(sc, solve(sc)), simulate(sc)):
        check_trace(result)
        summary = summarise(result)
        assert summary["min_hull_clearance_m"] >= length
        assert summary["disagreements"] == 0


@pytest.mark.parametrize("side", [7, 15])
@pytest.mark.parametrize("seed", range(4))
def test_random_ten_vessel_traffic_online(side, seed):
    sc = transit_scene(seed, width=side, height=side, vessels=10)
    result = simulate(sc)
    check_trace(result)
    summary = summarise(result)
    assert summary["min_hull_clearance_m"] >= max(v.length for v in sc.vessels)
    assert summary["disagreements"] == 0 and summary["failed_replans"] == 0
    assert summary["replans"] >= 1


def test_offline_flies_the_solution_cell_by_cell():
    sc = load_scenario(scenario_path("paper-crossing"))
    sol = solve(sc)
    result = simulate(sc, sol)
    assert result.events == []
    for vid, path in sol.paths.items():
        visited = []
        for s in result.samples:
            if s.vessel == vid and (not visited or visited[-1] != s.cell):
                visited.append(s.cell)
        assert [c for k, c in enumerate(path) if k == 0 or path[k - 1] != c] == visited


def test_disagreement_is_detected(monkeypatch):
    # A planner whose answer depends on which vessel runs it: the vessels disagree.
    import comcore.sim.simulator as simulator

    real = simulator.solve

    def order_dependent(view):
        if view.name.endswith("@blue"):  # blue's own computation differs from red's
            return real(view, max_iterations=0)  # no paper manoeuvres: the give-way slows down instead
        return real(view)

    monkeypatch.setattr(simulator, "solve", order_dependent)
    sc = load_scenario(scenario_path("paper-crossing"))
    result = simulate(sc)
    summary = summarise(result)
    assert summary["disagreements"] == 1
    assert "plans differ" in summary["events"][0]["detail"]


def test_speed_sets_the_schedule(tmp_path):
    f = tmp_path / "fast.yaml"
    f.write_text(
        "grid: {width: 5, height: 3}\nvessels:\n"
        "  - {id: a, start: [0, 1], goal: [4, 1], heading: E, speed: 2.0, length: 3.0}\n"
    )
    result = simulate(load_scenario(f), None, SimConfig())
    assert math.isclose(result.step_s, 10 / (0.85 * 2.0))
    assert result.arrival_s["a"] == pytest.approx(4 * result.step_s, abs=1.5)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-50, 150), st.floats(-50, 150)), min_size=2, max_size=12),
    st.lists(st.tuples(st.integers(0, 11), st.floats(-30, 30), st.floats(-30, 30)), max_size=30),
    st.floats(1, 40),
)
def test_the_neighbours_of_a_vessel_hold_every_one_within_reach(positions, moves, side):
    """``_Neighbours`` as the vessels move and leave: every vessel within ``side`` of one is among those
    it gives, so the safe speed it feeds is the one every vessel at sea would give."""
    from comcore.sim.kinematics import ShipState
    from comcore.sim.simulator import _Neighbours

    states = {f"v{k}": ShipState(x, y, 0.0, 1.0) for k, (x, y) in enumerate(positions)}
    present = set(states)
    near = _Neighbours(side, states, present)
    for k, dx, dy in moves:
        vid = f"v{k % len(positions)}"
        if vid not in present:
            continue
        if dx > 25:  # (now and then one leaves)
            present.discard(vid)
            near.drop({vid})
            continue
        s = states[vid]
        states[vid] = ShipState(s.x + dx, s.y + dy, 0.0, 1.0)
        near.move(vid, states[vid])
        for a in present:
            got = near.around(states[a])
            assert set(got) <= present and len(got) == len(set(got))
            within = {b for b in present if math.hypot(states[b].x - states[a].x, states[b].y - states[a].y) < side}
            assert within <= set(got)


def test_the_course_broadcast_is_the_leg_nearest_her_heading_or_her_compass():
    """On her plan: the leg into her cell, or the next leg once she has swung nearer to it; her
    compass (rounded) when she is far off both, as when she stopped before a turn was done."""
    from comcore.model.geometry import Heading
    from comcore.sim.guidance import TimedPlan
    from comcore.sim.kinematics import ShipState
    from comcore.sim.simulator import _course_on_plan

    plan = TimedPlan(((0, 0), (1, 0), (1, 1), (1, 1)), 0.0, 10.0, 10.0)  # east, then north, then a hold
    at = (15.0, 5.0)  # the centre of (1, 0), at step 1 (t = 10 s)
    assert _course_on_plan(plan, 10.0, 10.0, ShipState(*at, 90.0, 1.0)) is Heading.E  # on the leg in
    assert _course_on_plan(plan, 10.0, 10.0, ShipState(*at, 40.0, 1.0)) is Heading.N  # swung onto the next
    assert _course_on_plan(plan, 10.0, 10.0, ShipState(*at, 45.0, 1.0)) is Heading.E  # (a tie: the leg in)
    held = (15.0, 15.0)  # (1, 1) at step 3, holding: her legs are the one in (north) alone
    assert _course_on_plan(plan, 30.0, 10.0, ShipState(*held, 20.0, 0.0)) is Heading.N
    assert _course_on_plan(plan, 30.0, 10.0, ShipState(*held, 300.0, 0.0)) is Heading.W  # her compass


@pytest.mark.parametrize(("side", "seed"), [(7, 86), (10, 82), (15, 48)])
def test_a_group_replanned_while_a_vessel_swings_onto_her_next_leg_keeps_hulls_a_length_apart(side, seed):
    """Until session 25 the broadcast course was always the leg into her cell: these runs were
    given a first move that, on her real heading, was almost a reversal, and brought hulls 0.9 m
    apart while she came about."""
    sc = transit_scene(seed, width=side, height=side, vessels=10)
    summary = summarise(simulate(sc))
    assert summary["disagreements"] == 0 and summary["all_arrived"]
    assert summary["min_hull_clearance_m"] >= max(v.length for v in sc.vessels)
