"""Missions: QGC WPL loaded by pymavlink's own loader, .plan, GeoJSON and CSV, every coordinate checked."""

import csv
import json

import pytest

from comcore import load_scenario, solve
from comcore.cli import main
from comcore.demo import scenario_path
from comcore.io.missions import waypoints
from comcore.io.solution_file import read_solution, write_solution


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    d = tmp_path_factory.mktemp("mission")
    sc = load_scenario(scenario_path("lake-geo"))
    sol = solve(sc)
    write_solution(sol, d / "lake.json")
    return d, sc, read_solution(d / "lake.json")


def expected(sol, vessel):
    step = 10 / min(sol.geo["cruise_mps"].values())
    return waypoints(sol, vessel, step_s=step)


def test_waypoints_at_course_changes_start_and_goal(solved):
    _, _, sol = solved
    path = sol.paths["dolphin"]  # (1,3) (2,3) (3,3) (3,2) (4,2) (5,2) (5,3) (6,3)
    steps = [w.step for w in expected(sol, "dolphin")]
    assert steps[0] == 0 and steps[-1] == len(path) - 1
    for k in steps[1:-1]:
        a, b, c = path[k - 1], path[k], path[k + 1]
        assert (b[0] - a[0], b[1] - a[1]) != (c[0] - b[0], c[1] - b[1])  # a turn there


def test_qgc_wpl_loads_in_pymavlink_with_every_coordinate(solved, tmp_path):
    from pymavlink import mavutil, mavwp

    d, _, sol = solved
    assert main(["export", str(d / "lake.json"), "--format", "qgc-wpl", "-o", str(tmp_path)]) == 0
    for vessel in sol.paths:
        f = tmp_path / f"{vessel}.waypoints"
        lines = f.read_text().splitlines()
        assert lines[0] == "QGC WPL 110" and all(len(ln.split("\t")) == 12 for ln in lines[1:])
        loader = mavwp.MAVWPLoader()
        n = loader.load(str(f))
        wps = expected(sol, vessel)
        assert n == len(wps) + 2  # home, speed, waypoints
        home = loader.wp(0)
        assert home.x == pytest.approx(wps[0].lat, abs=1e-8) and home.y == pytest.approx(wps[0].lon, abs=1e-8)
        speed = loader.wp(1)
        assert speed.command == mavutil.mavlink.MAV_CMD_DO_CHANGE_SPEED
        assert speed.param2 == pytest.approx(sol.geo["cruise_mps"][vessel])
        for k, w in enumerate(wps, start=2):
            item = loader.wp(k)
            assert item.command == mavutil.mavlink.MAV_CMD_NAV_WAYPOINT == 16 and item.frame == 3
            assert item.x == pytest.approx(w.lat, abs=1e-8) and item.y == pytest.approx(w.lon, abs=1e-8)
            assert item.param1 == pytest.approx(w.hold_s)


def test_qgc_plan_geojson_and_csv(solved, tmp_path):
    d, _, sol = solved
    for fmt in ("qgc-plan", "geojson", "csv"):
        assert main(["export", str(d / "lake.json"), "--format", fmt, "-o", str(tmp_path / fmt)]) == 0
    for vessel in sol.paths:
        wps = expected(sol, vessel)
        plan = json.loads((tmp_path / "qgc-plan" / f"{vessel}.plan").read_text())
        m = plan["mission"]
        assert plan["fileType"] == "Plan" and m["firmwareType"] == 3 and m["vehicleType"] == 11
        assert m["cruiseSpeed"] == pytest.approx(sol.geo["cruise_mps"][vessel])
        assert [(i["params"][4], i["params"][5]) for i in m["items"]] == [(w.lat, w.lon) for w in wps]
        gj = json.loads((tmp_path / "geojson" / f"{vessel}.geojson").read_text())
        line = gj["features"][0]["geometry"]
        assert line["type"] == "LineString" and line["coordinates"] == [[w.lon, w.lat] for w in wps]
        rows = list(csv.DictReader((tmp_path / "csv" / f"{vessel}.csv").open()))
        got = [float(r[k]) for r in rows for k in ("lat", "lon")]
        assert got == pytest.approx([v for w in wps for v in (w.lat, w.lon)], abs=1e-8)


def test_hold_becomes_a_waypoint_hold_time(tmp_path):
    doc = {
        "origin": {"lat": 23.25, "lon": 77.38},
        "grid": {"width": 7, "height": 7},
        "vessels": [
            {"id": "red", "start": [0, 3], "goal": [3, 3], "heading": "E"},
            {"id": "blue", "start": [3, 0], "goal": [3, 6], "heading": "N"},
        ],
    }
    p = tmp_path / "c.json"
    p.write_text(json.dumps(doc))
    sol = solve(load_scenario(p))
    assert sol.speed_changes()["red"]
    wps = waypoints(sol, "red", step_s=10.0)
    assert any(w.hold_s > 0 for w in wps)


