"""firedevs.fire against FlamMap on the real LANDFIRE landscape of Worcester, Vermont (reference data).

FlamMap's rasters are an oracle that shares none of our code: FlamMap (FARSITE's C++ lineage) computed them
from an LCP file.  The comparison itself is `benchmarks.flammap_validation` (the same numbers the README
quotes).  The data live in the shared reference folder (tests/gis/rasters.py's `find_shared_data`).
"""

import numpy as np
import pytest

from benchmarks import flammap_validation as validation
from tests.gis.rasters import NO_SHARED_DATA, find_shared_data

LANDSCAPE = find_shared_data(validation.LANDSCAPE)
pytestmark = pytest.mark.skipif(LANDSCAPE is None, reason=f"reference data {validation.LANDSCAPE} {NO_SHARED_DATA}")

# FlamMap's rates differ from ours by at most 5.4e-5, systematically for each (fuel model, slope), and
# test_residual_is_farsite_constants shows it is FARSITE's rounded constants; 1e-4 bounds that with room
# for no more, well inside the 0.1 %.
RATE_RTOL = 1e-4
# With those constants applied, what is left is FlamMap's float32 arithmetic and rasters (2^-23 = 1.2e-7 per
# rounding, 1.6e-7 found); 5e-7 allows a few roundings.
FLOAT32_RTOL = 5e-7
# FlamMap writes the direction in float32 radians: 2^-22 rad near 2 pi is 1.4e-5 deg; 1e-4 deg allows a few.
DIRECTION_TOL_DEG = 1e-4


@pytest.fixture(scope="module")
def layers() -> validation.Layers:
    return validation.read_layers(LANDSCAPE.parent)


@pytest.fixture(scope="module")
def flammap(layers: validation.Layers) -> validation.Comparison:
    return validation.compare(layers, validation.FLAMMAP_READING)


def test_rates_agree_on_every_surface_fire_cell(flammap: validation.Comparison) -> None:
    assert flammap.surface.sum() == 220_846  # FlamMap's surface-fire cells, all compared
    assert flammap.within(0.001) >= 0.999  # the goal; in fact every cell
    np.testing.assert_allclose(flammap.ratio[flammap.surface], 1.0, rtol=0, atol=RATE_RTOL)
    assert flammap.median_ratio == pytest.approx(1.0, abs=RATE_RTOL)


def test_cells_flammap_does_not_burn_are_our_nonburnable_ones(
    layers: validation.Layers, flammap: validation.Comparison
) -> None:
    # Fire type 0 on a cell with inputs is a nonburnable fuel (91-99) for FlamMap; our rate must be 0 there
    # and positive on every other cell with inputs (crown-fire cells included: a surface fire runs first).
    no_fire = layers.valid & (layers.flammap_fire_type == 0)
    assert no_fire.sum() == 5_580
    assert np.all(flammap.ours_ch_h[no_fire] == 0.0)
    assert np.all(flammap.ours_ch_h[layers.valid & ~no_fire] > 0.0)


def test_residual_is_farsite_constants(layers: validation.Layers) -> None:
    # FARSITE's 0.04591 lb/ft^2 per ton/acre and its survey-foot round trip account for all but float32.
    # An error in our Rothermel arithmetic of more than 5e-7 anywhere on this landscape fails here.
    exact = validation.compare(layers, validation.FARSITE_CONSTANTS)
    np.testing.assert_allclose(exact.ratio[exact.surface], 1.0, rtol=0, atol=FLOAT32_RTOL)


def test_unrounded_slope_is_what_flammap_did_not_read(layers: validation.Layers) -> None:
    # A reader that keeps the slope unrounded (atan of the percent) misses the 0.1 % goal on most cells:
    # FlamMap read whole degrees.  Flat cells (slope 0 either way) still agree.
    unrounded = validation.compare(layers, validation.UNROUNDED_SLOPE)
    assert unrounded.within(0.001) < 0.05
    flat = unrounded.surface & (layers.slope_percent == 0)
    np.testing.assert_allclose(unrounded.ratio[flat], 1.0, rtol=0, atol=RATE_RTOL)


def test_flammap_uses_the_published_herbaceous_transfer(layers: validation.Layers) -> None:
    # BehavePlus's rounded transfer cures 0.05 points more of the herbs at 75 %: GS1 (121) then spreads 0.14 %
    # faster than FlamMap, which therefore uses Scott and Burgan's line, our default.
    behaveplus = validation.compare(layers, validation.BEHAVEPLUS_TRANSFER)
    gs1 = behaveplus.surface & (layers.fuel == 121)
    assert gs1.sum() == 137
    assert np.all(behaveplus.ratio[gs1] - 1.0 > 0.001)


def test_direction_is_upslope_as_flammap_gives_it(flammap: validation.Comparison) -> None:
    # FlamMap's direction: radians clockwise from north, toward which the head fire runs; without wind,
    # upslope.  LANDFIRE's flat aspect -1 is read as 0, as FlamMap's pi on those cells shows.
    summary = validation.direction_summary(flammap)
    assert summary["cells_with_aspect"] > 200_000 and summary["cells_without_aspect"] == 12_593
    assert summary["largest_error_with_aspect_deg"] <= DIRECTION_TOL_DEG
    assert summary["largest_error_without_aspect_deg"] <= DIRECTION_TOL_DEG
