"""Landscapes read from GeoTIFF layers and FARSITE/FlamMap LCP files (and an LCP header's latitude), and
rasters written as GeoTIFF.

The one module of firedevs that imports rasterio.  Every layer is read in its own dtype (an int16 layer
stays int16) and checked: single band, north-up, square cells, the same grid and CRS as the fuel layer,
slopes in [0, 90) degrees (or >= 0 percent), aspects in [0, 360] or -1 (LANDFIRE's "flat"), fuel codes
that are fuel models.  Nodata in any layer makes the cell nonflammable (`NO_FUEL`).  Every failure is a
`DataFileError` naming the file, and the layer.
"""

from __future__ import annotations

import math
import os
import struct
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import rasterio
from rasterio.errors import NotGeoreferencedWarning, RasterioError
from rasterio.transform import Affine

from firedevs import units
from firedevs.errors import DataFileError, InvalidInputError
from firedevs.fire import FUEL_MODELS
from firedevs.fire.fuel_models import known_fuel_codes
from firedevs.gis._landscape import MAX_CELLS, NO_FUEL, GeoReference, Landscape, LandscapeSource, SlopeUnits

_MAX_SLOPE_DEG = 90.0
# A percent slope must stay below 90 degrees once converted (1e18 % rounds to 90.0 in float64, and inf is
# 90): 10^6 % is 89.994 degrees, steeper than a metre-cell DEM's vertical kilometre cliff (10^5 %).
_MAX_SLOPE_PERCENT = 1.0e6
_FULL_TURN_DEG = 360.0
# LANDFIRE's aspect of a flat cell (LANDFIRE data dictionary, "Aspect": -1 = flat).
_FLAT_ASPECT = -1
# Two layers are on the same grid when their transforms agree to this fraction of a cell: GeoTIFF
# writers round the origin in the last bits, never by a visible fraction of a cell.
_GRID_TOLERANCE_CELLS = 1e-6
# FARSITE's no-data value in LCP layers (FARSITE technical documentation, landscape file format).
_LCP_NODATA = -9999
# GDAL's LCP driver names the header's unit codes in these band tags (GDAL, frmts/raw/lcpdataset.cpp).
_LCP_BANDS = ("Elevation", "Slope", "Aspect", "Fuel models")
_LCP_SLOPE_UNITS = {"0": SlopeUnits.DEGREES, "1": SlopeUnits.PERCENT}
_LCP_ELEVATION_METRES = "0"
_LCP_ELEVATION_FEET = "1"
_LCP_ASPECT_GRASS_DEGREES = "1"  # counterclockwise from east
_LCP_ASPECT_AZIMUTH = "2"  # clockwise from north
# The header's unit of the grid's coordinates, used when no .prj gives a CRS.
_LCP_LINEAR_UNITS = {"Meters": 1.0, "Feet": units.M_PER_FT}
# Byte offset of the latitude (int32 little-endian, degrees) in an LCP file's header (FARSITE's ``headdata``:
# crown fuels flag, ground fuels flag, then the latitude).
_LCP_LATITUDE_OFFSET = 8
_KNOWN_FUEL_CODES = np.array(sorted(FUEL_MODELS), dtype=np.int64)


@dataclass(frozen=True)
class _Layer:
    """One band as read: its values in their own dtype, where it is nodata, and its grid."""

    name: str
    path: Path
    values: np.ndarray
    nodata: np.ndarray  # bool, True where the file says no data
    transform: Affine
    crs: rasterio.crs.CRS | None


def _where(path: Path, layer: str) -> str:
    return f"{layer} layer {str(path)!r}"


