"""Phase 1 on threads (:func:`comcore.planning.astar.plan_all`): the same paths as on one thread,
the same failure (the first vessel in id order without a path), and a bad thread count refused."""

import pytest

from comcore.errors import InputError, NoPathError
from comcore.model import Grid, Heading, Vessel
from comcore.planning import astar
from comcore.planning import compiled as compiled_switch
from comcore.traffic import transit_scene

pytest.importorskip("numba")


@pytest.fixture
def compiled_loops():
    before, loaded = compiled_switch.ENABLED, compiled_switch._loaded
    compiled_switch.ENABLED = True
    compiled_switch.prefer()
    yield
    compiled_switch.ENABLED = before
    compiled_switch.prefer(loaded)


@pytest.fixture
def threaded(monkeypatch, compiled_loops):
    """Every fleet of more than two vessels handed to three threads after its second search."""
    monkeypatch.setenv(astar.THREADS_VARIABLE, "3")
    monkeypatch.setattr(astar, "THREADED_FROM_S", 0.0)
    monkeypatch.setattr(astar, "THREADED_SAMPLE", 1)
    monkeypatch.setattr(astar, "THREADED_REST", 2)
    handed: list[int] = []
    real = astar._plan_threaded
    monkeypatch.setattr(astar, "_plan_threaded", lambda g, order, n: handed.append(len(order)) or real(g, order, n))
    return handed


@pytest.mark.parametrize("seed", range(4))
def test_threads_give_the_paths_of_one_thread(threaded, monkeypatch, seed):
    sc = transit_scene(seed, width=48, height=40, vessels=60, land=0.15)
    together = astar.plan_all(sc.grid, sc.vessels)
    assert threaded == [58]  # (the first two searched by the caller alone)
    monkeypatch.setenv(astar.THREADS_VARIABLE, "1")
    alone = astar.plan_all(sc.grid, sc.vessels)
    assert together == alone and list(together) == sorted(together)
    assert threaded == [58]  # (one thread: never handed on)
    in_python = {v.id: astar.HeadingAStar().find_path(sc.grid, v) for v in sc.vessels if v.id in ("v00", "v37")}
    compiled_switch.ENABLED = False
    assert in_python == {k: together[k] for k in in_python}


def test_threads_fail_as_one_thread_does(threaded, monkeypatch):
    # Two vessels facing into dead ends (no way to turn round), on different threads, among others.
    land = frozenset({(x, 1) for x in range(5)} | {(x, 3) for x in range(5)} | {(0, 2)})
    grid = Grid(12, 12, obstacles=land)
    free = [Vessel(f"a{k}", (6 + k % 5, 5 + k // 5), (11 - k % 5, 11), Heading.N) for k in range(8)]
    stuck = [Vessel("m-stuck", (2, 2), (4, 2), Heading.W), Vessel("z-stuck", (3, 2), (4, 2), Heading.W)]
    with pytest.raises(NoPathError) as together:
        astar.plan_all(grid, tuple(free + stuck[::-1]))
    assert threaded, "the fleet was not handed to threads"
    monkeypatch.setenv(astar.THREADS_VARIABLE, "1")
    with pytest.raises(NoPathError) as alone:
        astar.plan_all(grid, tuple(free + stuck))
    assert str(together.value) == str(alone.value) and "m-stuck" in str(together.value)


@pytest.mark.parametrize("value", ["0", "two", "-1", "1.5"])
def test_a_bad_thread_count_is_refused_by_name(monkeypatch, value):
    monkeypatch.setenv(astar.THREADS_VARIABLE, value)
    with pytest.raises(
        InputError,
        match=f"^environment: {astar.THREADS_VARIABLE}: must be a whole number of at least 1, not '{value}'$",
    ):
        astar.threads()


def test_the_thread_count_defaults_to_the_processors(monkeypatch):
    monkeypatch.delenv(astar.THREADS_VARIABLE, raising=False)
    assert 1 <= astar.threads() <= 8
    monkeypatch.setenv(astar.THREADS_VARIABLE, "5")
    assert astar.threads() == 5


def test_two_solves_on_one_grid_in_two_threads_take_turns_in_its_tables(compiled_loops, monkeypatch):
    # The caller's own threads, each planning a fleet on the same grid (the grid's tables shared):
    # the search lets go of Python's lock, so without a lock of the tables' own they would mix.
    import threading

    monkeypatch.setenv(astar.THREADS_VARIABLE, "1")
    sc = transit_scene(5, width=64, height=64, vessels=80, land=0.2)
    grid = sc.grid
    fleets = [sc.vessels, tuple(reversed(sc.vessels))]
    alone = astar.plan_all(grid, fleets[0])
    for _ in range(3):
        got: list[dict] = [{}, {}]

        def plan(i: int, got: list[dict] = got) -> None:
            got[i] = astar.plan_all(grid, fleets[i])

        runners = [threading.Thread(target=plan, args=(i,)) for i in range(2)]
        for r in runners:
            r.start()
        for r in runners:
            r.join()
        assert got[0] == alone and got[1] == alone
