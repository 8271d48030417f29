"""FARSITE projects as scenarios, from tiny project files written into tmp_path: what is read, in which units,
what is warned about, per-entry moistures in the rates, the TOML form, and bad input through the real CLI
(exit 2, a message naming the file, no output directory)."""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
import shapely

from firedevs.cli import main
from firedevs.cli._progress import ProgressBar
from firedevs.errors import DataFileError, ScenarioError
from firedevs.fire import DeadMoistureModel, FuelMoisture, surface_fire
from firedevs.forest.farsite_project import farsite_scenario, load_scenario_with_warnings
from firedevs.forest.rates import landscape_rates
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, load_scenario, scenario_to_toml

from ..gis.vector_files import write_vector
from .farsite_projects import CELL, COLS, RAWS, ROWS, map_point, project

MPH_TO_MPS = 0.44704  # 1 mile (1609.344 m) per hour, exact by definition


def test_a_project_reads_as_a_scenario_in_si_units(tmp_path: Path) -> None:
    files = project(tmp_path, extra="FARSITE_SPOT_PROBABILITY: 0.05\n")
    built = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"],
                             dead_moisture=DeadMoistureModel.NONE)  # fmt: skip
    scenario = built.scenario
    assert (scenario.grid.rows, scenario.grid.cols, scenario.grid.cell_size_m) == (ROWS, COLS, CELL)
    assert scenario.until_s == 3 * 3600.0
    assert scenario.report_times_s == (3600.0, 7200.0, 10800.0)
    assert [(e.time_s, e.wind_from_deg) for e in scenario.weather] == [(0.0, 0.0), (3600.0, 90.0), (7200.0, 180.0)]
    # 3 and 6 mph, 20-ft winds: the conversion is exact, so only float rounding separates them.
    np.testing.assert_allclose([e.wind_speed_mps for e in scenario.weather],
                               [3 * MPH_TO_MPS, 6 * MPH_TO_MPS, 3 * MPH_TO_MPS], rtol=1e-12)  # fmt: skip
    assert scenario.wind_height.value == "20ft" and scenario.wind_adjustment_factor is None
    assert [(i.row, i.col, i.time_s) for i in scenario.ignitions] == [(10, 5, 0.0)]
    assert scenario.moisture == FuelMoisture(0.03, 0.04, 0.06, 0.70, 1.00)
    assert all(entry.moisture is None for entry in scenario.weather)
    joined = "\n".join(built.warnings)
    assert "spotting" in joined and "dead fuel moisture conditioning" in joined  # held moistures are warned of


def test_nelson_moistures_at_each_interval_middle(tmp_path: Path) -> None:
    """Each entry carries the conditioned moistures at the middle of its hour.  Oracle without the stick
    model: FARSITE's 1-h rule (4 E + M10) / 5 starts from E = the input 1-h 3 % and M10 = 4 %, so the first
    half hour's 1-h lies between 3.2 % and 4 % (docs/farsite.md); live moistures stay as given.  Catches
    moistures taken at the entry's start (3.2 % exactly) or never conditioned (3 %)."""
    files = project(tmp_path)
    built = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"])
    moistures = [entry.moisture for entry in built.scenario.weather]
    assert all(m is not None for m in moistures)
    assert 0.032 < moistures[0].dead_1h < 0.040
    assert moistures[0].live_herb == 0.70 and moistures[0].live_woody == 1.00
    assert all(0.02 <= m.dead_1h < 0.10 for m in moistures)
    assert not any("conditioning" in w for w in built.warnings)  # it is modelled now


def test_the_rates_burn_each_entry_s_own_moisture(tmp_path: Path) -> None:
    """The table's head rate under each entry is behave's (firedevs.fire.surface_fire) for that entry's
    moisture; catches a table built from the scenario's one moisture for every entry."""
    files = project(tmp_path)
    scenario = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"]).scenario
    rates = landscape_rates(scenario)
    for k, entry in enumerate(scenario.weather):
        expected = surface_fire(1, entry.moisture, entry.wind_speed_mps, entry.wind_from_deg, 0.0, 0.0,
                                scenario.spread_options())  # fmt: skip
        assert rates.ros_max_mps[k, 0] == pytest.approx(expected.ros_max_mps, rel=1e-12)  # the same float64 arithmetic
    # And the moistures matter: a wetter 1-h than the inputs file's 3 % gives a slower fire than it would.
    dry = surface_fire(1, scenario.moisture, scenario.weather[0].wind_speed_mps, 0.0, 0.0, 0.0, scenario.spread_options())
    assert rates.ros_max_mps[0, 0] < dry.ros_max_mps


