"""Dead fuel moisture conditioned by a weather stream: Nelson's (2000) fuel stick model as FARSITE runs it.

Nelson, R.M. Jr. 2000, "Prediction of diurnal change in 10-h fuel stick moisture content", Can. J. For.
Res. 30: 1071-1087, models a wood cylinder's radial profiles of temperature, bound water and free water
(liquid) driven by the air temperature and humidity, the solar radiation and the rain.  Bevins coded it as
the Fuel Moisture Stick library (version 0.7.0), extended to 100-h and 1000-h sticks after Carlson et al.
2007 (Int. J. Wildland Fire 16: 204-216); FARSITE conditions its dead fuels with that library by default
(`e_FSM_Default` in firelab/farsite `src/FMC_CI.h`; the stick in `src/newfms.cpp`, the weather, radiation
and timing in `src/FMC_FE2.cpp`, `src/FMC_FE3.cpp`, `src/FMC_FE22.cpp`, `src/cdtlib.cpp`).  This module
is written from those descriptions (read, not copied); the names of the C symbols are given where a
coefficient comes from them, so each can be checked.

What FARSITE does, and this module with it (`DeadMoistureModel.FARSITE_NELSON_2000`):

- the 10-h stick (radius 0.64 cm) and the 100-h stick (2.0 cm) start at the initial 10-h and 100-h
  moistures at the first record of the stream and are advanced 60 min (10-h) or 120 min (100-h) at a
  time (`MoistCalcInterval`, `src/FMC_CI.cpp`), each step driven by the records in that interval
  (time-weighted mean temperature, humidity and cloud cover, `CI::RAWS_GetData`), the air adjusted from
  the station's elevation to the site's (Rothermel et al. 1986, `FmsThread::SiteSpecific`), and the solar
  radiation at the step's start (`FmsThread::SimpleRadiation`);
- inside a step the stick sees the weather ramp linearly from the previous step's to this one's
  (`Fms_Update`), in moisture sub-steps of 0.1 h (10-h) and 0.2 h (100-h);
- between step ends, moistures are interpolated linearly in time (`FE2::GetMx`);
- the 1-h moisture is not a stick of its own: it is (4 E + M10) / 5, where E is the 10-h stick's surface
  equilibrium moisture and M10 its mean moisture (`FELocalSite::GetFireEnvironment`,
  `src/fsxwfms2.cpp`); at the stream's first record E is the initial 1-h moisture (`CopyMoistureHistory`);
- stick moistures and E are floored at 2 % (`_MinStickMoist`, `src/FMC_FE3.cpp`).

Where this module departs from FARSITE (each named in docs/farsite.md): rain in the first step counts
(FARSITE starts its cumulative rain at the first step's end, so rain in the first hour is lost); the
weather ramp is not extrapolated past the step's end in the extra sub-step Bevins' loop makes; the sun's
azimuth is the true one (FARSITE's `CDT_SunPosition` uses hour angle - 180 degrees, which matters on slopes
only); the optical air mass uses the site's elevation in metres (FARSITE divides metres by 3.2808 twice).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from enum import Enum
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from firedevs import units
from firedevs.fire._checks import checked
from firedevs.fire.errors import FireInputError, OutOfRangeError
from firedevs.fire.moisture import FuelMoisture


class DeadMoistureModel(Enum):
    """How dead fuel moistures change through a run."""

    NONE = "none"  # the moistures as given, all run long
    FARSITE_NELSON_2000 = "farsite-nelson-2000"  # Nelson (2000) sticks, conditioned as FARSITE does


class WeatherRecord(Protocol):
    """One weather observation, in SI units (`firedevs.gis.farsite.RawsRecord` is one)."""

    @property
    def time_s(self) -> float: ...  # since the run's start; the record holds until the next one

    @property
    def temperature_c(self) -> float: ...

    @property
    def relative_humidity(self) -> float: ...  # fraction

    @property
    def precipitation_m(self) -> float: ...  # fallen over the record's period

    @property
    def cloud_cover(self) -> float: ...  # fraction


@dataclass(frozen=True)
class MoistureSite:
    """Where the fuel lies: the solar radiation and the air's adjustment from the weather station depend on it.

    `latitude_deg` north positive; `aspect_deg` the direction the slope faces, clockwise from north;
    `canopy_cover` the fraction of the sky hidden by canopy (FARSITE's radiation passes 1 - cover).
    """

    latitude_deg: float
    elevation_m: float
    slope_deg: float = 0.0
    aspect_deg: float = 0.0
    canopy_cover: float = 0.0

    def __post_init__(self) -> None:
        checked("latitude_deg", self.latitude_deg, low=-90.0, high=90.0)
        checked("elevation_m", self.elevation_m, low=-500.0, high=9000.0)
        checked("slope_deg", self.slope_deg, low=0.0, high=90.0)
        checked("aspect_deg", self.aspect_deg, low=0.0, high=360.0)
        checked("canopy_cover", self.canopy_cover, low=0.0, high=1.0)


# ---------------------------------------------------------------------------------------------------------
# Physical constants of Nelson's (2000) stick model (Bevins' FMS 0.7.0 names in brackets).
# ---------------------------------------------------------------------------------------------------------
PSYCHROMETRIC_CONSTANT_PER_C = 0.000772  # [Ap]
CELL_CAVITY_WIDTH_RATIO = 0.8  # cell cavity / total cell width [Aw]
CELL_CAVITY_DIAMETER_CM = 0.0023  # [Wl]
SURFACE_TENSION_DYN_CM = 72.8  # water [St]
SATURATED_PERMEABILITY_CM2 = 2.0e-13  # water-saturated stick [Aks]
SATURATION_SURFACE_HUMIDITY = 0.99  # the stick surface's humidity when wet [Hfs]
PRANDTL_NUMBER = 0.7  # air [Pr]
SCHMIDT_NUMBER = 0.58  # water vapour in air [Sc]
THERMAL_DIFFUSIVITY_CM2_H = 8.0  # wood [Thdiff]
MAX_STICK_TEMPERATURE_C = 71.0  # cap on interior temperatures in Fms_Update
DAY_SKY_TEMPERATURE_C = 6.0  # clear-sky radiative temperature by day [Tcd]
NIGHT_SKY_TEMPERATURE_C = 3.0  # and by night [Tcn]
# Long-wave radiative heat transfer coefficients (cal/cm2-h-C): 4 x 3600 x Stefan-Boltzmann (1.37e-12
# cal/cm2-s-K4) x emissivity 0.85 x T_sky^3 / pi, at the day and night sky temperatures in kelvin as Nelson
# converts them (`units.KELVIN_AT_ZERO_CELSIUS_NELSON`) [Hrd, Hrn].
DAY_RADIATIVE_TRANSFER_CAL_CM2_H_C = 0.116171
NIGHT_RADIATIVE_TRANSFER_CAL_CM2_H_C = 0.112467
# Pyranometer millivolts per W/m2 [Smv], fraction of the solar constant per millivolt (0.07) and the solar
# radiation received by half the stick per unit fraction, cal/cm2-h [Srf]: sr = Srf x 0.07 x W / Smv.
PYRANOMETER_W_M2_PER_MV = 94.743
SOLAR_CONSTANT_FRACTION_PER_MV = 0.07
HALF_STICK_RADIATION_CAL_CM2_H = 14.82052
# Saturations (free water volume / cavity volume) below which liquid columns break [Sir] and at which the
# meniscus enters the tapered cell ends [Scr = 4 Sir], from cell overlap 0.25 and Aw.
IRREDUCIBLE_SATURATION = 0.0714285
CRITICAL_SATURATION = 0.285714
WOOD_SUBSTANCE_DENSITY_G_CM3 = 1.53  # cell wall substance: max moisture = 1/density - 1/1.53
SEA_LEVEL_PRESSURE_CAL_CM3 = 0.0242  # in the vapour diffusivity
BAROMETRIC_PRESSURE_CAL_CM3 = 0.0218  # the stick's, as FARSITE sets it (e_BaroPres, FMC_FE3.cpp)
HINDERED_VAPOUR_DIFFUSION = 0.016  # Nelson: 62.5 times smaller than bulk vapour diffusion
GAS_CONSTANT_CAL_MOL_K = 1.987
WATER_MOLAR_MASS_G_MOL = 18.0
AIR_SPECIFIC_HEAT_CAL_G_C = 0.24
MIN_STICK_MOISTURE = 0.02  # FARSITE's floor on stick and equilibrium moistures (_MinStickMoist)


@dataclass(frozen=True)
class NelsonStick:
    """The properties of one of Nelson's fuel sticks (Bevins' FMS 0.7.0 `Fms_CreateStick` arguments)."""

    name: str
    nodes: int
    radius_cm: float
    length_cm: float
    density_g_cm3: float
    moisture_step_h: float
    diffusivity_step_h: float
    max_rain_moisture: float  # g/g, local moisture content a rain can bring the surface to [wmx]
    planar_heat_transfer_cal_cm2_h_c: float  # [hc]
    adsorption_transfer_cm_h: float  # surface mass transfer rates [stca, stcd]
    desorption_transfer_cm_h: float
    first_rain_runoff: float  # runoff factors: first rainy observation, and the following ones [rai0, rai1]
    later_rain_runoff: float
    storm_transition_cm: float  # rain per observation (divided by pi) above which it is a rainstorm [stv]
    water_film: float  # g/g added by the water film in a rainstorm [wfilmk]

    def __post_init__(self) -> None:
        if self.nodes < 3 or self.nodes > 64:
            raise OutOfRangeError("nodes", f"must be in [3, 64], got {self.nodes}")


# Bevins' FMS 0.7.0 `Fms_Create10Hour` and `Fms_Create100Hour`, the sticks FARSITE conditions (FARSITE's own
# moisture time steps: 0.10 h and 0.20 h, where the library's comments give 0.02 and 0.05).
TEN_HOUR_STICK = NelsonStick(
    name="10-h", nodes=11, radius_cm=0.64, length_cm=50.0, density_g_cm3=0.40, moisture_step_h=0.10,
    diffusivity_step_h=0.25, max_rain_moisture=0.60, planar_heat_transfer_cal_cm2_h_c=0.38,
    adsorption_transfer_cm_h=0.02, desorption_transfer_cm_h=0.06, first_rain_runoff=0.55, later_rain_runoff=0.15,
    storm_transition_cm=0.05, water_film=0.05,
)  # fmt: skip
HUNDRED_HOUR_STICK = NelsonStick(
    name="100-h", nodes=11, radius_cm=2.0, length_cm=100.0, density_g_cm3=0.40, moisture_step_h=0.20,
    diffusivity_step_h=0.25, max_rain_moisture=0.40, planar_heat_transfer_cal_cm2_h_c=0.30,
    adsorption_transfer_cm_h=0.012, desorption_transfer_cm_h=0.06, first_rain_runoff=0.05, later_rain_runoff=0.12,
    storm_transition_cm=5.0, water_film=0.005,
)  # fmt: skip
# FARSITE's conditioning intervals (`MoistCalcInterval`, FMC_CI.cpp): 60 min for 10-h, 120 min for 100-h.
TEN_HOUR_INTERVAL_S = 60.0 * units.S_PER_MIN
HUNDRED_HOUR_INTERVAL_S = 120.0 * units.S_PER_MIN


# ---------------------------------------------------------------------------------------------------------
# Nelson's equations, one function each.
# ---------------------------------------------------------------------------------------------------------
def saturation_vapour_pressure_cal_cm3(temperature_k: float) -> float:
    """Water's saturation vapour pressure (cal/cm3): Nelson's Clausius-Clapeyron fit 2.39e-5 exp(20.58 - 5205/T)."""
    return 0.0000239 * math.exp(20.58 - 5205.0 / temperature_k)


def dew_point_k(air_temperature_k: float, relative_humidity: float) -> float:
    """The dew point (K) of air at this temperature and humidity (fraction), from the same vapour pressure fit."""
    return 5205.0 / (5205.0 / air_temperature_k - math.log(relative_humidity))


def isotherm_coefficients(temperature_c: float) -> tuple[float, float]:
    """Nelson's sorption isotherm coefficients (c1 g/g, c2 dimensionless) at a stick temperature."""
    return 0.1617 - 0.001419 * temperature_c, 0.4657 + 0.003578 * temperature_c


