"""Surface fire spread of a cell or of rasters of cells, in SI: the public face of the Rothermel model.

Conventions: directions in degrees clockwise from north; wind given as the direction it blows FROM; aspect
as the direction the slope faces (downslope); slope in degrees; wind speeds in m/s (midflame unless the
options say 20-ft or 10-m); spread rates in m/s; moistures as fractions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum
from functools import cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from firedevs import units
from firedevs.fire import ellipse, rothermel
from firedevs.fire._checks import checked
from firedevs.fire.errors import OutOfRangeError, UnknownFuelModelError
from firedevs.fire.fuel_models import FUEL_MODELS, FuelModel, get_fuel_model
from firedevs.fire.moisture import FuelMoisture
from firedevs.fire.wind_slope import combine_wind_and_slope, wind_adjustment_factor_unsheltered

Array = NDArray[np.float64]


# behave caps the surface-fire length-to-breadth ratio at 8 (behave FireSize); the spec's eq. 3 has no cap
# but exceeds 8 above about 8.5 m/s of effective wind, far outside the data it was fitted to.
DEFAULT_MAX_LENGTH_TO_BREADTH = 8.0
# The largest length-to-breadth ratio an override or cap may give: an ellipse 1,000 times longer than broad is
# already a line (its backing rate is 2.5e-7 of its head rate, eq. 1 at theta = 180 deg); far beyond, eq. 2's
# lw^2 overflows (lw > 1.3e154) and the rates become NaN.
MAX_LENGTH_TO_BREADTH = 1000.0
# Flame residence time t_r = 384 / sigma minutes, sigma the fuel bed's characteristic SAV in 1/ft (Anderson
# 1969, USDA FS Research Paper INT-69; used by Rothermel 1972 and Albini 1976 for the heat per unit area
# H_A = I_R t_r and Byram's fireline intensity I_B = H_A R).
RESIDENCE_TIME_MIN_FT = 384.0


class WindHeight(Enum):
    """Where the given wind speed was measured: at midflame height, 20 ft (6.1 m) or 10 m above the vegetation."""

    MIDFLAME = "midflame"
    TWENTY_FOOT = "20ft"
    TEN_METRE = "10m"


class WindLimit(Enum):
    """Which cap, if any, bounds the effective wind speed; behave (as in pyrothermel 0.1.4) applies Rothermel's."""

    NONE = "none"
    ROTHERMEL_1972 = "rothermel-1972"
    ANDREWS_2013 = "andrews-2013"


class HerbaceousTransfer(Enum):
    """How a dynamic fuel model's live herbaceous moisture sets the cured fraction moved to dead."""

    SCOTT_BURGAN_2005 = "scott-burgan-2005"
    BEHAVEPLUS = "behaveplus"


_CURING = {
    HerbaceousTransfer.SCOTT_BURGAN_2005: rothermel.herbaceous_curing_fraction,
    HerbaceousTransfer.BEHAVEPLUS: rothermel.herbaceous_curing_fraction_behaveplus,
}


@dataclass(frozen=True)
class SpreadOptions:
    """Options of the spread calculation.

    `wind_adjustment_factor`, in (0, 1], turns a 20-ft wind into a midflame wind (a 10-m wind is first divided by 1.15);
    None means the unsheltered factor of the fuel depth (Albini and Baughman 1979).  It is refused with a
    midflame wind, which it cannot apply to.  `length_to_breadth` overrides the spec's eq. 3;
    `max_length_to_breadth` (None: no cap) bounds eq. 3.
    """

    wind_height: WindHeight = WindHeight.MIDFLAME
    wind_adjustment_factor: float | None = None
    wind_limit: WindLimit = WindLimit.ROTHERMEL_1972
    max_length_to_breadth: float | None = DEFAULT_MAX_LENGTH_TO_BREADTH
    length_to_breadth: float | None = None
    herbaceous_transfer: HerbaceousTransfer = HerbaceousTransfer.SCOTT_BURGAN_2005

    def __post_init__(self) -> None:
        if self.wind_adjustment_factor is not None:
            factor = float(checked("wind_adjustment_factor", self.wind_adjustment_factor))
            # 0 would make every wind a midflame calm: a calm is given as a wind of 0.
            if not 0.0 < factor <= 1.0:
                raise OutOfRangeError(
                    "wind_adjustment_factor", f"must be in (0, 1] (midflame over 20-ft wind), got {factor:g}"
                )
            if self.wind_height is WindHeight.MIDFLAME:
                raise OutOfRangeError(
                    "wind_adjustment_factor", "applies to a 20-ft or 10-m wind, but the wind is already midflame"
                )
        if self.max_length_to_breadth is not None:
            checked("max_length_to_breadth", self.max_length_to_breadth, low=1.0, high=MAX_LENGTH_TO_BREADTH)
        if self.length_to_breadth is not None:
            checked("length_to_breadth", self.length_to_breadth, low=1.0, high=MAX_LENGTH_TO_BREADTH)


