"""Files of one run: GeoTIFFs of arrival time, head spread rate and fireline intensity, the arrival time
as FARSITE's ESRI ASCII grid, the perimeters as GeoJSON, the burned-area curve, a JSON summary, maps and
pictures (see forest/maps.py), all or none.

The GeoTIFFs lie on the landscape's grid and CRS (a scenario without a landscape gets a local grid in
metres, with no CRS).  The spread rate and intensity of each burned cell are those of its head fire when it
ignited, under the weather then in force, as FlamMap and FARSITE report them; they are computed here from
the arrival times, not kept by the models.

`write_outputs` writes into a temporary sibling of the output directory and renames it into place only
once every file is written, so a failure never leaves a half-written output behind.
"""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
import tempfile
from collections.abc import Callable, Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np
from PIL import Image

from firedevs import __version__, units
from firedevs.errors import DataFileError, FiredevsError
from firedevs.fire import surface_fire_grid
from firedevs.forest.perimeters import PERIMETERS_FILE, perimeters, write_perimeters
from firedevs.forest.result import CellPhase, FireResult
from firedevs.forest.scenario import scenario_to_toml
from firedevs.gis import NO_FUEL, GeoReference, LandscapeSource, write_ascii_grid, write_raster

ARRIVAL_TIME_FILE = "arrival_time.tif"
# FARSITE's ArrivalTime.asc: minutes since the start, -9999 where never ignited; a .prj beside it on a CRS.
ARRIVAL_TIME_ASCII_FILE = "arrival_time.asc"
SPREAD_RATE_FILE = "spread_rate.tif"
FIRELINE_INTENSITY_FILE = "fireline_intensity.tif"
BURNED_AREA_FILE = "burned_area.csv"
SUMMARY_FILE = "summary.json"
SCENARIO_FILE = "scenario.toml"
# Where the layers of a landscape built in memory are written, so that scenario.toml can name them.
LANDSCAPE_DIR = "landscape"

# The spec's colours (section 5.1): yellow front, pink, orange, red and light grey burning phases, black
# ash; it does not say how unburned or nonflammable cells look, so a grass green and a blue-grey.
PHASE_COLOURS: Mapping[CellPhase, tuple[int, int, int]] = {
    CellPhase.UNBURNED: (46, 139, 87),
    CellPhase.NONFLAMMABLE: (96, 125, 139),
    CellPhase.BURNING_FRONT: (255, 255, 0),
    CellPhase.BURNING_2: (255, 105, 180),
    CellPhase.BURNING_3: (255, 165, 0),
    CellPhase.BURNING_4: (255, 0, 0),
    CellPhase.BURNING_5: (211, 211, 211),
    CellPhase.ASH: (0, 0, 0),
}
_PALETTE = np.array([PHASE_COLOURS[phase] for phase in CellPhase], dtype=np.uint8)
# Small grids are enlarged by an integer factor (each cell a square of pixels) to about this many pixels.
MIN_MAP_PIXELS = 500
_CSV_CHUNK_ROWS = 100_000
# Cells per call of surface_fire_grid (at most, in blocks of whole rows): its temporaries peak at about
# 730 bytes per cell (tracemalloc, 10^5 cells of four fuel models), so each block takes under 1 GB.
_FIRE_CHUNK_CELLS = 1_000_000


class OutputError(FiredevsError):
    """The output directory cannot be written, or holds files that are not a previous firedevs output."""


def time_label(time_s: float) -> str:
    """A report time as it appears in file names and JSON keys: '300' for 300.0, '12.5' for 12.5."""
    return str(int(time_s)) if float(time_s).is_integer() else repr(float(time_s))


def map_file_name(time_s: float) -> str:
    """The PNG map of the fire at this report time."""
    return f"map_t{time_label(time_s)}.png"


