"""Wildfire scenarios: the landscape, weather stream, ignitions and run settings of one simulation.

A `Scenario` checks itself on construction, so one built in Python is as safe as one loaded from TOML by
`load_scenario`.  Every failure is a `ScenarioError` naming the key at fault in the file's terms
("[grid] rows", "[[ignition]] 2: row"), entries of an array of tables counted from 1 in file order.
See docs/scenarios.md for the file format.
"""

from __future__ import annotations

import enum
import math
import numbers
import os
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any, NoReturn

import numpy as np

from firedevs.errors import ScenarioError
from firedevs.fire import FireInputError, FuelMoisture, SpreadOptions, get_fuel_model
from firedevs.gis import NO_FUEL, Landscape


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
    """Midflame wind from `time_s` on: speed in m/s, the direction it blows FROM in degrees from north."""

    time_s: float
    wind_speed_mps: float
    wind_from_deg: float


@dataclass(frozen=True)
class Ignition:
    """The igniter lights the cell (row, col) at `time_s`."""

    row: int
    col: int
    time_s: float


# A scenario name becomes part of a directory name (firedevs-out/<name>-<form>), so it must be a safe one.
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,63}")
_MOISTURE_KEYS = ("dead_1h", "dead_10h", "dead_100h", "live_herb", "live_woody")
_FULL_TURN_DEG = 360.0
_MAX_SLOPE_DEG = 90.0
# Bounds that keep a scenario physical and its arithmetic finite: a cell of 1,000 km is no
# landscape; 2^31 - 1 cells index with int32 and already need some 20 GB; the strongest surface
# wind on record is a 113 m/s gust (WMO, Barrow Island 1996), so 150 m/s is beyond any weather.
_MAX_CELL_SIZE_M = 1.0e6
_MAX_CELLS = 2**31 - 1
_MAX_WIND_MPS = 150.0


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """One wildfire simulation: a landscape, uniform moisture, a wind stream and the igniter's list.

    The landscape is either uniform (`grid`, `fuel_model` and `terrain`) or per cell (`landscape`, whose
    layers give the grid; then `fuel_model` and `terrain` stay None and `grid`, if given, must match it).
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
    landscape: Landscape | None = None

    def __post_init__(self) -> None:
        # Normalise as well as check: ints and floats of the right Python type, tuples, angles in [0, 360),
        # nonflammable cells sorted and unique, so that equal scenarios compare equal.
        if not isinstance(self.name, str) or not _NAME.fullmatch(self.name):
            _fail("name", f"must be 1 to 64 letters, digits, '.', '_' or '-', not starting with '.', '_' "
                          f"or '-', got {_describe(self.name)}")  # fmt: skip
        if self.landscape is None:
            grid = _grid(self.grid)
            _set(self, "fuel_model", _fuel(self.fuel_model))
            _set(self, "terrain", _terrain(self.terrain))
        else:
            grid = _landscape_grid(self.landscape, self.grid, self.fuel_model, self.terrain)
        _set(self, "grid", grid)
        _set(self, "moisture", _moisture(self.moisture))
        _set(self, "weather", _weather(self.weather))
        nonflammable = _cells(self.nonflammable, grid)
        _set(self, "nonflammable", nonflammable)
        _set(self, "ignitions", _ignitions(self.ignitions, grid, frozenset(nonflammable)))
        until = None if self.until_s is None else _real("[run] until_s", self.until_s, above=0.0)
        _set(self, "until_s", until)
        _set(self, "report_times_s", _report_times(self.report_times_s, until))
        if self.length_to_breadth is not None:
            _set(self, "length_to_breadth", _real("[run] length_to_breadth", self.length_to_breadth, low=1.0))

    def spread_options(self) -> SpreadOptions:
        """The fire package's options for this scenario: its length-to-breadth override, else the defaults."""
        return SpreadOptions(length_to_breadth=self.length_to_breadth)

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

    @property
    def cells(self) -> int:
        """Number of cells of the grid."""
        return self.grid.rows * self.grid.cols


