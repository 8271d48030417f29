"""Every unit conversion of firedevs: exact factors between SI and the US customary units of fire science.

Rothermel's (1972) empirical coefficients are fitted in feet, pounds, minutes and Btu, so the fire
package evaluates them in those units and converts at its SI interface with the constants below.
Each factor is "how many SI units in one customary unit"; multiply to go to SI, divide to come back.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

# Length: the international foot, exactly 0.3048 m (NIST SP 811, B.8).
M_PER_FT = 0.3048
# Mass: the avoirdupois pound, exactly 0.45359237 kg (NIST SP 811, B.8).
KG_PER_LB = 0.45359237
# The short ton of 2000 lb (NIST SP 811, B.8).
KG_PER_SHORT_TON = 2000.0 * KG_PER_LB
# The acre of 43560 square feet (NIST SP 811, B.8).
M2_PER_ACRE = 43560.0 * M_PER_FT**2
# The hectare, exactly 10,000 m^2 (NIST SP 811, B.8): burned areas are reported in hectares.
M2_PER_HA = 10_000.0
# The international-table Btu, 1055.05585262 J (NIST SP 811, B.8); so 1 Btu/lb = 2.326 kJ/kg exactly.
J_PER_BTU = 1055.05585262
# Time.
S_PER_MIN = 60.0
S_PER_H = 3600.0
S_PER_DAY = 24.0 * S_PER_H
# The statute mile of 5280 ft.
M_PER_MILE = 5280.0 * M_PER_FT

# Derived factors used by the fire package.
KG_M2_PER_LB_FT2 = KG_PER_LB / M_PER_FT**2
KG_M2_PER_TON_ACRE = KG_PER_SHORT_TON / M2_PER_ACRE
PER_M_PER_PER_FT = 1.0 / M_PER_FT  # a surface-area-to-volume ratio of 1 ft^-1 is 3.2808... m^-1
KJ_KG_PER_BTU_LB = J_PER_BTU / KG_PER_LB / 1000.0
MPS_PER_FT_MIN = M_PER_FT / S_PER_MIN
MPS_PER_MPH = M_PER_MILE / S_PER_H
MPS_PER_KMH = 1000.0 / S_PER_H
KW_M2_PER_BTU_FT2_MIN = J_PER_BTU / 1000.0 / M_PER_FT**2 / S_PER_MIN


def deg_to_rad(degrees: ArrayLike) -> NDArray[np.float64]:
    """Degrees to radians."""
    return np.deg2rad(np.asarray(degrees, dtype=float))


def rad_to_deg(radians: ArrayLike) -> NDArray[np.float64]:
    """Radians to degrees."""
    return np.rad2deg(np.asarray(radians, dtype=float))


def percent_to_fraction(percent: ArrayLike) -> NDArray[np.float64]:
    """A percentage (3 for 3 %) to a fraction (0.03)."""
    return np.asarray(percent, dtype=float) / 100.0


def fraction_to_percent(fraction: ArrayLike) -> NDArray[np.float64]:
    """A fraction (0.03) to a percentage (3)."""
    return np.asarray(fraction, dtype=float) * 100.0


def slope_degrees_to_percent(degrees: ArrayLike) -> NDArray[np.float64]:
    """A slope angle in degrees to a slope in percent (rise over run times 100)."""
    return 100.0 * np.tan(deg_to_rad(degrees))


def slope_percent_to_degrees(percent: ArrayLike) -> NDArray[np.float64]:
    """A slope in percent (rise over run times 100) to an angle in degrees."""
    return rad_to_deg(np.arctan(np.asarray(percent, dtype=float) / 100.0))


# The surveyor's (Gunter's) chain of 66 ft: FlamMap and FARSITE give spread rates in chains per hour.
M_PER_CHAIN = 66.0 * M_PER_FT
MPS_PER_CHAIN_H = M_PER_CHAIN / S_PER_H

# Wind measured 10 m above open ground is 1.15 times the wind at 20 ft above the vegetation (Lawson and
# Armitage 2008, "Weather guide for the Canadian Forest Fire Danger Rating System", after Turner and
# Lawson 1978); FARSITE and FlamMap convert 10-m winds to 20-ft winds with the same factor.
TEN_METRE_PER_TWENTY_FOOT_WIND = 1.15


def wind_10m_to_20ft(speed_10m: ArrayLike) -> NDArray[np.float64]:
    """A 10-m wind speed to the 20-ft wind speed of fire behaviour models (same unit)."""
    return np.asarray(speed_10m, dtype=float) / TEN_METRE_PER_TWENTY_FOOT_WIND


# --- FARSITE inputs (gis.farsite) ---
# The inch, exactly 0.0254 m (NIST SP 811, B.8): English RAWS precipitation is in inches.
M_PER_INCH = 0.0254
# The millimetre: Metric RAWS precipitation is in millimetres.
M_PER_MM = 0.001
# Fahrenheit degrees per Celsius degree, and the offset of 32 degF at 0 degC (NIST SP 811, B.9).
FAHRENHEIT_PER_CELSIUS = 1.8
FAHRENHEIT_AT_ZERO_CELSIUS = 32.0


def fahrenheit_to_celsius(fahrenheit: ArrayLike) -> NDArray[np.float64]:
    """A temperature in degrees Fahrenheit to degrees Celsius."""
    return (np.asarray(fahrenheit, dtype=float) - FAHRENHEIT_AT_ZERO_CELSIUS) / FAHRENHEIT_PER_CELSIUS


def celsius_to_fahrenheit(celsius: ArrayLike) -> NDArray[np.float64]:
    """A temperature in degrees Celsius to degrees Fahrenheit."""
    return np.asarray(celsius, dtype=float) * FAHRENHEIT_PER_CELSIUS + FAHRENHEIT_AT_ZERO_CELSIUS


# --- Dead fuel moisture conditioning (fire.dead_fuel_moisture) ---
# Nelson's (2000) stick model works in centimetres, grams, calories and hours.
M_PER_CM = 0.01
# Nelson's (2000) model, as Bevins codes it (FMS 0.7.0 `Kelvin`: "Celsius-to-Kelvin offset (273.2 oC)"),
# puts 0 degC at 273.2 K, not at the exact 273.15 K (NIST SP 811, B.9). The model's precomputed
# coefficients were evaluated with 273.2 (its long-wave transfer coefficients Hrd and Hrn at sky
# temperatures of 6 and 3 degC plus 273.2), and FARSITE conditions its fuels with the same code, so the
# stick model keeps Nelson's rounding (0.05 K off, 0.02 % of an absolute temperature near 300 K).
KELVIN_AT_ZERO_CELSIUS_NELSON = 273.2
# Elevation differences in Rothermel et al.'s (1986) lapse rates are per 1000 ft.
M_PER_KILOFOOT = 1000.0 * M_PER_FT
# The sun's position (Montenbruck and Pfleger's low-precision sun) counts time in Julian centuries of 36525
# days from J2000 (IAU), and angles in arcseconds (1296000 to the full circle) and hours of right
# ascension or hour angle (24 to the circle, so 15 degrees each).
DAYS_PER_JULIAN_CENTURY = 36525.0
ARCSEC_PER_CIRCLE = 360.0 * 60.0 * 60.0
DEG_PER_ANGLE_HOUR = 360.0 / 24.0
ANGLE_HOURS_PER_RAD = 12.0 / math.pi
