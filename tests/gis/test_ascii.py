"""ESRI ASCII grids: FARSITE's conventions to the byte, read back, FARSITE's own files, bad input."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pyproj
import pytest

from firedevs.errors import DataFileError, InvalidInputError
from firedevs.gis import ASCII_NODATA, GeoReference, read_ascii_grid, write_ascii_grid

from .rasters import CRS_UTM13, ORIGIN_X, ORIGIN_Y, TRANSFORM, shared_data

GEOREF = GeoReference(tuple(TRANSFORM)[:6], CRS_UTM13.to_wkt())
FLATLAND_RUNS = ("3mph0deg7hr", "3mph60deg7hr", "clockwise1hr", "clockwise3hr")


def _printf_lines(values: np.ndarray) -> list[str]:
    """The oracle: Python's own %-formatting (C's printf rules, correctly rounded), one value at a time."""
    return [" ".join("-9999.0" if math.isnan(v) else "%09.3f" % v for v in row) + " " for row in values.tolist()]


def _body(path: Path) -> list[str]:
    return path.read_text().split("\n")[6:-1]


def test_values_are_formatted_as_printf_does(tmp_path: Path) -> None:
    """Catches the vectorised formatting going wrong anywhere: digits, widths past 5 integer digits, the
    rounding of halves (0.0005 is stored a little above 0.0005, 0.0625 exactly: printf gives 0.001 and
    0.062), and no-data cells."""
    rng = np.random.default_rng(20261215)
    values = rng.uniform(0.0, 500.0, (40, 50))
    values[rng.random(values.shape) < 0.4] = np.nan
    values[:5] = rng.uniform(0.0, 3e6, (5, 50))  # up to 7 integer digits in one block
    edges = [0.0, 0.0005, 0.0015, 0.0625, 0.1875, 7.6275, 99999.9995, 99999.9996, 12345.0, 1e12, 0.00049999]
    values[5, : len(edges)] = edges
    write_ascii_grid(tmp_path / "grid.asc", values, GEOREF)
    assert _body(tmp_path / "grid.asc") == _printf_lines(values)


def test_header_follows_farsite(tmp_path: Path) -> None:
    write_ascii_grid(tmp_path / "grid.asc", np.zeros((3, 4)), GEOREF)
    header = (tmp_path / "grid.asc").read_text().split("\n")[:6]
    assert header == ["NCOLS 4", "NROWS 3", f"XLLCORNER {ORIGIN_X:f}", f"YLLCORNER {ORIGIN_Y - 3 * 30.0:f}",
                      "CELLSIZE 30.000000", "NODATA_VALUE -9999.0"]  # fmt: skip


def test_round_trip_with_crs(tmp_path: Path) -> None:
    rng = np.random.default_rng(7)
    values = rng.uniform(0.0, 420.0, (6, 9))
    values[2, 3] = values[5, 8] = np.nan
    written = write_ascii_grid(tmp_path / "grid.asc", values, GEOREF)
    assert [path.name for path in written] == ["grid.asc", "grid.prj"]
    grid = read_ascii_grid(tmp_path / "grid.asc")
    # Three decimals written: each value within half a thousandth (plus float noise) of the original.
    np.testing.assert_allclose(grid.values, values, rtol=0.0, atol=0.0005 + 1e-9)
    np.testing.assert_array_equal(np.isnan(grid.values), np.isnan(values))
    assert grid.nodata_value == ASCII_NODATA
    assert grid.georef.transform == GEOREF.transform
    assert pyproj.CRS(grid.georef.crs_wkt) == pyproj.CRS.from_epsg(32613)


def test_local_grid_has_no_prj(tmp_path: Path) -> None:
    written = write_ascii_grid(tmp_path / "grid.asc", np.ones((2, 2)), GeoReference.local(2, 5.0))
    assert [path.name for path in written] == ["grid.asc"]
    grid = read_ascii_grid(tmp_path / "grid.asc")
    assert grid.georef == GeoReference.local(2, 5.0)


def test_other_spellings_are_read(tmp_path: Path) -> None:
    """Lower-case keys, cell-centre origins, no NODATA line and values wrapped over lines (all valid)."""
    (tmp_path / "g.asc").write_text("ncols 3\nnrows 2\nxllcenter 5\nyllcenter 15\ncellsize 10\n1 2\n3 4 5\n6\n")
    grid = read_ascii_grid(tmp_path / "g.asc")
    np.testing.assert_array_equal(grid.values, [[1, 2, 3], [4, 5, 6]])
    assert grid.georef.transform == (10.0, 0.0, 0.0, 0.0, -10.0, 30.0)
    assert grid.nodata_value is None and grid.georef.crs_wkt is None


@pytest.mark.parametrize("run", FLATLAND_RUNS)
def test_farsite_arrival_times_are_read(run: str) -> None:
    path = shared_data("farsite-flatland", "outputs", f"flatland_centerIgnit_{run}_RAWS",
                       f"flatland_centerIgnit_{run}_RAWS_ArrivalTime.asc")  # fmt: skip
    grid = read_ascii_grid(path)
    assert grid.values.shape == (100, 100)
    assert grid.georef.transform == (30.0, 0.0, 20000.0, 0.0, -30.0, 23000.0)
    assert grid.georef.crs_wkt is None and grid.nodata_value == -9999.0
    # Counted independently from the text (tokens other than -9999.0): the ignition is about 55 cells at 0.
    tokens = path.read_text().split()[12:]
    burned = [float(token) for token in tokens if token != "-9999.0"]
    assert np.count_nonzero(~np.isnan(grid.values)) == len(burned)
    assert np.nanmax(grid.values) == max(burned) and np.count_nonzero(grid.values == 0.0) == 55
    # Row 0 is north: FARSITE's first data line is the grid's first row.
    first_line = [float(token) for token in path.read_text().split("\n")[6].split()]
    np.testing.assert_array_equal(np.nan_to_num(grid.values[0], nan=-9999.0), first_line)


@pytest.mark.parametrize("run", FLATLAND_RUNS)
def test_farsite_files_are_rewritten_byte_for_byte(run: str, tmp_path: Path) -> None:
    """Ours and FARSITE's are the same text for the same values, but for one quirk of FARSITE's: it
    writes its ignition polygon's cells as '0.0', the other zeros as '00000.000'."""
    path = shared_data("farsite-flatland", "outputs", f"flatland_centerIgnit_{run}_RAWS",
                       f"flatland_centerIgnit_{run}_RAWS_ArrivalTime.asc")  # fmt: skip
    grid = read_ascii_grid(path)
    write_ascii_grid(tmp_path / "ours.asc", grid.values, grid.georef)
    theirs = re.sub(r"(?m)(^| )0\.0(?= )", r"\g<1>00000.000", path.read_text())
    assert (tmp_path / "ours.asc").read_text() == theirs


