"""Wildfire scenarios: the landscape, weather stream, ignitions and run settings of one simulation.

A `Scenario` checks itself on construction, so one built in Python is as safe as one loaded from TOML by
`load_scenario`.  Every failure is a `ScenarioError` naming the key at fault in the file's terms
("[grid] rows", "[[ignition]] 2: row"), entries of an array of tables counted from 1 in file order.
See docs/scenarios.md for the file format.
"""

from __future__ import annotations

import enum
import json
import math
import numbers
import os
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from firedevs.errors import DataFileError, ScenarioError
from firedevs.fire import (
    DeadMoistureModel,
    FireInputError,
    FuelMoisture,
    HerbaceousTransfer,
    Neighbourhood,
    SpreadOptions,
    WindHeight,
    WindLimit,
    get_fuel_model,
)
from firedevs.fire.spread import MAX_LENGTH_TO_BREADTH
from firedevs.forest._toml import check_keys, choice, describe, fail, file_path, neighbourhood_at, reason
from firedevs.gis import MAX_CELLS, NO_FUEL, GeoReference, Landscape, LandscapeSource, SlopeUnits, read_landscape, read_raster


class Form(enum.Enum):
    """The two forms of the same fire model (spec sections 4.3.1 and 4.3.3)."""

    ATOMIC = "atomic"  # ForestCellSpace as one atomic model, obtained by closure under coupling
    COUPLED = "coupled"  # one ForestCell atomic model per cell, coupled to its Moore neighbours


@dataclass(frozen=True)
class Grid:
    """The cell space: row 0 is the north edge, column 0 the west edge; square cells of side `cell_size_m`."""

    rows: int
    cols: int
    cell_size_m: float


@dataclass(frozen=True)
class Terrain:
    """Uniform terrain: slope in degrees [0, 90); aspect, the direction the slope faces, degrees from north."""

    slope_deg: float
    aspect_deg: float


@dataclass(frozen=True)
class WeatherEntry:
    """Wind from `time_s` on, at the scenario's `wind_height`: speed in m/s, the direction it blows FROM
    in degrees from north; `moisture`, when given, the fuel moistures burnt from `time_s` on in place of
    the scenario's (a FARSITE project's conditioned dead moistures), else the scenario's `moisture`."""

    time_s: float
    wind_speed_mps: float
    wind_from_deg: float
    moisture: FuelMoisture | None = None


@dataclass(frozen=True)
class Ignition:
    """The igniter lights the cell (row, col) at `time_s`."""

    row: int
    col: int
    time_s: float


class Distribution(enum.Enum):
    """How an ensemble draws an offset of zero mean for an input, `spread` in the input's unit."""

    NORMAL = "normal"  # spread: the standard deviation
    UNIFORM = "uniform"  # spread: the half-width, offsets uniform in [-spread, spread)


@dataclass(frozen=True)
class InputSpread:
    """The offset an ensemble adds to one input in each run: drawn from `distribution`, of size `spread`."""

    distribution: Distribution
    spread: float


class IgnitionArea(enum.Enum):
    """Where an ensemble's random ignitions fall; cells drawn uniformly, or weighted by a raster."""

    POLYGON = "polygon"  # vertices in map coordinates (x, y): the cells whose centres are inside
    POLYGON_CELLS = "polygon_cells"  # vertices in grid coordinates (row, col), cell (r, c) spanning [r, r+1) x [c, c+1)
    RECTANGLE = "rectangle"  # (row_min, row_max, col_min, col_max), inclusive
    RASTER = "raster"  # a GeoTIFF of weights on the grid: a cell is drawn with probability proportional to it


@dataclass(frozen=True)
class RandomIgnition:
    """`count` distinct cells ignited at time 0 in each run, drawn from `area` (which replace the scenario's
    ignitions).  `cells` and `weights` are filled by the scenario's checks: the flammable candidate cells,
    (n, 2) int64 (row, col) sorted, and their probabilities (None: all equal)."""

    area: IgnitionArea
    vertices: tuple[tuple[float, float], ...] = ()
    rectangle: tuple[int, int, int, int] | None = None
    raster: Path | None = None
    count: int = 1
    cells: np.ndarray | None = field(default=None, init=False, compare=False, repr=False)
    weights: np.ndarray | None = field(default=None, init=False, compare=False, repr=False)


@dataclass(frozen=True)
class EnsembleInputs:
    """What an ensemble draws in each run (the scenario's `[ensemble]`); None leaves that input as it is.

    The wind speed offset (m/s) is added to every weather entry's speed (clipped at 0), the wind direction
    offset (degrees) to every entry's direction, the dead-moisture offset (fraction) to the 1-h, 10-h and
    100-h moistures (clipped to [0, 3]); one draw of each per run, for the whole weather stream.
    """

    wind_speed_mps: InputSpread | None = None
    wind_from_deg: InputSpread | None = None
    dead_moisture: InputSpread | None = None
    ignition: RandomIgnition | None = None


#: The spread drawn for a scenario without [ensemble] (docs/ensemble.md): a normal wind speed error of
#: 0.5 m/s and direction error of 15 degrees, the order of a forecast's wind error at a few hours' lead.
DEFAULT_ENSEMBLE = EnsembleInputs(
    wind_speed_mps=InputSpread(Distribution.NORMAL, 0.5),
    wind_from_deg=InputSpread(Distribution.NORMAL, 15.0),
)


