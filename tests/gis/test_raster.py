"""Reading landscapes from GeoTIFF layers and LCP files, and writing rasters: values, checks, errors."""

from __future__ import annotations

import math
import struct
from pathlib import Path

import numpy as np
import pytest
import rasterio
from rasterio.crs import CRS
from rasterio.errors import NotGeoreferencedWarning
from rasterio.transform import Affine

from firedevs.errors import DataFileError
from firedevs.gis import NO_FUEL, GeoReference, LandscapeSource, SlopeUnits, read_geotiff_landscape, read_lcp
from firedevs.gis import lcp_latitude_deg, read_landscape, write_raster

from .rasters import CELL_M, CRS_UTM13, ORIGIN_X, ORIGIN_Y, TRANSFORM, flatland_lcp, landfire, write_layers, write_tif

FUEL = np.array([[1, 2, 91], [101, 102, 165]], dtype=np.int16)


def read(layers: dict[str, Path], units: SlopeUnits = SlopeUnits.DEGREES, **extra: Path):
    return read_geotiff_landscape(layers["fuel"], layers["slope"], layers["aspect"], units, **extra)


def test_layers_are_read_in_their_own_dtypes(tmp_path: Path) -> None:
    slope = np.array([[0, 5, 10], [20, 30, 45]], dtype=np.uint8)
    aspect = np.array([[0.0, 90.0, 180.0], [270.0, 359.5, 360.0]], dtype=np.float32)
    elevation = write_tif(tmp_path / "elev.tif", np.full((2, 3), 1500, dtype=np.int16))
    landscape = read(write_layers(tmp_path, FUEL, slope, aspect), elevation=elevation)
    np.testing.assert_array_equal(landscape.fuel, FUEL)
    np.testing.assert_array_equal(landscape.slope, slope)
    np.testing.assert_array_equal(landscape.aspect_deg, aspect)
    assert (landscape.fuel.dtype, landscape.slope.dtype, landscape.aspect_deg.dtype) == (np.int16, np.uint8, np.float32)
    assert landscape.elevation_m.dtype == np.int16
    assert landscape.cell_size_m == CELL_M and landscape.slope_units is SlopeUnits.DEGREES
    assert landscape.georef.transform == (CELL_M, 0.0, ORIGIN_X, 0.0, -CELL_M, ORIGIN_Y)
    assert CRS.from_wkt(landscape.georef.crs_wkt) == CRS_UTM13
    # Only the code 91 is nonflammable here.
    np.testing.assert_array_equal(landscape.nonflammable(), FUEL == 91)
    assert landscape.source == LandscapeSource(fuel=tmp_path / "fuel.tif", slope=tmp_path / "slope.tif",
                                               aspect=tmp_path / "aspect.tif", slope_units=SlopeUnits.DEGREES,
                                               elevation=elevation)  # fmt: skip


def test_nodata_in_any_layer_makes_the_cell_nonflammable(tmp_path: Path) -> None:
    fuel = FUEL.copy()
    fuel[0, 0] = -9999
    slope = np.full((2, 3), 12.5, dtype=np.float32)
    slope[1, 2] = np.nan
    layers = {
        "fuel": write_tif(tmp_path / "fuel.tif", fuel, nodata=-9999),
        "slope": write_tif(tmp_path / "slope.tif", slope, nodata=math.nan),
        "aspect": write_tif(tmp_path / "aspect.tif", np.full((2, 3), 7, dtype=np.int16)),
    }
    landscape = read(layers)
    expected = np.array([[NO_FUEL, 2, 91], [101, 102, NO_FUEL]])
    np.testing.assert_array_equal(landscape.fuel, expected)
    np.testing.assert_array_equal(landscape.nonflammable(), [[True, False, True], [False, False, True]])
    assert np.all(np.isfinite(landscape.slope))  # a nodata slope is never used, but stays a number


def test_unsigned_fuel_codes_widen_to_hold_no_fuel(tmp_path: Path) -> None:
    fuel = np.array([[1, 255], [2, 3]], dtype=np.uint8)
    layers = {
        "fuel": write_tif(tmp_path / "fuel.tif", fuel, nodata=255),
        "slope": write_tif(tmp_path / "slope.tif", np.zeros((2, 2), np.uint8)),
        "aspect": write_tif(tmp_path / "aspect.tif", np.zeros((2, 2), np.uint8)),
    }
    landscape = read(layers)
    assert landscape.fuel.dtype == np.int16
    np.testing.assert_array_equal(landscape.fuel, [[1, NO_FUEL], [2, 3]])


