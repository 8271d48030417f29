"""The head-fire calculation of firedevs.fire.spread: the spec's validation case, rasters, bad input."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firedevs import units
from firedevs.errors import InvalidInputError
from firedevs.fire import (
    FUEL_MODELS,
    FuelMoisture,
    OutOfRangeError,
    SpreadOptions,
    UnknownFuelModelError,
    WindHeight,
    WindLimit,
    surface_fire,
    surface_fire_grid,
)

DRY = FuelMoisture(0.03, 0.04, 0.05, 0.30, 0.60)


def test_spec_validation_case() -> None:
    fire = surface_fire(1, DRY, 1.0, 0.0, 16.7, 0.0)
    # The paper prints 0.26 m/s and 1.37 m/s, i.e. to +-0.005.
    assert fire.ros_max_mps == pytest.approx(0.26, abs=0.005)
    assert fire.direction_deg == pytest.approx(180.0, abs=1e-9)  # wind and upslope both point south
    assert fire.effective_wind_mps == pytest.approx(1.37, abs=0.005)
    # Eq. 3 as written, not the paper's 1.50 (4 digits, the precision of 1.306).
    assert fire.length_to_breadth == pytest.approx(1.306, abs=5e-4)
    overridden = surface_fire(1, DRY, 1.0, 0.0, 16.7, 0.0, SpreadOptions(length_to_breadth=1.5))
    assert overridden.length_to_breadth == 1.5
    assert overridden.ros_max_mps == fire.ros_max_mps


@pytest.mark.parametrize(
    "others", [(0.04, 0.05, 0.30, 0.60), (0.10, 0.20, 1.20, 1.50), (0.0, 0.0, 0.0, 0.0), (0.30, 0.30, 3.0, 3.0)]
)
def test_paper_numbers_need_only_the_1h_moisture(others: tuple) -> None:
    # Fuel model 1 is all 1-h fuel, so the 10-h, 100-h and live moistures cannot change anything.
    reference = surface_fire(1, DRY, 1.0, 0.0, 16.7, 0.0)
    fire = surface_fire(1, FuelMoisture(0.03, *others), 1.0, 0.0, 16.7, 0.0)
    assert fire == reference


def test_paper_rate_pins_the_1h_moisture_near_3_percent() -> None:
    # 0.26 m/s printed (+-0.005) holds for 1-h moistures of about 2.6-3.4 %; 2 % and 4 % miss it.
    for m1h, inside in ((0.02, False), (0.03, True), (0.04, False)):
        fire = surface_fire(1, FuelMoisture(m1h, 0.04, 0.05, 0.3, 0.6), 1.0, 0.0, 16.7, 0.0)
        assert (abs(fire.ros_max_mps - 0.26) <= 0.005) == inside


def test_grid_matches_cell_by_cell() -> None:
    codes = np.array([[1, 2, 101], [165, 98, 204]])
    slope = np.array([[0.0, 10.0, 20.0], [30.0, 40.0, 44.0]])
    aspect = np.array([[0.0, 90.0, 180.0], [270.0, 45.0, 300.0]])
    grid = surface_fire_grid(codes, DRY, 3.0, 250.0, slope, aspect)
    assert grid.ros_max_mps.shape == (2, 3) and grid.neighbour_rates().shape == (2, 3, 8)
    for (r, c), code in np.ndenumerate(codes):
        cell = surface_fire(int(code), DRY, 3.0, 250.0, slope[r, c], aspect[r, c])
        # Same arithmetic on other array shapes: only rounding may differ.
        assert grid.ros_max_mps[r, c] == pytest.approx(cell.ros_max_mps, rel=1e-12, abs=1e-15)
        assert grid.direction_deg[r, c] == pytest.approx(cell.direction_deg, abs=1e-9)
        np.testing.assert_allclose(grid.neighbour_delays(5.0)[r, c], cell.neighbour_delays(5.0), rtol=1e-12)


def test_nonburnable_never_spreads() -> None:
    for code in range(91, 100):
        fire = surface_fire(code, DRY, 5.0, 0.0, 30.0, 0.0)
        assert fire.ros_max_mps == 0.0
        assert np.all(np.isinf(fire.neighbour_delays(1.0)))


def test_wet_fuel_does_not_spread() -> None:
    # 1-h moisture at fuel model 1's 12 % extinction moisture.
    assert surface_fire(1, FuelMoisture(0.12, 0.13, 0.14, 1.0, 1.0), 5.0, 0.0, 0.0, 0.0).ros_max_mps == 0.0


def test_wind_limit_caps_effective_wind() -> None:
    limited = surface_fire(1, DRY, 10.0, 0.0, 0.0, 0.0)
    free = surface_fire(1, DRY, 10.0, 0.0, 0.0, 0.0, SpreadOptions(wind_limit=WindLimit.NONE))
    assert limited.wind_limited and not free.wind_limited
    assert limited.ros_max_mps < free.ros_max_mps
    # The cap is 0.9 I_R in ft/min with I_R in Btu/ft^2/min (Rothermel 1972, eq. 87); 1e-12 is rounding.
    i_r = limited.reaction_intensity_kw_m2 / units.KW_M2_PER_BTU_FT2_MIN
    assert limited.effective_wind_mps == pytest.approx(0.9 * i_r * units.MPS_PER_FT_MIN, rel=1e-12)


def test_twenty_foot_wind_uses_the_adjustment_factor() -> None:
    options = SpreadOptions(wind_height=WindHeight.TWENTY_FOOT, wind_adjustment_factor=0.4)
    fire = surface_fire(1, DRY, 2.5, 0.0, 0.0, 0.0, options)
    assert fire.midflame_wind_mps == pytest.approx(1.0, rel=1e-15)  # 0.4 * 2.5, rounding only
    direct = surface_fire(1, DRY, 1.0, 0.0, 0.0, 0.0)
    assert fire.ros_max_mps == pytest.approx(direct.ros_max_mps, rel=1e-14)
    unsheltered = surface_fire(1, DRY, 2.5, 0.0, 0.0, 0.0, SpreadOptions(wind_height=WindHeight.TWENTY_FOOT))
    # Fuel model 1 (1 ft deep) has an unsheltered factor of 0.36 (Andrews 2012, RMRS-GTR-266), to 2 digits.
    assert unsheltered.midflame_wind_mps == pytest.approx(0.36 * 2.5, abs=0.005 * 2.5)


def test_ten_metre_wind_is_the_twenty_foot_one_times_1_15() -> None:
    # A 10-m wind of 1.15 U is a 20-ft wind of U (Turner and Lawson 1978); only rounding separates them.
    for factor in (None, 0.4):
        ten = SpreadOptions(wind_height=WindHeight.TEN_METRE, wind_adjustment_factor=factor)
        twenty = SpreadOptions(wind_height=WindHeight.TWENTY_FOOT, wind_adjustment_factor=factor)
        at_ten = surface_fire(102, DRY, 1.15 * 3.0, 0.0, 10.0, 90.0, ten)
        at_twenty = surface_fire(102, DRY, 3.0, 0.0, 10.0, 90.0, twenty)
        assert at_ten.midflame_wind_mps == pytest.approx(at_twenty.midflame_wind_mps, rel=1e-14)
        assert at_ten.ros_max_mps == pytest.approx(at_twenty.ros_max_mps, rel=1e-12)


def test_adjustment_factor_with_a_midflame_wind_is_refused() -> None:
    # A factor the calculation would silently ignore is a mistake in the caller's options.
    with pytest.raises(OutOfRangeError, match="wind_adjustment_factor"):
        SpreadOptions(wind_adjustment_factor=0.4)


@pytest.mark.parametrize(
    ("call", "argument"),
    [
        (lambda: surface_fire(14, DRY, 1.0, 0.0, 0.0, 0.0), "fuel"),
        (lambda: surface_fire(1.5, DRY, 1.0, 0.0, 0.0, 0.0), "fuel"),
        (lambda: surface_fire_grid([[1, 250]], DRY, 1.0, 0.0, 0.0, 0.0), "fuel"),
        (lambda: FuelMoisture(-0.01, 0.04, 0.05, 0.3, 0.6), "dead_1h"),
        (lambda: FuelMoisture(0.03, float("nan"), 0.05, 0.3, 0.6), "dead_10h"),
        (lambda: FuelMoisture(0.03, 0.04, 0.05, 0.3, -1.0), "live_woody"),
        (lambda: surface_fire(1, DRY, 1.0, 0.0, 90.0, 0.0), "slope_deg"),
        (lambda: surface_fire(1, DRY, 1.0, 0.0, -1.0, 0.0), "slope_deg"),
        (lambda: surface_fire_grid(1, DRY, 1.0, 0.0, [10.0, 91.0], 0.0), "slope_deg"),
        (lambda: surface_fire(1, DRY, -0.1, 0.0, 0.0, 0.0), "wind_speed_mps"),
        (lambda: surface_fire(1, DRY, float("nan"), 0.0, 0.0, 0.0), "wind_speed_mps"),
        (lambda: surface_fire(1, DRY, 1.0, float("inf"), 0.0, 0.0), "wind_from_deg"),
        (lambda: SpreadOptions(length_to_breadth=0.9), "length_to_breadth"),
    ],
)
def test_bad_input_names_the_argument(call, argument: str) -> None:
    with pytest.raises(InvalidInputError, match=argument) as info:
        call()
    assert isinstance(info.value, (OutOfRangeError, UnknownFuelModelError))
    assert info.value.argument == argument


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from([m.code for m in FUEL_MODELS.values() if m.burnable]),
    st.floats(0.0, 10.0),
    st.floats(0.01, 2.0),
    st.floats(0.0, 45.0),
    st.floats(0.0, 360.0),
)
def test_rate_grows_with_wind(code: int, wind: float, more: float, slope: float, wind_from: float) -> None:
    options = SpreadOptions(wind_limit=WindLimit.NONE)
    slower = surface_fire(code, DRY, wind, wind_from, slope, 0.0, options).ros_max_mps
    faster = surface_fire(code, DRY, wind + more, wind_from, slope, 0.0, options).ros_max_mps
    # Against the slope a little wind can shorten the resultant, so growth is only guaranteed along it.
    if abs(((wind_from - 0.0 + 180.0) % 360.0) - 180.0) <= 90.0 or slope == 0.0:
        assert faster >= slower * (1 - 1e-12)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from([m.code for m in FUEL_MODELS.values() if m.burnable]), st.floats(0.0, 44.0), st.floats(0.1, 1.0))
def test_rate_grows_with_slope(code: int, slope: float, more: float) -> None:
    slower = surface_fire(code, DRY, 0.0, 0.0, slope, 30.0).ros_max_mps
    assert surface_fire(code, DRY, 0.0, 0.0, slope + more, 30.0).ros_max_mps >= slower