# A scenario name becomes part of a directory name (firedevs-out/<name>-<form>), so it must be a safe one.
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,63}")
_MOISTURE_KEYS = ("dead_1h", "dead_10h", "dead_100h", "live_herb", "live_woody")
_FULL_TURN_DEG = 360.0
_MAX_SLOPE_DEG = 90.0
# Bounds that keep a scenario physical and its arithmetic finite: a cell of 1,000 km is no
# landscape; at most firedevs.gis.MAX_CELLS cells; the strongest surface wind on record is a
# 113 m/s gust (WMO, Barrow Island 1996), so 150 m/s is beyond any weather.
_MAX_CELL_SIZE_M = 1.0e6
MAX_WIND_MPS = 150.0
# A cell smaller than a millimetre is finer than the fuel particles Rothermel's fuel bed averages over
# (a 1-h particle of 3,500 1/ft is 0.35 mm thick), and its areas in hectares underflow towards 0.
_MIN_CELL_SIZE_M = 1.0e-3
# No fire lasts 300 years (10^10 s); the outputs write times in minutes to thousandths (gis/_ascii.py),
# which float64 holds exactly up to about 10^12 minutes.
MAX_TIME_S = 1.0e10
# Each report time is a PNG map and a snapshot in memory: more than a year of hourly maps is no report.
_MAX_REPORT_TIMES = 10_000


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """One wildfire simulation: a landscape, uniform moisture, a wind stream and the igniter's list.

    The landscape is either uniform (`grid`, `fuel_model` and `terrain`) or per cell (`landscape`, whose
    layers give the grid; then `fuel_model` and `terrain` stay None and `grid`, if given, must match it).
    Two scenarios whose landscapes were read from the same files compare equal; a landscape built in
    memory is equal only to itself.

    The weather's wind speeds are midflame winds, or 20-ft or 10-m winds when `wind_height` says so, turned
    into midflame winds by the fire package (`firedevs.fire.midflame_wind_mps`: a 10-m wind over 1.15, then
    `wind_adjustment_factor`, None meaning Albini and Baughman's factor for unsheltered fuel of the depth).
    """

    name: str
    grid: Grid | None = None
    fuel_model: int | None = None
    moisture: FuelMoisture
    terrain: Terrain | None = None
    weather: tuple[WeatherEntry, ...]
    ignitions: tuple[Ignition, ...]
    nonflammable: tuple[tuple[int, int], ...] = ()
    until_s: float | None = None
    report_times_s: tuple[float, ...] = ()
    length_to_breadth: float | None = None
    #: Per-cell layers; None means the uniform fuel and terrain above on `grid`.
    landscape: Landscape | None = field(default=None, compare=False)
    wind_height: WindHeight = WindHeight.MIDFLAME
    wind_adjustment_factor: float | None = None
    wind_limit: WindLimit = WindLimit.ROTHERMEL_1972
    herbaceous_transfer: HerbaceousTransfer = HerbaceousTransfer.SCOTT_BURGAN_2005
    #: The cells a burning cell spreads to: the spec's Moore 8, or 16 or 24 (`firedevs.fire.Neighbourhood`).
    neighbourhood: Neighbourhood = Neighbourhood.MOORE_8
    #: What `firedevs ensemble` draws in each run; None: its DEFAULT_ENSEMBLE.
    ensemble: EnsembleInputs | None = None
    # What equality compares of the landscape: the files it was read from, else the value itself (identity).
    _landscape_key: object = field(init=False, repr=False)

    def __post_init__(self) -> None:
        # Normalise as well as check: ints and floats of the right Python type, tuples, angles in [0, 360),
        # nonflammable cells sorted and unique, so that equal scenarios compare equal.
        if not isinstance(self.name, str) or not _NAME.fullmatch(self.name):
            fail("name", f"must be 1 to 64 letters, digits, '.', '_' or '-', not starting with '.', '_' "
                         f"or '-', got {describe(self.name)}")  # fmt: skip
        if self.landscape is None:
            grid = _grid(self.grid)
            _set(self, "fuel_model", _fuel(self.fuel_model))
            _set(self, "terrain", _terrain(self.terrain))
        else:
            grid = _landscape_grid(self.landscape, self.grid, self.fuel_model, self.terrain)
        landscape = self.landscape
        key = landscape.source if landscape is not None and landscape.source is not None else landscape
        _set(self, "_landscape_key", key)
        _set(self, "grid", grid)
        _set(self, "moisture", _moisture(self.moisture))
        _set(self, "weather", _weather(self.weather))
        nonflammable = _cells(self.nonflammable, grid)
        _set(self, "nonflammable", nonflammable)
        _set(self, "ignitions", _ignitions(self.ignitions, grid, frozenset(nonflammable), self.landscape))
        until = None if self.until_s is None else _real("[run] until_s", self.until_s, above=0.0, below=MAX_TIME_S)
        _set(self, "until_s", until)
        _set(self, "report_times_s", _report_times(self.report_times_s, until))
        if self.length_to_breadth is not None:
            lw = _real("[run] length_to_breadth", self.length_to_breadth, low=1.0)
            if lw > MAX_LENGTH_TO_BREADTH:
                fail("[run] length_to_breadth", f"must be at most {MAX_LENGTH_TO_BREADTH:g} (an ellipse that long is a "
                                                f"line already), got {lw:g}")  # fmt: skip
            _set(self, "length_to_breadth", lw)
        _check_spread_options(self)
        _set(self, "neighbourhood", neighbourhood_at("[run] neighbourhood", self.neighbourhood))
        if self.ensemble is not None:
            _check_ensemble(self)

    def georeference(self) -> GeoReference:
        """Where the grid lies on the map: the landscape's grid and CRS, else a local grid in metres (x east
        from the west edge, y north from the south edge, row 0 north) with no CRS."""
        landscape = self.landscape
        if landscape is not None and landscape.georef is not None:
            return landscape.georef
        return GeoReference.local(self.grid.rows, self.grid.cell_size_m)

    def spread_options(self) -> SpreadOptions:
        """The fire package's options for this scenario: wind height and adjustment, wind limit, herbaceous
        transfer and length-to-breadth override."""
        return SpreadOptions(
            wind_height=self.wind_height,
            wind_adjustment_factor=self.wind_adjustment_factor,
            wind_limit=self.wind_limit,
            length_to_breadth=self.length_to_breadth,
            herbaceous_transfer=self.herbaceous_transfer,
        )

    def cell_landscape(self) -> Landscape:
        """The per-cell layers the models run on: the scenario's landscape, or its uniform fuel and
        terrain (broadcast, no memory per cell) with the `nonflammable` cells given no fuel."""
        landscape = self.landscape
        if landscape is None:
            grid, terrain = self.grid, self.terrain
            landscape = Landscape.uniform(grid.rows, grid.cols, grid.cell_size_m, self.fuel_model,
                                          terrain.slope_deg, terrain.aspect_deg)  # fmt: skip
        if not self.nonflammable:
            return landscape
        fuel = np.array(landscape.fuel, dtype=np.result_type(landscape.fuel.dtype, np.int16))
        rows, cols = zip(*self.nonflammable)
        fuel[list(rows), list(cols)] = NO_FUEL
        return replace(landscape, fuel=fuel)

    def unlit_ignitions(self, until_s: float | None = None) -> list[str]:
        """One line for each ignition after `until_s` (default: the scenario's), which the run ends before
        lighting: allowed (a scenario may be cut short), but worth a warning."""
        end = self.until_s if until_s is None else until_s
        if end is None:
            return []
        return [f"[[ignition]] {number} at {ignition.time_s:g} s is after the end of the run ({end:g} s): it is "
                "never lit" for number, ignition in enumerate(self.ignitions, start=1) if ignition.time_s > end]

    @property
    def cells(self) -> int:
        """Number of cells of the grid."""
        return self.grid.rows * self.grid.cols


def _set(scenario: Scenario, name: str, value: object) -> None:
    object.__setattr__(scenario, name, value)  # the dataclass is frozen; this is its own normalisation


def _integer(where: str, value: object, *, low: int | None = None) -> int:
    # bool is an int subclass in Python, but `rows = true` is a mistake, not 1.
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        fail(where, f"must be an integer, got {describe(value)}")
    number = int(value)
    if low is not None and number < low:
        fail(where, f"must be an integer >= {low}, got {number}")
    return number