def test_whole_float_fuel_codes_are_read(tmp_path: Path) -> None:
    landscape = read(write_layers(tmp_path, FUEL.astype(np.float32)))
    assert landscape.fuel.dtype.kind == "i"
    np.testing.assert_array_equal(landscape.fuel, FUEL)


def test_percent_slopes_may_exceed_100(tmp_path: Path) -> None:
    slope = np.array([[0, 50, 100], [150, 200, 7]], dtype=np.int16)
    landscape = read(write_layers(tmp_path, FUEL, slope), SlopeUnits.PERCENT)
    # 100 % is 45 degrees; 200 % is atan(2).  1e-12: only float64 rounding of tan and atan between them.
    np.testing.assert_allclose(landscape.slope_deg_at((np.array([0, 1]), np.array([2, 1]))),
                               [45.0, math.degrees(math.atan(2.0))], rtol=1e-12)  # fmt: skip


def test_landfire_flat_aspect_is_accepted(tmp_path: Path) -> None:
    aspect = np.array([[-1, 0, 10], [20, 30, 40]], dtype=np.int16)
    assert read(write_layers(tmp_path, FUEL, aspect=aspect)).aspect_deg[0, 0] == -1


# --- Errors: each names the file and the layer ------------------------------------------------------------


@pytest.mark.parametrize(
    ("layer", "options", "message"),
    [
        ("slope", {"transform": Affine(CELL_M, 0.0, ORIGIN_X + 30.0, 0.0, -CELL_M, ORIGIN_Y)}, "transform"),
        ("aspect", {"crs": CRS.from_epsg(32612)}, "CRS EPSG:32612 differs from the fuel layer's EPSG:32613"),
        ("aspect", {"crs": None}, "CRS none differs"),
    ],
)
def test_layers_on_other_grids_are_refused(tmp_path: Path, layer: str, options: dict, message: str) -> None:
    layers = write_layers(tmp_path, FUEL)
    write_tif(layers[layer], np.zeros((2, 3), np.int16), **options)
    with pytest.raises(DataFileError, match=f"{layer} layer '{layers[layer]}': .*{message}"):
        read(layers)


def test_layer_of_another_shape_is_refused(tmp_path: Path) -> None:
    layers = write_layers(tmp_path, FUEL)
    write_tif(layers["slope"], np.zeros((3, 3), np.int16))
    with pytest.raises(DataFileError, match=r"slope layer .*shape \(3, 3\) \(rows, cols\) differs from the fuel "
                                            r"layer's \(2, 3\)"):  # fmt: skip
        read(layers)


def test_elevation_is_checked_too(tmp_path: Path) -> None:
    elevation = write_tif(tmp_path / "elev.tif", np.zeros((2, 4), np.int16))
    with pytest.raises(DataFileError, match="elevation layer"):
        read(write_layers(tmp_path, FUEL), elevation=elevation)


@pytest.mark.parametrize(
    ("transform", "message"),
    [
        (Affine(CELL_M, 1.0, ORIGIN_X, 0.0, -CELL_M, ORIGIN_Y), "rotated or sheared transform"),
        (Affine(CELL_M, 0.0, ORIGIN_X, 0.0, CELL_M, ORIGIN_Y), "is not north-up"),
        (Affine(CELL_M, 0.0, ORIGIN_X, 0.0, -2 * CELL_M, ORIGIN_Y), "cells of 30 x 60 map units are not square"),
    ],
)
def test_grids_other_than_north_up_square_are_refused(tmp_path: Path, transform: Affine, message: str) -> None:
    with pytest.raises(DataFileError, match=f"fuel layer .*{message}"):
        read(write_layers(tmp_path, FUEL, transform=transform))


def test_raster_without_georeference_is_refused(tmp_path: Path) -> None:
    with pytest.warns(NotGeoreferencedWarning):  # rasterio's, on writing such a file
        layers = write_layers(tmp_path, FUEL, transform=Affine.identity(), crs=None)
    with pytest.raises(DataFileError, match="fuel layer .*no georeference"):
        read(layers)


