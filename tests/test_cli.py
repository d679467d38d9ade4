"""The command end to end: exit codes, files written (or not), one-line errors."""

import json
import os
import subprocess
import sys

import pytest

from comcore.cli import main
from comcore.demo import scenario_path

HEAD_ON = str(scenario_path("paper-head-on"))
CROSSING = str(scenario_path("paper-crossing"))
GEO = str(scenario_path("lake-geo"))


def test_solve_writes_the_solution_file(tmp_path, capsys):
    out = tmp_path / "sol.json"
    assert main(["solve", HEAD_ON, "-o", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["format"] == "comcore.solution/1" and doc["status"] == "solved"
    text = capsys.readouterr().out
    assert "head-on" in text and "Rule 14" in text and "+4 step(s)" in text


def test_solve_several_into_a_folder(tmp_path):
    assert main(["solve", HEAD_ON, CROSSING, "-o", str(tmp_path / "out")]) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["paper-crossing.json", "paper-head-on.json"]


def test_solve_json_prints_the_document(capsys):
    assert main(["solve", CROSSING, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["encounters"][0]["give_way"] == "red" and doc["encounters"][0]["stand_on"] == "blue"


def test_unresolved_exits_1_and_still_writes(tmp_path, capsys):
    sc = tmp_path / "swap.yaml"
    sc.write_text(
        "grid: {width: 5, height: 3}\nvessels:\n"
        "  - {id: a, start: [1, 1], goal: [4, 1], heading: E}\n"
        "  - {id: b, start: [2, 1], goal: [0, 1], heading: W}\n"
    )
    out = tmp_path / "swap.json"
    assert main(["solve", str(sc), "--method", "paper", "-o", str(out)]) == 1
    assert json.loads(out.read_text())["status"] == "unresolved"
    assert "swap" in capsys.readouterr().err


def test_unreachable_goal_exits_1_naming_the_vessel(tmp_path, capsys):
    sc = tmp_path / "island.yaml"
    sc.write_text(
        "grid: {width: 3, height: 3, obstacles: [[0, 1], [1, 0], [1, 1]]}\n"
        "vessels: [{id: castaway, start: [0, 0], goal: [2, 2]}]\n"
    )
    assert main(["solve", str(sc), "-o", str(tmp_path / "x.json")]) == 1
    assert "castaway" in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()


@pytest.mark.parametrize(
    "text",
    [
        "",
        "grid: {width: 3, height: 3}\nvessels: [{id: a, start: [0, 0], goal: [2, 2], colour: red}]\n",
        "grid: {width: -3, height: 3}\nvessels: [{id: a, start: [0, 0], goal: [2, 2]}]\n",
        "grid: {width: 3, height: 3}\nvessels: [{id: a, start: [0, 0], goal: [9, 2]}]\n",
    ],
)
def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, text):
    sc = tmp_path / "bad.yaml"
    sc.write_text(text)
    out = tmp_path / "out"
    assert main(["solve", HEAD_ON, str(sc), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.yaml" in err[0] and "Traceback" not in err[0]
    assert not out.exists()


@pytest.mark.parametrize(
    "command",
    [
        ["solve", HEAD_ON, "-o", "{blocked}/sol.json"],
        ["plot", HEAD_ON, "-o", "{blocked}/fig.png"],
        ["demo", "--out", "{blocked}/demo"],
        ["bench", "--quick", "--no-peers", "-o", "{blocked}/bench"],  # (said at once, before the run)
        ["export", "{solution}", "--format", "geojson", "-o", "{blocked}/missions"],
        ["simulate", HEAD_ON, "-o", "{blocked}/trace.csv"],
    ],
)
def test_an_output_place_that_cannot_be_written_exits_2_with_one_line(tmp_path, capsys, command):
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder")
    solution = tmp_path / "geo.json"
    if "{solution}" in command:
        assert main(["solve", GEO, "-o", str(solution)]) == 0
    args = [a.format(blocked=blocked, solution=solution) for a in command]
    capsys.readouterr()
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"comcore: error: {blocked}: is a file where a folder is needed"]
    assert blocked.read_text() == "not a folder"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"] + (["geo.json"] if "{solution}" in command else [])


def test_missing_file_exits_2(tmp_path, capsys):
    assert main(["solve", str(tmp_path / "nope.yaml")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_check_accepts_a_good_plan_and_names_what_is_wrong(tmp_path, capsys):
    out = tmp_path / "sol.json"
    main(["solve", HEAD_ON, "-o", str(out)])
    assert main(["check", HEAD_ON, str(out)]) == 0
    doc = json.loads(out.read_text())
    doc["paths"] = doc["initial_paths"]  # the phase-1 paths collide
    out.write_text(json.dumps(doc))
    capsys.readouterr()
    assert main(["check", HEAD_ON, str(out)]) == 1
    assert "both in cell [3, 3] at step 3" in capsys.readouterr().out


def test_check_rejects_a_file_that_is_not_a_solution(tmp_path, capsys):
    f = tmp_path / "x.json"
    f.write_text('{"format": "something/else", "paths": {}}')
    assert main(["check", HEAD_ON, str(f)]) == 2
    assert "format" in capsys.readouterr().err


def test_demo_draws_a_png_per_scenario(tmp_path):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert "paper-head-on.png" in pngs and "paper-ten-vessels.png" in pngs
    assert "paper-head-on-before.png" in pngs and "paper-crossing-sim.png" in pngs
    assert (tmp_path / "paper-head-on.gif").read_bytes()[:6] == b"GIF89a"
    assert (tmp_path / "paper-head-on-trace.csv").read_text().startswith("t,vessel,x_m,y_m")
    assert all((tmp_path / p).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)


def test_plot_from_files(tmp_path):
    sol = tmp_path / "s.json"
    main(["solve", CROSSING, "-o", str(sol)])
    fig = tmp_path / "fig.png"
    assert main(["plot", CROSSING, str(sol), "-o", str(fig)]) == 0
    assert fig.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    "name, magic", [("fig.svg", b"<?xml"), ("fig.pdf", b"%PDF-"), ("FIG.PNG", b"\x89PNG"), ("fig.png", b"\x89PNG")]
)
def test_plot_writes_the_format_its_name_asks_for_the_same_each_time(tmp_path, name, magic):
    """A vector figure for a paper: the suffix picks the format; no date or random id in it."""
    sol = tmp_path / "s.json"
    main(["solve", CROSSING, "-o", str(sol)])
    first, second = tmp_path / "a" / name, tmp_path / "b" / name
    for fig in (first, second):
        assert main(["plot", CROSSING, str(sol), "-o", str(fig)]) == 0
    assert first.read_bytes().startswith(magic)
    assert first.read_bytes() == second.read_bytes()
    if name.endswith(".svg"):
        text = first.read_text()
        assert "red gives way" in text and "blue stands on" in text  # (the labels as text)


@pytest.mark.parametrize(
    "args, said",
    [
        (["plot", CROSSING, "-o", "{d}/fig.jpg"], "-o: must name a .png, .svg or .pdf file, not 'fig.jpg'"),
        (["plot", CROSSING, "-o", "{d}/fig"], "-o: must name a .png, .svg or .pdf file, not 'fig'"),
        (["simulate", CROSSING, "--plot", "{d}/run.gif"], "--plot: must name a .png, .svg or .pdf file"),
        (["simulate", CROSSING, "--animate", "{d}/run.png"], "--animate: must name a .gif file, not 'run.png'"),
        (["simulate", CROSSING, "--animate", "{d}/r.gif", "--plot", "{d}/x/../r.gif"], "--plot: must name a .png"),
        (["simulate", CROSSING, "-o", "{d}/r.png", "--plot", "{d}/x/../r.png"], "--plot: names the same file as -o"),
    ],
)
def test_an_output_of_the_wrong_kind_or_named_twice_is_refused_before_any_work(tmp_path, capsys, args, said):
    d = tmp_path / "out"
    assert main([a.format(d=d) for a in args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"comcore: error: {said}")
    assert not d.exists()


def test_a_solution_given_where_the_scenario_goes_is_named_as_such(tmp_path, capsys):
    sol = tmp_path / "s.json"
    assert main(["solve", CROSSING, "-o", str(sol)]) == 0
    capsys.readouterr()
    fig = tmp_path / "fig.png"
    assert main(["plot", str(sol), "-o", str(fig)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"comcore: error: {sol}: format: this is a 'comcore.solution/1' file, not a scenario"]
    assert not fig.exists()


def test_plot_refuses_another_scenario_s_solution_but_draws_an_unresolved_one(tmp_path, capsys):
    ten = str(scenario_path("paper-ten-vessels"))
    sol = tmp_path / "ten.json"
    assert main(["solve", ten, "-o", str(sol)]) == 0
    capsys.readouterr()
    fig = tmp_path / "fig.png"
    assert main(["plot", HEAD_ON, str(sol), "-o", str(fig)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"comcore: error: {sol}: paths: not a plan for paper-head-on: ")
    assert not fig.exists()
    swap = tmp_path / "swap.yaml"  # reciprocal courses in adjacent cells: a swap, which the paper's rules cannot see
    swap.write_text(
        "grid: {width: 7, height: 7}\nvessels:\n  - {id: red, start: [2, 3], goal: [6, 3], heading: E}\n"
        "  - {id: blue, start: [3, 3], goal: [0, 3], heading: W}\n"
    )
    literal = tmp_path / "literal.json"
    assert main(["solve", str(swap), "--method", "paper", "-o", str(literal)]) == 1  # unresolved, written
    assert main(["plot", str(swap), str(literal), "-o", str(fig)]) == 0
    assert fig.read_bytes()[:4] == b"\x89PNG"


def test_console_script_runs_without_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("grid: {width: 3}\n")
    r = subprocess.run(
        [sys.executable, "-m", "comcore.cli", "solve", str(bad)], capture_output=True, text=True, env={**os.environ}
    )
    assert r.returncode == 2
    assert r.stderr.strip() == f"comcore: error: {bad}: grid.height: missing"


def test_explain_prints_each_encounter_in_words(capsys):
    assert main(["solve", CROSSING, "--explain"]) == 0
    out = capsys.readouterr().out
    assert "red, give-way under Rule 15, alters to starboard and passes astern of blue: +2 steps" in out
    assert "blue, stand-on under Rule 17, keeps her course and speed" in out


def test_method_paper_leaves_a_swap_unresolved_and_comcore_solves_it(tmp_path, capsys):
    sc = tmp_path / "swap.yaml"
    sc.write_text(
        "grid: {width: 5, height: 3}\nvessels:\n"
        "  - {id: a, start: [1, 1], goal: [4, 1], heading: E}\n"
        "  - {id: b, start: [2, 1], goal: [0, 1], heading: W}\n"
    )
    assert main(["solve", str(sc), "--method", "paper"]) == 1
    assert main(["solve", str(sc), "-o", str(tmp_path / "s.json")]) == 0
    assert main(["check", str(sc), str(tmp_path / "s.json"), "--colregs"]) == 0
    out = capsys.readouterr().out
    assert "head-on a & b: compliant" in out


def test_check_colregs_flags_a_starboard_to_starboard_pass(tmp_path, capsys):
    sc = tmp_path / "lanes.yaml"
    sc.write_text(
        "grid: {width: 9, height: 5}\nvessels:\n"
        "  - {id: a, start: [0, 3], goal: [8, 3], heading: E}\n"
        "  - {id: b, start: [8, 2], goal: [0, 2], heading: W}\n"
    )
    sol = tmp_path / "lanes.json"
    sol.write_text(
        json.dumps(
            {
                "format": "comcore.solution/1",
                "paths": {"a": [[x, 3] for x in range(9)], "b": [[x, 2] for x in range(8, -1, -1)]},
            }
        )
    )
    assert main(["check", str(sc), str(sol)]) == 0  # valid: no shared cell, no swap
    assert main(["check", str(sc), str(sol), "--colregs"]) == 1
    assert "pass starboard to starboard" in capsys.readouterr().out


def test_check_accepts_reported_holds_only(tmp_path, capsys):
    out = tmp_path / "c.json"
    sc = tmp_path / "c.yaml"
    sc.write_text(
        "grid: {width: 7, height: 7}\nvessels:\n"
        "  - {id: red, start: [0, 3], goal: [3, 3], heading: E}\n"
        "  - {id: blue, start: [3, 0], goal: [3, 6], heading: N}\n"
    )
    assert main(["solve", str(sc), "-o", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["speed_changes"], "the give-way red slows down to pass astern"
    assert main(["check", str(sc), str(out)]) == 0
    doc["speed_changes"] = {}
    out.write_text(json.dumps(doc))
    capsys.readouterr()
    assert main(["check", str(sc), str(out)]) == 1
    assert "holds" in capsys.readouterr().out


def test_simulate_writes_trace_figure_and_animation(tmp_path, capsys):
    import csv

    from PIL import Image

    scenario = str(scenario_path("paper-head-on-one-step"))
    trace, fig, gif = tmp_path / "t.csv", tmp_path / "f.png", tmp_path / "a.gif"
    assert main(["simulate", scenario, "-o", str(trace), "--plot", str(fig), "--animate", str(gif)]) == 0
    rows = list(csv.DictReader(trace.open()))
    assert {"t", "vessel", "x_m", "y_m", "heading_deg", "speed_mps", "mode", "cell"} <= set(rows[0])
    assert {r["vessel"] for r in rows} == {"red", "blue"}
    assert rows[0]["t"] == "0.00" and rows[0]["cell"] in ("2,3", "4,3")
    assert fig.read_bytes()[:4] == b"\x89PNG"
    assert Image.open(gif).n_frames > 10
    assert "closest approach" in capsys.readouterr().out


def test_simulate_json_summary_and_offline(tmp_path, capsys):
    sol = tmp_path / "s.json"
    main(["solve", CROSSING, "-o", str(sol)])
    capsys.readouterr()
    assert main(["simulate", CROSSING, "--solution", str(sol), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["replans"] == 0 and summary["all_arrived"] and summary["min_separation_m"] > 5
    assert set(summary["vessels"]["red"]) >= {"time_s", "phase1_time_s", "distance_m", "phase1_distance_m"}


def _strict_json(text):
    def refuse(name):
        raise ValueError(f"{name} is not JSON")

    return json.loads(text, parse_constant=refuse)


def test_a_lone_vessel_s_simulation_has_no_closest_approach_and_its_json_is_strict(tmp_path, capsys):
    lone = tmp_path / "lone.yaml"
    lone.write_text("grid: {width: 5, height: 5}\nvessels: [{id: a, start: [0, 2], goal: [4, 2], heading: E}]\n")
    assert main(["simulate", str(lone), "--json"]) == 0
    summary = _strict_json(capsys.readouterr().out)
    assert summary["min_separation_m"] is None and summary["min_hull_clearance_m"] is None
    assert summary["min_separation_t"] is None and summary["all_arrived"]
    assert main(["simulate", str(lone)]) == 0
    assert "no closest approach: no two vessels at sea at one time" in capsys.readouterr().out
    assert main(["solve", str(lone), "--json"]) == 0
    _strict_json(capsys.readouterr().out)


@pytest.mark.parametrize(
    "args", [["--dt", "0"], ["--dt", "5"], ["--dt", "1e-9"], ["--dt", "nan"], ["--trigger-cells", "-1"]]
)
def test_simulate_bad_options_exit_2(args, capsys):
    """(``--dt 1e-9`` was a run of 10¹¹ steps: it never ended.)"""
    assert main(["simulate", CROSSING, *args]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_demo_works_without_dask_or_pyarrow(tmp_path):
    code = (
        "import sys\n"
        "for m in ('dask', 'distributed', 'pyarrow'):\n"
        "    sys.modules[m] = None  # as if not installed: importing them fails\n"
        "from comcore.cli import main\n"
        f"sys.exit(main(['demo', '--out', {str(tmp_path)!r}]))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "paper-head-on.png").exists()


def test_a_search_limit_leaves_the_plan_unresolved_with_the_reason(tmp_path, capsys):
    ten = str(scenario_path("paper-ten-vessels"))
    out = tmp_path / "ten.json"
    assert main(["solve", ten, "--max-expansions", "5", "-o", str(out)]) == 1
    assert json.loads(out.read_text())["status"] == "unresolved"
    assert "search limit reached (5 expansions in all)" in capsys.readouterr().err
    assert main(["solve", ten, "--max-expansions", "1000000", "-o", str(out)]) == 0


@pytest.mark.parametrize("bad", ["0", "-3"])
def test_a_search_limit_must_be_positive(tmp_path, capsys, bad):
    out = tmp_path / "x.json"
    assert main(["solve", HEAD_ON, "--max-expansions", bad, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--max-expansions" in err[0] and "positive" in err[0]
    assert not out.exists()


def test_starting_the_cli_imports_no_numpy():
    """The numeric libraries load on the first solve or drawing, not with every command."""
    code = "import sys, comcore.cli; sys.exit('numpy' in sys.modules or 'numba' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
