"""Geographic scenarios: the local frame, lat/lon starts and goals, land from GeoJSON, paths_geo."""

import json
import math

import pytest

from comcore import load_scenario, solve
from comcore.demo import scenario_path
from comcore.errors import ScenarioError
from comcore.io.geo import LocalFrame


def test_round_trip_under_a_centimetre_over_ten_kilometres():
    f = LocalFrame(57.7, 10.6)
    for angle in range(0, 360, 15):
        x, y = 10_000 * math.sin(math.radians(angle)), 10_000 * math.cos(math.radians(angle))
        lat, lon = f.to_latlon(x, y)
        bx, by = f.to_xy(lat, lon)
        assert math.hypot(bx - x, by - y) < 0.01


def test_east_and_north_are_x_and_y():
    f = LocalFrame(23.25, 77.38)
    x, y = f.to_xy(23.25, 77.39)  # 0.01° east
    assert x == pytest.approx(1023.9, rel=2e-3) and abs(y) < 1.0
    x, y = f.to_xy(23.26, 77.38)  # 0.01° north
    assert y == pytest.approx(1107.5, rel=2e-3) and abs(x) < 1e-6


def geo_doc(tmp_path, land=None, **vessel):
    f = LocalFrame(23.2504, 77.3834)
    lat, lon = f.to_latlon(15, 35)
    doc = {
        "origin": {"lat": 23.2504, "lon": 77.3834},
        "grid": {"width": 7, "height": 7},
        "vessels": [{"id": "a", "start": {"lat": lat, "lon": lon}, "goal": [6, 3], "heading": "E", **vessel}],
    }
    if land is not None:
        doc["land"] = land
    p = tmp_path / "geo.json"
    p.write_text(json.dumps(doc))
    return p


def test_lat_lon_start_is_snapped_to_its_cell(tmp_path):
    sc = load_scenario(geo_doc(tmp_path))
    assert sc.vessels[0].start == (1, 3) and sc.origin == (23.2504, 77.3834)


def square(f, x0, y0, x1, y1):
    ring = [f.to_latlon(x, y) for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0))]
    return {"type": "Polygon", "coordinates": [[[lon, lat] for lat, lon in ring]]}


def test_land_touching_and_centre(tmp_path):
    f = LocalFrame(23.2504, 77.3834)
    # A square from 38 m to 52 m east, 0 to 12 m north: touches cells x=3..5, y=0..1; holds the centre of (4, 0) only.
    (tmp_path / "land.geojson").write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "features": [{"type": "Feature", "properties": {}, "geometry": square(f, 38, 0.5, 52, 12)}],
            }
        )
    )
    touching = load_scenario(geo_doc(tmp_path, land="land.geojson")).grid.obstacles
    assert touching == {(3, 0), (4, 0), (5, 0), (3, 1), (4, 1), (5, 1)}
    centre = load_scenario(geo_doc(tmp_path, land={"file": "land.geojson", "cells": "centre"})).grid.obstacles
    assert centre == {(4, 0)}


def test_geo_errors(tmp_path):
    with pytest.raises(ScenarioError, match="land.cells"):
        load_scenario(geo_doc(tmp_path, land={"file": "x.geojson", "cells": "most"}))
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(geo_doc(tmp_path, land="missing.geojson"))
    p = tmp_path / "nogeo.yaml"
    p.write_text("grid: {width: 3, height: 3}\nvessels: [{id: a, start: {lat: 1, lon: 2}, goal: [2, 2]}]\n")
    with pytest.raises(ScenarioError, match="needs an origin"):
        load_scenario(p)


def test_solution_carries_paths_geo():
    sc = load_scenario(scenario_path("lake-geo"))
    sol = solve(sc)
    doc = sol.to_dict()
    assert sol.solved and doc["origin"] == [23.2504, 77.3834]
    f = LocalFrame(*sc.origin)
    for vid, cells in doc["paths"].items():
        assert len(doc["paths_geo"][vid]) == len(cells)
        for (x, y), (lat, lon) in zip(cells, doc["paths_geo"][vid], strict=True):
            cx, cy = f.to_xy(lat, lon)
            assert math.hypot(cx - (x + 0.5) * 10, cy - (y + 0.5) * 10) < 0.01


def test_shipped_coastline_blocks_cells():
    sc = load_scenario(scenario_path("lake-geo"))
    assert {(0, y) for y in range(7)} <= sc.grid.obstacles  # the west shore
    assert (3, 6) in sc.grid.obstacles  # the jetty