def _set(scenario: Scenario, name: str, value: object) -> None:
    object.__setattr__(scenario, name, value)  # the dataclass is frozen; this is its own normalisation


def _fail(where: str, message: str) -> NoReturn:
    raise ScenarioError(f"{where}: {message}")


_TOML_TYPE_NAMES = {bool: "a boolean", int: "an integer", float: "a float", str: "a string", list: "an array",
                    tuple: "an array", dict: "a table"}  # fmt: skip


def _describe(value: object) -> str:
    """A value and its type in TOML's words: "'12' (a string)"."""
    kind = next((name for kind, name in _TOML_TYPE_NAMES.items() if type(value) is kind), type(value).__name__)
    return f"{value!r} ({kind})"


def _integer(where: str, value: object, *, low: int | None = None) -> int:
    # bool is an int subclass in Python, but `rows = true` is a mistake, not 1.
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        _fail(where, f"must be an integer, got {_describe(value)}")
    number = int(value)
    if low is not None and number < low:
        _fail(where, f"must be an integer >= {low}, got {number}")
    return number


def _real(
    where: str, value: object, *, low: float | None = None, above: float | None = None, below: float | None = None
) -> float:
    """A finite float in [low, ...), (above, ...) and (..., below) as given."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        _fail(where, f"must be a number, got {_describe(value)}")
    number = float(value)
    if not math.isfinite(number):
        _fail(where, f"must be a finite number, got {number}")
    if low is not None and number < low:
        _fail(where, f"must be >= {low:g}, got {number:g}")
    if above is not None and number <= above:
        _fail(where, f"must be > {above:g}, got {number:g}")
    if below is not None and number >= below:
        _fail(where, f"must be < {below:g}, got {number:g}")
    return number


def _angle(where: str, value: object) -> float:
    """A direction in degrees, normalised to [0, 360)."""
    turned = _real(where, value) % _FULL_TURN_DEG
    # A tiny negative angle rounds to exactly 360 under %; -0.0 + 0.0 is 0.0.
    return 0.0 if turned == _FULL_TURN_DEG else turned + 0.0


def _grid(grid: object) -> Grid:
    if not isinstance(grid, Grid):
        _fail("[grid]", f"must be a Grid, got {_describe(grid)}")
    checked = Grid(
        rows=_integer("[grid] rows", grid.rows, low=1),
        cols=_integer("[grid] cols", grid.cols, low=1),
        cell_size_m=_real("[grid] cell_size_m", grid.cell_size_m, above=0.0, below=_MAX_CELL_SIZE_M),
    )
    if checked.rows * checked.cols > _MAX_CELLS:
        _fail("[grid]", f"rows x cols must be at most {_MAX_CELLS:,} cells, got {checked.rows * checked.cols:,}")
    return checked


def _landscape_grid(landscape: object, grid: object, fuel_model: object, terrain: object) -> Grid:
    """The grid of a per-cell landscape; a uniform fuel or terrain beside it would be ignored, so it is refused."""
    if not isinstance(landscape, Landscape):
        _fail("[landscape]", f"must be a Landscape, got {_describe(landscape)}")
    if fuel_model is not None:
        _fail("[fuel]", "a scenario with a [landscape] takes its fuel from the landscape's fuel layer")
    if terrain is not None:
        _fail("[terrain]", "a scenario with a [landscape] takes its slope and aspect from the landscape's layers")
    derived = _grid(Grid(landscape.rows, landscape.cols, landscape.cell_size_m))
    if grid is not None and grid != derived:
        _fail("[grid]", f"a scenario with a [landscape] takes its grid from the landscape's rasters "
                        f"({derived}), got {_describe(grid)}")  # fmt: skip
    return derived


def _fuel(code: object) -> int:
    number = _integer("[fuel] model", code)
    try:
        get_fuel_model(number)
    except FireInputError as error:
        _fail("[fuel] model", _reason(error))
    return number


def _reason(error: FireInputError) -> str:
    """The fire package's message without its own argument prefix, to be restated with the scenario key."""
    return str(error).removeprefix(f"{error.argument}: ")


