"""Rothermel (1972) surface fire spread with the Albini (1976) revisions: one function per published equation.

The equations' coefficients were fitted in US customary units, so every function here works in them:
lengths in ft, loads in lb/ft^2, densities in lb/ft^3, surface-area-to-volume ratios (SAV) in 1/ft,
heat in Btu/lb, reaction intensity in Btu/ft^2/min, wind and spread rates in ft/min, moistures as
fractions.  `firedevs.fire.spread` converts to and from SI at the public interface.

Every function accepts numpy arrays and broadcasts; the functions over fuel particles take the particle
as the last axis.  References: Rothermel, R.C. (1972) USDA FS Research Paper INT-115; Albini, F.A.
(1976) USDA FS GTR INT-30; Scott, J.H. and Burgan, R.E. (2005) USDA FS RMRS-GTR-153.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

# Oven-dry particle density, lb/ft^3 (Rothermel 1972, p. 33; Albini 1976, p. 91).
PARTICLE_DENSITY_LB_FT3 = 32.0
# Total mineral content, fraction (Rothermel 1972, p. 33).
TOTAL_MINERAL_CONTENT = 0.0555
# Effective (silica-free) mineral content, fraction (Rothermel 1972, p. 33).
EFFECTIVE_MINERAL_CONTENT = 0.01
# SAV of the 10-h and 100-h dead classes, 1/ft, fixed for all standard models (Albini 1976, p. 91;
# Scott and Burgan 2005, p. 14).
SAV_10H_PER_FT = 109.0
SAV_100H_PER_FT = 30.0
# Lower bounds (1/ft) of the first five of Albini's (1976, p. 89) six SAV subclasses that weight net loads;
# the sixth holds everything coarser than 16 1/ft.
SAV_SUBCLASS_LOWER_BOUNDS_PER_FT = (1200.0, 192.0, 96.0, 48.0, 16.0)

# Fuel particles, last axis of particle arrays: four dead, then two live.
DEAD_1H, DEAD_10H, DEAD_100H, DEAD_HERB, LIVE_HERB, LIVE_WOODY = range(6)
DEAD = slice(0, 4)
LIVE = slice(4, 6)


def _ratio(numerator: ArrayLike, denominator: ArrayLike) -> Array:
    """numerator / denominator, 0 where the denominator is 0 (an empty fuel class or fuel bed)."""
    numerator = np.asarray(numerator, dtype=float)
    denominator = np.asarray(denominator, dtype=float)
    safe = np.where(denominator > 0.0, denominator, 1.0)
    return np.where(denominator > 0.0, numerator / safe, 0.0)


def weighted_moisture(weights: ArrayLike, moisture: ArrayLike) -> Array:
    """sum_j w_j M_j / sum_j w_j over the last axis, a fraction; 0 where the weights sum to 0.

    Summed as deviations from the moisture of the heaviest class, so that classes of one moisture give
    that moisture exactly: summed directly, weights whose float sum is 1 - 1e-16 make a fuel bed at
    exactly its moisture of extinction damp to about 1e-16 instead of 0 (eq. 29), and spread at 1e-18 m/s.
    """
    weights = np.asarray(weights, dtype=float)
    moisture = np.asarray(moisture, dtype=float)
    moisture = np.broadcast_to(moisture, np.broadcast_shapes(moisture.shape, weights.shape))
    weights = np.broadcast_to(weights, moisture.shape)
    heaviest = np.take_along_axis(moisture, np.argmax(weights, axis=-1)[..., None], axis=-1)
    deviation = np.where(weights > 0.0, moisture - heaviest, 0.0)
    total = weights.sum(axis=-1)
    return np.where(total > 0.0, heaviest[..., 0] + _ratio(np.sum(weights * deviation, axis=-1), total), 0.0)


# --- Dynamic fuel models ---------------------------------------------------------------------------


def herbaceous_curing_fraction(live_herb_moisture: ArrayLike) -> Array:
    """Fraction of live herbaceous load transferred to dead: 1 at or below 30 % moisture, 0 at or above 120 %,
    linear between (Scott and Burgan 2005, p. 10)."""
    return np.clip((1.20 - np.asarray(live_herb_moisture, dtype=float)) / 0.90, 0.0, 1.0)


def herbaceous_curing_fraction_behaveplus(live_herb_moisture: ArrayLike) -> Array:
    """BehavePlus's form of the same transfer: 1.333 - 1.11 M between 30 % and 120 % inclusive, 1 below, 0 above.

    Its rounded coefficients leave 0.1 % of the load cured at 120 %; behave keeps them for consistency with
    BehavePlus, so this form is what agreement with behave needs.
    """
    m = np.asarray(live_herb_moisture, dtype=float)
    return np.where(m < 0.30, 1.0, np.where(m <= 1.20, 1.333 - 1.11 * m, 0.0))


# --- Fuel-bed geometry -----------------------------------------------------------------------------


def surface_area(load_lb_ft2: ArrayLike, sav_per_ft: ArrayLike) -> Array:
    """Mean total surface area per unit fuel-bed area of a particle class, A_ij = sigma w_o / rho_p
    (Rothermel 1972, mixed fuels, p. 34)."""
    return np.asarray(sav_per_ft) * np.asarray(load_lb_ft2) / PARTICLE_DENSITY_LB_FT3


def area_weights(areas: ArrayLike) -> Array:
    """Weighting factors f = A / sum(A) over the last axis (Rothermel 1972, mixed fuels, p. 34); 0 for an empty set."""
    areas = np.asarray(areas, dtype=float)
    return _ratio(areas, areas.sum(axis=-1, keepdims=True))


def size_subclass_weights(sav_per_ft: ArrayLike, weights: ArrayLike) -> Array:
    """Albini's (1976, p. 89) g_ij: each particle's weight is the summed area weight f of all particles of its
    life category in the same SAV subclass, so that finer and coarser particles of equal area count alike."""
    sav = np.asarray(sav_per_ft, dtype=float)
    weights = np.asarray(weights, dtype=float)
    subclass = np.sum(sav[..., None] < np.asarray(SAV_SUBCLASS_LOWER_BOUNDS_PER_FT), axis=-1)
    same = subclass[..., :, None] == subclass[..., None, :]
    return np.sum(np.where(same, weights[..., None, :], 0.0), axis=-1)


def bulk_density(total_load_lb_ft2: ArrayLike, depth_ft: ArrayLike) -> Array:
    """Oven-dry bulk density rho_b = w_o / delta, lb/ft^3 (Rothermel 1972, eq. 40)."""
    return _ratio(total_load_lb_ft2, depth_ft)


def packing_ratio(bulk_density_lb_ft3: ArrayLike) -> Array:
    """Packing ratio beta = rho_b / rho_p (Rothermel 1972, eq. 31)."""
    return np.asarray(bulk_density_lb_ft3) / PARTICLE_DENSITY_LB_FT3


def optimum_packing_ratio(sigma_per_ft: ArrayLike) -> Array:
    """beta_op = 3.348 sigma^-0.8189 (Rothermel 1972, eq. 37)."""
    sigma = np.asarray(sigma_per_ft, dtype=float)
    return np.where(sigma > 0.0, 3.348 * np.where(sigma > 0.0, sigma, 1.0) ** -0.8189, 0.0)


# --- Reaction intensity ----------------------------------------------------------------------------


def maximum_reaction_velocity(sigma_per_ft: ArrayLike) -> Array:
    """Gamma'_max = sigma^1.5 / (495 + 0.0594 sigma^1.5), 1/min (Rothermel 1972, eq. 36)."""
    s15 = np.asarray(sigma_per_ft, dtype=float) ** 1.5
    return s15 / (495.0 + 0.0594 * s15)


