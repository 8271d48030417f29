"""A fire on a window of the real LANDFIRE landscape (Worcester, VT), read from its GeoTIFFs, in both
forms: the two agree cell for cell, and both match the independent shortest-path oracle.

The window (32 x 32 cells of 30 m from row 400, col 480) holds 22 Scott and Burgan fuel models,
nonburnable cells and slopes up to 42 % read as LANDFIRE gives them (whole percent); the wind turns
and strengthens while the fire burns. The forms share the rate table, so their agreement alone would
not catch a wrong table: the oracle, which computes every cell's rates from the fire package and its
own travel arithmetic, would (tests/forest/oracle.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from firedevs.fire import FuelMoisture
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Ignition, Scenario, WeatherEntry
from firedevs.gis import SlopeUnits, read_geotiff_landscape
from tests.forest.form_checks import assert_same_fire
from tests.forest.oracle import arrival_times
from tests.gis.rasters import shared_data

WINDOW = (400, 480, 32, 32)  # row, col, rows, cols
# The moistures FlamMap ran this landscape with (flammap-outputs/run1_log.txt).
MOISTURE = FuelMoisture(dead_1h=0.06, dead_10h=0.08, dead_100h=0.10, live_herb=0.75, live_woody=0.60)
# Same bound as the oracle module's, for the same reason: the oracle sums the same delays in another order.
RTOL = 1e-9


@pytest.fixture(scope="module")
def scenario() -> Scenario:
    inputs = shared_data("landfire-worcester-vt", "inputs")
    whole = read_geotiff_landscape(inputs / "LC22_F40_230.tif", inputs / "LC20_SlpP_220.tif",
                                   inputs / "LC20_Asp_220.tif", SlopeUnits.PERCENT,
                                   inputs / "LC20_Elev_220.tif")  # fmt: skip
    land = whole.window(*WINDOW)
    assert len(np.unique(land.fuel[~land.nonflammable()])) >= 20 and land.nonflammable().any()
    weather = (WeatherEntry(0.0, 4.0, 225.0), WeatherEntry(1800.0, 8.0, 270.0), WeatherEntry(5400.0, 3.0, 315.0))
    return Scenario(name="landfire-window", moisture=MOISTURE, weather=weather,
                    ignitions=(Ignition(16, 16, 0.0), Ignition(28, 4, 900.0)), landscape=land,
                    report_times_s=(1800.0, 5400.0))  # fmt: skip


def test_window_keeps_its_place_on_the_map(scenario: Scenario) -> None:
    land = scenario.landscape
    a, _, c, _, e, f = land.georef.transform
    inputs = shared_data("landfire-worcester-vt", "inputs")
    whole = read_geotiff_landscape(inputs / "LC22_F40_230.tif", inputs / "LC20_SlpP_220.tif",
                                   inputs / "LC20_Asp_220.tif", SlopeUnits.PERCENT)  # fmt: skip
    row, col = WINDOW[:2]
    assert land.georef.centre_of(0, 0) == whole.georef.centre_of(row, col)
    np.testing.assert_array_equal(land.fuel, whole.fuel[row : row + 32, col : col + 32])
    assert (a, e) == (whole.georef.transform[0], whole.georef.transform[4])
    assert (c, f) == (whole.georef.transform[2] + col * a, whole.georef.transform[5] + row * e)


def test_both_forms_agree_and_match_the_oracle(scenario: Scenario) -> None:
    coupled = simulate(scenario, Form.COUPLED)
    atomic = simulate(scenario, Form.ATOMIC)
    assert_same_fire(coupled, atomic)
    burned = ~np.isnan(atomic.arrival_time_s)
    assert burned.sum() > 200, "the fire must cross many fuels for this test to mean anything"
    expected = arrival_times(scenario)
    np.testing.assert_array_equal(burned, ~np.isnan(expected))
    np.testing.assert_allclose(atomic.arrival_time_s[burned], expected[burned], rtol=RTOL, atol=0.0)
    # The wind turns while the fire burns: cells lit before and after each change.
    for entry in scenario.weather[1:]:
        assert (atomic.arrival_time_s[burned] < entry.time_s).any() and (atomic.arrival_time_s[burned] > entry.time_s).any()