def equilibrium_moisture(temperature_c: float, relative_humidity: float) -> float:
    """Equilibrium moisture content (g/g) of wood at this temperature and humidity: c1 (-ln(1 - h))^c2."""
    checked("relative_humidity", relative_humidity, low=0.0, high=SATURATION_SURFACE_HUMIDITY)
    c1, c2 = isotherm_coefficients(temperature_c)
    return c1 * (-math.log(1.0 - relative_humidity)) ** c2


def fibre_saturation_moisture(temperature_c: float) -> float:
    """The fibre saturation point (g/g): the isotherm at the saturated surface humidity 0.99."""
    c1, c2 = isotherm_coefficients(temperature_c)
    return c1 * (-math.log(1.0 - SATURATION_SURFACE_HUMIDITY)) ** c2


def latent_heat_cal_mol(temperature_k: float) -> float:
    """Latent heat of vaporization of water (cal/mol)."""
    return 13550.0 - 10.22 * temperature_k


def sorption_heat_cal_mol(moisture: float) -> float:
    """Differential heat of sorption of bound water (cal/mol) at a moisture content (g/g)."""
    return 5040.0 * math.exp(-14.0 * moisture)


def water_kinematic_viscosity_cm2_s(temperature_k: float) -> float:
    """Kinematic viscosity of liquid water (cm2/s), Nelson's fit (valid below 338.76 K)."""
    return 0.00439 + 0.00000177 * (338.76 - temperature_k) ** 2.1237


