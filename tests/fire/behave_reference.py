"""behave (through pyrothermel) as the reference for the fire package's numbers.

Fuel models are handed to behave from firedevs' own tables, in US units: pyrothermel 0.1.4 returns rates
2.33 times too high when a model is loaded with its `metric` preset (a heat-content unit bug fixed
upstream in behave), so models go in with `us_standard` and only the outputs are asked for in SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pyrothermel
from pyrothermel import units as pu

from firedevs import units
from firedevs.fire import FuelModel, FuelMoisture


@dataclass(frozen=True)
class BehaveResult:
    ros_max_mps: float
    direction_deg: float
    backing_mps: float
    midflame_mps: float

    @property
    def length_to_breadth(self) -> float:
        """behave's length-to-breadth ratio, recovered from its backing rate R_b = R (1 - e) / (1 + e)."""
        if self.ros_max_mps <= 0.0:
            return 1.0
        q = self.backing_mps / self.ros_max_mps
        e = (1.0 - q) / (1.0 + q)
        return 1.0 / math.sqrt(1.0 - e * e)


def _us_model(model: FuelModel) -> pyrothermel.FuelModel:
    load = units.KG_M2_PER_TON_ACRE
    sav = units.PER_M_PER_PER_FT
    heat = units.KJ_KG_PER_BTU_LB
    return pyrothermel.FuelModel(
        "us_standard", model.code, model.short_name, model.name,
        model.depth_m / units.M_PER_FT, model.moisture_of_extinction_dead,
        model.heat_content_dead_kj_kg / heat, model.heat_content_live_kj_kg / heat,
        model.load_1h_kg_m2 / load, model.load_10h_kg_m2 / load, model.load_100h_kg_m2 / load,
        model.load_live_herb_kg_m2 / load, model.load_live_woody_kg_m2 / load,
        model.sav_1h_per_m / sav, model.sav_live_herb_per_m / sav, model.sav_live_woody_per_m / sav,
        model.dynamic,
    )  # fmt: skip


def _si_outputs() -> pyrothermel.UnitsPreset:
    preset = pyrothermel.UnitsPreset.us_standard()
    preset.spread_rate_units = pu.SpeedUnits.MetersPerSecond
    preset.windspeed_units = pu.SpeedUnits.MetersPerSecond
    return preset


def behave_surface_fire(
    model: FuelModel,
    moisture: FuelMoisture,
    wind_mps: float,
    wind_from_deg: float,
    slope_deg: float,
    aspect_deg: float,
    wind_mode: str = "direct_midflame",
) -> BehaveResult:
    """behave's head-fire rate, direction, backing rate and midflame wind for one cell, with Rothermel's wind limit.

    `wind_mode` is pyrothermel's: "direct_midflame", or "twenty_foot" / "ten_meter", for which behave derives
    the midflame wind itself; with no canopy cover that is the unsheltered factor of the fuel bed depth.
    """
    scenario = pyrothermel.MoistureScenario(
        moisture.dead_1h, moisture.dead_10h, moisture.dead_100h, moisture.live_herb, moisture.live_woody
    )
    run = pyrothermel.PyrothermelRun(
        _us_model(model), scenario, wind_mps, units_preset=_si_outputs(),
        wind_input_mode=wind_mode, wind_direction=wind_from_deg, slope=slope_deg, aspect=aspect_deg,
        canopy_cover=0.0, canopy_height=0.0, canopy_ratio=0.0,
    )  # fmt: skip
    head = run.run_surface_fire_in_direction_of_max_spread()
    backing = run.run_surface_fire_in_direction_of_interest(head["direction"] + 180.0)["spread_rate"]
    return BehaveResult(head["spread_rate"], head["direction"], backing, head["midflame_windspeed"])