def reaction_velocity_exponent(sigma_per_ft: ArrayLike) -> Array:
    """A = 133 sigma^-0.7913 (Albini 1976, p. 88, replacing Rothermel 1972, eq. 39)."""
    sigma = np.asarray(sigma_per_ft, dtype=float)
    return np.where(sigma > 0.0, 133.0 * np.where(sigma > 0.0, sigma, 1.0) ** -0.7913, 0.0)


def optimum_reaction_velocity(sigma_per_ft: ArrayLike, relative_packing_ratio: ArrayLike) -> Array:
    """Gamma' = Gamma'_max (beta/beta_op)^A exp(A (1 - beta/beta_op)), 1/min (Rothermel 1972, eq. 38)."""
    a = reaction_velocity_exponent(sigma_per_ft)
    rel = np.asarray(relative_packing_ratio, dtype=float)
    return maximum_reaction_velocity(sigma_per_ft) * rel**a * np.exp(a * (1.0 - rel))


def moisture_damping(moisture: ArrayLike, moisture_of_extinction: ArrayLike) -> Array:
    """eta_M = 1 - 2.59 r + 5.11 r^2 - 3.52 r^3 with r = M_f / M_x, and 0 once r >= 1 (Rothermel 1972, eq. 29)."""
    r = _ratio(moisture, moisture_of_extinction)
    damping = 1.0 - 2.59 * r + 5.11 * r**2 - 3.52 * r**3
    return np.where((r < 1.0) & (np.asarray(moisture_of_extinction) > 0.0), damping, 0.0)


