"""The landscape a fire runs on: per-cell fuel, slope and aspect layers, kept in their own dtypes.

This module imports no raster library: it is the value that `firedevs.gis`'s readers produce and
that the forest models consume. Row 0 is the north edge, column 0 the west edge.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firedevs import units
from firedevs.errors import InvalidInputError

#: Fuel code of a cell with no fuel: nodata in any layer, or a barrier drawn by the user.
NO_FUEL = -1
#: The standard nonburnable fuel codes (Scott and Burgan 2005: NB1-NB9 are 91-99).
NONBURNABLE_CODES = range(91, 100)
#: The most cells a landscape may have: 2^31 - 1 index with int32, and already need some 20 GB.
MAX_CELLS = 2**31 - 1


class SlopeUnits(enum.Enum):
    """How the slope layer is expressed."""

    DEGREES = "degrees"
    PERCENT = "percent"  # rise over run times 100


@dataclass(frozen=True)
class GeoReference:
    """Where the grid lies on the map: a north-up affine transform and the CRS.

    ``transform`` is (a, b, c, d, e, f) in rasterio's (Affine) order: x = a*col + b*row + c,
    y = d*col + e*row + f for the cell corner (col, row); north-up means b = d = 0 and e < 0.
    ``crs_wkt`` is the CRS as WKT, or None when the file gave none.
    """

    transform: tuple[float, float, float, float, float, float]
    crs_wkt: str | None

    @classmethod
    def local(cls, rows: int, cell_size_m: float) -> GeoReference:
        """A grid not placed on the Earth: x east from the west edge, y north from the south edge, in metres."""
        return cls((cell_size_m, 0.0, 0.0, 0.0, -cell_size_m, rows * cell_size_m), None)

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell holding map point (x, y), which may lie outside the grid (north-up only)."""
        a, b, c, d, e, f = self.transform
        if b != 0.0 or d != 0.0:
            raise InvalidInputError(f"georeference: a rotated transform {self.transform} is not north-up")
        return math.floor((y - f) / e), math.floor((x - c) / a)

    def centre_of(self, row: int, col: int) -> tuple[float, float]:
        """Map (x, y) of the centre of cell (row, col)."""
        a, b, c, d, e, f = self.transform
        return c + a * (col + 0.5) + b * (row + 0.5), f + d * (col + 0.5) + e * (row + 0.5)


@dataclass(frozen=True)
class LandscapeSource:
    """The files a landscape was read from, as absolute paths: an LCP file, or GeoTIFF layers.

    Two scenarios naming the same files compare equal (their `Landscape` values, read twice, do not).
    """

    lcp: Path | None = None
    fuel: Path | None = None
    slope: Path | None = None
    aspect: Path | None = None
    slope_units: SlopeUnits | None = None
    elevation: Path | None = None

    def __post_init__(self) -> None:
        geotiffs = (self.fuel, self.slope, self.aspect, self.slope_units)
        if self.lcp is not None:
            if any(value is not None for value in (*geotiffs, self.elevation)):
                raise InvalidInputError("landscape source: an LCP file or GeoTIFF layers, not both")
        elif any(value is None for value in geotiffs):
            raise InvalidInputError("landscape source: GeoTIFF layers need fuel, slope, slope_units and aspect")
        for name in ("lcp", "fuel", "slope", "aspect", "elevation"):
            path = getattr(self, name)
            if path is not None:
                object.__setattr__(self, name, Path(path).absolute())  # frozen: this is its normalisation