def bound_water_diffusivity_cm2_h(
    temperature_c: float, moisture: float, surface_humidity: float, fibre_saturation: float, stick: NelsonStick
) -> float:
    """Nelson's bound water diffusivity (cm2/h): vapour diffusion through the cell cavities plus bound water
    diffusion in the cell walls, at a node's temperature and moisture (the surface humidity sets the
    isotherm's slope below the fibre saturation point, as Bevins codes it for every node)."""
    tk = temperature_c + units.KELVIN_AT_ZERO_CELSIUS_NELSON
    latent = latent_heat_cal_mol(tk)
    vapour_specific_heat_cal_mol_k = 7.22 + 0.002374 * tk + 2.67e-07 * tk * tk
    vapour_diffusivity_cm2_h = (
        0.22 * units.S_PER_H * (SEA_LEVEL_PRESSURE_CAL_CM3 / BAROMETRIC_PRESSURE_CAL_CM3)
        * (tk / units.KELVIN_AT_ZERO_CELSIUS_NELSON) ** 1.75
    )
    saturation = saturation_vapour_pressure_cal_cm3(tk)
    c1, c2 = isotherm_coefficients(temperature_c)
    if moisture < fibre_saturation:
        bound = moisture
        log_humidity = -math.log(1.0 - surface_humidity)
        humidity_per_moisture = (1.0 - surface_humidity) * log_humidity ** (1.0 - c2) / (c1 * c2)
    else:
        bound = fibre_saturation
        log_humidity = -math.log(1.0 - SATURATION_SURFACE_HUMIDITY)
        humidity_per_moisture = (1.0 - SATURATION_SURFACE_HUMIDITY) * log_humidity ** (1.0 - c2) / (c1 * c2)
    adsorbed_specific_volume = 1.0 / (1.3 - 0.64 * bound)
    adsorbed_fraction = adsorbed_specific_volume * bound / (0.685 + adsorbed_specific_volume * bound)
    cell_wall_fraction = (0.685 + adsorbed_specific_volume * bound) / (
        1.0 / stick.density_g_cm3 + adsorbed_specific_volume * bound
    )
    wall_radius_factor = 1.0 - math.sqrt(1.0 - cell_wall_fraction)
    whole_wood_factor = 1.0 / (wall_radius_factor * cell_wall_fraction)
    tortuosity = 1.0 / (2.0 - adsorbed_fraction)
    activation_cal_mol = (latent + sorption_heat_cal_mol(bound) - vapour_specific_heat_cal_mol_k * tk) / 1.2
    vapour_part = (
        WATER_MOLAR_MASS_G_MOL * HINDERED_VAPOUR_DIFFUSION * (1.0 - cell_wall_fraction) * vapour_diffusivity_cm2_h
        * saturation * humidity_per_moisture / (stick.density_g_cm3 * GAS_CONSTANT_CAL_MOL_K * tk)
    )  # fmt: skip
    wall_part = units.S_PER_H * 0.0985 * tortuosity * whole_wood_factor * math.exp(
        -activation_cal_mol / (GAS_CONSTANT_CAL_MOL_K * tk)
    )
    return vapour_part + wall_part


def stick_radiation_cal_cm2_h(solar_radiation_w_m2: float) -> float:
    """The solar radiation received by half of a stick (cal/cm2-h) from a pyranometer's W/m2."""
    fraction_of_solar_constant = SOLAR_CONSTANT_FRACTION_PER_MV * solar_radiation_w_m2 / PYRANOMETER_W_M2_PER_MV
    return HALF_STICK_RADIATION_CAL_CM2_H * fraction_of_solar_constant


def radiative_transfer(solar_radiation_w_m2: float) -> tuple[float, float]:
    """The sky temperature (C) and long-wave radiative heat transfer coefficient (cal/cm2-h-C): day or night."""
    if SOLAR_CONSTANT_FRACTION_PER_MV * solar_radiation_w_m2 / PYRANOMETER_W_M2_PER_MV < 1e-6:
        return NIGHT_SKY_TEMPERATURE_C, NIGHT_RADIATIVE_TRANSFER_CAL_CM2_H_C
    return DAY_SKY_TEMPERATURE_C, DAY_RADIATIVE_TRANSFER_CAL_CM2_H_C


