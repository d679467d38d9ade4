"""Random MovingAI scenarios made the benchmark's way (comcore.bench.random_scen)."""

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from comcore.bench.movingai import data_path, file_scenario, read_map, read_scen
from comcore.bench.random_scen import MOST_AGENTS, largest_region, optimal_length, random_agents, scen_text
from comcore.model.grid import Grid

_BENCHMARK = ("random-32-32-10", "random-32-32-20")  # (the benchmark's own files that came with the project)
_ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("stem", _BENCHMARK)
def test_every_line_of_the_benchmarks_own_files_is_made_again_here_to_the_byte(stem):
    grid = read_map(data_path(f"{stem}.map"))
    lines = data_path(f"{stem}-random-1.scen").read_text().splitlines()[1:]
    pairs = read_scen(data_path(f"{stem}-random-1.scen"), grid)
    assert len(lines) == len(pairs) > 400
    made = scen_text(grid, f"{stem}.map", pairs).splitlines()[1:]  # (the same agents, made into lines here)
    for line, again, (start, goal) in zip(lines, made, pairs, strict=True):
        fields = line.split("\t")
        mine = optimal_length(grid, start, goal)
        assert mine == pytest.approx(float(fields[8]), abs=1e-7), line
        assert again == line  # (the bucket, and the length to the eighth decimal as the file writes it)


@pytest.mark.parametrize("stem", _BENCHMARK)
def test_the_benchmarks_own_files_hold_as_many_agents_as_a_made_one_by_default(stem):
    grid = read_map(data_path(f"{stem}.map"))
    pairs = read_scen(data_path(f"{stem}-random-1.scen"), grid)
    region = set(largest_region(grid))
    assert len(random_agents(grid, 1)) == len(pairs) == len(region) // 2
    assert all(s in region and g in region for s, g in pairs)


def test_the_optimal_length_cuts_no_corner_and_is_none_between_regions():
    # . @      a diagonal from (0, 0) to (1, 1) would cut the corner of (1, 0)
    # . .
    grid = Grid(2, 2, 10.0, frozenset({(1, 1)}))
    assert optimal_length(grid, (0, 1), (1, 0)) == 2.0
    assert optimal_length(Grid(2, 2), (0, 1), (1, 0)) == pytest.approx(math.sqrt(2))
    assert optimal_length(Grid(3, 1, 10.0, frozenset({(1, 0)})), (0, 0), (2, 0)) is None
    assert optimal_length(Grid(5, 5), (0, 0), (4, 2)) == pytest.approx(2 + 2 * math.sqrt(2))


@st.composite
def _grids(draw):
    w, h = draw(st.integers(2, 12)), draw(st.integers(2, 12))
    cells = [(x, y) for x in range(w) for y in range(h)]
    blocked = draw(st.sets(st.sampled_from(cells), max_size=len(cells) - 2))
    return Grid(w, h, 10.0, frozenset(blocked))


@settings(max_examples=60, deadline=None)
@given(_grids(), st.integers(0, 10**6))
def test_made_agents_keep_the_benchmarks_rules_and_read_back_north_up(tmp_path_factory, grid, seed):
    region = largest_region(grid)
    if len(region) < 2:
        with pytest.raises(ValueError, match="room for 1 to"):
            random_agents(grid, seed)
        return
    pairs = random_agents(grid, seed)
    assert pairs == random_agents(grid, seed)  # (seeded)
    assert len(pairs) == min(len(region) // 2, MOST_AGENTS)
    starts, goals = [s for s, _ in pairs], [g for _, g in pairs]
    assert len(set(starts)) == len(starts) and len(set(goals)) == len(goals)
    assert all(s != g for s, g in pairs) and set(starts + goals) <= set(region)
    assert all(optimal_length(grid, s, g) is not None for s, g in pairs)
    # As files, read back by the bench's own readers: rows from the top, turned north-up again.
    rows = ["".join("@" if (x, y) in grid.obstacles else "." for x in range(grid.width)) for y in range(grid.height)]
    header = ["type octile", f"height {grid.height}", f"width {grid.width}", "map"]
    text = scen_text(grid, "m.map", pairs)
    assert text.startswith("version 1\n") and text.count("\n") == len(pairs) + 1
    folder = tmp_path_factory.mktemp("made")
    (folder / "m.map").write_text("\n".join(header + rows[::-1]) + "\n")
    (folder / "m.scen").write_text(text)
    assert read_map(folder / "m.map") == grid
    assert read_scen(folder / "m.scen", grid, "m.map") == pairs


def test_a_count_the_region_has_no_room_for_is_refused():
    grid = read_map(data_path("room-32-32-4.map"))
    with pytest.raises(ValueError, match="room for 1 to 341 agents, not 342"):
        random_agents(grid, 1, count=342)
    with pytest.raises(ValueError, match="not 0"):
        random_agents(grid, 1, count=0)


@pytest.mark.parametrize("stem", ["empty-32-32", "room-32-32-4"])
def test_the_shipped_made_files_are_made_again_byte_for_byte_by_the_script(stem, tmp_path):
    env = {**os.environ, "PYTHONHASHSEED": "12345"}  # (another hash seed than the suite's)
    r = subprocess.run(
        [
            sys.executable,
            str(_ROOT / "benchmarks" / "make_scen.py"),
            str(data_path(f"{stem}.map")),
            "-o",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    made = tmp_path / f"{stem}-comcore-1.scen"
    assert made.read_bytes() == data_path(f"{stem}-comcore-1.scen").read_bytes()
    sc = file_scenario(data_path(f"{stem}.map"), made, 80)
    assert len(sc.vessels) == 80 and sc.vessels[0].start != sc.vessels[0].goal
