"""Fire behaviour: fuel models, Rothermel surface spread, wind and slope, and the elliptical decomposition.

Independent of the DEVS kernel.  The forest package calls `surface_fire` / `surface_fire_grid` for the head
fire, then `SurfaceFire.neighbour_rates()` / `neighbour_delays(cell_size_m)` or `ellipse.neighbour_rates`
for the 8 neighbours in the order of `COMPASS` (N, NE, E, SE, S, SW, W, NW), or those of a larger
`Neighbourhood` in the order of `neighbour_offsets`.
"""

from firedevs.fire.dead_fuel_moisture import (
    HUNDRED_HOUR_STICK,
    TEN_HOUR_STICK,
    DeadMoistureHistory,
    DeadMoistureModel,
    MoistureSite,
    NelsonStick,
    WeatherRecord,
    condition_dead_moistures,
    equilibrium_moisture,
    site_air,
    solar_radiation_w_m2,
    sun_position_deg,
)
from firedevs.fire.ellipse import (
    COMPASS,
    COMPASS_BEARINGS_DEG,
    NEIGHBOUR_OFFSETS,
    Neighbourhood,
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
from firedevs.fire.errors import FireInputError, OutOfRangeError, UnknownFuelModelError
from firedevs.fire.fuel_models import FUEL_MODELS, FuelModel, FuelModelSet, find_fuel_model, get_fuel_model
from firedevs.fire.moisture import FuelMoisture
from firedevs.fire.spread import (
    HerbaceousTransfer,
    SpreadOptions,
    SurfaceFire,
    WindHeight,
    WindLimit,
    fuel_indices,
    surface_fire,
    surface_fire_grid,
)

__all__ = [
    "COMPASS",
    "COMPASS_BEARINGS_DEG",
    "FUEL_MODELS",
    "HUNDRED_HOUR_STICK",
    "NEIGHBOUR_OFFSETS",
    "Neighbourhood",
    "TEN_HOUR_STICK",
    "DeadMoistureHistory",
    "DeadMoistureModel",
    "FireInputError",
    "FuelModel",
    "FuelModelSet",
    "FuelMoisture",
    "HerbaceousTransfer",
    "MoistureSite",
    "NelsonStick",
    "OutOfRangeError",
    "SpreadOptions",
    "SurfaceFire",
    "UnknownFuelModelError",
    "WindHeight",
    "WeatherRecord",
    "WindLimit",
    "condition_dead_moistures",
    "eccentricity",
    "equilibrium_moisture",
    "find_fuel_model",
    "fuel_indices",
    "get_fuel_model",
    "length_to_breadth_ratio",
    "move_name",
    "neighbour_angles_deg",
    "neighbour_bearings_deg",
    "neighbour_delays",
    "neighbour_distances_m",
    "neighbour_offsets",
    "neighbour_rates",
    "neighbourhood_of",
    "opposite_directions",
    "site_air",
    "solar_radiation_w_m2",
    "spread_rate_at_angle",
    "sun_position_deg",
    "surface_fire",
    "surface_fire_grid",
]
