"""Fire perimeters: the burned cells at the report times (and at the end of the run) as polygons in map
coordinates, written as ``perimeters.geojson``.

A cell is inside the perimeter at time t when its arrival time is at or before t, as in the burned-area
curve; the polygons are traced by `firedevs.gis.mask_polygons` (rasterio.features.shapes) along cell
edges, with holes where unburned cells are enclosed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firedevs import units
from firedevs.forest.result import FireResult
from firedevs.gis import GeoReference, mask_polygons, write_polygons_geojson

PERIMETERS_FILE = "perimeters.geojson"


@dataclass(frozen=True)
class Perimeter:
    """The burned area at `time_s`: a shapely MultiPolygon in map coordinates, its cells and hectares.
    `final` marks the end of the run added after the report times."""

    time_s: float
    geometry: object
    burned_cells: int
    burned_ha: float
    final: bool


def perimeter_times(result: FireResult) -> list[tuple[float, bool]]:
    """The times (s) of the perimeters, each with whether it is the end of the run: the report times, then
    the end of the run when it is later than all of them (a run without report times still gets one)."""
    times = [(float(t), False) for t in result.scenario.report_times_s]
    if not times or result.end_time_s > times[-1][0]:
        times.append((float(result.end_time_s), True))
    return times


def perimeters(result: FireResult, georef: GeoReference) -> list[Perimeter]:
    """The fire's perimeters at `perimeter_times`; only those times are polygonised."""
    found = []
    for time_s, final in perimeter_times(result):
        burned = result.arrival_time_s <= time_s  # NaN (never ignited) compares false
        cells = int(np.count_nonzero(burned))
        found.append(Perimeter(time_s, mask_polygons(burned, georef), cells, result.burned_ha_at(time_s), final))
    return found


def write_perimeters(result: FireResult, directory: Path, georef: GeoReference, found: list[Perimeter]) -> str:
    """Write `found` as ``perimeters.geojson`` in `directory`; its name."""
    properties = [
        {"time_s": p.time_s, "elapsed_minutes": p.time_s / units.S_PER_MIN, "burned_ha": p.burned_ha,
         "burned_cells": p.burned_cells, "final": p.final}
        for p in found
    ]  # fmt: skip
    where = ("in the landscape's CRS" if georef.crs_wkt is not None else
             "in local grid coordinates (metres east of the west edge and north of the south edge of the grid, "
             "not placed on the Earth)")  # fmt: skip
    description = (f"firedevs fire perimeters of scenario {result.scenario.name} ({result.form.value} form), {where}: "
                   "the cells ignited at or before time_s (seconds since the start; elapsed_minutes the same in "
                   "minutes), traced along cell edges; final marks the end of the run")  # fmt: skip
    write_polygons_geojson(directory / PERIMETERS_FILE, [p.geometry for p in found], properties, georef,
                           description=description)  # fmt: skip
    return PERIMETERS_FILE
