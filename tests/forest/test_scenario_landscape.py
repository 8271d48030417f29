"""Scenarios on a landscape read from files, ignitions by map coordinates, and the [spread] options."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from firedevs.errors import DataFileError, ScenarioError
from firedevs.fire import FuelMoisture, HerbaceousTransfer, SpreadOptions, WindHeight, WindLimit, surface_fire
from firedevs.forest.scenario import (
    Grid,
    Ignition,
    Scenario,
    Terrain,
    WeatherEntry,
    load_scenario,
    scenario_to_toml,
)
from firedevs.gis import Landscape, SlopeUnits, read_geotiff_landscape

from ..gis.rasters import CELL_M, flatland_lcp, write_layers, write_tif
from .scenario_files import VALID, edited, landscape_keys, on_the_map

# 4 rows x 5 cols of 30 m; (1, 3) is water (98) and (3, 0) has no data.
FUEL = np.array([[1, 1, 2, 2, 2], [1, 1, 2, 98, 2], [101, 101, 102, 102, 102], [-9999, 101, 102, 102, 102]],
                dtype=np.int16)  # fmt: skip

REPORT_AT_60_S = "\n[run]\nreport_times_s = [60.0]\n"
LANDSCAPE_SCENARIO = on_the_map(landscape_keys("layers/"), run=REPORT_AT_60_S)


@pytest.fixture
def scenario_file(tmp_path: Path) -> Path:
    layers = tmp_path / "layers"
    layers.mkdir()
    write_tif(layers / "fuel.tif", FUEL, nodata=-9999)
    write_tif(layers / "slope.tif", np.full(FUEL.shape, 15, np.int16))
    write_tif(layers / "aspect.tif", np.full(FUEL.shape, 90, np.int16))
    path = tmp_path / "scenario.toml"
    path.write_text(LANDSCAPE_SCENARIO)
    return path


def test_landscape_gives_the_grid(scenario_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path.parent)  # the layers' paths are relative to the scenario file, not the cwd
    scenario = load_scenario(scenario_file)
    assert scenario.grid == Grid(4, 5, CELL_M) and scenario.fuel_model is None and scenario.terrain is None
    np.testing.assert_array_equal(scenario.landscape.fuel[:3], FUEL[:3])
    assert scenario.landscape.nonflammable_at(3, 0) and scenario.landscape.nonflammable_at(1, 3)
    # x 651075 is 75 m east of the west edge (col 2); y 4511640 is 60 m south of the north edge (row 2).
    assert scenario.ignitions == (Ignition(row=2, col=2, time_s=0.0),)
    assert scenario.cell_landscape() is scenario.landscape


def test_lcp_landscape(tmp_path: Path) -> None:
    lcp = flatland_lcp()
    text = on_the_map(f'lcp = "{lcp}"\n', run=REPORT_AT_60_S)
    # Flatland's grid starts at x 20000, y 23000 (its header), 30 m cells: (20045, 22955) is row 1, col 1.
    text = text.replace("x = 651075.0\ny = 4511640.0", "x = 20045.0\ny = 22955.0")
    path = tmp_path / "lcp.toml"
    path.write_text(text)
    scenario = load_scenario(path)
    assert scenario.grid == Grid(100, 100, 30.0) and scenario.landscape.slope_units is SlopeUnits.PERCENT
    assert scenario.ignitions[0] == Ignition(1, 1, 0.0)
    assert load_scenario(_written(scenario, tmp_path)) == scenario


def _written(scenario: Scenario, directory: Path) -> Path:
    path = directory / "written.toml"
    path.write_text(scenario_to_toml(scenario))
    return path


def test_round_trip_names_the_files_absolutely(scenario_file: Path, tmp_path: Path) -> None:
    scenario = load_scenario(scenario_file)
    text = scenario_to_toml(scenario)
    table = tomllib.loads(text)["landscape"]
    assert table == {"fuel": str(tmp_path / "layers" / "fuel.tif"), "slope": str(tmp_path / "layers" / "slope.tif"),
                     "aspect": str(tmp_path / "layers" / "aspect.tif"), "slope_units": "degrees"}  # fmt: skip
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    again = load_scenario(_written(scenario, elsewhere))
    assert again == scenario and hash(again) == hash(scenario)
    assert again.landscape is not scenario.landscape  # read again, and still equal: equality is by the files


def test_landscapes_built_in_memory_are_equal_only_to_themselves() -> None:
    landscape = Landscape.uniform(3, 3, 10.0, 1, 0.0, 0.0)
    made = dict(name="m", moisture=FuelMoisture(0.06, 0.07, 0.08, 0.6, 0.9),
                weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(1, 1, 0.0),))  # fmt: skip
    one = Scenario(landscape=landscape, **made)
    assert one == Scenario(landscape=landscape, **made)
    assert one != Scenario(landscape=Landscape.uniform(3, 3, 10.0, 1, 0.0, 0.0), **made)
    with pytest.raises(ScenarioError, match=r"\[landscape\]: this landscape was built in memory"):
        scenario_to_toml(one)


def test_a_path_with_quotes_and_backslashes_round_trips(tmp_path: Path) -> None:
    odd = tmp_path / 'we"ird\\dir'
    odd.mkdir()
    layers = write_layers(odd, FUEL[:3].copy())
    landscape = read_geotiff_landscape(layers["fuel"], layers["slope"], layers["aspect"], SlopeUnits.DEGREES)
    scenario = Scenario(name="odd", landscape=landscape, moisture=FuelMoisture(0.06, 0.07, 0.08, 0.6, 0.9),
                        weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(0, 0, 0.0),))  # fmt: skip
    assert load_scenario(_written(scenario, tmp_path)) == scenario


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("[moisture]", "[grid]\nrows = 4\ncols = 5\ncell_size_m = 30.0\n\n[moisture]",
         r"\[grid\]: a scenario with a \[landscape\] takes its grid"),
        ("[moisture]", "[fuel]\nmodel = 1\n\n[moisture]", r"\[fuel\]: .*remove \[fuel\]"),
        ("[moisture]", "[terrain]\nslope_deg = 0.0\naspect_deg = 0.0\n\n[moisture]", r"\[terrain\]"),
        ('slope_units = "degrees"\n', "", r"\[landscape\]: missing key 'slope_units'"),
        ('slope_units = "degrees"', 'slope_units = "radians"',
         r"\[landscape\] slope_units: must be one of 'degrees', 'percent', got 'radians'"),
        ('aspect = "layers/aspect.tif"', "aspect = 3", r"\[landscape\] aspect: must be a file path"),
        ('aspect = "layers/aspect.tif"', 'aspect = "layers/aspect.tif"\nlcp = "x.lcp"',
         r"\[landscape\]: unknown keys 'fuel', 'slope', 'slope_units', 'aspect' \(expected: lcp\)"),
        ('aspect = "layers/aspect.tif"', 'aspect = "layers/aspect.tif"\ncanopy = "c.tif"', "unknown key 'canopy'"),
        ("x = 651075.0\ny = 4511640.0", "x = 651075.0\ny = 4511640.0\nrow = 1",
         r"\[\[ignition\]\] 1: give either row and col, or x and y"),
        ("x = 651075.0\ny = 4511640.0", "x = 651075.0", r"\[\[ignition\]\] 1: give either"),
        ("x = 651075.0", "x = 650999.0",
         r"\[\[ignition\]\] 1: x 650999, y 4511640 is outside the landscape \(x from 651000 to 651150, "
         r"y from 4511580 to 4511700"),
        ("x = 651075.0", "x = 651150.0", "is outside the landscape"),  # the east edge belongs to no cell
        ("x = 651075.0\ny = 4511640.0", "x = 651105.0\ny = 4511670.0",
         r"\[\[ignition\]\] 1: cell \(row 1, col 3\) is nonflammable in the landscape's fuel layer \(code 98"),
        ("x = 651075.0\ny = 4511640.0", "row = 3\ncol = 0", r"cell \(row 3, col 0\) is nonflammable .*code -1"),
        ("x = 651075.0", 'x = "east"', r"\[\[ignition\]\] 1: x: must be a number"),
    ],
)
def test_bad_landscape_scenario_names_the_key(scenario_file: Path, old: str, new: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        load_scenario(edited(scenario_file, old, new))


def test_map_coordinates_need_a_landscape(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(VALID.replace("row = 10\ncol = 10", "x = 10.0\ny = 10.0"))
    with pytest.raises(ScenarioError, match=r"\[\[ignition\]\] 1: x and y are map coordinates and need a \["):
        load_scenario(path)


def test_unreadable_layer_names_the_scenario_and_the_layer_file(scenario_file: Path) -> None:
    slope = scenario_file.parent / "layers" / "slope.tif"
    slope.write_bytes(b"\x00" * 64)
    with pytest.raises(DataFileError, match=rf"{scenario_file}: \[landscape\]: slope layer '{slope}': cannot read"):
        load_scenario(scenario_file)


def test_missing_layer(scenario_file: Path) -> None:
    (scenario_file.parent / "layers" / "aspect.tif").unlink()
    with pytest.raises(DataFileError, match="aspect layer .*aspect.tif': no such file"):
        load_scenario(scenario_file)


# --- [spread] ---------------------------------------------------------------------------------------------


def test_spread_options_default(scenario_file: Path) -> None:
    assert load_scenario(scenario_file).spread_options() == SpreadOptions()


def test_spread_options_are_mapped(scenario_file: Path) -> None:
    spread = '[spread]\nwind_height = "20ft"\nwind_adjustment_factor = 0.4\nwind_limit = "none"\n'
    edited(scenario_file, "[moisture]", spread + 'herbaceous_transfer = "behaveplus"\n\n[moisture]')
    scenario = load_scenario(scenario_file)
    assert scenario.spread_options() == SpreadOptions(wind_height=WindHeight.TWENTY_FOOT, wind_adjustment_factor=0.4,
                                                      wind_limit=WindLimit.NONE,
                                                      herbaceous_transfer=HerbaceousTransfer.BEHAVEPLUS)  # fmt: skip
    assert load_scenario(_written(scenario, scenario_file.parent)) == scenario


def test_ten_metre_winds(scenario_file: Path) -> None:
    edited(scenario_file, "[moisture]", '[spread]\nwind_height = "10m"\nwind_adjustment_factor = 0.5\n\n[moisture]')
    scenario = load_scenario(scenario_file)
    assert scenario.wind_height is WindHeight.TEN_METRE and scenario.weather[0].wind_speed_mps == 2.0
    # 2 m/s at 10 m is 2 / 1.15 m/s at 20 ft (FARSITE's factor), then half of it at midflame.
    fire = surface_fire(1, scenario.moisture, 2.0, 0.0, 0.0, 0.0, scenario.spread_options())
    assert fire.midflame_wind_mps == pytest.approx(2.0 / 1.15 * 0.5, rel=1e-15)
    assert load_scenario(_written(scenario, scenario_file.parent)) == scenario


def test_unsheltered_adjustment_from_the_fuel_depth() -> None:
    """20-ft winds without a factor are reduced by Albini and Baughman's unsheltered factor of the fuel
    depth, worked by hand for fuel model 1 (depth 1 ft): 1.83 / ln((20 + 0.36) / 0.13) = 0.36211."""
    scenario = Scenario(name="twenty-foot", grid=Grid(3, 3, 1.0), fuel_model=1, terrain=Terrain(0.0, 0.0),
                        moisture=FuelMoisture(0.06, 0.07, 0.08, 0.6, 0.9), weather=(WeatherEntry(0.0, 5.0, 0.0),),
                        ignitions=(Ignition(1, 1, 0.0),), wind_height=WindHeight.TWENTY_FOOT)  # fmt: skip
    fire = surface_fire(1, scenario.moisture, 5.0, 0.0, 0.0, 0.0, scenario.spread_options())
    hand = 1.83 / math.log((20.0 + 0.36) / 0.13)
    assert fire.midflame_wind_mps == pytest.approx(5.0 * hand, rel=1e-12)


@pytest.mark.parametrize(
    ("spread", "message"),
    [
        ("wind_adjustment_factor = 0.4", r"\[spread\] wind_adjustment_factor: applies to a 20-ft or 10-m wind, but the wind is already midflame"),
        ('wind_height = "20ft"\nwind_adjustment_factor = 1.5', r"wind_adjustment_factor: must be in \(0, 1\]"),
        ('wind_height = "20ft"\nwind_adjustment_factor = 0', r"wind_adjustment_factor: must be in \(0, 1\]"),
        ('wind_height = "2m"', r"\[spread\] wind_height: must be one of 'midflame', '20ft', '10m'"),
        ('wind_limit = "off"', r"\[spread\] wind_limit: must be one of 'none', 'rothermel-1972', 'andrews-2013'"),
        ("herbaceous_transfer = 1", r"\[spread\] herbaceous_transfer: must be one of"),
        ("wind = 3", r"\[spread\]: unknown key 'wind'"),
    ],
)
def test_bad_spread_options(scenario_file: Path, spread: str, message: str) -> None:
    edited(scenario_file, "[moisture]", f"[spread]\n{spread}\n\n[moisture]")
    with pytest.raises(ScenarioError, match=message):
        load_scenario(scenario_file)


def test_constructor_checks_the_options() -> None:
    base = load_scenario("paper-60")
    with pytest.raises(ScenarioError, match=r"\[spread\] wind_limit: must be a WindLimit"):
        dataclasses.replace(base, wind_limit="none")


def test_constructor_refuses_ignition_on_nonflammable_landscape_cell(tmp_path: Path) -> None:
    layers = write_layers(tmp_path, FUEL[:3].copy())
    landscape = read_geotiff_landscape(layers["fuel"], layers["slope"], layers["aspect"], SlopeUnits.DEGREES)
    with pytest.raises(ScenarioError, match=r"\[\[ignition\]\] 1: cell \(row 1, col 3\) is nonflammable"):
        Scenario(name="wet", landscape=landscape, moisture=FuelMoisture(0.06, 0.07, 0.08, 0.6, 0.9),
                 weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(1, 3, 0.0),))  # fmt: skip

