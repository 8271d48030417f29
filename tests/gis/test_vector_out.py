"""Polygons of raster masks and their GeoJSON files, checked against hand-drawn cells and read back with
pyogrio (GDAL) as a GIS would."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyogrio
import pyogrio.raw
import pyproj
import pytest
import shapely

from firedevs.errors import InvalidInputError
from firedevs.gis import GeoReference, mask_polygons, polygon_rings, write_polygons_geojson

from .rasters import CELL_M, CRS_UTM13, ORIGIN_X, ORIGIN_Y, TRANSFORM

GEOREF = GeoReference(tuple(TRANSFORM)[:6], CRS_UTM13.to_wkt())


def _cell_box(row: int, col: int) -> shapely.Polygon:
    """The oracle: cell (row, col) drawn by hand from the UTM grid's origin (row 0 north)."""
    west, north = ORIGIN_X + col * CELL_M, ORIGIN_Y - row * CELL_M
    return shapely.box(west, north - CELL_M, west + CELL_M, north)


def _union_of_cells(mask: np.ndarray) -> shapely.Geometry:
    return shapely.union_all([_cell_box(row, col) for row, col in zip(*np.nonzero(mask), strict=True)])


def test_rectangle_of_cells() -> None:
    """A 3 x 5 block far from the grid's corner: catches the traced window not shifted back to its place,
    rows and columns swapped, and y growing the wrong way."""
    mask = np.zeros((20, 30), dtype=bool)
    mask[7:10, 12:17] = True
    geometry = mask_polygons(mask, GEOREF)
    assert geometry.geom_type == "MultiPolygon" and len(geometry.geoms) == 1
    west, north = ORIGIN_X + 12 * CELL_M, ORIGIN_Y - 7 * CELL_M
    assert geometry.bounds == (west, north - 3 * CELL_M, west + 5 * CELL_M, north)
    assert geometry.area == 15 * CELL_M**2
    assert len(geometry.geoms[0].exterior.coords) == 5  # four corners and the closing point, nothing between


def test_hole_and_corner_touching_parts() -> None:
    mask = np.zeros((8, 8), dtype=bool)
    mask[1:4, 1:4] = True
    mask[2, 2] = False  # an unburned island
    mask[4, 4] = mask[5, 5] = True  # touch the block and each other at corners only
    geometry = mask_polygons(mask, GEOREF)
    assert geometry.is_valid
    assert len(geometry.geoms) == 3  # edge-connected groups: corners do not join them
    assert sum(len(polygon.interiors) for polygon in geometry.geoms) == 1
    assert shapely.equals(geometry, _union_of_cells(mask))
    assert geometry.area == np.count_nonzero(mask) * CELL_M**2


def test_random_masks_match_the_cells() -> None:
    """Any mask: the polygons cover exactly its cells (seeded, 20 masks of 12 x 15 cells)."""
    rng = np.random.default_rng(2026)
    for _ in range(20):
        mask = rng.random((12, 15)) < 0.45
        geometry = mask_polygons(mask, GEOREF)
        assert geometry.is_valid
        assert shapely.equals(geometry, _union_of_cells(mask))


def test_empty_mask() -> None:
    assert mask_polygons(np.zeros((3, 3), dtype=bool), GEOREF).is_empty


def test_mask_must_be_boolean() -> None:
    with pytest.raises(InvalidInputError, match="boolean"):
        mask_polygons(np.zeros((3, 3), dtype=np.uint8), GEOREF)


def test_rings() -> None:
    mask = np.ones((3, 3), dtype=bool)
    mask[1, 1] = False
    rings = polygon_rings(mask_polygons(mask, GeoReference.local(3, 1.0)))
    assert [ring.shape for ring in rings] == [(5, 2), (5, 2)]  # the outside and the hole
    np.testing.assert_array_equal(rings[0].min(axis=0), [0.0, 0.0])
    np.testing.assert_array_equal(rings[1].min(axis=0), [1.0, 1.0])


def _write(path: Path, georef: GeoReference) -> list[shapely.Geometry]:
    mask = np.zeros((6, 6), dtype=bool)
    mask[2:4, 1:5] = True
    geometries = [mask_polygons(mask, georef), shapely.MultiPolygon()]
    write_polygons_geojson(path, geometries, [{"time_s": 300.0, "final": False}, {"time_s": 900.0, "final": True}],
                           georef, description="test perimeters")  # fmt: skip
    return geometries


def test_geojson_reads_back_in_the_grids_crs(tmp_path: Path) -> None:
    geometries = _write(tmp_path / "p.geojson", GEOREF)
    info = pyogrio.read_info(tmp_path / "p.geojson")
    assert info["crs"] == "EPSG:32613" and info["features"] == 2
    meta, _, wkb, fields = pyogrio.raw.read(tmp_path / "p.geojson")
    assert list(meta["fields"]) == ["time_s", "final"]
    assert fields[0].tolist() == [300.0, 900.0] and fields[1].tolist() == [False, True]
    assert shapely.equals(shapely.from_wkb(wkb[0]), geometries[0])
    assert json.loads((tmp_path / "p.geojson").read_text())["description"] == "test perimeters"


def test_crs_without_an_epsg_code_is_kept_whole(tmp_path: Path) -> None:
    """FARSITE's flatland landscape has a custom Albers projection: no EPSG code, so its WKT goes in."""
    albers = pyproj.CRS.from_proj4("+proj=aea +lat_0=48.3415 +lon_0=-120.56655 +lat_1=48.1775 +lat_2=48.5055 "
                                   "+x_0=0 +y_0=0 +datum=NAD83 +units=m +no_defs")  # fmt: skip
    assert albers.to_epsg() is None
    _write(tmp_path / "p.geojson", GeoReference(GEOREF.transform, albers.to_wkt()))
    assert pyproj.CRS(pyogrio.read_info(tmp_path / "p.geojson")["crs"]) == albers


def test_local_grid_says_so(tmp_path: Path) -> None:
    """Without a CRS, GDAL would read the file as longitude and latitude: it gets a local CRS instead."""
    _write(tmp_path / "p.geojson", GeoReference.local(6, 2.0))
    crs = pyproj.CRS(pyogrio.read_info(tmp_path / "p.geojson")["crs"])
    assert not crs.is_geographic and not crs.is_projected
    assert "not placed on the Earth" in crs.name


def test_geometries_and_properties_must_pair(tmp_path: Path) -> None:
    with pytest.raises(InvalidInputError, match="1 geometries but 2 property sets"):
        write_polygons_geojson(tmp_path / "p.geojson", [shapely.MultiPolygon()], [{}, {}], GEOREF, description="")
