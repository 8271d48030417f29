"""A hand-made FireResult for the tests of outputs, maps and perimeters: a 3 x 4 grid whose arrival times,
maps at the report times and landscape are written by hand, so that every figure drawn from it can be
checked against numbers worked out without the model."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from firedevs.fire import FuelMoisture
from firedevs.forest.result import CellPhase, FireResult
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain, WeatherEntry
from firedevs.gis import SlopeUnits, read_geotiff_landscape

from ..gis.rasters import write_layers

NAN = math.nan
ROWS, COLS, CELL_M = 3, 4, 2.0  # not square, and cells of 2 m, so that rows/cols or sizes cannot be swapped

# Arrival times by hand: row 0 (north) burns first, one cell never ignites, (2, 3) is nonflammable.
ARRIVAL = np.array(
    [
        [0.0, 10.0, 10.0, 25.5],
        [10.0, 10.0, 30.0, NAN],
        [40.0, 50.0, 60.0, NAN],
    ]
)
U, N, F, B2, B3, B4, B5, A = (phase.value for phase in CellPhase)
SNAPSHOT_30 = np.array([[A, B5, B4, B3], [B2, F, F, U], [U, U, U, N]], dtype=np.uint8)
SNAPSHOT_12_5 = np.array([[B3, F, F, U], [F, F, U, U], [U, U, U, N]], dtype=np.uint8)

#: A wind of 1 m/s from the north, then from 30 s one of 3 m/s from the east: a change mid-fire.
TWO_WINDS = (WeatherEntry(0.0, 1.0, 0.0), WeatherEntry(30.0, 3.0, 90.0))


def scenario(report_times: tuple[float, ...] = (12.5, 30.0)) -> Scenario:
    """The uniform scenario (fuel model 1, flat, a wind of 1 m/s from the north) the hand-made result ran."""
    return Scenario(
        name="hand-made",
        grid=Grid(ROWS, COLS, CELL_M),
        fuel_model=1,
        moisture=FuelMoisture(0.03, 0.04, 0.05, 0.7, 1.0),
        terrain=Terrain(0.0, 0.0),
        weather=(WeatherEntry(0.0, 1.0, 0.0),),
        ignitions=(Ignition(0, 0, 0.0),),
        nonflammable=((2, 3),),
        report_times_s=report_times,
    )


def result(**change: object) -> FireResult:
    """The hand-made result (ARRIVAL, the maps at 12.5 s and 30 s), with the fields in ``change`` replaced."""
    made = FireResult(
        scenario=scenario(),
        form=Form.ATOMIC,
        arrival_time_s=ARRIVAL.copy(),
        snapshots={12.5: SNAPSHOT_12_5, 30.0: SNAPSHOT_30},
        end_time_s=75.0,
        ignited_cells=10,
        wall_s=1.5,
        simulate_s=1.0,
        build_s=0.25,
        peak_rss_mib=123.4,
        model_bytes=120,
    )
    return dataclasses.replace(made, **change)


def landscape_result(tmp_path: Path) -> FireResult:
    """The hand-made arrival times on a landscape of GeoTIFFs in ``tmp_path`` (tests/gis/rasters.py's grid in
    UTM 13N): a fuel, slope (percent) and aspect of its own in each cell, water at (1, 1), TWO_WINDS."""
    fuel = np.array([[1, 2, 102, 165], [1, 98, 122, 1], [101, 101, 1, 1]], dtype=np.int16)
    slope = np.array([[0, 10, 50, 100], [20, 0, 30, 5], [0, 1, 2, 3]], dtype=np.int16)  # percent
    aspect = np.array([[0, 45, 90, 135], [180, 225, 270, 315], [-1, 10, 20, 30]], dtype=np.int16)
    layers = write_layers(tmp_path, fuel, slope, aspect)
    landscape = read_geotiff_landscape(layers["fuel"], layers["slope"], layers["aspect"], SlopeUnits.PERCENT)
    on_map = Scenario(name="on-map", landscape=landscape, moisture=FuelMoisture(0.06, 0.07, 0.08, 0.6, 0.9),
                      weather=TWO_WINDS, ignitions=(Ignition(0, 0, 0.0),), report_times_s=(30.0,))  # fmt: skip
    arrival = ARRIVAL.copy()
    arrival[1, 1] = NAN  # water never burns
    return dataclasses.replace(result(), scenario=on_map, arrival_time_s=arrival, snapshots={})
