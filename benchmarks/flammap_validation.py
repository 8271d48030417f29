"""firedevs against FlamMap on LANDFIRE's landscape of Worcester, Vermont: maximum spread rate and its direction.

    python -m benchmarks.flammap_validation [--data DIR] [--png docs/img/flammap-ratio.png]

FlamMap 6 computed the basic fire behaviour of every cell of ``landfire-worcester-vt`` (the shared reference
data, described in its README.md) with the Scott and Burgan 40 fuels ``LC22_F40_230``, no wind and fuel
moistures 6/8/10/75/60 %, reading the landscape from an LCP file (``flammap-outputs/run1_log.txt``).
This script computes the same cells with ``firedevs.fire.surface_fire_grid`` from the LANDFIRE GeoTIFFs and
compares the maximum spread rate with FlamMap's ``ROS_ch_hr.tif`` on the cells its ``fire_type.tif`` calls
surface fire (1), and the direction of maximum spread with ``max_spread_direction_radians.tif`` where the
slope is not zero.  It prints the table for four readings of the inputs (FlamMap's, two it rules out, and
FlamMap's with FARSITE's rounded constants) and writes a map of the ratio of the rates.

How FlamMap read its inputs, and so how they are read here:
- Slope.  An LCP file stores whole numbers, and FARSITE and FlamMap keep a cell's slope as a whole number of
  degrees: a slope given in percent is turned into degrees and rounded half up when it is read
  (``LandscapeData::SlopeConvert`` in FARSITE's source, ``fsxwenvt2.cpp``).  LANDFIRE's slope layer
  ``LC20_SlpP_220`` is in whole percent, so FlamMap saw round(atan(p / 100)) degrees; `lcp_slope_deg`.
- Aspect.  LANDFIRE codes a flat cell's aspect -1.  FlamMap's direction on every such cell that has a slope
  is exactly pi (upslope of a north-facing aspect), so it read -1 as 0; `lcp_aspect_deg`.  Without wind,
  the aspect turns the direction only, never the rate.
- Herbaceous transfer.  FlamMap cures Scott and Burgan's (2005) published line, not BehavePlus's rounded
  one: the BehavePlus form moves 0.05 points more of the herbs at 75 %, which FlamMap's GS1 cells refute.

What is left (at most 5.4e-5) are FARSITE's rounded constants, which FlamMap shares: fuel loads go from
tons/acre to lb/ft^2 times 0.04591 (exactly 0.0459137; ``Mechanix::spreadrate``, ``fsxwmech.cpp``), the
rate from ft/min to m/min times 0.30480060960 (the US survey foot, same function) and back to feet, for
English outputs, times 3.2808 (``OutputFile::ConvF``, ``fsxwfotp.cpp``).  The fourth reading applies them:
what then remains is the float32 of FlamMap's rasters.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, replace
from enum import Enum
from pathlib import Path

import numpy as np
import rasterio
from numpy.typing import NDArray
from PIL import Image, ImageDraw

from firedevs import units
from firedevs.errors import DataFileError
from firedevs.fire import FUEL_MODELS, FuelMoisture, HerbaceousTransfer, SpreadOptions, surface_fire, surface_fire_grid

ROOT = Path(__file__).resolve().parents[1]
LANDSCAPE = "landfire-worcester-vt"
# FlamMap's run: moistures 1-h, 10-h, 100-h, live herbaceous, live woody of 6, 8, 10, 75 and 60 % for every
# fuel model, and no wind (run1_log.txt).
FLAMMAP_MOISTURE = FuelMoisture(0.06, 0.08, 0.10, 0.75, 0.60)
FLAMMAP_WIND_MPS = 0.0
FUEL, SLOPE_PERCENT, ASPECT = "inputs/LC22_F40_230.tif", "inputs/LC20_SlpP_220.tif", "inputs/LC20_Asp_220.tif"
ROS, FIRE_TYPE, DIRECTION = (
    "flammap-outputs/ROS_ch_hr.tif",
    "flammap-outputs/fire_type.tif",
    "flammap-outputs/max_spread_direction_radians.tif",
)
SURFACE_FIRE = 1  # fire_type.tif: 0 none, 1 surface, 2 passive crown, 3 active crown
LANDFIRE_NO_ASPECT = -1  # LANDFIRE's aspect of a flat cell
THRESHOLDS = (0.001, 0.01, 0.05)  # the 0.1 %, 1 % and 5 %
# FARSITE's rounded constants (its source, fsxwmech.cpp and fsxwfotp.cpp), used only to explain the residual.
FARSITE_LB_FT2_PER_TON_ACRE = 0.04591
FARSITE_M_PER_FT = 0.30480060960
FARSITE_FT_PER_M = 3.2808


class SlopeReading(Enum):
    """How a slope in whole percent becomes the slope the spread uses."""

    LCP_WHOLE_DEGREES = "whole degrees, as in FlamMap's LCP"
    EXACT_DEGREES = "exact degrees from percent"


@dataclass(frozen=True)
class Reading:
    """One way of reading FlamMap's inputs, and its name in the table."""

    label: str
    slope: SlopeReading
    herbaceous_transfer: HerbaceousTransfer = HerbaceousTransfer.SCOTT_BURGAN_2005
    farsite_constants: bool = False


