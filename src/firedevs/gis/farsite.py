"""FARSITE projects: the inputs (command) file ``.input`` and its RAWS weather stream ``.raws``, in SI units.

A FARSITE inputs file is a list of ``KEY: value`` switches (``#`` starts a comment line); a switch whose value
is a count (``FUEL_MOISTURES_DATA: 1``, ``RAWS: 7``) is followed by that many data lines.  The switch names
and formats are FARSITE's own (firelab/farsite, ``src/icf_def.h`` and ``src/icf_input.cpp``).  `read_farsite_input`
returns a `FarsiteProject`: the times in seconds since the project's start, moistures as fractions, the
weather as `RawsRecord` values (wind speed in m/s at the height the file gives it, temperature in degrees C,
relative humidity as a fraction), and every switch that firedevs' fire model does not use, grouped by the
feature it belongs to, in `FarsiteProject.ignored`, so that the caller can warn: nothing is dropped silently.
Switches that would change the fire and that firedevs cannot honour (other weather forms, custom fuels, gridded
winds, burn periods) are refused with a `DataFileError`.
"""

from __future__ import annotations

import enum
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import datetime, timedelta
from pathlib import Path, PureWindowsPath

from firedevs import units
from firedevs.errors import DataFileError, FiredevsError
from firedevs.fire import FuelMoisture, WindHeight

#: The fuel model code of FUEL_MOISTURES_DATA's default line: its moistures apply to every model without its own.
DEFAULT_FUEL_MODEL = 0
#: FARSITE holds a RAWS stream's last record for 6 hours (icf_def.h ``e_RAWS_ExtHr``, used by
#: ``ICF::RAWS_WeatherData``); a project may not end later than that.
RAWS_EXTENSION = timedelta(hours=6)


class RawsUnits(enum.Enum):
    """The units of a RAWS stream (``RAWS_UNITS``; FARSITE reads English when the switch is absent).

    English: degrees F, inches of rain, 20-ft wind in mph, elevation in feet.  Metric: degrees C, millimetres,
    10-m wind in km/h, elevation in metres (FARSITE ``icf_input.cpp`` ``RAWS_WeatherData`` converts a Metric
    wind to a 20-ft one by 0.62137 / 1.15, so a Metric wind is a 10-m wind).
    """

    ENGLISH = "English"
    METRIC = "Metric"


class FarsiteFeature(enum.Enum):
    """A part of FARSITE that firedevs' fire model does not have: its switches are read and reported, not used."""

    SPOTTING = "spotting"
    CROWN_FIRE = "crown fire"
    ACCELERATION = "fire acceleration"
    FUEL_MOISTURE_CONDITIONING = "dead fuel moisture conditioning by the weather stream"
    FRONT_RESOLUTION = "FARSITE's vector front resolution"
    BARRIER_FILL = "barrier filling"
    OUTPUT_REQUESTS = "FARSITE's output grids"
    PROCESSORS = "FARSITE's processor count"
    UNKNOWN = "unrecognised switches"


@dataclass(frozen=True)
class IgnoredFeature:
    """One FARSITE feature the project asks for (``active``) or configures, with the switches that name it."""

    feature: FarsiteFeature
    switches: tuple[str, ...]
    line: int  # the first line of the inputs file that names it (0 when no switch does)
    active: bool
    detail: str

    @property
    def message(self) -> str:
        state = "on" if self.active else "settings only"
        where = f"; {', '.join(self.switches)} from line {self.line}" if self.switches else ""
        return f"not modelled: {self.feature.value} ({state}{where}): {self.detail}"


@dataclass(frozen=True)
class ModelMoisture:
    """The initial moistures of one fuel model (``DEFAULT_FUEL_MODEL`` for all models without their own)."""

    fuel_model: int
    moisture: FuelMoisture  # fractions
    line: int


@dataclass(frozen=True)
class RawsRecord:
    """One hourly weather observation of a RAWS stream, in SI units."""

    time_s: float  # seconds since the project's start (negative before it)
    temperature_c: float
    relative_humidity: float  # fraction, 0..1
    precipitation_m: float  # over the hour
    wind_speed_mps: float  # at the stream's `WeatherStream.wind_height`
    wind_from_deg: float  # the direction the wind blows FROM, degrees clockwise from north, [0, 360)
    cloud_cover: float  # fraction, 0..1
    line: int  # in the stream's source file