@dataclass(frozen=True)
class SurfaceFire:
    """Spread of the head of a surface fire and its ellipse: floats for one cell, arrays for rasters."""

    ros_max_mps: Array
    direction_deg: Array
    effective_wind_mps: Array
    length_to_breadth: Array
    midflame_wind_mps: Array
    ros_no_wind_no_slope_mps: Array
    reaction_intensity_kw_m2: Array
    wind_limited: NDArray[np.bool_]
    #: Heat released per unit area while the front passes, H_A = I_R t_r, t_r = 384 / sigma min (kJ/m^2).
    heat_per_unit_area_kj_m2: Array
    #: Byram's fireline intensity at the head, I_B = H_A R (kW/m).
    fireline_intensity_kw_m: Array

    def neighbour_rates(self, neighbourhood: ellipse.Neighbourhood = ellipse.Neighbourhood.MOORE_8) -> Array:
        """Rates (m/s) toward the neighbours (N, NE, E, SE, S, SW, W, NW for the 8), shape (..., K) (spec eqs. 1-2)."""
        return ellipse.neighbour_rates(self.ros_max_mps, self.direction_deg, self.length_to_breadth, neighbourhood)

    def neighbour_delays(
        self, cell_size_m: float, neighbourhood: ellipse.Neighbourhood = ellipse.Neighbourhood.MOORE_8
    ) -> Array:
        """Delays (s) to reach the centres of the neighbours of a square cell, shape (..., K) (spec eq. 4)."""
        return ellipse.neighbour_delays(self.neighbour_rates(neighbourhood), cell_size_m, neighbourhood)


def fuelbed_of(models: Sequence[FuelModel]) -> rothermel.Fuelbed:
    """The particle arrays (US units, shape (len(models), 6)) of these fuel models."""
    load_si = np.array(
        [[m.load_1h_kg_m2, m.load_10h_kg_m2, m.load_100h_kg_m2, 0.0, m.load_live_herb_kg_m2, m.load_live_woody_kg_m2]
         for m in models]
    )  # fmt: skip
    sav_1h = np.array([m.sav_1h_per_m for m in models]) / units.PER_M_PER_PER_FT
    sav_herb = np.array([m.sav_live_herb_per_m for m in models]) / units.PER_M_PER_PER_FT
    sav_woody = np.array([m.sav_live_woody_per_m for m in models]) / units.PER_M_PER_PER_FT
    burnable = np.array([m.burnable for m in models])
    sav = np.stack(
        [sav_1h, np.where(burnable, rothermel.SAV_10H_PER_FT, 0.0), np.where(burnable, rothermel.SAV_100H_PER_FT, 0.0),
         sav_herb, sav_herb, sav_woody], axis=-1,
    )  # fmt: skip
    heat = np.array([[m.heat_content_dead_kj_kg] * 4 + [m.heat_content_live_kj_kg] * 2 for m in models])
    return rothermel.Fuelbed(
        load_lb_ft2=load_si / units.KG_M2_PER_LB_FT2,
        sav_per_ft=sav,
        heat_btu_lb=heat / units.KJ_KG_PER_BTU_LB,
        depth_ft=np.array([m.depth_m for m in models]) / units.M_PER_FT,
        moisture_of_extinction_dead=np.array([m.moisture_of_extinction_dead for m in models]),
        dynamic=np.array([m.dynamic for m in models]),
    )


