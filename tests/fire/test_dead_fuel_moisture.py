"""Dead fuel moisture conditioning (`firedevs.fire.dead_fuel_moisture`): the model's own properties against
published values and physical expectations, and FARSITE's flatland head rates as an independent reference.

The FARSITE outputs live in the shared reference folder (tests/gis/rasters.py's `shared_data`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np
import pyogrio
import pytest
import rasterio
import shapely

from firedevs import units
from firedevs.fire import dead_fuel_moisture as dfm
from firedevs.fire import (
    DeadMoistureModel,
    FireInputError,
    FuelMoisture,
    MoistureSite,
    OutOfRangeError,
    SpreadOptions,
    WindHeight,
    condition_dead_moistures,
    equilibrium_moisture,
    site_air,
    solar_radiation_w_m2,
    sun_position_deg,
    surface_fire,
)
from firedevs.gis.farsite import read_farsite_input
from tests.gis.rasters import shared_data



@pytest.fixture
def flatland() -> Path:
    """The FARSITE flatland folder of the shared reference data (the test is skipped, saying why, without it)."""
    return shared_data("farsite-flatland")


@dataclass(frozen=True)
class Record:
    """A weather record with the fields `condition_dead_moistures` reads."""

    time_s: float
    temperature_c: float
    relative_humidity: float
    precipitation_m: float
    cloud_cover: float


def hourly(hours: int, temperature_c: float = 26.7, humidity: float = 0.2, cloud: float = 1.0,
           rain_m: dict[int, float] | None = None) -> list[Record]:  # fmt: skip
    return [
        Record(3600.0 * k, temperature_c, humidity, (rain_m or {}).get(k, 0.0), cloud) for k in range(hours)
    ]


SEA_LEVEL_45N = MoistureSite(latitude_deg=45.0, elevation_m=0.0)
JULY = datetime(2013, 7, 1)


def conditioned(weather: list[Record], initial: FuelMoisture, site: MoistureSite = SEA_LEVEL_45N):
    return condition_dead_moistures(
        DeadMoistureModel.FARSITE_NELSON_2000, initial, weather, JULY, site.elevation_m, site
    )


# --- Equilibrium moisture: Nelson's isotherm against two published, independently fitted isotherms -------
def simard_1968_percent(temperature_f: float, humidity_percent: float) -> float:
    """Simard (1968) equilibrium moisture of wood, % (NFDRS 1978, Cohen and Deeming 1985, eqs. for EMC)."""
    if humidity_percent < 10.0:
        return 0.03229 + 0.281073 * humidity_percent - 0.000578 * humidity_percent * temperature_f
    if humidity_percent < 50.0:
        return 2.22749 + 0.160107 * humidity_percent - 0.01478 * temperature_f
    return (
        21.0606 + 0.005565 * humidity_percent**2 - 0.00035 * humidity_percent * temperature_f
        - 0.483199 * humidity_percent
    )  # fmt: skip


def wood_handbook_percent(temperature_f: float, humidity_percent: float) -> float:
    """Hailwood-Horrobin equilibrium moisture of wood, % (Simpson 1973; Wood Handbook, FPL-GTR-190, eq. 4-5)."""
    t, h = temperature_f, humidity_percent / 100.0
    w = 330.0 + 0.452 * t + 0.00415 * t**2
    k = 0.791 + 4.63e-4 * t - 8.44e-7 * t**2
    k1 = 6.34 + 7.75e-4 * t - 9.35e-5 * t**2
    k2 = 1.09 + 2.84e-2 * t - 9.04e-5 * t**2
    kh = k * h
    return 1800.0 / w * (kh / (1.0 - kh) + (k1 * kh + 2.0 * k1 * k2 * kh**2) / (1.0 + k1 * kh + k1 * k2 * kh**2))


@pytest.mark.parametrize(
    ("sky_c", "coefficient"),
    [(dfm.DAY_SKY_TEMPERATURE_C, dfm.DAY_RADIATIVE_TRANSFER_CAL_CM2_H_C),
     (dfm.NIGHT_SKY_TEMPERATURE_C, dfm.NIGHT_RADIATIVE_TRANSFER_CAL_CM2_H_C)],
)  # fmt: skip
def test_long_wave_coefficients_need_nelsons_kelvin(sky_c: float, coefficient: float) -> None:
    """Bevins' long-wave coefficients 4 x 3600 s/h x 1.37e-12 cal/cm2-s-K4 x 0.85 x T_sky^3 / 3.14159 (his pi)
    were evaluated with 0 degC at 273.2 K, so the stick model must convert with 273.2: they agree to the 6
    digits printed (rel 5e-6) with it, and are 5e-4 off with the exact 273.15.  Catches a "fix" of the
    offset to 273.15 that would leave the model's temperatures and its coefficients inconsistent."""
    def evaluated(kelvin_at_zero_c: float) -> float:
        return 4.0 * 3600.0 * 1.37e-12 * 0.85 * (sky_c + kelvin_at_zero_c) ** 3 / 3.14159

    assert evaluated(units.KELVIN_AT_ZERO_CELSIUS_NELSON) == pytest.approx(coefficient, rel=5e-6)
    assert evaluated(273.15) != pytest.approx(coefficient, rel=1e-4)


