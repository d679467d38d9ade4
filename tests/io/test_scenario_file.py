import json

import pytest

from comcore.cli import main
from comcore.errors import ScenarioError
from comcore.io.scenario_file import load_scenario, scenario_from_mapping, scenario_to_mapping
from comcore.model import AtGoal, Heading

YAML = """
name: paper-head-on
grid:
  width: 7
  height: 7
  cell_size: 10
  obstacles: [[3, 4], [3, 5]]
at_goal: leave
vessels:
  - id: red
    start: [0, 3]
    goal: [6, 3]
    heading: E
    meta: {colour: red}
  - id: blue
    start: [6, 3]
    goal: [0, 3]
"""


def test_reads_the_documented_schema(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(YAML)
    sc = load_scenario(f)
    assert sc.name == "paper-head-on" and sc.at_goal is AtGoal.LEAVE
    assert sc.grid.obstacles == frozenset({(3, 4), (3, 5)})
    assert [v.id for v in sc.vessels] == ["blue", "red"]  # sorted by id
    assert sc.vessel("red").heading is Heading.E and sc.vessel("blue").heading is None
    assert sc.vessel("red").meta == {"colour": "red"}


def test_json_has_the_same_schema(tmp_path):
    y = tmp_path / "a.yaml"
    y.write_text(YAML)
    j = tmp_path / "a.json"
    j.write_text(json.dumps(scenario_to_mapping(load_scenario(y))))
    assert load_scenario(j) == load_scenario(y)


def test_name_defaults_to_the_file_stem(tmp_path):
    f = tmp_path / "harbour.yml"
    f.write_text("grid: {width: 3, height: 3}\nvessels: [{id: a, start: [0, 0], goal: [2, 2]}]\n")
    assert load_scenario(f).name == "harbour"


def test_integer_ids_become_strings():
    sc = scenario_from_mapping(
        {"grid": {"width": 3, "height": 3}, "vessels": [{"id": 219000001, "start": [0, 0], "goal": [2, 2]}]}, "x.yaml"
    )
    assert sc.vessels[0].id == "219000001"


BASE = {"grid": {"width": 7, "height": 7}, "vessels": [{"id": "a", "start": [0, 0], "goal": [6, 6]}]}


def variant(**changes):
    import copy

    d = copy.deepcopy(BASE)
    for path, value in changes.items():
        target = d
        keys = path.split("__")
        for k in keys[:-1]:
            target = target[int(k)] if k.isdigit() else target[k]
        target[keys[-1]] = value
    return d


@pytest.mark.parametrize(
    "doc, field, words",
    [
        ({"vessels": BASE["vessels"]}, "grid", "missing"),
        (variant(grid__width=0), "grid.width", "between 1 and 4096"),
        (variant(grid__height=100000), "grid.height", "between 1 and 4096"),
        (variant(grid__width=7.5), "grid.width", "integer"),
        (variant(grid__cell_size=-1), "grid.cell_size", "positive"),
        (variant(grid__colour="blue"), "grid", "unknown key 'colour'"),
        (variant(vesels=[]), None, "unknown key 'vesels'"),
        (
            {"format": "comcore.solution/1", "paths": {}},
            "format",
            "this is a 'comcore.solution/1' file, not a scenario",
        ),
        (variant(vessels=[]), "vessels", "non-empty"),
        ({"grid": BASE["grid"]}, "vessels", "missing"),
        (variant(vessels__0__start=[0]), "vessels[0].start", "two integers"),
        (variant(vessels__0__start=[0.5, 1]), "vessels[0].start", "two integers"),
        (variant(vessels__0__start=[True, 1]), "vessels[0].start", "two integers"),
        (variant(vessels__0__goal=[7, 0]), "vessels[0].goal", "off the 7x7 grid"),
        (variant(vessels__0__heading="NE"), "vessels[0].heading", "N, E, S, W"),
        (variant(vessels__0__colour="red"), "vessels[0]", "unknown key 'colour'"),
        (variant(vessels__0__speed=0), "vessels[0].speed", "above 0"),
        (variant(vessels__0__length="long"), "vessels[0].length", "a number"),
        (variant(at_goal="wait"), "at_goal", "'leave' or 'stay'"),
        (variant(grid__obstacles=[[6, 6]]), "vessels[0].goal", "on land"),
        (variant(grid__obstacles=[[9, 9]]), "grid.obstacles[0]", "off the"),
    ],
)
def test_bad_input_names_the_field(doc, field, words):
    with pytest.raises(ScenarioError) as info:
        scenario_from_mapping(doc, "bad.yaml")
    assert info.value.field == field
    assert words in info.value.problem
    assert str(info.value).startswith("bad.yaml: ")


def test_duplicate_ids_and_shared_starts():
    two = variant(vessels=[{"id": "a", "start": [0, 0], "goal": [6, 6]}, {"id": "a", "start": [1, 0], "goal": [6, 5]}])
    with pytest.raises(ScenarioError, match="duplicate id 'a'"):
        scenario_from_mapping(two, "x.yaml")
    same = variant(vessels=[{"id": "a", "start": [0, 0], "goal": [6, 6]}, {"id": "b", "start": [0, 0], "goal": [6, 5]}])
    with pytest.raises(ScenarioError, match="two vessels cannot start in one cell"):
        scenario_from_mapping(same, "x.yaml")


@pytest.mark.parametrize(
    "text, words",
    [
        ("", "empty"),
        ("   \n# only a comment\n", "empty"),
        ("grid: [unclosed", "not valid YAML"),
        ("- just\n- a list\n", "must be a mapping"),
        ("grid: {width: 3, height: 3}\ngrid: {width: 4, height: 4}\nvessels: []\n", "duplicate key 'grid'"),
    ],
)
def test_unreadable_files(tmp_path, text, words):
    f = tmp_path / "broken.yaml"
    f.write_text(text)
    with pytest.raises(ScenarioError, match=words):
        load_scenario(f)


def test_bad_json(tmp_path):
    f = tmp_path / "broken.json"
    f.write_text("{not json")
    with pytest.raises(ScenarioError, match="not valid JSON"):
        load_scenario(f)


@pytest.mark.parametrize(
    "name, text", [("deep.yaml", "[" * 5000 + "]" * 5000), ("deep.json", '{"a":' * 100000 + "1" + "}" * 100000)]
)
def test_a_file_nested_too_deeply_is_one_line_and_exit_2(tmp_path, capsys, name, text):
    """The parsers recurse once a level: past Python's limit, a RecursionError, not a traceback."""
    f = tmp_path / name
    f.write_text(text)
    out = tmp_path / "out.json"
    assert main(["solve", str(f), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"comcore: error: {f}: nested too deeply to read (lists or mappings inside one another hundreds of levels deep)"
    ]
    assert not out.exists()