def _real(
    where: str, value: object, *, low: float | None = None, above: float | None = None, below: float | None = None
) -> float:
    """A finite float in [low, ...), (above, ...) and (..., below) as given; -0.0 is read as 0.0, so that
    a time of -0.0 is reported as 0.0 by every form (the atomic form's slots keep -0.0 for a claim)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        fail(where, f"must be a number, got {describe(value)}")
    number = float(value)
    if not math.isfinite(number):
        fail(where, f"must be a finite number, got {number}")
    if low is not None and number < low:
        fail(where, f"must be >= {low:g}, got {number:g}")
    if above is not None and number <= above:
        fail(where, f"must be > {above:g}, got {number:g}")
    if below is not None and number >= below:
        fail(where, f"must be < {below:g}, got {number:g}")
    return number + 0.0


def _angle(where: str, value: object) -> float:
    """A direction in degrees, normalised to [0, 360)."""
    turned = _real(where, value) % _FULL_TURN_DEG
    # A tiny negative angle rounds to exactly 360 under %; -0.0 + 0.0 is 0.0.
    return 0.0 if turned == _FULL_TURN_DEG else turned + 0.0


def _grid(grid: object) -> Grid:
    if not isinstance(grid, Grid):
        fail("[grid]", f"must be a Grid, got {describe(grid)}")
    checked = Grid(
        rows=_integer("[grid] rows", grid.rows, low=1),
        cols=_integer("[grid] cols", grid.cols, low=1),
        cell_size_m=_real("[grid] cell_size_m", grid.cell_size_m, above=0.0, below=_MAX_CELL_SIZE_M),
    )
    if checked.cell_size_m < _MIN_CELL_SIZE_M:
        fail("[grid] cell_size_m", f"must be at least {_MIN_CELL_SIZE_M:g} m (a millimetre), got {checked.cell_size_m:g}")
    if checked.rows * checked.cols > MAX_CELLS:
        fail("[grid]", f"rows x cols must be at most {MAX_CELLS:,} cells, got {checked.rows * checked.cols:,}")
    return checked


def _landscape_grid(landscape: object, grid: object, fuel_model: object, terrain: object) -> Grid:
    """The grid of a per-cell landscape; a uniform fuel or terrain beside it would be ignored, so it is refused."""
    if not isinstance(landscape, Landscape):
        fail("[landscape]", f"must be a Landscape, got {describe(landscape)}")
    if fuel_model is not None:
        fail("[fuel]", "a scenario with a [landscape] takes its fuel from the landscape's fuel layer")
    if terrain is not None:
        fail("[terrain]", "a scenario with a [landscape] takes its slope and aspect from the landscape's layers")
    derived = _grid(Grid(landscape.rows, landscape.cols, landscape.cell_size_m))
    if grid is not None and grid != derived:
        fail("[grid]", f"a scenario with a [landscape] takes its grid from the landscape's rasters "
                       f"({derived}), got {describe(grid)}")  # fmt: skip
    return derived


def _check_spread_options(scenario: Scenario) -> None:
    for key, kind in (("wind_height", WindHeight), ("wind_limit", WindLimit),
                      ("herbaceous_transfer", HerbaceousTransfer)):  # fmt: skip
        if not isinstance(getattr(scenario, key), kind):
            fail(f"[spread] {key}", f"must be a {kind.__name__}, got {describe(getattr(scenario, key))}")
    factor = scenario.wind_adjustment_factor
    if factor is not None:
        _set(scenario, "wind_adjustment_factor", _real("[spread] wind_adjustment_factor", factor))
    try:  # the fire package's check, the one `firedevs rothermel --waf` meets too
        SpreadOptions(wind_height=scenario.wind_height, wind_adjustment_factor=scenario.wind_adjustment_factor)
    except FireInputError as error:
        hint = " (set [spread] wind_height)" if scenario.wind_height is WindHeight.MIDFLAME else ""
        fail(f"[spread] {error.argument}", reason(error) + hint)


def _fuel(code: object) -> int:
    number = _integer("[fuel] model", code)
    try:
        get_fuel_model(number)
    except FireInputError as error:
        fail("[fuel] model", reason(error))
    return number


def _moisture(moisture: object, where: str = "[moisture]") -> FuelMoisture:
    if not isinstance(moisture, FuelMoisture):
        fail(where, f"must be a FuelMoisture, got {describe(moisture)}")
    for key in _MOISTURE_KEYS:
        # FuelMoisture also takes rasters; a scenario's landscape is uniform (rasters come with the GIS layer).
        if not isinstance(getattr(moisture, key), float):
            fail(f"{where} {key}", f"must be one number, got {describe(getattr(moisture, key))}")
    return moisture


def _terrain(terrain: object) -> Terrain:
    if not isinstance(terrain, Terrain):
        fail("[terrain]", f"must be a Terrain, got {describe(terrain)}")
    return Terrain(
        slope_deg=_real("[terrain] slope_deg", terrain.slope_deg, low=0.0, below=_MAX_SLOPE_DEG),
        aspect_deg=_angle("[terrain] aspect_deg", terrain.aspect_deg),
    )


def _entries(where: str, entries: object, kind: type) -> tuple[Any, ...]:
    if isinstance(entries, (str, bytes, Mapping)) or not hasattr(entries, "__iter__"):
        fail(where, f"must be a sequence of {kind.__name__}, got {describe(entries)}")
    items = tuple(entries)
    for number, item in enumerate(items, start=1):
        if not isinstance(item, kind):
            fail(f"{where} {number}", f"must be a {kind.__name__}, got {describe(item)}")
    return items


def _weather(entries: object) -> tuple[WeatherEntry, ...]:
    stream = []
    for number, entry in enumerate(_entries("[[weather]]", entries, WeatherEntry), start=1):
        where = f"[[weather]] {number}"
        time = _real(f"{where}: time_s", entry.time_s, low=0.0, below=MAX_TIME_S)
        if number == 1 and time != 0.0:
            fail(f"{where}: time_s", f"the first weather entry must be at time 0 (the weather in force when "
                                     f"the fire starts), got {time:g}")  # fmt: skip
        if stream and time <= stream[-1].time_s:
            fail(f"{where}: time_s", f"{time:g} is not after the previous entry's {stream[-1].time_s:g}; the "
                                     "weather stream must be sorted by time, strictly increasing")  # fmt: skip
        stream.append(WeatherEntry(
            time_s=time,
            wind_speed_mps=_real(f"{where}: wind_speed_mps", entry.wind_speed_mps, low=0.0, below=MAX_WIND_MPS),
            wind_from_deg=_angle(f"{where}: wind_from_deg", entry.wind_from_deg),
            moisture=None if entry.moisture is None else _moisture(entry.moisture, f"{where}: moisture"),
        ))  # fmt: skip
    if not stream:
        fail("[[weather]]", "at least one weather entry is required, at time 0")
    return tuple(stream)


def _inside(where: str, row: int, col: int, grid: Grid) -> None:
    if not 0 <= row < grid.rows:
        fail(where, f"row {row} is outside the grid (rows 0..{grid.rows - 1})")
    if not 0 <= col < grid.cols:
        fail(where, f"col {col} is outside the grid (cols 0..{grid.cols - 1})")


def _cells(cells: object, grid: Grid) -> tuple[tuple[int, int], ...]:
    where = "[nonflammable] cells"
    if isinstance(cells, (str, bytes, Mapping)) or not hasattr(cells, "__iter__"):
        fail(where, f"must be a sequence of [row, col] pairs, got {describe(cells)}")
    checked = set()
    for number, cell in enumerate(cells, start=1):
        if isinstance(cell, (str, bytes, Mapping)) or not hasattr(cell, "__len__") or len(cell) != 2:
            fail(f"{where} {number}", f"must be a pair [row, col], got {describe(cell)}")
        row = _integer(f"{where} {number}: row", cell[0])
        col = _integer(f"{where} {number}: col", cell[1])
        _inside(f"{where} {number}", row, col, grid)
        checked.add((row, col))  # a cell listed twice is simply nonflammable
    return tuple(sorted(checked))


def _ignitions(
    entries: object, grid: Grid, nonflammable: frozenset[tuple[int, int]], landscape: Landscape | None
) -> tuple[Ignition, ...]:
    ignitions = []
    for number, entry in enumerate(_entries("[[ignition]]", entries, Ignition), start=1):
        where = f"[[ignition]] {number}"
        row = _integer(f"{where}: row", entry.row)
        col = _integer(f"{where}: col", entry.col)
        _inside(where, row, col, grid)
        if (row, col) in nonflammable:
            fail(where, f"cell (row {row}, col {col}) is nonflammable and cannot be ignited")
        if landscape is not None and landscape.nonflammable_at(row, col):
            fail(where, f"cell (row {row}, col {col}) is nonflammable in the landscape's fuel layer (code "
                        f"{int(landscape.fuel[row, col])}: no data or nonburnable) and cannot be ignited")  # fmt: skip
        ignitions.append(Ignition(row=row, col=col, time_s=_real(f"{where}: time_s", entry.time_s, low=0.0,
                                                                 below=MAX_TIME_S)))  # fmt: skip
    if not ignitions:
        fail("[[ignition]]", "at least one ignition is required")
    return tuple(ignitions)


def _report_times(times: object, until_s: float | None) -> tuple[float, ...]:
    where = "[run] report_times_s"
    if isinstance(times, (str, bytes, Mapping)) or not hasattr(times, "__iter__"):
        fail(where, f"must be an array of times in seconds, got {describe(times)}")
    checked: list[float] = []
    for number, value in enumerate(times, start=1):
        if number > _MAX_REPORT_TIMES:
            fail(where, f"at most {_MAX_REPORT_TIMES:,} report times (each is a map), got more")
        time = _real(f"{where} {number}", value, low=0.0, below=MAX_TIME_S)
        if checked and time <= checked[-1]:
            fail(f"{where} {number}", f"{time:g} is not after the previous {checked[-1]:g}; report times "
                                      "must be sorted and unique")  # fmt: skip
        # Past `until_s` the state of the fire is not simulated, so no map of it can be drawn.
        if until_s is not None and time > until_s:
            fail(f"{where} {number}", f"{time:g} is after [run] until_s = {until_s:g}")
        checked.append(time)
    return tuple(checked)


# --- [ensemble] -----------------------------------------------------------------------------------------


def _input_spread(where: str, value: object) -> InputSpread:
    if not isinstance(value, InputSpread):
        fail(where, f"must be an InputSpread, got {describe(value)}")
    if not isinstance(value.distribution, Distribution):
        fail(f"{where} distribution", f"must be a Distribution, got {describe(value.distribution)}")
    return InputSpread(value.distribution, _real(f"{where} spread", value.spread, low=0.0))


def _check_ensemble(scenario: Scenario) -> None:
    inputs = scenario.ensemble
    if not isinstance(inputs, EnsembleInputs):
        fail("[ensemble]", f"must be an EnsembleInputs, got {describe(inputs)}")
    checked = {key: None if getattr(inputs, key) is None else _input_spread(f"[ensemble] {key}", getattr(inputs, key))
               for key in ("wind_speed_mps", "wind_from_deg", "dead_moisture")}  # fmt: skip
    ignition = inputs.ignition
    if ignition is not None:
        ignition = _random_ignition(ignition, scenario)
    _set(scenario, "ensemble", EnsembleInputs(**checked, ignition=ignition))


def _random_ignition(ignition: object, scenario: Scenario) -> RandomIgnition:
    where = "[ensemble.ignition]"
    if not isinstance(ignition, RandomIgnition) or not isinstance(ignition.area, IgnitionArea):
        fail(where, f"must be a RandomIgnition, got {describe(ignition)}")
    grid = scenario.grid
    key = f"{where} {ignition.area.value}"
    weights = None
    if ignition.area is IgnitionArea.RECTANGLE:
        if ignition.rectangle is None or len(ignition.rectangle) != 4:
            fail(key, f"must be (row_min, row_max, col_min, col_max), got {describe(ignition.rectangle)}")
        row_min, row_max, col_min, col_max = (_integer(f"{key} {name}", value, low=0) for name, value in
                                              zip(("row_min", "row_max", "col_min", "col_max"), ignition.rectangle))  # fmt: skip
        if not (row_min <= row_max < grid.rows and col_min <= col_max < grid.cols):
            fail(key, f"rows {row_min} to {row_max}, cols {col_min} to {col_max} must be in order and inside the "
                      f"grid (rows 0 to {grid.rows - 1}, cols 0 to {grid.cols - 1})")  # fmt: skip
        mask = np.zeros((grid.rows, grid.cols), dtype=bool)
        mask[row_min : row_max + 1, col_min : col_max + 1] = True
        checked = replace(ignition, rectangle=(row_min, row_max, col_min, col_max))
    elif ignition.area is IgnitionArea.RASTER:
        if not isinstance(ignition.raster, Path):
            fail(key, f"must be a path to a GeoTIFF, got {describe(ignition.raster)}")
        try:
            values, georef = read_raster(ignition.raster, "ignition probability")
        except DataFileError as error:
            fail(key, str(error))
        if values.shape != (grid.rows, grid.cols):
            fail(key, f"the raster has {values.shape[0]} x {values.shape[1]} cells, the grid {grid.rows} x {grid.cols}")
        if scenario.landscape is not None and not np.allclose(georef.transform, scenario.georeference().transform,
                                                               rtol=0.0, atol=1e-6 * grid.cell_size_m):  # fmt: skip
            fail(key, f"the raster's grid {georef.transform} is not the landscape's {scenario.georeference().transform}")
        if scenario.landscape is not None and georef.crs_wkt != scenario.georeference().crs_wkt:
            # Both WKT strings come from the same reader (firedevs.gis), so one CRS gives one text.
            fail(key, "the raster's CRS is not the landscape's (the same numbers of its transform would lie "
                      "elsewhere on the Earth); write the weights on the landscape's grid and CRS")  # fmt: skip
        values = np.where(np.isnan(values), 0.0, values)  # no data: never drawn
        if np.any(values < 0.0) or not np.all(np.isfinite(values)):
            fail(key, "weights must be finite and >= 0 (no data counts as 0)")
        mask = values > 0.0
        weights = values
        checked = ignition
    else:
        checked = replace(ignition, vertices=_vertices(key, ignition, scenario))
        mask = _inside_polygon(_grid_vertices(checked, scenario), grid.rows, grid.cols)
    count = _integer(f"{where} count", ignition.count, low=1)
    flammable = mask & ~np.asarray(scenario.cell_landscape().nonflammable())
    cells = np.argwhere(flammable).astype(np.int64)
    if cells.shape[0] < count:
        fail(key, f"holds {cells.shape[0]} flammable cell(s) with a weight > 0; {count} ignition(s) per run "
                  "need at least as many")  # fmt: skip
    checked = replace(checked, count=count)
    _set(checked, "cells", cells)
    if weights is not None:
        chosen = weights[cells[:, 0], cells[:, 1]]
        _set(checked, "weights", chosen / math.fsum(chosen.tolist()))
    return checked


def _vertices(key: str, ignition: RandomIgnition, scenario: Scenario) -> tuple[tuple[float, float], ...]:
    vertices = ignition.vertices
    if isinstance(vertices, (str, bytes)) or not hasattr(vertices, "__iter__") or len(vertices) < 3:
        fail(key, f"must be an array of at least 3 vertices, got {describe(vertices)}")
    checked = []
    for number, vertex in enumerate(vertices, start=1):
        if isinstance(vertex, (str, bytes)) or not hasattr(vertex, "__len__") or len(vertex) != 2:
            fail(f"{key} {number}", f"must be a pair of numbers, got {describe(vertex)}")
        checked.append((_real(f"{key} {number}", vertex[0]), _real(f"{key} {number}", vertex[1])))
    grid_vertices = _grid_vertices(replace(ignition, vertices=tuple(checked)), scenario)
    rows, cols = scenario.grid.rows, scenario.grid.cols
    for number, (row, col) in enumerate(grid_vertices.tolist(), start=1):
        if not (0.0 <= row <= rows and 0.0 <= col <= cols):
            a, _, c, _, e, f = scenario.georeference().transform
            extent = (f"rows 0 to {rows}, cols 0 to {cols}" if ignition.area is IgnitionArea.POLYGON_CELLS else
                      f"x from {c:.10g} to {c + a * cols:.10g}, y from {f + e * rows:.10g} to {f:.10g}")  # fmt: skip
            fail(f"{key} {number}", f"vertex {checked[number - 1]} is outside the grid ({extent})")
    return tuple(checked)


def _grid_vertices(ignition: RandomIgnition, scenario: Scenario) -> np.ndarray:
    """The polygon's vertices as (row, col) in grid coordinates (fractional)."""
    vertices = np.array(ignition.vertices, dtype=np.float64)
    if ignition.area is IgnitionArea.POLYGON_CELLS:
        return vertices
    a, _, c, _, e, f = scenario.georeference().transform
    return np.column_stack(((vertices[:, 1] - f) / e, (vertices[:, 0] - c) / a))


