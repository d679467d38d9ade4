"""The benchmark harness: MovingAI conversion, the peers checked by our validator, the outputs."""

import csv

import pytest

from comcore.bench import run as bench_run
from comcore.bench import timing
from comcore.bench.movingai import data_path, movingai_scenario, read_map, read_scen
from comcore.bench.peers import run_peer
from comcore.model import AtGoal
from comcore.planning.solver import solve

MAP = data_path("random-32-32-10.map")
SCEN = data_path("random-32-32-10-random-1.scen")


def test_movingai_rows_count_from_the_top():
    grid = read_map(data_path("random-32-32-10.map"))
    rows = data_path("random-32-32-10.map").read_text().splitlines()[4:]
    assert grid.width == 32 and grid.height == 32
    for r, row in enumerate(rows):
        for x, ch in enumerate(row):
            assert ((x, 31 - r) in grid.obstacles) == (ch == "@")
    (start, goal), *_ = read_scen(data_path("random-32-32-10-random-1.scen"), grid)
    assert start == (11, 31 - 6) and goal == (7, 31 - 18)  # first row: 11 6 7 18


def test_movingai_first_k_agents_stay_and_solve():
    sc = movingai_scenario("random-32-32-10.map", "random-32-32-10-random-1.scen", 10)
    assert len(sc.vessels) == 10 and sc.at_goal is AtGoal.STAY
    assert all(v.start not in sc.grid.obstacles and v.goal not in sc.grid.obstacles for v in sc.vessels)
    assert solve(sc).solved


def test_the_movingai_suite_runs_every_shipped_map_and_says_which_scenarios_comcore_made():
    full = [i for i in bench_run.instances(False) if i.suite == "movingai"]
    maps = {i.map for i in full}
    shipped = {p.stem for p in data_path("README.md").parent.glob("*.map")}
    assert maps == shipped and len(maps) == 7
    for inst in full:
        made = inst.map not in ("random-32-32-10", "random-32-32-20")  # (the benchmark gave only these two's)
        assert inst.name == f"{inst.map}{'-comcore-1' if made else ''}-k{inst.vessels}"
        assert inst.peers and inst.family == inst.name.rsplit("-k", 1)[0]
    # 10 to 80 agents on every map; on the benchmark's own two files on to 320 (crowds published results run)
    sizes = {m: sorted(i.vessels for i in full if i.map == m) for m in maps}
    for m, ks in sizes.items():
        assert ks == ([10, 20, 40, 80, 160, 320] if m in ("random-32-32-10", "random-32-32-20") else [10, 20, 40, 80])
    assert len(full) == 32
    rooms = next(i for i in full if i.name == "room-32-32-4-comcore-1-k40")
    sc = rooms.make()
    assert len(sc.vessels) == 40 and sc.grid == read_map(data_path("room-32-32-4.map"))
    assert rooms.land == pytest.approx(len(sc.grid.obstacles) / 1024) and rooms.side == 32
    quick = [i.name for i in bench_run.instances(True) if i.suite == "movingai"]
    assert quick == ["random-32-32-10-k10", "random-32-32-10-k20"]


def test_a_peer_plan_is_checked_by_our_validator():
    sc = movingai_scenario("random-32-32-10.map", "random-32-32-10-random-1.scen", 10)
    result = run_peer("lacam", sc, time_limit=30)
    assert result["solved"] and result["conflict_free"]
    # Peers may wait and reverse, a relaxation of our rules: on these ten agents lacam's plan turns back
    # once, which our validator names (the plan is safe all the same).
    assert (
        result["motion_valid"] is False and result["note"].startswith("1 breach(es)") and "reversal" in result["note"]
    )
    shortest = sum(abs(v.start[0] - v.goal[0]) + abs(v.start[1] - v.goal[1]) + 1 for v in sc.vessels)
    assert shortest <= result["path_cells"] < 3 * shortest and "steps_added" not in result
    longest = max(abs(v.start[0] - v.goal[0]) + abs(v.start[1] - v.goal[1]) for v in sc.vessels)
    assert longest <= result["makespan"] < result["path_cells"]