@pytest.mark.parametrize(
    ("value", "units", "message"),
    [
        (90.0, SlopeUnits.DEGREES, r"1 cell is \(first at row 1, col 2, x 651075, y 4511655\) outside \[0, 90\)"),
        (-2.0, SlopeUnits.DEGREES, r"outside \[0, 90\) degrees \(values from -2 to -2\)"),
        (-2.0, SlopeUnits.PERCENT, r"outside slopes >= 0 percent"),
    ],
)
def test_slopes_out_of_range(tmp_path: Path, value: float, units: SlopeUnits, message: str) -> None:
    slope = np.full((2, 3), 10.0, dtype=np.float32)
    slope[1, 2] = value
    with pytest.raises(DataFileError, match=f"slope layer .*slope.tif.: .*{message}"):
        read(write_layers(tmp_path, FUEL, slope), units)


def test_undeclared_nan_is_refused(tmp_path: Path) -> None:
    slope = np.full((2, 3), 10.0, dtype=np.float32)
    slope[0, 1] = slope[1, 1] = np.nan
    with pytest.raises(DataFileError, match=r"slope layer .*2 cells are \(first at row 0, col 1, .*NaN but NaN is "
                                            "not the layer's nodata"):  # fmt: skip
        read(write_layers(tmp_path, FUEL, slope))


def test_aspect_out_of_range(tmp_path: Path) -> None:
    aspect = np.array([[0, 400, 10], [20, -5, 40]], dtype=np.int16)
    with pytest.raises(DataFileError, match=r"aspect layer .*2 cells are .*outside \[0, 360\] degrees"):
        read(write_layers(tmp_path, FUEL, aspect=aspect))


def test_unknown_fuel_codes_give_count_and_location(tmp_path: Path) -> None:
    fuel = np.array([[1, 14, 2], [0, 14, 1]], dtype=np.int16)
    # The first in row-major order is (0, 1), whose centre is at x = 651000 + 1.5 * 30, y = 4511700 - 0.5 * 30.
    with pytest.raises(DataFileError, match=r"fuel layer '.*fuel.tif': 3 cells are \(first at row 0, col 1, "
                                            r"x 651045, y 4511685\) not a fuel model \(codes 0, 14;"):  # fmt: skip
        read(write_layers(tmp_path, fuel))


def test_fractional_fuel_codes_are_refused(tmp_path: Path) -> None:
    with pytest.raises(DataFileError, match="fuel layer .*whole numbers"):
        read(write_layers(tmp_path, FUEL + np.float32(0.5)))


def test_several_bands_are_refused(tmp_path: Path) -> None:
    layers = write_layers(tmp_path, FUEL)
    write_tif(layers["aspect"], np.zeros((2, 2, 3), np.int16))
    with pytest.raises(DataFileError, match="aspect layer .*expected one band, found 2"):
        read(layers)


def test_missing_file(tmp_path: Path) -> None:
    layers = write_layers(tmp_path, FUEL)
    layers["slope"].unlink()
    with pytest.raises(DataFileError, match=f"slope layer '{layers['slope']}': no such file"):
        read(layers)


def test_garbage_file(tmp_path: Path) -> None:
    layers = write_layers(tmp_path, FUEL)
    layers["fuel"].write_bytes(b"not a raster at all\n" * 10)
    with pytest.raises(DataFileError, match="fuel layer .*cannot read it as a raster"):
        read(layers)


