"""Campaigns: the spec, the three executors giving the same rows (Dask on a real local cluster),
kill and resume, a dying worker, and the report."""

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml

from comcore.campaign.evaluate import PREFER_COMPILED_SCENES, TIMING_COLUMNS
from comcore.campaign.spec import spec_from_mapping
from comcore.cli import main
from comcore.errors import InputError

SPEC = {
    "name": "smoke",
    "families": [
        {
            "name": "transit-10",
            "count": 24,
            "grid": {"width": 10, "height": 10, "cell_size": 10},
            "vessels": 6,
            "traffic": "transit",
            "land": 0.05,
            "seed": 1,
        },
        {
            "name": "harbour-9",
            "count": 10,
            "grid": {"width": 9, "height": 9},
            "vessels": [2, 5],
            "traffic": "harbour",
            "seed": 2,
        },
        {
            "name": "random-8",
            "count": 10,
            "grid": {"width": 8, "height": 8},
            "vessels": 4,
            "traffic": "random",
            "at_goal": "stay",
            "seed": 3,
        },
    ],
    "steps": ["solve", "check", "simulate"],
    "chunk_size": 8,
}


def write_spec(tmp_path, doc=SPEC, name="spec.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return p


def rows(folder):
    table = pq.read_table(Path(folder) / "results.parquet").to_pylist()
    return [{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in table]


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    d = tmp_path_factory.mktemp("serial")
    spec = write_spec(d)
    assert main(["campaign", str(spec), "-o", str(d / "out"), "--executor", "serial"]) == 0
    return spec, d / "out"


def test_spec_is_checked():
    spec_from_mapping(SPEC, "ok.yaml")
    bad = dict(SPEC, families=[dict(SPEC["families"][0], traffic="ferry")])
    with pytest.raises(InputError, match="traffic"):
        spec_from_mapping(bad, "bad.yaml")
    with pytest.raises(InputError, match="unknown key 'colour'"):
        spec_from_mapping(dict(SPEC, colour=1), "bad.yaml")
    with pytest.raises(InputError, match="steps"):
        spec_from_mapping(dict(SPEC, steps=["solve", "fly"]), "bad.yaml")
    low = dict(SPEC["families"][1], grid={"width": 9, "height": 3})  # (no water north of a breakwater)
    with pytest.raises(InputError, match=r"families\[0\]\.grid\.height: harbour traffic needs a grid at least 4"):
        spec_from_mapping(dict(SPEC, families=[low]), "bad.yaml")
    spec_from_mapping(dict(SPEC, families=[dict(low, grid={"width": 3, "height": 4})]), "ok.yaml")
    for size in (float("inf"), float("nan"), 0, True, "10"):  # the scenario files' rule (model.grid.cell_size_problem)
        family = dict(SPEC["families"][0], grid={"width": 10, "height": 10, "cell_size": size})
        with pytest.raises(InputError, match=r"families\[0\]\.grid\.cell_size: must be a positive number of metres"):
            spec_from_mapping(dict(SPEC, families=[family]), "bad.yaml")


def test_results_have_one_row_per_scene(serial):
    _, out = serial
    table = rows(out)
    assert len(table) == 44
    assert [(r["family"], r["index"]) for r in table] == sorted(
        {(r["family"], r["index"]) for r in table},
        key=lambda k: (["transit-10", "harbour-9", "random-8"].index(k[0]), k[1]),
    )
    assert {"family", "seed", "status"} <= set(table[0])
    assert all(r["status"] == "solved" and r["valid"] for r in table)
    assert all(r["sim_min_separation_m"] is not None for r in table)
    csv_lines = (out / "results.csv").read_text().splitlines()
    assert len(csv_lines) == 45 and csv_lines[0].startswith('"family","index","seed"')


def test_process_executor_gives_the_same_rows(serial, tmp_path):
    spec, out = serial
    assert main(["campaign", str(spec), "-o", str(tmp_path / "p"), "--executor", "process", "--workers", "2"]) == 0
    assert rows(tmp_path / "p") == rows(out)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LocalDask:
    """A real Dask scheduler and workers, started on loopback as separate processes."""

    def __init__(self, workers=2, worker_env=None):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        dask = str(Path(sys.executable).with_name("dask"))
        quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
        self.scheduler = subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(self.port), "--dashboard-address", ":0"], **quiet
        )
        self.workers = [
            subprocess.Popen(
                [dask, "worker", self.address, "--nthreads", "1", "--nworkers", "1", "--no-dashboard"],
                env=None if worker_env is None else {**os.environ, **worker_env},
                **quiet,
            )
            for _ in range(workers)
        ]
        from dask.distributed import Client

        # Wait for the workers to join: two fresh processes importing dask take seconds here, and
        # took more than a minute once while a heavy job shared the machine (session 22).
        deadline = time.time() + 180
        while True:
            try:
                with Client(self.address, timeout="5s") as c:
                    if len(c.scheduler_info()["workers"]) >= workers:
                        return
            except OSError:
                pass
            if time.time() > deadline:
                self.close()  # (not left running when the test fails)
                raise AssertionError("the local Dask cluster did not come up in 180 s")
            time.sleep(0.5)

    def close(self):
        for p in (*self.workers, self.scheduler):
            p.kill()
        for p in (*self.workers, self.scheduler):
            p.wait(timeout=30)