def test_bench_writes_csv_markdown_and_plot(tmp_path, monkeypatch):
    movingai = next(i for i in bench_run.instances(True) if i.suite == "movingai")
    assert movingai.peers  # (the standard instances are run by the peers too)

    def tiny(quick):
        yield bench_run.Instance("scaling", "transit-7-n4", bench_run._transit(1, 7, 4, 0.0), 4, 7, 0.0)
        yield bench_run.Instance("peers", "random-8-n4", bench_run._random_stay(1, 8, 4), 4, 8, 0.0, peers=True)
        yield movingai

    monkeypatch.setattr(bench_run, "instances", tiny)
    rows = bench_run.run_bench(tmp_path, quick=True, time_limit=20, echo=lambda _: None)
    assert {r["solver"] for r in rows} == {"comcore", "comcore-unmended", "lacam", "pibt", "cbs", "wcbs"}
    on_map = {r["solver"]: r for r in rows if r["suite"] == "movingai"}
    assert set(on_map) == {"comcore", "comcore-unmended", "lacam", "pibt", "cbs", "wcbs"}
    assert on_map["lacam"]["solved"] and on_map["lacam"]["conflict_free"]  # (by our validator)
    ours = [r for r in rows if r["solver"] == "comcore"]
    assert all(r["solved"] and r["peak_mb"] > 0 and r["phase1_s"] >= 0 for r in ours)
    from comcore.planning.solver import solve

    alone = solve(bench_run._transit(1, 7, 4, 0.0)())
    assert ours[0]["departures"] == len(alone.departures)
    assert ours[0]["makespan"] == max(len(p) for p in alone.paths.values()) - 1
    table = list(csv.DictReader((tmp_path / "bench.csv").open()))
    assert len(table) == len(rows) and "peak_mb" in table[0] and "departures" in table[0]
    assert all(int(r["makespan"]) > 0 for r in table if r["solved"] == "True")
    md = (tmp_path / "bench.md").read_text()
    assert "relaxed" in md and "| peers | random-8-n4 | lacam |" in md
    import platform

    said = next(line for line in md.splitlines() if line.startswith("Machine: "))  # (what the times were read on)
    assert f"Python {platform.python_version()};" in said and "pymapf 0.9.0" in said
    assert (tmp_path / "bench.png").read_bytes()[:4] == b"\x89PNG"


def _row(suite, solver, vessels, total, **more):
    return {
        "suite": suite,
        "instance": f"{suite}-{vessels}",
        "solver": solver,
        "vessels": vessels,
        "side": 32,
        "land": 0.0,
        "solved": total is not None,
        "total_s": total,
        **more,
    }


def test_the_table_says_when_a_movingai_scenario_is_one_comcore_made():
    from comcore.bench.report import _markdown

    said = "takes its agents from a scenario comcore made for that map"
    benchmarks = [{**_row("movingai", "comcore", 10, 0.001), "instance": "random-32-32-10-k10"}]
    made = [{**_row("movingai", "comcore", 10, 0.001), "instance": "room-32-32-4-comcore-1-k10"}]
    assert said not in _markdown(benchmarks, partial=True)
    assert said in _markdown(benchmarks + made, partial=True)