@pytest.mark.parametrize("temperature_c", [15.0, 25.0, 35.0])
@pytest.mark.parametrize("humidity", [0.10, 0.20, 0.30, 0.50, 0.70])
def test_equilibrium_moisture_agrees_with_published_isotherms(temperature_c: float, humidity: float) -> None:
    """Nelson's isotherm c1 (-ln(1 - h))^c2 lies within 2.5 moisture points of both Simard's and the Wood
    Handbook's over fire weather (15-35 C, 10-70 %).  2.5 points because published isotherms of wood differ
    that much among themselves (sorption hysteresis alone is ~15 % of the EMC, 2 points at 13 %; Nelson's is
    fitted to pine sticks, above both by 1-2 points).  Catches -ln(h) for -ln(1 - h) (15 points off at 25 %),
    a sign slip in c1's or c2's temperature term (3-5 points at 35 C), and percent read as a fraction."""
    nelson = 100.0 * equilibrium_moisture(temperature_c, humidity)
    temperature_f = float(units.celsius_to_fahrenheit(temperature_c))
    assert nelson == pytest.approx(simard_1968_percent(temperature_f, 100.0 * humidity), abs=2.5)
    assert nelson == pytest.approx(wood_handbook_percent(temperature_f, 100.0 * humidity), abs=2.5)


def test_equilibrium_moisture_rises_with_humidity_and_falls_with_temperature() -> None:
    """The shape every wood isotherm has (Simard 1968, Wood Handbook): more moisture in moister or cooler air."""
    humidity = np.linspace(0.02, 0.95, 40)
    for temperature_c in (0.0, 20.0, 40.0):
        values = [equilibrium_moisture(temperature_c, h) for h in humidity]
        assert np.all(np.diff(values) > 0)
    assert equilibrium_moisture(10.0, 0.4) > equilibrium_moisture(30.0, 0.4)


# --- Sun and radiation: geometry with known answers ---------------------------------------------------------
@pytest.mark.parametrize(
    ("when", "declination_deg"),
    [(datetime(2013, 6, 21, 12), 23.44), (datetime(2013, 12, 21, 12), -23.44), (datetime(2013, 3, 20, 12), 0.0)],
)
def test_noon_sun_altitude_is_ninety_minus_latitude_plus_declination(when: datetime, declination_deg: float) -> None:
    """At noon (clock read as mean solar time) the sun stands 90 - latitude + declination high, the solstices'
    declination the obliquity 23.44 degrees.  0.6 degrees: the equation of time (up to 8 min at the equinox:
    2 degrees of hour angle, 0.5 degree of altitude at 45 N) and the declination's change within the day."""
    altitude, azimuth = sun_position_deg(when, 45.0)
    assert altitude == pytest.approx(90.0 - 45.0 + declination_deg, abs=0.6)
    assert azimuth == pytest.approx(180.0, abs=3.0)  # due south, to the equation of time's 2 degrees


def test_sun_rises_in_the_east_and_sets_in_the_west() -> None:
    """At the equinox the sun is on the horizon near 6 h and 18 h, east then west (1.5 degrees: the equation of
    time's 7 min is 1.2 degrees of hour angle)."""
    rise_altitude, rise_azimuth = sun_position_deg(datetime(2013, 3, 20, 6), 45.0)
    set_altitude, set_azimuth = sun_position_deg(datetime(2013, 3, 20, 18), 45.0)
    assert rise_altitude == pytest.approx(0.0, abs=1.5) and set_altitude == pytest.approx(0.0, abs=1.5)
    assert rise_azimuth == pytest.approx(90.0, abs=1.5) and set_azimuth == pytest.approx(270.0, abs=1.5)


