"""Pictures of one run for people: the arrival-time map, the perimeters over the landscape, the burned
area over time, and an animated GIF of the spread.

Drawn with matplotlib's Agg canvas (no display, no pyplot state), north up, in map coordinates.  A grid
longer than `MAX_PICTURE_CELLS` on a side is drawn in blocks of k x k cells (each block the earliest
arrival of its cells, so a block shows burned when any of its cells burned) and the title says so.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.colors import LightSource, ListedColormap, Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar
from PIL import Image, ImageDraw

from firedevs import units
from firedevs.forest.perimeters import Perimeter
from firedevs.forest.result import FireResult
from firedevs.forest.scenario import BUILTIN_SCENARIOS
from firedevs.errors import InvalidInputError
from firedevs.gis import GeoReference, polygon_rings

ARRIVAL_MAP_FILE = "arrival_time.png"
PERIMETERS_MAP_FILE = "perimeters.png"
BURNED_AREA_PLOT_FILE = "burned_area.png"
SPREAD_GIF_FILE = "spread.gif"

#: Pictures show at most this many cells (or blocks of cells) along a side.
MAX_PICTURE_CELLS = 1000
#: The spread GIF has at most this many frames, evenly spaced from the start to the end of the run.
MAX_GIF_FRAMES = 40
_GIF_FRAME_MS = 120
_GIF_LAST_FRAME_MS = 1500
# GIFs of small grids are enlarged by a whole factor to about this many pixels on the longer side.
_GIF_MIN_PIXELS = 400
_GIF_TITLE_PIXELS = 18
_FIGURE_INCHES = (8.0, 7.0)
_DPI = 100
# The burned-area curve is drawn from at most this many samples (a big fire has millions of arrivals).
_CURVE_SAMPLES = 4000

# The spec's figure of the validation run (fig:forestcellsim260, section 5.2): burned area at four times.
PAPER_260_BURNED_HA: tuple[tuple[float, float], ...] = ((300.0, 0.29), (900.0, 1.17), (1200.0, 4.28), (3184.0, 6.76))

_ARRIVAL_COLOURMAP = matplotlib.colormaps["viridis"]
_UNBURNED_RGB = (0.93, 0.93, 0.93)
_NONFLAMMABLE_RGB = (0.55, 0.6, 0.65)
_PERIMETER_COLOURMAP = matplotlib.colormaps["autumn_r"]
# Hillshade light: from the north-west, 45 degrees up (the usual cartographic convention, and GDAL's default).
_LIGHT_AZIMUTH_DEG = 315.0
_LIGHT_ALTITUDE_DEG = 45.0
_MAX_FUEL_LEGEND = 12


@dataclass(frozen=True)
class PictureGrid:
    """What a picture draws of the grid: the blocks of `block` x `block` cells, and where they lie."""

    block: int
    arrival_s: np.ndarray  # earliest arrival of each block, NaN where none of its cells burned
    # The landscape as drawn: that of each block's north-west cell.
    fuel: np.ndarray  # fuel codes
    nonflammable: np.ndarray  # bool
    elevation_m: np.ndarray | None
    extent: tuple[float, float, float, float]  # left, right, bottom, top in map units, of the blocks
    bounds: tuple[float, float, float, float]  # the grid's own (the last blocks may overhang it)
    map_units_per_m: float

    @property
    def note(self) -> str:
        return "" if self.block == 1 else f" (drawn in blocks of {self.block} x {self.block} cells)"


def block_size(rows: int, cols: int) -> int:
    """The side, in cells, of the blocks a picture of a rows x cols grid is drawn in."""
    return max(1, math.ceil(max(rows, cols) / MAX_PICTURE_CELLS))


def earliest_by_block(values: np.ndarray, block: int) -> np.ndarray:
    """The least value of each `block` x `block` block of `values` (NaN ignored; NaN where a block has
    none).  Blocks on the south and east edges may be partial.  By bands of rows: no copy of the grid."""
    rows, cols = values.shape
    out_rows, out_cols = -(-rows // block), -(-cols // block)
    out = np.empty((out_rows, out_cols))
    padded_cols = out_cols * block
    for band in range(out_rows):
        rows_of_band = values[band * block : (band + 1) * block]
        strip = np.full((rows_of_band.shape[0], padded_cols), np.nan)
        strip[:, :cols] = rows_of_band
        # fmin ignores NaN unless both are NaN.
        out[band] = np.fmin.reduce(strip.reshape(strip.shape[0], out_cols, block), axis=(0, 2))
    return out


def picture_grid(result: FireResult, georef: GeoReference) -> PictureGrid:
    """The blocks the pictures of `result` show (one cell each unless the grid is large)."""
    rows, cols = result.arrival_time_s.shape
    a, b, c, d, e, f = georef.transform
    if b != 0.0 or d != 0.0 or e >= 0.0:
        raise InvalidInputError(f"pictures: the grid must be north-up, got transform {georef.transform}")
    block = block_size(rows, cols)
    landscape = result.scenario.cell_landscape()
    # Sampled before anything is computed on it: a uniform landscape is a broadcast view of no memory.
    every = (slice(None, None, block), slice(None, None, block))
    elevation = None if landscape.elevation_m is None else landscape.elevation_m[every]
    sampled = replace(landscape, fuel=landscape.fuel[every], slope=landscape.slope[every],
                      aspect_deg=landscape.aspect_deg[every], elevation_m=elevation)  # fmt: skip
    extent = (c, c + a * block * sampled.cols, f + e * block * sampled.rows, f)
    bounds = (c, c + a * cols, f + e * rows, f)
    return PictureGrid(
        block=block, arrival_s=earliest_by_block(result.arrival_time_s, block), fuel=np.asarray(sampled.fuel),
        nonflammable=np.asarray(sampled.nonflammable()),
        elevation_m=None if elevation is None else np.asarray(elevation, dtype=np.float64),
        extent=extent, bounds=bounds, map_units_per_m=a / result.scenario.grid.cell_size_m,
    )  # fmt: skip


def time_text(time_s: float) -> str:
    """A time for titles and legends: seconds under an hour, else hours and minutes."""
    if time_s < units.S_PER_H:
        return f"{time_s:.4g} s"
    hours, minutes = divmod(round(time_s / units.S_PER_MIN), 60)  # to the minute, so 6 h 59.9 min is 7 h
    return f"{hours} h {minutes:02d} min" if minutes else f"{hours} h"


def _nice_length_m(span_m: float) -> float:
    """A round length (1, 2 or 5 times a power of ten) near a fifth of `span_m`."""
    target = span_m / 5.0
    power = 10.0 ** math.floor(math.log10(target))
    return max(step * power for step in (1.0, 2.0, 5.0) if step * power <= target)


def _decorate(axes: object, grid: PictureGrid, georef: GeoReference) -> None:
    """Scale bar, north arrow, axis labels and the grid's bounds."""
    left, right, bottom, top = grid.bounds
    axes.set_xlim(left, right)
    axes.set_ylim(bottom, top)
    axes.set_aspect("equal")
    length_m = _nice_length_m((right - left) / grid.map_units_per_m)
    label = f"{length_m / 1000:g} km" if length_m >= 1000 else f"{length_m:g} m"
    axes.add_artist(AnchoredSizeBar(axes.transData, length_m * grid.map_units_per_m, label, loc="lower left",
                                    pad=0.5, borderpad=0.5, sep=4, frameon=True, size_vertical=0))  # fmt: skip
    axes.annotate("N", xy=(0.93, 0.95), xytext=(0.93, 0.82), xycoords="axes fraction", ha="center", va="center",
                  fontsize=13, fontweight="bold",
                  arrowprops={"facecolor": "black", "width": 4, "headwidth": 12, "headlength": 10})  # fmt: skip
    if georef.crs_wkt is None:
        axes.set_xlabel("x (m east of the grid's west edge)")
        axes.set_ylabel("y (m north of the grid's south edge)")
    else:
        unit = "m" if math.isclose(grid.map_units_per_m, 1.0) else "map units"
        axes.set_xlabel(f"easting ({unit})")
        axes.set_ylabel(f"northing ({unit})")


