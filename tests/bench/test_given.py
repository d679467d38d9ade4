"""``comcore bench --movingai MAP SCEN``: a user's MovingAI files, read, checked and run as the benchmark does."""

import csv

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from comcore.bench.given import by_map, given_instances, parse_agents, side_by_side
from comcore.bench.movingai import data_path, file_scenario
from comcore.cli import main
from comcore.errors import InputError
from comcore.planning import compiled

MAP = data_path("random-32-32-10.map")
SCEN = data_path("random-32-32-10-random-1.scen")
SMALL_MAP = "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n"


def _scen(tmp_path, name, *rows, header="version 1", map_name="small.map"):
    """A scenario file of ``rows`` (start column, start row, goal column, goal row) on a 3 × 2 map."""
    lines = [header] + [f"0\t{map_name}\t3\t2\t{sx}\t{sy}\t{gx}\t{gy}\t1" for sx, sy, gx, gy in rows]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def _reversed_copy(tmp_path):
    """A second scenario file on the shipped map: the shipped one's agents in the reverse order."""
    lines = SCEN.read_text().splitlines()
    path = tmp_path / "random-32-32-10-mine-2.scen"
    path.write_text("\n".join([lines[0], *reversed(lines[1:])]) + "\n")
    return path


@pytest.mark.parametrize(
    "map_text, rows, said",
    [
        (
            "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n",
            [(0, 0, 2, 0)],
            "small.map: line 6: 'x' is not a MovingAI terrain",
        ),
        ("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", [(0, 0, 2, 0)], "small.map: line 6: 2 cells, not the 3"),
        ("type octile\nheight two\nwidth 3\nmap\n", [(0, 0, 2, 0)], "small.map: height: must be a whole number"),
        ("height 2\nwidth 3\nmap\n...\n...\n", [(0, 0, 2, 0)], "small.map: line 1: expected 'type'"),
        (SMALL_MAP, [(0, 0, 2, 0), (1, 1, 2, 1)], "s.scen: line 3: start (column 1, row 1) is a blocked cell"),
        (SMALL_MAP, [(0, 0, 5, 0)], "s.scen: line 2: goal (column 5, row 0) is off the 3x2 map"),
        (SMALL_MAP, [(0, 0, 2, 0), (0, 0, 2, 1)], "s.scen: line 3: starts where line 2 does"),
    ],
)
def test_a_broken_map_or_scenario_file_is_refused_naming_the_file_and_line(tmp_path, map_text, rows, said):
    (tmp_path / "small.map").write_text(map_text)
    scen = _scen(tmp_path, "s.scen", *rows)
    with pytest.raises(InputError) as caught:
        file_scenario(tmp_path / "small.map", scen, len(rows))
    assert str(caught.value).startswith(str(tmp_path / said.split(":")[0])) and said.split(": ", 1)[1] in str(
        caught.value
    )


def test_a_scenario_line_must_be_whole_and_for_the_map_given(tmp_path):
    (tmp_path / "small.map").write_text(SMALL_MAP)
    bad = {
        "other.scen": ("line 2: is for map 'other.map', not 'small.map'", "0\tother.map\t3\t2\t0\t0\t2\t0\t1"),
        "size.scen": ("line 2: is for a 4x2 map, not the 3x2 one given", "0\tsmall.map\t4\t2\t0\t0\t2\t0\t1"),
        "nan.scen": ("line 2: start y must be a whole number from 0, not 'x'", "0\tsmall.map\t3\t2\t0\tx\t2\t0\t1"),
        "few.scen": ("line 2: 7 fields, not 9", "0\tsmall.map\t3\t2\t0\t0\t2"),
    }
    for name, (said, line) in bad.items():
        (tmp_path / name).write_text(f"version 1\n{line}\n")
        with pytest.raises(InputError, match=said):
            file_scenario(tmp_path / "small.map", tmp_path / name, 1)
    (tmp_path / "nov.scen").write_text("hello\n")
    with pytest.raises(InputError, match="line 1: expected 'version 1'"):
        file_scenario(tmp_path / "small.map", tmp_path / "nov.scen", 1)