def test_export_needs_a_geographic_solution(tmp_path, capsys):
    sol = solve(load_scenario(scenario_path("paper-head-on")))
    write_solution(sol, tmp_path / "plain.json")
    assert main(["export", str(tmp_path / "plain.json"), "--format", "csv", "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"comcore: error: {tmp_path / 'plain.json'}: paths_geo: not a geographic solution: give the scenario an "
        "origin and solve it again"
    ]  # (the file named, not the scenario)
    assert not (tmp_path / "o").exists()


def _geo_solution(tmp_path, ids, name="fleet"):
    """A geographic solution of vessels ``ids``, each crossing a 9 × 9 lake on a row of her own."""
    doc = {
        "name": name,
        "origin": {"lat": 23.25, "lon": 77.38},
        "grid": {"width": 9, "height": 9},
        "vessels": [{"id": v, "start": [0, 2 * k], "goal": [8, 2 * k], "heading": "E"} for k, v in enumerate(ids)],
    }
    p = tmp_path / f"{name}.json"
    p.write_text(json.dumps(doc))
    out = tmp_path / f"{name}-solution.json"
    write_solution(solve(load_scenario(p)), out)
    return out


def _manifest(folder):
    return json.loads((folder / "missions.json").read_text())


def test_exporting_again_removes_the_missions_of_vessels_no_longer_in_the_plan(tmp_path, capsys):
    out = tmp_path / "missions"
    first = _geo_solution(tmp_path, ["alpha", "bravo", "charlie"], "first")
    assert main(["export", str(first), "--format", "qgc-plan", "-o", str(out)]) == 0
    assert main(["export", str(first), "--format", "csv", "-o", str(out)]) == 0
    (out / "notes.txt").write_text("mine")
    capsys.readouterr()
    second = _geo_solution(tmp_path, ["alpha", "delta"], "second")
    assert main(["export", str(second), "--format", "qgc-plan", "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert "removed 2 file(s)" in said and "bravo.plan, charlie.plan" in said
    plans = sorted(p.name for p in out.glob("*.plan"))
    assert plans == ["alpha.plan", "delta.plan"]  # no stale mission for an autopilot to fly
    # the other format's files, and what comcore did not write, are left
    assert sorted(p.name for p in out.glob("*.csv")) == ["alpha.csv", "bravo.csv", "charlie.csv"]
    assert (out / "notes.txt").read_text() == "mine"
    m = _manifest(out)
    assert m["formats"]["qgc-plan"] == {"scenario": "second", "files": {"alpha": "alpha.plan", "delta": "delta.plan"}}
    assert m["formats"]["csv"]["scenario"] == "first"


def test_ids_that_would_share_a_file_name_get_files_of_their_own(tmp_path):
    """``boat 1``, ``boat_1`` and ``Boat_1`` all make ``boat_1`` (letter case aside, as on the
    case-blind disks of many ground stations): each gets her own file, the manifest says whose."""
    from pymavlink import mavwp

    ids = ["boat 1", "boat_1", "Boat_1"]
    solution = _geo_solution(tmp_path, ids)
    out = tmp_path / "wpl"
    assert main(["export", str(solution), "--format", "qgc-wpl", "-o", str(out)]) == 0
    files = _manifest(out)["formats"]["qgc-wpl"]["files"]
    assert files == {"Boat_1": "Boat_1.waypoints", "boat 1": "boat_1-2.waypoints", "boat_1": "boat_1-3.waypoints"}
    assert len({f.casefold() for f in files.values()}) == 3
    sol = read_solution(solution)
    for vessel, name in files.items():
        loader = mavwp.MAVWPLoader()
        loader.load(str(out / name))
        want = expected(sol, vessel)
        got = [c for k in range(2, loader.count()) for c in (loader.wp(k).x, loader.wp(k).y)]
        assert got == pytest.approx([c for w in want for c in (w.lat, w.lon)], abs=1e-8)  # her own mission


def test_a_long_id_gets_a_file_name_a_disk_allows(tmp_path):
    """Two 300-character ids that differ only past the 120th: each her own file, loadable."""
    from pymavlink import mavwp

    ids = ["d" * 300, "d" * 299 + "e"]
    solution = _geo_solution(tmp_path, ids)
    out = tmp_path / "wpl"
    assert main(["export", str(solution), "--format", "qgc-wpl", "-o", str(out)]) == 0
    files = _manifest(out)["formats"]["qgc-wpl"]["files"]
    assert files == {ids[0]: "d" * 120 + ".waypoints", ids[1]: "d" * 120 + "-2.waypoints"}  # (in id order)
    sol = read_solution(solution)
    for vessel, name in files.items():
        loader = mavwp.MAVWPLoader()
        loader.load(str(out / name))
        assert loader.count() == 2 + len(expected(sol, vessel))


@pytest.mark.parametrize(
    "manifest, field",
    [
        ("{not json", None),
        ('{"formats": {}}', "formats"),
        ('{"comcore_missions": 1, "formats": {"csv": {"files": {"a": "../../elsewhere.csv"}}}}', "formats.csv.files"),
    ],
)
def test_a_manifest_that_is_not_comcores_stops_the_export_before_anything_is_written(tmp_path, capsys, manifest, field):
    out = tmp_path / "o"
    out.mkdir()
    (out / "missions.json").write_text(manifest)
    (tmp_path / "elsewhere.csv").write_text("keep")
    solution = _geo_solution(tmp_path, ["alpha"])
    assert main(["export", str(solution), "--format", "csv", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "missions.json" in err[0] and (field is None or field in err[0])
    assert sorted(p.name for p in out.iterdir()) == ["missions.json"]
    assert (tmp_path / "elsewhere.csv").read_text() == "keep"


def test_a_renamed_vessel_whose_file_differs_only_in_case_keeps_her_new_mission(tmp_path):
    """``Red`` renamed ``red``: on a case-blind disk her new ``red.plan`` is the old ``Red.plan``,
    so the earlier export's name is not removed (on this disk both are kept: one is stale, but
    removing it could remove the new one elsewhere)."""
    out = tmp_path / "m"
    assert main(["export", str(_geo_solution(tmp_path, ["Red"], "a")), "--format", "qgc-plan", "-o", str(out)]) == 0
    assert main(["export", str(_geo_solution(tmp_path, ["red"], "b")), "--format", "qgc-plan", "-o", str(out)]) == 0
    assert (out / "red.plan").is_file()
    assert (out / "Red.plan").is_file()  # (not removed: on a case-blind disk it is red.plan)
    assert _manifest(out)["formats"]["qgc-plan"]["files"] == {"red": "red.plan"}