def test_solar_radiation_overhead_sun_clouds_night_and_shaded_slope() -> None:
    """Overhead sun at sea level passes the transparency 0.7 once: 1370 x 0.7 = 959 W/m2 (0.5 %: the sun is
    within a degree of the zenith at the tropic's noon); clouds pass 1 - cover; nothing at night; nothing
    on a 70-degree north-facing slope under the winter sun 21.6 degrees high."""
    tropic = MoistureSite(latitude_deg=23.44, elevation_m=0.0)
    overhead = solar_radiation_w_m2(datetime(2013, 6, 21, 12), 0.0, tropic)
    assert overhead == pytest.approx(1370.0 * 0.7, rel=0.005)
    assert solar_radiation_w_m2(datetime(2013, 6, 21, 12), 0.4, tropic) == pytest.approx(0.6 * overhead, rel=1e-12)
    assert solar_radiation_w_m2(datetime(2013, 6, 21, 0), 0.0, tropic) == 0.0
    north_face = MoistureSite(latitude_deg=45.0, elevation_m=0.0, slope_deg=70.0, aspect_deg=0.0)
    assert solar_radiation_w_m2(datetime(2013, 12, 21, 12), 0.0, north_face) == 0.0
    south_face = MoistureSite(latitude_deg=45.0, elevation_m=0.0, slope_deg=70.0, aspect_deg=180.0)
    assert solar_radiation_w_m2(datetime(2013, 12, 21, 12), 0.0, south_face) > 2.0 * solar_radiation_w_m2(
        datetime(2013, 12, 21, 12), 0.0, SEA_LEVEL_45N
    )


def test_site_air_keeps_the_dew_point_and_warms_downhill() -> None:
    """Rothermel et al. (1986): the same elevation gives back the station's air (the dew point fit and its
    inverse round-trip, to rounding); 1000 ft lower is 5.5 F warmer with the dew point 1.1 F higher, so
    drier, and its humidity is the one of that dew point (checked with the Magnus form, 2 % of RH: the two
    vapour pressure fits differ that much)."""
    assert site_air(25.0, 0.25, 500.0, 500.0) == pytest.approx((25.0, 0.25), rel=1e-12)
    warm_c, dry = site_air(25.0, 0.25, units.M_PER_KILOFOOT, 0.0)
    assert warm_c == pytest.approx(25.0 + 5.5 / 1.8, rel=1e-12)

    def magnus_vapour_hpa(t_c: float) -> float:  # Alduchov and Eskridge 1996
        return 6.1094 * math.exp(17.625 * t_c / (t_c + 243.04))

    dew_c = 243.04 * math.log(0.25 * magnus_vapour_hpa(25.0) / 6.1094) / (
        17.625 - math.log(0.25 * magnus_vapour_hpa(25.0) / 6.1094)
    )
    expected = magnus_vapour_hpa(dew_c + 1.1 / 1.8) / magnus_vapour_hpa(warm_c)
    assert dry == pytest.approx(expected, rel=0.02) and dry < 0.25


# --- The sticks under a stream ------------------------------------------------------------------------------
def test_sticks_dry_monotonically_in_constant_dry_air_with_their_time_lags() -> None:
    """In constant air (26.7 C, 20 %, no sun) sticks at 15 % dry every hour toward a constant and reach it; the
    time to lose 1 - 1/e of the way (the time lag) puts each stick in its class: 2-20 h for 10-h fuels and
    20-200 h for 100-h fuels (the classes' bounds, Fosberg 1970).  Catches a drying rate off by 10 x, a
    stick that overshoots, and the 10-h and 100-h sticks swapped."""
    history = conditioned(hourly(400), FuelMoisture(0.15, 0.15, 0.15, 0.7, 1.0))
    for times, values, low_h, high_h in (
        (history.ten_hour_times_s, history.dead_10h_values, 2.0, 20.0),
        (history.hundred_hour_times_s, history.dead_100h_values, 20.0, 200.0),
    ):
        assert np.all(np.diff(values) <= 0) and values[1] < values[0]
        final = values[-1]
        assert values[-2] == pytest.approx(final, abs=1e-5)  # converged: within 0.001 moisture points
        lag_h = times[np.argmax(values <= final + (values[0] - final) / math.e)] / units.S_PER_H
        assert low_h <= lag_h <= high_h
    # The 10-h stick ends at its surface's equilibrium, which is above the air's EMC: at night the stick
    # radiates to the sky (Nelson's 3 C), its surface is cooler and moister than the air (0 to 3 points).
    final_10h = history.dead_10h_values[-1]
    assert final_10h == pytest.approx(history.surface_equilibrium_values[-1], abs=1e-5)
    assert 0.0 < final_10h - equilibrium_moisture(26.7, 0.2) < 0.03