def write_outputs(result: FireResult, out_dir: Path) -> list[Path]:
    """Write the GeoTIFF, CSV, JSON, scenario TOML and PNG maps of `result` into `out_dir`; their paths.

    `out_dir` may be missing, empty, or a previous firedevs output (it holds summary.json), which is then
    replaced; anything else raises an `OutputError` and nothing is written.
    """

    def write_all(staging: Path) -> list[str]:
        names = [writer(result, staging) for writer in _WRITERS]
        names += _write_head_fire(result, staging)
        names += _write_arrival_ascii(result, staging)
        names += _write_perimeters_and_pictures(result, staging)
        return names + _write_maps(result, staging)

    return write_directory(out_dir, write_all)


def write_directory(out_dir: Path, write_all: Callable[[Path], list[str]]) -> list[Path]:
    """Write a whole output directory at once: `write_all(staging)` writes the files (and returns their
    names) into a temporary sibling of `out_dir`, renamed to `out_dir` once they are all written.

    `out_dir` may be missing, empty, or a previous firedevs output (it holds summary.json), which is then
    replaced; anything else raises an `OutputError` and nothing is written.
    """
    shown = Path(out_dir)
    check_output_dir(shown)
    out_dir = output_location(shown)
    created_parents = _make_parents(out_dir.parent)
    staging: Path | None = None
    try:
        staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", suffix=".partial", dir=out_dir.parent))
        # mkdtemp makes it private (0700); the output should get the permissions a mkdir would give it.
        staging.chmod(0o777 & ~_umask())
        names = write_all(staging)
        _move_into_place(staging, out_dir)
    except BaseException as error:
        # BaseException: a Ctrl-C in the middle must not leave a half-written directory either.
        if staging is not None:
            shutil.rmtree(staging, ignore_errors=True)
        for parent in reversed(created_parents):
            _remove_if_empty(parent)
        if isinstance(error, (OSError, DataFileError)):
            raise OutputError(f"cannot write the outputs to {str(shown)!r}: {error}") from error
        raise
    return [shown / name for name in names]


def describe_output(name: str) -> str:
    """One line saying what the output file `name` holds."""
    from firedevs.forest import maps

    if name.startswith("map_t") and name.endswith(".png"):
        return f"the cells' phases at t = {name[len('map_t') : -len('.png')]} s (the spec's colours)"
    return {
        ARRIVAL_TIME_FILE: "arrival time (s), GeoTIFF",
        ARRIVAL_TIME_ASCII_FILE: "arrival time (min), ESRI ASCII grid as FARSITE writes its ArrivalTime.asc",
        Path(ARRIVAL_TIME_ASCII_FILE).with_suffix(".prj").name: f"the CRS of {ARRIVAL_TIME_ASCII_FILE}",
        SPREAD_RATE_FILE: "head fire spread rate at ignition (m/s), GeoTIFF",
        FIRELINE_INTENSITY_FILE: "head fire fireline intensity at ignition (kW/m), GeoTIFF",
        PERIMETERS_FILE: "fire perimeters at the report times and the end, GeoJSON polygons",
        BURNED_AREA_FILE: "burned area (ha) after each arrival, CSV",
        SUMMARY_FILE: "the run's figures, JSON",
        SCENARIO_FILE: "the scenario that ran: firedevs run this file repeats it",
        maps.ARRIVAL_MAP_FILE: "map of the arrival time",
        maps.PERIMETERS_MAP_FILE: "map of the perimeters over the landscape",
        maps.BURNED_AREA_PLOT_FILE: "plot of the burned area over time",
        maps.SPREAD_GIF_FILE: "animation of the spread",
        "report.html": "the run in one self-contained browser page (firedevs view)",
    }[name]


def _umask() -> int:
    mask = os.umask(0)  # the only way to read it is to set it; put it straight back
    os.umask(mask)
    return mask


def output_location(out_dir: Path) -> Path:
    """The absolute path `out_dir` names, as the system resolves it: its parent through the file system
    (a symbolic link followed by ``..`` leads to the link target's parent, as ``cd`` and ``mkdir`` go), its
    last name kept as given, so that the staging sibling, the checks and the rename all act on one place."""
    out_dir = Path(out_dir)
    if out_dir.name in ("", ".."):  # "/" or "x/..": no last name of its own to keep
        return Path(os.path.realpath(out_dir))
    return Path(os.path.realpath(out_dir.parent)) / out_dir.name