def _inside_polygon(vertices: np.ndarray, rows: int, cols: int) -> np.ndarray:
    """A (rows, cols) mask of the cells whose centres are inside the polygon (even-odd rule)."""
    centre_rows = np.arange(rows, dtype=np.float64)[:, None] + 0.5
    centre_cols = np.arange(cols, dtype=np.float64)[None, :] + 0.5
    inside = np.zeros((rows, cols), dtype=bool)
    for (r0, c0), (r1, c1) in zip(vertices, np.roll(vertices, -1, axis=0)):
        if r0 == r1:
            continue  # a horizontal edge crosses no horizontal ray
        # The ray from each centre towards +col crosses this edge when the centre's row is in [min, max).
        spans = (np.minimum(r0, r1) <= centre_rows) & (centre_rows < np.maximum(r0, r1))
        crossing_col = c0 + (centre_rows - r0) * (c1 - c0) / (r1 - r0)
        inside ^= spans & (centre_cols < crossing_col)
    return inside


# --- TOML -----------------------------------------------------------------------------------------------

# Keys of each table: (required, optional).
_TABLE_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "grid": (("rows", "cols", "cell_size_m"), ()),
    "fuel": (("model",), ()),
    "moisture": (_MOISTURE_KEYS, ()),
    "terrain": (("slope_deg", "aspect_deg"), ()),
    "nonflammable": (("cells",), ()),
    "run": ((), ("until_s", "report_times_s", "length_to_breadth", "neighbourhood")),
    "spread": ((), ("wind_height", "wind_adjustment_factor", "wind_limit", "herbaceous_transfer")),
    "ensemble": ((), ("wind_speed_mps", "wind_from_deg", "dead_moisture", "ignition")),
}
_ENSEMBLE_IGNITION_AREAS = tuple(area.value for area in IgnitionArea)
_RECTANGLE_KEYS = ("row_min", "row_max", "col_min", "col_max")
_LANDSCAPE_KEYS = {
    "lcp": (("lcp",), ()),
    "geotiff": (("fuel", "slope", "slope_units", "aspect"), ("elevation",)),
}
_ARRAY_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "weather": (("time_s", "wind_speed_mps", "wind_from_deg"), ("moisture",)),
    "barrier": (("path",), ()),
    "ignition": (("time_s",), ("row", "col", "x", "y")),
}
# Tables that a [landscape] replaces.
_UNIFORM_LANDSCAPE = ("grid", "fuel", "terrain")
_REQUIRED_TOP = ("name", "moisture", "weather", "ignition")
_OPTIONAL_TOP = ("nonflammable", "run", "spread", "landscape", "ensemble", "barrier", *_UNIFORM_LANDSCAPE)
#: The [moisture] key naming a dead fuel moisture model (`firedevs.fire.DeadMoistureModel`'s values).
MOISTURE_MODEL_KEY = "model"