def test_rain_wets_the_sticks_which_then_dry() -> None:
    """An inch of rain over two hours: the 10-h stick jumps by more than 20 points (to at most the 60 % cap),
    the 100-h stick by less (a thicker stick); afterwards both stay above the rainless run's and the 10-h
    dries every hour.  Catches rain ignored, rain read in metres as centimetres (100 x too little) and a
    rain that never leaves."""
    initial = FuelMoisture(0.06, 0.06, 0.08, 0.7, 1.0)
    dry = conditioned(hourly(48, humidity=0.3), initial)
    wet = conditioned(hourly(48, humidity=0.3, rain_m={10: 0.0127, 11: 0.0127}), initial)
    before, soaked = dry.dead_10h_values[11], wet.dead_10h_values[11:14].max()
    assert 0.20 < soaked - before and soaked <= 0.60
    assert np.all(wet.dead_10h_values[12:] > dry.dead_10h_values[12:])
    assert np.all(np.diff(wet.dead_10h_values[13:]) < 0)
    rise_100h = wet.dead_100h_values[6] - dry.dead_100h_values[6]
    assert 0.005 < rise_100h < soaked - before


def test_farsite_start_and_one_hour_rule() -> None:
    """At the stream's first record the 10-h and 100-h moistures are the initial ones and the 1-h is FARSITE's
    (4 x 1-h + 10-h) / 5 (its E there is the initial 1-h); later the 1-h is (4 E + M10) / 5 at every knot and
    linear in time between knots (checked at the midpoint against the knots' mean)."""
    initial = FuelMoisture(0.03, 0.04, 0.06, 0.7, 1.0)
    history = conditioned(hourly(6, temperature_c=25.0, humidity=0.25, cloud=0.25), initial)
    dead_1h, dead_10h, dead_100h = history.dead_at(0.0)
    # rel 1e-12 here and below: the same sums and means in another order, float64 rounding only.
    assert (float(dead_1h), float(dead_10h), float(dead_100h)) == pytest.approx((0.032, 0.04, 0.06), rel=1e-12)
    np.testing.assert_allclose(
        history.dead_1h_values, (4 * history.surface_equilibrium_values + history.dead_10h_values) / 5, rtol=1e-12
    )
    middle = history.moisture_at(1.5 * units.S_PER_H)
    assert middle.dead_1h == pytest.approx(history.dead_1h_values[1:3].mean(), rel=1e-12)
    assert (middle.live_herb, middle.live_woody) == (0.7, 1.0)


def test_none_keeps_the_moistures_as_given() -> None:
    initial = FuelMoisture(0.03, 0.04, 0.06, 0.7, 1.0)
    history = condition_dead_moistures(DeadMoistureModel.NONE, initial, hourly(6), JULY, 0.0, SEA_LEVEL_45N)
    assert history.moisture_at(5000.0) == initial


def test_bad_streams_are_refused_naming_the_input() -> None:
    initial = FuelMoisture(0.03, 0.04, 0.06, 0.7, 1.0)
    with pytest.raises(FireInputError, match="weather: needs at least one record"):
        conditioned([], initial)
    with pytest.raises(FireInputError, match="increasing time order: record 1"):
        conditioned([Record(0.0, 20.0, 0.3, 0.0, 0.0), Record(0.0, 20.0, 0.3, 0.0, 0.0)], initial)
    with pytest.raises(OutOfRangeError, match="weather relative_humidity"):
        conditioned([Record(0.0, 20.0, 30.0, 0.0, 0.0)], initial)  # percent for a fraction
    with pytest.raises(FireInputError, match="dead_1h must be one number"):
        conditioned(hourly(2), FuelMoisture(np.array([0.03, 0.04]), 0.04, 0.06, 0.7, 1.0))