def test_truncated_file(tmp_path: Path) -> None:
    # Big enough that the pixels lie well past the header: cutting the file in half loses pixel data.
    rng = np.random.default_rng(7)
    fuel = rng.choice(np.array([1, 2, 3], np.int16), size=(200, 200))
    layers = write_layers(tmp_path, fuel, np.zeros((200, 200), np.int16), np.zeros((200, 200), np.int16))
    data = layers["fuel"].read_bytes()
    layers["fuel"].write_bytes(data[: len(data) // 2])
    with pytest.raises(DataFileError, match=f"fuel layer '{layers['fuel']}': cannot read it as a raster"):
        read(layers)


# --- LCP ----------------------------------------------------------------------------------------------------


def test_flatland_lcp() -> None:
    path = flatland_lcp()
    landscape = read_lcp(path)
    # The shared data's README: 100 x 100 cells of 30 m, all fuel model 1, flat; the header says percent.
    assert (landscape.rows, landscape.cols, landscape.cell_size_m) == (100, 100, 30.0)
    assert landscape.slope_units is SlopeUnits.PERCENT
    assert landscape.fuel.dtype == np.int16 and np.all(landscape.fuel == 1) and np.all(landscape.slope == 0)
    assert np.all(landscape.elevation_m == 100)
    assert landscape.georef.crs_wkt is not None and "Albers" in landscape.georef.crs_wkt
    assert landscape.source == LandscapeSource(lcp=path)
    assert read_landscape(landscape.source).rows == 100
    with rasterio.open(path) as dataset:  # GDAL's own reading of the header (docs/farsite.md: latitude 45)
        assert lcp_latitude_deg(path) == float(dataset.tags()["LATITUDE"]) == 45.0


def test_truncated_lcp(tmp_path: Path) -> None:
    data = flatland_lcp().read_bytes()
    cut = tmp_path / "cut.lcp"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(DataFileError, match=f"'{cut}'.*cannot read"):
        read_lcp(cut)


def test_geotiff_is_not_an_lcp(tmp_path: Path) -> None:
    tif = write_tif(tmp_path / "fuel.tif", FUEL)
    with pytest.raises(DataFileError, match="GDAL reads it as GTiff, not as an LCP"):
        read_lcp(tif)


# --- LANDFIRE ----------------------------------------------------------------------------------------------


def test_landfire_worcester() -> None:
    paths = {name: landfire(name) for name in ("LC22_F40_230", "LC20_SlpP_220", "LC20_Asp_220", "LC20_Elev_220")}
    landscape = read_geotiff_landscape(paths["LC22_F40_230"], paths["LC20_SlpP_220"], paths["LC20_Asp_220"],
                                       SlopeUnits.PERCENT, paths["LC20_Elev_220"])  # fmt: skip
    # The oracle: the nonflammable cells counted straight from the files, nodata (32767) in any layer or 91-99.
    arrays = {name: rasterio.open(path).read(1) for name, path in paths.items()}
    nodata = np.zeros((613, 549), bool)
    for array in arrays.values():
        nodata |= array == 32767
    fuel = arrays["LC22_F40_230"]
    expected = nodata | ((fuel >= 91) & (fuel <= 99))
    assert (landscape.rows, landscape.cols) == (613, 549) and landscape.fuel.dtype == np.int16
    np.testing.assert_array_equal(landscape.nonflammable(), expected)
    np.testing.assert_array_equal(landscape.fuel[~nodata], fuel[~nodata])
    assert CRS.from_wkt(landscape.georef.crs_wkt).to_epsg() == 5070


# --- Writing ------------------------------------------------------------------------------------------------


def test_write_raster_round_trips(tmp_path: Path) -> None:
    georef = GeoReference(tuple(TRANSFORM)[:6], CRS_UTM13.to_wkt())
    array = np.array([[1.5, np.nan], [3.0, 4.0]], dtype=np.float32)
    path = tmp_path / "out.tif"
    write_raster(path, array, georef, description="spread rate", units_name="m/s", nodata=math.nan,
                 tags={"scenario": "x"})  # fmt: skip
    with rasterio.open(path) as raster:
        np.testing.assert_array_equal(raster.read(1), array)
        assert raster.transform == TRANSFORM and raster.crs == CRS_UTM13
        assert raster.descriptions == ("spread rate (m/s)",) and raster.tags(1)["units"] == "m/s"
        assert raster.tags()["scenario"] == "x" and math.isnan(raster.nodata)


def test_write_raster_failure_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "missing-dir" / "out.tif"
    with pytest.raises(DataFileError, match=f"cannot write raster '{path}'"):
        write_raster(path, np.zeros((2, 2)), GeoReference.local(2, 1.0), description="d", units_name="s", nodata=None)


def test_values_under_another_layers_nodata_are_not_checked(tmp_path: Path) -> None:
    """A cell without slope data is nonflammable: its fuel code and aspect are never used, so not refused."""
    fuel = FUEL.copy()
    fuel[0, 0] = 14  # no fuel model
    slope = np.full((2, 3), 5, dtype=np.int16)
    slope[0, 0] = -9999
    aspect = np.full((2, 3), 5, dtype=np.int16)
    aspect[0, 0] = 999
    layers = write_layers(tmp_path, fuel, aspect=aspect)
    write_tif(layers["slope"], slope, nodata=-9999)
    landscape = read(layers)
    assert landscape.fuel[0, 0] == NO_FUEL and landscape.nonflammable()[0, 0]
    assert landscape.aspect_deg[0, 0] == 0 and landscape.slope[0, 0] == 0


def test_only_gis_imports_rasterio() -> None:
    """The forest package and the CLI read and write rasters through firedevs.gis, never rasterio itself."""
    import ast

    import firedevs

    package = Path(firedevs.__file__).parent
    offenders = []
    for path in package.rglob("*.py"):
        if path.relative_to(package).parts[0] == "gis":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            names = [alias.name for alias in node.names] if isinstance(node, ast.Import) else []
            names += [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            offenders += [f"{path.relative_to(package)}: {name}" for name in names if name.split(".")[0] == "rasterio"]
    assert offenders == []


def _write_lcp(path: Path, bands: np.ndarray, **header: str) -> Path:
    """An LCP file written by GDAL's own LCP driver from a 5-band int16 stack (elevation, slope, aspect,
    fuel, canopy cover), with the header's units as given."""
    import rasterio.shutil

    stack = path.with_suffix(".stack.tif")
    write_tif(stack, bands, crs=None, transform=Affine(30.0, 0.0, 1000.0, 0.0, -30.0, 5000.0))
    rasterio.shutil.copy(stack, path, driver="LCP", **{"LATITUDE": 45, "LINEAR_UNIT": "METER", **header})
    return path


def _lcp_bands() -> np.ndarray:
    bands = np.zeros((5, 2, 3), np.int16)
    bands[0] = 1000  # elevation
    bands[1] = [[0, 10, 20], [30, 40, 45]]  # slope
    bands[2] = [[90, 0, 180], [270, 45, 360]]  # aspect
    bands[3] = [[1, 2, 3], [-9999, 101, 99]]  # fuel
    return bands


def test_lcp_units_from_its_header(tmp_path: Path) -> None:
    path = _write_lcp(tmp_path / "feet.lcp", _lcp_bands(), ELEVATION_UNIT="FEET", SLOPE_UNIT="DEGREES",
                      ASPECT_UNIT="GRASS_DEGREES")  # fmt: skip
    landscape = read_lcp(path)
    assert landscape.slope_units is SlopeUnits.DEGREES
    np.testing.assert_array_equal(landscape.slope, [[0, 10, 20], [0, 40, 45]])  # 0 where there is no fuel
    # GRASS degrees turn counterclockwise from east: 90 is north (0), 0 and 360 east (90), 180 west (270).
    np.testing.assert_array_equal(landscape.aspect_deg[0], [0, 90, 270])
    assert landscape.aspect_deg[1, 0] == 0  # no fuel there: its aspect is set to 0
    np.testing.assert_array_equal(landscape.aspect_deg[1, 1:], [45, 90])
    # 1000 ft is 304.8 m, held in float32: one float32 ulp (2^-23 relative) of rounding, whatever the order
    # of the multiplication numpy picks (numpy 1.26 and 2.x round it differently).
    np.testing.assert_allclose(landscape.elevation_m, 304.8, rtol=2.0**-23)
    np.testing.assert_array_equal(landscape.fuel, [[1, 2, 3], [NO_FUEL, 101, 99]])
    assert landscape.georef.crs_wkt is None and landscape.cell_size_m == 30.0


def test_lcp_azimuth_degrees_in_metres(tmp_path: Path) -> None:
    path = _write_lcp(tmp_path / "metres.lcp", _lcp_bands(), ELEVATION_UNIT="METERS", SLOPE_UNIT="PERCENT",
                      ASPECT_UNIT="AZIMUTH_DEGREES")  # fmt: skip
    landscape = read_lcp(path)
    assert landscape.slope_units is SlopeUnits.PERCENT and landscape.elevation_m.dtype == np.int16
    np.testing.assert_array_equal(landscape.aspect_deg, [[90, 0, 180], [0, 45, 360]])


def test_lcp_aspect_in_grass_categories_is_refused(tmp_path: Path) -> None:
    path = _write_lcp(tmp_path / "cat.lcp", _lcp_bands(), ASPECT_UNIT="GRASS_CATEGORIES")
    with pytest.raises(DataFileError, match=f"LCP file '{path}': aspect in 'Grass categories' is not supported"):
        read_lcp(path)


def test_lcp_unknown_fuel_code(tmp_path: Path) -> None:
    bands = _lcp_bands()
    bands[3, 0, 2] = 77
    path = _write_lcp(tmp_path / "bad.lcp", bands)
    with pytest.raises(DataFileError, match=r"LCP fuel models layer '.*bad.lcp': 1 cell is \(first at row 0, col 2, "
                                            r"x 1075, y 4985\) not a fuel model \(codes 77;"):  # fmt: skip
        read_lcp(path)


def test_cell_size_in_the_crs_unit(tmp_path: Path) -> None:
    # EPSG:2263 (New York Long Island, US survey feet): cells of 30 ft are 30 x 1200/3937 m.
    landscape = read(write_layers(tmp_path, FUEL, crs=CRS.from_epsg(2263)))
    assert landscape.cell_size_m == pytest.approx(30.0 * 1200.0 / 3937.0, rel=1e-12)
    assert landscape.georef.transform[0] == CELL_M  # the map keeps its own units


def test_geographic_crs_is_refused(tmp_path: Path) -> None:
    degrees = Affine(0.00025, 0.0, -105.0, 0.0, -0.00025, 40.0)
    with pytest.raises(DataFileError, match="fuel layer .*CRS EPSG:4326 is not projected"):
        read(write_layers(tmp_path, FUEL, crs=CRS.from_epsg(4326), transform=degrees))


def test_no_crs_means_metres(tmp_path: Path) -> None:
    landscape = read(write_layers(tmp_path, FUEL, crs=None))
    assert landscape.cell_size_m == CELL_M and landscape.georef.crs_wkt is None


def _with_latitude(path: Path, latitude: int) -> Path:
    """The LCP file with its header's latitude (bytes 8-11, int32 little-endian) set to `latitude`: GDAL's
    LCP driver writes a negative latitude one degree too far north (GDAL 3.10: -33 as -32) and refuses none."""
    header = bytearray(path.read_bytes())
    struct.pack_into("<i", header, 8, latitude)
    path.write_bytes(bytes(header))
    return path


@pytest.mark.parametrize("latitude", [45, 0, -33])
def test_lcp_latitude_from_its_header(tmp_path: Path, latitude: int) -> None:
    """The header's latitude, read from its bytes, is the one GDAL's LCP driver reads (its LATITUDE tag):
    another reader of the same header.  Catches the wrong offset (bytes 0 and 4 hold the crown and ground
    fuels flags, 20 or 21 here) and the wrong byte order (-33 big-endian is no latitude)."""
    path = _with_latitude(_write_lcp(tmp_path / "latitude.lcp", _lcp_bands()), latitude)
    with rasterio.open(path) as dataset:
        assert dataset.tags()["LATITUDE"] == str(latitude)
    assert lcp_latitude_deg(path) == float(latitude)


def test_an_lcp_header_without_a_latitude_is_refused(tmp_path: Path) -> None:
    missing = tmp_path / "missing.lcp"
    with pytest.raises(DataFileError, match=f"LCP file '{missing}': cannot read its header: No such file"):
        lcp_latitude_deg(missing)
    short = tmp_path / "short.lcp"
    short.write_bytes(b"\x15\x00")
    with pytest.raises(DataFileError, match=f"LCP file '{short}': too short for an LCP header"):
        lcp_latitude_deg(short)
    north = _with_latitude(_write_lcp(tmp_path / "north.lcp", _lcp_bands()), 91)
    with pytest.raises(DataFileError, match=r"header latitude 91 is not in \[-90, 90\] degrees"):
        lcp_latitude_deg(north)


def test_lcp_in_feet_without_a_crs(tmp_path: Path) -> None:
    # No .prj: the header's LINEAR_UNIT gives the unit of the 30-unit cells, here feet (0.3048 m).
    path = _write_lcp(tmp_path / "feet-grid.lcp", _lcp_bands(), LINEAR_UNIT="FOOT")
    landscape = read_lcp(path)
    assert landscape.georef.crs_wkt is None
    assert landscape.cell_size_m == pytest.approx(30.0 * 0.3048, rel=1e-15)  # one multiplication's rounding