def _table(document: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    """The table `key` after checking its keys; an empty one if it is an optional table left out."""
    if key not in document:
        return {}
    table = document[key]
    if not isinstance(table, dict):
        fail(key, f"must be a table [{key}], got {describe(table)}")
    check_keys(f"[{key}]", table, *_TABLE_KEYS[key])
    return table


def _array_of_tables(document: Mapping[str, Any], key: str) -> list[Mapping[str, Any]]:
    entries = document[key]
    if not isinstance(entries, list) or not all(isinstance(entry, dict) for entry in entries):
        fail(key, f"must be an array of tables [[{key}]], got {describe(entries)}")
    for number, entry in enumerate(entries, start=1):
        check_keys(f"[[{key}]] {number}", entry, *_ARRAY_KEYS[key])
    return entries


def _moisture_from(table: Mapping[str, Any], where: str = "[moisture]") -> FuelMoisture:
    # FuelMoisture would read the string "0.03" or the boolean true as a number; a file must not.
    values = {key: _real(f"{where} {key}", table[key]) for key in _MOISTURE_KEYS}
    try:
        return FuelMoisture(**values)
    except FireInputError as error:
        fail(f"{where} {error.argument}", reason(error))


def _moisture_table(document: Mapping[str, Any]) -> FuelMoisture:
    """[moisture]: the five moistures, and optionally `model = "none"` (a conditioning model such as
    "farsite-nelson-2000" needs a weather stream with air temperature and humidity: a [farsite] project)."""
    table = document.get("moisture")
    if isinstance(table, dict) and MOISTURE_MODEL_KEY in table:
        if table[MOISTURE_MODEL_KEY] == DeadMoistureModel.FARSITE_NELSON_2000.value:
            fail(f"[moisture] {MOISTURE_MODEL_KEY}",
                 f"{DeadMoistureModel.FARSITE_NELSON_2000.value!r} conditions the moistures by a RAWS stream's air "
                 "temperature, humidity and cloud cover: it needs a [farsite] project; use 'none' here")  # fmt: skip
        choice(f"[moisture] {MOISTURE_MODEL_KEY}", table[MOISTURE_MODEL_KEY], (DeadMoistureModel.NONE.value,))
        table = {key: value for key, value in table.items() if key != MOISTURE_MODEL_KEY}
        document = {**document, "moisture": table}
    return _moisture_from(_table(document, "moisture"))


def _weather_from(number: int, entry: Mapping[str, Any]) -> WeatherEntry:
    moisture = entry.get("moisture")
    if moisture is not None:
        where = f"[[weather]] {number}: moisture"
        if not isinstance(moisture, dict):
            fail(where, f"must be a table {{ {', '.join(_MOISTURE_KEYS)} }}, got {describe(moisture)}")
        check_keys(where, moisture, _MOISTURE_KEYS, ())
        moisture = _moisture_from(moisture, where)
    return WeatherEntry(entry["time_s"], entry["wind_speed_mps"], entry["wind_from_deg"], moisture)


def _option(spread: Mapping[str, Any], key: str, kind: type[enum.Enum], default: enum.Enum) -> enum.Enum:
    """The [spread] option `key` as a member of `kind`, by its value."""
    return kind(choice(f"[spread] {key}", spread.get(key, default.value), tuple(member.value for member in kind)))


def landscape_from_document(document: Mapping[str, Any], base_dir: Path) -> Landscape:
    """The landscape of a scenario document's [landscape] table (see docs/scenarios.md): its files read,
    relative paths from `base_dir`; `ScenarioError` for a bad table, `DataFileError` for a bad file."""
    table = document["landscape"]
    if not isinstance(table, dict):
        fail("landscape", f"must be a table [landscape], got {describe(table)}")
    given = [key for key in _UNIFORM_LANDSCAPE if key in document]
    if given:
        fail(f"[{given[0]}]", "a scenario with a [landscape] takes its grid, fuel, slope and aspect from the "
                              f"landscape's rasters; remove [{'], ['.join(given)}]")  # fmt: skip
    kind = "lcp" if "lcp" in table else "geotiff"
    check_keys("[landscape]", table, *_LANDSCAPE_KEYS[kind])
    if kind == "lcp":
        source = LandscapeSource(lcp=file_path("[landscape] lcp", table["lcp"], base_dir))
    else:
        paths = {key: file_path(f"[landscape] {key}", table[key], base_dir)
                 for key in ("fuel", "slope", "aspect", "elevation") if key in table}  # fmt: skip
        units_name = choice("[landscape] slope_units", table["slope_units"], tuple(u.value for u in SlopeUnits))
        source = LandscapeSource(slope_units=SlopeUnits(units_name), **paths)
    try:
        return read_landscape(source)
    except DataFileError as error:
        raise DataFileError(f"[landscape]: {error}") from None


def barrier_paths_from_document(document: Mapping[str, Any], base_dir: Path) -> list[Path]:
    """The files of a scenario document's [[barrier]] entries (see docs/scenarios.md), in file order,
    relative paths from `base_dir`; none without [[barrier]]."""
    if "barrier" not in document:
        return []
    return [file_path(f"[[barrier]] {number}: path", entry["path"], base_dir)
            for number, entry in enumerate(_array_of_tables(document, "barrier"), start=1)]  # fmt: skip


def _ignition_from(number: int, entry: Mapping[str, Any], landscape: Landscape | None) -> Ignition:
    """An [[ignition]] by row and col, or by map x and y in the landscape's CRS."""
    where = f"[[ignition]] {number}"
    by_cell, by_map = {"row", "col"} & entry.keys(), {"x", "y"} & entry.keys()
    if by_cell and by_map or not (by_cell or by_map) or len(by_cell | by_map) != 2:
        fail(where, "give either row and col, or x and y (map coordinates in the landscape's CRS)")
    if by_cell:
        return Ignition(row=entry["row"], col=entry["col"], time_s=entry["time_s"])
    if landscape is None or landscape.georef is None:
        fail(where, "x and y are map coordinates and need a [landscape] on the map; give row and col instead")
    x, y = _real(f"{where}: x", entry["x"]), _real(f"{where}: y", entry["y"])
    row, col = landscape.georef.cell_of(x, y)
    if not (0 <= row < landscape.rows and 0 <= col < landscape.cols):
        a, _, c, _, e, f = landscape.georef.transform
        east, south = c + a * landscape.cols, f + e * landscape.rows
        fail(where, f"x {x:.10g}, y {y:.10g} is outside the landscape (x from {c:.10g} to {east:.10g}, "
                    f"y from {south:.10g} to {f:.10g}, in its CRS)")  # fmt: skip
    return Ignition(row=row, col=col, time_s=entry["time_s"])


def _ensemble_from(document: Mapping[str, Any], base_dir: Path) -> EnsembleInputs | None:
    """The [ensemble] table, its raster path relative to `base_dir`; None when the file has none."""
    if "ensemble" not in document:
        return None
    table = _table(document, "ensemble")
    spreads = {}
    for key in ("wind_speed_mps", "wind_from_deg", "dead_moisture"):
        if key not in table:
            continue
        where = f"[ensemble] {key}"
        entry = table[key]
        if not isinstance(entry, dict):
            fail(where, f'must be a table {{ distribution = "normal", spread = ... }}, got {describe(entry)}')
        check_keys(where, entry, ("distribution", "spread"), ())
        kind = choice(f"{where} distribution", entry["distribution"], tuple(d.value for d in Distribution))
        spreads[key] = InputSpread(Distribution(kind), _real(f"{where} spread", entry["spread"], low=0.0))
    ignition = None
    if "ignition" in table:
        entry = table["ignition"]
        where = "[ensemble.ignition]"
        if not isinstance(entry, dict):
            fail(where, f"must be a table [ensemble.ignition], got {describe(entry)}")
        check_keys(where, entry, (), (*_ENSEMBLE_IGNITION_AREAS, "count"))
        given = [key for key in _ENSEMBLE_IGNITION_AREAS if key in entry]
        if len(given) != 1:
            fail(where, f"give exactly one of {', '.join(_ENSEMBLE_IGNITION_AREAS)}, got {len(given)}")
        area = IgnitionArea(given[0])
        value = entry[given[0]]
        count = _integer(f"{where} count", entry.get("count", 1), low=1)
        if area is IgnitionArea.RECTANGLE:
            if not isinstance(value, dict):
                fail(f"{where} rectangle", f"must be a table {{ {', '.join(_RECTANGLE_KEYS)} }}, got {describe(value)}")
            check_keys(f"{where} rectangle", value, _RECTANGLE_KEYS, ())
            ignition = RandomIgnition(area, rectangle=tuple(value[k] for k in _RECTANGLE_KEYS), count=count)
        elif area is IgnitionArea.RASTER:
            ignition = RandomIgnition(area, raster=file_path(f"{where} raster", value, base_dir), count=count)
        else:
            if not isinstance(value, list):
                fail(f"{where} {area.value}", f"must be an array of vertex pairs, got {describe(value)}")
            ignition = RandomIgnition(area, vertices=tuple(value), count=count)
    return EnsembleInputs(**spreads, ignition=ignition)


def scenario_from_dict(document: Mapping[str, Any], base_dir: str | os.PathLike[str] | None = None) -> Scenario:
    """A scenario from a parsed TOML document (a dict as tomllib returns it); a [landscape]'s relative
    paths are taken from `base_dir` (default: the working directory)."""
    base = Path.cwd() if base_dir is None else Path(base_dir)
    if "farsite" in document:
        from firedevs.forest.farsite_project import scenario_from_farsite_document  # it builds on this module

        return scenario_from_farsite_document(document, base)
    check_keys("scenario", document, _REQUIRED_TOP, _OPTIONAL_TOP)
    # The small tables first: a typo in them is reported before a large landscape is read.
    run = _table(document, "run")
    spread = _table(document, "spread")
    moisture = _moisture_table(document)
    landscape = None
    if "landscape" in document:
        landscape = landscape_from_document(document, base)
    else:
        missing = [key for key in _UNIFORM_LANDSCAPE if key not in document]
        if missing:
            fail("scenario", f"missing key{'s' * (len(missing) > 1)} {', '.join(map(repr, missing))} (or a "
                             "[landscape] instead of [grid], [fuel] and [terrain])")  # fmt: skip
    cells = _table(document, "nonflammable").get("cells", [])
    if not isinstance(cells, list):
        fail("[nonflammable] cells", f"must be an array of [row, col] pairs, got {describe(cells)}")
    report_times = run.get("report_times_s", [])
    if not isinstance(report_times, list):
        fail("[run] report_times_s", f"must be an array of times in seconds, got {describe(report_times)}")
    weather = [_weather_from(number, entry)
               for number, entry in enumerate(_array_of_tables(document, "weather"), start=1)]  # fmt: skip
    if "barrier" in document:
        from firedevs.forest.farsite_project import barrier_cells  # it builds on this module

        if landscape is None or landscape.georef is None:
            fail("[[barrier]]", "barriers are vector files in map coordinates and need a [landscape] on the map")
        cells = [*cells, *barrier_cells(barrier_paths_from_document(document, base), landscape)]
    uniform = {}
    if landscape is None:
        uniform = {"grid": Grid(**_table(document, "grid")), "fuel_model": _table(document, "fuel")["model"],
                   "terrain": Terrain(**_table(document, "terrain"))}  # fmt: skip
    return Scenario(
        name=document["name"],
        **uniform,
        moisture=moisture,
        weather=tuple(weather),
        ignitions=tuple(_ignition_from(number, entry, landscape)
                        for number, entry in enumerate(_array_of_tables(document, "ignition"), start=1)),  # fmt: skip
        nonflammable=tuple(cells),
        until_s=run.get("until_s"),
        report_times_s=tuple(report_times),
        length_to_breadth=run.get("length_to_breadth"),
        neighbourhood=run.get("neighbourhood", Neighbourhood.MOORE_8),
        landscape=landscape,
        wind_height=_option(spread, "wind_height", WindHeight, WindHeight.MIDFLAME),
        wind_adjustment_factor=spread.get("wind_adjustment_factor"),
        wind_limit=_option(spread, "wind_limit", WindLimit, WindLimit.ROTHERMEL_1972),
        herbaceous_transfer=_option(spread, "herbaceous_transfer", HerbaceousTransfer,
                                    HerbaceousTransfer.SCOTT_BURGAN_2005),  # fmt: skip
        ensemble=_ensemble_from(document, base),
    )


def load_scenario(source: str | os.PathLike[str]) -> Scenario:
    """The built-in scenario of this name, else the scenario in this TOML file.

    A string naming a built-in wins over a file of that name in the working directory; pass a path object
    (or "./paper-260") to mean the file.  A [landscape]'s paths are relative to the file's directory.
    """
    if isinstance(source, str) and source in BUILTIN_SCENARIOS:
        return BUILTIN_SCENARIOS[source]
    path = Path(source)
    document = read_scenario_document(path)
    try:
        return scenario_from_dict(document, path.parent)
    except (ScenarioError, DataFileError) as error:
        raise type(error)(f"{path}: {error}") from None


def read_scenario_document(path: Path) -> dict[str, Any]:
    """The parsed TOML of a scenario file; `ScenarioError` for a missing, unreadable or invalid one."""
    builtins = ", ".join(BUILTIN_SCENARIOS)
    try:
        exists = path.exists()
    except OSError as error:  # a name too long for the system, say
        raise ScenarioError(f"cannot read scenario file {str(path)!r}: {error.strerror}") from None
    if not exists:
        raise ScenarioError(f"no scenario file {str(path)!r} and no built-in scenario of that name "
                            f"(built-ins: {builtins})")  # fmt: skip
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as error:
        raise ScenarioError(f"cannot read scenario file {str(path)!r}: {error.strerror} "
                            f"(built-ins: {builtins})") from None  # fmt: skip
    except UnicodeDecodeError as error:
        raise ScenarioError(f"scenario file {str(path)!r} is not UTF-8 text: {error}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ScenarioError(f"scenario file {str(path)!r} is not valid TOML: {error}") from None


def _toml_float(value: float) -> str:
    # repr is the shortest text that reads back as the same float, and is valid TOML for finite values.
    return repr(float(value))


def _toml_string(value: str) -> str:
    # A JSON string is a TOML basic string: the same quotes and escapes (\\, \", \n, \uXXXX).
    return json.dumps(value, ensure_ascii=False)


def _landscape_lines(landscape: Landscape, relative_to: Path | None) -> list[str]:
    source = landscape.source
    if source is None:
        fail("[landscape]", "this landscape was built in memory, not read from files, so a scenario file cannot "
                            "name it; write its layers as GeoTIFFs and read them with firedevs.gis")  # fmt: skip

    def named(path: Path) -> str:
        if relative_to is not None and path.is_relative_to(Path(relative_to).absolute()):
            return _toml_string(str(path.relative_to(Path(relative_to).absolute())))
        return _toml_string(str(path))

    if source.lcp is not None:
        return ["[landscape]", f"lcp = {named(source.lcp)}"]
    lines = ["[landscape]"]
    for key in ("fuel", "slope", "aspect", "elevation"):
        if getattr(source, key) is not None:
            lines.append(f"{key} = {named(getattr(source, key))}")
    lines.append(f'slope_units = "{source.slope_units.value}"')
    return lines


def scenario_to_toml(scenario: Scenario, *, relative_to: str | os.PathLike[str] | None = None) -> str:
    """The scenario as a TOML document that `load_scenario` reads back to an equal scenario; a landscape is
    named by the absolute paths of the files it was read from, or by paths relative to `relative_to` for
    the files inside that directory (where the TOML file will be)."""
    grid, moisture, terrain = scenario.grid, scenario.moisture, scenario.terrain
    lines = [f'name = "{scenario.name}"', ""]  # the name's characters need no escaping (see _NAME)
    if scenario.landscape is not None:
        lines += _landscape_lines(scenario.landscape, relative_to)
    else:
        lines += [
            "[grid]",
            f"rows = {grid.rows}",
            f"cols = {grid.cols}",
            f"cell_size_m = {_toml_float(grid.cell_size_m)}",
            "",
            "[fuel]",
            f"model = {scenario.fuel_model}",
            "",
            "[terrain]",
            f"slope_deg = {_toml_float(terrain.slope_deg)}",
            f"aspect_deg = {_toml_float(terrain.aspect_deg)}",
        ]
    lines += ["", "[moisture]", *(f"{key} = {_toml_float(getattr(moisture, key))}" for key in _MOISTURE_KEYS)]
    lines += ["", "[spread]", f'wind_height = "{scenario.wind_height.value}"',
              f'wind_limit = "{scenario.wind_limit.value}"',
              f'herbaceous_transfer = "{scenario.herbaceous_transfer.value}"']  # fmt: skip
    if scenario.wind_adjustment_factor is not None:
        lines.append(f"wind_adjustment_factor = {_toml_float(scenario.wind_adjustment_factor)}")
    for entry in scenario.weather:
        lines += ["", "[[weather]]", f"time_s = {_toml_float(entry.time_s)}",
                  f"wind_speed_mps = {_toml_float(entry.wind_speed_mps)}",
                  f"wind_from_deg = {_toml_float(entry.wind_from_deg)}"]  # fmt: skip
        if entry.moisture is not None:
            lines.append("moisture = { " + ", ".join(f"{key} = {_toml_float(getattr(entry.moisture, key))}"
                                                     for key in _MOISTURE_KEYS) + " }")  # fmt: skip
    for ignition in scenario.ignitions:
        lines += ["", "[[ignition]]", f"row = {ignition.row}", f"col = {ignition.col}",
                  f"time_s = {_toml_float(ignition.time_s)}"]  # fmt: skip
    if scenario.nonflammable:
        lines += ["", "[nonflammable]", "cells = [" + ", ".join(f"[{r}, {c}]" for r, c in scenario.nonflammable) + "]"]
    lines += ["", "[run]", "report_times_s = [" + ", ".join(map(_toml_float, scenario.report_times_s)) + "]"]
    if scenario.until_s is not None:
        lines.append(f"until_s = {_toml_float(scenario.until_s)}")
    if scenario.length_to_breadth is not None:
        lines.append(f"length_to_breadth = {_toml_float(scenario.length_to_breadth)}")
    if scenario.neighbourhood is not Neighbourhood.MOORE_8:
        lines.append(f"neighbourhood = {int(scenario.neighbourhood)}")
    if scenario.ensemble is not None:
        lines += ["", *_ensemble_lines(scenario.ensemble, relative_to)]
    return "\n".join(lines) + "\n"


def _ensemble_lines(inputs: EnsembleInputs, relative_to: str | os.PathLike[str] | None) -> list[str]:
    lines = ["[ensemble]"]
    for key in ("wind_speed_mps", "wind_from_deg", "dead_moisture"):
        spread = getattr(inputs, key)
        if spread is not None:
            lines.append(f'{key} = {{ distribution = "{spread.distribution.value}", '
                         f"spread = {_toml_float(spread.spread)} }}")  # fmt: skip
    ignition = inputs.ignition
    if ignition is None:
        return lines
    lines += ["", "[ensemble.ignition]", f"count = {ignition.count}"]
    if ignition.area is IgnitionArea.RECTANGLE:
        lines.append("rectangle = { " + ", ".join(f"{k} = {v}" for k, v in zip(_RECTANGLE_KEYS, ignition.rectangle))
                     + " }")  # fmt: skip
    elif ignition.area is IgnitionArea.RASTER:
        path = ignition.raster.absolute()
        if relative_to is not None and path.is_relative_to(Path(relative_to).absolute()):
            path = path.relative_to(Path(relative_to).absolute())
        lines.append(f"raster = {_toml_string(str(path))}")
    else:
        pairs = ", ".join(f"[{_toml_float(a)}, {_toml_float(b)}]" for a, b in ignition.vertices)
        lines.append(f"{ignition.area.value} = [{pairs}]")
    return lines


# --- Built-in scenarios ---------------------------------------------------------------------------------

# The spec's validation run (section 5.2): fuel model 1 has only 1-h fuel, so the 10-h, 100-h and live
# moistures below change nothing; they are plausible values (the 10-h and 100-h one and two points wetter
# than the 1-h, as in Scott and Burgan's dead-moisture scenarios) so the scenario also serves other fuels.
_PAPER_MOISTURE = FuelMoisture(dead_1h=0.03, dead_10h=0.04, dead_100h=0.05, live_herb=0.70, live_woody=1.00)
_PAPER_TERRAIN = Terrain(slope_deg=16.7, aspect_deg=0.0)
_PAPER_WEATHER = (WeatherEntry(time_s=0.0, wind_speed_mps=1.0, wind_from_deg=0.0),)
_PAPER_260 = Scenario(
    name="paper-260",
    grid=Grid(rows=260, cols=260, cell_size_m=1.0),
    fuel_model=1,
    moisture=_PAPER_MOISTURE,
    terrain=_PAPER_TERRAIN,
    weather=_PAPER_WEATHER,
    # The spec's "cell(130,30)" read as (column 130, row 30): mid-width, near the north edge, so the fire
    # driven south by the north wind and down the north-facing slope has room to run.
    ignitions=(Ignition(row=30, col=130, time_s=0.0),),
    report_times_s=(300.0, 900.0, 1200.0, 3184.0),
)

BUILTIN_SCENARIOS: Mapping[str, Scenario] = MappingProxyType({
    "paper-260": _PAPER_260,
    # The paper's Table 3 used lw = 1.5, not what its eq. 3 gives for its wind (see docs/fire.md).
    "paper-table3": replace(_PAPER_260, name="paper-table3", length_to_breadth=1.5),
    # The paper's timing case (Tables 1 and 2); its figure shows the fire at 900 and 1600 s.
    "paper-60": Scenario(
        name="paper-60",
        grid=Grid(rows=60, cols=60, cell_size_m=1.0),
        fuel_model=1,
        moisture=_PAPER_MOISTURE,
        terrain=_PAPER_TERRAIN,
        weather=_PAPER_WEATHER,
        ignitions=(Ignition(row=30, col=30, time_s=0.0),),
        report_times_s=(300.0, 900.0, 1600.0),
    ),
})  # fmt: skip
"""The scenarios `load_scenario` knows by name."""