@dataclass(frozen=True)
class WeatherStream:
    """A RAWS weather stream: where it came from, the station's elevation and its records in time order."""

    source: Path  # the .raws file, or the inputs file for a stream written inline
    units: RawsUnits  # as written in the file; the records are converted to SI
    elevation_m: float
    wind_height: WindHeight  # 20 ft for English streams, 10 m for Metric ones
    records: tuple[RawsRecord, ...]


@dataclass(frozen=True)
class SpottingSettings:
    """FARSITE's spotting switches (firedevs has no spotting: they are reported, not used)."""

    probability: float | None
    ignition_delay_s: float | None
    minimum_distance_m: float | None
    grid_resolution_m: float | None
    seed: int | None


@dataclass(frozen=True)
class FarsiteProject:
    """A FARSITE inputs file, read and converted to SI; `ignored` lists what firedevs' model does not use."""

    path: Path
    start: datetime  # FARSITE gives no year: it is the weather stream's
    end: datetime
    time_step_s: float
    visible_step_s: float | None  # FARSITE_VISIBLESTEP: the interval of its perimeter outputs
    distance_resolution_m: float | None
    perimeter_resolution_m: float | None
    acceleration_on: bool
    spotting: SpottingSettings
    foliar_moisture: float | None  # fraction
    crown_fire_method: str | None
    fuel_moistures: tuple[ModelMoisture, ...]
    weather: WeatherStream
    ignition_path: Path | None  # FARSITE_IGNITION_FILE, when the inputs file names one
    barrier_path: Path | None  # FARSITE_BARRIER_FILE
    ignored: tuple[IgnoredFeature, ...]

    @property
    def duration_s(self) -> float:
        return (self.end - self.start).total_seconds()

    def moisture_for(self, fuel_model: int) -> FuelMoisture:
        """The initial moistures of ``fuel_model``: its own line, else the default line (code 0)."""
        by_code = {m.fuel_model: m.moisture for m in self.fuel_moistures}
        if fuel_model in by_code:
            return by_code[fuel_model]
        if DEFAULT_FUEL_MODEL in by_code:
            return by_code[DEFAULT_FUEL_MODEL]
        raise DataFileError(
            f"{self.path}: FUEL_MOISTURES_DATA gives no moisture for fuel model {fuel_model} and no default line "
            f"(fuel model {DEFAULT_FUEL_MODEL})"
        )


# --- The switches -------------------------------------------------------------------------------------------

