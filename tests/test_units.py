"""The conversion constants of firedevs.units against independent definitions."""

import numpy as np
import pytest

from firedevs import units


def test_exact_definitions() -> None:
    # Exact by definition (NIST SP 811), so only floating-point rounding may separate them.
    assert units.M_PER_FT == 0.3048
    assert units.KG_PER_LB == 0.45359237
    assert units.KJ_KG_PER_BTU_LB == pytest.approx(2.326, rel=1e-12)  # IT Btu/lb is 2.326 kJ/kg exactly
    assert units.MPS_PER_MPH == pytest.approx(0.44704, rel=1e-12)  # exact: 1609.344 m / 3600 s


def test_derived_factors() -> None:
    # Published rounded values; tolerances are the precision they are printed to.
    assert units.KG_M2_PER_TON_ACRE == pytest.approx(0.2241702, rel=1e-6)
    assert units.KG_M2_PER_LB_FT2 == pytest.approx(4.882428, rel=1e-6)
    assert units.PER_M_PER_PER_FT == pytest.approx(3.280840, rel=1e-6)
    assert units.MPS_PER_FT_MIN == pytest.approx(0.00508, rel=1e-12)  # exact: 0.3048 / 60
    assert units.KW_M2_PER_BTU_FT2_MIN == pytest.approx(0.1892754, rel=1e-6)
    # 1 lb/ft^2 is 21.78 short tons per acre (43560 / 2000), an exact ratio.
    assert units.KG_M2_PER_LB_FT2 / units.KG_M2_PER_TON_ACRE == pytest.approx(21.78, rel=1e-12)


def test_area_and_time_factors() -> None:
    # Exact by definition: a hectare is a square of 100 m; a day 24 h of 60 min of 60 s; a Julian century
    # 100 years of 365.25 days. Compared with ==: a factor typed wrong (1e3 ha, 84600 s) differs by far more.
    assert units.M2_PER_HA == 100.0 * 100.0
    assert units.S_PER_DAY == 24 * 60 * 60
    assert units.DAYS_PER_JULIAN_CENTURY == 100 * 365.25


def test_astronomical_angle_factors() -> None:
    # Arcseconds: 60 to the arcminute, 60 arcminutes to the degree; hours of right ascension: 24 to the circle.
    assert units.ARCSEC_PER_CIRCLE == 360 * 60 * 60
    assert units.DEG_PER_ANGLE_HOUR * 24 == 360.0
    # Half a circle (pi rad) is 12 h: the other way round from deg_to_rad, so a factor of 24/pi (the full
    # circle) or 180/pi (degrees) is caught; only rounding may separate them.
    assert units.ANGLE_HOURS_PER_RAD * float(units.deg_to_rad(180.0)) == pytest.approx(12.0, rel=1e-15)


def test_angle_and_slope_round_trips() -> None:
    values = np.array([0.0, 10.0, 45.0, 89.0])
    # Round trips lose only floating-point rounding.
    np.testing.assert_allclose(units.rad_to_deg(units.deg_to_rad(values)), values, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(units.slope_degrees_to_percent(45.0), 100.0, rtol=1e-13)
    np.testing.assert_allclose(units.slope_percent_to_degrees(units.slope_degrees_to_percent(values)), values, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(units.percent_to_fraction(units.fraction_to_percent(0.03)), 0.03, rtol=1e-15)


def test_fahrenheit_to_celsius_fixed_points() -> None:
    # The freezing and boiling points of water and the crossing at -40 are the scales' definitions.
    np.testing.assert_allclose(units.fahrenheit_to_celsius([32.0, 212.0, -40.0]), [0.0, 100.0, -40.0], atol=1e-12)
