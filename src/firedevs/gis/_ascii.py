"""ESRI ASCII grids written as FARSITE writes them (its `_ArrivalTime.asc`), and read back.

FARSITE's conventions, followed to the byte so that its files and ours can be compared directly (checked
against the flatland outputs in shared/data): a header of upper-case keys ``NCOLS``, ``NROWS``,
``XLLCORNER``, ``YLLCORNER``, ``CELLSIZE`` (C's ``%f``: six decimals) and ``NODATA_VALUE -9999.0``; then
one line per row, north first, each value as C's ``%09.3f`` followed by a space, ``-9999.0`` where there is
no value.  The format has one cell size, so only north-up grids of square cells can be written.  When the
grid has a CRS, it goes beside the grid in a ``.prj`` file (ESRI WKT), as GDAL's AAIGrid driver does.

The reader takes any ESRI ASCII grid (keys in any case, ``XLLCENTER``/``YLLCENTER``, values over any
number of lines) and a ``.prj`` beside it.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
import pyproj
from pyproj.enums import WktVersion

from firedevs.errors import DataFileError, InvalidInputError
from firedevs.gis._landscape import GeoReference

#: The no-data value of FARSITE's grids (and the format's usual one).
ASCII_NODATA = -9999.0
_NODATA_TEXT = b"-9999.0 "
_DECIMALS = 3
# C's %09.3f: at least 9 characters, so at least 5 digits before the point, zero-padded.
_MIN_INTEGER_DIGITS = 5
# Values up to this keep their thousandths within int64 (9.2e18) with room to spare.
_MAX_VALUE = 1e12
_THREE_DIGITS_PACKED = np.frombuffer(b"".join(b"%03d " % number for number in range(1000)), dtype=np.uint32)
# Cells formatted per block: its byte buffers take about 30 bytes per cell.
_BLOCK_CELLS = 1_000_000
_HEADER_KEYS = ("ncols", "nrows", "xllcorner", "xllcenter", "yllcorner", "yllcenter", "cellsize", "nodata_value")


@dataclass(frozen=True, eq=False)
class AsciiGrid:
    """A grid read from an ESRI ASCII file: float64 values (NaN where the file has its no-data value),
    where it lies (north-up; the CRS from a ``.prj`` beside it, else None) and that no-data value."""

    values: np.ndarray
    georef: GeoReference
    nodata_value: float | None


def _square_north_up(georef: GeoReference, where: str) -> float:
    a, b, c, d, e, f = georef.transform
    if b != 0.0 or d != 0.0 or e >= 0.0 or a <= 0.0:
        raise InvalidInputError(f"{where}: the ASCII grid format needs a north-up grid, "
                                f"got transform {georef.transform}")  # fmt: skip
    if not math.isclose(a, -e, rel_tol=1e-9):
        raise InvalidInputError(f"{where}: the ASCII grid format needs square cells, got {a} by {-e}")
    return a


def _thousandths(values: np.ndarray) -> np.ndarray:
    """`values` rounded to whole thousandths as C's printf rounds them: the exact binary value to the
    nearest, ties to even.  int64."""
    scaled = values * 1000.0
    rounded = np.rint(scaled)
    # scaled carries a rounding error of half an ulp, which can move a value across a half-thousandth
    # (0.0005 is stored a little above it, yet 0.0005 * 1000 is exactly 0.5): settle those few exactly.
    near_tie = np.abs(scaled - np.floor(scaled) - 0.5) <= 4.0 * np.spacing(scaled)
    thousandths = rounded.astype(np.int64)
    for index in zip(*np.nonzero(near_tie), strict=True):
        thousandths[index] = round(Fraction(float(values[index])) * 1000)
    return thousandths


def _as_text(numbers: np.ndarray) -> np.ndarray:
    """Numbers in [0, 1000) as three digit characters each: uint8, shape (*numbers.shape, 3)."""
    # Each number's text packed in a uint32 and taken from a table: much faster than indexing a 2-D table.
    packed = np.take(_THREE_DIGITS_PACKED, numbers)
    return packed.view(np.uint8).reshape(*numbers.shape, 4)[..., :3]


def _format_block(values: np.ndarray) -> bytes:
    """Rows of `values` (NaN: no data) as FARSITE writes them, each line ending in a space and a newline."""
    rows, cols = values.shape
    missing = np.isnan(values)
    thousandths = _thousandths(np.where(missing, 0.0, values))
    whole, fraction = np.divmod(thousandths, 1000)
    digits = np.full(whole.shape, _MIN_INTEGER_DIGITS, dtype=np.int64)
    largest = int(whole.max(initial=0))
    for power in range(_MIN_INTEGER_DIGITS, len(str(largest))):
        digits += whole >= 10**power
    # The whole part in groups of three digits, then the point, the decimals and a space.
    groups = -(-max(_MIN_INTEGER_DIGITS, len(str(largest))) // 3)
    field = 3 * groups + 1 + _DECIMALS + 1
    text = np.empty((rows, cols, field), dtype=np.uint8)
    for group in range(groups):
        text[..., 3 * group : 3 * group + 3] = _as_text(whole // 1000 ** (groups - 1 - group) % 1000)
    text[..., 3 * groups] = ord(".")
    text[..., 3 * groups + 1 : 3 * groups + 4] = _as_text(fraction)
    text[..., -1] = ord(" ")
    # A cell drops the leading zeros beyond its width; a missing cell is -9999.0 and a space.
    keep = np.arange(field) >= (3 * groups - digits)[..., None]
    text[missing, : len(_NODATA_TEXT)] = np.frombuffer(_NODATA_TEXT, dtype=np.uint8)
    keep[missing] = np.arange(field) < len(_NODATA_TEXT)
    newline = np.full((rows, 1), ord("\n"), dtype=np.uint8)
    lines = np.concatenate((text.reshape(rows, cols * field), newline), axis=1)
    kept = np.concatenate((keep.reshape(rows, cols * field), np.ones((rows, 1), dtype=bool)), axis=1)
    return lines[kept].tobytes()


def write_ascii_grid(path: str | os.PathLike[str], values: np.ndarray, georef: GeoReference) -> list[Path]:
    """Write non-negative `values` (rows, cols), NaN where there is none, as FARSITE's ESRI ASCII grid;
    with a ``.prj`` beside it when `georef` has a CRS.  The paths written."""
    path = Path(path)
    where = f"ASCII grid {str(path)!r}"
    values = np.asarray(values, dtype=np.float64)
    if values.ndim != 2 or 0 in values.shape:
        raise InvalidInputError(f"{where}: expected a 2-D array, got shape {values.shape}")
    bad = ~np.isnan(values) & ~((values >= 0.0) & (values <= _MAX_VALUE))
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        raise InvalidInputError(f"{where}: values must be in [0, {_MAX_VALUE:g}] (or NaN for none); {int(bad.sum())} "
                                f"are not, first {values[row, col]} at row {row}, col {col}")  # fmt: skip
    cell = _square_north_up(georef, where)
    rows, cols = values.shape
    x_west, y_north = georef.transform[2], georef.transform[5]
    header = (f"NCOLS {cols}\nNROWS {rows}\nXLLCORNER {x_west:f}\nYLLCORNER {y_north - rows * cell:f}\n"
              f"CELLSIZE {cell:f}\nNODATA_VALUE {ASCII_NODATA:.1f}\n")  # fmt: skip
    written = [path]
    try:
        with open(path, "wb") as stream:
            stream.write(header.encode("ascii"))
            rows_per_block = max(1, _BLOCK_CELLS // cols)
            for first in range(0, rows, rows_per_block):
                stream.write(_format_block(values[first : first + rows_per_block]))
        if georef.crs_wkt is not None:
            prj = path.with_suffix(".prj")
            prj.write_text(pyproj.CRS.from_wkt(georef.crs_wkt).to_wkt(WktVersion.WKT1_ESRI))
            written.append(prj)
    except OSError as error:
        raise DataFileError(f"cannot write {where}: {error}") from error
    return written


def _header_number(path: Path, line: int, key: str, text: str, *, integer: bool = False) -> float:
    try:
        number = int(text) if integer else float(text)
    except ValueError:
        kind = "an integer" if integer else "a number"
        where = f"ASCII grid {str(path)!r} line {line}"
        raise DataFileError(f"{where}: {key.upper()} must be {kind}, got {text!r}") from None
    if integer and number <= 0 or not integer and not math.isfinite(number):
        raise DataFileError(f"ASCII grid {str(path)!r} line {line}: {key.upper()} {text} is out of range")
    return number


def read_ascii_grid(path: str | os.PathLike[str]) -> AsciiGrid:
    """Read an ESRI ASCII grid (and the ``.prj`` beside it, if any).  A `DataFileError` names the file
    and line of anything wrong."""
    path = Path(path)
    where = f"ASCII grid {str(path)!r}"
    try:
        lines = path.read_bytes().split(b"\n")
    except OSError as error:
        raise DataFileError(f"cannot read {where}: {error}") from error
    header: dict[str, tuple[int, str]] = {}
    first_data = 0
    for number, raw in enumerate(lines, start=1):
        fields = raw.decode("ascii", errors="replace").split()
        if not fields:
            continue
        if fields[0][0].isalpha():
            key = fields[0].lower()
            if key not in _HEADER_KEYS or len(fields) != 2:
                raise DataFileError(f"{where} line {number}: expected a header line 'KEY value' (keys "
                                    f"{', '.join(k.upper() for k in _HEADER_KEYS)}), got {raw[:60]!r}")  # fmt: skip
            if key in header:
                raise DataFileError(f"{where} line {number}: {key.upper()} given twice")
            header[key] = (number, fields[1])
            continue
        first_data = number - 1
        break
    else:
        first_data = len(lines)
    for required in ("ncols", "nrows", "cellsize"):
        if required not in header:
            raise DataFileError(f"{where}: header has no {required.upper()}")
    for axis in ("x", "y"):
        if (f"{axis}llcorner" in header) == (f"{axis}llcenter" in header):
            raise DataFileError(f"{where}: header needs one of {axis.upper()}LLCORNER and {axis.upper()}LLCENTER")
    numbers = {key: _header_number(path, line, key, text, integer=key in ("ncols", "nrows"))
               for key, (line, text) in header.items()}  # fmt: skip
    cols, rows, cell = int(numbers["ncols"]), int(numbers["nrows"]), numbers["cellsize"]
    if cell <= 0.0:
        raise DataFileError(f"{where} line {header['cellsize'][0]}: CELLSIZE must be > 0, got {cell}")
    x_west = numbers["xllcorner"] if "xllcorner" in numbers else numbers["xllcenter"] - cell / 2
    y_south = numbers["yllcorner"] if "yllcorner" in numbers else numbers["yllcenter"] - cell / 2
    tokens = b" ".join(lines[first_data:]).split()
    try:
        values = np.array(tokens, dtype=np.float64)
    except ValueError:
        raise DataFileError(f"{where} line {_bad_line(lines, first_data)}: a value is not a number") from None
    if values.size != rows * cols:
        raise DataFileError(f"{where}: header says {rows} x {cols} = {rows * cols} values, the file has {values.size}")
    values = values.reshape(rows, cols)
    nodata = numbers.get("nodata_value")
    if nodata is not None:
        values[values == nodata] = np.nan
    crs_wkt = None
    prj = path.with_suffix(".prj")
    if prj.is_file():
        try:
            crs_wkt = pyproj.CRS.from_wkt(prj.read_text()).to_wkt()
        except (OSError, pyproj.exceptions.CRSError) as error:
            raise DataFileError(f"{where}: its CRS file {str(prj)!r} cannot be read: {error}") from error
    georef = GeoReference((cell, 0.0, x_west, 0.0, -cell, y_south + rows * cell), crs_wkt)
    return AsciiGrid(values=values, georef=georef, nodata_value=nodata)


def _bad_line(lines: list[bytes], first_data: int) -> int:
    """The number (from 1) of the first data line holding a token that is not a number."""
    for number, raw in enumerate(lines[first_data:], start=first_data + 1):
        try:
            np.array(raw.split(), dtype=np.float64)
        except ValueError:
            return number
    raise AssertionError("no bad line, yet the values did not convert")  # the caller saw one fail