def test_targets_are_worked_out_from_the_rows():
    rows = [
        _row("peers", "comcore", 100, 0.04),
        _row("peers", "lacam", 100, 0.4),
        _row("paper", "comcore", 2, 0.0004),
        _row("paper", "comcore", 10, 0.002),
        _row(
            "scaling", "comcore", 2, 0.001, phase1_s=0.0006, phase2_s=0.0004, iterations=0, peak_mb=0.1, path_cells=20
        ),
        _row("scaling", "comcore", 10, 0.01, phase1_s=0.004, phase2_s=0.006, iterations=3, peak_mb=1.0, path_cells=400),
    ]
    verdicts = {t.split(":")[0]: v for t, _, v in bench_run.targets(rows)}
    assert verdicts["100 vessels, empty 32×32, random, stay"] == "met"  # 0.04 <= 0.4 / 8
    assert verdicts["phase 2 ≤ phase 1 on sparse traffic (transit, ≤ 10 vessels)"] == "not met"
    assert verdicts["the paper's 7×7 scenes under 1 ms in-process"] == "not met"
    rows[0]["total_s"] = 0.06  # now slower than 1/8 of lacam
    rows[3]["total_s"] = 0.0009
    rows[5]["phase2_s"] = 0.003
    big = {**_row("scaling", "comcore", 1000, None), "side": 256, "note": "stopped at the 60 s limit"}
    rows += [{**_row("open", "comcore", 1000, 4.2), "side": 256}, big]
    verdicts = {t.split(":")[0]: v for t, _, v in bench_run.targets(rows)}
    assert verdicts["100 vessels, empty 32×32, random, stay"] == "not met"
    rows.append(_row("peers", bench_run.UNMENDED, 100, 0.045))  # (the same solve without the mending rounds)
    said = {t.split(":")[0]: (m, v) for t, m, v in bench_run.targets(rows)}["100 vessels, empty 32×32, random, stay"]
    assert said == (
        "comcore 60.0 ms, lacam 400.0 ms: 0.15 × lacam (without the mending rounds, comcore-unmended: 45.0 ms, "
        "0.11 ×, met)",
        "not met",
    )
    rows.pop()
    assert verdicts["1000 vessels on 256×256 open water"] == "met on random traffic, not on transit"
    big.update(solved=True, total_s=4.9)
    verdicts = {t.split(":")[0]: v for t, _, v in bench_run.targets(rows)}
    assert verdicts["1000 vessels on 256×256 open water"] == "met"
    verdicts = {t.split(":")[0]: v for t, _, v in bench_run.targets(rows[:-1])}  # a quick run: no transit row
    assert verdicts["1000 vessels on 256×256 open water"] == "met on random traffic (transit not run)"
    rows[-2]["total_s"] = 5.1
    verdicts = {t.split(":")[0]: v for t, _, v in bench_run.targets(rows)}
    assert verdicts["1000 vessels on 256×256 open water"] == "not met"
    assert verdicts["phase 2 ≤ phase 1 on sparse traffic (transit, ≤ 10 vessels)"] == "met"
    assert verdicts["the paper's 7×7 scenes under 1 ms in-process"] == "met"


def test_the_paper_target_is_judged_on_comcore_and_says_the_literal_method_beside_it():
    rows = [_row("paper", "comcore", 2, 0.0004), {**_row("paper", "comcore", 10, 0.002), "instance": "paper-ten"}]
    literal = [
        _row("paper", bench_run.LITERAL, 2, 0.0001),
        {**_row("paper", bench_run.LITERAL, 10, 0.0006), "instance": "paper-ten"},
    ]
    said = {t: (m, v) for t, m, v in bench_run.targets(rows + literal)}["the paper's 7×7 scenes under 1 ms in-process"]
    assert said == (
        "1 of 2 under 1 ms; slowest paper-ten 2.0 ms (the paper's literal method, comcore-paper: 2 of 2 under 1 ms; "
        "slowest paper-ten 0.6 ms)",
        "not met",  # (judged on comcore: the literal method's figures are said, not counted)
    )
    literal[1].update(solved=False, total_s=None)  # the literal method stopped by a gap of SPEC §3
    rows[1]["total_s"] = 0.0009
    said = {t: (m, v) for t, m, v in bench_run.targets(rows + literal)}["the paper's 7×7 scenes under 1 ms in-process"]
    assert said == (
        "2 of 2 under 1 ms; slowest paper-ten 0.9 ms (the paper's literal method, comcore-paper: 1 of 2 under 1 ms; "
        "slowest paper-ten not solved)",
        "met",
    )


