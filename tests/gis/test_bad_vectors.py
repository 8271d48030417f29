"""Vector files whose coordinates cannot be placed on the landscape: named with the file's CRS and what was
expected (was "invalid geometry (Invalid Coordinate[inf inf])")."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from rasterio.crs import CRS

from firedevs.errors import DataFileError
from firedevs.gis import GeoReference, ignition_cells

# A 10 x 10 grid of 30 m in CONUS Albers, its north-west corner at (1000, 2000).
GEOREF = GeoReference((30.0, 0.0, 1000.0, 0.0, -30.0, 2000.0), CRS.from_epsg(5070).to_wkt())


def _point_file(path: Path, x: float, y: float) -> Path:
    feature = {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [x, y]}}
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [feature]}))
    return path


def test_projected_coordinates_in_a_geojson_without_crs_are_explained(tmp_path: Path) -> None:
    # The landscape's own metres, written without "crs": read as degrees, they cannot be reprojected.
    path = _point_file(tmp_path / "ignition.geojson", 1150.0, 1850.0)
    with pytest.raises(DataFileError, match=r"ignition.geojson: feature 0: coordinates that are not finite numbers "
                                            r".* file's CRS EPSG:4326; .*read as longitude and latitude, RFC 7946"):  # fmt: skip
        ignition_cells(path, rows=10, cols=10, georef=GEOREF)


def test_the_same_point_in_degrees_reads(tmp_path: Path) -> None:
    # What the check must not refuse: a point given in longitude and latitude that lies on the grid.
    from pyproj import Transformer

    lon, lat = Transformer.from_crs(5070, 4326, always_xy=True).transform(1165.0, 1835.0)  # the centre of cell (5, 5)
    cells = ignition_cells(_point_file(tmp_path / "ignition.geojson", lon, lat), rows=10, cols=10, georef=GEOREF)
    assert [tuple(int(v) for v in cell) for cell in cells] == [(5, 5)]