def mineral_damping(effective_mineral_content: ArrayLike) -> Array:
    """eta_s = 0.174 S_e^-0.19, at most 1, and 0 for a category without fuel (Rothermel 1972, eq. 30)."""
    se = np.asarray(effective_mineral_content, dtype=float)
    return np.where(se > 0.0, np.minimum(1.0, 0.174 * np.where(se > 0.0, se, 1.0) ** -0.19), 0.0)


def net_fuel_load(load_lb_ft2: ArrayLike) -> Array:
    """w_n = w_o (1 - S_T), lb/ft^2 (Rothermel 1972, eq. 24)."""
    return np.asarray(load_lb_ft2) * (1.0 - TOTAL_MINERAL_CONTENT)


def reaction_intensity(
    optimum_reaction_velocity_per_min: ArrayLike,
    net_load_lb_ft2: ArrayLike,
    heat_content_btu_lb: ArrayLike,
    moisture_damping_coefficient: ArrayLike,
    mineral_damping_coefficient: ArrayLike,
) -> Array:
    """I_R = Gamma' sum_i w_n,i h_i eta_M,i eta_s,i over the life categories on the last axis, Btu/ft^2/min
    (Rothermel 1972, eq. 27, in the per-category form of Albini 1976, p. 88)."""
    terms = (
        np.asarray(net_load_lb_ft2)
        * np.asarray(heat_content_btu_lb)
        * np.asarray(moisture_damping_coefficient)
        * np.asarray(mineral_damping_coefficient)
    )
    return np.asarray(optimum_reaction_velocity_per_min) * terms.sum(axis=-1)


def live_moisture_of_extinction(
    dead_load_lb_ft2: ArrayLike,
    dead_sav_per_ft: ArrayLike,
    dead_moisture: ArrayLike,
    live_load_lb_ft2: ArrayLike,
    live_sav_per_ft: ArrayLike,
    dead_moisture_of_extinction: ArrayLike,
) -> Array:
    """M_x,live = 2.9 W (1 - M_f,dead / M_x,dead) - 0.226, at least M_x,dead, with W the ratio of fine dead to
    fine live loads weighted by exp(-138/sigma) and exp(-500/sigma) (Albini 1976, p. 89)."""
    dead_fine = np.asarray(dead_load_lb_ft2) * effective_heating_number(dead_sav_per_ft)
    live_fine = np.asarray(live_load_lb_ft2) * _fine_live_factor(live_sav_per_ft)
    fine_dead_moisture = weighted_moisture(dead_fine, dead_moisture)
    w = _ratio(dead_fine.sum(axis=-1), live_fine.sum(axis=-1))
    mx_dead = np.asarray(dead_moisture_of_extinction, dtype=float)
    mx_live = 2.9 * w * (1.0 - _ratio(fine_dead_moisture, mx_dead)) - 0.226
    return np.maximum(mx_live, mx_dead)


