"""The scene makers of the campaigns and the bench: every grid the campaign spec admits makes a scene."""

import pytest

from comcore.io.scenario_file import scenario_from_mapping, scenario_to_mapping
from comcore.planning.solver import solve
from comcore.traffic import HARBOUR_MIN_HEIGHT, harbour_scene, random_scene, transit_scene


@pytest.mark.parametrize("make", [harbour_scene, transit_scene, random_scene])
@pytest.mark.parametrize("width, height", [(3, 4), (4, 3), (3, 3), (5, 5), (9, 4)])
@pytest.mark.parametrize("vessels, land", [(1, 0.0), (10, 0.0), (10, 0.59)])
def test_the_smallest_grids_make_valid_scenes(make, width, height, vessels, land):
    if make is harbour_scene and height < HARBOUR_MIN_HEIGHT:
        with pytest.raises(ValueError, match=f"a harbour needs a grid at least {HARBOUR_MIN_HEIGHT} cells high, not 3"):
            make(1, width=width, height=height, vessels=vessels, land=land)
        return
    sc = make(1, width=width, height=height, vessels=vessels, land=land)
    assert len(sc.vessels) <= vessels and (sc.vessels or land > 0)  # (land may leave a harbour no room)
    if not sc.vessels:
        return
    assert scenario_from_mapping(scenario_to_mapping(sc), "scene") == sc  # (what the one validator admits)
    assert solve(sc).status in ("solved", "unresolved")  # (every vessel has a path: no NoPathError)