def _read_band(path: Path, layer: str, band: int | None = None) -> _Layer:
    """Band `band` of `path` (the only band when None), with its nodata mask."""
    path = Path(path)
    where = _where(path, layer)
    _check_is_file(where, path)
    try:
        with warnings.catch_warnings():
            # A file without a transform is refused below, with a clearer message than rasterio's warning.
            warnings.simplefilter("ignore", NotGeoreferencedWarning)
            with rasterio.open(path) as dataset:
                if band is None:
                    if dataset.count != 1:
                        raise DataFileError(f"{where}: expected one band, found {dataset.count}")
                    band = 1
                # Before reading: a small compressed file may unpack to more memory than there is.
                if dataset.width * dataset.height > MAX_CELLS:
                    raise DataFileError(f"{where}: {dataset.height:,} x {dataset.width:,} cells, more than the "
                                        f"{MAX_CELLS:,} a landscape may have")  # fmt: skip
                values = dataset.read(band)
                nodata_value = dataset.nodatavals[band - 1]
                transform, crs = dataset.transform, dataset.crs
    except RasterioError as error:
        # GDAL's own reason is often on the chained error ("Read failed. See previous exception").
        reason = f"{error}: {error.__cause__}" if error.__cause__ is not None else str(error)
        raise DataFileError(f"{where}: cannot read it as a raster (truncated or corrupt?): {reason}") from None
    _check_transform(where, transform, crs)
    if nodata_value is None:
        nodata = np.zeros(values.shape, dtype=bool)
    elif math.isnan(nodata_value):
        nodata = np.isnan(values)
    else:
        nodata = values == nodata_value
    if values.dtype.kind == "f":
        undeclared = np.isnan(values) & ~nodata
        if np.any(undeclared):
            raise DataFileError(f"{where}: {_count_and_first(undeclared, transform)} NaN but NaN is not the "
                                "layer's nodata value")  # fmt: skip
    return _Layer(layer, path, values, nodata, transform, crs)


def _check_is_file(where: str, path: Path) -> None:
    if path.is_dir():
        raise DataFileError(f"{where}: is a directory, not a file")
    if not path.is_file():
        raise DataFileError(f"{where}: no such file")


def _check_transform(where: str, transform: Affine, crs: object) -> None:
    if transform.is_identity and crs is None:
        raise DataFileError(f"{where}: no georeference (no transform), so its cell size is unknown")
    if transform.b != 0.0 or transform.d != 0.0:
        raise DataFileError(f"{where}: rotated or sheared transform {tuple(transform)[:6]}; only north-up "
                            "rasters are supported (warp it to north-up first, e.g. with gdalwarp)")  # fmt: skip
    if not (transform.a > 0.0 and transform.e < 0.0):
        raise DataFileError(f"{where}: transform {tuple(transform)[:6]} is not north-up (expected a cell width "
                            "> 0 and a cell height < 0: row 0 north, column 0 west)")  # fmt: skip
    if not math.isclose(transform.a, -transform.e, rel_tol=1e-9):
        raise DataFileError(f"{where}: cells of {transform.a:g} x {-transform.e:g} map units are not square")


def _count_and_first(mask: np.ndarray, transform: Affine) -> str:
    """'3 cells are' ... with the first of them (row, col, map x, y), in row-major order."""
    count = int(np.count_nonzero(mask))
    row, col = np.unravel_index(int(np.argmax(mask)), mask.shape)
    x, y = transform.c + transform.a * (col + 0.5), transform.f + transform.e * (row + 0.5)  # north-up, checked
    return f"{count:,} cell{'s are' if count > 1 else ' is'} (first at row {row}, col {col}, x {x:.10g}, y {y:.10g})"


def _check_same_grid(reference: _Layer, layer: _Layer) -> None:
    where = _where(layer.path, layer.name)
    if layer.values.shape != reference.values.shape:
        raise DataFileError(f"{where}: shape {layer.values.shape} (rows, cols) differs from the "
                            f"{reference.name} layer's {reference.values.shape}")  # fmt: skip
    if not layer.transform.almost_equals(reference.transform, precision=_GRID_TOLERANCE_CELLS * reference.transform.a):
        raise DataFileError(f"{where}: transform {tuple(layer.transform)[:6]} differs from the {reference.name} "
                            f"layer's {tuple(reference.transform)[:6]}")  # fmt: skip
    if layer.crs != reference.crs:
        def name(crs: rasterio.crs.CRS | None) -> str:
            return "none" if crs is None else crs.to_string()

        raise DataFileError(f"{where}: CRS {name(layer.crs)} differs from the {reference.name} layer's "
                            f"{name(reference.crs)}")  # fmt: skip


def _check_range(
    layer: _Layer, nodata: np.ndarray, low: float, high: float | None, what: str, *, high_inclusive: bool = False,
    allow: int | None = None,
) -> None:
    """Every value outside `nodata` in [low, high) (or [low, high], or >= low when high is None), or `allow`."""
    # In float64: compared in a float32 layer's own type, a bound like 90 would round with the values.
    values = layer.values
    bad = values < np.float64(low)
    if high is not None:
        bad |= (values > np.float64(high)) if high_inclusive else (values >= np.float64(high))
    if allow is not None:
        bad &= values != allow
    bad &= ~nodata
    if np.any(bad):
        found = values[bad]
        raise DataFileError(f"{_where(layer.path, layer.name)}: {_count_and_first(bad, layer.transform)} outside "
                            f"{what} (values from {found.min():g} to {found.max():g})")  # fmt: skip


