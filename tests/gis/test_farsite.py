"""FARSITE inputs files and RAWS streams: the real flatland project, tiny files written here, and bad input.

The expected values are written by hand from the files' text and the definitions of the units (3 mph is
3 x 1609.344 m / 3600 s = 1.34112 m/s exactly; 77 degF is 25 degC), not computed by the reader's arithmetic.
"""

from __future__ import annotations

from datetime import datetime
from pathlib import Path

import numpy as np
import pytest
import rasterio

from firedevs import units
from firedevs.errors import DataFileError
from firedevs.fire import WindHeight
from firedevs.gis.farsite import FarsiteFeature, FarsiteProject, RawsUnits, read_farsite_input, read_raws

from .rasters import NO_SHARED_DATA, find_shared_data

FLATLAND_RUNS = find_shared_data("farsite-flatland")  # the project's inputs and FARSITE's outputs
FLATLAND = FLATLAND_RUNS / "inputs" if FLATLAND_RUNS else None
needs_flatland = pytest.mark.skipif(FLATLAND is None, reason=f"reference data farsite-flatland {NO_SHARED_DATA}")

# Exact by the definitions of the mile and the hour; rel 1e-12 allows only the float rounding of the product.
MPS_3_MPH = 1.34112
EXACT = 1e-12

RAWS_7H = """RAWS_ELEVATION: 500
RAWS_UNITS: English
RAWS: 3
2013 4 26 1200 77 25 0.00 3 0 25
2013 4 26 1300 68 40 0.10 6 90 50
2013 4 26 1400 59 60 0.00 0 360 100
"""


def _input(body: str, *, raws: str | None = "RAWS_FILE: weather.raws\n") -> str:
    head = "FARSITE INPUTS FILE VERSION 1.0\nFARSITE_START_TIME: 04 26 1200\nFARSITE_END_TIME: 04 26 1400\n"
    head += "FARSITE_TIMESTEP: 30\nFUEL_MOISTURES_DATA: 1\n0 3 4 6 70 100\n"
    return head + (raws or "") + body


def _project(
    tmp_path: Path, body: str = "", *, raws_text: str = RAWS_7H, raws: str | None = "RAWS_FILE: weather.raws\n"
) -> FarsiteProject:
    (tmp_path / "weather.raws").write_text(raws_text)
    path = tmp_path / "project.input"
    path.write_text(_input(body, raws=raws))
    return read_farsite_input(path)


# --- The real FARSITE flatland project ---------------------------------------------------------------------


@needs_flatland
@pytest.mark.parametrize("path", sorted(FLATLAND.glob("*.input")) if FLATLAND else [], ids=lambda p: p.name)
def test_every_flatland_input_reads(path: Path) -> None:
    project = read_farsite_input(path)
    assert project.start == datetime(2013, 4, 26, 12, 0)
    assert project.duration_s == 6 * 3600
    assert project.time_step_s == 3600
    assert project.distance_resolution_m == 30.0 and project.perimeter_resolution_m == 60.0
    assert project.acceleration_on
    assert project.spotting.probability == 0.05 and project.spotting.seed == 253
    assert project.foliar_moisture == pytest.approx(1.0, rel=EXACT)
    assert project.crown_fire_method == "Finney"
    moisture = project.moisture_for(1)  # fuel model 1 takes the default line (code 0)
    np.testing.assert_allclose(
        [moisture.dead_1h, moisture.dead_10h, moisture.dead_100h, moisture.live_herb, moisture.live_woody],
        [0.03, 0.04, 0.06, 0.70, 1.00],
        rtol=EXACT,
    )
    # RAWS_FILE names a $scriptRoot path: the stream is the file of that name beside the inputs file.
    weather = project.weather
    assert weather.source.parent == path.parent and weather.source.suffix == ".raws"
    assert weather.units is RawsUnits.ENGLISH and weather.wind_height is WindHeight.TWENTY_FOOT
    times = [r.time_s for r in weather.records]
    assert times == [3600.0 * k for k in range(len(times))]
    ignored = {i.feature for i in project.ignored if i.active}
    assert {FarsiteFeature.SPOTTING, FarsiteFeature.CROWN_FIRE, FarsiteFeature.ACCELERATION} <= ignored
    assert FarsiteFeature.FUEL_MOISTURE_CONDITIONING in ignored
    assert not any(i.feature is FarsiteFeature.UNKNOWN for i in project.ignored)


