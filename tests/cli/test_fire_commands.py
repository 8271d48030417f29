"""`firedevs rothermel` and `firedevs fuels` through the dispatcher; the wind and fuel options against behave."""

import json
import math

import pytest

from firedevs.cli import main
from firedevs.fire import FUEL_MODELS, FuelMoisture

from tests.fire.behave_reference import behave_surface_fire

PAPER = ["rothermel", "--fuel", "1", "--m1h", "0.03", "--wind", "1.0", "--wind-from", "0", "--slope", "16.7", "--aspect", "0"]


def test_json_holds_one_object(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*PAPER, "--lw", "1.5", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report) == {
        "ros_max_mps", "direction_deg", "effective_wind_mps", "midflame_wind_mps", "wind_limited",
        "length_to_breadth", "neighbourhood", "directions",
    }  # fmt: skip
    assert report["neighbourhood"] == 8
    # The paper's printed values, to their printed precision.
    assert report["ros_max_mps"] == pytest.approx(0.26, abs=0.005)
    assert report["direction_deg"] == pytest.approx(180.0, abs=1e-9)
    assert report["length_to_breadth"] == 1.5
    rows = {row["compass"]: row for row in report["directions"]}
    assert list(rows) == ["N", "NE", "E", "SE", "S", "SW", "W", "NW"]
    assert rows["S"]["theta_deg"] == 0.0 and rows["N"]["theta_deg"] == 180.0
    # t = d / R: 1 m along the axes, sqrt(2) m on the diagonals; rounding only.
    assert rows["S"]["delay_s"] == pytest.approx(1.0 / rows["S"]["ros_mps"], rel=1e-12)
    assert rows["SE"]["delay_s"] == pytest.approx(2**0.5 / rows["SE"]["ros_mps"], rel=1e-12)


def test_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(PAPER) == 0
    out = capsys.readouterr().out
    assert "0.2604 m/s" in out and "1.306" in out and "NW" in out