def test_dask_on_a_real_local_cluster_gives_the_same_rows(serial, tmp_path):
    spec, out = serial
    cluster = LocalDask()
    try:
        assert (
            main(
                ["campaign", str(spec), "-o", str(tmp_path / "d"), "--executor", "dask", "--scheduler", cluster.address]
            )
            == 0
        )
        assert rows(tmp_path / "d") == rows(out)
    finally:
        cluster.close()


@pytest.mark.parametrize(
    ("address", "said"),
    [
        ("tcp://127.0.0.1:{port}", "no Dask scheduler answered at tcp://127.0.0.1:{port}: "),  # nobody listens there
        ("nonsense", "not a Dask scheduler address: "),
    ],
)
def test_a_scheduler_that_does_not_answer_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch, address, said):
    from comcore.campaign import run as campaign_run

    monkeypatch.setattr(campaign_run, "CONNECT_TIMEOUT_S", 1)
    port = free_port()
    address = address.format(port=port)
    out = tmp_path / "d"
    args = ["campaign", str(write_spec(tmp_path)), "-o", str(out), "--executor", "dask", "--scheduler", address]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"comcore: error: --scheduler: {said.format(port=port)}")
    assert not out.exists()  # (connected before anything is written)


def slow_spec(tmp_path):
    doc = {
        "name": "slow",
        "families": [
            {
                "name": "t",
                "count": 24,
                "grid": {"width": 12, "height": 12},
                "vessels": 8,
                "traffic": "transit",
                "seed": 5,
            }
        ],
        "steps": ["solve", "check", "simulate"],
        "chunk_size": 2,
    }
    return write_spec(tmp_path, doc, "slow.yaml")