FLAMMAP_READING = Reading("FlamMap's: whole-degree slope, Scott-Burgan transfer", SlopeReading.LCP_WHOLE_DEGREES)
UNROUNDED_SLOPE = Reading("slope unrounded from percent", SlopeReading.EXACT_DEGREES)
BEHAVEPLUS_TRANSFER = Reading(
    "BehavePlus's herbaceous transfer", SlopeReading.LCP_WHOLE_DEGREES, HerbaceousTransfer.BEHAVEPLUS
)
FARSITE_CONSTANTS = Reading("FlamMap's, with FARSITE's rounded constants", SlopeReading.LCP_WHOLE_DEGREES,
                            farsite_constants=True)  # fmt: skip
READINGS = (FLAMMAP_READING, UNROUNDED_SLOPE, BEHAVEPLUS_TRANSFER, FARSITE_CONSTANTS)


def default_data_dir() -> Path:
    """The shared reference data: $FIREDEVS_SHARED_DATA, else ``<repo>/../shared/data``."""
    return Path(os.environ.get("FIREDEVS_SHARED_DATA", ROOT.parent / "shared" / "data"))


def lcp_slope_deg(slope_percent: NDArray) -> NDArray[np.float64]:
    """A slope in percent as FlamMap holds it: converted to degrees and rounded half up to a whole degree."""
    return np.floor(units.slope_percent_to_degrees(slope_percent) + 0.5)


def lcp_aspect_deg(aspect_deg: NDArray) -> NDArray[np.float64]:
    """LANDFIRE's aspect as FlamMap read it: the flat code -1 as 0 (north)."""
    aspect = np.asarray(aspect_deg, dtype=float)
    return np.where(aspect == LANDFIRE_NO_ASPECT, 0.0, aspect)


@dataclass(frozen=True)
class Layers:
    """The landscape's inputs and FlamMap's outputs, each (rows, cols) in the file's dtype."""

    fuel: NDArray[np.int16]
    slope_percent: NDArray[np.int16]
    aspect_deg: NDArray[np.int16]
    valid: NDArray[np.bool_]  # every input has data
    flammap_ros_ch_h: NDArray[np.float32]
    flammap_fire_type: NDArray[np.float32]
    flammap_direction_rad: NDArray[np.float32]