def _moisture(moisture: object) -> FuelMoisture:
    if not isinstance(moisture, FuelMoisture):
        _fail("[moisture]", f"must be a FuelMoisture, got {_describe(moisture)}")
    for key in _MOISTURE_KEYS:
        # FuelMoisture also takes rasters; a scenario's landscape is uniform (rasters come with the GIS layer).
        if not isinstance(getattr(moisture, key), float):
            _fail(f"[moisture] {key}", f"must be one number, got {_describe(getattr(moisture, key))}")
    return moisture


def _terrain(terrain: object) -> Terrain:
    if not isinstance(terrain, Terrain):
        _fail("[terrain]", f"must be a Terrain, got {_describe(terrain)}")
    return Terrain(
        slope_deg=_real("[terrain] slope_deg", terrain.slope_deg, low=0.0, below=_MAX_SLOPE_DEG),
        aspect_deg=_angle("[terrain] aspect_deg", terrain.aspect_deg),
    )


def _entries(where: str, entries: object, kind: type) -> tuple[Any, ...]:
    if isinstance(entries, (str, bytes, Mapping)) or not hasattr(entries, "__iter__"):
        _fail(where, f"must be a sequence of {kind.__name__}, got {_describe(entries)}")
    items = tuple(entries)
    for number, item in enumerate(items, start=1):
        if not isinstance(item, kind):
            _fail(f"{where} {number}", f"must be a {kind.__name__}, got {_describe(item)}")
    return items


def _weather(entries: object) -> tuple[WeatherEntry, ...]:
    stream = []
    for number, entry in enumerate(_entries("[[weather]]", entries, WeatherEntry), start=1):
        where = f"[[weather]] {number}"
        time = _real(f"{where}: time_s", entry.time_s, low=0.0)
        if number == 1 and time != 0.0:
            _fail(f"{where}: time_s", f"the first weather entry must be at time 0 (the weather in force when "
                                      f"the fire starts), got {time:g}")  # fmt: skip
        if stream and time <= stream[-1].time_s:
            _fail(f"{where}: time_s", f"{time:g} is not after the previous entry's {stream[-1].time_s:g}; the "
                                      "weather stream must be sorted by time, strictly increasing")  # fmt: skip
        stream.append(WeatherEntry(
            time_s=time,
            wind_speed_mps=_real(f"{where}: wind_speed_mps", entry.wind_speed_mps, low=0.0, below=_MAX_WIND_MPS),
            wind_from_deg=_angle(f"{where}: wind_from_deg", entry.wind_from_deg),
        ))  # fmt: skip
    if not stream:
        _fail("[[weather]]", "at least one weather entry is required, at time 0")
    return tuple(stream)


def _inside(where: str, row: int, col: int, grid: Grid) -> None:
    if not 0 <= row < grid.rows:
        _fail(where, f"row {row} is outside the grid (rows 0..{grid.rows - 1})")
    if not 0 <= col < grid.cols:
        _fail(where, f"col {col} is outside the grid (cols 0..{grid.cols - 1})")


def _cells(cells: object, grid: Grid) -> tuple[tuple[int, int], ...]:
    where = "[nonflammable] cells"
    if isinstance(cells, (str, bytes, Mapping)) or not hasattr(cells, "__iter__"):
        _fail(where, f"must be a sequence of [row, col] pairs, got {_describe(cells)}")
    checked = set()
    for number, cell in enumerate(cells, start=1):
        if isinstance(cell, (str, bytes, Mapping)) or not hasattr(cell, "__len__") or len(cell) != 2:
            _fail(f"{where} {number}", f"must be a pair [row, col], got {_describe(cell)}")
        row = _integer(f"{where} {number}: row", cell[0])
        col = _integer(f"{where} {number}: col", cell[1])
        _inside(f"{where} {number}", row, col, grid)
        checked.add((row, col))  # a cell listed twice is simply nonflammable
    return tuple(sorted(checked))