def dry_surface_temperature_c(
    air_temperature_c: float, solar_radiation_w_m2: float, stick: NelsonStick
) -> float:
    """The stick surface's temperature (C) from its energy balance without evaporation: sun in, long-wave to
    the sky and convection to the air."""
    sky_c, radiative = radiative_transfer(solar_radiation_w_m2)
    absorbed = stick_radiation_cal_cm2_h(solar_radiation_w_m2)
    return air_temperature_c + (absorbed - radiative * (air_temperature_c - sky_c)) / (
        radiative + stick.planar_heat_transfer_cal_cm2_h_c
    )


def vapour_transfer_factor(stick: NelsonStick) -> float:
    """The stick surface's vapour transfer factor (cal/cm2-h-C) from its heat transfer coefficient, by the
    heat and mass transfer analogy: 0.622 hc (Pr / Sc)^0.667 (0.622 = molar mass ratio water / air)."""
    return 0.622 * stick.planar_heat_transfer_cal_cm2_h_c * (PRANDTL_NUMBER / SCHMIDT_NUMBER) ** 0.667


def vapour_heat_transfer(latent_heat: float, stick: NelsonStick) -> float:
    """The stick's heat transfer coefficient by vapour exchange (cal/cm2-h-C) at this latent heat (cal/mol)."""
    return (vapour_transfer_factor(stick) * PSYCHROMETRIC_CONSTANT_PER_C / AIR_SPECIFIC_HEAT_CAL_G_C) * (
        latent_heat / WATER_MOLAR_MASS_G_MOL
    )


def surface_vapour_pressure_cal_cm3(
    air_vapour_pressure: float, air_temperature_k: float, surface_temperature_k: float, latent_heat: float,
    sorption_heat: float,
) -> float:
    """The water vapour pressure at the stick's surface (cal/cm3): the air's, raised by the psychrometric
    term of a surface cooler than the air."""
    pressure = air_vapour_pressure + PSYCHROMETRIC_CONSTANT_PER_C * BAROMETRIC_PRESSURE_CAL_CM3 * (
        latent_heat / (latent_heat + sorption_heat)
    ) * (air_temperature_k - surface_temperature_k)
    return max(pressure, 0.000001)


# ---------------------------------------------------------------------------------------------------------
# Weather at the site: Rothermel et al. (1986) elevation adjustment, and FARSITE's simple solar radiation.
# ---------------------------------------------------------------------------------------------------------
def site_air(
    temperature_c: float, relative_humidity: float, station_elevation_m: float, site_elevation_m: float
) -> tuple[float, float]:
    """Air temperature (C) and humidity (fraction) at the site from the station's: Rothermel, Wilson, Morris
    and Sackett 1986 (USDA For. Serv. Res. Pap. INT-359), 5.5 F and 1.1 F of dew point per 1000 ft of
    descent, dew point by their fit dp = -398 - 7469 / (ln h - 7469 / (T + 398)) in F; capped at 99 %."""
    checked("relative_humidity", relative_humidity, low=1e-6, high=1.0)
    descent_kft = (station_elevation_m - site_elevation_m) / units.M_PER_KILOFOOT
    station_f = float(units.celsius_to_fahrenheit(temperature_c))
    dew_f = -398.0 - 7469.0 / (math.log(relative_humidity) - 7469.0 / (station_f + 398.0))
    site_f = station_f + 5.5 * descent_kft
    site_dew_f = dew_f + 1.1 * descent_kft
    humidity = math.exp(7469.0 * (1.0 / (site_f + 398.0) - 1.0 / (site_dew_f + 398.0)))
    return float(units.fahrenheit_to_celsius(site_f)), min(humidity, 0.99)


SOLAR_CONSTANT_W_M2 = 1370.0  # FARSITE's SimpleRadiation
ATMOSPHERIC_TRANSPARENCY = 0.7  # "moderate forest (blue) haze" (Bevins' cdtlib, after MTCLIM)
OPTICAL_AIR_MASS_PER_M = 0.0001467  # air mass falls with elevation (MTCLIM, in Bevins' CDT_SolarRadiation)
_J2000 = datetime(2000, 1, 1, 12)  # the epoch of the sun's position: 1 January 2000, 12 h


def sun_position_deg(solar_time: datetime, latitude_deg: float) -> tuple[float, float]:
    """The sun's altitude and azimuth (degrees, azimuth clockwise from north) at a clock time read as mean
    solar time, as FARSITE reads its weather stream's hours (longitude and time zone 0).

    Low-precision sun of Montenbruck and Pfleger ("Astronomy on the Personal Computer", MiniSun, about 1
    arc minute) and the mean sidereal time of the IAU 1982 expression."""
    epoch_days = (solar_time - _J2000).total_seconds() / units.S_PER_DAY
    centuries = epoch_days / units.DAYS_PER_JULIAN_CENTURY
    two_pi = 2.0 * math.pi
    anomaly = two_pi * ((0.993133 + 99.997361 * centuries) % 1.0)
    longitude_offset = 6893.0 * math.sin(anomaly) + 72.0 * math.sin(2.0 * anomaly)
    ecliptic_longitude = two_pi * (
        (0.7859453 + anomaly / two_pi + (6191.2 * centuries + longitude_offset) / units.ARCSEC_PER_CIRCLE) % 1.0
    )
    obliquity_cos, obliquity_sin = 0.91748, 0.39778  # of the ecliptic, 23.44 degrees
    x = math.cos(ecliptic_longitude)
    y = obliquity_cos * math.sin(ecliptic_longitude)
    z = obliquity_sin * math.sin(ecliptic_longitude)
    rho = math.sqrt(1.0 - z * z)
    declination = math.atan2(z, rho)
    right_ascension_h = units.ANGLE_HOURS_PER_RAD * 2.0 * math.atan(y / (x + rho)) % 24.0
    midnight = solar_time.replace(hour=0, minute=0, second=0, microsecond=0)
    universal_h = (solar_time - midnight).total_seconds() / units.S_PER_H
    midnight_centuries = (midnight - _J2000).total_seconds() / units.S_PER_DAY / units.DAYS_PER_JULIAN_CENTURY
    sidereal_h = (
        6.697374558 + 1.0027379093 * universal_h
        + (8640184.812866 + (0.093104 - 6.2e-6 * midnight_centuries) * midnight_centuries)
        * midnight_centuries / units.S_PER_H
    ) % 24.0  # fmt: skip
    hour_angle = float(units.deg_to_rad(units.DEG_PER_ANGLE_HOUR * (sidereal_h - right_ascension_h)))
    latitude = float(units.deg_to_rad(latitude_deg))
    sin_altitude = math.sin(latitude) * math.sin(declination) + math.cos(latitude) * math.cos(
        declination
    ) * math.cos(hour_angle)
    altitude = math.asin(max(-1.0, min(1.0, sin_altitude)))
    azimuth = math.atan2(
        math.sin(hour_angle), math.cos(hour_angle) * math.sin(latitude) - math.tan(declination) * math.cos(latitude)
    )
    return float(units.rad_to_deg(altitude)), (float(units.rad_to_deg(azimuth)) + 180.0) % 360.0