def _read(path: Path, like: rasterio.DatasetReader | None) -> tuple[NDArray, float | None, rasterio.DatasetReader]:
    with rasterio.open(path) as dataset:
        if like is not None and (dataset.shape != like.shape or dataset.transform != like.transform):
            raise DataFileError(f"{path}: grid {dataset.shape} {dataset.transform} differs from {like.name}'s")
        return dataset.read(1), dataset.nodata, dataset


def read_layers(data_dir: Path) -> Layers:
    """Read the GeoTIFFs, checking they share one grid (FlamMap's outputs carry no CRS, only the transform)."""
    folder = data_dir / LANDSCAPE
    fuel, fuel_nodata, grid = _read(folder / FUEL, None)
    slope, slope_nodata, _ = _read(folder / SLOPE_PERCENT, grid)
    aspect, aspect_nodata, _ = _read(folder / ASPECT, grid)
    ros, _, _ = _read(folder / ROS, grid)
    fire_type, _, _ = _read(folder / FIRE_TYPE, grid)
    direction, _, _ = _read(folder / DIRECTION, grid)
    valid = (fuel != fuel_nodata) & (slope != slope_nodata) & (aspect != aspect_nodata)
    return Layers(fuel, slope, aspect, valid, ros, fire_type, direction)


@dataclass(frozen=True)
class Comparison:
    """firedevs against FlamMap for one reading of the inputs; rasters (rows, cols), NaN off the compared cells."""

    reading: Reading
    ours_ch_h: NDArray[np.float64]  # our maximum spread rate, chains per hour, on every cell with inputs
    ratio: NDArray[np.float64]  # our rate / FlamMap's, on surface-fire cells
    surface: NDArray[np.bool_]
    direction_error_deg: NDArray[np.float64]  # ours - FlamMap's, in (-180, 180], on surface cells with a slope
    no_aspect: NDArray[np.bool_]  # cells whose LANDFIRE aspect is -1

    def within(self, relative: float) -> float:
        """Share of the surface-fire cells whose ratio is within `relative` of 1."""
        return float(np.mean(np.abs(self.ratio[self.surface] - 1.0) <= relative))

    @property
    def median_ratio(self) -> float:
        return float(np.median(self.ratio[self.surface]))

    @property
    def largest_deviation(self) -> float:
        return float(np.max(np.abs(self.ratio[self.surface] - 1.0)))


def compare(layers: Layers, reading: Reading = FLAMMAP_READING) -> Comparison:
    """Our maximum spread rate and direction on FlamMap's surface-fire cells, read as `reading` says."""
    surface = layers.flammap_fire_type == SURFACE_FIRE
    if np.any(surface & ~layers.valid):
        raise DataFileError("FlamMap reports surface fire on cells without inputs: the layers do not match")
    cells = layers.valid
    slope_percent = layers.slope_percent[cells]
    slope_deg = (
        lcp_slope_deg(slope_percent)
        if reading.slope is SlopeReading.LCP_WHOLE_DEGREES
        else units.slope_percent_to_degrees(slope_percent)
    )
    options = SpreadOptions(herbaceous_transfer=reading.herbaceous_transfer)
    fuel, aspect_deg = layers.fuel[cells], lcp_aspect_deg(layers.aspect_deg[cells])
    fire = surface_fire_grid(fuel, FLAMMAP_MOISTURE, FLAMMAP_WIND_MPS, 0.0, slope_deg, aspect_deg, options)
    rate_mps = fire.ros_max_mps
    if reading.farsite_constants:
        rate_mps = _rate_with_farsite_constants(fuel, slope_deg, options)
    ours_ch_h = np.full(layers.fuel.shape, np.nan)
    ours_ch_h[cells] = rate_mps / units.MPS_PER_CHAIN_H
    ours_direction = np.full(layers.fuel.shape, np.nan)
    ours_direction[cells] = fire.direction_deg
    sloped = np.zeros(layers.fuel.shape, dtype=bool)
    sloped[cells] = slope_deg > 0.0

    ratio = np.where(surface, ours_ch_h / np.where(surface, layers.flammap_ros_ch_h, 1.0), np.nan)
    flammap_deg = units.rad_to_deg(layers.flammap_direction_rad)
    error = np.mod(ours_direction - flammap_deg + 180.0, 360.0) - 180.0
    return Comparison(
        reading,
        ours_ch_h,
        ratio,
        surface,
        np.where(surface & sloped, error, np.nan),
        layers.valid & (layers.aspect_deg == LANDFIRE_NO_ASPECT),
    )