@pytest.mark.parametrize(
    ("peaks", "verdict"),
    [
        ({}, "not measured (too few large instances)"),  # only the two small instances
        ({10_000: 3.0, 40_000: 11.0, 160_000: 40.0}, "met"),  # linear, and a constant
        ({10_000: 3.0, 40_000: 8.0, 160_000: 20.0}, "met"),  # sublinear
        ({10_000: 3.0, 40_000: 20.0, 160_000: 300.0}, "not met"),  # quadratic in the cells
        ({10_000: 3.0, 12_000: 3.5, 14_000: 4.0}, "not measured (too few large instances)"),  # no range
    ],
)
def test_the_memory_target_is_the_growth_of_the_peak_with_the_path_cells(peaks, verdict):
    rows = [
        _row("scaling", "comcore", 2, 0.001, phase1_s=0.0006, phase2_s=0.0004, peak_mb=0.1, path_cells=20),
        _row("scaling", "comcore", 10, 0.01, phase1_s=0.004, phase2_s=0.006, peak_mb=1.0, path_cells=400),
        _row("scaling", "comcore", 1000, None, note="stopped at the 60 s limit"),
    ]
    rows += [_row("open", "comcore", 100, 0.1, peak_mb=mb, path_cells=cells) for cells, mb in peaks.items()]
    found = {t: (said, v) for t, said, v in bench_run.targets(rows)}
    said, v = found["memory linear in the total length of the paths"]
    assert v == verdict
    assert "1 not traced" in said and f"over {len(peaks) + 2} instances" in said


@pytest.mark.parametrize(
    ("durations", "runs", "best"),
    [
        ([0.125] * 30, 8, 0.125),  # short: repeated within a second in all
        ([0.01] * 30, 20, 0.01),  # at most 20 runs
        ([4.0, 3.5, 3.8, 1.0], 3, 3.5),  # longer: up to 3 runs within 15 s
        ([7.0, 6.0, 1.0], 2, 6.0),  # a third would not fit in 15 s
        ([16.0, 1.0], 1, 16.0),  # too long to repeat
    ],
)
def test_timings_are_the_best_of_a_few_runs(monkeypatch, durations, runs, best):
    now = [0.0]
    calls = []

    def perf_counter():
        return now[0]

    def run():
        now[0] += durations[len(calls)]
        calls.append(1)
        return len(calls)

    monkeypatch.setattr(timing, "_clock", perf_counter)
    took, out = timing.best_of(run)
    assert len(calls) == runs and took == pytest.approx(best)
    assert durations[out - 1] == pytest.approx(best)  # the result of the best run is kept


def test_a_failed_run_is_not_repeated_nor_kept(monkeypatch):
    results = iter([None, "plan", "plan"])
    took, out = timing.best_of(lambda: next(results), ok=lambda r: r is not None)
    assert out is None  # the first run failed: reported as it is, not retried into a success


def test_comcore_and_the_peers_are_timed_in_turn_and_each_ones_best_round_kept(monkeypatch):
    """The machine's speed drifts: a ratio of two solvers is read off rounds timed in turn."""
    calls = []
    times = {"comcore": [0.3, 0.1, 0.2, 0.4], "comcore-unmended": [0.2, 0.3, 0.1], "lacam": [2.0, 1.5, 3.0]}
    times |= {"pibt": [9.0], "cbs": [None]}

    def fake(target, args, limit):
        name = args[1] if target is bench_run._ours else args[0]
        k = sum(1 for c in calls if c == name)
        calls.append(name)
        t = times[name][k]
        return {"solved": t is not None, "total_s": t, "round": k}

    monkeypatch.setattr(bench_run, "_in_child", fake)
    inst = bench_run.Instance("peers", "random-8-n4", bench_run._random_stay(1, 8, 4), 4, 8, 0.0, peers=True)
    sc = inst.make()
    best = bench_run._in_turns(inst, sc, ("comcore", "comcore-unmended", "lacam", "pibt", "cbs"), 60)
    assert calls[:5] == ["comcore", "comcore-unmended", "lacam", "pibt", "cbs"]
    assert calls[5:8] == ["comcore", "comcore-unmended", "lacam"]
    assert best["comcore-unmended"]["total_s"] == 0.1
    assert calls.count("pibt") == 1  # over ROUND_AGAIN_S: not timed again
    assert calls.count("cbs") == 1  # failed: not run again
    assert best["comcore"]["total_s"] == 0.1 and best["lacam"]["total_s"] == 1.5
    assert not best["cbs"]["solved"] and list(best) == ["comcore", "comcore-unmended", "lacam", "pibt", "cbs"]
    one = bench_run._in_turns(inst, sc, ("comcore",), 60)  # no peers: one round
    assert one["comcore"]["round"] == 3


