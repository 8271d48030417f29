"""Results and their files: burned area, the GeoTIFF, CSV, JSON and PNG maps, and the all-or-nothing write."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import tomllib
from pathlib import Path

import numpy as np
import pytest
import rasterio
from PIL import Image

from firedevs.errors import FiredevsError, InvalidInputError
from firedevs.fire import FuelMoisture, Neighbourhood, surface_fire
from firedevs.forest import outputs
from firedevs.forest.outputs import (
    PHASE_COLOURS,
    OutputError,
    check_output_dir,
    format_table,
    map_file_name,
    map_image,
    write_outputs,
)
from firedevs.forest.result import CellPhase, FireResult, burning_phase
from firedevs.forest.scenario import Form, Grid, load_scenario, scenario_to_toml
from firedevs.gis import SlopeUnits

from ..gis.rasters import CRS_UTM13, TRANSFORM
from .results import ARRIVAL, CELL_M, COLS, NAN, ROWS, SNAPSHOT_30, TWO_WINDS, landscape_result, result, scenario

CELL_HA = CELL_M**2 / 10_000.0  # 1 ha = 10,000 m^2


# --- FireResult ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("sent", "phase"),
    [(0, CellPhase.BURNING_FRONT), (1, CellPhase.BURNING_FRONT), (2, CellPhase.BURNING_2), (3, CellPhase.BURNING_2),
     (4, CellPhase.BURNING_3), (5, CellPhase.BURNING_3), (6, CellPhase.BURNING_4), (7, CellPhase.BURNING_5),
     (8, CellPhase.BURNING_5)],
)  # fmt: skip
def test_burning_phase(sent: int, phase: CellPhase) -> None:
    assert burning_phase(sent) is phase


def test_burning_phase_rejects_negative() -> None:
    with pytest.raises(InvalidInputError, match="messages_sent"):
        burning_phase(-1)


def test_burned_area() -> None:
    made = result()
    # Arrival <= t counts, NaN never does; the cell count times 4 m^2, in ha.
    assert made.burned_ha_at(-1.0) == 0.0
    assert made.burned_ha_at(0.0) == pytest.approx(1 * CELL_HA, rel=1e-15)  # rounding of one division only
    assert made.burned_ha_at(10.0) == pytest.approx(5 * CELL_HA, rel=1e-15)
    assert made.burned_ha_at(1e9) == pytest.approx(10 * CELL_HA, rel=1e-15)


def test_round_areas_stay_round() -> None:
    big = np.zeros((60, 60))
    made = dataclasses.replace(
        result(), scenario=dataclasses.replace(scenario(()), grid=Grid(60, 60, 1.0), nonflammable=()),
        arrival_time_s=big, snapshots={},
    )  # fmt: skip
    assert made.burned_ha_at(0.0) == 0.36  # 3600 m^2 exactly, as the nearest float to 0.36


def test_burned_area_series() -> None:
    series = result().burned_area_series()
    times = [t for t, _ in series]
    cells = [round(ha / CELL_HA) for _, ha in series]
    # One row per distinct arrival time, plus the report times 12.5 and 30 (an arrival time too, once).
    assert times == [0.0, 10.0, 12.5, 25.5, 30.0, 40.0, 50.0, 60.0]
    assert cells == [1, 5, 5, 6, 7, 8, 9, 10]


def test_series_of_a_fire_that_never_started() -> None:
    made = result(arrival_time_s=np.full((ROWS, COLS), NAN), ignited_cells=0)
    assert made.burned_area_series() == [(12.5, 0.0), (30.0, 0.0)]


def test_bytes_per_cell() -> None:
    assert result().bytes_per_cell == 10.0
    assert result(model_bytes=None).bytes_per_cell is None


def test_shapes_are_checked() -> None:
    with pytest.raises(InvalidInputError, match="arrival_time_s"):
        result(arrival_time_s=np.zeros((COLS, ROWS)))
    with pytest.raises(InvalidInputError, match="arrival_time_s"):
        result(arrival_time_s=ARRIVAL.astype(np.float32))
    with pytest.raises(InvalidInputError, match=r"snapshots\[30\]"):
        result(snapshots={30.0: SNAPSHOT_30.astype(np.int64)})


# --- Files -----------------------------------------------------------------------------------------------


def test_files_written(tmp_path: Path) -> None:
    out = tmp_path / "out"
    paths = write_outputs(result(), out)
    names = {"arrival_time.tif", "spread_rate.tif", "fireline_intensity.tif", "burned_area.csv", "summary.json",
             "scenario.toml", "map_t12.5.png", "map_t30.png", "arrival_time.asc", "perimeters.geojson",
             "arrival_time.png", "perimeters.png", "burned_area.png", "spread.gif"}
    assert {path.name for path in paths} == names
    assert all(path.parent == out and path.is_file() for path in paths)
    assert {path.name for path in out.iterdir()} == names
    assert [path.name for path in tmp_path.iterdir()] == ["out"]  # no staging directory left beside it


def test_geotiff(tmp_path: Path) -> None:
    write_outputs(result(), tmp_path / "out")
    with rasterio.open(tmp_path / "out" / "arrival_time.tif") as raster:
        assert (raster.height, raster.width, raster.count) == (ROWS, COLS, 1)
        assert raster.dtypes == ("float64",)
        assert raster.res == (CELL_M, CELL_M)
        assert math.isnan(raster.nodata)
        assert raster.crs is None
        values = raster.read(1)
        # Row 0 is north: the top edge is at y = rows * cell, and the north-west cell centre is row 0, col 0.
        assert raster.bounds == (0.0, 0.0, COLS * CELL_M, ROWS * CELL_M)
        assert raster.index(1.0, ROWS * CELL_M - 1.0) == (0, 0)
        assert raster.index(COLS * CELL_M - 1.0, 1.0) == (ROWS - 1, COLS - 1)
        assert raster.tags(1)["units"] == "s"
        assert raster.tags()["form"] == "atomic"
        masked = raster.read(1, masked=True)
    np.testing.assert_array_equal(values, ARRIVAL)  # NaN where NaN, bit-equal elsewhere: float64 kept as is
    assert masked.mask.tolist() == np.isnan(ARRIVAL).tolist()


def test_csv(tmp_path: Path) -> None:
    write_outputs(result(), tmp_path / "out")
    with open(tmp_path / "out" / "burned_area.csv", newline="") as stream:
        rows = list(csv.reader(stream))
    assert rows[0] == ["time_s", "burned_ha"]
    assert [(float(t), float(ha)) for t, ha in rows[1:]] == result().burned_area_series()  # repr: exact


def test_summary(tmp_path: Path) -> None:
    write_outputs(result(), tmp_path / "out")
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["scenario"] == "hand-made" and summary["form"] == "atomic"
    assert (summary["rows"], summary["cols"], summary["cell_size_m"]) == (ROWS, COLS, CELL_M)
    assert summary["ignited_cells"] == 10 and summary["end_time_s"] == 75.0
    assert summary["burned_ha_at"] == {"12.5": 5 * CELL_HA, "30": 7 * CELL_HA}
    assert summary["maps"] == {"12.5": "map_t12.5.png", "30": "map_t30.png"}
    assert summary["rasters"] == {"arrival_time_s": "arrival_time.tif", "spread_rate_mps": "spread_rate.tif",
                                  "fireline_intensity_kw_m": "fireline_intensity.tif"}
    assert (summary["wall_s"], summary["simulate_s"], summary["build_s"]) == (1.5, 1.0, 0.25)
    assert summary["compile_s"] == 0.0  # the hand-made result's default: it compiled nothing
    assert summary["peak_rss_mib"] == 123.4 and summary["bytes_per_cell"] == 10.0 and summary["model_bytes"] == 120
    assert summary["ascii_grids"] == {"arrival_time_min": "arrival_time.asc"}
    assert summary["perimeters"] == "perimeters.geojson"
    assert summary["pictures"] == {"arrival_time": "arrival_time.png", "perimeters": "perimeters.png",
                                   "burned_area": "burned_area.png", "spread": "spread.gif"}  # fmt: skip
    # Every file the summary names is there.
    named = [*summary["maps"].values(), *summary["rasters"].values(), *summary["ascii_grids"].values(),
             summary["perimeters"], *summary["pictures"].values()]  # fmt: skip
    assert all((tmp_path / "out" / name).is_file() for name in named)


def test_scenario_copy(tmp_path: Path) -> None:
    write_outputs(result(), tmp_path / "out")
    assert (tmp_path / "out" / "scenario.toml").read_text() == scenario_to_toml(scenario())


def test_map_colours(tmp_path: Path) -> None:
    write_outputs(result(), tmp_path / "out")
    with Image.open(tmp_path / "out" / "map_t30.png") as image:
        assert image.mode == "RGB"
        scale = 125  # ceil(500 / max(3, 4)): each cell a 125-pixel square
        assert image.size == (COLS * scale, ROWS * scale)
        for row in range(ROWS):
            for col in range(COLS):
                for dy, dx in ((0, 0), (scale - 1, scale - 1), (scale // 2, scale // 3)):
                    pixel = image.getpixel((col * scale + dx, row * scale + dy))
                    assert pixel == PHASE_COLOURS[CellPhase(SNAPSHOT_30[row, col])], (row, col)


def test_spec_colours() -> None:
    assert PHASE_COLOURS[CellPhase.BURNING_FRONT] == (255, 255, 0)  # yellow front
    assert PHASE_COLOURS[CellPhase.ASH] == (0, 0, 0)  # black ash
    assert len(set(PHASE_COLOURS.values())) == len(CellPhase)  # every phase told apart


def test_large_grids_are_not_enlarged() -> None:
    assert map_image(np.zeros((600, 700), dtype=np.uint8)).size == (700, 600)


def test_map_file_names() -> None:
    assert map_file_name(3184.0) == "map_t3184.png" and map_file_name(0.25) == "map_t0.25.png"


def test_table() -> None:
    table = format_table(result())
    assert "hand-made, atomic form: 3 x 4 cells of 2 m, 8 neighbours" in table
    assert f"{5 * CELL_HA:.4f}" in table and f"{7 * CELL_HA:.4f}" in table
    assert "75 s" in table and "10 of 12" in table and "123.4 MiB" in table and "10.0 bytes per cell" in table


def test_table_shows_the_compilation_apart() -> None:
    """A first run spends seconds in numba's compilation, which wall_s leaves out: the table says so, rather
    than a wall time of milliseconds for a command that took 25 s. Nothing is shown when nothing compiled."""
    lines = format_table(result(compile_s=8.25)).splitlines()
    assert any(line.split()[:3] == ["compilation", "8.250", "s"] for line in lines)
    assert not any(line.startswith("compilation") for line in format_table(result()).splitlines())


def test_table_keeps_late_times_apart() -> None:
    """Times late in a long fire keep their digits: printed with %g, report times 1e8 and 1e8 + 50 s and an
    end at 1e8 + 171.5 s all read '1e+08'. Early times keep the short form ('12.5', '75')."""
    late = (1e8, 1e8 + 50.0)
    ran = result(scenario=scenario(report_times=late), arrival_time_s=ARRIVAL + 1e8, end_time_s=1e8 + 171.5,
                 snapshots={t: SNAPSHOT_30 for t in late})  # fmt: skip
    rows = [line.split() for line in format_table(ran).splitlines()]
    assert ["100000000", f"{1 * CELL_HA:.4f}"] in rows and ["100000050", f"{9 * CELL_HA:.4f}"] in rows
    assert ["end", "time", "100000171.5", "s"] in rows
    early = [line.split() for line in format_table(result()).splitlines()]
    assert ["12.5", f"{5 * CELL_HA:.4f}"] in early and ["end", "time", "75", "s"] in early


@pytest.mark.parametrize("neighbourhood", list(Neighbourhood))
def test_table_names_the_neighbourhood(neighbourhood: Neighbourhood) -> None:
    """The table says which neighbourhood the run used (as `compare` and scenario.toml do), not always 8."""
    ran = result(scenario=dataclasses.replace(scenario(), neighbourhood=neighbourhood))
    assert format_table(ran).splitlines()[0].endswith(f"cells of 2 m, {int(neighbourhood)} neighbours")


# --- All or nothing --------------------------------------------------------------------------------------


def test_failing_writer_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*args: object) -> list[str]:
        raise OSError("disk full")

    monkeypatch.setattr(outputs, "_write_maps", fail)  # the last files written: all the others exist by then
    out = tmp_path / "new" / "deeper" / "out"
    with pytest.raises(OutputError, match="disk full"):
        write_outputs(result(), out)
    assert list(tmp_path.iterdir()) == []  # neither the output, its staging copy, nor the parents made for it


def test_image_save_failure_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*args: object, **kwargs: object) -> None:
        raise OSError("cannot encode")

    monkeypatch.setattr(Image.Image, "save", fail)
    with pytest.raises(OutputError):
        write_outputs(result(), tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


def test_raster_failure_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*args: object, **kwargs: object) -> None:
        raise rasterio.errors.RasterioError("GDAL says no")

    monkeypatch.setattr(rasterio, "open", fail)
    with pytest.raises(OutputError, match="GDAL says no"):
        write_outputs(result(), tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


def test_nan_in_summary_fails_cleanly(tmp_path: Path) -> None:
    with pytest.raises(ValueError):
        write_outputs(result(end_time_s=NAN), tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


def test_file_in_the_way(tmp_path: Path) -> None:
    (tmp_path / "out").write_text("mine")
    with pytest.raises(OutputError, match="is not a directory"):
        write_outputs(result(), tmp_path / "out")
    assert (tmp_path / "out").read_text() == "mine"
    assert [path.name for path in tmp_path.iterdir()] == ["out"]


def test_file_in_the_way_of_a_parent(tmp_path: Path) -> None:
    (tmp_path / "parent").write_text("mine")
    with pytest.raises(FiredevsError):
        write_outputs(result(), tmp_path / "parent" / "out")
    assert (tmp_path / "parent").read_text() == "mine"


def test_foreign_directory_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    with pytest.raises(OutputError, match="not a previous firedevs output"):
        check_output_dir(out)
    with pytest.raises(OutputError, match="not a previous firedevs output"):
        write_outputs(result(), out)
    assert [path.name for path in out.iterdir()] == ["thesis.tex"]
    assert [path.name for path in tmp_path.iterdir()] == ["out"]


def test_empty_directory_is_used(tmp_path: Path) -> None:
    (tmp_path / "out").mkdir()
    write_outputs(result(), tmp_path / "out")
    assert (tmp_path / "out" / "summary.json").is_file()


def test_previous_output_is_replaced(tmp_path: Path) -> None:
    out = tmp_path / "out"
    write_outputs(result(), out)
    later = dataclasses.replace(
        result(), scenario=scenario((40.0,)), snapshots={40.0: SNAPSHOT_30}, form=Form.COUPLED
    )
    write_outputs(later, out)
    assert json.loads((out / "summary.json").read_text())["form"] == "coupled"
    assert not (out / "map_t30.png").exists() and (out / "map_t40.png").is_file()  # nothing of the old left
    assert [path.name for path in tmp_path.iterdir()] == ["out"]


def test_failed_replacement_keeps_the_previous_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "out"
    write_outputs(result(), out)
    before = {path.name: path.read_bytes() for path in out.iterdir()}

    def fail(*args: object) -> list[str]:
        raise OSError("disk full")

    monkeypatch.setattr(outputs, "_write_maps", fail)
    with pytest.raises(OutputError):
        write_outputs(result(form=Form.COUPLED), out)
    assert {path.name: path.read_bytes() for path in out.iterdir()} == before
    assert [path.name for path in tmp_path.iterdir()] == ["out"]


def test_output_permissions_follow_the_umask(tmp_path: Path) -> None:
    previous = os.umask(0o022)
    try:
        write_outputs(result(), tmp_path / "out")
    finally:
        os.umask(previous)
    assert (tmp_path / "out").stat().st_mode & 0o777 == 0o755  # not mkdtemp's private 0700


# --- Head fire rasters and the landscape's georeference ------------------------------------------------------
# These share surface_fire's arithmetic (checked against behave in tests/fire); what they check is which
# inputs each cell gets: its own fuel, slope (converted from percent) and aspect, the weather in force at
# its arrival.  They catch the weather at time 0 used throughout, the entry before a change used at the
# very time of the change (searchsorted side="left"), rows and cols swapped, and percent read as degrees.

def test_head_fire_follows_the_weather_at_arrival(tmp_path: Path) -> None:
    made = dataclasses.replace(result(), scenario=dataclasses.replace(scenario(), weather=TWO_WINDS))
    rate, intensity = outputs.head_fire_at_ignition(made)
    assert rate.dtype == np.float32 and intensity.dtype == np.float32
    np.testing.assert_array_equal(np.isnan(rate), np.isnan(ARRIVAL))
    moisture = made.scenario.moisture
    before, after = (surface_fire(1, moisture, w.wind_speed_mps, w.wind_from_deg, 0.0, 0.0) for w in TWO_WINDS)
    assert before.ros_max_mps != pytest.approx(after.ros_max_mps, rel=0.1)  # the change is visible
    for (row, col), arrival in np.ndenumerate(ARRIVAL):
        if np.isnan(arrival):
            continue
        fire = before if arrival < 30.0 else after  # 30.0 itself is under the new weather
        # float32 keeps 7 digits: 1e-6 relative.
        assert rate[row, col] == pytest.approx(fire.ros_max_mps, rel=1e-6), (row, col)
        assert intensity[row, col] == pytest.approx(fire.fireline_intensity_kw_m, rel=1e-6), (row, col)


def test_head_fire_burns_the_moisture_of_the_entry_in_force() -> None:
    # A FARSITE project's entries carry conditioned moistures: the rasters must burn them, not the
    # scenario's (the scenario's moisture used throughout would make the wet entry as fast as the dry).
    wet = FuelMoisture(0.09, 0.10, 0.11, 0.7, 1.0)
    weather = (TWO_WINDS[0], dataclasses.replace(TWO_WINDS[1], moisture=wet))
    made = dataclasses.replace(result(), scenario=dataclasses.replace(scenario(), weather=weather))
    rate, _ = outputs.head_fire_at_ignition(made)
    before = surface_fire(1, made.scenario.moisture, 1.0, 0.0, 0.0, 0.0)
    after = surface_fire(1, wet, 3.0, 90.0, 0.0, 0.0)
    for (row, col), arrival in np.ndenumerate(ARRIVAL):
        if not np.isnan(arrival):
            fire = before if arrival < 30.0 else after
            assert rate[row, col] == pytest.approx(fire.ros_max_mps, rel=1e-6), (row, col)  # float32: 1e-6


def test_head_fire_rasters_are_written(tmp_path: Path) -> None:
    write_outputs(result(), tmp_path / "out")
    rate, intensity = outputs.head_fire_at_ignition(result())
    for name, expected, unit in (("spread_rate.tif", rate, "m/s"), ("fireline_intensity.tif", intensity, "kW/m")):
        with rasterio.open(tmp_path / "out" / name) as raster:
            np.testing.assert_array_equal(raster.read(1), expected)
            assert raster.descriptions[0].endswith(f"({unit})") and raster.tags(1)["units"] == unit
            assert raster.bounds == (0.0, 0.0, COLS * CELL_M, ROWS * CELL_M) and raster.crs is None


def test_landscape_outputs_carry_its_crs_and_transform(tmp_path: Path) -> None:
    made = landscape_result(tmp_path)
    write_outputs(made, tmp_path / "out")
    for name in ("arrival_time.tif", "spread_rate.tif", "fireline_intensity.tif"):
        with rasterio.open(tmp_path / "out" / name) as raster:
            assert raster.crs == CRS_UTM13 and raster.transform == TRANSFORM, name
    assert load_scenario(tmp_path / "out" / "scenario.toml") == made.scenario


def test_landscape_head_fire_is_each_cells_own(tmp_path: Path) -> None:
    made = landscape_result(tmp_path)
    rate, intensity = outputs.head_fire_at_ignition(made)
    landscape = made.scenario.landscape
    for (row, col), arrival in np.ndenumerate(made.arrival_time_s):
        if np.isnan(arrival):
            assert np.isnan(rate[row, col]) and np.isnan(intensity[row, col])
            continue
        weather = TWO_WINDS[1] if arrival >= 30.0 else TWO_WINDS[0]
        slope_deg = math.degrees(math.atan(landscape.slope[row, col] / 100.0))
        fire = surface_fire(int(landscape.fuel[row, col]), made.scenario.moisture, weather.wind_speed_mps,
                            weather.wind_from_deg, slope_deg, float(landscape.aspect_deg[row, col]))  # fmt: skip
        # float32 rasters keep 7 significant digits: 1e-6 relative.
        assert rate[row, col] == pytest.approx(fire.ros_max_mps, rel=1e-6), (row, col)
        assert intensity[row, col] == pytest.approx(fire.fireline_intensity_kw_m, rel=1e-6), (row, col)


def test_landscape_built_in_memory_is_written_beside_the_scenario(tmp_path: Path) -> None:
    made = landscape_result(tmp_path)
    read = made.scenario.landscape
    # Built in memory: uint8 fuel (no room for NO_FUEL), float64 slopes, and an elevation layer.
    in_memory = dataclasses.replace(read, fuel=read.fuel.astype(np.uint8), slope=read.slope.astype(np.float64),
                                    elevation_m=np.full(read.fuel.shape, 250, np.int16), source=None)  # fmt: skip
    made = dataclasses.replace(made, scenario=dataclasses.replace(made.scenario, landscape=in_memory))
    paths = write_outputs(made, tmp_path / "out")
    assert tomllib.loads((tmp_path / "out" / "scenario.toml").read_text())["landscape"] == {
        "fuel": "landscape/fuel.tif", "slope": "landscape/slope.tif", "aspect": "landscape/aspect.tif",
        "elevation": "landscape/elevation.tif", "slope_units": "percent"}  # fmt: skip
    (tmp_path / "out").rename(tmp_path / "moved")  # relative paths: the output may be moved as a whole
    again = load_scenario(tmp_path / "moved" / "scenario.toml").landscape
    for name in ("fuel", "slope", "aspect_deg", "elevation_m"):
        np.testing.assert_array_equal(getattr(again, name), getattr(in_memory, name))
    assert (again.slope.dtype, again.aspect_deg.dtype, again.elevation_m.dtype) == (np.float64, np.int16, np.int16)
    assert again.fuel.dtype == np.int16  # uint8 codes are read widened, to hold NO_FUEL
    assert again.georef == in_memory.georef and again.slope_units is SlopeUnits.PERCENT
    assert "landscape" not in {path.name for path in paths}  # the returned list names the files of DIR itself



def test_head_fire_by_blocks_of_rows(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Block by block (one row at a time here) gives the same rasters: catches a block's rows not shifted
    back to the grid's (every block written over the first rows)."""
    made = landscape_result(tmp_path)
    whole = outputs.head_fire_at_ignition(made)
    monkeypatch.setattr(outputs, "_FIRE_CHUNK_CELLS", 1)
    by_row = outputs.head_fire_at_ignition(made)
    for expected, got in zip(whole, by_row, strict=True):
        np.testing.assert_array_equal(got, expected)
    assert np.count_nonzero(~np.isnan(whole[0][1:])) > 0  # rows past the first do burn