_SPOTTING = (
    "FARSITE_SPOT_PROBABILITY",
    "FARSITE_SPOT_IGNITION_DELAY",
    "FARSITE_MINIMUM_SPOT_DISTANCE",
    "FARSITE_SPOT_GRID_RESOLUTION",
    "SPOTTING_SEED",
)
_CROWN_FIRE = ("CROWN_FIRE_METHOD", "FOLIAR_MOISTURE_CONTENT")
_FRONT_RESOLUTION = ("FARSITE_DISTANCE_RES", "FARSITE_PERIMETER_RES", "FARSITE_MIN_IGNITION_VERTEX_DISTANCE")
# FARSITE's output grid switches (icf_def.h, "Output Grid Switches") and its secondary output interval.
_OUTPUT_REQUESTS = (
    "FARSITE_SECONDARY_VISIBLESTEP", "FLAMELENGTH", "SPREADRATE", "INTENSITY", "HEATAREA", "CROWNSTATE",
    "SOLARRADIATION", "FUELMOISTURE1", "FUELMOISTURE10", "FUELMOISTURE100", "FUELMOISTURE1000", "MIDFLAME",
    "HORIZRATE", "MAXSPREADDIR", "ELLIPSEDIM_A", "ELLIPSEDIM_B", "ELLIPSEDIM_C", "MAXSPOT", "MAXSPOT_DIR",
    "MAXSPOT_DX", "WINDDIRGRID", "WINDSPEEDGRID",
)  # fmt: skip
# Switches that change the fire and that firedevs cannot honour: refused rather than ignored.
_UNSUPPORTED = {
    "WEATHER_FILE": "daily weather (.wtr) streams are not supported: give the weather as a RAWS stream",
    "WEATHER_DATA": "daily weather data are not supported: give the weather as a RAWS stream",
    "WIND_FILE": "wind (.wnd) streams are not supported: give the weather as a RAWS stream",
    "WIND_DATA": "wind data are not supported: give the weather as a RAWS stream",
    "CUSTOM_FUELS_FILE": "custom fuel models are not supported",
    "CUSTOM_FUELS_DATA": "custom fuel models are not supported",
    "FARSITE_ATM_FILE": "gridded winds (.atm) are not supported",
    "GRIDDED_WINDS_GENERATE": "gridded winds are not supported",
    "GRIDDED_WINDS_DIRECTION_FILE": "gridded winds are not supported",
    "GRIDDED_WIND_SPEED_FILE": "gridded winds are not supported",
    "FARSITE_BURN_PERIODS": "burn periods are not supported",
    "ROS_ADJUST_FILE": "spread rate adjustment factors are not supported",
}
_RAWS_SWITCHES = ("RAWS_ELEVATION", "RAWS_UNITS", "RAWS")
_COUNTED = ("FUEL_MOISTURES_DATA", "RAWS")  # switches followed by as many data lines as their value says
_KNOWN = {
    "FARSITE_START_TIME", "FARSITE_END_TIME", "FARSITE_TIMESTEP", "FARSITE_VISIBLESTEP", "FARSITE_ACCELERATION_ON",
    "FARSITE_FILL_BARRIERS", "FUEL_MOISTURES_DATA", "FUEL_MOISTURE_FILE", "RAWS_FILE", "FARSITE_IGNITION_FILE",
    "FARSITE_BARRIER_FILE", "NUMBER_PROCESSORS", "CONDITIONING_PERIOD_END",
    *_SPOTTING, *_CROWN_FIRE, *_FRONT_RESOLUTION, *_OUTPUT_REQUESTS, *_RAWS_SWITCHES,
}  # fmt: skip
_HEADER = re.compile(r"^FARSITE INPUTS FILE VERSION\b", re.IGNORECASE)

# FARSITE's own bounds on a RAWS record, in English units (icf_input.cpp, ICF::CheckRAWSWeatherWind).
_RAWS_TEMPERATURE_F = (-50.0, 150.0)
_RAWS_PRECIPITATION_IN = (0.0, 10.0)
_RAWS_WIND_MPH = (0.0, 200.0)


# A RAWS record as read: its time, its SI values in `RawsRecord` field order, and its line.
_RawRecord = tuple[datetime, tuple[float, float, float, float, float, float], int]


@dataclass(frozen=True)
class _Switch:
    name: str
    value: str
    line: int
    data: tuple[tuple[int, str], ...]  # (line number, text) of the data lines that follow a counted switch


def _content_lines(path: Path) -> Iterator[tuple[int, str]]:
    try:
        text = path.read_text(encoding="latin-1")
    except OSError as error:
        raise DataFileError(f"{path}: cannot read the file ({error.strerror or error})") from error
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if line and not line.startswith("#"):
            yield number, line


def _switches(path: Path) -> dict[str, _Switch]:
    """The ``KEY: value`` switches of a FARSITE file, each with the data lines a counted switch owns."""
    found: dict[str, _Switch] = {}
    lines = list(_content_lines(path))
    index = 0
    while index < len(lines):
        number, line = lines[index]
        index += 1
        if number == lines[0][0] and _HEADER.match(line):
            continue
        name, colon, value = line.partition(":")
        name = name.strip().upper()
        if not colon or not re.fullmatch(r"[A-Z0-9_]+", name):
            raise DataFileError(f"{path}, line {number}: expected a 'SWITCH: value' line, got {line!r}")
        if name in _UNSUPPORTED:  # before its data lines, which would not parse as switches
            raise DataFileError(f"{path}, line {number}: {name}: {_UNSUPPORTED[name]}")
        if name in found:
            raise DataFileError(f"{path}, line {number}: {name} given twice (first on line {found[name].line})")
        value = value.strip()
        data: tuple[tuple[int, str], ...] = ()
        if name in _COUNTED:
            count = _integer(path, number, name, value, low=1)
            data = tuple(_take_data(lines[index : index + count]))
            if len(data) < count:
                raise DataFileError(
                    f"{path}, line {number}: {name}: {count} data lines announced, {len(data)} found before "
                    f"{'the next switch' if index + len(data) < len(lines) else 'the end of the file'}"
                )
            index += count
        found[name] = _Switch(name, value, number, data)
    return found