def test_the_toml_form_gives_the_same_scenario_and_round_trips(tmp_path: Path) -> None:
    files = project(tmp_path)
    road = shapely.LineString([map_point(0.5, 3.5), map_point(29.5, 3.5)])
    barrier = write_vector(tmp_path / "road.shp", [road])
    toml = tmp_path / "fire.toml"
    toml.write_text(f'name = "tiny"\n[farsite]\ninput = "project.input"\nlcp = "land.lcp"\nignition = "ignition.shp"\n'
                    '[moisture]\nmodel = "farsite-nelson-2000"\n[[barrier]]\npath = "road.shp"\n')  # fmt: skip
    loaded, warnings = load_scenario_with_warnings(toml)
    direct = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"], barriers=[barrier],
                              name="tiny")  # fmt: skip
    assert loaded == direct.scenario and warnings == direct.warnings
    assert {(3, c) for c in range(COLS)} <= set(loaded.nonflammable)  # the road's cells (row 3, every column)
    assert loaded == load_scenario(toml)
    written = tmp_path / "written.toml"
    written.write_text(scenario_to_toml(loaded))
    assert load_scenario(written) == loaded  # per-entry moistures written and read back bit for bit


def test_a_barrier_stops_the_fire(tmp_path: Path) -> None:
    """A road across the grid north of the ignition: nothing north of it burns, though the wind turns."""
    files = project(tmp_path)
    line = shapely.LineString([map_point(0.0, 3.5), map_point(30.0, 8.7)])
    road = write_vector(tmp_path / "road.shp", [line])
    scenario = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"], barriers=[road]).scenario
    result = simulate(scenario, Form.ATOMIC)
    burned = ~np.isnan(result.arrival_time_s)
    blocked = {cell for cell in scenario.nonflammable}
    assert burned.sum() > 50
    assert not burned[:3].any()  # north of the line everywhere
    assert not any(burned[r, c] for r, c in blocked)


def test_both_forms_agree_on_a_project_with_turning_winds_and_conditioned_moistures(tmp_path: Path) -> None:
    """The coupled cells read the same per-entry table as the atomic form: their arrival times agree to the
    bit, catching a form that falls back to the scenario's one moisture."""
    files = project(tmp_path)
    scenario = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"]).scenario
    coupled = simulate(scenario, Form.COUPLED)
    atomic = simulate(scenario, Form.ATOMIC)
    np.testing.assert_array_equal(coupled.arrival_time_s, atomic.arrival_time_s)
    held = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"],
                            dead_moisture=DeadMoistureModel.NONE).scenario  # fmt: skip
    assert np.count_nonzero(~np.isnan(simulate(held, Form.ATOMIC).arrival_time_s)) > np.count_nonzero(
        ~np.isnan(atomic.arrival_time_s))  # the drier inputs file's moistures burn more


def test_the_progress_bar_is_fed_and_changes_nothing(tmp_path: Path) -> None:
    """Slicing the run for the bar must not change one arrival time; the bar (drawn at every call with a
    clock that jumps 10 s a call) sees the simulated time grow to the end."""
    files = project(tmp_path)
    scenario = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"]).scenario
    ticks = iter(range(0, 10**6, 10))
    stream = io.StringIO()
    bar = ProgressBar(total_cells=scenario.cells, until_s=scenario.until_s, stream=stream, enabled=True,
                      clock=lambda: float(next(ticks)))  # fmt: skip
    with_bar = simulate(scenario, Form.ATOMIC, progress=bar)
    plain = simulate(scenario, Form.ATOMIC)
    np.testing.assert_array_equal(with_bar.arrival_time_s, plain.arrival_time_s)
    drawn = stream.getvalue()
    assert "cells burned" in drawn and f"of {scenario.until_s:.0f} s" in drawn


def _cli(tmp_path: Path, files: dict[str, Path], *extra: str) -> tuple[int, Path]:
    out = tmp_path / "out"
    code = main(["run", "--farsite", str(files["input"]), "--lcp", str(files["lcp"]),
                 "--ignition", str(files["ignition"]), "--out", str(out), "--quiet", *extra])  # fmt: skip
    return code, out


