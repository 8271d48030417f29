"""Tiny GeoTIFF layers written with rasterio for the tests, and the shared reference data when present."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import rasterio
from rasterio.crs import CRS
from rasterio.transform import Affine

# A 30 m grid in UTM 13N, so that map x, y differ from (col, row) and from each other.
CELL_M = 30.0
ORIGIN_X, ORIGIN_Y = 651000.0, 4511700.0
TRANSFORM = Affine(CELL_M, 0.0, ORIGIN_X, 0.0, -CELL_M, ORIGIN_Y)
CRS_UTM13 = CRS.from_epsg(32613)


def write_tif(
    path: Path, array: np.ndarray, *, transform: Affine = TRANSFORM, crs: CRS | None = CRS_UTM13,
    nodata: float | None = None,
) -> Path:
    """One band (or a (bands, rows, cols) stack) as a GeoTIFF."""
    stack = array if array.ndim == 3 else array[None]
    with rasterio.open(path, "w", driver="GTiff", height=stack.shape[1], width=stack.shape[2], count=stack.shape[0],
                       dtype=stack.dtype.name, transform=transform, crs=crs, nodata=nodata) as raster:  # fmt: skip
        raster.write(stack)
    return path


def write_layers(
    directory: Path, fuel: np.ndarray, slope: np.ndarray | None = None, aspect: np.ndarray | None = None, **options
) -> dict[str, Path]:
    """fuel.tif, slope.tif and aspect.tif in `directory` (slope 10 and aspect 180 everywhere unless given)."""
    slope = np.full(fuel.shape, 10, dtype=np.int16) if slope is None else slope
    aspect = np.full(fuel.shape, 180, dtype=np.int16) if aspect is None else aspect
    return {
        "fuel": write_tif(directory / "fuel.tif", fuel, **options),
        "slope": write_tif(directory / "slope.tif", slope, **options),
        "aspect": write_tif(directory / "aspect.tif", aspect, **options),
    }


def find_shared_data(*parts: str) -> Path | None:
    """A file or folder of the project's reference data (env FIREDEVS_SHARED_DATA, else shared/data beside
    the repository or an ancestor of it: a worktree sits deeper than the main checkout), None when it is not
    there. For a module's skip mark; inside a test, `shared_data` skips by itself."""
    root = Path(__file__).resolve().parents[2]
    candidates = [Path(os.environ["FIREDEVS_SHARED_DATA"])] if "FIREDEVS_SHARED_DATA" in os.environ else []
    candidates += [parent / "shared" / "data" for parent in root.parents]
    return next((candidate / Path(*parts) for candidate in candidates if (candidate / Path(*parts)).exists()), None)


#: Why a test needing reference data that is not there is skipped.
NO_SHARED_DATA = "not found (set FIREDEVS_SHARED_DATA to the shared/data folder)"


def shared_data(*parts: str) -> Path:
    """A file of the project's reference data (`find_shared_data`); the test is skipped, saying why, when it
    is not there."""
    found = find_shared_data(*parts)
    if found is None:
        pytest.skip(f"reference data {'/'.join(parts)} {NO_SHARED_DATA}")
    return found


def flatland_lcp() -> Path:
    return shared_data("farsite-flatland", "inputs", "flatland.lcp")


def landfire(name: str) -> Path:
    return shared_data("landfire-worcester-vt", "inputs", f"{name}.tif")