def run_cli(*args):
    return subprocess.Popen(
        [sys.executable, "-m", "comcore.cli", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def wait_for_chunks(folder, n, proc, timeout=120):
    deadline = time.time() + timeout
    while len(list((folder / "chunks").glob("*.parquet"))) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.time() < deadline
        time.sleep(0.05)


def test_killed_run_resumes_running_only_what_is_missing(tmp_path):
    spec = slow_spec(tmp_path)
    out = tmp_path / "r"
    proc = run_cli("campaign", str(spec), "-o", str(out), "--executor", "serial")
    wait_for_chunks(out, 2, proc)
    proc.kill()
    proc.wait()
    done = sorted(p.name for p in (out / "chunks").glob("*.parquet"))
    assert 2 <= len(done) < 12 and not (out / "results.parquet").exists()
    before = {p: (out / "chunks" / p).stat().st_mtime_ns for p in done}
    assert main(["campaign", str(spec), "-o", str(out), "--executor", "serial"]) == 0
    assert {p: (out / "chunks" / p).stat().st_mtime_ns for p in done} == before  # not run again
    assert main(["campaign", str(spec), "-o", str(tmp_path / "ref"), "--executor", "serial"]) == 0
    assert rows(out) == rows(tmp_path / "ref")


def children(pid):
    out = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        out += [int(c) for c in (task / "children").read_text().split()]
    return out


def test_a_worker_that_dies_mid_chunk_has_its_chunk_redone(tmp_path):
    spec = slow_spec(tmp_path)
    out = tmp_path / "w"
    proc = run_cli("campaign", str(spec), "-o", str(out), "--executor", "process", "--workers", "2")
    wait_for_chunks(out, 1, proc)
    # Pool workers are forks of the campaign process (same command line), not the resource tracker.
    victims = [c for c in children(proc.pid) if "comcore.cli" in Path(f"/proc/{c}/cmdline").read_text()]
    assert victims
    os.kill(victims[0], signal.SIGKILL)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    assert "a worker died" in stderr
    assert main(["campaign", str(spec), "-o", str(tmp_path / "ref"), "--executor", "serial"]) == 0
    assert rows(out) == rows(tmp_path / "ref")


def test_a_folder_of_another_campaign_is_refused(serial, tmp_path, capsys):
    _, out = serial
    other = write_spec(tmp_path, dict(SPEC, name="other"), "other.yaml")
    assert main(["campaign", str(other), "-o", str(out)]) == 2
    assert "another campaign" in capsys.readouterr().err


def test_report(serial):
    _, out = serial
    assert main(["campaign", "report", str(out)]) == 0
    text = (out / "report.md").read_text()
    assert "| transit-10 | 24 |" in text and "%" in text and "[" in text
    for png in ("solve-rate.png", "time.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"


def test_a_dask_worker_killed_mid_run_has_its_chunks_redone(tmp_path):
    spec = slow_spec(tmp_path)
    cluster = LocalDask()
    try:
        out = tmp_path / "dk"
        proc = run_cli("campaign", str(spec), "-o", str(out), "--executor", "dask", "--scheduler", cluster.address)
        wait_for_chunks(out, 1, proc)
        victim = cluster.workers[0]
        for child in children(victim.pid):  # the worker process its nanny runs, then the nanny itself
            os.kill(child, signal.SIGKILL)
        victim.kill()
        stdout, stderr = proc.communicate(timeout=300)
        assert proc.returncode == 0, stderr
    finally:
        cluster.close()
    assert main(["campaign", str(spec), "-o", str(tmp_path / "ref"), "--executor", "serial"]) == 0
    assert rows(out) == rows(tmp_path / "ref")


def test_a_campaign_can_bound_each_scenes_search_work(tmp_path):
    """With ``max_expansions`` a scene that needs more is recorded unresolved with the reason, and
    the other rows are those of the unbounded campaign."""
    spec = {**SPEC, "families": SPEC["families"][:1], "steps": ["solve"], "max_expansions": 30}
    assert main(["campaign", str(write_spec(tmp_path, spec)), "-o", str(tmp_path / "cut"), "--executor", "serial"]) == 0
    free = {**spec}
    del free["max_expansions"]
    assert main(["campaign", str(write_spec(tmp_path, free, "free.yaml")), "-o", str(tmp_path / "free")]) == 0
    cut, whole = rows(tmp_path / "cut"), rows(tmp_path / "free")
    stopped = [r for r in cut if r["status"] == "unresolved"]
    assert stopped and all("search limit reached (30 expansions" in r["reason"] for r in stopped)
    kept = [(a, b) for a, b in zip(cut, whole, strict=True) if a["status"] == "solved"]
    assert kept and all(a == b for a, b in kept)
    assert main(["campaign", "report", str(tmp_path / "cut")]) == 0
    text = (tmp_path / "cut" / "report.md").read_text()
    assert f"{len(stopped)} of the unresolved scenes stopped at the search limit (`max_expansions: 30`)" in text
    assert main(["campaign", "report", str(tmp_path / "free")]) == 0
    assert "search limit" not in (tmp_path / "free" / "report.md").read_text()
    with pytest.raises(InputError, match="max_expansions"):
        spec_from_mapping(dict(SPEC, max_expansions=0), "bad.yaml")


@pytest.mark.parametrize(
    "vessels, count, loaded",
    [
        ([2, 4], 2, False),
        ([2, 4], PREFER_COMPILED_SCENES - 1, False),
        ([10, 12], 2, True),
        ([2, 4], PREFER_COMPILED_SCENES, True),
    ],
)
def test_a_chunk_runs_the_compiled_loops_only_for_families_that_gain(vessels, count, loaded):
    """In a fresh worker process: a family of a few tiny fleets stays in Python (quicker there), one
    whose fleets reach PREFER_COMPILED_FROM vessels loads the compiled loops (when installed), and so
    does one of PREFER_COMPILED_SCENES scenes or more (its first two evaluated here)."""
    pytest.importorskip("numba")
    spec = {"name": "w", "families": [{**SPEC["families"][0], "count": count, "vessels": vessels}]}
    code = (
        "import json, sys\n"
        "from comcore.campaign.evaluate import run_chunk\n"
        f"rows = run_chunk(json.loads({json.dumps(json.dumps(spec))}), 'transit-10', 0, 2)\n"
        "print(json.dumps({'rows': len(rows), 'numba': 'numba' in sys.modules}))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "COMCORE_PURE_PYTHON"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    assert json.loads(done.stdout) == {"rows": 2, "numba": loaded}


def _phase_one_threads() -> int:
    from comcore.planning.astar import threads

    return threads()


@pytest.mark.parametrize("set_by_caller", [None, "3"])
def test_pool_workers_plan_phase_one_on_one_thread_unless_told(monkeypatch, set_by_caller):
    from comcore.campaign.run import worker_pool
    from comcore.planning.astar import THREADS_VARIABLE

    monkeypatch.delenv(THREADS_VARIABLE, raising=False)
    if set_by_caller:
        monkeypatch.setenv(THREADS_VARIABLE, set_by_caller)
    with worker_pool(2) as pool:
        seen = {pool.submit(_phase_one_threads).result() for _ in range(4)}
    assert seen == {int(set_by_caller or 1)}


def test_the_local_dask_cluster_plans_phase_one_on_one_thread(monkeypatch):
    pytest.importorskip("dask.distributed")
    from dask.distributed import Client

    from comcore.campaign.run import local_cluster
    from comcore.planning.astar import THREADS_VARIABLE

    monkeypatch.delenv(THREADS_VARIABLE, raising=False)
    with local_cluster(1) as cluster, Client(cluster) as client:
        assert client.submit(_phase_one_threads, pure=False).result(timeout=60) == 1


@pytest.mark.parametrize("counts", [[2, 3, 4], list(range(2, 51))])
def test_the_time_plot_labels_counts_and_times_as_plain_numbers(counts):
    from comcore.campaign.report import time_figure

    rows = [{"vessels": n, "phase1_s": 0.0001 * n, "phase2_s": 0.00002 * n * n} for n in counts for _ in range(3)]
    fig = time_figure(rows)
    fig.canvas.draw()
    ax = fig.axes[0]
    xs = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
    ys = [t.get_text() for t in ax.get_yticklabels() if t.get_text()]
    assert xs and ys and all(s.replace(".", "", 1).isdigit() for s in xs + ys), (xs, ys)  # not 2×10⁰
    assert ("2" in xs and "4" in xs) if len(counts) == 3 else {"2", "10", "50"} <= set(xs)


def test_the_rate_plot_counts_vessels_in_whole_numbers():
    from comcore.campaign.report import rate_figure

    rows = [
        {"vessels": n, "status": "solved", "cq_judged": 4, "cq_compliant": 4, "phase1_s": 0.0, "phase2_s": 0.0}
        for n in (2, 3, 4)
        for _ in range(5)
    ]
    fig = rate_figure(rows)
    fig.canvas.draw()
    ticks = [t for t in fig.axes[0].get_xticks() if 2 <= t <= 4]
    assert ticks == [2, 3, 4]  # (not 2.25, 2.5, ...)


CROWD = {
    "name": "crowd",
    "families": [
        {
            "name": "calm",
            "count": 3,
            "grid": {"width": 10, "height": 10},
            "vessels": 4,
            "traffic": "transit",
            "seed": 5,
        },
        {"name": "crowded", "count": 3, "grid": {"width": 24, "height": 24}, "vessels": 50, "traffic": "transit"},
    ],
    "steps": ["solve"],
    "chunk_size": 2,
}


def test_the_results_say_which_scenes_planned_their_fleet_afresh(tmp_path, monkeypatch):
    """Budgets cut so that the crowded family's fleets are past mending vessel by vessel (the
    serial executor runs in this process, so it sees them)."""
    from comcore.planning import repair

    monkeypatch.setattr(repair, "STRICT_BUDGET", 200)
    monkeypatch.setattr(repair, "SOFT_BUDGET", 200)
    out = tmp_path / "out"
    assert main(["campaign", str(write_spec(tmp_path, CROWD)), "-o", str(out), "--executor", "serial"]) == 0
    table = rows(out)
    by = {f: [r["fleet_replan"] for r in table if r["family"] == f] for f in ("calm", "crowded")}
    assert by["calm"] == [False, False, False] and any(by["crowded"])
    assert main(["campaign", "report", str(out)]) == 0
    text = (out / "report.md").read_text()
    assert "fleet planned afresh" in text
    assert f"| {sum(by['crowded'])} of 3 |" in text and "| 0 of 3 |" in text


def test_chunks_written_before_a_column_was_added_read_null_there(tmp_path):
    """A campaign resumed with a later comcore: its older chunks have no ``fleet_replan``."""
    import pyarrow.parquet as pq

    spec = {**CROWD, "families": CROWD["families"][:1]}
    out = tmp_path / "out"
    assert main(["campaign", str(write_spec(tmp_path, spec)), "-o", str(out), "--executor", "serial"]) == 0
    first = sorted((out / "chunks").iterdir())[0]
    pq.write_table(pq.read_table(first).drop_columns(["fleet_replan"]), first)  # (as an older comcore wrote it)
    (out / "results.parquet").unlink()
    assert main(["campaign", str(write_spec(tmp_path, spec)), "-o", str(out), "--executor", "serial"]) == 0
    assert [r["fleet_replan"] for r in rows(out)] == [None, None, False]
    assert main(["campaign", "report", str(out)]) == 0
    assert "| 0 of 1 |" in (out / "report.md").read_text()


def test_the_folder_records_its_planner(serial):
    from comcore import __version__
    from comcore.campaign.made_by import made_by

    _, out = serial
    recorded = json.loads((out / "made_by.json").read_text())
    assert recorded == made_by() and recorded["comcore"] == __version__ and len(recorded["sources"]) == 16
    meta = pq.read_schema(out / "results.parquet").metadata
    assert meta[b"comcore"].decode() == __version__ and meta[b"comcore_sources"].decode() == recorded["sources"]
    assert main(["campaign", "report", str(out)]) == 0
    assert f"made by comcore {__version__} (sources {recorded['sources']})" in (out / "report.md").read_text()


def test_the_planners_digest_follows_its_sources(tmp_path):
    """A copy of the package gives the same digest; one edited file another (each in a fresh process)."""
    package_copy(tmp_path / "same")
    package_copy(tmp_path / "edited", another_planner)
    code = "import json; from comcore.campaign.made_by import made_by; print(json.dumps(made_by()))"

    def digest(folder):
        env = {**os.environ, "PYTHONPATH": str(folder)}
        done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        return json.loads(done.stdout)["sources"]

    from comcore.campaign.made_by import made_by

    assert digest(tmp_path / "same") == made_by()["sources"] != digest(tmp_path / "edited")


def resumable(serial, tmp_path):
    """A copy of the serial campaign's folder, its last chunk removed (as if killed before it)."""
    import shutil

    _, out = serial
    folder = tmp_path / "copy"
    shutil.copytree(out, folder)
    (folder / "results.parquet").unlink()
    (folder / "results.csv").unlink()
    sorted((folder / "chunks").iterdir())[-1].unlink()
    return folder


def snapshot(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_resuming_with_another_planner_is_refused_before_anything_is_written(serial, tmp_path, capsys):
    spec, _ = serial
    folder = resumable(serial, tmp_path)
    planner = json.loads((folder / "made_by.json").read_text())
    (folder / "made_by.json").write_text(json.dumps({**planner, "sources": "0123456789abcdef"}))
    before = snapshot(folder)
    assert main(["campaign", str(spec), "-o", str(folder), "--executor", "serial"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0] == (
        f"comcore: error: {folder / 'made_by.json'}: comcore: these results were made by comcore "
        f"{planner['comcore']} (sources 0123456789abcdef), this is comcore {planner['comcore']} "
        f"(sources {planner['sources']}): resuming would mix two planners' rows; give a new results folder"
    )
    assert snapshot(folder) == before
    (folder / "made_by.json").write_text(json.dumps(planner))  # the same planner resumes it
    assert main(["campaign", str(spec), "-o", str(folder), "--executor", "serial"]) == 0
    assert rows(folder) == rows(serial[1])


def test_a_folder_that_does_not_name_its_planner_is_refused_once_it_holds_rows(serial, tmp_path, capsys):
    spec, _ = serial
    folder = resumable(serial, tmp_path)
    (folder / "made_by.json").unlink()
    before = snapshot(folder)
    assert main(["campaign", str(spec), "-o", str(folder), "--executor", "serial"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "made_by.json: missing: these results were made by a comcore that did not record" in err[0]
    assert snapshot(folder) == before
    (folder / "made_by.json").write_text("[1, 2]")
    assert main(["campaign", str(spec), "-o", str(folder), "--executor", "serial"]) == 2
    assert "made_by.json: not comcore's" in capsys.readouterr().err
    for chunk in (folder / "chunks").iterdir():  # no rows yet: the folder is simply started
        chunk.unlink()
    (folder / "made_by.json").unlink()
    assert main(["campaign", str(spec), "-o", str(folder), "--executor", "serial"]) == 0
    assert rows(folder) == rows(serial[1])


def test_a_worker_that_is_not_the_drivers_planner_refuses_its_chunk():
    from comcore.campaign.evaluate import run_chunk
    from comcore.campaign.made_by import PlannerMismatchError, made_by

    assert run_chunk(SPEC, "random-8", 0, 1, made_by())[0]["status"] == "solved"
    with pytest.raises(PlannerMismatchError, match=r"a worker runs comcore .* \(sources [0-9a-f]{16}\), the campaign"):
        run_chunk(SPEC, "random-8", 0, 1, {**made_by(), "sources": "0123456789abcdef"})


def test_a_dask_cluster_with_another_comcore_on_its_workers_stops_the_campaign(tmp_path, capsys):
    """Real workers (``dask worker`` processes) importing an edited copy of the package."""
    said = refused_by_workers_of(package_copy(tmp_path / "alt", another_planner), tmp_path, capsys)
    assert said.startswith("comcore: a worker runs comcore")


def test_a_scene_with_no_room_for_a_vessel_is_a_row_that_says_so(tmp_path):
    """A small harbour mostly land (9 × 4, 59 %): no voyage fits; the campaign goes on to the end."""
    doc = {
        "name": "cramped",
        "families": [
            {
                "name": "h",
                "count": 3,
                "grid": {"width": 9, "height": 4},
                "vessels": 10,
                "traffic": "harbour",
                "land": 0.59,
            }
        ],
        "steps": ["solve", "check", "simulate"],
    }
    out = tmp_path / "out"
    assert main(["campaign", str(write_spec(tmp_path, doc)), "-o", str(out), "--executor", "serial"]) == 0
    table = rows(out)
    assert [r["status"] for r in table] == ["no-vessel"] * 3
    assert table[0]["reason"] == "no vessel could be placed: 59% land on 9 × 4" and table[0]["vessels"] == 0
    assert main(["campaign", "report", str(out)]) == 0
    text = (out / "report.md").read_text()
    assert "| h | 3 | 0 | — |" in text and "left out of its rates: h 3 of 3." in text


def test_a_dask_worker_with_a_comcore_from_before_the_planner_check_stops_the_campaign(tmp_path, capsys):
    """A worker whose ``run_chunk`` takes no planner (as before session 24) is named, not a traceback."""

    def old_signature(root):
        evaluate = root / "campaign" / "evaluate.py"
        text = evaluate.read_text()
        new_signature = "start: int, stop: int, planner: dict[str, str] | None = None\n) -> list"
        assert new_signature in text
        old = text.replace(new_signature, "start: int, stop: int\n) -> list").replace("check_worker(planner)", "")
        evaluate.write_text(old)

    said = refused_by_workers_of(package_copy(tmp_path / "old", old_signature), tmp_path, capsys)
    assert said.startswith("comcore: a worker runs an older comcore than the campaign's comcore ")


def package_copy(folder, edit=None):
    """``folder`` holding a copy of the installed comcore package (for a ``PYTHONPATH``), ``edit`` applied
    to the copy's root."""
    import shutil

    import comcore

    root = folder / "comcore"
    shutil.copytree(Path(comcore.__file__).parent, root, ignore=shutil.ignore_patterns("__pycache__", "*.nb?"))
    if edit is not None:
        edit(root)
    return folder


def another_planner(root):
    """An edit that changes no plan but the sources (a comment)."""
    with open(root / "planning" / "solver.py", "a") as f:
        f.write("# another planner\n")


def refused_by_workers_of(copy, tmp_path, capsys):
    """Run the smoke campaign on one real ``dask worker`` importing ``copy``: it must stop with exit 1 and
    write no chunk; its last line of stderr, which must ask for the same comcore on every worker."""
    cluster = LocalDask(workers=1, worker_env={"PYTHONPATH": str(copy)})
    try:
        out = tmp_path / "d"
        args = ["campaign", str(write_spec(tmp_path)), "-o", str(out), "--executor", "dask"]
        code = main([*args, "--scheduler", cluster.address])
    finally:
        cluster.close()
    assert code == 1
    said = capsys.readouterr().err.strip().splitlines()[-1]
    assert "install the same comcore on every worker" in said
    assert not list((out / "chunks").glob("*.parquet")) and not (out / "results.parquet").exists()
    return said