def _fuel_codes(layer: _Layer, nodata: np.ndarray) -> np.ndarray:
    """The fuel layer as integer codes, `NO_FUEL` where `nodata` (in any layer); unknown codes elsewhere
    are an error."""
    where = _where(layer.path, layer.name)
    values = layer.values
    if values.dtype.kind == "f":
        valid = values[~nodata]
        # An infinity equals its rounding: it is reported among the unknown codes below, as itself.
        if not np.all(valid == np.round(valid)):
            raise DataFileError(f"{where}: fuel codes must be whole numbers, found fractional values")
    elif values.dtype.kind not in "iu":
        raise DataFileError(f"{where}: fuel codes must be integers, got {values.dtype}")
    # In the layer's own type, before any conversion (a float code of 1e20 or inf has no int32).
    unknown = ~np.isin(values, _KNOWN_FUEL_CODES) & ~nodata
    if np.any(unknown):
        codes = np.unique(values[unknown])
        # Whole codes in full (123456789, not 1.23457e+08), others (inf, 1e20) as floats.
        shown = [f"{code:.0f}" if math.isfinite(code) and abs(code) < 2**53 else f"{code:g}"
                 for code in codes[:10].tolist()]  # fmt: skip
        listed = ", ".join(shown) + (", ..." if codes.size > 10 else "")
        raise DataFileError(f"{where}: {_count_and_first(unknown, layer.transform)} not a fuel model (codes "
                            f"{listed}; known: {known_fuel_codes()})")  # fmt: skip
    if values.dtype.kind == "f":
        values = np.where(nodata, 0, values).astype(np.int32)
    # A code of NO_FUEL (-1) must fit: uint8 and uint16 layers widen to the smallest signed type that holds them.
    fuel = values.astype(np.result_type(values.dtype, np.int8), copy=False)
    fuel[nodata] = NO_FUEL
    return fuel


def _cell_size_m(layer: _Layer, metres_per_unit_without_crs: float = 1.0) -> float:
    """The side of a cell in metres: the transform's pixel width in the CRS's linear unit (without a CRS,
    in units of `metres_per_unit_without_crs`).  A geographic CRS has cells in degrees: refused."""
    crs = layer.crs
    if crs is None:
        return float(layer.transform.a) * metres_per_unit_without_crs
    if not crs.is_projected:
        raise DataFileError(f"{_where(layer.path, layer.name)}: CRS {crs.to_string()} is not projected (its cells "
                            "are in degrees); reproject the layers to a projected CRS, e.g. with gdalwarp")  # fmt: skip
    _, metres_per_unit = crs.linear_units_factor
    return float(layer.transform.a) * metres_per_unit


def _georef(layer: _Layer) -> GeoReference:
    return GeoReference(tuple(float(v) for v in tuple(layer.transform)[:6]),
                        None if layer.crs is None else layer.crs.to_wkt())  # fmt: skip


def _landscape(
    fuel: _Layer, slope: _Layer, aspect: _Layer, elevation: _Layer | None, slope_units: SlopeUnits,
    source: LandscapeSource, metres_per_unit_without_crs: float = 1.0,
) -> Landscape:
    """Check the layers against each other and their domains; the landscape they make."""
    layers = [slope, aspect] + ([elevation] if elevation is not None else [])
    for layer in layers:
        _check_same_grid(fuel, layer)
    # A cell without data in one layer is nonflammable, so the values of its other layers are never used.
    nodata = fuel.nodata.copy()
    for layer in layers:
        nodata |= layer.nodata
    if slope_units is SlopeUnits.DEGREES:
        _check_range(slope, nodata, 0.0, _MAX_SLOPE_DEG, "[0, 90) degrees")
    else:
        _check_range(slope, nodata, 0.0, _MAX_SLOPE_PERCENT, f"slopes >= 0 percent and below {_MAX_SLOPE_PERCENT:g}")
    if elevation is not None and elevation.values.dtype.kind == "f":
        infinite = np.isinf(elevation.values) & ~nodata  # NaN was refused on reading, unless it is nodata
        if np.any(infinite):
            raise DataFileError(f"{_where(elevation.path, elevation.name)}: {_count_and_first(infinite, elevation.transform)} "
                                "infinite; expected finite elevations in metres (or the layer's nodata value)")  # fmt: skip
    _check_range(aspect, nodata, 0.0, _FULL_TURN_DEG, "[0, 360] degrees (or -1: flat)", high_inclusive=True,
                 allow=_FLAT_ASPECT)  # fmt: skip
    fuel_codes = _fuel_codes(fuel, nodata)
    # 0 keeps every slope and aspect in its domain, for code that computes over whole layers.
    for layer in (slope, aspect):
        layer.values[nodata] = 0
    return Landscape(
        fuel=fuel_codes,
        slope=slope.values,
        aspect_deg=aspect.values,
        slope_units=slope_units,
        cell_size_m=_cell_size_m(fuel, metres_per_unit_without_crs),
        elevation_m=None if elevation is None else elevation.values,
        georef=_georef(fuel),
        source=source,
    )