@cache
def _standard_table() -> tuple[NDArray[np.int64], rothermel.Fuelbed, Array]:
    models = list(FUEL_MODELS.values())
    return np.array([m.code for m in models]), fuelbed_of(models), np.array([m.depth_m for m in models])


def fuel_indices(fuel_codes: ArrayLike) -> NDArray[np.intp]:
    """Row of each fuel code in the standard table; raises `UnknownFuelModelError` on the first unknown code."""
    codes, _, _ = _standard_table()
    raw = np.asarray(fuel_codes)
    if raw.dtype.kind not in "iuf" or (raw.dtype.kind == "f" and not np.all(np.isfinite(raw) & (raw == np.round(raw)))):
        raise UnknownFuelModelError("fuel", f"fuel codes must be integers, got {raw.dtype} values")
    wanted = raw.astype(np.int64)
    index = np.clip(np.searchsorted(codes, wanted), 0, len(codes) - 1)
    unknown = codes[index] != wanted
    if np.any(unknown):
        get_fuel_model(int(wanted[unknown].flat[0]))  # raises, with the message listing known codes
    return index


def surface_fire(
    fuel: int | FuelModel,
    moisture: FuelMoisture,
    wind_speed_mps: float,
    wind_from_deg: float,
    slope_deg: float,
    aspect_deg: float,
    options: SpreadOptions = SpreadOptions(),
) -> SurfaceFire:
    """Spread of a surface fire in one cell: `fuel` a standard code (1-13, 91-99, 101-204) or a `FuelModel`.

    Returns floats.  Raises a `firedevs.errors.InvalidInputError` subclass naming the argument at fault.
    """
    model = fuel if isinstance(fuel, FuelModel) else get_fuel_model(fuel)
    fuelbed = fuelbed_of([model])
    result = _spread(
        fuelbed, np.array([model.depth_m]), moisture, wind_speed_mps, wind_from_deg, slope_deg, aspect_deg, options
    )
    return SurfaceFire(**{name: value.reshape(()).item() for name, value in vars(result).items()})


def surface_fire_grid(
    fuel_codes: ArrayLike,
    moisture: FuelMoisture,
    wind_speed_mps: ArrayLike,
    wind_from_deg: ArrayLike,
    slope_deg: ArrayLike,
    aspect_deg: ArrayLike,
    options: SpreadOptions = SpreadOptions(),
) -> SurfaceFire:
    """Spread of surface fires over rasters of cells: every input (fuel code raster, slope and aspect rasters,
    weather scalars or rasters, moisture fields) broadcasts to one shape, which every output array has."""
    _, table, depths = _standard_table()
    index = fuel_indices(fuel_codes)
    fuelbed = rothermel.Fuelbed(
        load_lb_ft2=table.load_lb_ft2[index],
        sav_per_ft=table.sav_per_ft[index],
        heat_btu_lb=table.heat_btu_lb[index],
        depth_ft=table.depth_ft[index],
        moisture_of_extinction_dead=table.moisture_of_extinction_dead[index],
        dynamic=table.dynamic[index],
    )
    return _spread(fuelbed, depths[index], moisture, wind_speed_mps, wind_from_deg, slope_deg, aspect_deg, options)


def midflame_wind_mps(wind_speed_mps: ArrayLike, fuel_depth_m: ArrayLike, options: SpreadOptions) -> Array:
    """The midflame wind (m/s) of a wind measured at `options.wind_height` over fuel beds `fuel_depth_m` deep.

    A 10-m wind becomes a 20-ft wind divided by 1.15, then a 20-ft wind becomes midflame times the wind
    adjustment factor: the one given, or else Albini and Baughman's (1979) unsheltered factor of the depth.
    """
    wind = np.asarray(wind_speed_mps, dtype=float)
    if options.wind_height is WindHeight.MIDFLAME:
        return wind
    if options.wind_height is WindHeight.TEN_METRE:
        wind = units.wind_10m_to_20ft(wind)
    factor = options.wind_adjustment_factor
    waf = wind_adjustment_factor_unsheltered(fuel_depth_m) if factor is None else np.asarray(factor, dtype=float)
    return wind * waf


