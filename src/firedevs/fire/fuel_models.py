"""Standard fire behaviour fuel models: the 13 of Anderson (1982), the 40 of Scott and Burgan (2005), nonburnable 91-99.

Tables hold the published numbers in their published units; `FuelModel` holds them in SI.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from firedevs import units
from firedevs.fire.errors import UnknownFuelModelError


class FuelModelSet(Enum):
    """The publication a fuel model comes from."""

    ANDERSON_13 = "Anderson (1982) GTR INT-122"
    SCOTT_BURGAN_40 = "Scott and Burgan (2005) RMRS-GTR-153"
    NONBURNABLE = "Scott and Burgan (2005) RMRS-GTR-153, nonburnable"


@dataclass(frozen=True)
class FuelModel:
    """One fuel model, in SI: loads kg/m^2, surface-area-to-volume ratios 1/m, depth m, heat contents kJ/kg.

    `moisture_of_extinction_dead` is a fraction.  A surface-area-to-volume ratio of 0 marks a class the
    publication gives no fuel (and no ratio) for.  `dynamic` models move live herbaceous load to a dead
    herbaceous class as the herbs cure (Scott and Burgan 2005, p. 10).
    """

    code: int
    short_name: str
    name: str
    fuel_set: FuelModelSet
    load_1h_kg_m2: float
    load_10h_kg_m2: float
    load_100h_kg_m2: float
    load_live_herb_kg_m2: float
    load_live_woody_kg_m2: float
    sav_1h_per_m: float
    sav_live_herb_per_m: float
    sav_live_woody_per_m: float
    depth_m: float
    moisture_of_extinction_dead: float
    heat_content_dead_kj_kg: float
    heat_content_live_kj_kg: float
    dynamic: bool

    @property
    def burnable(self) -> bool:
        """False for the nonburnable codes 91-99."""
        return self.fuel_set is not FuelModelSet.NONBURNABLE


# Anderson (1982) GTR INT-122, Table 1: the 13 NFFL models.  Its tons/acre loads are rounded conversions of
# the lb/ft^2 loads of Albini (1976) GTR INT-30, given here so no rounding is compounded.
# Columns: code, name, 1-h, 10-h, 100-h, live herbaceous, live woody load (lb/ft^2), SAV of 1-h, live
# herbaceous, live woody (1/ft), depth (ft), dead moisture of extinction (%).  Heat content is 8000 Btu/lb.
_ANDERSON_LB_FT2 = (
    (1, "Short grass (1 ft)", 0.034, 0.0, 0.0, 0.0, 0.0, 3500, 0, 0, 1.0, 12),
    (2, "Timber (grass and understory)", 0.092, 0.046, 0.023, 0.023, 0.0, 3000, 1500, 0, 1.0, 15),
    (3, "Tall grass (2.5 ft)", 0.138, 0.0, 0.0, 0.0, 0.0, 1500, 0, 0, 2.5, 25),
    (4, "Chaparral (6 ft)", 0.230, 0.184, 0.092, 0.0, 0.230, 2000, 0, 1500, 6.0, 20),
    (5, "Brush (2 ft)", 0.046, 0.023, 0.0, 0.0, 0.092, 2000, 0, 1500, 2.0, 20),
    (6, "Dormant brush, hardwood slash", 0.069, 0.115, 0.092, 0.0, 0.0, 1750, 0, 0, 2.5, 25),
    (7, "Southern rough", 0.052, 0.086, 0.069, 0.0, 0.017, 1750, 0, 1550, 2.5, 40),
    (8, "Closed timber litter", 0.069, 0.046, 0.115, 0.0, 0.0, 2000, 0, 0, 0.2, 30),
    (9, "Hardwood litter", 0.134, 0.019, 0.007, 0.0, 0.0, 2500, 0, 0, 0.2, 25),
    (10, "Timber (litter and understory)", 0.138, 0.092, 0.230, 0.0, 0.092, 2000, 0, 1500, 1.0, 25),
    (11, "Light logging slash", 0.069, 0.207, 0.253, 0.0, 0.0, 1500, 0, 0, 1.0, 15),
    (12, "Medium logging slash", 0.184, 0.644, 0.759, 0.0, 0.0, 1500, 0, 0, 2.3, 20),
    (13, "Heavy logging slash", 0.322, 1.058, 1.288, 0.0, 0.0, 1500, 0, 0, 3.0, 25),
)
_ANDERSON_HEAT_BTU_LB = 8000.0

# Scott and Burgan (2005) RMRS-GTR-153, the fuel model parameter table and model pages (pp. 23-36).  Columns: code, short name, name,
# 1-h, 10-h, 100-h, live herbaceous, live woody load (tons/acre), SAV of 1-h, live herbaceous, live woody
# (1/ft), depth (ft), dead moisture of extinction (%), heat content dead and live (Btu/lb), dynamic.
_SCOTT_BURGAN_TONS_ACRE = (
    (101, "GR1", "Short, sparse dry climate grass", 0.10, 0.0, 0.0, 0.30, 0.0, 2200, 2000, 0, 0.4, 15, 8000, True),
    (102, "GR2", "Low load, dry climate grass", 0.10, 0.0, 0.0, 1.00, 0.0, 2000, 1800, 0, 1.0, 15, 8000, True),
    (103, "GR3", "Low load, very coarse, humid climate grass", 0.10, 0.40, 0.0, 1.50, 0.0, 1500, 1300, 0, 2.0, 30, 8000, True),
    (104, "GR4", "Moderate load, dry climate grass", 0.25, 0.0, 0.0, 1.90, 0.0, 2000, 1800, 0, 2.0, 15, 8000, True),
    (105, "GR5", "Low load, humid climate grass", 0.40, 0.0, 0.0, 2.50, 0.0, 1800, 1600, 0, 1.5, 40, 8000, True),
    (106, "GR6", "Moderate load, humid climate grass", 0.10, 0.0, 0.0, 3.40, 0.0, 2200, 2000, 0, 1.5, 40, 9000, True),
    (107, "GR7", "High load, dry climate grass", 1.00, 0.0, 0.0, 5.40, 0.0, 2000, 1800, 0, 3.0, 15, 8000, True),
    (108, "GR8", "High load, very coarse, humid climate grass", 0.50, 1.00, 0.0, 7.30, 0.0, 1500, 1300, 0, 4.0, 30, 8000, True),
    (109, "GR9", "Very high load, humid climate grass", 1.00, 1.00, 0.0, 9.00, 0.0, 1800, 1600, 0, 5.0, 40, 8000, True),
    (121, "GS1", "Low load, dry climate grass-shrub", 0.20, 0.0, 0.0, 0.50, 0.65, 2000, 1800, 1800, 0.9, 15, 8000, True),
    (122, "GS2", "Moderate load, dry climate grass-shrub", 0.50, 0.50, 0.0, 0.60, 1.00, 2000, 1800, 1800, 1.5, 15, 8000, True),
    (123, "GS3", "Moderate load, humid climate grass-shrub", 0.30, 0.25, 0.0, 1.45, 1.25, 1800, 1600, 1600, 1.8, 40, 8000, True),
    (124, "GS4", "High load, humid climate grass-shrub", 1.90, 0.30, 0.10, 3.40, 7.10, 1800, 1600, 1600, 2.1, 40, 8000, True),
    (141, "SH1", "Low load, dry climate shrub", 0.25, 0.25, 0.0, 0.15, 1.30, 2000, 1800, 1600, 1.0, 15, 8000, True),
    (142, "SH2", "Moderate load, dry climate shrub", 1.35, 2.40, 0.75, 0.0, 3.85, 2000, 0, 1600, 1.0, 15, 8000, False),
    (143, "SH3", "Moderate load, humid climate shrub", 0.45, 3.00, 0.0, 0.0, 6.20, 1600, 0, 1400, 2.4, 40, 8000, False),
    (144, "SH4", "Low load, humid climate timber-shrub", 0.85, 1.15, 0.20, 0.0, 2.55, 2000, 0, 1600, 3.0, 30, 8000, False),
    (145, "SH5", "High load, dry climate shrub", 3.60, 2.10, 0.0, 0.0, 2.90, 750, 0, 1600, 6.0, 15, 8000, False),
    (146, "SH6", "Low load, humid climate shrub", 2.90, 1.45, 0.0, 0.0, 1.40, 750, 0, 1600, 2.0, 30, 8000, False),
    (147, "SH7", "Very high load, dry climate shrub", 3.50, 5.30, 2.20, 0.0, 3.40, 750, 0, 1600, 6.0, 15, 8000, False),
    (148, "SH8", "High load, humid climate shrub", 2.05, 3.40, 0.85, 0.0, 4.35, 750, 0, 1600, 3.0, 40, 8000, False),
    (149, "SH9", "Very high load, humid climate shrub", 4.50, 2.45, 0.0, 1.55, 7.00, 750, 1800, 1500, 4.4, 40, 8000, True),
    (161, "TU1", "Low load, dry climate timber-grass-shrub", 0.20, 0.90, 1.50, 0.20, 0.90, 2000, 1800, 1600, 0.6, 20, 8000, True),
    (162, "TU2", "Moderate load, humid climate timber-shrub", 0.95, 1.80, 1.25, 0.0, 0.20, 2000, 0, 1600, 1.0, 30, 8000, False),
    (163, "TU3", "Moderate load, humid climate timber-grass-shrub", 1.10, 0.15, 0.25, 0.65, 1.10, 1800, 1600, 1400, 1.3, 30, 8000, True),
    (164, "TU4", "Dwarf conifer with understory", 4.50, 0.0, 0.0, 0.0, 2.00, 2300, 0, 2000, 0.5, 12, 8000, False),
    (165, "TU5", "Very high load, dry climate timber-shrub", 4.00, 4.00, 3.00, 0.0, 3.00, 1500, 0, 750, 1.0, 25, 8000, False),
    (181, "TL1", "Low load compact conifer litter", 1.00, 2.20, 3.60, 0.0, 0.0, 2000, 0, 0, 0.2, 30, 8000, False),
    (182, "TL2", "Low load broadleaf litter", 1.40, 2.30, 2.20, 0.0, 0.0, 2000, 0, 0, 0.2, 25, 8000, False),
    (183, "TL3", "Moderate load conifer litter", 0.50, 2.20, 2.80, 0.0, 0.0, 2000, 0, 0, 0.3, 20, 8000, False),
    (184, "TL4", "Small downed logs", 0.50, 1.50, 4.20, 0.0, 0.0, 2000, 0, 0, 0.4, 25, 8000, False),
    (185, "TL5", "High load conifer litter", 1.15, 2.50, 4.40, 0.0, 0.0, 2000, 0, 0, 0.6, 25, 8000, False),
    (186, "TL6", "Moderate load broadleaf litter", 2.40, 1.20, 1.20, 0.0, 0.0, 2000, 0, 0, 0.3, 25, 8000, False),
    (187, "TL7", "Large downed logs", 0.30, 1.40, 8.10, 0.0, 0.0, 2000, 0, 0, 0.4, 25, 8000, False),
    (188, "TL8", "Long-needle litter", 5.80, 1.40, 1.10, 0.0, 0.0, 1800, 0, 0, 0.3, 35, 8000, False),
    (189, "TL9", "Very high load broadleaf litter", 6.65, 3.30, 4.15, 0.0, 0.0, 1800, 0, 0, 0.6, 35, 8000, False),
    (201, "SB1", "Low load activity fuel", 1.50, 3.00, 11.00, 0.0, 0.0, 2000, 0, 0, 1.0, 25, 8000, False),
    (202, "SB2", "Moderate load activity fuel or low load blowdown", 4.50, 4.25, 4.00, 0.0, 0.0, 2000, 0, 0, 1.0, 25, 8000, False),
    (203, "SB3", "High load activity fuel or moderate load blowdown", 5.50, 2.75, 3.00, 0.0, 0.0, 2000, 0, 0, 1.2, 25, 8000, False),
    (204, "SB4", "High load blowdown", 5.25, 3.50, 5.25, 0.0, 0.0, 2000, 0, 0, 2.7, 25, 8000, False),
)

# Scott and Burgan (2005), p. 14: NB1, NB2, NB3, NB8, NB9; 94-97 are reserved there for future nonburnable
# types, and the issue asks that all of 91-99 be accepted as nonburnable.
_NONBURNABLE_NAMES = {
    91: "Urban or suburban development",
    92: "Snow or ice",
    93: "Agricultural field, maintained nonburnable",
    94: "Reserved nonburnable",
    95: "Reserved nonburnable",
    96: "Reserved nonburnable",
    97: "Reserved nonburnable",
    98: "Open water",
    99: "Bare ground",
}


def _anderson(row: tuple) -> FuelModel:
    code, name, w1, w10, w100, wh, ww, s1, sh, sw, depth, mx = row
    heat = _ANDERSON_HEAT_BTU_LB * units.KJ_KG_PER_BTU_LB
    load = units.KG_M2_PER_LB_FT2
    sav = units.PER_M_PER_PER_FT
    extinction = float(units.percent_to_fraction(mx))
    return FuelModel(
        code, f"FM{code}", name, FuelModelSet.ANDERSON_13,
        w1 * load, w10 * load, w100 * load, wh * load, ww * load,
        s1 * sav, sh * sav, sw * sav, depth * units.M_PER_FT, extinction, heat, heat, False,
    )  # fmt: skip


def _scott_burgan(row: tuple) -> FuelModel:
    code, short, name, w1, w10, w100, wh, ww, s1, sh, sw, depth, mx, heat, dynamic = row
    load = units.KG_M2_PER_TON_ACRE
    sav = units.PER_M_PER_PER_FT
    heat_si = heat * units.KJ_KG_PER_BTU_LB
    extinction = float(units.percent_to_fraction(mx))
    return FuelModel(
        code, short, name, FuelModelSet.SCOTT_BURGAN_40,
        w1 * load, w10 * load, w100 * load, wh * load, ww * load,
        s1 * sav, sh * sav, sw * sav, depth * units.M_PER_FT, extinction, heat_si, heat_si, dynamic,
    )  # fmt: skip


def _nonburnable(code: int, name: str) -> FuelModel:
    return FuelModel(
        code, f"NB{code - 90}", name, FuelModelSet.NONBURNABLE,
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False,
    )  # fmt: skip


FUEL_MODELS: dict[int, FuelModel] = {
    model.code: model
    for model in (
        *(_anderson(row) for row in _ANDERSON_LB_FT2),
        *(_nonburnable(code, name) for code, name in _NONBURNABLE_NAMES.items()),
        *(_scott_burgan(row) for row in _SCOTT_BURGAN_TONS_ACRE),
    )
}
"""Every standard fuel model by its numeric code, in ascending code order."""


def known_fuel_codes() -> str:
    """The standard codes as runs of consecutive codes: '1-13, 91-99, 101-109, 121-124, ...'."""
    runs: list[list[int]] = []
    for code in sorted(FUEL_MODELS):
        if runs and code == runs[-1][-1] + 1:
            runs[-1].append(code)
        else:
            runs.append([code])
    return ", ".join(f"{run[0]}-{run[-1]}" if len(run) > 1 else str(run[0]) for run in runs)


def get_fuel_model(code: int) -> FuelModel:
    """The standard fuel model with this numeric code (Anderson 1-13, nonburnable 91-99, Scott and Burgan 101-204)."""
    try:
        if isinstance(code, bool) or int(code) != code:
            raise ValueError(code)
        return FUEL_MODELS[int(code)]
    except (KeyError, ValueError, TypeError, OverflowError):
        raise UnknownFuelModelError(
            "fuel", f"no fuel model has code {code!r}; known codes are {known_fuel_codes()}"
        ) from None


def find_fuel_model(name: str) -> FuelModel:
    """The standard fuel model with this short name, e.g. 'FM1', 'GR2', 'NB9' (case-insensitive)."""
    for model in FUEL_MODELS.values():
        if model.short_name.lower() == name.strip().lower():
            return model
    raise UnknownFuelModelError("fuel", f"no fuel model is named {name!r}")
