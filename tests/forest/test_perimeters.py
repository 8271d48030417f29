"""Perimeters of a run and the run's ASCII arrival grid: which cells, which times, which coordinates."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import numpy as np
import pyogrio
import pyogrio.raw
import pyproj
import shapely

from firedevs.fire import FuelMoisture
from firedevs.forest.outputs import georeference, write_outputs
from firedevs.forest.perimeters import perimeter_times, perimeters
from firedevs.forest.scenario import Ignition, Scenario, WeatherEntry
from firedevs.gis import read_ascii_grid, read_lcp

from ..gis.rasters import CRS_UTM13, TRANSFORM, flatland_lcp, shared_data
from .results import ARRIVAL, CELL_M, ROWS, landscape_result, result


def _cells_box(row0: int, row1: int, col0: int, col1: int, cell: float, rows: int) -> shapely.Polygon:
    """The oracle, drawn by hand on the local grid: rows row0..row1-1, cols col0..col1-1 (row 0 north)."""
    return shapely.box(col0 * cell, (rows - row1) * cell, col1 * cell, (rows - row0) * cell)


def test_times_are_the_report_times_then_the_end() -> None:
    assert perimeter_times(result()) == [(12.5, False), (30.0, False), (75.0, True)]
    ended_early = dataclasses.replace(result(), end_time_s=20.0)
    assert perimeter_times(ended_early) == [(12.5, False), (30.0, False)]  # nothing after the last report
    no_reports = dataclasses.replace(result(), scenario=dataclasses.replace(result().scenario, report_times_s=()),
                                     snapshots={})  # fmt: skip
    assert perimeter_times(no_reports) == [(75.0, True)]


def test_perimeters_of_the_hand_made_fire() -> None:
    """At 12.5 s the burned cells are (0, 0..2) and (1, 0..1): an L of 5 cells; at 30 s 7 cells."""
    made = result()
    found = perimeters(made, georeference(made))
    first = found[0]
    expected = shapely.union_all([_cells_box(0, 1, 0, 3, CELL_M, ROWS), _cells_box(1, 2, 0, 2, CELL_M, ROWS)])
    assert shapely.equals(first.geometry, expected)
    assert (first.time_s, first.burned_cells, first.final) == (12.5, 5, False)
    assert first.burned_ha == made.burned_ha_at(12.5)
    assert [p.burned_cells for p in found] == [5, 7, 10]
    assert found[-1].geometry.area == np.count_nonzero(~np.isnan(ARRIVAL)) * CELL_M**2


def test_rectangle_fire_in_the_written_geojson(tmp_path: Path) -> None:
    """A rectangle of burned cells on a local grid, read back with pyogrio as a GIS would."""
    arrival = np.full((10, 12), np.nan)
    arrival[2:5, 3:9] = 5.0  # 3 x 6 cells, all at 5 s
    made = dataclasses.replace(result(), scenario=dataclasses.replace(
        result().scenario, grid=dataclasses.replace(result().scenario.grid, rows=10, cols=12), nonflammable=()),
        arrival_time_s=arrival, snapshots={}, end_time_s=40.0)  # fmt: skip
    write_outputs(made, tmp_path / "out")
    path = tmp_path / "out" / "perimeters.geojson"
    meta, _, wkb, fields = pyogrio.raw.read(path)
    assert list(meta["fields"]) == ["time_s", "elapsed_minutes", "burned_ha", "burned_cells", "final"]
    assert fields[0].tolist() == [12.5, 30.0, 40.0]
    assert fields[1].tolist() == [12.5 / 60, 0.5, 40.0 / 60]
    assert fields[3].tolist() == [18, 18, 18]
    for geometry in shapely.from_wkb(wkb):
        assert shapely.equals(geometry, _cells_box(2, 5, 3, 9, CELL_M, 10))
    document = json.loads(path.read_text())
    assert "local grid coordinates" in document["description"]
    assert "not placed on the Earth" in pyproj.CRS(pyogrio.read_info(path)["crs"]).name


def test_landscape_perimeters_are_in_its_crs(tmp_path: Path) -> None:
    made = landscape_result(tmp_path)
    write_outputs(made, tmp_path / "out")
    path = tmp_path / "out" / "perimeters.geojson"
    assert pyogrio.read_info(path)["crs"] == "EPSG:32613"
    _, _, wkb, _ = pyogrio.raw.read(path)
    first = shapely.from_wkb(wkb[0])  # its one report time, 30 s: row 0, and (1, 0) and (1, 2) round water
    x0, y0 = TRANSFORM.c, TRANSFORM.f  # 30 m cells in UTM 13N, drawn by hand
    expected = shapely.union_all([shapely.box(x0, y0 - 30, x0 + 120, y0), shapely.box(x0, y0 - 60, x0 + 30, y0 - 30),
                                  shapely.box(x0 + 60, y0 - 60, x0 + 90, y0 - 30)])  # fmt: skip
    assert shapely.equals(first, expected)
    assert "landscape's CRS" in json.loads(path.read_text())["description"]


def test_ascii_arrival_grid_is_in_minutes_on_the_grid(tmp_path: Path) -> None:
    made = landscape_result(tmp_path)
    names = {path.name for path in write_outputs(made, tmp_path / "out")}
    assert {"arrival_time.asc", "arrival_time.prj"} <= names
    grid = read_ascii_grid(tmp_path / "out" / "arrival_time.asc")
    # Minutes to three decimals: within half a thousandth of a minute of seconds / 60.
    np.testing.assert_allclose(grid.values, made.arrival_time_s / 60.0, rtol=0.0, atol=0.0005 + 1e-12)
    np.testing.assert_array_equal(np.isnan(grid.values), np.isnan(made.arrival_time_s))
    assert grid.georef.transform == tuple(TRANSFORM)[:6]
    assert pyproj.CRS(grid.georef.crs_wkt) == pyproj.CRS(CRS_UTM13.to_wkt())
    assert "-9999.0" in (tmp_path / "out" / "arrival_time.asc").read_text()


def test_farsites_own_fire_on_its_landscape(tmp_path: Path) -> None:
    """FARSITE's flatland arrival times (shared/data) as a firedevs result on FARSITE's own LCP (custom
    Albers CRS, no EPSG code): our arrival_time.asc is FARSITE's file again, but for its '0.0' quirk, and
    the hourly perimeters lie on the landscape, in its CRS."""
    run = "flatland_centerIgnit_3mph0deg7hr_RAWS"
    farsite_path = shared_data("farsite-flatland", "outputs", run, f"{run}_ArrivalTime.asc")
    landscape = read_lcp(flatland_lcp())
    farsite = read_ascii_grid(farsite_path)
    hours = tuple(3600.0 * hour for hour in range(1, 7))
    scenario = Scenario(name="flatland", landscape=landscape, moisture=FuelMoisture(0.03, 0.04, 0.06, 0.7, 1.0),
                        weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(50, 50, 0.0),),
                        report_times_s=hours)  # fmt: skip
    arrival_s = farsite.values * 60.0
    made = dataclasses.replace(result(), scenario=scenario, arrival_time_s=arrival_s, snapshots={},
                               end_time_s=float(np.nanmax(arrival_s)),
                               ignited_cells=int(np.count_nonzero(~np.isnan(arrival_s))))  # fmt: skip
    write_outputs(made, tmp_path / "out")
    theirs = re.sub(r"(?m)(^| )0\.0(?= )", r"\g<1>00000.000", farsite_path.read_text())
    assert (tmp_path / "out" / "arrival_time.asc").read_text() == theirs
    path = tmp_path / "out" / "perimeters.geojson"
    assert pyproj.CRS(pyogrio.read_info(path)["crs"]) == pyproj.CRS(landscape.georef.crs_wkt)
    _, _, wkb, fields = pyogrio.raw.read(path)
    assert fields[0].tolist() == list(hours) + [made.end_time_s]
    landscape_box = shapely.box(20000.0, 20000.0, 23000.0, 23000.0)
    for geometry, time_s in zip(shapely.from_wkb(wkb), fields[0], strict=True):
        assert landscape_box.contains(geometry)
        assert geometry.area == np.count_nonzero(arrival_s <= time_s) * 30.0**2