@needs_flatland
@pytest.mark.parametrize(("run", "wind_from_deg"), [("3mph0deg7hr", 0.0), ("3mph60deg7hr", 60.0)])
def test_flatland_steady_winds(run: str, wind_from_deg: float) -> None:
    weather = read_farsite_input(FLATLAND / f"flatland_{run}_RAWS.input").weather
    assert weather.elevation_m == pytest.approx(500 * 0.3048, rel=EXACT)
    assert len(weather.records) == 7
    for record in weather.records:
        assert record.wind_speed_mps == pytest.approx(MPS_3_MPH, rel=EXACT)
        assert record.wind_from_deg == wind_from_deg
        assert record.temperature_c == pytest.approx(25.0, rel=EXACT)  # 77 degF
        assert record.relative_humidity == pytest.approx(0.25, rel=EXACT)
        assert record.cloud_cover == pytest.approx(0.25, rel=EXACT)
        assert record.precipitation_m == 0.0


@needs_flatland
def test_flatland_clockwise_winds_turn_60_degrees_an_hour() -> None:
    weather = read_farsite_input(FLATLAND / "flatland_clockwise1hr_RAWS.input").weather
    assert [r.wind_from_deg for r in weather.records] == [180.0, 240.0, 300.0, 0.0, 60.0, 120.0, 180.0]
    three_hourly = read_farsite_input(FLATLAND / "flatland_clockwise3hr_RAWS.input").weather
    assert len(three_hourly.records) == 21  # the stream runs past the project's end: kept whole
    assert [r.wind_from_deg for r in three_hourly.records[:7]] == [180.0] * 3 + [240.0] * 3 + [300.0]


# --- Tiny files ------------------------------------------------------------------------------------------------


def test_english_stream_in_si(tmp_path: Path) -> None:
    project = _project(tmp_path)
    assert project.time_step_s == 1800.0
    assert project.duration_s == 7200.0
    second, third = project.weather.records[1], project.weather.records[2]
    assert second.time_s == 3600.0
    assert second.temperature_c == pytest.approx(20.0, rel=EXACT)  # 68 degF
    assert second.relative_humidity == pytest.approx(0.40, rel=EXACT)
    assert second.precipitation_m == pytest.approx(0.00254, rel=EXACT)  # 0.1 inch
    assert second.wind_speed_mps == pytest.approx(2 * MPS_3_MPH, rel=EXACT)
    assert second.wind_from_deg == 90.0
    assert third.wind_from_deg == 0.0  # 360 is north
    assert third.cloud_cover == 1.0 and third.line == 6


def test_metric_stream_inline_in_the_inputs_file(tmp_path: Path) -> None:
    inline = "RAWS_ELEVATION: 1200\nRAWS_UNITS: Metric\nRAWS: 2\n2020 7 1 1130 30.5 15 2.5 18 270 0\n"
    inline += "2020 7 1 1330 31 12 0 36 280 0\n"
    path = tmp_path / "metric.input"
    path.write_text(
        "FARSITE_START_TIME: 07 01 1200\nFARSITE_END_TIME: 07 01 1300\nFARSITE_TIMESTEP: 60\n"
        "FUEL_MOISTURES_DATA: 1\n0 3 4 6 70 100\n" + inline
    )
    project = read_farsite_input(path)
    weather = project.weather
    assert weather.units is RawsUnits.METRIC and weather.source == path
    # FARSITE's Metric winds are 10-m winds (icf_input.cpp converts them to 20 ft by 1.15): kept at 10 m.
    assert weather.wind_height is WindHeight.TEN_METRE
    assert weather.elevation_m == 1200.0
    first = weather.records[0]
    assert first.time_s == -1800.0  # 11:30, half an hour before the start
    assert first.temperature_c == 30.5
    assert first.precipitation_m == pytest.approx(0.0025, rel=EXACT)
    assert first.wind_speed_mps == pytest.approx(5.0, rel=EXACT)  # 18 km/h
    assert weather.records[1].wind_speed_mps == pytest.approx(10.0, rel=EXACT)