def check_output_dir(out_dir: Path) -> None:
    """Raise an `OutputError` unless `write_outputs` may write `out_dir` (missing, empty or a previous output)
    and stage it beside itself: its nearest existing ancestor must be a directory one may write into."""
    # A symbolic link on the way that leads nowhere would only fail once the run is over.
    given = Path(os.path.abspath(out_dir))
    for step in (given, *given.parents):
        if step.is_symlink() and not step.exists():
            raise OutputError(f"cannot write output directory {str(out_dir)!r}: {str(step)!r} is a symbolic "
                              "link that leads nowhere (broken, or a loop)")  # fmt: skip
    location = output_location(out_dir)
    working, real = Path(os.path.realpath(Path.cwd())), Path(os.path.realpath(location))  # no error on a loop
    if location.parent == location or real == working or real in working.parents:
        # It would be renamed aside and replaced while the process stands in it (EBUSY), or be a root.
        raise OutputError(f"output directory {str(out_dir)!r} is the working directory or holds it; choose another --out")
    if location.exists():
        if not location.is_dir():
            raise OutputError(f"output directory {str(out_dir)!r} exists and is not a directory")
        if any(location.iterdir()) and not (location / SUMMARY_FILE).is_file():
            raise OutputError(f"output directory {str(out_dir)!r} is not empty and holds no {SUMMARY_FILE}, so it "
                              "is not a previous firedevs output; choose another --out or empty it")  # fmt: skip
    # The files are staged in a sibling of out_dir, made (with any missing parents) in its nearest existing
    # ancestor.
    ancestor = location
    while not ancestor.exists():
        ancestor = ancestor.parent
    if ancestor == location:
        ancestor = location.parent
    if not ancestor.is_dir():
        raise OutputError(f"cannot write output directory {str(out_dir)!r}: {str(ancestor)!r} is not a directory")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write output directory {str(out_dir)!r}: no permission to create files in "
                          f"{str(ancestor)!r}")  # fmt: skip


def _make_parents(directory: Path) -> list[Path]:
    """Create `directory` and its missing ancestors; those created, outermost first."""
    missing = []
    while not directory.exists():
        missing.append(directory)
        directory = directory.parent
    missing.reverse()
    try:
        for path in missing:
            path.mkdir()
    except OSError as error:
        raise OutputError(f"cannot create directory {str(path)!r}: {error}") from error
    return missing


def _remove_if_empty(directory: Path) -> None:
    try:
        directory.rmdir()
    except OSError:
        pass  # not empty: someone else put something there meanwhile; leave it


def _move_into_place(staging: Path, out_dir: Path) -> None:
    """Rename the complete `staging` directory to `out_dir`, replacing a previous output."""
    if not out_dir.exists():
        os.rename(staging, out_dir)
        return
    # rename(2) cannot replace a non-empty directory: set the old one aside, then drop it once replaced.
    old = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", suffix=".old", dir=out_dir.parent))
    os.rename(out_dir, old / out_dir.name)
    try:
        os.rename(staging, out_dir)
    except BaseException:
        os.rename(old / out_dir.name, out_dir)
        old.rmdir()
        raise
    shutil.rmtree(old, ignore_errors=True)


def georeference(result: FireResult) -> GeoReference:
    """Where the output rasters lie: the landscape's grid and CRS, else a local grid in metres (x east from
    the west edge, y north from the south edge, row 0 north) with no CRS."""
    return result.scenario.georeference()


def _write(result: FireResult, path: Path, array: np.ndarray, description: str, units_name: str) -> None:
    tags = {"scenario": result.scenario.name, "form": result.form.value, "software": f"firedevs {__version__}"}
    write_raster(path, array, georeference(result), description=description, units_name=units_name,
                 nodata=math.nan, tags=tags)  # fmt: skip