def test_the_first_k_agents_of_a_file_are_the_instance_rows_counted_from_the_top():
    sc = file_scenario(MAP, SCEN, 7, name="mine")
    first = SCEN.read_text().splitlines()[1].split("\t")  # 11 6 7 18
    assert sc.name == "mine" and len(sc.vessels) == 7 and sc.at_goal.value == "stay"
    assert sc.vessels[0].start == (int(first[4]), 31 - int(first[5])) and sc.vessels[0].goal == (
        int(first[6]),
        31 - int(first[7]),
    )
    assert all(v.heading is None for v in sc.vessels)


def test_the_instances_of_the_files_given_are_their_families_in_increasing_k(tmp_path):
    mine = _reversed_copy(tmp_path)
    found, left_out = given_instances([(str(MAP), str(SCEN)), (str(MAP), str(mine))], parse_agents("20,5,500,5"))
    assert [i.name for i in found] == [
        "random-32-32-10-random-1-k5",
        "random-32-32-10-random-1-k20",
        "random-32-32-10-mine-2-k5",
        "random-32-32-10-mine-2-k20",
    ]
    assert {i.map for i in found} == {"random-32-32-10"} and all(i.peers and i.suite == "movingai" for i in found)
    assert left_out == [f"{SCEN}: 461 agents, so k 500 left out", f"{mine}: 461 agents, so k 500 left out"]
    assert [len(i.make().vessels) for i in found] == [5, 20, 5, 20]
    with pytest.raises(InputError, match="makes the instances of .* again"):
        given_instances([(str(MAP), str(SCEN)), (str(MAP), str(SCEN))], (5,))
    with pytest.raises(InputError, match="461 agents, fewer than the fewest asked for"):
        given_instances([(str(MAP), str(SCEN))], (600,))


@pytest.mark.parametrize("text", ["x", "0", "5,,10", "10001", "-3"])
def test_agents_must_be_whole_numbers(text):
    with pytest.raises(InputError, match="--agents: must be whole numbers"):
        parse_agents(text)


def test_the_files_given_are_run_by_comcore_and_the_peers_and_tabled_by_map(tmp_path, capsys):
    mine = _reversed_copy(tmp_path)
    out = tmp_path / "bench"
    args = ["bench", "--movingai", str(MAP), str(SCEN), str(mine), "--agents", "5"]  # (a map, then its files)
    assert main([*args, "--time-limit", "20", "-o", str(out)]) == 0
    rows = list(csv.DictReader((out / "bench.csv").open()))
    assert {(r["instance"], r["solver"]) for r in rows} == {
        (f"random-32-32-10-{f}-k5", s)
        for f in ("random-1", "mine-2")
        for s in ("comcore", "comcore-unmended", "lacam", "pibt", "cbs", "wcbs")
    }
    assert all(r["solved"] == "True" and r["conflict_free"] == "True" for r in rows)  # (the peers by our validator)
    assert all(abs(float(r["land"]) - 0.0996) < 1e-3 for r in rows)  # (the map's share of blocked cells)
    md = (out / "bench.md").read_text()
    assert "## MovingAI, by map and fleet size" in md
    table = md.split("## MovingAI, by map and fleet size")[1]
    assert "| random-32-32-10 | 5 | comcore | 2 of 2 | 100.0 % [34.2, 100.0] |" in table
    assert table.index("| comcore |") < table.index("| lacam |")  # (the run's order: comcore first)
    assert (out / "bench.png").stat().st_size > 10_000
    assert "none of the targets can be worked out" in capsys.readouterr().out


def test_a_solver_that_fails_a_family_at_some_k_is_not_run_at_the_larger(tmp_path):
    (tmp_path / "small.map").write_text(SMALL_MAP)
    # Under stay the second agent's goal is the first one's: from k = 2 on, no plan can exist.
    scen = _scen(tmp_path, "small-shared.scen", (0, 0, 2, 0), (0, 1, 2, 0), (2, 1, 1, 0))
    out = tmp_path / "bench"
    args = ["bench", "--movingai", str(tmp_path / "small.map"), str(scen), "--agents", "1,2,3", "--no-peers"]
    assert main([*args, "--time-limit", "20", "-o", str(out)]) == 0
    rows = {(r["vessels"], r["solver"]): r for r in csv.DictReader((out / "bench.csv").open())}
    assert rows["1", "comcore"]["solved"] == "True"
    assert rows["2", "comcore"]["solved"] == "False" and "only one can be there" in rows["2", "comcore"]["note"]
    assert rows["3", "comcore"]["solved"] == "False" and rows["3", "comcore"]["total_s"] == ""
    assert rows["3", "comcore"]["note"] == "not run: failed at k=2 on this map and scenario"
    assert rows["3", "comcore-unmended"]["note"] == "not run: failed at k=2 on this map and scenario"