def test_crlf_lines_comments_and_a_per_model_moisture(tmp_path: Path) -> None:
    (tmp_path / "weather.raws").write_text(RAWS_7H.replace("\n", "\r\n"))
    path = tmp_path / "crlf.input"
    body = _input("# a comment\r\nFARSITE_ACCELERATION_ON: 0\r\n").replace("\n", "\r\n")
    body = body.replace("FUEL_MOISTURES_DATA: 1\r\n", "FUEL_MOISTURES_DATA: 2\r\n2 5 6 8 90 120\r\n")
    path.write_text(body, newline="")
    project = read_farsite_input(path)
    assert project.moisture_for(2).dead_1h == pytest.approx(0.05, rel=EXACT)
    assert project.moisture_for(7).dead_1h == pytest.approx(0.03, rel=EXACT)  # the default line
    assert not project.acceleration_on
    assert not any(i.feature is FarsiteFeature.ACCELERATION and i.active for i in project.ignored)


def test_fuel_moisture_file(tmp_path: Path) -> None:
    (tmp_path / "weather.raws").write_text(RAWS_7H)
    (tmp_path / "moist.fms").write_text("1 6 7 8 60 90\n")
    path = tmp_path / "fms.input"
    path.write_text(
        "FARSITE_START_TIME: 04 26 1200\nFARSITE_END_TIME: 04 26 1300\nFARSITE_TIMESTEP: 60\n"
        "FUEL_MOISTURE_FILE: C:\\farsite\\moist.fms\nRAWS_FILE: weather.raws\n"
    )
    project = read_farsite_input(path)
    assert project.moisture_for(1).dead_10h == pytest.approx(0.07, rel=EXACT)
    with pytest.raises(DataFileError, match="no moisture for fuel model 2"):
        project.moisture_for(2)


def test_unknown_switches_are_reported_not_dropped(tmp_path: Path) -> None:
    project = _project(tmp_path, "SOME_NEW_SWITCH: 3\n")
    unknown = [i for i in project.ignored if i.feature is FarsiteFeature.UNKNOWN]
    assert len(unknown) == 1 and unknown[0].switches == ("SOME_NEW_SWITCH",) and unknown[0].line == 8
    assert "SOME_NEW_SWITCH" in unknown[0].message


NOT_MODELLED = {
    "FARSITE_SPOT_PROBABILITY: 0.1": FarsiteFeature.SPOTTING,
    "FARSITE_SPOT_IGNITION_DELAY: 5": FarsiteFeature.SPOTTING,
    "SPOTTING_SEED: 7": FarsiteFeature.SPOTTING,
    "CROWN_FIRE_METHOD: ScottReinhardt": FarsiteFeature.CROWN_FIRE,
    "FOLIAR_MOISTURE_CONTENT: 90": FarsiteFeature.CROWN_FIRE,
    "FARSITE_ACCELERATION_ON: 1": FarsiteFeature.ACCELERATION,
    "CONDITIONING_PERIOD_END: 04 26 1100": FarsiteFeature.FUEL_MOISTURE_CONDITIONING,
    "FARSITE_DISTANCE_RES: 30": FarsiteFeature.FRONT_RESOLUTION,
    "FARSITE_MIN_IGNITION_VERTEX_DISTANCE: 15": FarsiteFeature.FRONT_RESOLUTION,
    "FARSITE_FILL_BARRIERS: 1": FarsiteFeature.BARRIER_FILL,
    "FARSITE_SECONDARY_VISIBLESTEP: 30": FarsiteFeature.OUTPUT_REQUESTS,
    "HEATAREA:": FarsiteFeature.OUTPUT_REQUESTS,
    "NUMBER_PROCESSORS: 4": FarsiteFeature.PROCESSORS,
}


@pytest.mark.parametrize("line", NOT_MODELLED)
def test_every_switch_not_modelled_is_reported(tmp_path: Path, line: str) -> None:
    project = _project(tmp_path, line + "\n")
    name = line.partition(":")[0]
    reported = [i for i in project.ignored if name in i.switches]
    assert [i.feature for i in reported] == [NOT_MODELLED[line]] and reported[0].line == 8


def test_a_project_over_the_new_year(tmp_path: Path) -> None:
    (tmp_path / "weather.raws").write_text(
        "RAWS_ELEVATION: 10\nRAWS: 3\n2019 12 31 2200 50 30 0 5 0 0\n2019 12 31 2300 50 30 0 5 0 0\n"
        "2020 1 1 0000 50 30 0 5 0 0\n"
    )
    path = tmp_path / "newyear.input"
    path.write_text(
        "FARSITE_START_TIME: 12 31 2300\nFARSITE_END_TIME: 01 01 0100\nFARSITE_TIMESTEP: 60\n"
        "FUEL_MOISTURES_DATA: 1\n0 3 4 6 70 100\nRAWS_FILE: weather.raws\n"
    )
    project = read_farsite_input(path)
    assert project.start == datetime(2019, 12, 31, 23) and project.end == datetime(2020, 1, 1, 1)
    assert [r.time_s for r in project.weather.records] == [-3600.0, 0.0, 3600.0]
    assert project.weather.units is RawsUnits.ENGLISH  # FARSITE's default when RAWS_UNITS is absent