def _spread(
    fuelbed: rothermel.Fuelbed,
    depth_m: Array,
    moisture: FuelMoisture,
    wind_speed_mps: ArrayLike,
    wind_from_deg: ArrayLike,
    slope_deg: ArrayLike,
    aspect_deg: ArrayLike,
    options: SpreadOptions,
) -> SurfaceFire:
    wind = checked("wind_speed_mps", wind_speed_mps, low=0.0)
    wind_from = checked("wind_from_deg", wind_from_deg)
    slope = checked("slope_deg", slope_deg, low=0.0, high=90.0, high_inclusive=False)
    aspect = checked("aspect_deg", aspect_deg)
    if not isinstance(moisture, FuelMoisture):
        raise OutOfRangeError("moisture", f"must be a FuelMoisture, got {type(moisture).__name__}")
    moistures = np.stack(np.broadcast_arrays(*moisture.arrays()), axis=-1)

    midflame = midflame_wind_mps(wind, depth_m, options)
    response = rothermel.fuelbed_response(fuelbed, moistures, _CURING[options.herbaceous_transfer])
    sigma, rel = response.sigma_per_ft, response.relative_packing_ratio
    phi_w = rothermel.wind_factor(midflame / units.MPS_PER_FT_MIN, sigma, rel)
    phi_s = rothermel.slope_factor(response.packing_ratio, np.tan(units.deg_to_rad(slope)))
    combined = combine_wind_and_slope(phi_w, phi_s, wind_from, aspect)
    phi_e = combined.phi_effective
    effective_ft_min = rothermel.effective_wind_speed(phi_e, sigma, rel)

    limit = {
        WindLimit.NONE: lambda i_r: np.full_like(i_r, np.inf),
        WindLimit.ROTHERMEL_1972: rothermel.wind_limit_rothermel,
        WindLimit.ANDREWS_2013: rothermel.wind_limit_andrews,
    }[options.wind_limit](response.reaction_intensity_btu_ft2_min)
    limited = effective_ft_min > limit
    effective_ft_min = np.where(limited, limit, effective_ft_min)
    phi_e = np.where(limited, rothermel.wind_factor(np.where(limited, limit, 0.0), sigma, rel), phi_e)
    ros_ft_min = response.no_wind_no_slope_ros_ft_min * (1.0 + phi_e)
    # A fuel bed without fuel (sigma 0) releases no heat: 0, not a division by zero.
    residence_min = np.where(sigma > 0.0, RESIDENCE_TIME_MIN_FT / np.where(sigma > 0.0, sigma, 1.0), 0.0)
    heat_per_area_kj_m2 = response.reaction_intensity_btu_ft2_min * units.KW_M2_PER_BTU_FT2_MIN * (
        residence_min * units.S_PER_MIN
    )

    effective_mps = effective_ft_min * units.MPS_PER_FT_MIN
    if options.length_to_breadth is not None:
        lw = np.full_like(effective_mps, options.length_to_breadth)
    else:
        lw = ellipse.length_to_breadth_ratio(effective_mps)
        if options.max_length_to_breadth is not None:
            lw = np.minimum(lw, options.max_length_to_breadth)

    shape = np.broadcast_shapes(ros_ft_min.shape, combined.direction_deg.shape, np.shape(midflame))
    return SurfaceFire(
        ros_max_mps=np.broadcast_to(ros_ft_min * units.MPS_PER_FT_MIN, shape),
        direction_deg=np.broadcast_to(combined.direction_deg, shape),
        effective_wind_mps=np.broadcast_to(effective_mps, shape),
        length_to_breadth=np.broadcast_to(lw, shape),
        midflame_wind_mps=np.broadcast_to(midflame, shape),
        ros_no_wind_no_slope_mps=np.broadcast_to(response.no_wind_no_slope_ros_ft_min * units.MPS_PER_FT_MIN, shape),
        reaction_intensity_kw_m2=np.broadcast_to(
            response.reaction_intensity_btu_ft2_min * units.KW_M2_PER_BTU_FT2_MIN, shape
        ),
        wind_limited=np.broadcast_to(limited, shape),
        heat_per_unit_area_kj_m2=np.broadcast_to(heat_per_area_kj_m2, shape),
        fireline_intensity_kw_m=np.broadcast_to(heat_per_area_kj_m2 * ros_ft_min * units.MPS_PER_FT_MIN, shape),
    )