def _fine_live_factor(sav_per_ft: ArrayLike) -> Array:
    """exp(-500/sigma), Albini's (1976, p. 89) weight of live fuel fineness; 0 for a class without SAV."""
    sav = np.asarray(sav_per_ft, dtype=float)
    return np.where(sav > 0.0, np.exp(-500.0 / np.where(sav > 0.0, sav, 1.0)), 0.0)


# --- Heat sink and propagating flux ----------------------------------------------------------------


def propagating_flux_ratio(sigma_per_ft: ArrayLike, packing: ArrayLike) -> Array:
    """xi = exp((0.792 + 0.681 sigma^0.5)(beta + 0.1)) / (192 + 0.2595 sigma) (Rothermel 1972, eq. 42)."""
    sigma = np.asarray(sigma_per_ft, dtype=float)
    return np.exp((0.792 + 0.681 * np.sqrt(sigma)) * (np.asarray(packing) + 0.1)) / (192.0 + 0.2595 * sigma)


def effective_heating_number(sav_per_ft: ArrayLike) -> Array:
    """epsilon = exp(-138/sigma) (Rothermel 1972, eq. 14); 0 for a class without SAV."""
    sav = np.asarray(sav_per_ft, dtype=float)
    return np.where(sav > 0.0, np.exp(-138.0 / np.where(sav > 0.0, sav, 1.0)), 0.0)


def heat_of_preignition(moisture: ArrayLike) -> Array:
    """Q_ig = 250 + 1116 M_f, Btu/lb (Rothermel 1972, eq. 12)."""
    return 250.0 + 1116.0 * np.asarray(moisture, dtype=float)


def no_wind_no_slope_spread_rate(
    reaction_intensity_btu_ft2_min: ArrayLike, propagating_flux: ArrayLike, heat_sink_btu_ft3: ArrayLike
) -> Array:
    """R_0 = I_R xi / (rho_b epsilon Q_ig), ft/min: eq. 52 of Rothermel (1972) without wind and slope; the heat
    sink rho_b sum_i f_i sum_j f_ij epsilon_ij Q_ig,ij is given already summed."""
    return _ratio(np.asarray(reaction_intensity_btu_ft2_min) * np.asarray(propagating_flux), heat_sink_btu_ft3)


# --- Wind and slope factors ------------------------------------------------------------------------


def wind_coefficient_c(sigma_per_ft: ArrayLike) -> Array:
    """C = 7.47 exp(-0.133 sigma^0.55) (Rothermel 1972, eq. 48)."""
    return 7.47 * np.exp(-0.133 * np.asarray(sigma_per_ft, dtype=float) ** 0.55)


def wind_exponent_b(sigma_per_ft: ArrayLike) -> Array:
    """B = 0.02526 sigma^0.54 (Rothermel 1972, eq. 49)."""
    return 0.02526 * np.asarray(sigma_per_ft, dtype=float) ** 0.54


def wind_exponent_e(sigma_per_ft: ArrayLike) -> Array:
    """E = 0.715 exp(-3.59e-4 sigma) (Rothermel 1972, eq. 50)."""
    return 0.715 * np.exp(-3.59e-4 * np.asarray(sigma_per_ft, dtype=float))