def _figure() -> Figure:
    figure = Figure(figsize=_FIGURE_INCHES, dpi=_DPI, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def save_figure(figure: Figure, path: Path) -> None:
    """Save as PNG at the figure's own size (no tight cropping, so data coordinates map to known pixels)."""
    figure.savefig(path, format="png", dpi=figure.dpi)


def arrival_time_figure(result: FireResult, georef: GeoReference, grid: PictureGrid) -> Figure:
    """The arrival time (minutes since the start) as a colour map with its colour bar; unburned cells
    light grey, nonflammable ones blue-grey."""
    figure = _figure()
    axes = figure.add_subplot()
    minutes = grid.arrival_s / units.S_PER_MIN
    colours = _ARRIVAL_COLOURMAP.with_extremes(bad=_UNBURNED_RGB)
    burned = minutes[~np.isnan(minutes)]
    norm = Normalize(0.0, float(burned.max()) if burned.size and burned.max() > 0 else 1.0)
    image = axes.imshow(np.ma.masked_invalid(minutes), cmap=colours, norm=norm, extent=grid.extent,
                        origin="upper", interpolation="nearest")  # fmt: skip
    overlay = np.zeros((*grid.nonflammable.shape, 4))
    overlay[grid.nonflammable] = (*_NONFLAMMABLE_RGB, 1.0)
    axes.imshow(overlay, extent=grid.extent, origin="upper", interpolation="nearest")
    figure.colorbar(image, ax=axes, label="arrival time (minutes since the start)", shrink=0.8)
    _decorate(axes, grid, georef)
    axes.set_title(f"{result.scenario.name}: arrival time, run of {time_text(result.end_time_s)}{grid.note}")
    return figure


def _fuel_background(result: FireResult, grid: PictureGrid) -> tuple[np.ndarray, list[Patch]]:
    """RGB of the landscape under the perimeters: a hillshade of the elevation when it has relief, else a
    pale colour per fuel model (a flat hillshade would show nothing); and the legend entries."""
    elevation = grid.elevation_m
    if elevation is not None and np.ptp(elevation) > 0:
        side_m = result.scenario.grid.cell_size_m * grid.block
        shade = LightSource(azdeg=_LIGHT_AZIMUTH_DEG, altdeg=_LIGHT_ALTITUDE_DEG).hillshade(
            elevation, vert_exag=1.0, dx=side_m, dy=side_m)  # fmt: skip
        rgb = np.repeat(shade[..., None], 3, axis=2) * 0.6 + 0.35  # pale, so the perimeters stand out
        rgb[grid.nonflammable] = _NONFLAMMABLE_RGB
        return rgb, [Patch(color=_NONFLAMMABLE_RGB, label="nonflammable")] if grid.nonflammable.any() else []
    codes, index = np.unique(grid.fuel, return_inverse=True)
    index = index.reshape(grid.fuel.shape)
    flammable_codes = np.unique(index[~grid.nonflammable])  # a code's cells are all flammable or all not
    qualitative = matplotlib.colormaps["Pastel2"].colors
    palette = np.array([qualitative[k % len(qualitative)] for k in range(codes.size)])
    rgb = palette[index]
    rgb[grid.nonflammable] = _NONFLAMMABLE_RGB
    legend = [Patch(color=palette[k], label=f"fuel {codes[k]}") for k in flammable_codes.tolist()]
    if grid.nonflammable.any():
        legend.append(Patch(color=_NONFLAMMABLE_RGB, label="nonflammable"))
    return rgb, legend[:_MAX_FUEL_LEGEND]


def perimeters_figure(
    result: FireResult, georef: GeoReference, grid: PictureGrid, found: Sequence[Perimeter]
) -> Figure:
    """The perimeters over the landscape (hillshade or fuel colours), one colour per time."""
    figure = _figure()
    axes = figure.add_subplot()
    background, legend = _fuel_background(result, grid)
    axes.imshow(background, extent=grid.extent, origin="upper", interpolation="nearest")
    colours = _PERIMETER_COLOURMAP(np.linspace(0.25, 1.0, max(1, len(found))))
    for colour, perimeter in zip(colours, found, strict=True):
        rings = polygon_rings(perimeter.geometry)
        end = " (end)" if perimeter.final else ""
        label = f"{time_text(perimeter.time_s)}{end}: {perimeter.burned_ha:.3g} ha"
        axes.add_collection(LineCollection(rings, colors=[colour], linewidths=1.6, label=label))
    handles, _ = axes.get_legend_handles_labels()
    axes.legend(handles=handles + legend, loc="upper left", fontsize=8, framealpha=0.85)
    _decorate(axes, grid, georef)
    times = ", ".join(time_text(p.time_s) for p in found)
    axes.set_title(f"{result.scenario.name}: fire perimeters at {times}{grid.note}", wrap=True)
    return figure


def burned_area_figure(result: FireResult) -> Figure:
    """Burned area (ha) against time (minutes), with the report times marked, and the paper's four
    figures overlaid for its own scenario `paper-260`."""
    figure = Figure(figsize=(8.0, 5.0), dpi=_DPI, layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    times, areas = result.burned_area_arrays()
    # To the end of the run or the last report time, whichever is later: the curve meets every report point.
    end = max(result.end_time_s, float(times[-1]) if times.size else 0.0)
    samples = np.union1d(np.linspace(0.0, end, _CURVE_SAMPLES), times[np.isin(times, result.scenario.report_times_s)])
    # The area after the last change at or before each sample: the curve is a staircase.
    at = np.searchsorted(times, samples, side="right") - 1
    sampled = np.where(at >= 0, areas[np.maximum(at, 0)] if areas.size else 0.0, 0.0)
    axes.step(samples / units.S_PER_MIN, sampled, where="post", color="tab:red",
              label=f"firedevs ({result.form.value} form)")  # fmt: skip
    report = np.asarray(result.scenario.report_times_s)
    if report.size:
        axes.plot(report / units.S_PER_MIN, [result.burned_ha_at(t) for t in report], "o", color="tab:red",
                  label="at the report times")  # fmt: skip
    if result.scenario == BUILTIN_SCENARIOS["paper-260"]:
        paper_t, paper_ha = zip(*PAPER_260_BURNED_HA, strict=True)
        axes.plot(np.array(paper_t) / units.S_PER_MIN, paper_ha, "s", color="black", markerfacecolor="none",
                  markersize=9, label="the paper (its 260 x 260 run, section 5.2)")  # fmt: skip
    axes.set_xlabel("time since the start (min)")
    axes.set_ylabel("burned area (ha)")
    axes.set_xlim(left=0.0)
    axes.set_ylim(bottom=0.0)
    axes.grid(alpha=0.3)
    axes.legend(loc="lower right")
    axes.set_title(f"{result.scenario.name}: burned area over time")
    return figure


def gif_frame_times(end_time_s: float) -> np.ndarray:
    """The times (s) of the GIF's frames: evenly spaced from the start to the end, at most MAX_GIF_FRAMES."""
    if end_time_s <= 0.0:
        return np.zeros(1)
    return np.linspace(0.0, end_time_s, MAX_GIF_FRAMES)


# The GIF's palette: the arrival colours in _GIF_LEVELS steps, then the background, nonflammable, paper, ink.
_GIF_LEVELS = 252
_GIF_UNBURNED, _GIF_NONFLAMMABLE, _GIF_PAPER, _GIF_INK = range(_GIF_LEVELS, _GIF_LEVELS + 4)
_GIF_PALETTE = np.concatenate((
    _ARRIVAL_COLOURMAP(np.linspace(0.0, 1.0, _GIF_LEVELS))[:, :3],
    np.array([_UNBURNED_RGB, _NONFLAMMABLE_RGB, (1.0, 1.0, 1.0), (0.0, 0.0, 0.0)]),
)) * 255  # fmt: skip


def spread_frames(result: FireResult, grid: PictureGrid) -> list[Image.Image]:
    """The GIF's frames, palette images: each burned cell in its arrival time's colour (the arrival map's
    scale, in 252 steps), unburned cells light grey, nonflammable ones blue-grey, the time written above."""
    arrival = grid.arrival_s
    burned = arrival[~np.isnan(arrival)]
    top = float(burned.max()) if burned.size and burned.max() > 0 else 1.0
    level = np.clip(np.nan_to_num(arrival / top) * (_GIF_LEVELS - 1), 0, _GIF_LEVELS - 1).round().astype(np.uint8)
    background = np.where(grid.nonflammable, _GIF_NONFLAMMABLE, _GIF_UNBURNED).astype(np.uint8)
    scale = max(1, math.ceil(_GIF_MIN_PIXELS / max(arrival.shape)))
    palette = _GIF_PALETTE.round().astype(np.uint8).ravel().tolist()
    frames = []
    for time_s in gif_frame_times(result.end_time_s):
        pixels = np.where(arrival <= time_s, level, background)
        if scale > 1:
            pixels = np.repeat(np.repeat(pixels, scale, axis=0), scale, axis=1)
        canvas = np.full((pixels.shape[0] + _GIF_TITLE_PIXELS, pixels.shape[1]), _GIF_PAPER, dtype=np.uint8)
        canvas[_GIF_TITLE_PIXELS:] = pixels
        frame = Image.fromarray(canvas, mode="P")
        frame.putpalette(palette)
        ImageDraw.Draw(frame).text((4, 3), f"{result.scenario.name}  t = {time_text(float(time_s))}{grid.note}",
                                   fill=_GIF_INK)  # fmt: skip
        frames.append(frame)
    return frames


def write_spread_gif(frames: list[Image.Image], path: Path) -> None:
    """An animated GIF of `frames`, looping, the last frame held longer."""
    durations = [_GIF_FRAME_MS] * (len(frames) - 1) + [_GIF_LAST_FRAME_MS]
    frames[0].save(path, format="GIF", save_all=True, append_images=frames[1:], duration=durations, loop=0)


def write_pictures(result: FireResult, directory: Path, georef: GeoReference, found: Sequence[Perimeter]) -> list[str]:
    """Write the arrival map, the perimeters map, the burned-area plot (PNG) and the spread GIF; their names."""
    grid = picture_grid(result, georef)
    figures = (
        (ARRIVAL_MAP_FILE, arrival_time_figure(result, georef, grid)),
        (PERIMETERS_MAP_FILE, perimeters_figure(result, georef, grid, found)),
        (BURNED_AREA_PLOT_FILE, burned_area_figure(result)),
    )
    for name, figure in figures:
        save_figure(figure, directory / name)
    write_spread_gif(spread_frames(result, grid), directory / SPREAD_GIF_FILE)
    return [name for name, _ in figures] + [SPREAD_GIF_FILE]
