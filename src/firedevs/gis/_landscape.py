"""The landscape a fire runs on: per-cell fuel, slope and aspect layers, kept in their own dtypes.

This module imports no raster library: it is the value that `firedevs.gis`'s readers produce and
that the forest models consume. Row 0 is the north edge, column 0 the west edge.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from firedevs.errors import InvalidInputError

#: Fuel code of a cell with no fuel: nodata in any layer, or a barrier drawn by the user.
NO_FUEL = -1
#: The standard nonburnable fuel codes (Scott and Burgan 2005: NB1-NB9 are 91-99).
NONBURNABLE_CODES = range(91, 100)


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