def solar_radiation_w_m2(solar_time: datetime, cloud_cover: float, site: MoistureSite) -> float:
    """Direct solar radiation on the site's ground (W/m2), FARSITE's SimpleRadiation: the solar constant
    through an atmosphere of transparency 0.7 over the optical air mass, the clouds (1 - cover) and the
    canopy (1 - cover), on the slope's plane; zero with the sun below the horizon or behind the slope."""
    checked("cloud_cover", cloud_cover, low=0.0, high=1.0)
    altitude_deg, azimuth_deg = sun_position_deg(solar_time, site.latitude_deg)
    if altitude_deg <= 0.0:
        return 0.0
    altitude, slope = float(units.deg_to_rad(altitude_deg)), float(units.deg_to_rad(site.slope_deg))
    incidence_cos = math.cos(slope) * math.sin(altitude) + math.sin(slope) * math.cos(altitude) * math.cos(
        float(units.deg_to_rad(azimuth_deg - site.aspect_deg))
    )
    if incidence_cos <= 0.0:
        return 0.0
    air_mass = math.exp(-OPTICAL_AIR_MASS_PER_M * site.elevation_m) / math.sin(altitude)
    transmitted = ATMOSPHERIC_TRANSPARENCY**air_mass * (1.0 - cloud_cover) * (1.0 - site.canopy_cover)
    return SOLAR_CONSTANT_W_M2 * transmitted * incidence_cos


# ---------------------------------------------------------------------------------------------------------
# The stick: radial nodes from the surface (index 0) to the centre (last).
# ---------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StickWeather:
    """The weather one stick step ends at: air at the site, solar radiation and rain since the step before."""

    air_temperature_c: float
    relative_humidity: float  # fraction
    solar_radiation_w_m2: float
    rain_cm: float  # fallen over the step


@dataclass
class _StickState:
    """Mutable radial profiles of a stick, in Nelson's units (g/g, C, cm2/h); private to `_NelsonStickModel`."""

    temperature_c: NDArray[np.float64]
    moisture: NDArray[np.float64]
    saturation: NDArray[np.float64]
    diffusivity_cm2_h: NDArray[np.float64]
    surface_humidity: float
    fibre_saturation: float
    water_film: float = 0.0
    surface_equilibrium: float = 0.0
    rain_before_cm: float = 0.0  # the previous step's rain (divided by pi), to tell the first rainy step


