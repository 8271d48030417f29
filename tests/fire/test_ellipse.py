"""The spec's ellipse (eqs. 1-4) and the 8-neighbour decomposition."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firedevs.fire import (
    COMPASS,
    COMPASS_BEARINGS_DEG,
    NEIGHBOUR_OFFSETS,
    FireInputError,
    Neighbourhood,
    OutOfRangeError,
    eccentricity,
    length_to_breadth_ratio,
    move_name,
    neighbour_angles_deg,
    neighbour_bearings_deg,
    neighbour_delays,
    neighbour_distances_m,
    neighbour_offsets,
    neighbour_rates,
    neighbourhood_of,
    opposite_directions,
    spread_rate_at_angle,
)

rates = st.floats(0.0, 10.0, allow_subnormal=False)  # subnormal rates are not physical
eccentricities = st.floats(0.0, 0.99)
angles = st.floats(-360.0, 360.0)


def test_eq3_as_written() -> None:
    # Eq. 3 is 1 at rest; at the paper's 1.37 m/s it gives 1.306, not the paper's 1.50.  Four digits, the
    # precision of the 1.306, bound the tolerance.
    assert length_to_breadth_ratio(0.0) == pytest.approx(1.0, abs=1e-12)
    assert length_to_breadth_ratio(1.37) == pytest.approx(1.306, abs=5e-4)
    # The paper's 1.50 needs v of about 2.0 m/s; its 1.37 m/s cannot produce it.
    assert length_to_breadth_ratio(2.0) == pytest.approx(1.50, abs=0.01)


def test_eq2() -> None:
    # Closed forms; only floating-point rounding separates them.
    assert eccentricity(1.0) == 0.0
    assert eccentricity(1.5) == pytest.approx(math.sqrt(1.25) / 1.5, rel=1e-14)


def test_paper_table_3_with_lw_overridden_to_1_5() -> None:
    ros = 0.2603574761982972  # our head-fire rate for the paper's case, see test_spread
    table = neighbour_rates(ros, 180.0, 1.5)
    by_theta = {0: table[4], 45: table[3], 90: table[2], 135: table[1], 180: table[0]}
    # Printed rates have 2 significant digits (0.066, 0.038) or 2 decimals (0.26, 0.14, 0.04): +-half a unit.
    printed = {0: (0.26, 0.005), 45: (0.14, 0.005), 90: (0.066, 0.0005), 135: (0.04, 0.005), 180: (0.038, 0.0005)}
    for theta, (value, half_unit) in printed.items():
        assert by_theta[theta] == pytest.approx(value, abs=half_unit)
    # Its percentages are within 0.1 point of lw = 1.5 (they print two decimals but were evidently computed
    # with a slightly different lw).
    percent = {0: 100.0, 45: 53.77, 90: 25.41, 135: 16.63, 180: 14.55}
    for theta, value in percent.items():
        assert 100.0 * by_theta[theta] / ros == pytest.approx(value, abs=0.1)
    # Both neighbours at +-theta share a rate: the table's "-+".
    np.testing.assert_array_equal(table[[3, 2, 1]], table[[5, 6, 7]])


def test_compass_order_and_offsets() -> None:
    assert COMPASS == ("N", "NE", "E", "SE", "S", "SW", "W", "NW")
    # Row 0 is the north edge and column 0 the west edge.
    assert NEIGHBOUR_OFFSETS[0] == (-1, 0) and NEIGHBOUR_OFFSETS[2] == (0, 1) and NEIGHBOUR_OFFSETS[4] == (1, 0)
    np.testing.assert_array_equal(neighbour_angles_deg(90.0), [-90, -45, 0, 45, 90, 135, 180, -135])


def test_eq4_delays() -> None:
    rates_ = neighbour_rates(0.5, 45.0, 2.0)
    d = neighbour_distances_m(30.0)
    # Closed forms: axis neighbours at the side, diagonal ones at side * sqrt(2).
    np.testing.assert_allclose(d, [30.0, 30.0 * math.sqrt(2)] * 4, rtol=1e-15)
    np.testing.assert_allclose(neighbour_delays(rates_, 30.0), d / rates_, rtol=1e-15)
    assert np.all(np.isinf(neighbour_delays(np.zeros(8), 30.0)))


def test_vectorised_shapes() -> None:
    ros = np.full((3, 4), 0.2)
    assert neighbour_rates(ros, np.zeros((3, 4)), 1.5).shape == (3, 4, 8)
    assert neighbour_rates(0.2, 0.0, 1.5).shape == (8,)


def test_bad_input() -> None:
    with pytest.raises(OutOfRangeError, match="length_to_breadth"):
        neighbour_rates(0.2, 0.0, 0.5)
    with pytest.raises(OutOfRangeError, match="cell_size_m"):
        neighbour_distances_m(0.0)
    with pytest.raises(OutOfRangeError, match="ros_max_mps"):
        neighbour_rates(float("nan"), 0.0, 1.5)


@settings(max_examples=200, deadline=None)
@given(rates, eccentricities)
def test_rate_at_zero_is_the_maximum(ros: float, e: float) -> None:
    # Eq. 1 at theta = 0 is R_max exactly up to rounding.
    assert spread_rate_at_angle(ros, e, 0.0) == pytest.approx(ros, rel=1e-12, abs=1e-300)


@settings(max_examples=200, deadline=None)
@given(rates, eccentricities, angles)
def test_rate_is_symmetric_and_bounded(ros: float, e: float, theta: float) -> None:
    here = spread_rate_at_angle(ros, e, theta)
    # cos is even: only rounding of cos(-x) vs cos(x) separates the two.
    assert here == pytest.approx(spread_rate_at_angle(ros, e, -theta), rel=1e-12, abs=1e-300)
    # The backing rate R_max (1 - e) / (1 + e) is the least; a little slack for rounding.
    assert ros * (1 - e) / (1 + e) * (1 - 1e-12) <= here <= ros * (1 + 1e-12)


@settings(max_examples=200, deadline=None)
@given(st.floats(1.0, 8.0), st.floats(0.0, 179.0), st.floats(0.1, 1.0))
def test_rate_falls_away_from_the_head(lw: float, theta: float, step: float) -> None:
    e = eccentricity(lw)
    assert spread_rate_at_angle(1.0, e, theta + step) <= spread_rate_at_angle(1.0, e, theta)


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, 20.0), st.floats(0.01, 5.0))
def test_eq3_grows_with_wind(v: float, dv: float) -> None:
    assert length_to_breadth_ratio(v + dv) > length_to_breadth_ratio(v)


# --- larger neighbourhoods ---------------------------------------------------------------------------------


@pytest.mark.parametrize("neighbourhood", list(Neighbourhood))
def test_neighbourhood_moves_by_their_geometry(neighbourhood: Neighbourhood) -> None:
    """The moves against a description from their lengths: 8 are the cells at Chebyshev distance 1; 16 add
    the cells at squared distance 5 (knight's moves); 24 are every other cell of the 5 x 5 square. Catches a
    list that misses or repeats a move, or that is not ordered clockwise from north."""
    expected_lengths = {
        Neighbourhood.MOORE_8: {1, 2},
        Neighbourhood.KNIGHT_16: {1, 2, 5},
        Neighbourhood.SQUARE_24: {1, 2, 4, 5, 8},
    }[neighbourhood]
    offsets = neighbour_offsets(neighbourhood)
    assert len(offsets) == len(set(offsets)) == int(neighbourhood)
    assert {r * r + c * c for r, c in offsets} == expected_lengths
    bearings = neighbour_bearings_deg(neighbourhood)
    assert offsets[0] == (-1, 0)
    assert np.all(np.diff(bearings) >= 0.0)
    # Each bearing from the move's own vector, by complex argument (not atan2 of (col, -row) as the module).
    for (r, c), bearing in zip(offsets, bearings, strict=True):
        z = complex(-r, c)  # north is the real axis, east the imaginary: the argument is clockwise from north
        assert bearing == pytest.approx(np.degrees(np.angle(z)) % 360.0, abs=1e-12)  # rounding of the angle only
    back = opposite_directions(neighbourhood)
    assert all(offsets[back[i]] == (-r, -c) for i, (r, c) in enumerate(offsets))


@pytest.mark.parametrize("count", [8, 16, 24])
def test_a_neighbourhood_from_its_count(count: int) -> None:
    member = neighbourhood_of(count)
    assert member is Neighbourhood(count) and neighbourhood_of(member) is member


@pytest.mark.parametrize("value", [12, 0, -8, 16.0, "16", True, None])
def test_a_bad_neighbourhood_names_itself_and_the_counts(value: object) -> None:
    """Not only counts outside {8, 16, 24}: a float or a text equal to a count is refused too (16.0 == 16 in
    Python, so a check by value alone would take it)."""
    with pytest.raises(FireInputError, match=r"^neighbourhood: must be one of 8, 16, 24 \(the cells a burning cell "
                                             r"spreads to\), got ") as raised:  # fmt: skip
        neighbourhood_of(value)
    assert str(raised.value).endswith(f"got {value!r}") and raised.value.argument == "neighbourhood"


#: The 16 points of the compass, clockwise from north, 22.5 degrees apart.
SIXTEEN_POINTS = ("N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW", "W", "WNW", "NW", "NNW")


def test_move_names_are_the_compass_point_of_their_bearing() -> None:
    """Each of the 24 moves is named by the nearest of the 16 compass points to its bearing (here by complex
    argument, not the module's table), with 2 for two cells along one of the 8 rays; no two share a name.
    Catches a table with a row and a column swapped (NNE for (-1, 2)) or a two-cell move without its 2."""
    names = [move_name(*m) for m in neighbour_offsets(Neighbourhood.SQUARE_24)]
    assert len(set(names)) == 24
    assert [move_name(*m) for m in NEIGHBOUR_OFFSETS] == list(COMPASS)
    for (r, c), name in zip(neighbour_offsets(Neighbourhood.SQUARE_24), names, strict=True):
        bearing = np.degrees(np.angle(complex(-r, c))) % 360.0  # north the real axis, east the imaginary
        nearest = SIXTEEN_POINTS[round(bearing / 22.5) % 16]
        along_a_ray = r == 0 or c == 0 or abs(r) == abs(c)
        assert name == (f"{nearest}2" if along_a_ray and max(abs(r), abs(c)) == 2 else nearest), (r, c)


@pytest.mark.parametrize("move", [(0, 0), (3, 0), (0, -3), (3, 1), (2, 3), (-4, -2)])
def test_move_names_refuse_other_moves(move: tuple[int, int]) -> None:
    with pytest.raises(FireInputError, match=rf"^move: must be one of the 24 moves .*, got \({move[0]}, {move[1]}\)$"):
        move_name(*move)


def test_moore_neighbourhood_is_the_spec_decomposition_to_the_bit() -> None:
    """The neighbourhood-aware functions give exactly the 8-neighbour numbers the forms were checked with."""
    assert neighbour_offsets(Neighbourhood.MOORE_8) == NEIGHBOUR_OFFSETS
    assert np.array_equal(neighbour_bearings_deg(Neighbourhood.MOORE_8), COMPASS_BEARINGS_DEG)
    assert np.array_equal(neighbour_distances_m(30.0), 30.0 * np.array([1.0, np.sqrt(2.0)] * 4))


def test_knight_rates_follow_the_ellipse() -> None:
    """A knight's move gets the ellipse's rate along its own bearing (atan(1/2) = 26.57 deg off north for NNE),
    and its distance is sqrt(5) sides; a wrong bearing table (e.g. 22.5 deg steps) fails the first check."""
    lw, ros = 2.0, 0.5
    e = np.sqrt(lw**2 - 1.0) / lw
    rates = neighbour_rates(ros, 0.0, lw, Neighbourhood.KNIGHT_16)
    theta = np.arctan2(1.0, 2.0)
    assert rates[1] == pytest.approx(ros * (1 - e) / (1 - e * np.cos(theta)), rel=1e-14)  # float rounding
    assert neighbour_distances_m(10.0, Neighbourhood.KNIGHT_16)[1] == pytest.approx(10.0 * np.sqrt(5.0), rel=1e-15)
    assert neighbour_delays(rates, 10.0, Neighbourhood.KNIGHT_16).shape == (16,)