def test_table_columns_hold_delays_of_a_fuel_near_extinction(capsys: pytest.CaptureFixture[str]) -> None:
    # 1e-15 below FM8's extinction moisture the delays are ~1e17 s: printed with two decimals they ran into
    # the column before. Every row must still split into its seven fields.
    m = "0.299999999999999"
    assert main(["rothermel", "--fuel", "8", "--m1h", m, "--m10h", m, "--m100h", m, "--wind", "0"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines() if line.startswith(("N", "S", "E", "W"))]
    assert len(rows) == 8 and all(len(row) == 7 for row in rows)
    assert all(float(row[6]) > 1e12 for row in rows)


def test_nonburnable_delays_are_null(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["rothermel", "--fuel", "98", "--m1h", "0.03", "--wind", "1", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["ros_max_mps"] == 0.0 and all(row["delay_s"] is None for row in report["directions"])


@pytest.mark.parametrize(
    ("change", "flag"),
    [
        (["--fuel", "14"], "--fuel"),
        (["--m1h", "-0.01"], "--m1h"),
        (["--m1h", "nan"], "--m1h"),
        (["--mherb", "-1"], "--mherb"),
        (["--slope", "95"], "--slope"),
        (["--wind", "-1"], "--wind"),
        (["--lw", "0.5"], "--lw"),
        (["--wind-height", "20ft", "--waf", "1.2"], "--waf"),
        (["--wind-height", "10m", "--waf", "-0.1"], "--waf"),
        (["--wind-height", "20ft", "--waf", "0"], "--waf"),  # as a scenario refuses it: (0, 1]
        (["--waf", "0.4"], "--waf"),  # a factor given for a wind that is already midflame
    ],
)
def test_bad_input_exits_non_zero_naming_the_flag(change: list, flag: str, capsys: pytest.CaptureFixture[str]) -> None:
    # argparse keeps the last of a repeated flag, so appending overrides the paper's value.
    assert main([*PAPER, *change]) == 2
    err = capsys.readouterr().err
    assert f"error: {flag}:" in err


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (["--m1h", "3"],
         "error: --m1h: the default --m10h is --m1h + 0.01, which must be in [0, 3], got 3.01; give --m10h"),
        (["--m1h", "3", "--m10h", "3"],
         "error: --m1h: the default --m100h is --m1h + 0.02, which must be in [0, 3], got 3.02; give --m100h"),
        (["--m1h", "0.05", "--m10h", "4"], "error: --m10h: must be in [0, 3], got 4"),  # given: blamed as it is
    ],
)
def test_a_derived_default_out_of_range_blames_the_flag_given(change: list, expected: str, capsys) -> None:
    # A 10-h moisture left out is --m1h + 0.01: blaming --m10h, which the user never typed, was the bug.
    assert main([*PAPER, *change]) == 2
    assert expected in capsys.readouterr().err


def test_fuels_lists_all(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fuels", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert len(listed) == 13 + 9 + 40
    assert main(["fuels"]) == 0
    assert "GR2" in capsys.readouterr().out


# --- The wind and fuel options, each against behave (pyrothermel 0.1.4) where behave has it -------------

# Scott and Burgan's (2005, p. 12) D2L2 moistures: dynamic models are then partly cured (herbs at 60 %).
MOISTURE = FuelMoisture(0.06, 0.07, 0.08, 0.60, 0.90)
MOISTURE_FLAGS = ["--m1h", "0.06", "--m10h", "0.07", "--m100h", "0.08", "--mherb", "0.60", "--mwoody", "0.90"]
# Grass, brush, a dynamic grass, a dynamic grass-shrub, timber litter: fuel beds 0.2 to 6 ft deep.
CODES = (1, 4, 102, 122, 165, 186)
# 0.1 %, the agreement test_behave_agreement holds the library to; these runs add only the wind conversion.
RTOL = 1e-3
BEHAVE = ["--herb-transfer", "behaveplus"]  # behave's transfer (see test_behave_agreement)


def _report(capsys: pytest.CaptureFixture[str], code: int, wind: float, *flags: str) -> dict:
    argv = ["rothermel", "--fuel", str(code), *MOISTURE_FLAGS, "--wind", str(wind), "--wind-from", "30",
            "--slope", "12", "--aspect", "150", *flags, "--json"]  # fmt: skip
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("code", CODES)
@pytest.mark.parametrize(("height", "behave_mode"), [("20ft", "twenty_foot"), ("10m", "ten_meter")])
def test_wind_height_agrees_with_behave(code: int, height: str, behave_mode: str, capsys) -> None:
    # behave derives the unsheltered factor of the depth and the 10-m/20-ft ratio itself: a wrong factor of
    # Albini and Baughman, a 10-m wind taken as 20-ft, or a multiplication by 1.15 fails here.
    wind = 4.0
    ours = _report(capsys, code, wind, "--wind-height", height, *BEHAVE)
    theirs = behave_surface_fire(FUEL_MODELS[code], MOISTURE, wind, 30.0, 12.0, 150.0, wind_mode=behave_mode)
    assert ours["midflame_wind_mps"] == pytest.approx(theirs.midflame_mps, rel=RTOL)
    assert ours["ros_max_mps"] == pytest.approx(theirs.ros_max_mps, rel=RTOL)
    assert ours["direction_deg"] == pytest.approx(theirs.direction_deg, abs=0.36)  # 0.1 % of a full turn, as RTOL


@pytest.mark.parametrize("code", CODES)
def test_given_waf_agrees_with_behave(code: int, capsys) -> None:
    # pyrothermel cannot take a surface WAF, so behave gets the midflame wind the factor implies; a factor
    # ignored (the depth's used instead) or applied twice fails.
    wind, waf = 5.0, 0.25
    for height, to_twenty_foot in (("20ft", 1.0), ("10m", 1.0 / 1.15)):
        ours = _report(capsys, code, wind, "--wind-height", height, "--waf", str(waf), *BEHAVE)
        midflame = wind * to_twenty_foot * waf
        theirs = behave_surface_fire(FUEL_MODELS[code], MOISTURE, midflame, 30.0, 12.0, 150.0)
        assert ours["midflame_wind_mps"] == pytest.approx(midflame, rel=1e-12)  # two multiplications
        assert ours["ros_max_mps"] == pytest.approx(theirs.ros_max_mps, rel=RTOL)


@pytest.mark.parametrize("code", [1, 8, 101, 181])
def test_wind_limit_on_agrees_with_behave_and_off_lifts_it(code: int, capsys) -> None:
    # behave applies Rothermel's cap; at 10 m/s midflame each of these fuel beds is past it.
    wind = 10.0
    on = _report(capsys, code, wind, *BEHAVE)
    theirs = behave_surface_fire(FUEL_MODELS[code], MOISTURE, wind, 30.0, 12.0, 150.0)
    assert on["wind_limited"] and on["ros_max_mps"] == pytest.approx(theirs.ros_max_mps, rel=RTOL)
    off = _report(capsys, code, wind, "--wind-limit", "off", *BEHAVE)
    assert not off["wind_limited"] and off["effective_wind_mps"] > on["effective_wind_mps"]
    assert off["ros_max_mps"] > on["ros_max_mps"] * (1.0 + RTOL)
    # Below the cap the switch changes nothing, and behave agrees with both.
    calm = 0.3
    below_on = _report(capsys, code, calm, *BEHAVE)
    below_off = _report(capsys, code, calm, "--wind-limit", "off", *BEHAVE)
    theirs = behave_surface_fire(FUEL_MODELS[code], MOISTURE, calm, 30.0, 12.0, 150.0)
    assert not below_on["wind_limited"] and below_on == below_off
    assert below_off["ros_max_mps"] == pytest.approx(theirs.ros_max_mps, rel=RTOL)


@pytest.mark.parametrize("code", [101, 102, 122, 161])
def test_herb_transfer(code: int, capsys) -> None:
    theirs = behave_surface_fire(FUEL_MODELS[code], MOISTURE, 2.0, 30.0, 12.0, 150.0)
    behaveplus = _report(capsys, code, 2.0, "--herb-transfer", "behaveplus")
    assert behaveplus["ros_max_mps"] == pytest.approx(theirs.ros_max_mps, rel=RTOL)
    # The default is Scott and Burgan's line (FlamMap's, see test_flammap_validation); at 60 % herb moisture
    # it cures 66.7 % of the herbs where BehavePlus's cures 66.7 % + 0.07 points, a difference behave shows.
    default = _report(capsys, code, 2.0)
    assert default == _report(capsys, code, 2.0, "--herb-transfer", "scott-burgan-2005")
    assert default["ros_max_mps"] != pytest.approx(theirs.ros_max_mps, rel=1e-6)
    # Measured 0.007 to 0.041 % apart on these four models; 0.2 % still catches a transfer line off by more.
    assert default["ros_max_mps"] == pytest.approx(theirs.ros_max_mps, rel=2e-3)


def test_table_shows_midflame_wind_and_limit(capsys) -> None:
    assert main(["rothermel", "--fuel", "1", "--m1h", "0.06", "--wind", "10"]) == 0
    out = capsys.readouterr().out
    assert "midflame wind speed" in out and "(at the wind limit)" in out


@pytest.mark.parametrize("flag", [["--wind-height", "2m"], ["--wind-limit", "yes"], ["--herb-transfer", "behave"]])
def test_unknown_choice_exits_2(flag: list, capsys) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main([*PAPER, *flag])
    assert exit_info.value.code == 2
    assert flag[0] in capsys.readouterr().err


# --- --neighbourhood 16 and 24 ------------------------------------------------------------------------------


def _expected_moves(count: int) -> set[tuple[int, int]]:
    """The moves written out here: the 8 around the cell, the knight's moves, or all of the 5 x 5 square."""
    square = {(r, c) for r in range(-2, 3) for c in range(-2, 3)} - {(0, 0)}
    if count == 8:
        return {(r, c) for r, c in square if max(abs(r), abs(c)) == 1}
    if count == 16:
        return {(r, c) for r, c in square if max(abs(r), abs(c)) == 1 or abs(r * c) == 2}
    return square


@pytest.mark.parametrize("count", [8, 16, 24])
def test_neighbourhood_table_is_the_ellipse_along_each_move(count: int, capsys: pytest.CaptureFixture[str]) -> None:
    """The paper's case with lw = 1.5 (its Table 3): every row is eq. 1 at the move's own bearing, computed here
    from its offset with atan2 (row + south, col + east), and its delay the move's length sqrt(dr^2 + dc^2) over
    that rate. Catches a table whose rows, bearings or distances are those of the 8-neighbourhood or out of order
    (a knight's move given the NE rate, or 1 m)."""
    assert main([*PAPER, "--lw", "1.5", "--neighbourhood", str(count), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["neighbourhood"] == count
    rows = report["directions"]
    assert {tuple(row["offset"]) for row in rows} == _expected_moves(count) and len(rows) == count
    e = math.sqrt(1.5**2 - 1.0) / 1.5
    bearings = []
    for row in rows:
        d_row, d_col = row["offset"]
        bearing = math.degrees(math.atan2(d_col, -d_row)) % 360.0
        bearings.append(bearing)
        theta = math.radians(bearing - report["direction_deg"])
        expected = report["ros_max_mps"] * (1.0 - e) / (1.0 - e * math.cos(theta))
        # Both are eq. 1 in float64 with the angle rounded differently: a few ulps.
        assert row["ros_mps"] == pytest.approx(expected, rel=1e-12)
        assert row["bearing_deg"] == pytest.approx(bearing, abs=1e-12)
        assert row["distance_m"] == pytest.approx(math.hypot(d_row, d_col), rel=1e-15)
        assert row["delay_s"] == pytest.approx(math.hypot(d_row, d_col) / expected, rel=1e-12)
    assert bearings == sorted(bearings)  # clockwise from north, N first
    by_offset = {tuple(row["offset"]): row for row in rows}
    assert by_offset[(1, 0)]["compass"] == "S"
    if count > 8:
        assert by_offset[(2, 1)]["compass"] == "SSE" and by_offset[(-1, 2)]["compass"] == "ENE"  # the ports' names
    if count == 24:
        assert by_offset[(-2, 0)]["compass"] == "N2" and by_offset[(2, -2)]["compass"] == "SW2"


def test_the_eight_are_the_same_in_every_neighbourhood(capsys: pytest.CaptureFixture[str]) -> None:
    """The compass eight of the 16 and 24 tables are the 8-neighbourhood's rows, bit for bit."""
    tables = {}
    for count in (8, 16, 24):
        assert main([*PAPER, "--neighbourhood", str(count), "--json"]) == 0
        tables[count] = {row["compass"]: row for row in json.loads(capsys.readouterr().out)["directions"]}
    for count in (16, 24):
        assert {name: tables[count][name] for name in tables[8]} == tables[8]


def test_neighbourhood_table_prints_every_move(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*PAPER, "--neighbourhood", "24"]) == 0
    out = capsys.readouterr().out
    assert "SE2" in out and "ENE" in out and "distance (m)" in out
    assert sum(1 for line in out.splitlines() if line.startswith(("N", "E", "S", "W"))) == 24


@pytest.mark.parametrize("value", ["12", "4", "eight", "16.0", ""])
def test_bad_neighbourhood_exits_2(value: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main([*PAPER, "--neighbourhood", value])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "argument --neighbourhood: must be one of 8, 16, 24 (the cells a burning cell spreads to), got " in err
    assert value in err.rsplit("got ", 1)[1]  # the value typed