@dataclass
class _NelsonStickModel:
    """A stick's geometry (fixed) and state, advanced one weather step at a time."""

    stick: NelsonStick
    state: _StickState = field(init=False)

    def __post_init__(self) -> None:
        s = self.stick
        self.node_spacing_cm = s.radius_cm / (s.nodes - 1)
        self.radius_of_node_cm = s.radius_cm - self.node_spacing_cm * np.arange(s.nodes)
        outer = np.concatenate(([s.radius_cm], s.radius_cm - self.node_spacing_cm * (np.arange(1, s.nodes) - 0.5)))
        inner = np.concatenate((outer[1:], [0.0]))
        self.volume_fraction = (outer**2 - inner**2) / s.radius_cm**2
        self.max_moisture = 1.0 / s.density_g_cm3 - 1.0 / WOOD_SUBSTANCE_DENSITY_G_CM3
        self.evaporation_factor = vapour_transfer_factor(s) / (
            AIR_SPECIFIC_HEAT_CAL_G_C * s.density_g_cm3 * s.radius_cm
        )
        cavity_radius_cm = 0.5 * CELL_CAVITY_WIDTH_RATIO * CELL_CAVITY_DIAMETER_CM
        self.capillary_factor = (
            units.S_PER_H * math.pi * SURFACE_TENSION_DYN_CM * cavity_radius_cm**2
            / (16.0 * s.radius_cm**2 * s.length_cm * s.density_g_cm3)
        )  # fmt: skip
        self.free_water_factor = SURFACE_TENSION_DYN_CM / (
            s.density_g_cm3 * CELL_CAVITY_DIAMETER_CM * CRITICAL_SATURATION
        )

    def start(self, air_temperature_c: float, relative_humidity: float, moisture: float) -> None:
        """A uniform stick at the air's temperature, its surface at the air's humidity (`Fms_Initialize`)."""
        n = self.stick.nodes
        self.state = _StickState(
            temperature_c=np.full(n, air_temperature_c),
            moisture=np.full(n, moisture),
            saturation=np.zeros(n),
            diffusivity_cm2_h=np.zeros(n),
            surface_humidity=relative_humidity,
            fibre_saturation=moisture + 0.1,  # Bevins' start, replaced at the first sub-step
            surface_equilibrium=moisture,
        )
        self._update_diffusivity()

    def _update_diffusivity(self) -> None:
        st = self.state
        st.diffusivity_cm2_h = np.array(
            [
                bound_water_diffusivity_cm2_h(t, w, st.surface_humidity, st.fibre_saturation, self.stick)
                for t, w in zip(st.temperature_c, st.moisture, strict=True)
            ]
        )

    def mean_moisture(self) -> float:
        """The volume-weighted mean moisture (g/g) with the water film, capped at the rain maximum."""
        mean = float(np.dot(self.state.moisture, self.volume_fraction)) + self.state.water_film
        return min(mean, self.stick.max_rain_moisture)

    def advance(self, duration_h: float, before: StickWeather, after: StickWeather) -> None:
        """Advance the stick over a weather step whose conditions ramp linearly from `before` to `after`.

        Bevins' loop makes one sub-step beyond the step's length (sub-steps at dt, 2 dt, ..., T + dt); FARSITE
        runs it so and so does this model, holding the weather at `after` in that last sub-step."""
        s, st = self.stick, self.state
        dt = s.moisture_step_h
        rain_cm = after.rain_cm / math.pi  # Nelson's rain per observation is divided by pi
        if rain_cm > 0.00001 and st.rain_before_cm < 0.00001:
            runoff = s.first_rain_runoff * (1.0 - math.exp(-100.0 * rain_cm))
            if after.relative_humidity < before.relative_humidity:
                runoff *= 0.15
        else:
            runoff = s.later_rain_runoff * rain_cm / duration_h
        rain_gain = runoff * dt
        st.rain_before_cm = rain_cm
        steps = round(duration_h / dt) + 1
        next_diffusivity_h = s.diffusivity_step_h
        for k in range(1, steps + 1):
            elapsed_h = k * dt
            f = min(elapsed_h / duration_h, 1.0)
            weather = StickWeather(
                before.air_temperature_c + (after.air_temperature_c - before.air_temperature_c) * f,
                before.relative_humidity + (after.relative_humidity - before.relative_humidity) * f,
                before.solar_radiation_w_m2 + (after.solar_radiation_w_m2 - before.solar_radiation_w_m2) * f,
                after.rain_cm,
            )
            self._sub_step(weather, rain_cm, rain_gain)
            if next_diffusivity_h - elapsed_h < 0.5 * dt:
                self._update_diffusivity()
                next_diffusivity_h += s.diffusivity_step_h

    def _sub_step(self, weather: StickWeather, rain_over_pi_cm: float, rain_gain: float) -> None:
        """One moisture sub-step: `rain_over_pi_cm` is the step's rain divided by pi (Nelson's measure of a
        rainstorm), `rain_gain` the surface moisture a rainy sub-step adds (g/g)."""
        s, st = self.stick, self.state
        dt, dx, x = s.moisture_step_h, self.node_spacing_cm, self.radius_of_node_cm
        t, w, sat = st.temperature_c, st.moisture, st.saturation
        air_k = weather.air_temperature_c + units.KELVIN_AT_ZERO_CELSIUS_NELSON
        dew_k = dew_point_k(air_k, weather.relative_humidity)
        dew_c = dew_k - units.KELVIN_AT_ZERO_CELSIUS_NELSON
        air_vapour = weather.relative_humidity * saturation_vapour_pressure_cal_cm3(air_k)

        # The surface: temperature, fibre saturation, humidity and equilibrium moisture.
        dry_c = dry_surface_temperature_c(weather.air_temperature_c, weather.solar_radiation_w_m2, s)
        latent = latent_heat_cal_mol(dry_c + units.KELVIN_AT_ZERO_CELSIUS_NELSON)
        sorption = sorption_heat_cal_mol(w[0])
        _, radiative = radiative_transfer(weather.solar_radiation_w_m2)
        vapour = vapour_heat_transfer(latent, s)
        t[0] = dry_c - vapour * (dry_c - weather.air_temperature_c) / (
            radiative + s.planar_heat_transfer_cal_cm2_h_c + vapour
        )
        surface_k = t[0] + units.KELVIN_AT_ZERO_CELSIUS_NELSON
        st.fibre_saturation = fibre_saturation_moisture(t[0])
        free_range = self.max_moisture - st.fibre_saturation
        surface_saturation_pressure = saturation_vapour_pressure_cal_cm3(surface_k)
        surface_pressure = surface_vapour_pressure_cal_cm3(air_vapour, air_k, surface_k, latent, sorption)
        st.surface_humidity = min(surface_pressure / surface_saturation_pressure, SATURATION_SURFACE_HUMIDITY)
        c1, c2 = isotherm_coefficients(t[0])
        st.surface_equilibrium = c1 * (-math.log(1.0 - st.surface_humidity)) ** c2

        # The surface moisture: rain, evaporation or condensation of free water, or bound water exchange.
        stagnant = False
        if rain_over_pi_cm > 0.0:
            t[0] = dry_c
            st.surface_humidity = SATURATION_SURFACE_HUMIDITY
            if rain_over_pi_cm >= s.storm_transition_cm:
                st.water_film = s.water_film
                w[0] = s.max_rain_moisture
            else:
                st.water_film = 0.0
                w[0] = min(w[0] + rain_gain, s.max_rain_moisture)
                sat[0] = max((w[0] - st.fibre_saturation) / free_range, 0.0)
        else:
            st.water_film = 0.0
            if w[0] > st.fibre_saturation:
                st.surface_humidity = SATURATION_SURFACE_HUMIDITY
                dew_pressure = saturation_vapour_pressure_cal_cm3(dew_k)
                if t[0] <= dew_c and surface_saturation_pressure > dew_pressure:
                    evaporation = 0.0
                else:
                    evaporation = (
                        self.evaporation_factor * (surface_saturation_pressure - dew_pressure)
                        / BAROMETRIC_PRESSURE_CAL_CM3
                    )  # fmt: skip
                before = w[0]
                w[0] -= evaporation * 2.0 * dt
                if evaporation > 0.0:
                    w[0] -= dt * self.capillary_factor / water_kinematic_viscosity_cm2_s(surface_k)
                w[0] = min(w[0], s.max_rain_moisture)
                if w[0] == before:
                    stagnant = True
                else:
                    sat[0] = (w[0] - st.fibre_saturation) / free_range
                    if w[0] < before:
                        sat[0] = max(sat[0], 0.0)
            elif t[0] <= dew_c:
                dew_pressure = saturation_vapour_pressure_cal_cm3(dew_k)
                condensation = 0.0 if surface_pressure > dew_pressure else (
                    self.evaporation_factor * (surface_pressure - dew_pressure) / BAROMETRIC_PRESSURE_CAL_CM3
                )
                w[0] -= condensation * 2.0 * dt
                sat[0] = max((w[0] - st.fibre_saturation) / free_range, 0.0)
            elif w[0] != st.surface_equilibrium:
                transfer = s.desorption_transfer_cm_h if w[0] > st.surface_equilibrium else s.adsorption_transfer_cm_h
                biot = transfer * dx / st.diffusivity_cm2_h[0]
                w[0] = (w[1] + biot * st.surface_equilibrium) / (1.0 + biot)
                sat[0] = 0.0

        # The interior: free water (saturation) or bound water diffusion, and heat conduction.
        w_old, s_old, t_old = w.copy(), sat.copy(), t.copy()
        capacity = x[1:-1] * dx / dt
        if not stagnant:
            excess = (w - st.fibre_saturation) / free_range
            sat[:] = np.maximum(excess, 0.0)
            transport = np.zeros_like(w)
            liquid = (excess > IRREDUCIBLE_SATURATION) & (excess < CRITICAL_SATURATION)
            if np.any(liquid):
                permeability = SATURATED_PERMEABILITY_CM2 * (2.0 * np.sqrt(excess[liquid] / CRITICAL_SATURATION) - 1.0)
                viscosity = water_kinematic_viscosity_cm2_s(surface_k)
                transport[liquid] = (
                    permeability / (viscosity * free_range) * x[liquid] * self.free_water_factor
                    * (CRITICAL_SATURATION / excess[liquid]) ** 1.5
                )  # fmt: skip
            bound = x * st.diffusivity_cm2_h
            sat[1:-1] = np.minimum(_nodal_average(s_old, transport, capacity, dx), 1.0)
            sat[-1] = sat[-2]
            if np.all(sat[1:-1] >= IRREDUCIBLE_SATURATION):
                w[1:-1] = np.minimum(st.fibre_saturation + sat[1:-1] * free_range, s.max_rain_moisture)
            else:
                w[1:-1] = np.minimum(_nodal_average(w_old, bound, capacity, dx), s.max_rain_moisture)
            w[-1] = w[-2]
        conduction = THERMAL_DIFFUSIVITY_CM2_H * x
        t[1:-1] = np.minimum(_nodal_average(t_old, conduction, capacity, dx), MAX_STICK_TEMPERATURE_C)
        t[-1] = t[-2]