def read_geotiff_landscape(
    fuel: str | os.PathLike[str],
    slope: str | os.PathLike[str],
    aspect: str | os.PathLike[str],
    slope_units: SlopeUnits,
    elevation: str | os.PathLike[str] | None = None,
) -> Landscape:
    """A landscape from single-band GeoTIFF layers: fuel model codes, slope in `slope_units`, aspect
    (degrees clockwise from north, the direction the slope faces) and, optionally, elevation in metres."""
    if not isinstance(slope_units, SlopeUnits):
        raise InvalidInputError(f"slope_units: expected a SlopeUnits, got {slope_units!r}")
    source = LandscapeSource(fuel=Path(fuel), slope=Path(slope), aspect=Path(aspect), slope_units=slope_units,
                             elevation=None if elevation is None else Path(elevation))  # fmt: skip
    layers = [_read_band(source.fuel, "fuel"), _read_band(source.slope, "slope"), _read_band(source.aspect, "aspect")]
    elevation_layer = None if source.elevation is None else _read_band(source.elevation, "elevation")
    return _landscape(*layers, elevation_layer, slope_units, source)


def read_lcp(path: str | os.PathLike[str]) -> Landscape:
    """A landscape from a FARSITE/FlamMap LCP file, with the units its header gives (through GDAL's LCP
    driver).  Its canopy bands are not read: surface fire needs only elevation, slope, aspect and fuel."""
    source = LandscapeSource(lcp=Path(path))
    path = source.lcp
    where = f"LCP file {str(path)!r}"
    _check_is_file(where, path)
    try:
        with rasterio.open(path) as dataset:
            driver, descriptions, linear_unit = dataset.driver, dataset.descriptions, dataset.tags().get("LINEAR_UNIT")
            tags = {name: dataset.tags(index + 1) for index, name in enumerate(descriptions)}
    except RasterioError as error:
        raise DataFileError(f"{where}: cannot read it as a landscape: {error}") from None
    if driver != "LCP":
        raise DataFileError(f"{where}: GDAL reads it as {driver}, not as an LCP landscape file")
    missing = [name for name in _LCP_BANDS if name not in descriptions]
    if missing:
        raise DataFileError(f"{where}: no {', '.join(missing)} band (bands: {', '.join(map(str, descriptions))})")
    band = {name: descriptions.index(name) + 1 for name in _LCP_BANDS}
    slope_units = _lcp_unit(where, tags["Slope"], "SLOPE_UNIT", _LCP_SLOPE_UNITS)
    aspect_unit = tags["Aspect"].get("ASPECT_UNIT")
    elevation_unit = tags["Elevation"].get("ELEVATION_UNIT")
    if aspect_unit not in (_LCP_ASPECT_AZIMUTH, _LCP_ASPECT_GRASS_DEGREES):
        raise DataFileError(f"{where}: aspect in {tags['Aspect'].get('ASPECT_UNIT_NAME', aspect_unit)!r} is not "
                            "supported (azimuth or GRASS degrees are)")  # fmt: skip
    if elevation_unit not in (_LCP_ELEVATION_METRES, _LCP_ELEVATION_FEET):
        raise DataFileError(f"{where}: elevation unit {elevation_unit!r} is neither metres (0) nor feet (1)")
    layers = {name: _read_band(path, f"LCP {name.lower()}", band[name]) for name in _LCP_BANDS}
    if layers["Fuel models"].crs is None and linear_unit not in _LCP_LINEAR_UNITS:
        raise DataFileError(f"{where}: no CRS (no .prj beside it) and a header LINEAR_UNIT {linear_unit!r} that is "
                            f"none of {', '.join(_LCP_LINEAR_UNITS)}, so its cell size is unknown")  # fmt: skip
    for layer in layers.values():
        np.logical_or(layer.nodata, layer.values == _LCP_NODATA, out=layer.nodata)
    aspect = layers["Aspect"]
    if aspect_unit == _LCP_ASPECT_GRASS_DEGREES:
        # GRASS degrees turn counterclockwise from east; azimuth = 90 - GRASS, in [0, 360).
        aspect.values[...] = np.where(aspect.nodata, aspect.values, (90 - aspect.values.astype(np.int32)) % 360)
    elevation = layers["Elevation"]
    if elevation_unit == _LCP_ELEVATION_FEET:
        # In float32, not float64: no float64 copy of a whole layer.
        metres = elevation.values.astype(np.float32) * np.float32(units.M_PER_FT)
        elevation = _Layer(elevation.name, elevation.path, metres, elevation.nodata, elevation.transform, elevation.crs)
    metres_per_unit = _LCP_LINEAR_UNITS.get(linear_unit, 1.0)
    return _landscape(layers["Fuel models"], layers["Slope"], aspect, elevation, slope_units, source, metres_per_unit)