def test_bad_values_are_refused(tmp_path: Path) -> None:
    for bad in (-1.0, math.inf, 2e12):
        values = np.zeros((2, 3))
        values[1, 2] = bad
        with pytest.raises(InvalidInputError, match=r"row 1, col 2"):
            write_ascii_grid(tmp_path / "g.asc", values, GEOREF)
    assert not (tmp_path / "g.asc").exists()


def test_grids_the_format_cannot_hold_are_refused(tmp_path: Path) -> None:
    with pytest.raises(InvalidInputError, match="square cells"):
        write_ascii_grid(tmp_path / "g.asc", np.zeros((2, 2)), GeoReference((30.0, 0, 0, 0, -10.0, 0), None))
    with pytest.raises(InvalidInputError, match="north-up"):
        write_ascii_grid(tmp_path / "g.asc", np.zeros((2, 2)), GeoReference((30.0, 1.0, 0, 0, -30.0, 0), None))
    with pytest.raises(InvalidInputError, match="2-D"):
        write_ascii_grid(tmp_path / "g.asc", np.zeros(4), GEOREF)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 x\n", r"line 6: a value is not a number"),
        ("ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n", r"header says 1 x 2 = 2 values, the file has 1"),
        ("ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\n1 2\n", "no CELLSIZE"),
        ("ncols 2\nnrows 1\nyllcorner 0\ncellsize 1\n1 2\n", "XLLCORNER and XLLCENTER"),
        ("ncols 2.5\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n", "line 1: NCOLS must be an integer"),
        ("ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2\n", "line 5: CELLSIZE must be > 0"),
        ("ncols 2\nncols 2\n", "line 2: NCOLS given twice"),
        ("width 2\n", "line 1: expected a header line"),
    ],
)  # fmt: skip
def test_bad_files_name_file_and_line(tmp_path: Path, text: str, message: str) -> None:
    (tmp_path / "bad.asc").write_text(text)
    with pytest.raises(DataFileError, match=message) as raised:
        read_ascii_grid(tmp_path / "bad.asc")
    assert "bad.asc" in str(raised.value)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DataFileError, match="cannot read"):
        read_ascii_grid(tmp_path / "none.asc")
