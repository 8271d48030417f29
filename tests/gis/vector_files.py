"""Tiny vector files (shapefile, GeoJSON, ...) written with pyogrio for the tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyogrio.raw
import shapely

_GEOMETRY_TYPES = {0: "Point", 1: "LineString", 3: "Polygon", 4: "MultiPoint", 5: "MultiLineString",
                   6: "MultiPolygon"}  # fmt: skip


def write_vector(path: Path, geometries: list, *, crs: str | None = "EPSG:5070", driver: str | None = None) -> Path:
    """``geometries`` (shapely, map coordinates) as a vector file without attributes, its format from the file
    name unless ``driver`` says; ``crs`` None writes no CRS. The default, CONUS Albers, is the CRS of the gis
    and FARSITE projects' test grids. Geometries of several kinds make a layer of type "Unknown"."""
    kinds = {shapely.get_type_id(geometry) for geometry in geometries}
    geometry_type = _GEOMETRY_TYPES[kinds.pop()] if len(kinds) == 1 else "Unknown"
    pyogrio.raw.write(
        path, shapely.to_wkb(np.array(geometries, dtype=object)), [], [], geometry_type=geometry_type, crs=crs,
        driver=driver,
    )  # fmt: skip
    return path
