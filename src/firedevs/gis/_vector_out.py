"""Polygons of the cells of a raster mask (rasterio.features.shapes), and GeoJSON files of them.

The GeoJSON carries the grid's CRS in the 2008 specification's ``crs`` member, which GDAL (so QGIS)
reads: an ``urn:ogc:def:crs:EPSG::<code>`` name when the CRS is an EPSG one, else its WKT as the name
(GDAL takes any WKT there).  A grid with no CRS gets an engineering (local) CRS in metres, named as such,
because a GeoJSON without ``crs`` is read as longitude and latitude (RFC 7946), which would take a local
grid's metres for degrees near latitude 0, longitude 0.  Coordinates are map coordinates, never reprojected.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pyproj
import rasterio.features
import shapely
from rasterio.transform import Affine

from firedevs.errors import DataFileError, InvalidInputError
from firedevs.gis._landscape import GeoReference

#: The CRS given to a grid that has none: x east and y north, in metres, on no datum.
LOCAL_GRID_CRS_WKT = (
    'ENGCRS["firedevs local grid (not placed on the Earth)",EDATUM["west and south edges of the grid"],'
    'CS[Cartesian,2],AXIS["easting (x)",east,ORDER[1],LENGTHUNIT["metre",1]],'
    'AXIS["northing (y)",north,ORDER[2],LENGTHUNIT["metre",1]]]'
)


def mask_polygons(mask: np.ndarray, georef: GeoReference) -> shapely.MultiPolygon:
    """The cells where `mask` is True as one MultiPolygon in map coordinates: a polygon per group of cells
    joined by an edge (cells touching only at a corner are separate polygons), with holes where unmasked
    cells are enclosed.  Empty when no cell is True."""
    mask = np.asarray(mask)
    if mask.ndim != 2 or mask.dtype != np.bool_:
        raise InvalidInputError(f"mask: expected a 2-D boolean array, got {mask.dtype} {mask.shape}")
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    if rows.size == 0:
        return shapely.MultiPolygon()
    # Only the box around the cells is traced: a small fire on a big grid costs its own size.
    top, bottom, left, right = int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1
    window = np.ascontiguousarray(mask[top:bottom, left:right], dtype=np.uint8)
    transform = Affine(*georef.transform) @ Affine.translation(left, top)
    polygons = [
        shapely.geometry.shape(shape)
        for shape, value in rasterio.features.shapes(window, mask=window.astype(bool), connectivity=4,
                                                     transform=transform)  # fmt: skip
        if value == 1
    ]
    # 4-connected groups share no edge, so their union is the MultiPolygon of them (valid: they may touch
    # at corners only).  Vertices along straight edges, one per cell, are dropped.
    return shapely.MultiPolygon([shapely.simplify(polygon, 0.0) for polygon in polygons])


def polygon_rings(geometry: shapely.MultiPolygon) -> list[np.ndarray]:
    """The exterior and interior rings of every polygon of `geometry`, as (n, 2) arrays of map x, y."""
    return [np.asarray(ring.coords) for polygon in geometry.geoms
            for ring in (polygon.exterior, *polygon.interiors)]  # fmt: skip


def _crs_member(crs_wkt: str | None) -> dict[str, object]:
    if crs_wkt is None:
        return {"type": "name", "properties": {"name": LOCAL_GRID_CRS_WKT}}
    crs = pyproj.CRS.from_wkt(crs_wkt)
    authority = crs.to_authority(min_confidence=100)
    if authority is not None and authority[0] == "EPSG":
        return {"type": "name", "properties": {"name": f"urn:ogc:def:crs:EPSG::{authority[1]}"}}
    return {"type": "name", "properties": {"name": crs.to_wkt()}}


def write_polygons_geojson(
    path: str | os.PathLike[str],
    geometries: Sequence[shapely.MultiPolygon],
    properties: Sequence[Mapping[str, object]],
    georef: GeoReference,
    *,
    description: str,
) -> None:
    """Write one feature per geometry, with its properties, as a GeoJSON FeatureCollection in `georef`'s
    CRS (see the module's docstring); `description` goes in the collection's ``description`` member."""
    path = Path(path)
    if len(geometries) != len(properties):
        raise InvalidInputError(f"GeoJSON {str(path)!r}: {len(geometries)} geometries "
                                f"but {len(properties)} property sets")  # fmt: skip
    # shapely writes each geometry's JSON in C; the collection around them is small.
    geometry_texts = shapely.to_geojson(np.array(list(geometries), dtype=object)) if geometries else []
    head = {"type": "FeatureCollection", "description": description, "crs": _crs_member(georef.crs_wkt)}
    features = [
        f'{{"type": "Feature", "properties": {json.dumps(dict(props), allow_nan=False)}, "geometry": {geometry}}}'
        for props, geometry in zip(properties, geometry_texts, strict=True)
    ]
    text = json.dumps(head, allow_nan=False)[:-1] + ', "features": [\n' + ",\n".join(features) + "\n]}\n"
    try:
        path.write_text(text)
    except OSError as error:
        raise DataFileError(f"cannot write GeoJSON {str(path)!r}: {error}") from error