def _rate_with_farsite_constants(fuel: NDArray, slope_deg: NDArray, options: SpreadOptions) -> NDArray[np.float64]:
    """The no-wind rate (m/s) of each cell with FARSITE's rounded load and length factors, through `surface_fire`
    on each distinct (fuel, slope) pair, with loads scaled by 0.04591 over the exact lb/ft^2 per ton/acre."""
    load_scale = FARSITE_LB_FT2_PER_TON_ACRE * units.KG_M2_PER_LB_FT2 / units.KG_M2_PER_TON_ACRE
    report_scale = FARSITE_M_PER_FT * FARSITE_FT_PER_M  # ft/min -> m/min -> ft/min as FARSITE reports it
    pairs, cell_pair = np.unique(np.stack([fuel.astype(float), slope_deg]), axis=1, return_inverse=True)
    rates = np.empty(pairs.shape[1])
    for k, (code, slope) in enumerate(pairs.T):
        model = FUEL_MODELS[int(code)]
        scaled = replace(
            model, **{name: getattr(model, name) * load_scale for name in (
                "load_1h_kg_m2", "load_10h_kg_m2", "load_100h_kg_m2", "load_live_herb_kg_m2", "load_live_woody_kg_m2")},
        )  # fmt: skip
        rates[k] = surface_fire(scaled, FLAMMAP_MOISTURE, FLAMMAP_WIND_MPS, 0.0, slope, 0.0, options).ros_max_mps
    return rates[cell_pair.ravel()] * report_scale


def direction_summary(comparison: Comparison) -> dict[str, float]:
    """Direction agreement where the slope is not zero, apart for cells with and without a LANDFIRE aspect."""
    error = comparison.direction_error_deg
    compared = np.isfinite(error)
    with_aspect = compared & ~comparison.no_aspect
    without = compared & comparison.no_aspect
    return {
        "cells": int(compared.sum()),
        "cells_with_aspect": int(with_aspect.sum()),
        "largest_error_with_aspect_deg": float(np.max(np.abs(error[with_aspect]))),
        "cells_without_aspect": int(without.sum()),
        "largest_error_without_aspect_deg": float(np.max(np.abs(error[without]))) if without.any() else 0.0,
    }


# --- The map --------------------------------------------------------------------------------------------

_NO_DATA_RGB = (60, 60, 60)
_NOT_SURFACE_RGB = (170, 170, 170)
_PANEL_MARGIN = 24


_COLOUR_STEPS = 10  # per side: a stepped scale reads as well and keeps the PNG small


def _diverging(deviation: NDArray[np.float64], scale: float) -> NDArray[np.uint8]:
    """Blue below 0, white at 0, red above, saturated at +-scale, in steps of scale / 10."""
    t = np.round(np.clip(deviation / scale, -1.0, 1.0) * _COLOUR_STEPS) / _COLOUR_STEPS
    rgb = np.empty((*t.shape, 3))
    rgb[..., 0] = np.where(t < 0, 1.0 + t, 1.0)
    rgb[..., 1] = 1.0 - np.abs(t)
    rgb[..., 2] = np.where(t > 0, 1.0 - t, 1.0)
    return (255 * rgb).round().astype(np.uint8)


