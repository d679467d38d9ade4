"""The sum-of-costs lower bound and the bench's cost_ratio column (comcore.bench.lower_bound)."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.bench import run as bench_run
from comcore.bench.lower_bound import cost_ratio, lower_bound
from comcore.bench.movingai import data_path, file_scenario
from comcore.model.grid import Grid
from comcore.model.scenario import AtGoal, Scenario
from comcore.model.vessel import Vessel
from comcore.planning.solver import solve
from comcore.traffic import random_scene


def test_on_open_water_the_bound_is_the_sum_of_the_manhattan_distances():
    sc = bench_run._random_stay(1, 32, 25)()
    assert lower_bound(sc) == sum(abs(v.start[0] - v.goal[0]) + abs(v.start[1] - v.goal[1]) for v in sc.vessels)


def test_land_lengthens_the_bound_and_a_goal_out_of_reach_is_named():
    wall = Grid(5, 3, 10.0, frozenset({(2, 0), (2, 1)}))  # open at the top only
    sc = Scenario("s", wall, (Vessel("a", (0, 0), (4, 0)), Vessel("b", (1, 2), (1, 2))), AtGoal.STAY)
    assert lower_bound(sc) == 4 + 2 + 2  # up, across, down; b starts on her goal
    shut = Grid(3, 1, 10.0, frozenset({(1, 0)}))
    with pytest.raises(ValueError, match=r"vessel 'a': no way over the water from \[0, 0\] to \[2, 0\]"):
        lower_bound(Scenario("s", shut, (Vessel("a", (0, 0), (2, 0)),), AtGoal.STAY))
    assert cost_ratio(12, 2, 8) == 1.25 and cost_ratio(2, 2, 0) is None


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10**6), st.integers(2, 12), st.sampled_from([0.0, 0.15]))
def test_no_solved_plan_costs_less_than_the_bound(seed, vessels, land):
    sc = random_scene(seed, width=12, height=12, vessels=vessels, land=land, at_goal=AtGoal.STAY)
    sol = solve(sc)
    if sol.solved:
        assert sum(len(p) - 1 for p in sol.paths.values()) >= lower_bound(sc)


def test_the_bench_gives_each_plan_of_a_peers_instance_its_cost_over_the_bound(monkeypatch):
    pytest.importorskip("pymapf")
    inst = next(i for i in bench_run.instances(False) if i.name == "room-32-32-4-comcore-1-k10")
    rows = bench_run._measured(inst, ("comcore", "lacam"), {}, 60)
    bound = lower_bound(file_scenario(data_path("room-32-32-4.map"), data_path("room-32-32-4-comcore-1.scen"), 10))
    for r in rows:
        assert r["solved"] and r["cost_ratio"] == (r["path_cells"] - 10) / bound >= 1.0
    # Not where no peer runs: the scaling suite's rows have none.
    scaling = next(i for i in bench_run.instances(True) if i.name == "transit-7-n2-l0")
    assert "cost_ratio" not in bench_run._measured(scaling, ("comcore",), {}, 60)[0]
