"""Byram's fireline intensity and the heat per unit area of `SurfaceFire`, against behave (pyrothermel).

behave computes I_B = I_R (384 / sigma) R in its own code (BehavePlus's surface fire module), so it does not
share ours.  These tests catch a residence time left in minutes (60 times too small), a rate in ft/min
(196.85 times too large), the 1-h class's SAV in place of the fuel bed's characteristic SAV, and the
no-wind rate in place of the head fire's rate.
"""

from __future__ import annotations

import itertools

import pyrothermel
import pytest
from pyrothermel import units as pu

from firedevs.fire import FUEL_MODELS, FuelMoisture, HerbaceousTransfer, SpreadOptions, surface_fire

from .behave_reference import _si_outputs, _us_model

BEHAVE_OPTIONS = SpreadOptions(herbaceous_transfer=HerbaceousTransfer.BEHAVEPLUS)
# Fine dead fuel in grass, grass-shrub, shrub, timber litter and slash, static and dynamic, and wet enough
# for the live fuel to burn only in some; every combination below has a fire that spreads.
CODES = (1, 4, 10, 13, 102, 122, 145, 165, 189, 202)
MOISTURES = (FuelMoisture(0.03, 0.04, 0.05, 0.30, 0.60), FuelMoisture(0.08, 0.09, 0.10, 0.90, 1.20))
WIND_SLOPE = ((0.0, 0.0), (3.0, 20.0))
# 0.1 %, as for the spread rates in test_behave_agreement (behave's constants are the same, so the
# difference is rounding in the unit conversions).
RTOL = 1e-3


def _behave_intensity_kw_m(code: int, moisture: FuelMoisture, wind_mps: float, slope_deg: float) -> tuple[float, float]:
    """behave's head-fire rate (m/s) and fireline intensity (kW/m), wind from the north up a north-facing slope."""
    preset = _si_outputs()
    preset.fireline_intensity_units = pu.FirelineIntensityUnits.KilowattsPerMeter
    scenario = pyrothermel.MoistureScenario(
        moisture.dead_1h, moisture.dead_10h, moisture.dead_100h, moisture.live_herb, moisture.live_woody
    )
    run = pyrothermel.PyrothermelRun(
        _us_model(FUEL_MODELS[code]), scenario, wind_mps, units_preset=preset,
        wind_direction=0.0, slope=slope_deg, aspect=0.0,
    )  # fmt: skip
    head = run.run_surface_fire_in_direction_of_max_spread()
    return head["spread_rate"], head["fireline_intensity"]


@pytest.mark.parametrize(("code", "moisture", "wind_slope"), list(itertools.product(CODES, MOISTURES, WIND_SLOPE)))
def test_fireline_intensity_agrees_with_behave(
    code: int, moisture: FuelMoisture, wind_slope: tuple[float, float]
) -> None:
    wind, slope = wind_slope
    ours = surface_fire(code, moisture, wind, 0.0, slope, 0.0, BEHAVE_OPTIONS)
    rate, intensity = _behave_intensity_kw_m(code, moisture, wind, slope)
    assert intensity > 0.0  # the cases were chosen to burn, so that the comparison is not 0 == 0
    assert ours.fireline_intensity_kw_m == pytest.approx(intensity, rel=RTOL)
    # behave's heat per unit area is its intensity over its rate: kW/m / (m/s) = kJ/m^2.
    assert ours.heat_per_unit_area_kj_m2 == pytest.approx(intensity / rate, rel=RTOL)


def test_nonburnable_fuel_has_no_intensity() -> None:
    fire = surface_fire(91, MOISTURES[0], 3.0, 0.0, 10.0, 0.0)
    assert fire.heat_per_unit_area_kj_m2 == 0.0 and fire.fireline_intensity_kw_m == 0.0