def _ignitions(entries: object, grid: Grid, nonflammable: frozenset[tuple[int, int]]) -> tuple[Ignition, ...]:
    ignitions = []
    for number, entry in enumerate(_entries("[[ignition]]", entries, Ignition), start=1):
        where = f"[[ignition]] {number}"
        row = _integer(f"{where}: row", entry.row)
        col = _integer(f"{where}: col", entry.col)
        _inside(where, row, col, grid)
        if (row, col) in nonflammable:
            _fail(where, f"cell (row {row}, col {col}) is nonflammable and cannot be ignited")
        ignitions.append(Ignition(row=row, col=col, time_s=_real(f"{where}: time_s", entry.time_s, low=0.0)))
    if not ignitions:
        _fail("[[ignition]]", "at least one ignition is required")
    return tuple(ignitions)


def _report_times(times: object, until_s: float | None) -> tuple[float, ...]:
    where = "[run] report_times_s"
    if isinstance(times, (str, bytes, Mapping)) or not hasattr(times, "__iter__"):
        _fail(where, f"must be an array of times in seconds, got {_describe(times)}")
    checked: list[float] = []
    for number, value in enumerate(times, start=1):
        time = _real(f"{where} {number}", value, low=0.0)
        if checked and time <= checked[-1]:
            _fail(f"{where} {number}", f"{time:g} is not after the previous {checked[-1]:g}; report times "
                                       "must be sorted and unique")  # fmt: skip
        # Past `until_s` the state of the fire is not simulated, so no map of it can be drawn.
        if until_s is not None and time > until_s:
            _fail(f"{where} {number}", f"{time:g} is after [run] until_s = {until_s:g}")
        checked.append(time)
    return tuple(checked)


# --- TOML -----------------------------------------------------------------------------------------------

# Keys of each table: (required, optional).
_TABLE_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "grid": (("rows", "cols", "cell_size_m"), ()),
    "fuel": (("model",), ()),
    "moisture": (_MOISTURE_KEYS, ()),
    "terrain": (("slope_deg", "aspect_deg"), ()),
    "nonflammable": (("cells",), ()),
    "run": ((), ("until_s", "report_times_s", "length_to_breadth")),
}
_ARRAY_KEYS: dict[str, tuple[str, ...]] = {
    "weather": tuple(f.name for f in fields(WeatherEntry)),
    "ignition": tuple(f.name for f in fields(Ignition)),
}
_REQUIRED_TOP = ("name", "grid", "fuel", "moisture", "terrain", "weather", "ignition")
_OPTIONAL_TOP = ("nonflammable", "run")


def _check_keys(where: str, table: Mapping[str, Any], required: tuple[str, ...], optional: tuple[str, ...]) -> None:
    unknown = [key for key in table if key not in required + optional]
    if unknown:
        expected = ", ".join(required + optional)
        _fail(where, f"unknown key{'s' * (len(unknown) > 1)} {', '.join(map(repr, unknown))} (expected: {expected})")
    missing = [key for key in required if key not in table]
    if missing:
        _fail(where, f"missing key{'s' * (len(missing) > 1)} {', '.join(map(repr, missing))}")