def test_the_time_limit_is_the_solvers_alone_not_the_making_of_the_scene():
    """A scene slow to make (1000 random vessels on 256 × 256: 30–90 s) is made before the child is
    forked: a solve well within the limit is not stopped by it (real forked children)."""
    import time

    make = bench_run._random_stay(1, 8, 4)

    def slow_make():
        time.sleep(1.5)
        return make()

    inst = bench_run.Instance("scaling", "slow-to-make", slow_make, 4, 8, 0.0)
    (result,) = bench_run._measured(inst, ("comcore",), {}, 1.0)
    assert result["solved"] and result["total_s"] < 1.0


def test_a_run_of_some_suites_or_instances_runs_those_and_says_its_targets_are_partial(tmp_path, monkeypatch):
    quick = [i.name for i in bench_run.instances(True)]
    assert [i.name for i in bench_run.chosen(True)] == quick
    paper = [i.name for i in bench_run.chosen(True, ("paper",))]
    assert paper and paper == [n for n in quick if n.startswith("paper-")]
    both = bench_run.chosen(False, ("paper", "peers"), ("random-32-n100-stay", "paper-crossing"))
    assert [i.name for i in both] == ["paper-crossing", "random-32-n100-stay"]  # (in the run's order)
    with pytest.raises(ValueError, match="--suite: no suite 'papers'"):
        bench_run.chosen(True, ("papers",))
    with pytest.raises(ValueError, match="no instance 'random-32-n100-stay' in the paper suite of a quick run"):
        bench_run.chosen(True, ("paper",), ("random-32-n100-stay",))
    # A shell pattern names every instance it matches, whole: a map's four fleets, or two maps' largest.
    rooms = [i.name for i in bench_run.chosen(False, (), ("room-*",))]
    assert rooms == [f"room-32-32-4-comcore-1-k{k}" for k in (10, 20, 40, 80)]
    largest = [i.name for i in bench_run.chosen(False, ("movingai",), ("random-32-32-*-k80", "den312d-*-k80"))]
    assert largest == ["random-32-32-10-k80", "random-32-32-20-k80", "den312d-comcore-1-k80"]
    assert [i.name for i in bench_run.chosen(True, (), ("paper-*-one-step",))] == [
        "paper-head-on-one-step",
        "paper-crossing-one-step",
    ]
    with pytest.raises(ValueError, match=r"no instance 'room-\*' in a quick run \(--list names them\)"):
        bench_run.chosen(True, (), ("room-*",))
    with pytest.raises(ValueError, match="no instance 'Room-\\*'"):  # (case-sensitive, as the names are)
        bench_run.chosen(False, (), ("Room-*",))

    def tiny(quick):
        yield bench_run.Instance("scaling", "transit-7-n4", bench_run._transit(1, 7, 4, 0.0), 4, 7, 0.0)
        yield bench_run.Instance("paper", "paper-crossing", bench_run._paper("paper-crossing"), 2, 7, 0.0)

    monkeypatch.setattr(bench_run, "instances", tiny)
    rows = bench_run.run_bench(tmp_path, suites=("paper",), time_limit=20, echo=lambda _: None)
    # (the paper's scenes: comcore, and the paper's literal method beside it)
    assert [(r["instance"], r["solver"]) for r in rows] == [
        ("paper-crossing", "comcore"),
        ("paper-crossing", "comcore-paper"),
    ]
    literal = rows[1]
    assert literal["solved"] and literal["departures"] is None and literal["iterations"] == 1
    md = (tmp_path / "bench.md").read_text()
    assert "A partial run" in md and "on this partial run's instances only |" in md
    whole = bench_run.run_bench(tmp_path / "all", time_limit=20, echo=lambda _: None)
    assert len(whole) == 3 and "partial" not in (tmp_path / "all" / "bench.md").read_text()