def _panel(comparison: Comparison, layers: Layers, scale: float, title: str) -> Image.Image:
    rows, cols = comparison.ratio.shape
    rgb = np.empty((rows, cols, 3), dtype=np.uint8)
    rgb[...] = _NO_DATA_RGB
    rgb[layers.valid] = _NOT_SURFACE_RGB
    colours = _diverging(np.nan_to_num(comparison.ratio - 1.0), scale)
    rgb[comparison.surface] = colours[comparison.surface]
    bar_height = 14
    panel = Image.new("RGB", (cols, rows + 2 * _PANEL_MARGIN + bar_height + 14), (255, 255, 255))
    panel.paste(Image.fromarray(rgb), (0, _PANEL_MARGIN))
    draw = ImageDraw.Draw(panel)
    draw.text((4, 4), title, fill=(0, 0, 0))
    top = rows + _PANEL_MARGIN + 8
    bar = _diverging(np.linspace(-scale, scale, cols)[None, :].repeat(bar_height, axis=0), scale)
    panel.paste(Image.fromarray(bar), (0, top))
    for x, text in ((0, f"-{scale:g}"), (cols // 2 - 4, "0"), (cols - 40, f"+{scale:g}")):
        draw.text((x, top + bar_height + 2), text, fill=(0, 0, 0))
    return panel


def write_ratio_png(flammap: Comparison, unrounded: Comparison, layers: Layers, path: Path) -> None:
    """Two maps of (our rate / FlamMap's) - 1: with the slope read as FlamMap did, and with it unrounded."""
    left = _panel(flammap, layers, 1e-4, "ours/FlamMap - 1, slope in whole degrees (FlamMap's LCP)")
    right = _panel(unrounded, layers, 1e-2, "ours/FlamMap - 1, slope unrounded from percent")
    image = Image.new("RGB", (left.width + right.width + _PANEL_MARGIN, left.height), (255, 255, 255))
    image.paste(left, (0, 0))
    image.paste(right, (left.width + _PANEL_MARGIN, 0))
    ImageDraw.Draw(image).text(
        (4, image.height - 12), "grey: not surface fire in FlamMap; dark grey: no data", fill=(0, 0, 0)
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    image.quantize(colors=64).save(path, optimize=True)  # the map has fewer than 64 colours


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=default_data_dir(), help="the shared reference data folder")
    parser.add_argument("--png", type=Path, default=ROOT / "docs" / "img" / "flammap-ratio.png", help="map to write")
    args = parser.parse_args(argv)
    if not (args.data / LANDSCAPE).is_dir():
        print(f"no {LANDSCAPE} under {args.data}: give --data or set FIREDEVS_SHARED_DATA", file=sys.stderr)
        return 2
    layers = read_layers(args.data)
    comparisons = [compare(layers, reading) for reading in READINGS]
    width = max(len(c.reading.label) for c in comparisons) + 2
    print(f"{LANDSCAPE}: {int(comparisons[0].surface.sum())} cells of surface fire in FlamMap")
    shares_header = "".join(f"{f'<= {t:.1%}':>10}" for t in THRESHOLDS)
    print(f"{'reading of the inputs':<{width}}{'median ratio':>14}{shares_header}{'largest |r-1|':>15}")
    for c in comparisons:
        shares = "".join(f"{c.within(t):>10.4%}" for t in THRESHOLDS)
        print(f"{c.reading.label:<{width}}{c.median_ratio:>14.7f}{shares}{c.largest_deviation:>15.2e}")
    directions = direction_summary(comparisons[0])
    print(
        f"direction of maximum spread, {directions['cells']} surface cells with a slope: largest difference "
        f"{directions['largest_error_with_aspect_deg']:.1e} deg on the {directions['cells_with_aspect']} with an "
        f"aspect, {directions['largest_error_without_aspect_deg']:.1e} deg on the "
        f"{directions['cells_without_aspect']} whose aspect is LANDFIRE's -1, read as 0"
    )
    write_ratio_png(comparisons[0], comparisons[1], layers, args.png)
    print(f"map: {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