def _is_switch(text: str) -> bool:
    return re.match(r"^[A-Za-z_][A-Za-z0-9_]*\s*:", text) is not None


def _take_data(lines: list[tuple[int, str]]) -> Iterator[tuple[int, str]]:
    for item in lines:
        if _is_switch(item[1]):
            return
        yield item


def _number(path: Path, line: int, what: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise DataFileError(f"{path}, line {line}: {what}: expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise DataFileError(f"{path}, line {line}: {what}: expected a finite number, got {text!r}")
    return value


def _integer(path: Path, line: int, what: str, text: str, *, low: int | None = None) -> int:
    if not re.fullmatch(r"[+-]?\d+", text.strip()):
        raise DataFileError(f"{path}, line {line}: {what}: expected a whole number, got {text!r}")
    value = int(text)
    if low is not None and value < low:
        raise DataFileError(f"{path}, line {line}: {what}: expected a whole number of at least {low}, got {value}")
    return value


def _fields(path: Path, line: int, what: str, text: str, count: int) -> list[str]:
    fields = text.split()
    if len(fields) != count:
        raise DataFileError(f"{path}, line {line}: {what}: expected {count} values, got {len(fields)}: {text!r}")
    return fields


def _in_range(path: Path, line: int, what: str, value: float, low: float, high: float, unit: str) -> float:
    if not low <= value <= high:
        raise DataFileError(f"{path}, line {line}: {what}: expected {low:g} to {high:g} {unit}, got {value:g}")
    return value


# --- Times ----------------------------------------------------------------------------------------------------


def _month_day_hhmm(path: Path, line: int, what: str, fields: list[str]) -> tuple[int, int, int, int]:
    month = _integer(path, line, f"{what} month", fields[0])
    day = _integer(path, line, f"{what} day", fields[1])
    hhmm = _integer(path, line, f"{what} time (HHMM)", fields[2])
    hour, minute = divmod(hhmm, 100)
    if not (1 <= month <= 12 and 1 <= day <= 31 and 0 <= hour <= 23 and 0 <= minute <= 59 and hhmm >= 0):
        raise DataFileError(
            f"{path}, line {line}: {what}: expected 'MM DD HHMM' (month 1-12, day 1-31, time 0000-2359), "
            f"got {' '.join(fields)!r}"
        )
    return month, day, hour, minute


def _datetime(path: Path, line: int, what: str, year: int, month: int, day: int, hour: int, minute: int) -> datetime:
    try:
        return datetime(year, month, day, hour, minute)
    except ValueError as error:
        raise DataFileError(f"{path}, line {line}: {what}: {error} ({year}-{month:02d}-{day:02d})") from None


def _project_time(path: Path, switch: _Switch, year: int) -> tuple[int, int, int, int, int]:
    fields = _fields(path, switch.line, switch.name, switch.value, 3)
    return (year, *_month_day_hhmm(path, switch.line, switch.name, fields))


# --- RAWS -----------------------------------------------------------------------------------------------------


def _raws_stream(path: Path, switches: dict[str, _Switch]) -> tuple[RawsUnits, float, list[_RawRecord]]:
    """The units, elevation (m) and raw records (datetime, SI values, line) of a RAWS stream's switches."""
    raws = switches["RAWS"]
    units_switch = switches.get("RAWS_UNITS")
    raws_units = RawsUnits.ENGLISH
    if units_switch is not None:
        by_name = {u.value.lower(): u for u in RawsUnits}
        if units_switch.value.lower() not in by_name:
            raise DataFileError(
                f"{path}, line {units_switch.line}: RAWS_UNITS: expected English or Metric, got {units_switch.value!r}"
            )
        raws_units = by_name[units_switch.value.lower()]
    elevation = switches.get("RAWS_ELEVATION")
    if elevation is None:
        raise DataFileError(f"{path}: the RAWS stream (line {raws.line}) has no RAWS_ELEVATION switch")
    elevation_value = _number(path, elevation.line, "RAWS_ELEVATION", elevation.value)
    elevation_m = elevation_value * (units.M_PER_FT if raws_units is RawsUnits.ENGLISH else 1.0)
    records = []
    for line, text in raws.data:
        what = "RAWS record"
        fields = _fields(path, line, f"{what} (year month day HHMM temp humid ppt wspeed wdir cloud)", text, 10)
        year = _integer(path, line, f"{what} year", fields[0])
        month, day, hour, minute = _month_day_hhmm(path, line, what, fields[1:4])
        when = _datetime(path, line, what, year, month, day, hour, minute)
        temperature, humidity, precipitation, wind, direction, cloud = (
            _number(path, line, f"{what} {name}", value)
            for name, value in zip(("temp", "humid", "ppt", "wspeed", "wdir", "cloud"), fields[4:], strict=True)
        )
        if raws_units is RawsUnits.ENGLISH:
            _in_range(path, line, f"{what} temp", temperature, *_RAWS_TEMPERATURE_F, "deg F")
            _in_range(path, line, f"{what} ppt", precipitation, *_RAWS_PRECIPITATION_IN, "inches")
            _in_range(path, line, f"{what} wspeed", wind, *_RAWS_WIND_MPH, "mph")
            temperature_c = float(units.fahrenheit_to_celsius(temperature))
            precipitation_m = precipitation * units.M_PER_INCH
            wind_mps = wind * units.MPS_PER_MPH
        else:
            low_c, high_c = (float(units.fahrenheit_to_celsius(t)) for t in _RAWS_TEMPERATURE_F)
            _in_range(path, line, f"{what} temp", temperature, low_c, high_c, "deg C")
            high_mm = _RAWS_PRECIPITATION_IN[1] * units.M_PER_INCH / units.M_PER_MM
            _in_range(path, line, f"{what} ppt", precipitation, 0.0, high_mm, "mm")
            high_kmh = _RAWS_WIND_MPH[1] * units.MPS_PER_MPH / units.MPS_PER_KMH
            _in_range(path, line, f"{what} wspeed", wind, 0.0, high_kmh, "km/h")
            temperature_c = temperature
            precipitation_m = precipitation * units.M_PER_MM
            wind_mps = wind * units.MPS_PER_KMH
        _in_range(path, line, f"{what} humid", humidity, 0.0, 100.0, "%")
        _in_range(path, line, f"{what} wdir", direction, 0.0, 360.0, "degrees")
        _in_range(path, line, f"{what} cloud", cloud, 0.0, 100.0, "%")
        values = (
            temperature_c,
            float(units.percent_to_fraction(humidity)),
            precipitation_m,
            wind_mps,
            direction % 360.0,
            float(units.percent_to_fraction(cloud)),
        )
        if records and when <= records[-1][0]:
            raise DataFileError(
                f"{path}, line {line}: RAWS record at {when:%Y-%m-%d %H:%M}: expected a time after the previous "
                f"record's ({records[-1][0]:%Y-%m-%d %H:%M}, line {records[-1][2]}): records out of order"
            )
        records.append((when, values, line))
    return raws_units, elevation_m, records


def _resolve_beside(input_path: Path, line: int, switch: str, given: str) -> Path:
    """The file a switch names: as given (relative to the inputs file's folder), else its name beside it.

    FARSITE projects often name files by paths of the machine they were made on (``$scriptRoot/...``, a
    Windows drive); the file is then looked for beside the inputs file under the same name.
    """
    candidates = [input_path.parent / given]
    name = PureWindowsPath(given).name  # splits on both / and \
    if name:
        candidates.append(input_path.parent / name)
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise DataFileError(
        f"{input_path}, line {line}: {switch}: {given!r} does not exist, nor {name!r} beside the inputs file"
    )


def _raws_file(path: Path) -> tuple[RawsUnits, float, list[_RawRecord]]:
    """The stream of a ``.raws`` file: (units, elevation in m, raw records)."""
    switches = _switches(path)
    extra = sorted(set(switches) - set(_RAWS_SWITCHES))
    if extra:
        first = min(switches[name].line for name in extra)
        raise DataFileError(f"{path}, line {first}: expected only RAWS_ELEVATION, RAWS_UNITS and RAWS, got {extra[0]}")
    if "RAWS" not in switches:
        raise DataFileError(f"{path}: expected a 'RAWS: n' switch followed by n weather records, found none")
    return _raws_stream(path, switches)


def _weather_stream(
    source: Path, raws_units: RawsUnits, elevation_m: float, raw_records: list[_RawRecord], start: datetime
) -> WeatherStream:
    return WeatherStream(
        source=source,
        units=raws_units,
        elevation_m=elevation_m,
        wind_height=WindHeight.TWENTY_FOOT if raws_units is RawsUnits.ENGLISH else WindHeight.TEN_METRE,
        records=tuple(RawsRecord((when - start).total_seconds(), *values, line) for when, values, line in raw_records),
    )


def read_raws(path: str | Path, start: datetime) -> WeatherStream:
    """Read a ``.raws`` weather stream, its record times in seconds since ``start``.

    Raises `DataFileError` naming the file and the line of a bad record, records out of order, unknown
    ``RAWS_UNITS`` or a missing ``RAWS_ELEVATION``.
    """
    path = Path(path)
    return _weather_stream(path, *_raws_file(path), start)


# --- Fuel moistures -------------------------------------------------------------------------------------------


def _moisture_lines(path: Path, lines: tuple[tuple[int, str], ...]) -> tuple[ModelMoisture, ...]:
    moistures: dict[int, ModelMoisture] = {}
    for line, text in lines:
        what = "fuel moisture line (model 1h 10h 100h herb woody, percent)"
        fields = _fields(path, line, what, text, 6)
        model = _integer(path, line, "fuel moisture model code", fields[0], low=0)
        percents = [_number(path, line, f"fuel moisture of model {model}", value) for value in fields[1:]]
        if model in moistures:
            first = moistures[model].line
            raise DataFileError(f"{path}, line {line}: fuel model {model} given twice (first on line {first})")
        try:
            moisture = FuelMoisture(*(float(units.percent_to_fraction(p)) for p in percents))
        except FiredevsError as error:
            raise DataFileError(f"{path}, line {line}: fuel model {model}: {error}") from None
        moistures[model] = ModelMoisture(model, moisture, line)
    return tuple(moistures.values())


def _fuel_moisture_file(path: Path) -> tuple[ModelMoisture, ...]:
    """A FARSITE ``.fms`` file: one 'model 1h 10h 100h herb woody' line (percent) per fuel model."""
    lines = tuple(_content_lines(path))
    if not lines:
        raise DataFileError(f"{path}: expected fuel moisture lines ('model 1h 10h 100h herb woody', percent), "
                            "found none")  # fmt: skip
    return _moisture_lines(path, lines)


# --- The inputs file ------------------------------------------------------------------------------------------


def _ignored(switches: dict[str, _Switch], acceleration_on: bool, spotting: SpottingSettings) -> list[IgnoredFeature]:
    def named(names: tuple[str, ...] | list[str]) -> tuple[tuple[str, ...], int]:
        present = tuple(n for n in names if n in switches)
        return present, min((switches[n].line for n in present), default=0)

    groups: list[IgnoredFeature] = []

    def add(feature: FarsiteFeature, names, active: bool, detail: str) -> None:
        present, line = named(names)
        if present or active:
            groups.append(IgnoredFeature(feature, present, line, active, detail))

    add(
        FarsiteFeature.SPOTTING,
        _SPOTTING,
        bool(spotting.probability),
        "firedevs has no ember spotting; no spot fires will start",
    )
    add(
        FarsiteFeature.CROWN_FIRE,
        _CROWN_FIRE,
        "CROWN_FIRE_METHOD" in switches,
        "firedevs models surface fire only; the canopy layers and foliar moisture are not used",
    )
    add(
        FarsiteFeature.ACCELERATION,
        ("FARSITE_ACCELERATION_ON",),
        acceleration_on,
        "firedevs spreads at the steady-state rate from ignition",
    )
    add(
        FarsiteFeature.FUEL_MOISTURE_CONDITIONING,
        ("CONDITIONING_PERIOD_END",),
        True,
        "FARSITE conditions the dead fuel moistures with the RAWS temperature, humidity, rain and cloud cover "
        "(Nelson 2000, see docs/farsite.md); firedevs holds them at FUEL_MOISTURES_DATA",
    )
    add(
        FarsiteFeature.FRONT_RESOLUTION,
        _FRONT_RESOLUTION,
        False,
        "the cellular model's resolution is the landscape's cell size",
    )
    fill = switches.get("FARSITE_FILL_BARRIERS")
    add(
        FarsiteFeature.BARRIER_FILL,
        ("FARSITE_FILL_BARRIERS",),
        fill is not None and fill.value not in ("0", ""),
        "barrier polygons are rasterized whole (interior included) whatever this switch says",
    )
    add(FarsiteFeature.OUTPUT_REQUESTS, _OUTPUT_REQUESTS, False, "firedevs writes its own outputs")
    add(FarsiteFeature.PROCESSORS, ("NUMBER_PROCESSORS",), False, "no effect on the result")
    unknown = sorted(set(switches) - _KNOWN, key=lambda n: switches[n].line)
    add(FarsiteFeature.UNKNOWN, unknown, bool(unknown), "switches firedevs does not know")
    return groups


def _optional_number(path: Path, switches: dict[str, _Switch], name: str, factor: float = 1.0) -> float | None:
    switch = switches.get(name)
    if switch is None or switch.value == "":
        return None
    return _number(path, switch.line, name, switch.value) * factor


def read_farsite_input(path: str | Path) -> FarsiteProject:
    """Read a FARSITE inputs file and its weather stream (inline ``RAWS:`` or the ``RAWS_FILE`` it names).

    Raises `DataFileError` naming the file, the line and what was expected: a file without a weather stream,
    a bad or out-of-order RAWS record, unknown units, a start or end that is no date, an end before the start,
    a switch that firedevs cannot honour (``WIND_FILE``, ``WEATHER_FILE``, custom fuels, gridded winds...).
    """
    path = Path(path)
    switches = _switches(path)

    # The weather stream: written inline, or in the file RAWS_FILE names.
    raws_file = switches.get("RAWS_FILE")
    if raws_file is not None and "RAWS" in switches:
        raise DataFileError(
            f"{path}, line {raws_file.line}: expected one weather stream, got RAWS_FILE and inline RAWS data "
            f"(line {switches['RAWS'].line})"
        )
    if raws_file is not None:
        source = _resolve_beside(path, raws_file.line, "RAWS_FILE", raws_file.value)
        raws_units, elevation_m, raw_records = _raws_file(source)
    elif "RAWS" in switches:
        source = path
        raws_units, elevation_m, raw_records = _raws_stream(path, switches)
    else:
        raise DataFileError(
            f"{path}: expected a weather stream (a RAWS_FILE switch, or RAWS_ELEVATION, RAWS_UNITS and "
            f"'RAWS: n' with n records), found none"
        )

    # Times: FARSITE gives month, day and HHMM; the year is the weather stream's.
    for name in ("FARSITE_START_TIME", "FARSITE_END_TIME", "FARSITE_TIMESTEP"):
        if name not in switches:
            raise DataFileError(f"{path}: expected a {name} switch, found none")
    first_time, last_time = raw_records[0][0], raw_records[-1][0]
    start_switch = switches["FARSITE_START_TIME"]
    start = None
    for year in (first_time.year, first_time.year + 1):
        candidate = _datetime(path, start_switch.line, start_switch.name, *_project_time(path, start_switch, year))
        if first_time <= candidate <= last_time:
            start = candidate
            break
    if start is None:
        raise DataFileError(
            f"{path}, line {start_switch.line}: FARSITE_START_TIME {start_switch.value!r}: expected a time within "
            f"the weather stream of {source} ({first_time:%m %d %H%M} to {last_time:%m %d %H%M})"
        )
    end_switch = switches["FARSITE_END_TIME"]
    end = _datetime(path, end_switch.line, end_switch.name, *_project_time(path, end_switch, start.year))
    if end <= start:  # FARSITE_END_TIME names no year: an end before the start is in the next year
        end = _datetime(path, end_switch.line, end_switch.name, *_project_time(path, end_switch, start.year + 1))
    if end > last_time + RAWS_EXTENSION:
        raise DataFileError(
            f"{path}, line {end_switch.line}: FARSITE_END_TIME {end_switch.value!r}: expected a time after the start "
            f"({start:%m %d %H%M}) and at most {RAWS_EXTENSION.total_seconds() / 3600:g} h after the last record of "
            f"the weather stream {source} ({last_time:%m %d %H%M}), got {end:%Y-%m-%d %H:%M}"
        )
    step = switches["FARSITE_TIMESTEP"]
    time_step_s = _number(path, step.line, step.name, step.value) * units.S_PER_MIN
    if time_step_s <= 0:
        raise DataFileError(f"{path}, line {step.line}: FARSITE_TIMESTEP: expected a positive number of minutes")

    weather = _weather_stream(source, raws_units, elevation_m, raw_records, start)

    # Fuel moistures: inline, or in the .fms file FUEL_MOISTURE_FILE names.
    fms_file = switches.get("FUEL_MOISTURE_FILE")
    if fms_file is not None and "FUEL_MOISTURES_DATA" in switches:
        raise DataFileError(f"{path}, line {fms_file.line}: expected one of FUEL_MOISTURE_FILE and FUEL_MOISTURES_DATA")
    if fms_file is not None:
        fuel_moistures = _fuel_moisture_file(_resolve_beside(path, fms_file.line, fms_file.name, fms_file.value))
    elif "FUEL_MOISTURES_DATA" in switches:
        fuel_moistures = _moisture_lines(path, switches["FUEL_MOISTURES_DATA"].data)
    else:
        raise DataFileError(f"{path}: expected FUEL_MOISTURES_DATA (or FUEL_MOISTURE_FILE), found neither")

    acceleration = switches.get("FARSITE_ACCELERATION_ON")
    acceleration_on = False
    if acceleration is not None:
        acceleration_on = _integer(path, acceleration.line, acceleration.name, acceleration.value) != 0
    seed = switches.get("SPOTTING_SEED")
    spotting = SpottingSettings(
        probability=_optional_number(path, switches, "FARSITE_SPOT_PROBABILITY"),
        ignition_delay_s=_optional_number(path, switches, "FARSITE_SPOT_IGNITION_DELAY", units.S_PER_MIN),
        minimum_distance_m=_optional_number(path, switches, "FARSITE_MINIMUM_SPOT_DISTANCE"),
        grid_resolution_m=_optional_number(path, switches, "FARSITE_SPOT_GRID_RESOLUTION"),
        seed=None if seed is None else _integer(path, seed.line, seed.name, seed.value),
    )
    foliar = _optional_number(path, switches, "FOLIAR_MOISTURE_CONTENT")
    crown = switches.get("CROWN_FIRE_METHOD")
    ignition = switches.get("FARSITE_IGNITION_FILE")
    barrier = switches.get("FARSITE_BARRIER_FILE")
    return FarsiteProject(
        path=path,
        start=start,
        end=end,
        time_step_s=time_step_s,
        visible_step_s=_optional_number(path, switches, "FARSITE_VISIBLESTEP", units.S_PER_MIN),
        distance_resolution_m=_optional_number(path, switches, "FARSITE_DISTANCE_RES"),
        perimeter_resolution_m=_optional_number(path, switches, "FARSITE_PERIMETER_RES"),
        acceleration_on=acceleration_on,
        spotting=spotting,
        foliar_moisture=None if foliar is None else float(units.percent_to_fraction(foliar)),
        crown_fire_method=None if crown is None else crown.value,
        fuel_moistures=fuel_moistures,
        weather=weather,
        ignition_path=None if ignition is None else _resolve_beside(path, ignition.line, ignition.name, ignition.value),
        barrier_path=None if barrier is None else _resolve_beside(path, barrier.line, barrier.name, barrier.value),
        ignored=tuple(_ignored(switches, acceleration_on, spotting)),
    )
