"""Scenarios: the TOML loader's and the constructor's checks, the built-ins, and the TOML round trip."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firedevs.errors import ScenarioError
from firedevs.fire import FuelMoisture, HerbaceousTransfer, Neighbourhood, SpreadOptions, WindHeight, WindLimit
from firedevs.forest.scenario import (
    BUILTIN_SCENARIOS,
    Form,
    Grid,
    Ignition,
    Scenario,
    Terrain,
    WeatherEntry,
    load_scenario,
    scenario_from_dict,
    scenario_to_toml,
)
from firedevs.forest.run import simulate
from tests.forest.scenario_files import VALID  # each bad case below changes one line of it


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    return path


def changed(old: str, new: str) -> str:
    assert VALID.count(old) == 1, old  # each case must change exactly the line it means
    return VALID.replace(old, new)


def test_valid_file_loads(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, VALID))
    assert scenario.name == "tiny"
    assert scenario.grid == Grid(rows=20, cols=20, cell_size_m=2.0)
    assert scenario.cells == 400
    assert scenario.fuel_model == 1
    assert scenario.moisture == FuelMoisture(0.03, 0.04, 0.05, 0.7, 1.0)
    assert scenario.terrain == Terrain(slope_deg=10.0, aspect_deg=45.0)
    assert scenario.weather[1] == WeatherEntry(time_s=100.0, wind_speed_mps=2.0, wind_from_deg=90.0)
    assert scenario.ignitions == (Ignition(10, 10, 0.0), Ignition(3, 4, 50.0))
    assert scenario.nonflammable == ((0, 0), (5, 5))
    assert scenario.until_s == 1000.0
    assert scenario.report_times_s == (100.0, 500.0)
    assert scenario.spread_options() == SpreadOptions(length_to_breadth=1.5)


def test_optional_tables_may_be_left_out(tmp_path: Path) -> None:
    text = VALID.split("[nonflammable]")[0]
    scenario = load_scenario(write(tmp_path, text))
    assert scenario.nonflammable == () and scenario.until_s is None and scenario.report_times_s == ()
    assert scenario.length_to_breadth is None
    assert scenario.spread_options() == SpreadOptions()


def test_integers_are_accepted_for_floats(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, changed("cell_size_m = 2.0", "cell_size_m = 2")))
    assert scenario.grid.cell_size_m == 2.0 and isinstance(scenario.grid.cell_size_m, float)


def test_angles_are_normalised(tmp_path: Path) -> None:
    text = changed("aspect_deg = 45.0", "aspect_deg = -90.0").replace("wind_from_deg = 270.0", "wind_from_deg = 720.0")
    scenario = load_scenario(write(tmp_path, text))
    assert scenario.terrain.aspect_deg == 270.0
    assert scenario.weather[2].wind_from_deg == 0.0


BAD = [
    # (old line, new line, what the message must name)
    ("rows = 20", "rows = 0", "[grid] rows: must be an integer >= 1, got 0"),
    ("cols = 20", "cols = -3", "[grid] cols"),
    ("rows = 20", "rows = 20.0", "[grid] rows: must be an integer, got 20.0 (a float)"),
    ("rows = 20", 'rows = "20"', "[grid] rows: must be an integer, got '20' (a string)"),
    ("rows = 20", "rows = true", "[grid] rows: must be an integer, got True (a boolean)"),
    ("cell_size_m = 2.0", "cell_size_m = 0.0", "[grid] cell_size_m: must be > 0"),
    ("cell_size_m = 2.0", "cell_size_m = nan", "[grid] cell_size_m: must be a finite number"),
    ("cell_size_m = 2.0", "cell_size_m = inf", "[grid] cell_size_m: must be a finite number"),
    ("cell_size_m = 2.0", "cell_size_m = false", "[grid] cell_size_m: must be a number, got False (a boolean)"),
    ("model = 1", "model = 14", "[fuel] model: no fuel model has code 14"),
    ("model = 1", 'model = "GR2"', "[fuel] model: must be an integer"),
    ("model = 1", "model = 1.0", "[fuel] model: must be an integer"),
    ("dead_1h = 0.03", "dead_1h = -0.01", "[moisture] dead_1h: must be in [0, 3]"),
    ("live_woody = 1.0", "live_woody = 5.0", "[moisture] live_woody: must be in [0, 3]"),
    ("dead_10h = 0.04", 'dead_10h = "0.04"', "[moisture] dead_10h: must be a number"),
    ("dead_100h = 0.05", "dead_100h = nan", "[moisture] dead_100h: must be a finite number"),
    ("live_herb = 0.7", "live_herb = true", "[moisture] live_herb: must be a number"),
    ("slope_deg = 10.0", "slope_deg = 90.0", "[terrain] slope_deg: must be < 90"),
    ("slope_deg = 10.0", "slope_deg = -1.0", "[terrain] slope_deg: must be >= 0"),
    ("aspect_deg = 45.0", "aspect_deg = nan", "[terrain] aspect_deg: must be a finite number"),
    ("aspect_deg = 45.0", "aspect_deg = -inf", "[terrain] aspect_deg: must be a finite number"),
    ("time_s = 0.0\nwind_speed_mps = 1.0", "time_s = 5.0\nwind_speed_mps = 1.0", "[[weather]] 1: time_s: the first"),
    ("time_s = 200.0", "time_s = 50.0", "[[weather]] 3: time_s: 50 is not after the previous entry's 100"),
    ("time_s = 200.0", "time_s = 100.0", "strictly increasing"),
    ("wind_speed_mps = 2.0", "wind_speed_mps = -1.0", "[[weather]] 2: wind_speed_mps: must be >= 0"),
    ("wind_speed_mps = 2.0", "wind_speed_mps = nan", "[[weather]] 2: wind_speed_mps: must be a finite number"),
    ("wind_from_deg = 90.0", "wind_from_deg = nan", "[[weather]] 2: wind_from_deg: must be a finite number"),
    ("wind_from_deg = 90.0", 'wind_from_deg = "east"', "[[weather]] 2: wind_from_deg: must be a number"),
    ("row = 3", "row = 20", "[[ignition]] 2: row 20 is outside the grid (rows 0..19)"),
    ("col = 4", "col = -1", "[[ignition]] 2: col -1 is outside the grid (cols 0..19)"),
    ("row = 3", "row = 3.0", "[[ignition]] 2: row: must be an integer"),
    ("time_s = 50.0", "time_s = -1.0", "[[ignition]] 2: time_s: must be >= 0"),
    ("time_s = 50.0", "time_s = nan", "[[ignition]] 2: time_s: must be a finite number"),
    ("row = 3\ncol = 4", "row = 5\ncol = 5", "[[ignition]] 2: cell (row 5, col 5) is nonflammable"),
    ("cells = [[0, 0], [5, 5]]", "cells = [[0, 0], [5, 20]]", "[nonflammable] cells 2: col 20 is outside the grid"),
    ("cells = [[0, 0], [5, 5]]", "cells = [[0, 0], [5]]", "[nonflammable] cells 2: must be a pair [row, col]"),
    ("cells = [[0, 0], [5, 5]]", "cells = [[0, 0], [5, 1.5]]", "[nonflammable] cells 2: col: must be an integer"),
    ("cells = [[0, 0], [5, 5]]", "cells = 5", "[nonflammable] cells: must be an array"),
    ("until_s = 1000.0", "until_s = 0.0", "[run] until_s: must be > 0"),
    ("until_s = 1000.0", "until_s = -5.0", "[run] until_s: must be > 0"),
    ("until_s = 1000.0", "until_s = nan", "[run] until_s: must be a finite number"),
    ("report_times_s = [100.0, 500.0]", "report_times_s = [500.0, 100.0]", "[run] report_times_s 2: 100 is not after"),
    ("report_times_s = [100.0, 500.0]", "report_times_s = [100.0, 100.0]", "sorted and unique"),
    ("report_times_s = [100.0, 500.0]", "report_times_s = [-1.0]", "[run] report_times_s 1: must be >= 0"),
    ("report_times_s = [100.0, 500.0]", "report_times_s = [nan]", "[run] report_times_s 1: must be a finite"),
    ("report_times_s = [100.0, 500.0]", "report_times_s = [100.0, 2000.0]", "2000 is after [run] until_s = 1000"),
    ("report_times_s = [100.0, 500.0]", "report_times_s = 300.0", "[run] report_times_s: must be an array"),
    ("report_times_s = [100.0, 500.0]", 'report_times_s = ["300"]', "[run] report_times_s 1: must be a number"),
    ("length_to_breadth = 1.5", "length_to_breadth = 0.5", "[run] length_to_breadth: must be >= 1"),
    ("length_to_breadth = 1.5", "length_to_breadth = nan", "[run] length_to_breadth: must be a finite"),
    ('name = "tiny"', 'name = "a/b"', "name: must be 1 to 64 letters"),
    ('name = "tiny"', 'name = ""', "name: must be 1 to 64 letters"),
    ('name = "tiny"', "name = 3", "name: must be 1 to 64 letters"),
    # Unknown keys and tables, anywhere.
    ('name = "tiny"', 'name = "tiny"\ncolour = 1', "scenario: unknown key 'colour'"),
    ("[fuel]", "[fuels]", "scenario: unknown key 'fuels'"),
    ("rows = 20", "rows = 20\nrowz = 3", "[grid]: unknown key 'rowz' (expected: rows, cols, cell_size_m)"),
    ("wind_from_deg = 90.0", "wind_from_deg = 90.0\ngust = 3.0", "[[weather]] 2: unknown key 'gust'"),
    ("row = 3", "row = 3\nradius = 1", "[[ignition]] 2: unknown key 'radius'"),
    ("until_s = 1000.0", "until = 1000.0", "[run]: unknown key 'until'"),
    ("cells = [[0, 0], [5, 5]]", "cells = [[0, 0]]\nroads = [[1, 1]]", "[nonflammable]: unknown key 'roads'"),
    ("model = 1", "model = 1\n[fuel.extra]\nx = 1", "[fuel]: unknown key 'extra'"),
    # Missing keys and tables.
    ("cols = 20\n", "", "[grid]: missing key 'cols'"),
    ('name = "tiny"\n', "", "scenario: missing key 'name'"),
    ("slope_deg = 10.0\naspect_deg = 45.0\n", "", "[terrain]: missing keys 'slope_deg', 'aspect_deg'"),
    ("wind_from_deg = 90.0\n", "", "[[weather]] 2: missing key 'wind_from_deg'"),
    ("time_s = 50.0\n", "", "[[ignition]] 2: missing key 'time_s'"),
    ("[moisture]\ndead_1h = 0.03\n", "dead_1h = 0.03\n", "scenario: missing key 'moisture'"),
    ("cells = [[0, 0], [5, 5]]\n", "", "[nonflammable]: missing key 'cells'"),
]


@pytest.mark.parametrize(("old", "new", "message"), BAD, ids=[new.replace("\n", " ") or old for old, new, _ in BAD])
def test_bad_file_names_the_key(tmp_path: Path, old: str, new: str, message: str) -> None:
    path = write(tmp_path, changed(old, new))
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert message in str(caught.value)
    assert str(caught.value).startswith(str(path))  # the file is named too


def test_grid_given_as_a_number(tmp_path: Path) -> None:
    text = 'grid = 5\n' + changed("[grid]\nrows = 20\ncols = 20\ncell_size_m = 2.0\n", "")
    with pytest.raises(ScenarioError, match=r"grid: must be a table \[grid\], got 5 \(an integer\)"):
        load_scenario(write(tmp_path, text))


def test_weather_given_as_one_table(tmp_path: Path) -> None:
    head, _, tail = VALID.partition("[[weather]]")
    tail = tail.split("[[ignition]]", 1)[1]
    text = head + "[weather]\ntime_s = 0.0\nwind_speed_mps = 1.0\nwind_from_deg = 0.0\n\n[[ignition]]" + tail
    with pytest.raises(ScenarioError, match=r"weather: must be an array of tables \[\[weather\]\]"):
        load_scenario(write(tmp_path, text))


@pytest.mark.parametrize(("key", "message"), [("weather", r"\[\[weather\]\]: at least one"),
                                              ("ignition", r"\[\[ignition\]\]: at least one")])  # fmt: skip
def test_empty_streams(tmp_path: Path, key: str, message: str) -> None:
    text = "\n".join(line for line in VALID.splitlines() if not line.startswith("name"))
    blocks = text.split("\n\n")
    kept = [block for block in blocks if not block.startswith(f"[[{key}]]")]
    with pytest.raises(ScenarioError, match=message):
        load_scenario(write(tmp_path, f'name = "tiny"\n{key} = []\n' + "\n\n".join(kept)))


def test_missing_file_lists_the_builtins(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.toml"
    with pytest.raises(ScenarioError) as caught:
        load_scenario(missing)
    message = str(caught.value)
    assert str(missing) in message and "paper-260, paper-table3, paper-60" in message


def test_unknown_name_lists_the_builtins() -> None:
    with pytest.raises(ScenarioError, match=r"'paper-2600'.*built-ins: paper-260, paper-table3, paper-60"):
        load_scenario("paper-2600")


def test_not_toml(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="is not valid TOML"):
        load_scenario(write(tmp_path, "rows = = 3\n"))


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.toml"
    path.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(ScenarioError, match="is not UTF-8 text"):
        load_scenario(path)


def test_directory_is_unreadable(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="cannot read scenario file"):
        load_scenario(tmp_path)


def test_scenario_error_is_a_firedevs_input_error() -> None:
    # The CLI turns every FiredevsError into a message and exit 2; ValueError for library callers.
    with pytest.raises(ValueError):
        load_scenario("no-such-scenario")


# --- Scenarios built in Python are checked alike --------------------------------------------------------


def base() -> Scenario:
    return BUILTIN_SCENARIOS["paper-60"]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"grid": Grid(0, 60, 1.0)}, "[grid] rows: must be an integer >= 1"),
        ({"grid": Grid(60, 60, -1.0)}, "[grid] cell_size_m: must be > 0"),
        ({"grid": (60, 60, 1.0)}, "[grid]: must be a Grid"),
        ({"fuel_model": 100}, "[fuel] model: no fuel model has code 100"),
        ({"fuel_model": True}, "[fuel] model: must be an integer"),
        ({"moisture": FuelMoisture([0.03, 0.04], 0.04, 0.05, 0.7, 1.0)}, "[moisture] dead_1h: must be one number"),
        ({"terrain": Terrain(95.0, 0.0)}, "[terrain] slope_deg: must be < 90"),
        ({"weather": ()}, "[[weather]]: at least one"),
        ({"weather": (WeatherEntry(0.0, 1.0, 0.0), WeatherEntry(0.0, 2.0, 0.0))}, "[[weather]] 2: time_s"),
        ({"weather": ((0.0, 1.0, 0.0),)}, "[[weather]] 1: must be a WeatherEntry"),
        ({"ignitions": (Ignition(60, 0, 0.0),)}, "[[ignition]] 1: row 60 is outside the grid (rows 0..59)"),
        ({"ignitions": (Ignition(1, 1, float("nan")),)}, "[[ignition]] 1: time_s: must be a finite number"),
        ({"nonflammable": ((30, 30),)}, "[[ignition]] 1: cell (row 30, col 30) is nonflammable"),
        ({"nonflammable": ((-1, 30),)}, "[nonflammable] cells 1: row -1 is outside the grid"),
        ({"until_s": 0.0}, "[run] until_s: must be > 0"),
        ({"report_times_s": (900.0, 300.0)}, "[run] report_times_s 2"),
        ({"length_to_breadth": 0.9}, "[run] length_to_breadth: must be >= 1"),
        ({"name": "paper 60"}, "name: must be"),
    ],
)
def test_constructor_checks(change: dict[str, object], message: str) -> None:
    with pytest.raises(ScenarioError) as caught:
        dataclasses.replace(base(), **change)
    assert message in str(caught.value)


def test_constructor_normalises() -> None:
    scenario = dataclasses.replace(
        base(),
        terrain=Terrain(slope_deg=5, aspect_deg=-1e-20),  # rounds to 360 under %: must come out as 0
        weather=[WeatherEntry(0, 1, -90)],
        nonflammable=[(5, 5), [1, 2], (5, 5)],
        report_times_s=[1, 2],
    )
    assert scenario.terrain == Terrain(5.0, 0.0) and isinstance(scenario.terrain.slope_deg, float)
    assert scenario.weather == (WeatherEntry(0.0, 1.0, 270.0),)
    assert scenario.nonflammable == ((1, 2), (5, 5))
    assert scenario.report_times_s == (1.0, 2.0)
    hash(scenario)  # usable as a cache key


@pytest.mark.parametrize("form", Form, ids=lambda f: f.value)
def test_a_time_of_minus_zero_is_read_as_zero(form: Form) -> None:
    """-0.0 passes ``>= 0``; read as given, the coupled form reported an arrival of -0.0 where the
    atomic form, whose slots keep -0.0 for a claim at 0 s, reports 0.0 (their CSV and GeoTIFF outputs
    differed). Catches a scenario that keeps the sign of a zero time."""
    scenario = dataclasses.replace(base(), ignitions=[Ignition(1, 1, -0.0)], weather=[WeatherEntry(-0.0, 1, 0)],
                                   report_times_s=[-0.0])  # fmt: skip
    times = (scenario.ignitions[0].time_s, scenario.weather[0].time_s, scenario.report_times_s[0])
    assert times == (0.0, 0.0, 0.0) and not any(math.copysign(1.0, t) < 0 for t in times)
    arrival = simulate(dataclasses.replace(scenario, until_s=1.0), form).arrival_time_s[1, 1]
    assert arrival == 0.0 and math.copysign(1.0, arrival) > 0


# --- Built-ins -------------------------------------------------------------------------------------------


def test_paper_260_is_the_spec_validation_run() -> None:
    scenario = load_scenario("paper-260")
    assert scenario is BUILTIN_SCENARIOS["paper-260"]
    assert scenario.grid == Grid(260, 260, 1.0)
    assert scenario.fuel_model == 1 and scenario.moisture.dead_1h == 0.03
    assert scenario.weather == (WeatherEntry(0.0, 1.0, 0.0),)
    assert scenario.terrain == Terrain(16.7, 0.0)
    assert scenario.ignitions == (Ignition(row=30, col=130, time_s=0.0),)  # cell(130, 30) as (col, row)
    assert scenario.report_times_s == (300.0, 900.0, 1200.0, 3184.0)
    assert scenario.until_s is None and scenario.length_to_breadth is None


def test_paper_table3_differs_only_by_its_ratio() -> None:
    table3 = BUILTIN_SCENARIOS["paper-table3"]
    assert table3.length_to_breadth == 1.5
    assert dataclasses.replace(table3, name="paper-260", length_to_breadth=None) == BUILTIN_SCENARIOS["paper-260"]


def test_paper_60() -> None:
    scenario = BUILTIN_SCENARIOS["paper-60"]
    assert scenario.grid == Grid(60, 60, 1.0) and scenario.ignitions == (Ignition(30, 30, 0.0),)
    assert scenario.report_times_s == (300.0, 900.0, 1600.0)


@pytest.mark.parametrize("name", list(BUILTIN_SCENARIOS))
def test_builtins_round_trip(tmp_path: Path, name: str) -> None:
    scenario = BUILTIN_SCENARIOS[name]
    assert load_scenario(write(tmp_path, scenario_to_toml(scenario))) == scenario


def test_full_file_round_trips(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, VALID))
    again = tmp_path / "again"
    again.mkdir()
    assert load_scenario(write(again, scenario_to_toml(scenario))) == scenario


def test_form_values() -> None:
    assert Form("atomic") is Form.ATOMIC and Form("coupled") is Form.COUPLED


finite = st.floats(allow_nan=False, allow_infinity=False)


@st.composite
def scenarios(draw: st.DrawFn) -> Scenario:
    rows, cols = draw(st.integers(1, 50)), draw(st.integers(1, 50))
    cell = st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1))
    blocked = draw(st.lists(cell, max_size=5))
    ignitions = draw(st.lists(cell.filter(lambda c: c not in blocked), min_size=1, max_size=3))
    gaps = draw(st.lists(st.floats(1e-6, 1e6), max_size=3))
    times = [0.0]
    for gap in gaps:
        times.append(times[-1] + gap)
    report = sorted(set(draw(st.lists(st.floats(0.0, 1e7), max_size=4))))
    height = draw(st.sampled_from(WindHeight))
    factor = None if height is WindHeight.MIDFLAME else draw(st.none() | st.floats(1e-3, 1.0))
    return Scenario(
        name=draw(st.from_regex(r"[a-z0-9][a-z0-9._-]{0,10}", fullmatch=True)),
        grid=Grid(rows, cols, draw(st.floats(1e-3, 1e3))),
        fuel_model=draw(st.sampled_from([1, 2, 4, 10, 98, 101, 165, 204])),
        moisture=FuelMoisture(*draw(st.lists(st.floats(0.0, 3.0), min_size=5, max_size=5))),
        terrain=Terrain(draw(st.floats(0.0, 89.9)), draw(finite)),
        weather=tuple(WeatherEntry(t, draw(st.floats(0.0, 50.0)), draw(finite)) for t in times),
        ignitions=tuple(Ignition(r, c, draw(st.floats(0.0, 1e6))) for r, c in ignitions),
        nonflammable=tuple(blocked),
        until_s=draw(st.none() | st.floats(1e7, 1e8)),
        report_times_s=tuple(report),
        length_to_breadth=draw(st.none() | st.floats(1.0, 10.0)),
        wind_height=height,
        wind_adjustment_factor=factor,
        wind_limit=draw(st.sampled_from(WindLimit)),
        herbaceous_transfer=draw(st.sampled_from(HerbaceousTransfer)),
    )


@settings(derandomize=True, max_examples=200, deadline=None)  # derandomize: the same examples every run
@given(scenarios())
def test_generated_scenarios_round_trip(scenario: Scenario) -> None:
    # Every float is written by repr, so it must read back bit for bit: exact equality, no tolerance.
    assert scenario_from_dict(tomllib.loads(scenario_to_toml(scenario))) == scenario


def test_neighbourhood_option() -> None:
    """[run] neighbourhood takes 8, 16 or 24, round-trips through the TOML writer, and refuses anything else
    naming the key."""
    document = tomllib.loads(scenario_to_toml(BUILTIN_SCENARIOS["paper-60"]))
    assert scenario_from_dict(document).neighbourhood is Neighbourhood.MOORE_8
    document.setdefault("run", {})["neighbourhood"] = 16
    scenario = scenario_from_dict(document)
    assert scenario.neighbourhood is Neighbourhood.KNIGHT_16
    assert scenario_from_dict(tomllib.loads(scenario_to_toml(scenario))).neighbourhood is Neighbourhood.KNIGHT_16
    for bad in (12, "16", True, 16.0):
        document["run"]["neighbourhood"] = bad
        with pytest.raises(ScenarioError, match=r"\[run\] neighbourhood"):
            scenario_from_dict(document)