def _write_arrival_time(result: FireResult, directory: Path) -> str:
    _write(result, directory / ARRIVAL_TIME_FILE, result.arrival_time_s,
           "time the cell started burning; NaN: never ignited", "s")  # fmt: skip
    return ARRIVAL_TIME_FILE


def head_fire_at_ignition(result: FireResult) -> tuple[np.ndarray, np.ndarray]:
    """The head fire's spread rate (m/s) and Byram's fireline intensity (kW/m) of each burned cell when it
    ignited: from its own fuel, slope and aspect and the weather in force at its arrival time (an entry
    is in force from its time on).  float32 rasters, NaN where the cell never burned."""
    scenario = result.scenario
    landscape = scenario.cell_landscape()
    shape = (scenario.grid.rows, scenario.grid.cols)
    rate = np.full(shape, np.nan, dtype=np.float32)
    intensity = np.full(shape, np.nan, dtype=np.float32)
    weather_times = np.array([entry.time_s for entry in scenario.weather])
    wind_mps = np.array([entry.wind_speed_mps for entry in scenario.weather])
    wind_from_deg = np.array([entry.wind_from_deg for entry in scenario.weather])
    options = scenario.spread_options()
    # By blocks of rows, so that no index array spans the whole grid (8 bytes per burned cell).
    rows_per_block = max(1, _FIRE_CHUNK_CELLS // shape[1])
    for first_row in range(0, shape[0], rows_per_block):
        block_rows, cols = np.nonzero(~np.isnan(result.arrival_time_s[first_row : first_row + rows_per_block]))
        if block_rows.size == 0:
            continue
        cells = (block_rows + first_row, cols)
        fuel = np.asarray(landscape.fuel[cells])
        if np.any(fuel == NO_FUEL):
            raise FiredevsError(f"the run ignited {int(np.count_nonzero(fuel == NO_FUEL))} cells that have no fuel")
        # The weather entry in force at each arrival: the last one at or before it (the first is at time 0).
        entry = np.searchsorted(weather_times, result.arrival_time_s[cells], side="right") - 1
        slope_deg = landscape.slope_deg_at(cells)
        aspect_deg = np.asarray(landscape.aspect_deg[cells], dtype=np.float64)
        # An entry may carry its own moisture (a FARSITE project's conditioned fuels): one call per entry.
        for k in np.unique(entry):
            at = entry == k
            moisture = scenario.weather[k].moisture or scenario.moisture
            fire = surface_fire_grid(fuel[at], moisture, wind_mps[k], wind_from_deg[k], slope_deg[at], aspect_deg[at],
                                     options)  # fmt: skip
            rate[cells[0][at], cells[1][at]] = fire.ros_max_mps
            intensity[cells[0][at], cells[1][at]] = fire.fireline_intensity_kw_m
    return rate, intensity


def _write_head_fire(result: FireResult, directory: Path) -> list[str]:
    rate, intensity = head_fire_at_ignition(result)
    _write(result, directory / SPREAD_RATE_FILE, rate, "head fire spread rate at ignition; NaN: never ignited", "m/s")
    _write(result, directory / FIRELINE_INTENSITY_FILE, intensity,
           "head fire fireline intensity (Byram) at ignition; NaN: never ignited", "kW/m")  # fmt: skip
    return [SPREAD_RATE_FILE, FIRELINE_INTENSITY_FILE]


def _write_arrival_ascii(result: FireResult, directory: Path) -> list[str]:
    minutes = result.arrival_time_s / units.S_PER_MIN
    written = write_ascii_grid(directory / ARRIVAL_TIME_ASCII_FILE, minutes, georeference(result))
    return [path.name for path in written]


def _write_perimeters_and_pictures(result: FireResult, directory: Path) -> list[str]:
    # Imported here: matplotlib takes most of a second to load, which the commands that draw nothing skip.
    from firedevs.forest.maps import write_pictures

    georef = georeference(result)
    found = perimeters(result, georef)  # traced once, for the GeoJSON and the map
    return [write_perimeters(result, directory, georef, found), *write_pictures(result, directory, georef, found)]


def _write_burned_area(result: FireResult, directory: Path) -> str:
    times, areas = result.burned_area_arrays()
    with open(directory / BURNED_AREA_FILE, "w", newline="") as stream:
        csv.writer(stream).writerow(("time_s", "burned_ha"))
        # In chunks, and by repr (the shortest text that reads back exactly): millions of rows on big grids.
        for start in range(0, times.size, _CSV_CHUNK_ROWS):
            rows = zip(times[start : start + _CSV_CHUNK_ROWS].tolist(), areas[start : start + _CSV_CHUNK_ROWS].tolist())
            stream.write("".join(f"{time!r},{area!r}\n" for time, area in rows))
    return BURNED_AREA_FILE


def summary(result: FireResult) -> dict[str, object]:
    """The content of summary.json."""
    grid = result.scenario.grid
    return {
        "scenario": result.scenario.name,
        "form": result.form.value,
        "rows": grid.rows,
        "cols": grid.cols,
        "cell_size_m": grid.cell_size_m,
        "cells": result.scenario.cells,
        "ignited_cells": result.ignited_cells,
        "end_time_s": result.end_time_s,
        "report_times_s": list(result.scenario.report_times_s),
        "burned_ha_at": {time_label(t): result.burned_ha_at(t) for t in result.scenario.report_times_s},
        "maps": {time_label(t): map_file_name(t) for t in sorted(result.snapshots)},
        "rasters": {"arrival_time_s": ARRIVAL_TIME_FILE, "spread_rate_mps": SPREAD_RATE_FILE,
                    "fireline_intensity_kw_m": FIRELINE_INTENSITY_FILE},
        "ascii_grids": {"arrival_time_min": ARRIVAL_TIME_ASCII_FILE},
        "perimeters": PERIMETERS_FILE,
        "pictures": _picture_names(),
        "wall_s": result.wall_s,
        "simulate_s": result.simulate_s,
        "build_s": result.build_s,
        "compile_s": result.compile_s,
        "peak_rss_mib": result.peak_rss_mib,
        "model_bytes": result.model_bytes,
        "bytes_per_cell": result.bytes_per_cell,
        "firedevs_version": __version__,
    }


def _picture_names() -> dict[str, str]:
    from firedevs.forest import maps

    return {"arrival_time": maps.ARRIVAL_MAP_FILE, "perimeters": maps.PERIMETERS_MAP_FILE,
            "burned_area": maps.BURNED_AREA_PLOT_FILE, "spread": maps.SPREAD_GIF_FILE}  # fmt: skip


def _write_summary(result: FireResult, directory: Path) -> str:
    # allow_nan=False: a NaN would make the file unreadable by strict JSON parsers; fail instead.
    text = json.dumps(summary(result), indent=2, allow_nan=False)
    (directory / SUMMARY_FILE).write_text(text + "\n")
    return SUMMARY_FILE


def _write_scenario(result: FireResult, directory: Path) -> str:
    # The run's exact inputs beside its outputs, so it can be repeated: firedevs run DIR/scenario.toml.
    scenario = result.scenario
    landscape = scenario.landscape
    if landscape is not None and landscape.source is None:
        scenario = replace(scenario, landscape=replace(landscape, source=_write_landscape(result, directory)))
    (directory / SCENARIO_FILE).write_text(scenario_to_toml(scenario, relative_to=directory))
    return SCENARIO_FILE


def _write_landscape(result: FireResult, directory: Path) -> LandscapeSource:
    """The layers of a landscape built in memory, as GeoTIFFs in DIR/landscape/ (in their own dtypes)."""
    landscape = result.scenario.landscape
    layers_dir = directory / LANDSCAPE_DIR
    layers_dir.mkdir()
    paths = {name: layers_dir / f"{name}.tif" for name in ("fuel", "slope", "aspect")}
    if landscape.elevation_m is not None:
        paths["elevation"] = layers_dir / "elevation.tif"
    # Unsigned fuel codes cannot hold NO_FUEL, so have no nodata; signed ones mark their NO_FUEL cells so.
    fuel_nodata = NO_FUEL if np.asarray(landscape.fuel).dtype.kind == "i" else None
    layers = {
        "fuel": (landscape.fuel, "fuel model code", "code", fuel_nodata),
        "slope": (landscape.slope, "slope", landscape.slope_units.value, None),
        "aspect": (landscape.aspect_deg, "aspect, the direction the slope faces, clockwise from north", "degrees",
                   None),
        "elevation": (landscape.elevation_m, "elevation", "m", None),
    }  # fmt: skip
    for name, path in paths.items():
        array, description, units_name, nodata = layers[name]
        write_raster(path, np.ascontiguousarray(array), georeference(result), description=description,
                     units_name=units_name, nodata=nodata)  # fmt: skip
    return LandscapeSource(slope_units=landscape.slope_units, **paths)


def map_image(phases: np.ndarray) -> Image.Image:
    """The RGB map of a (rows, cols) array of `CellPhase` codes, each cell a square of pixels."""
    rows, cols = phases.shape
    scale = max(1, math.ceil(MIN_MAP_PIXELS / max(rows, cols)))
    pixels = _PALETTE[phases]
    if scale > 1:
        pixels = np.repeat(np.repeat(pixels, scale, axis=0), scale, axis=1)
    return Image.fromarray(pixels, mode="RGB")


def _write_maps(result: FireResult, directory: Path) -> list[str]:
    names = []
    for time in sorted(result.snapshots):
        name = map_file_name(time)
        map_image(result.snapshots[time]).save(directory / name, format="PNG")
        names.append(name)
    return names


_WRITERS: tuple[Callable[[FireResult, Path], str], ...] = (
    _write_arrival_time,
    _write_burned_area,
    _write_summary,
    _write_scenario,
)


def _seconds_text(time_s: float) -> str:
    """A time in s to 6 significant digits, or more where its integer part has more, so that times late in a
    long fire stay apart (1e8 and 1e8 + 50 s were both '1e+08')."""
    magnitude = int(math.floor(math.log10(abs(time_s)))) if time_s != 0.0 and math.isfinite(time_s) else 0
    return f"{time_s:.{max(6, magnitude + 3)}g}"


def format_table(result: FireResult) -> str:
    """The short report of a run: its grid and neighbourhood, burned area at each report time, end time, cells
    ignited, time, memory."""
    scenario, grid = result.scenario, result.scenario.grid
    lines = [
        f"scenario {scenario.name}, {result.form.value} form: "
        f"{grid.rows} x {grid.cols} cells of {grid.cell_size_m:g} m, {int(scenario.neighbourhood)} neighbours",
        "",
        f"{'time (s)':>12}  {'burned (ha)':>12}",
    ]
    lines += [f"{_seconds_text(t):>12}  {result.burned_ha_at(t):>12.4f}" for t in scenario.report_times_s]
    per_cell = result.bytes_per_cell
    lines += [
        "",
        f"{'end time':<16}{_seconds_text(result.end_time_s)} s",
        f"{'cells ignited':<16}{result.ignited_cells} of {scenario.cells}",
        f"{'wall time':<16}{result.wall_s:.3f} s (build {result.build_s:.3f} s, simulation {result.simulate_s:.3f} s)",
        *([f"{'compilation':<16}{result.compile_s:.3f} s (numba's, or loading it from its disk cache; "
           "not in the wall time)"] if result.compile_s >= 0.001 else []),  # fmt: skip
        f"{'peak memory':<16}{result.peak_rss_mib:.1f} MiB (process peak RSS)",
    ]
    if per_cell is not None:
        lines.append(f"{'model memory':<16}{per_cell:.1f} bytes per cell")
    return "\n".join(lines)