def test_read_raws_alone(tmp_path: Path) -> None:
    (tmp_path / "w.raws").write_text(RAWS_7H)
    stream = read_raws(tmp_path / "w.raws", datetime(2013, 4, 26, 13))
    assert [r.time_s for r in stream.records] == [-3600.0, 0.0, 3600.0]


# --- Bad input ---------------------------------------------------------------------------------------------------


def test_no_weather_stream(tmp_path: Path) -> None:
    with pytest.raises(DataFileError, match=r"project\.input: expected a weather stream"):
        _project(tmp_path, raws=None)


@pytest.mark.parametrize(
    ("bad_line", "expected"),
    [
        ("2013 4 26 1300 77 25 0.00 3 0", r"line 5: RAWS record .*expected 10 values, got 9"),
        ("2013 4 26 1300 77 25 0.00 three 0 25", r"line 5: RAWS record wspeed: expected a number, got 'three'"),
        ("2013 4 26 1290 77 25 0.00 3 0 25", r"line 5: RAWS record: expected 'MM DD HHMM'"),
        ("2013 4 31 1300 77 25 0.00 3 0 25", r"line 5: RAWS record: day is out of range"),
        ("2013 4 26 1300 77 125 0.00 3 0 25", r"line 5: RAWS record humid: expected 0 to 100 %, got 125"),
        ("2013 4 26 1300 77 25 0.00 -3 0 25", r"line 5: RAWS record wspeed: expected 0 to 200 mph"),
        ("2013 4 26 1100 77 25 0.00 3 0 25", r"line 5: .*records out of order"),
    ],
)
def test_a_bad_raws_line_names_the_file_and_line(tmp_path: Path, bad_line: str, expected: str) -> None:
    lines = RAWS_7H.splitlines()
    lines[4] = bad_line
    with pytest.raises(DataFileError, match=r"weather\.raws, " + expected):
        _project(tmp_path, raws_text="\n".join(lines) + "\n")


@pytest.mark.parametrize(
    ("raws_text", "expected"),
    [
        (RAWS_7H.replace("English", "Imperial"), r"line 2: RAWS_UNITS: expected English or Metric, got 'Imperial'"),
        (RAWS_7H.replace("RAWS: 3", "RAWS: 4"), r"line 3: RAWS: 4 data lines announced, 3 found before the end"),
        (RAWS_7H.replace("RAWS_ELEVATION: 500\n", ""), r"has no RAWS_ELEVATION"),
        (RAWS_7H.replace("RAWS: 3", "RAWS: 2"), r"line 6: expected a 'SWITCH: value' line"),
        ("RAWS_ELEVATION: 5\n", r"expected a 'RAWS: n' switch"),
    ],
)
def test_bad_raws_files(tmp_path: Path, raws_text: str, expected: str) -> None:
    with pytest.raises(DataFileError, match=expected):
        _project(tmp_path, raws_text=raws_text)


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ("WIND_FILE: winds.wnd\n", r"line 8: WIND_FILE: wind \(.wnd\) streams are not supported"),
        ("WEATHER_FILE: w.wtr\n", r"line 8: WEATHER_FILE: daily weather \(.wtr\) streams are not supported"),
        ("CUSTOM_FUELS_FILE: c.fmd\n", r"line 8: CUSTOM_FUELS_FILE: custom fuel models are not supported"),
        ("WIND_DATA: 1\n4 26 1200 3 0 0\n", r"line 8: WIND_DATA: wind data are not supported"),
        ("FARSITE_TIMESTEP: 5\n", r"line 8: FARSITE_TIMESTEP given twice \(first on line 4\)"),
        ("RAWS: 1\n2013 4 26 1200 77 25 0.00 3 0 25\n", r"line 7: expected one weather stream"),
        ("just some words\n", r"line 8: expected a 'SWITCH: value' line, got 'just some words'"),
    ],
)
def test_bad_inputs_files(tmp_path: Path, body: str, expected: str) -> None:
    with pytest.raises(DataFileError, match=r"project\.input, " + expected):
        _project(tmp_path, body)