def _table(document: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    """The table `key` after checking its keys; an empty one if it is an optional table left out."""
    if key not in document:
        return {}
    table = document[key]
    if not isinstance(table, dict):
        _fail(key, f"must be a table [{key}], got {_describe(table)}")
    _check_keys(f"[{key}]", table, *_TABLE_KEYS[key])
    return table


def _array_of_tables(document: Mapping[str, Any], key: str) -> list[Mapping[str, Any]]:
    entries = document[key]
    if not isinstance(entries, list) or not all(isinstance(entry, dict) for entry in entries):
        _fail(key, f"must be an array of tables [[{key}]], got {_describe(entries)}")
    for number, entry in enumerate(entries, start=1):
        _check_keys(f"[[{key}]] {number}", entry, _ARRAY_KEYS[key], ())
    return entries


def _moisture_from(table: Mapping[str, Any]) -> FuelMoisture:
    # FuelMoisture would read the string "0.03" or the boolean true as a number; a file must not.
    values = {key: _real(f"[moisture] {key}", table[key]) for key in _MOISTURE_KEYS}
    try:
        return FuelMoisture(**values)
    except FireInputError as error:
        _fail(f"[moisture] {error.argument}", _reason(error))


def scenario_from_dict(document: Mapping[str, Any]) -> Scenario:
    """A scenario from a parsed TOML document (a dict as tomllib returns it)."""
    _check_keys("scenario", document, _REQUIRED_TOP, _OPTIONAL_TOP)
    grid = _table(document, "grid")
    terrain = _table(document, "terrain")
    run = _table(document, "run")
    cells = _table(document, "nonflammable").get("cells", [])
    if not isinstance(cells, list):
        _fail("[nonflammable] cells", f"must be an array of [row, col] pairs, got {_describe(cells)}")
    report_times = run.get("report_times_s", [])
    if not isinstance(report_times, list):
        _fail("[run] report_times_s", f"must be an array of times in seconds, got {_describe(report_times)}")
    return Scenario(
        name=document["name"],
        grid=Grid(**grid),
        fuel_model=_table(document, "fuel")["model"],
        moisture=_moisture_from(_table(document, "moisture")),
        terrain=Terrain(**terrain),
        weather=tuple(WeatherEntry(**entry) for entry in _array_of_tables(document, "weather")),
        ignitions=tuple(Ignition(**entry) for entry in _array_of_tables(document, "ignition")),
        nonflammable=tuple(cells),
        until_s=run.get("until_s"),
        report_times_s=tuple(report_times),
        length_to_breadth=run.get("length_to_breadth"),
    )


def load_scenario(source: str | os.PathLike[str]) -> Scenario:
    """The built-in scenario of this name, else the scenario in this TOML file.

    A string naming a built-in wins over a file of that name in the working directory; pass a path object
    (or "./paper-260") to mean the file.
    """
    if isinstance(source, str) and source in BUILTIN_SCENARIOS:
        return BUILTIN_SCENARIOS[source]
    path = Path(source)
    builtins = ", ".join(BUILTIN_SCENARIOS)
    if not path.exists():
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
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ScenarioError(f"scenario file {str(path)!r} is not valid TOML: {error}") from None
    try:
        return scenario_from_dict(document)
    except ScenarioError as error:
        raise ScenarioError(f"{path}: {error}") from None


def _toml_float(value: float) -> str:
    # repr is the shortest text that reads back as the same float, and is valid TOML for finite values.
    return repr(float(value))


def scenario_to_toml(scenario: Scenario) -> str:
    """The scenario as a TOML document that `load_scenario` reads back to an equal scenario."""
    grid, moisture, terrain = scenario.grid, scenario.moisture, scenario.terrain
    lines = [
        f'name = "{scenario.name}"',  # the name's characters need no escaping (see _NAME)
        "",
        "[grid]",
        f"rows = {grid.rows}",
        f"cols = {grid.cols}",
        f"cell_size_m = {_toml_float(grid.cell_size_m)}",
        "",
        "[fuel]",
        f"model = {scenario.fuel_model}",
        "",
        "[moisture]",
        *(f"{key} = {_toml_float(getattr(moisture, key))}" for key in _MOISTURE_KEYS),
        "",
        "[terrain]",
        f"slope_deg = {_toml_float(terrain.slope_deg)}",
        f"aspect_deg = {_toml_float(terrain.aspect_deg)}",
    ]
    for entry in scenario.weather:
        lines += ["", "[[weather]]", f"time_s = {_toml_float(entry.time_s)}",
                  f"wind_speed_mps = {_toml_float(entry.wind_speed_mps)}",
                  f"wind_from_deg = {_toml_float(entry.wind_from_deg)}"]  # fmt: skip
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
    return "\n".join(lines) + "\n"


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