# --- FARSITE's flatland fires: the head rate hour by hour ---------------------------------------------------
@pytest.mark.parametrize("run", ["3mph0deg7hr", "3mph60deg7hr"])
def test_flatland_head_rates_follow_farsite_hour_by_hour(flatland: Path, run: str) -> None:
    """FARSITE's head advance per hour along the wind (the farthest point of each hourly perimeter, projected
    on the head's direction, from the ignition polygon's) against `surface_fire` (fuel model 1, the 20-ft
    wind with the standard unsheltered adjustment, flat) averaged over the hour with the conditioned 1-h,
    10-h and 100-h moistures; every input from the project's files (inputs file, RAWS stream and its
    elevation, the LCP's latitude 45 and elevation 100 m).  2 %: FARSITE's front is a vector polygon
    resolved to 30 m, accelerating over its first minutes from the ignition polygon.  The moistures as
    given (NONE) miss by 5 to 33 %: this test tells the two apart."""
    project = read_farsite_input(flatland / "inputs" / f"flatland_{run}_RAWS.input")
    site = MoistureSite(latitude_deg=45.0, elevation_m=100.0)  # flatland.lcp's header
    first = project.weather.records[0]
    options = SpreadOptions(wind_height=WindHeight.TWENTY_FOOT)
    head = math.radians(first.wind_from_deg + 180.0)
    along = np.array([math.sin(head), math.cos(head)])

    def reach_m(wkb: bytes) -> float:
        return float(np.max(shapely.get_coordinates(shapely.from_wkb(wkb)) @ along))

    ignition = pyogrio.raw.read(flatland / "inputs" / "flatland_centerIgnit.shp")[2][0]
    name = f"flatland_centerIgnit_{run}_RAWS"
    perimeters = pyogrio.raw.read(flatland / "outputs" / name / f"{name}_Perimeters.shp")[2]
    reaches = [reach_m(ignition)] + [reach_m(p) for p in perimeters]
    farsite = np.diff(reaches) / 60.0  # m/min, hour by hour
    assert len(farsite) == 7

    for model, agrees in ((DeadMoistureModel.FARSITE_NELSON_2000, True), (DeadMoistureModel.NONE, False)):
        history = condition_dead_moistures(
            model, project.moisture_for(1), project.weather.records, project.start, project.weather.elevation_m, site
        )
        ours = []
        for hour in range(7):
            times_s = np.linspace(hour, hour + 1, 61) * units.S_PER_H
            rates = [
                surface_fire(1, history.moisture_at(t), first.wind_speed_mps, first.wind_from_deg, 0.0, 0.0, options)
                .ros_max_mps for t in times_s
            ]  # fmt: skip
            ours.append(np.mean(rates) * units.S_PER_MIN)
        if agrees:
            np.testing.assert_allclose(ours, farsite, rtol=0.02)
        else:
            assert np.all(np.abs(np.array(ours) / farsite - 1.0) > 0.04)


def test_flatland_spread_rate_raster_follows_the_conditioned_moisture(flatland: Path) -> None:
    """FARSITE's `_SpreadRate.asc` down the ignition's column (the head, wind from 0): each cell's rate against
    ours at the cell's arrival time, over the seven hours (2.70 to 3.30 m/min).  1.5 %: the raster is
    printed to 0.01 m/min (0.2 %) and a cell's rate is FARSITE's at the front's vertex nearest it, sampled
    within FARSITE's time step."""
    project = read_farsite_input(flatland / "inputs" / "flatland_3mph0deg7hr_RAWS.input")
    history = condition_dead_moistures(
        DeadMoistureModel.FARSITE_NELSON_2000, project.moisture_for(1), project.weather.records, project.start,
        project.weather.elevation_m, MoistureSite(latitude_deg=45.0, elevation_m=100.0),
    )  # fmt: skip
    name = "flatland_centerIgnit_3mph0deg7hr_RAWS"
    with rasterio.open(flatland / "outputs" / name / f"{name}_ArrivalTime.asc") as grid:
        arrival_min = grid.read(1)
    with rasterio.open(flatland / "outputs" / name / f"{name}_SpreadRate.asc") as grid:
        spread_m_min = grid.read(1)
    ignited = np.argwhere(arrival_min == 0)
    column = int(np.median(ignited[:, 1]))
    rows = np.arange(arrival_min.shape[0])
    ahead = (rows > ignited[:, 0].max()) & (arrival_min[:, column] > 0)
    first = project.weather.records[0]
    options = SpreadOptions(wind_height=WindHeight.TWENTY_FOOT)
    ours = [
        surface_fire(1, history.moisture_at(60.0 * t), first.wind_speed_mps, first.wind_from_deg, 0.0, 0.0, options)
        .ros_max_mps * units.S_PER_MIN for t in arrival_min[ahead, column]
    ]  # fmt: skip
    assert np.sum(ahead) > 35
    np.testing.assert_allclose(ours, spread_m_min[ahead, column], rtol=0.015)