def lcp_latitude_deg(path: str | os.PathLike[str]) -> float:
    """The latitude (degrees north) an LCP file's header gives; `DataFileError` when it cannot be read.

    Not part of the `Landscape` `read_lcp` returns: only dead fuel moisture conditioning needs it."""
    path = Path(path)
    try:
        with path.open("rb") as file:
            header = file.read(_LCP_LATITUDE_OFFSET + 4)
    except OSError as error:
        raise DataFileError(f"LCP file {str(path)!r}: cannot read its header: {error.strerror}") from None
    if len(header) < _LCP_LATITUDE_OFFSET + 4:
        raise DataFileError(f"LCP file {str(path)!r}: too short for an LCP header")
    (latitude,) = struct.unpack_from("<i", header, _LCP_LATITUDE_OFFSET)
    if not -90 <= latitude <= 90:
        raise DataFileError(f"LCP file {str(path)!r}: header latitude {latitude} is not in [-90, 90] degrees")
    return float(latitude)


def _lcp_unit(where: str, tags: Mapping[str, str], key: str, known: Mapping[str, SlopeUnits]) -> SlopeUnits:
    code = tags.get(key)
    if code not in known:
        raise DataFileError(f"{where}: header {key} {code!r} is none of {', '.join(known)}")
    return known[code]


def read_landscape(source: LandscapeSource) -> Landscape:
    """The landscape of these files."""
    if source.lcp is not None:
        return read_lcp(source.lcp)
    return read_geotiff_landscape(source.fuel, source.slope, source.aspect, source.slope_units, source.elevation)


def read_raster(path: str | os.PathLike[str], layer: str) -> tuple[np.ndarray, GeoReference]:
    """A one-band north-up GeoTIFF as float64 values (NaN where it says no data) and its georeference;
    `layer` names it in errors (a `DataFileError` naming the file)."""
    band = _read_band(Path(path), layer)
    _check_transform(_where(band.path, layer), band.transform, band.crs)
    values = band.values.astype(np.float64)
    values[band.nodata] = np.nan
    return values, _georef(band)


def write_raster(
    path: str | os.PathLike[str],
    array: np.ndarray,
    georef: GeoReference,
    *,
    description: str,
    units_name: str,
    nodata: float | None,
    tags: Mapping[str, str] | None = None,
) -> None:
    """Write a 2-D array as a one-band, deflate-compressed GeoTIFF on `georef`'s grid and CRS.

    `description` and `units_name` go in the band's description and tags; a `DataFileError` names the file.
    """
    rows, cols = array.shape
    float_predictor = 3 if array.dtype.kind == "f" else 2
    profile = {
        "driver": "GTiff", "height": rows, "width": cols, "count": 1, "dtype": array.dtype.name,
        "nodata": nodata, "transform": Affine(*georef.transform), "crs": georef.crs_wkt,
        "compress": "deflate", "predictor": float_predictor, "BIGTIFF": "IF_SAFER",
    }  # fmt: skip
    try:
        with rasterio.open(Path(path), "w", **profile) as raster:
            raster.write(array, 1)
            raster.set_band_description(1, f"{description} ({units_name})")
            raster.update_tags(1, units=units_name, description=description)
            if tags:
                raster.update_tags(**tags)
    except RasterioError as error:
        raise DataFileError(f"cannot write raster {str(path)!r}: {error}") from error