def test_a_run_none_of_whose_instances_reaches_a_target_says_so_instead_of_an_empty_table(tmp_path, monkeypatch):
    movingai = next(i for i in bench_run.instances(True) if i.suite == "movingai")
    monkeypatch.setattr(bench_run, "instances", lambda quick: iter([movingai]))
    said = []
    rows = bench_run.run_bench(tmp_path, peers=False, time_limit=20, echo=said.append)
    assert [r["solver"] for r in rows] == ["comcore", "comcore-unmended"] and rows[0]["solved"]
    assert bench_run.targets(rows) == []
    md = (tmp_path / "bench.md").read_text()
    assert bench_run.NO_TARGETS in md and "| target | measured |" not in md
    assert (
        said[-1]
        == "targets: none of the targets can be worked out from this run's instances (`comcore bench` runs them all)."
    )


@pytest.mark.parametrize(
    "args, said",
    [
        (
            ["--suite", "nope"],
            "comcore: error: --suite: no suite 'nope' (the suites: scaling, open, paper, peers, movingai)",
        ),
        (
            ["--quick", "--instance", "transit-256-n1000-l0"],
            "comcore: error: --instance: no instance 'transit-256-n1000-l0' in a quick run (--list names them)",
        ),
        # (a user's MovingAI files: comcore.bench.given)
        (["--agents", "3"], "comcore: error: --agents: sizes the fleets of --movingai files: give those too"),
        (
            ["--quick", "--movingai", str(MAP), str(SCEN)],
            "comcore: error: --movingai: runs the files given alone: not with --suite, --instance or --quick",
        ),
        (["--movingai", "nope.map", str(SCEN)], "comcore: error: nope.map: no such file"),
        (
            ["--movingai", str(MAP)],
            "comcore: error: --movingai: give a map file, then one or more of its scenario files",
        ),
        (
            ["--movingai", str(MAP), str(MAP)],
            f"comcore: error: {MAP}: line 1: expected 'version 1' (a MovingAI scenario)",
        ),
    ],
)
def test_bad_bench_arguments_exit_2_with_one_line_and_write_nothing(tmp_path, capsys, args, said):
    from comcore.cli import main

    out = tmp_path / "bench"
    assert main(["bench", *args, "-o", str(out)]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [said]
    assert not out.exists()


def test_the_machine_is_said_with_its_processor_from_cpuinfo_or_platform(tmp_path):
    from comcore.bench.machine import processor

    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13\n\nprocessor\t: 1\n")
    assert processor(info) == "AMD EPYC 7B13"
    info.write_text("processor\t: 0\nmodel name\t: \n")  # (named nothing: platform's answer instead)
    import platform

    fallback = platform.processor() or platform.machine() or "unknown processor"
    assert processor(info) == fallback and processor(tmp_path / "none") == fallback


def test_the_progress_lines_keep_one_column_for_the_solver_however_long_the_names(tmp_path, monkeypatch):
    long_name = "transit-7-n2-with-a-name-longer-than-the-column-was"

    def two(quick):
        yield bench_run.Instance("scaling", "transit-7-n2", bench_run._transit(1, 7, 2, 0.0), 2, 7, 0.0)
        yield bench_run.Instance("scaling", long_name, bench_run._transit(2, 7, 2, 0.0), 2, 7, 0.0)

    monkeypatch.setattr(bench_run, "instances", two)
    said: list[str] = []
    rows = bench_run.run_bench(tmp_path, peers=False, time_limit=20, echo=said.append)
    lines = [s for s in said if s.startswith("  scaling ")]
    assert len(lines) == len(rows) == 2
    # (each line: the suite, the name, then the solver at the same column, past the longest name)
    columns = {line.index(" comcore ") for line in lines}
    assert len(columns) == 1 and columns.pop() > lines[1].index(long_name) + len(long_name) - 1