def test_by_map_counts_what_each_solver_solved_and_its_median_time():
    def row(family, solver, solved, t):
        return {"suite": "movingai", "instance": f"{family}-k10", "map": "m", "vessels": 10, "solver": solver,
                "solved": solved, "total_s": t}  # fmt: skip

    lines = by_map(
        [row("m-a", "comcore", True, 0.001), row("m-b", "comcore", True, 0.003), row("m-c", "comcore", False, None)]
    )
    assert lines[2:] == ["| m | 10 | comcore | 2 of 3 | 66.7 % [20.8, 93.9] | 2.0 ms | 3.0 ms |"]
    assert by_map([{"suite": "peers", "instance": "x", "vessels": 1, "solver": "comcore"}]) == []


def test_list_names_the_instances_of_a_run_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "bench"
    assert main(["bench", "--quick", "--list", "-o", str(out)]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert any(line.split()[:2] == ["peers", "random-32-n100-stay"] for line in listed)
    assert any("map random-32-32-10, 10% land  + peers" in line for line in listed)
    assert main(["bench", "--movingai", str(MAP), str(SCEN), "--agents", "3,4", "--list", "-o", str(out)]) == 0
    assert [line.split()[1] for line in capsys.readouterr().out.splitlines()] == [
        "random-32-32-10-random-1-k3",
        "random-32-32-10-random-1-k4",
    ]
    assert not out.exists()


def test_a_map_wider_than_high_is_read_row_by_row_from_the_top_and_solved_by_comcore_and_a_peer(tmp_path):
    from comcore.bench.peers import run_peer
    from comcore.planning.solver import solve

    (tmp_path / "wide.map").write_text("type octile\nheight 3\nwidth 7\nmap\n.......\n.TT.@@.\n.......\n")
    lines = ["version 1", "0\twide.map\t7\t3\t0\t0\t6\t2\t8", "0\twide.map\t7\t3\t6\t0\t0\t2\t8"]
    (tmp_path / "wide.scen").write_text("\n".join(lines) + "\n")
    sc = file_scenario(tmp_path / "wide.map", tmp_path / "wide.scen", 2)
    assert (sc.grid.width, sc.grid.height) == (7, 3)
    assert sc.grid.obstacles == {(1, 1), (2, 1), (4, 1), (5, 1)}  # (row 1 from the top of 3 is y = 1)
    assert [(v.start, v.goal) for v in sc.vessels] == [((0, 2), (6, 0)), ((6, 2), (0, 0))]  # (row 0: y = 2, the top)
    assert solve(sc).solved
    peer = run_peer("lacam", sc, time_limit=20)
    assert peer["solved"] and peer["conflict_free"]


def test_a_scenario_file_with_spaces_for_tabs_and_windows_line_ends_reads_the_same(tmp_path):
    (tmp_path / "small.map").write_text(SMALL_MAP)
    tabs = _scen(tmp_path, "tabs.scen", (0, 0, 2, 0), (2, 1, 0, 1))
    spaces = tmp_path / "spaces.scen"
    spaces.write_bytes(tabs.read_bytes().replace(b"\t", b"   ").replace(b"\n", b"\r\n"))
    a, b = (file_scenario(tmp_path / "small.map", p, 2) for p in (tabs, spaces))
    assert (
        [(v.start, v.goal) for v in a.vessels]
        == [(v.start, v.goal) for v in b.vessels]
        == [
            ((0, 1), (2, 1)),
            ((2, 0), (0, 0)),
        ]
    )


def test_a_run_interrupted_by_ctrl_c_keeps_what_it_measured_and_exits_130_with_one_line(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "bench"
    agents = ",".join(str(k) for k in range(5, 85, 5))  # (16 instances: a run of about half a minute)
    cmd = [sys.executable, "-m", "comcore", "bench", "--movingai", str(MAP), str(SCEN), "--agents", agents]
    child = subprocess.Popen(
        [*cmd, "--no-peers", "-o", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        start_new_session=True,  # (its own process group, as a terminal's job: Ctrl-C reaches its children too)
    )
    seen = []
    try:
        for line in child.stdout:
            seen.append(line)
            if line.startswith("  movingai"):  # (the first instance measured)
                break
        time.sleep(0.5)  # (the next one's child mid-solve: it must not print a traceback of its own)
        os.killpg(child.pid, signal.SIGINT)
        rest, err = child.communicate(timeout=120)
    finally:
        child.kill()
    assert child.returncode == 130, (seen, rest, err)
    assert err.strip().splitlines() == [
        f"comcore: bench interrupted; the instances finished are in {out}/bench.csv, bench.md and bench.png"
        " (--resume runs the rest)"
    ]
    rows = list(csv.DictReader((out / "bench.csv").open()))
    assert 2 <= len(rows) < 32 and len(rows) % 2 == 0  # (whole instances only: comcore and comcore-unmended)
    assert rows[0]["instance"] == "random-32-32-10-random-1-k5" and rows[0]["solved"] == "True"
    assert f"**Interrupted** after {len(rows) // 2} of 16 instances" in (out / "bench.md").read_text()
    assert (out / "bench.png").exists()


def test_a_run_resumed_keeps_the_instances_its_folder_holds_and_runs_the_rest(tmp_path, capsys):
    out = tmp_path / "bench"
    files = ["bench", "--movingai", str(MAP), str(SCEN), "--no-peers", "-o", str(out)]
    assert main([*files, "--agents", "5"]) == 0
    first = (out / "bench.csv").read_text().splitlines()
    capsys.readouterr()
    assert main([*files, "--agents", "5,10", "--resume"]) == 0
    said = capsys.readouterr().out
    assert f"resuming {out / 'bench.csv'}: 1 of 2 instances there already, not run again" in said
    again = (out / "bench.csv").read_text().splitlines()
    assert again[: len(first)] == first  # (the kept rows as they were: the same times)
    assert [line.split(",")[1] for line in again[len(first) :]] == ["random-32-32-10-random-1-k10"] * 2
    assert "Resumed (`--resume`): the rows of 1 instance come from an earlier sitting" in (out / "bench.md").read_text()
    assert main([*files, "--agents", "5,10", "--resume"]) == 0  # (nothing left to run: the same file)
    assert (out / "bench.csv").read_text().splitlines() == again
    assert "the rows of 2 instances come from an earlier sitting" in (out / "bench.md").read_text()


def test_a_run_resumed_without_the_peers_keeps_their_rows(tmp_path):
    out = tmp_path / "bench"
    files = ["bench", "--movingai", str(MAP), str(SCEN), "--agents", "5", "-o", str(out)]
    assert main(files) == 0
    first = (out / "bench.csv").read_text()
    assert main([*files, "--no-peers", "--resume"]) == 0
    assert (out / "bench.csv").read_text() == first  # (lacam's rows and the rest still there)
    assert ",lacam," in first


def test_a_resumed_run_knows_the_failures_of_the_rows_it_kept(tmp_path):
    (tmp_path / "small.map").write_text(SMALL_MAP)
    scen = _scen(tmp_path, "small-shared.scen", (0, 0, 2, 0), (0, 1, 2, 0), (2, 1, 1, 0))
    out = tmp_path / "bench"
    files = ["bench", "--movingai", str(tmp_path / "small.map"), str(scen), "--no-peers", "-o", str(out)]
    assert main([*files, "--agents", "1,2"]) == 0
    assert main([*files, "--agents", "1,2,3", "--resume"]) == 0
    rows = {(r["vessels"], r["solver"]): r for r in csv.DictReader((out / "bench.csv").open())}
    assert rows["2", "comcore"]["solved"] == "False"  # (kept from the first run)
    assert rows["3", "comcore"]["note"] == "not run: failed at k=2 on this map and scenario"


def test_resuming_into_another_runs_folder_or_a_foreign_csv_exits_2_and_changes_nothing(tmp_path, capsys):
    out = tmp_path / "bench"
    files = ["bench", "--movingai", str(MAP), str(SCEN), "--no-peers", "-o", str(out), "--resume"]
    assert main([*files, "--agents", "5"]) == 0  # (no file yet: a run from the start)
    before = (out / "bench.csv").read_text()
    capsys.readouterr()
    assert main([*files, "--agents", "10"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        f"comcore: error: {out / 'bench.csv'}: holds instances this run does not have"
        " (e.g. random-32-32-10-random-1-k5): resume with the run's own arguments"
    ]
    assert (out / "bench.csv").read_text() == before
    (out / "bench.csv").write_text("a,b\n1,2\n")
    assert main([*files, "--agents", "5"]) == 2
    assert "its columns are not this comcore bench's" in capsys.readouterr().err
    (out / "bench.csv").write_text(before.replace(",True,", ",yes,", 1))
    assert main([*files, "--agents", "5"]) == 2
    assert "line 2: solved 'yes' cannot be read back" in capsys.readouterr().err


@pytest.mark.skipif(not compiled.ENABLED, reason="the warm-up is of the compiled loops")
def test_a_run_interrupted_while_it_warms_up_says_no_instance_was_run(tmp_path):
    import os
    import signal
    import subprocess
    import sys

    out = tmp_path / "bench"
    child = subprocess.Popen(
        [sys.executable, "-m", "comcore", "bench", "--movingai", str(MAP), str(SCEN), "--agents", "5", "-o", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        start_new_session=True,
    )
    try:
        for line in child.stdout:
            if line.startswith("warming the compiled loops"):
                break
        os.killpg(child.pid, signal.SIGINT)
        _, err = child.communicate(timeout=120)
    finally:
        child.kill()
    assert child.returncode == 130
    assert err.strip().splitlines() == ["comcore: bench interrupted; no instance had been run"]
    assert not (out / "bench.csv").exists()


def test_the_movingai_panel_draws_each_map_up_to_four_and_the_median_over_all_past_that():
    from comcore.bench.plot import movingai_series

    def rows(maps, unsolved=()):
        return [
            {"suite": "movingai", "instance": f"{m}-s{f}-k{k}", "map": m, "vessels": k, "solver": "comcore",
             "solved": (m, f, k) not in unsolved, "total_s": None if (m, f, k) in unsolved else 0.001 * (1 + f) * k}
            for m in maps for f in range(3) for k in (10, 20)
        ]  # fmt: skip

    two = movingai_series(rows(["a", "b"]))
    assert set(two) == {("a", "comcore"), ("b", "comcore")}
    assert two["a", "comcore"] == [(10, 0.02), (20, 0.04)]  # (the median of the three files' times)
    six = movingai_series(rows([f"m{n}" for n in range(6)]))
    assert list(six) == [("all 6 maps", "comcore")] and six["all 6 maps", "comcore"] == [(10, 0.02), (20, 0.04)]
    # A k run on fewer maps (the built-in suite's crowds, on two of its seven) says on how many.
    crowds = [{**r, "vessels": 40} for r in rows(["m0", "m1"]) if r["vessels"] == 20]
    seven = movingai_series(rows([f"m{n}" for n in range(7)]) + crowds)
    assert list(seven) == [("all 7 maps (k = 40: 2)", "comcore")]
    assert seven["all 7 maps (k = 40: 2)", "comcore"] == [(10, 0.02), (20, 0.04), (40, 0.04)]
    # A file not solved counts as slower than any: one of three moves the median up (to the slower
    # of the two solved), two of three leave no point at that k (not the median of the one solved).
    one = movingai_series(rows(["a"], unsolved={("a", 0, 20)}))
    assert one["a", "comcore"] == [(10, 0.02), (20, 0.06)]
    most = movingai_series(rows(["a"], unsolved={("a", 0, 20), ("a", 1, 20)}))
    assert most["a", "comcore"] == [(10, 0.02)]
    assert movingai_series(rows(["a"], unsolved={("a", f, k) for f in range(3) for k in (10, 20)})) == {}


@st.composite
def _movingai_files(draw):
    """A map (rows from the top) and agents on its open cells, as (column, row from the top) pairs."""
    width, height = draw(st.integers(1, 12)), draw(st.integers(1, 12))
    rows = [
        "".join(draw(st.sampled_from(".@TGS")) if draw(st.booleans()) else "." for _ in range(width))
        for _ in range(height)
    ]
    open_cells = [(x, r) for r in range(height) for x in range(width) if rows[r][x] in ".GS"]
    assume(open_cells)
    starts = draw(st.lists(st.sampled_from(open_cells), min_size=1, max_size=6, unique=True))
    goals = draw(st.lists(st.sampled_from(open_cells), min_size=len(starts), max_size=len(starts)))
    return width, height, rows, list(zip(starts, goals, strict=True))


@given(_movingai_files())
@settings(max_examples=60, deadline=None)
def test_a_movingai_map_and_scenario_read_back_north_up_whatever_their_size(tmp_path_factory, files):
    """The rows of both files count from the top; comcore's y grows north: row r is y = height - 1 - r."""
    width, height, rows, agents = files
    folder = tmp_path_factory.mktemp("movingai")
    (folder / "m.map").write_text(f"type octile\nheight {height}\nwidth {width}\nmap\n" + "\n".join(rows) + "\n")
    lines = [f"0\tm.map\t{width}\t{height}\t{sx}\t{sy}\t{gx}\t{gy}\t1" for (sx, sy), (gx, gy) in agents]
    (folder / "m.scen").write_text("version 1\n" + "\n".join(lines) + "\n")
    sc = file_scenario(folder / "m.map", folder / "m.scen", len(agents))
    assert (sc.grid.width, sc.grid.height) == (width, height)
    assert sc.grid.obstacles == {(x, height - 1 - r) for r in range(height) for x in range(width) if rows[r][x] in "@T"}
    assert [(v.start, v.goal) for v in sc.vessels] == [
        ((sx, height - 1 - sy), (gx, height - 1 - gy)) for (sx, sy), (gx, gy) in agents
    ]
    assert all(v.start not in sc.grid.obstacles and v.goal not in sc.grid.obstacles for v in sc.vessels)


def test_the_side_by_side_table_gives_a_row_a_file_and_size_and_bolds_the_quickest():
    def row(family, k, solver, total=None, note="", departures=None):
        return {"suite": "movingai", "instance": f"{family}-k{k}", "family": family, "map": family.split("-comcore")[0],
                "vessels": k, "solver": solver, "solved": total is not None, "total_s": total, "note": note,
                "departures": departures}  # fmt: skip

    rows = [
        row("room-32-32-4-comcore-1", 10, "comcore", 0.00111, departures=0),
        row("room-32-32-4-comcore-1", 10, "lacam", 0.0143),
        row("room-32-32-4-comcore-1", 10, "cbs", None, "stopped at the 60 s limit"),
        row("room-32-32-4-comcore-1", 80, "comcore", 0.98, departures=14),
        row("room-32-32-4-comcore-1", 80, "lacam", 0.1294),
        row("room-32-32-4-comcore-1", 80, "cbs", None, "not run: failed at k=10 on this map and scenario"),
        row("random-32-32-10", 10, "comcore", 0.00051, departures=0),
        row("random-32-32-10", 10, "lacam", 0.00049),  # (both read 0.5: both bold)
        row("random-32-32-10", 10, "cbs", 0.0097),
    ]
    lines = side_by_side(rows)
    assert lines[0] == "| map and scenario | agents | comcore | lacam | cbs | comcore's departures |"
    assert lines[2:] == [
        "| room-32-32-4-comcore-1 | 10 | **1.1** | 14.3 | failed | 0 |",
        "| room-32-32-4-comcore-1 | 80 | 980.0 | **129.4** | not run | 14 |",
        "| random-32-32-10 | 10 | **0.5** | **0.5** | 9.7 | 0 |",
    ]
    assert side_by_side([{**rows[0], "suite": "peers"}]) == []