def test_a_missing_raws_file_names_both_places_looked(tmp_path: Path) -> None:
    path = tmp_path / "x.input"
    path.write_text(_input("", raws="RAWS_FILE: $scriptRoot/elsewhere/none.raws\n"))
    with pytest.raises(DataFileError, match=r"line 7: RAWS_FILE: '\$scriptRoot/elsewhere/none.raws' does not exist"):
        read_farsite_input(path)


def test_start_outside_the_stream_and_bad_times(tmp_path: Path) -> None:
    (tmp_path / "weather.raws").write_text(RAWS_7H)
    path = tmp_path / "late.input"
    path.write_text(_input("").replace("04 26 1200", "05 26 1200"))
    with pytest.raises(DataFileError, match=r"line 2: FARSITE_START_TIME '05 26 1200': expected a time within"):
        read_farsite_input(path)
    path = tmp_path / "before.input"
    path.write_text(_input("").replace("FARSITE_END_TIME: 04 26 1400", "FARSITE_END_TIME: 04 26 1100"))
    with pytest.raises(DataFileError, match=r"line 3: FARSITE_END_TIME '04 26 1100': expected a time after the start"):
        read_farsite_input(path)  # read as next year's 26 April, far past the weather stream
    path.write_text(_input("").replace("FARSITE_END_TIME: 04 26 1400", "FARSITE_END_TIME: 04 26 2000"))
    assert read_farsite_input(path).duration_s == 8 * 3600  # FARSITE holds the last record (14:00) for 6 h
    path.write_text(_input("").replace("FARSITE_END_TIME: 04 26 1400", "FARSITE_END_TIME: 04 26 2001"))
    with pytest.raises(DataFileError, match=r"at most 6 h after the last record"):
        read_farsite_input(path)
    path = tmp_path / "bad.input"
    path.write_text(_input("").replace("FARSITE_END_TIME: 04 26 1400", "FARSITE_END_TIME: 04 26"))
    with pytest.raises(DataFileError, match=r"line 3: FARSITE_END_TIME: expected 3 values, got 2"):
        read_farsite_input(path)


def test_moisture_out_of_domain_names_the_line(tmp_path: Path) -> None:
    (tmp_path / "weather.raws").write_text(RAWS_7H)
    path = tmp_path / "wet.input"
    path.write_text(_input("").replace("0 3 4 6 70 100", "0 3 4 6 70 1000"))
    with pytest.raises(DataFileError, match=r"wet\.input, line 6: fuel model 0: .*live_woody"):
        read_farsite_input(path)


@needs_flatland
def test_farsite_head_slows_through_the_afternoon_under_constant_weather() -> None:
    """The observation behind docs/farsite.md's research: the weather stream is the same every hour, yet the
    head of FARSITE's fire (going south, wind from 0 degrees) slows hour by hour, from about 3.2 to 2.7 m/min:
    a cause that changes through the afternoon (the dead fuel moisture conditioning), not a steady factor."""
    weather = read_farsite_input(FLATLAND / "flatland_3mph0deg7hr_RAWS.input").weather
    first = weather.records[0]
    assert all(
        (r.temperature_c, r.relative_humidity, r.wind_speed_mps, r.wind_from_deg, r.cloud_cover)
        == (first.temperature_c, first.relative_humidity, first.wind_speed_mps, first.wind_from_deg, first.cloud_cover)
        for r in weather.records
    )
    run = "flatland_centerIgnit_3mph0deg7hr_RAWS"
    with rasterio.open(FLATLAND_RUNS / "outputs" / run / f"{run}_ArrivalTime.asc") as grid:
        arrival_min = grid.read(1)
        cell_m = grid.transform.a
    ignited = np.argwhere(arrival_min == 0)
    column = arrival_min[:, int(np.median(ignited[:, 1]))]
    rows = np.arange(column.size)
    ahead = (rows > ignited[:, 0].max()) & (column > 0)
    hourly = []
    for hour in range(6):
        in_hour = ahead & (column > 60 * hour) & (column <= 60 * (hour + 1))
        hourly.append(np.polyfit(column[in_hour], rows[in_hour] * cell_m, 1)[0])
    assert np.all(np.diff(hourly) < 0)
    # The first and last hours' rates as docs/farsite.md quotes them (to the 0.01 m/min printed there).
    assert hourly[0] == pytest.approx(3.20, abs=0.005) and hourly[-1] == pytest.approx(2.70, abs=0.005)
