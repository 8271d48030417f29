"""Layers that read before but gave a late, nameless or misleading error (or none): each is now a
`DataFileError` naming the layer and its file, with what was expected."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import rasterio

from firedevs.errors import DataFileError
from firedevs.gis import MAX_CELLS, SlopeUnits, read_geotiff_landscape, read_lcp
from tests.gis.rasters import CRS_UTM13, TRANSFORM, write_layers, write_tif

SHAPE = (4, 5)
DIAGONAL = np.eye(*SHAPE, dtype=bool)


def _read(layers: dict[str, Path], units: SlopeUnits = SlopeUnits.DEGREES, elevation: Path | None = None):
    return read_geotiff_landscape(layers["fuel"], layers["slope"], layers["aspect"], units, elevation=elevation)


@pytest.mark.parametrize("value", [np.inf, 1e30])
def test_percent_slopes_that_reach_90_degrees_are_refused(tmp_path: Path, value: float) -> None:
    # Were accepted, then failed in the fire package as "slope_deg: must be in [0, 90), got 90 at index (1,)".
    slope = np.where(DIAGONAL, value, 30.0).astype(np.float32)
    layers = write_layers(tmp_path, np.ones(SHAPE, np.int16), slope=slope)
    with pytest.raises(DataFileError, match=rf"slope layer '{layers['slope']}': 4 cells are \(first at row 0, col 0.*"
                                            r"outside slopes >= 0 percent and below 1e\+06"):  # fmt: skip
        _read(layers, SlopeUnits.PERCENT)


def test_the_steepest_accepted_percent_slope_is_below_90_degrees(tmp_path: Path) -> None:
    # The bound is a slope, not a refusal of steep ground: 999,999 % (89.994 degrees) reads.
    landscape = _read(write_layers(tmp_path, np.ones(SHAPE, np.int16), slope=np.full(SHAPE, 999_999.0, np.float32)),
                      SlopeUnits.PERCENT)  # fmt: skip
    degrees = landscape.slope_deg_at((np.array([0]), np.array([0])))
    assert 89.99 < degrees[0] < 90.0


@pytest.mark.parametrize(("value", "shown"), [(np.inf, "inf"), (1e20, r"1e\+20"), (16_777_216.0, "16777216")])  # 2^24, exact in float32
def test_float_fuel_codes_beyond_integers_are_named_as_they_are(tmp_path: Path, value: float, shown: str) -> None:
    # Were converted to int32 first and reported as code -2147483648.
    fuel = np.where(DIAGONAL, value, 1.0).astype(np.float32)
    layers = write_layers(tmp_path, fuel)
    with pytest.raises(DataFileError, match=rf"fuel layer .*4 cells are .* not a fuel model \(codes {shown};"):
        _read(layers)


def test_an_infinite_elevation_is_refused(tmp_path: Path) -> None:
    # Was accepted: elevation feeds the hillshade of the maps and a FARSITE project's site elevation.
    layers = write_layers(tmp_path, np.ones(SHAPE, np.int16))
    elevation = write_tif(tmp_path / "elevation.tif", np.where(DIAGONAL, -np.inf, 300.0).astype(np.float32))
    with pytest.raises(DataFileError, match=rf"elevation layer '{elevation}': 4 cells are .* infinite; expected finite"):
        _read(layers, elevation=elevation)


def test_an_infinite_elevation_on_nodata_is_no_data(tmp_path: Path) -> None:
    layers = write_layers(tmp_path, np.ones(SHAPE, np.int16))
    elevation = write_tif(tmp_path / "elevation.tif", np.where(DIAGONAL, np.inf, 300.0).astype(np.float32), nodata=np.inf)
    assert _read(layers, elevation=elevation).nonflammable()[0, 0]


def test_a_directory_is_named_as_one(tmp_path: Path) -> None:
    layers = write_layers(tmp_path, np.ones(SHAPE, np.int16))
    layers["aspect"].unlink()
    layers["aspect"].mkdir()
    with pytest.raises(DataFileError, match=rf"aspect layer '{layers['aspect']}': is a directory, not a file"):
        _read(layers)
    with pytest.raises(DataFileError, match=rf"LCP file '{tmp_path}': is a directory, not a file"):
        read_lcp(tmp_path)


def test_a_raster_too_large_for_a_landscape_is_refused_before_it_is_read(tmp_path: Path) -> None:
    # 50,000 x 50,000 int16 cells in a sparse file of a few hundred KB: reading it would take 5 GB.
    path = tmp_path / "fuel.tif"
    with rasterio.open(path, "w", driver="GTiff", height=50_000, width=50_000, count=1, dtype="int16", tiled=True,
                       compress="deflate", SPARSE_OK=True, transform=TRANSFORM, crs=CRS_UTM13):  # fmt: skip
        pass
    assert 50_000 * 50_000 > MAX_CELLS and path.stat().st_size < 10_000_000
    (tmp_path / "small").mkdir()
    layers = write_layers(tmp_path / "small", np.ones(SHAPE, np.int16))
    with pytest.raises(DataFileError, match=rf"fuel layer '{path}': 50,000 x 50,000 cells, more than the 2,147,483,647"):
        read_geotiff_landscape(path, layers["slope"], layers["aspect"], SlopeUnits.DEGREES)


def test_a_large_integer_fuel_code_is_named_in_full(tmp_path: Path) -> None:
    # Printed with %g it lost its digits: 123456789 read as "1.23457e+08".
    fuel = np.where(DIAGONAL, 123_456_789, 1).astype(np.int32)
    with pytest.raises(DataFileError, match=r"not a fuel model \(codes 123456789;"):
        _read(write_layers(tmp_path, fuel))
