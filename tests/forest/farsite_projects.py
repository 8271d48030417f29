"""Tiny FARSITE projects written into a test's folder: an inputs file, its RAWS weather stream, a flat LCP
landscape and a one-point ignition, on a 20 x 30 grid of 30 m cells in CONUS Albers (EPSG:5070)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rasterio
import rasterio.shutil
import shapely
from rasterio.crs import CRS
from rasterio.transform import Affine

from ..gis.vector_files import write_vector

# The grid's north-west corner is at (1000, 2000).
ROWS, COLS, CELL = 20, 30, 30.0
X0, Y0 = 1000.0, 2000.0
#: Three hourly RAWS records from 12:00 (77 F, 25 % humidity): 3, 6 and 3 mph, from 0, 90 and 180 degrees.
RAWS = "RAWS_ELEVATION: 500\nRAWS_UNITS: English\nRAWS: 3\n" + "".join(
    f"2013 4 26 {hour}00 77 25 0.00 {speed} {direction} 25\n"
    for hour, speed, direction in ((12, 3, 0), (13, 6, 90), (14, 3, 180))
)


def map_point(col: float, row: float) -> tuple[float, float]:
    """Map coordinates (EPSG:5070) of a grid-space point (col, row in cells from the north-west corner)."""
    return X0 + col * CELL, Y0 - row * CELL


def write_lcp(path: Path, *, latitude: int = 45, fuel: np.ndarray | None = None) -> Path:
    """A flat landscape (grass, fuel model 1, unless `fuel` says otherwise; elevation 100 m) as an LCP file,
    through GDAL's LCP driver."""
    bands = np.zeros((5, ROWS, COLS), dtype=np.int16)  # elevation, slope, aspect, fuel, canopy cover
    bands[0], bands[3] = 100, 1 if fuel is None else fuel
    staging = path.with_suffix(".staging.tif")
    with rasterio.open(staging, "w", driver="GTiff", width=COLS, height=ROWS, count=5, dtype="int16",
                       crs=CRS.from_epsg(5070), transform=Affine(CELL, 0.0, X0, 0.0, -CELL, Y0)) as raster:  # fmt: skip
        raster.write(bands)
    rasterio.shutil.copy(staging, path, driver="LCP", LATITUDE=latitude, LINEAR_UNIT="METER")
    return path


def project(tmp_path: Path, *, raws: str = RAWS, extra: str = "", end: str = "1500",
            moistures: str = "1\n0 3 4 6 70 100\n", fuel: np.ndarray | None = None) -> dict[str, Path]:
    """inputs file (its RAWS stream in weather.raws), landscape and a one-point ignition at cell (10, 5): the
    paths by role ("input", "lcp", "ignition"). The run lasts from 12:00 to ``end`` (hhmm) on April 26."""
    (tmp_path / "weather.raws").write_text(raws)
    inputs = tmp_path / "project.input"
    inputs.write_text(
        "FARSITE INPUTS FILE VERSION 1.0\nFARSITE_START_TIME: 04 26 1200\n"
        f"FARSITE_END_TIME: 04 26 {end}\nFARSITE_TIMESTEP: 60\nFUEL_MOISTURES_DATA: {moistures}"
        "RAWS_FILE: C:/elsewhere/weather.raws\n" + extra  # found beside the inputs file, as FARSITE projects need
    )
    return {
        "input": inputs,
        "lcp": write_lcp(tmp_path / "land.lcp", fuel=fuel),
        "ignition": write_vector(tmp_path / "ignition.shp", [shapely.Point(map_point(5.5, 10.5))]),
    }