def _nodal_average(
    old: NDArray[np.float64], conductance: NDArray[np.float64], capacity: NDArray[np.float64], dx: float
) -> NDArray[np.float64]:
    """Nelson's nodal update: each interior node becomes the weighted mean of its old value (weight x dx / dt)
    and its two neighbours' (weights their conductance / dx)."""
    east, west = conductance[2:] / dx, conductance[:-2] / dx
    return (east * old[2:] + west * old[:-2] + capacity * old[1:-1]) / (east + west + capacity)


# ---------------------------------------------------------------------------------------------------------
# Conditioning over a weather stream.
# ---------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DeadMoistureHistory:
    """Dead fuel moistures through a run: values (fractions) at step ends, linear in time between them and
    held before the first and after the last; live moistures are the initial ones throughout."""

    model: DeadMoistureModel
    initial: FuelMoisture
    ten_hour_times_s: NDArray[np.float64]  # step ends of the 10-h stick (the first is the stream's start)
    dead_1h_values: NDArray[np.float64]  # (4 E + M10) / 5 at those times
    dead_10h_values: NDArray[np.float64]
    surface_equilibrium_values: NDArray[np.float64]  # E, the 10-h stick's surface equilibrium moisture
    hundred_hour_times_s: NDArray[np.float64]
    dead_100h_values: NDArray[np.float64]

    def dead_at(self, time_s: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The 1-h, 10-h and 100-h moistures (fractions) at these times (s since the run's start)."""
        times = checked("time_s", time_s)
        return (
            np.interp(times, self.ten_hour_times_s, self.dead_1h_values),
            np.interp(times, self.ten_hour_times_s, self.dead_10h_values),
            np.interp(times, self.hundred_hour_times_s, self.dead_100h_values),
        )

    def moisture_at(self, time_s: float) -> FuelMoisture:
        """The five moistures at one time (s since the run's start), for `firedevs.fire.surface_fire`."""
        dead_1h, dead_10h, dead_100h = (float(value) for value in self.dead_at(time_s))
        return FuelMoisture(dead_1h, dead_10h, dead_100h, self.initial.live_herb, self.initial.live_woody)


def condition_dead_moistures(
    model: DeadMoistureModel,
    initial: FuelMoisture,
    weather: Sequence[WeatherRecord],
    start: datetime,
    station_elevation_m: float,
    site: MoistureSite,
    end_s: float | None = None,
) -> DeadMoistureHistory:
    """Dead fuel moistures conditioned by a weather stream, from the stream's first record to `end_s`.

    `initial` holds the moistures at the first record (scalars); `start` is the clock time of time 0,
    read as mean solar time as FARSITE reads it; `weather` records in time order, each holding until the
    next (the last for an hour; past it, its air holds without rain); `end_s` defaults to the last
    record's hour's end.  With `DeadMoistureModel.NONE` the moistures are `initial` at every time.
    """
    for name in ("dead_1h", "dead_10h", "dead_100h", "live_herb", "live_woody"):
        if np.ndim(getattr(initial, name)) != 0:
            raise FireInputError("initial", f"{name} must be one number (one site), got an array")
    if model is DeadMoistureModel.NONE:
        once = np.zeros(1)
        return DeadMoistureHistory(
            model, initial, once, once + initial.dead_1h, once + initial.dead_10h, once + initial.dead_1h,
            once, once + initial.dead_100h,
        )  # fmt: skip
    stream = _checked_stream(weather)
    checked("station_elevation_m", station_elevation_m, low=-500.0, high=9000.0)
    first_s = stream.times_s[0]
    last_s = stream.period_ends_s[-1] if end_s is None else float(checked("end_s", end_s, low=first_s))
    ten_times, ten, equilibrium = _conditioned(
        TEN_HOUR_STICK, TEN_HOUR_INTERVAL_S, float(initial.dead_10h), stream, start, station_elevation_m, site, last_s
    )
    equilibrium[0] = float(initial.dead_1h)  # FARSITE's E at the start: the initial 1-h (CopyMoistureHistory)
    hundred_times, hundred, _ = _conditioned(
        HUNDRED_HOUR_STICK, HUNDRED_HOUR_INTERVAL_S, float(initial.dead_100h), stream, start, station_elevation_m,
        site, last_s,
    )  # fmt: skip
    one = (4.0 * equilibrium + ten) / 5.0
    return DeadMoistureHistory(model, initial, ten_times, one, ten, equilibrium, hundred_times, hundred)


@dataclass(frozen=True)
class _Stream:
    """A weather stream as arrays: each record holds from its time to its period's end."""

    times_s: NDArray[np.float64]
    period_ends_s: NDArray[np.float64]
    temperature_c: NDArray[np.float64]
    relative_humidity: NDArray[np.float64]
    rain_cm: NDArray[np.float64]
    cloud_cover: NDArray[np.float64]

    def mean_over(self, begin_s: float, end_s: float) -> tuple[float, float, float, float]:
        """Time-weighted mean temperature, humidity and cloud over [begin, end), and the rain fallen in it
        (each record's rain spread evenly over its period; after the last period the last air holds)."""
        overlap = np.clip(np.minimum(self.period_ends_s, end_s) - np.maximum(self.times_s, begin_s), 0.0, None)
        beyond = max(end_s - max(begin_s, self.period_ends_s[-1]), 0.0)
        weights = overlap.copy()
        weights[-1] += beyond
        total = weights.sum()
        if total <= 0.0:
            raise FireInputError("weather", f"no record covers the interval from {begin_s:g} s to {end_s:g} s")
        rain = float(np.sum(self.rain_cm * overlap / (self.period_ends_s - self.times_s)))
        return (
            float(np.dot(weights, self.temperature_c) / total),
            float(np.dot(weights, self.relative_humidity) / total),
            float(np.dot(weights, self.cloud_cover) / total),
            rain,
        )


def _checked_stream(weather: Sequence[WeatherRecord]) -> _Stream:
    if len(weather) == 0:
        raise FireInputError("weather", "needs at least one record")
    times = checked("weather time_s", [r.time_s for r in weather])
    if np.any(np.diff(times) <= 0.0):
        index = int(np.argmax(np.diff(times) <= 0.0)) + 1
        raise FireInputError("weather", f"records must be in increasing time order: record {index} is not")
    # FARSITE's RAWS bounds (ICF::CheckRAWSWeatherWind) in SI, and Nelson's stick is fitted above -40 C.
    temperature = checked("weather temperature_c", [r.temperature_c for r in weather], low=-40.0, high=50.0)
    humidity = checked("weather relative_humidity", [r.relative_humidity for r in weather], low=0.001, high=1.0)
    rain_m = checked("weather precipitation_m", [r.precipitation_m for r in weather], low=0.0, high=0.254)
    cloud = checked("weather cloud_cover", [r.cloud_cover for r in weather], low=0.0, high=1.0)
    ends = np.append(times[1:], times[-1] + TEN_HOUR_INTERVAL_S)
    return _Stream(times, ends, temperature, humidity, rain_m / units.M_PER_CM, cloud)


def _conditioned(
    stick: NelsonStick,
    interval_s: float,
    initial_moisture: float,
    stream: _Stream,
    start: datetime,
    station_elevation_m: float,
    site: MoistureSite,
    end_s: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Step ends (s), mean moisture and surface equilibrium moisture of one stick over the stream."""
    first_s = float(stream.times_s[0])
    steps = max(math.ceil((end_s - first_s) / interval_s - 1e-9), 1)
    times = first_s + interval_s * np.arange(steps + 1)
    moisture = np.empty(steps + 1)
    equilibrium = np.empty(steps + 1)
    moisture[0] = equilibrium[0] = initial_moisture
    model = _NelsonStickModel(stick)
    before: StickWeather | None = None
    for k in range(1, steps + 1):
        temperature, humidity, cloud, rain = stream.mean_over(times[k - 1], times[k])
        air_c, air_humidity = site_air(temperature, humidity, station_elevation_m, site.elevation_m)
        # FARSITE takes the sun at the step's first record's hour, the start of the step.
        sun = solar_radiation_w_m2(start + timedelta(seconds=float(times[k - 1])), cloud, site)
        after = StickWeather(air_c, air_humidity, sun, rain)
        if before is None:
            model.start(air_c, air_humidity, initial_moisture)
            before = StickWeather(air_c, air_humidity, sun, 0.0)
        model.advance(interval_s / units.S_PER_H, before, after)
        moisture[k] = max(model.mean_moisture(), MIN_STICK_MOISTURE)
        equilibrium[k] = max(model.state.surface_equilibrium, MIN_STICK_MOISTURE)
        before = after
    return times, moisture, equilibrium