def wind_factor(midflame_wind_ft_min: ArrayLike, sigma_per_ft: ArrayLike, relative_packing_ratio: ArrayLike) -> Array:
    """phi_w = C U^B (beta/beta_op)^-E, U the midflame wind in ft/min (Rothermel 1972, eq. 47)."""
    u = np.asarray(midflame_wind_ft_min, dtype=float)
    rel = np.asarray(relative_packing_ratio, dtype=float)
    safe_rel = np.where(rel > 0.0, rel, 1.0)
    phi = wind_coefficient_c(sigma_per_ft) * u ** wind_exponent_b(sigma_per_ft) * safe_rel ** -wind_exponent_e(sigma_per_ft)
    return np.where((u > 0.0) & (rel > 0.0), phi, 0.0)


def effective_wind_speed(phi_effective: ArrayLike, sigma_per_ft: ArrayLike, relative_packing_ratio: ArrayLike) -> Array:
    """The midflame wind, ft/min, whose eq. 47 factor equals phi_effective: eq. 47 of Rothermel (1972) inverted,
    U_E = (phi_E (beta/beta_op)^E / C)^(1/B) (Albini 1976, p. 90)."""
    phi = np.asarray(phi_effective, dtype=float)
    rel = np.asarray(relative_packing_ratio, dtype=float)
    c = wind_coefficient_c(sigma_per_ft)
    b = wind_exponent_b(sigma_per_ft)
    ok = (phi > 0.0) & (rel > 0.0) & (b > 0.0)
    base = np.where(ok, phi * np.where(rel > 0.0, rel, 1.0) ** wind_exponent_e(sigma_per_ft) / c, 0.0)
    return np.where(ok, base ** (1.0 / np.where(b > 0.0, b, 1.0)), 0.0)


def slope_factor(packing: ArrayLike, slope_tangent: ArrayLike) -> Array:
    """phi_s = 5.275 beta^-0.3 tan^2(phi) (Rothermel 1972, eq. 51)."""
    beta = np.asarray(packing, dtype=float)
    return np.where(beta > 0.0, 5.275 * np.where(beta > 0.0, beta, 1.0) ** -0.3 * np.asarray(slope_tangent) ** 2, 0.0)


def wind_limit_rothermel(reaction_intensity_btu_ft2_min: ArrayLike) -> Array:
    """Maximum reliable effective wind U_max = 0.9 I_R, ft/min (Rothermel 1972, eq. 87)."""
    return 0.9 * np.asarray(reaction_intensity_btu_ft2_min, dtype=float)


def wind_limit_andrews(reaction_intensity_btu_ft2_min: ArrayLike) -> Array:
    """Revised wind limit U_max = 96.8 I_R^(1/3), ft/min (Andrews, Cruz and Rothermel 2013, Int. J. Wildland
    Fire 22:959-969)."""
    return 96.8 * np.cbrt(np.asarray(reaction_intensity_btu_ft2_min, dtype=float))


# --- The whole fuel bed ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Fuelbed:
    """Particle arrays of fuel beds, last axis the six particles (DEAD_1H ... LIVE_WOODY), US units."""

    load_lb_ft2: Array
    sav_per_ft: Array
    heat_btu_lb: Array
    depth_ft: Array
    moisture_of_extinction_dead: Array
    dynamic: NDArray[np.bool_]


@dataclass(frozen=True)
class FuelbedResponse:
    """What eq. 52 needs besides wind and slope, for each fuel bed (US units)."""

    reaction_intensity_btu_ft2_min: Array
    no_wind_no_slope_ros_ft_min: Array
    sigma_per_ft: Array
    packing_ratio: Array
    relative_packing_ratio: Array