def test_cli_runs_a_project_and_warns(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    files = project(tmp_path, extra="FARSITE_ACCELERATION_ON: 1\n")
    code, out = _cli(tmp_path, files)
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "firedevs: warning:" in captured.err and "acceleration" in captured.err
    assert (out / "arrival_time.asc").is_file() and (out / "perimeters.geojson").is_file()


def test_compare_warns_of_a_project_file_as_run_does(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A scenario file with a [farsite] table gives `compare` the project's warnings too: it loaded the
    scenario without them, so what firedevs does not model went unsaid (found by review)."""
    project(tmp_path, extra="FARSITE_ACCELERATION_ON: 1\n")
    toml = tmp_path / "fire.toml"
    toml.write_text('name = "tiny"\n[farsite]\ninput = "project.input"\nlcp = "land.lcp"\nignition = "ignition.shp"\n')
    code = main(["compare", str(toml), "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "firedevs: warning:" in captured.err and "acceleration" in captured.err
    assert json.loads(captured.out)["identical"] is True


@pytest.mark.parametrize(
    ("case", "expected"),
    [
        ("no weather stream", r"project\.input.*(weather|RAWS)"),
        ("bad raws line", r"weather\.raws.*line 5"),
        ("ignition outside", r"ignition\.shp: feature 0 lies outside the landscape"),
        ("missing prj", r"ignition\.shp: the file has no coordinate reference system"),
    ],
)
def test_cli_bad_input_exits_2_naming_the_file_with_no_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str, expected: str
) -> None:
    files = project(tmp_path)
    if case == "no weather stream":
        files["input"].write_text(files["input"].read_text().replace("RAWS_FILE: C:/elsewhere/weather.raws\n", ""))
    elif case == "bad raws line":
        bad = RAWS.replace("2013 4 26 1300 77 25 0.00 6 90 25", "2013 4 26 1300 77 25 x 6 90 25")  # line 5
        (tmp_path / "weather.raws").write_text(bad)
    elif case == "ignition outside":
        write_vector(files["ignition"], [shapely.Point(map_point(40.0, 10.0))])
    else:
        files["ignition"].with_suffix(".prj").unlink()
    code, out = _cli(tmp_path, files)
    error = capsys.readouterr().err
    assert code == 2
    assert error.startswith("firedevs: error:")
    assert re.search(expected, error), error
    assert not out.exists() and not list(tmp_path.glob(".out*"))


def test_an_ignition_in_another_crs_is_reprojected(tmp_path: Path) -> None:
    """The ignition point written in WGS 84 lights the same cell as written in the landscape's CRS
    (the oracle is pyproj's own transformation of the cell centre, done here)."""
    import pyproj

    files = project(tmp_path)
    to_wgs84 = pyproj.Transformer.from_crs(5070, 4326, always_xy=True)
    lon, lat = to_wgs84.transform(*map_point(5.5, 10.5))
    geographic = write_vector(tmp_path / "wgs84.shp", [shapely.Point(lon, lat)], crs="EPSG:4326")
    scenario = farsite_scenario(files["input"], lcp=files["lcp"], ignition=geographic).scenario
    assert [(i.row, i.col) for i in scenario.ignitions] == [(10, 5)]


def test_a_missing_landscape_is_refused(tmp_path: Path) -> None:
    files = project(tmp_path)
    with pytest.raises(DataFileError, match="needs its landscape"):
        farsite_scenario(files["input"], ignition=files["ignition"])


def test_barriers_and_the_moisture_model_key_in_an_ordinary_scenario(tmp_path: Path) -> None:
    """[[barrier]] works with a plain [landscape]; a conditioning model needs a [farsite] project's
    weather stream and is refused elsewhere, naming the key."""
    files = project(tmp_path)
    write_vector(tmp_path / "road.shp", [shapely.LineString([map_point(0.5, 3.5), map_point(29.5, 3.5)])])
    body = ('name = "plain"\n[landscape]\nlcp = "land.lcp"\n[moisture]\nMODEL'
            "dead_1h = 0.03\ndead_10h = 0.04\ndead_100h = 0.06\nlive_herb = 0.7\nlive_woody = 1.0\n"
            "[[weather]]\ntime_s = 0\nwind_speed_mps = 1.0\nwind_from_deg = 0\n"
            "[[ignition]]\nrow = 10\ncol = 5\ntime_s = 0\n[[barrier]]\npath = \"road.shp\"\n")  # fmt: skip
    plain = tmp_path / "plain.toml"
    plain.write_text(body.replace("MODEL", 'model = "none"\n'))
    scenario = load_scenario(plain)
    assert scenario.nonflammable == tuple((3, c) for c in range(COLS))
    plain.write_text(body.replace("MODEL", 'model = "farsite-nelson-2000"\n'))
    with pytest.raises(ScenarioError, match=r"\[moisture\] model: 'farsite-nelson-2000' .* needs a \[farsite\] project"):
        load_scenario(plain)
    assert files["lcp"].is_file()


def test_several_moisture_lines_the_most_common_fuel_s_is_burnt_and_the_others_named(tmp_path: Path) -> None:
    fuel = np.ones((ROWS, COLS), dtype=np.int16)
    fuel[:, 20:] = 2  # a third of the cells are fuel model 2, with a line of its own
    files = project(tmp_path, moistures="2\n1 3 4 6 70 100\n2 5 6 8 70 100\n", fuel=fuel)
    built = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"],
                             dead_moisture=DeadMoistureModel.NONE)  # fmt: skip
    assert built.scenario.moisture == FuelMoisture(0.03, 0.04, 0.06, 0.70, 1.00)  # fuel model 1's line
    assert any("fuel models 2 moistures of their own" in w and "fuel model 1's" in w for w in built.warnings)
