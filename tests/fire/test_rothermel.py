"""Single equations of firedevs.fire.rothermel at points with known values, and their invariants."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firedevs.fire import FuelMoisture, surface_fire
from firedevs.fire import rothermel as r
from firedevs.fire.fuel_models import FUEL_MODELS
from firedevs.fire.moisture import MAX_MOISTURE

sigmas = st.floats(30.0, 4000.0)


def test_moisture_damping_endpoints() -> None:
    # Polynomial in M/Mx: 1 for dry fuel, 1 - 2.59 + 5.11 - 3.52 = 0 at extinction, 0 beyond.
    assert r.moisture_damping(0.0, 0.12) == 1.0
    assert r.moisture_damping(0.12, 0.12) == 0.0
    assert r.moisture_damping(0.2, 0.12) == 0.0
    assert r.moisture_damping(0.06, 0.12) == pytest.approx(1 - 2.59 / 2 + 5.11 / 4 - 3.52 / 8, rel=1e-14)


def test_mineral_damping_of_the_standard_mineral_content() -> None:
    # 0.174 * 0.01^-0.19 = 0.4174 (Rothermel 1972); 4 digits as usually quoted.
    assert r.mineral_damping(r.EFFECTIVE_MINERAL_CONTENT) == pytest.approx(0.4174, abs=5e-5)


def test_curing_fractions() -> None:
    # The published line is 1 at 30 %, 0 at 120 %; BehavePlus's rounded one leaves 0.001 at 120 %.
    np.testing.assert_allclose(r.herbaceous_curing_fraction([0.1, 0.3, 0.75, 1.2, 2.0]), [1, 1, 0.5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(r.herbaceous_curing_fraction_behaveplus([0.1, 1.2, 1.21]), [1, 0.001, 0], atol=1e-12)


def test_heat_of_preignition_and_heating_number() -> None:
    assert r.heat_of_preignition(0.1) == pytest.approx(361.6, rel=1e-14)
    assert r.effective_heating_number(138.0) == pytest.approx(np.exp(-1.0), rel=1e-14)
    assert r.effective_heating_number(0.0) == 0.0  # an empty class


def test_size_subclass_weights() -> None:
    # 1-h (3500) and dead herb (1800) share the finest subclass; 10-h (109) and 100-h (30) are alone.
    sav = np.array([3500.0, 109.0, 30.0, 1800.0])
    f = np.array([0.7, 0.1, 0.05, 0.15])
    np.testing.assert_allclose(r.size_subclass_weights(sav, f), [0.85, 0.1, 0.05, 0.85], rtol=1e-14)


@settings(max_examples=100, deadline=None)
@given(st.floats(1.0, 2000.0), sigmas, st.floats(0.05, 5.0))
def test_effective_wind_inverts_the_wind_factor(u: float, sigma: float, rel: float) -> None:
    phi = r.wind_factor(u, sigma, rel)
    # Eq. 47 and its inverse: only floating-point rounding (amplified by 1/B up to ~80) separates them.
    assert r.effective_wind_speed(phi, sigma, rel) == pytest.approx(u, rel=1e-9)


@settings(max_examples=100, deadline=None)
@given(sigmas, st.floats(0.01, 4.0))
def test_reaction_velocity_peaks_at_the_optimum_packing(sigma: float, rel: float) -> None:
    # Eq. 38 is maximal, and equal to Gamma'_max, at beta = beta_op.
    assert r.optimum_reaction_velocity(sigma, rel) <= r.optimum_reaction_velocity(sigma, 1.0) * (1 + 1e-12)
    assert r.optimum_reaction_velocity(sigma, 1.0) == pytest.approx(r.maximum_reaction_velocity(sigma), rel=1e-14)


def test_live_moisture_of_extinction_is_at_least_the_dead_one() -> None:
    mx = r.live_moisture_of_extinction(
        np.array([0.01, 0.0, 0.0, 0.0]), np.array([2000.0, 109.0, 30.0, 0.0]), np.array([0.1, 0.1, 0.1, 0.1]),
        np.array([0.0, 0.5]), np.array([0.0, 1500.0]), 0.2,
    )  # fmt: skip
    assert mx == 0.2


@pytest.mark.parametrize("code", [m.code for m in FUEL_MODELS.values() if m.burnable])
def test_a_fuel_bed_at_its_dead_moisture_of_extinction_does_not_spread(code: int) -> None:
    """Every dead class at M_x and live fuel too wet to burn: eta_M of eq. 29 is 1 - 2.59 + 5.11 - 3.52 = 0
    for the dead category, and the live one's M_x is then M_x,dead (Albini 1976: 2.9 W * 0 - 0.226 is
    below it), so the rate is exactly 0. Catches weighted means summed directly: area weights whose float
    sum is 1 - 1e-16 left 8 standard models at 1e-18 m/s, a fire that burned the grid over 1e18 s."""
    mx = FUEL_MODELS[code].moisture_of_extinction_dead
    fire = surface_fire(code, FuelMoisture(mx, mx, mx, MAX_MOISTURE, MAX_MOISTURE), 5.0, 0.0, 20.0, 180.0)
    assert fire.ros_max_mps == 0.0


def test_weighted_moisture_of_equal_classes_is_exact() -> None:
    # Weights of a real fuel bed's areas, whose float sum is not exactly 1; the empty class's moisture is ignored.
    weights = r.area_weights(np.array([1.0 / 3.0, 0.1, 0.0, 0.7 / 3.0]))
    assert r.weighted_moisture(weights, np.array([0.15, 0.15, 0.9, 0.15])) == 0.15
    assert r.weighted_moisture(np.zeros(4), np.array([0.1, 0.2, 0.3, 0.4])) == 0.0  # no fuel


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(0.0, 10.0), min_size=1, max_size=6),
    st.lists(st.floats(0.0, MAX_MOISTURE), min_size=6, max_size=6),
)
def test_weighted_moisture_is_the_weighted_mean(weights: list[float], moisture: list[float]) -> None:
    # Against np.average, summed another way: each rounds a few ulps; 1e-12 leaves room for weights that
    # span many orders of magnitude, where the two orders of summation cancel differently.
    w = np.array(weights)
    m = np.array(moisture[: len(weights)])
    if w.sum() == 0.0:
        assert r.weighted_moisture(w, m) == 0.0
    else:
        assert r.weighted_moisture(w, m) == pytest.approx(np.average(m, weights=w), rel=1e-12, abs=1e-15)