def fuelbed_response(
    fuelbed: Fuelbed, moisture: Array, curing: Callable[[Array], Array] = herbaceous_curing_fraction
) -> FuelbedResponse:
    """Reaction intensity, no-wind no-slope spread rate and the packing terms of fuel beds.

    `moisture` has the five inputs (1-h, 10-h, 100-h, live herbaceous, live woody) on its last axis; it
    broadcasts against the fuel beds.  The dead herbaceous particle of dynamic models takes the 1-h moisture
    and the live herbaceous SAV (Scott and Burgan 2005, p. 10); `curing` gives the fraction transferred.
    """
    m = np.asarray(moisture, dtype=float)
    m1, m10, m100, mh, mw = (m[..., k] for k in range(5))
    moisture_p = np.stack(np.broadcast_arrays(m1, m10, m100, m1, mh, mw), axis=-1)

    load = np.array(np.broadcast_to(fuelbed.load_lb_ft2, np.broadcast_shapes(fuelbed.load_lb_ft2.shape, moisture_p.shape)))
    cured = np.where(fuelbed.dynamic, curing(mh), 0.0) * load[..., LIVE_HERB]
    load[..., DEAD_HERB] += cured
    load[..., LIVE_HERB] -= cured
    sav = fuelbed.sav_per_ft
    heat = fuelbed.heat_btu_lb
    depth = fuelbed.depth_ft
    mx_dead = fuelbed.moisture_of_extinction_dead

    areas = surface_area(load, sav)
    f_dead = area_weights(areas[..., DEAD])
    f_live = area_weights(areas[..., LIVE])
    category_area = np.stack([areas[..., DEAD].sum(axis=-1), areas[..., LIVE].sum(axis=-1)], axis=-1)
    f_category = area_weights(category_area)

    def per_category(values: Array) -> Array:
        """sum_j f_ij x_ij for each category (Rothermel 1972, mixed fuels, pp. 34-35)."""
        values = np.broadcast_to(values, np.broadcast_shapes(np.shape(values), areas.shape))
        return np.stack(
            [np.sum(f_dead * values[..., DEAD], axis=-1), np.sum(f_live * values[..., LIVE], axis=-1)], axis=-1
        )

    sigma_category = per_category(sav)
    sigma = np.sum(f_category * sigma_category, axis=-1)  # characteristic SAV (Rothermel 1972, p. 35)

    g_dead = size_subclass_weights(np.broadcast_to(sav, areas.shape)[..., DEAD], f_dead)
    g_live = size_subclass_weights(np.broadcast_to(sav, areas.shape)[..., LIVE], f_live)
    net = net_fuel_load(load)
    net_category = np.stack([np.sum(g_dead * net[..., DEAD], axis=-1), np.sum(g_live * net[..., LIVE], axis=-1)], axis=-1)

    mx_live = live_moisture_of_extinction(
        load[..., DEAD], np.broadcast_to(sav, areas.shape)[..., DEAD], moisture_p[..., DEAD],
        load[..., LIVE], np.broadcast_to(sav, areas.shape)[..., LIVE], mx_dead,
    )  # fmt: skip
    mx_category = np.stack(np.broadcast_arrays(mx_dead, mx_live), axis=-1)
    category_moisture = np.stack(
        [weighted_moisture(f_dead, moisture_p[..., DEAD]), weighted_moisture(f_live, moisture_p[..., LIVE])], axis=-1
    )
    eta_m = moisture_damping(category_moisture, mx_category)
    has_fuel = category_area > 0.0
    eta_s = mineral_damping(np.where(has_fuel, EFFECTIVE_MINERAL_CONTENT, 0.0))

    total_load = load.sum(axis=-1)
    rho_b = bulk_density(total_load, depth)
    beta = packing_ratio(rho_b)
    rel = _ratio(beta, optimum_packing_ratio(sigma))
    i_r = reaction_intensity(optimum_reaction_velocity(sigma, rel), net_category, per_category(heat), eta_m, eta_s)

    sink_category = per_category(effective_heating_number(sav) * heat_of_preignition(moisture_p))
    heat_sink = rho_b * np.sum(f_category * sink_category, axis=-1)
    r0 = no_wind_no_slope_spread_rate(i_r, propagating_flux_ratio(sigma, beta), heat_sink)
    return FuelbedResponse(i_r, r0, sigma, beta, rel)