@dataclass(frozen=True, eq=False)
class Landscape:
    """Per-cell layers of one grid, all of shape (rows, cols).

    ``fuel`` holds integer fuel model codes (any integer dtype; `NO_FUEL` or a code in
    `NONBURNABLE_CODES` means the cell is nonflammable); ``slope`` is in ``slope_units``;
    ``aspect_deg`` is the direction the slope faces, degrees clockwise from north. Layers may be
    read-only broadcast views (a uniform landscape costs no memory per cell).
    """

    fuel: np.ndarray
    slope: np.ndarray
    aspect_deg: np.ndarray
    slope_units: SlopeUnits
    cell_size_m: float
    elevation_m: np.ndarray | None = None
    georef: GeoReference | None = None
    #: The files it was read from; None for a landscape built in memory.
    source: LandscapeSource | None = None

    def __post_init__(self) -> None:
        shape = np.shape(self.fuel)
        if len(shape) != 2 or 0 in shape:
            raise InvalidInputError(f"landscape fuel layer: expected a 2-D raster, got shape {shape}")
        if np.asarray(self.fuel).dtype.kind not in "iu":
            raise InvalidInputError(f"landscape fuel layer: expected integer codes, got {self.fuel.dtype}")
        layers = {"slope": self.slope, "aspect": self.aspect_deg}
        if self.elevation_m is not None:
            layers["elevation"] = self.elevation_m
        for name, layer in layers.items():
            if np.shape(layer) != shape:
                raise InvalidInputError(
                    f"landscape {name} layer: shape {np.shape(layer)} differs from the fuel layer's {shape}"
                )
        if not (np.isfinite(self.cell_size_m) and self.cell_size_m > 0):
            raise InvalidInputError(f"landscape cell size: expected a positive number of metres, got {self.cell_size_m}")

    @property
    def rows(self) -> int:
        return int(np.shape(self.fuel)[0])

    @property
    def cols(self) -> int:
        return int(np.shape(self.fuel)[1])

    def nonflammable(self) -> np.ndarray:
        """Boolean raster: True where the cell has no fuel or a nonburnable code."""
        fuel = np.asarray(self.fuel)
        return (fuel == NO_FUEL) | ((fuel >= NONBURNABLE_CODES.start) & (fuel < NONBURNABLE_CODES.stop))

    def nonflammable_at(self, row: int, col: int) -> bool:
        """Whether the cell (row, col) has no fuel or a nonburnable code (one cell of `nonflammable()`)."""
        code = int(self.fuel[row, col])
        return code == NO_FUEL or code in NONBURNABLE_CODES

    def slope_deg_at(self, index: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
        """Slope in degrees (float64) of the cells (rows, cols) in `index` only."""
        slope = np.asarray(self.slope[index], dtype=np.float64)
        return slope if self.slope_units is SlopeUnits.DEGREES else units.slope_percent_to_degrees(slope)

    def window(self, row: int, col: int, rows: int, cols: int) -> Landscape:
        """The `rows` x `cols` cells from (row, col), the north-west corner, as views of these layers (no copy),
        georeferenced where they lie on the map. A window built from files has no `source` (it is not the files)."""
        if not (0 <= row and 0 <= col and rows >= 1 and cols >= 1 and row + rows <= self.rows and col + cols <= self.cols):
            raise InvalidInputError(
                f"landscape window: rows {row}..{row + rows - 1}, cols {col}..{col + cols - 1} are not inside the "
                f"landscape's {self.rows} x {self.cols} cells"
            )
        index = np.s_[row : row + rows, col : col + cols]
        georef = self.georef
        if georef is not None:
            a, b, c, d, e, f = georef.transform  # north-up: b = d = 0
            georef = GeoReference((a, b, c + col * a, d, e, f + row * e), georef.crs_wkt)
        return Landscape(
            fuel=self.fuel[index],
            slope=self.slope[index],
            aspect_deg=self.aspect_deg[index],
            slope_units=self.slope_units,
            cell_size_m=self.cell_size_m,
            elevation_m=None if self.elevation_m is None else self.elevation_m[index],
            georef=georef,
        )

    @classmethod
    def uniform(
        cls, rows: int, cols: int, cell_size_m: float, fuel_code: int, slope_deg: float, aspect_deg: float
    ) -> Landscape:
        """One fuel, slope and aspect everywhere, as read-only broadcast views (no memory per cell)."""
        shape = (rows, cols)
        return cls(
            fuel=np.broadcast_to(np.int16(fuel_code), shape),
            slope=np.broadcast_to(np.float64(slope_deg), shape),
            aspect_deg=np.broadcast_to(np.float64(aspect_deg), shape),
            slope_units=SlopeUnits.DEGREES,
            cell_size_m=float(cell_size_m),
        )
