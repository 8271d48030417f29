"""Ignitions and barriers from vector files: cells chosen by hand, FARSITE's own ignition, and barriers that
no move of the 8, 16 or 24 neighbourhood can cross.

The barrier tests check a property with an oracle that shares nothing with `barrier_mask`: shapely decides
which moves' segments meet the barrier line, and a flood fill over the moves decides what the fire reaches.
`test_the_barrier_tests_can_fail` runs the same checks on the wrong rasterizations they must catch.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyogrio.raw
import pyproj
import pytest
import rasterio
import rasterio.features
import shapely

from firedevs.errors import DataFileError, InvalidInputError
from firedevs.gis import GeoReference
from firedevs.gis.vectors import PolygonCells, barrier_mask, ignition_cells, move_path_cells

from .rasters import NO_SHARED_DATA, find_shared_data
from .vector_files import write_vector

FLATLAND = find_shared_data("farsite-flatland")

# A small grid in CONUS Albers (EPSG:5070): 10 m cells, the north-west corner at (500000, 2000000).
CELL = 10.0
X0, Y0 = 500000.0, 2000000.0
ROWS, COLS = 20, 30
GEOREF = GeoReference((CELL, 0.0, X0, 0.0, -CELL, Y0), pyproj.CRS.from_epsg(5070).to_wkt())


def _map(col: float, row: float) -> tuple[float, float]:
    """Map coordinates of a grid-space point (col, row measured in cells from the north-west corner)."""
    return X0 + col * CELL, Y0 - row * CELL


def _cells(array: np.ndarray) -> set[tuple[int, int]]:
    return {(int(r), int(c)) for r, c in array}


# --- Ignitions -------------------------------------------------------------------------------------------------


def test_points_ignite_their_cell(tmp_path: Path) -> None:
    points = [shapely.Point(_map(3.2, 4.7)), shapely.Point(_map(0.0, 0.0)), shapely.Point(_map(COLS, ROWS))]
    cells = ignition_cells(write_vector(tmp_path / "p.shp", points), rows=ROWS, cols=COLS, georef=GEOREF)
    # (3.2, 4.7) is in row 4, col 3; the north-west corner in the first cell; the south-east corner, on the
    # landscape's far edges, in the last one.
    assert _cells(cells) == {(4, 3), (0, 0), (ROWS - 1, COLS - 1)}
    assert cells.dtype == np.int64


def test_a_line_ignites_every_cell_it_touches(tmp_path: Path) -> None:
    across = shapely.LineString([_map(2.5, 5.5), _map(7.5, 5.5)])
    diagonal = shapely.LineString([_map(11, 1), _map(14, 4)])  # through the grid vertices (11,1) ... (14,4)
    path = write_vector(tmp_path / "l.geojson", [across, diagonal])
    cells = ignition_cells(path, rows=ROWS, cols=COLS, georef=GEOREF)
    expected = {(5, c) for c in range(2, 8)}
    # The diagonal's squares are (r, 10 + r) for r = 1..3, and every vertex (11 + k, 1 + k) adds the four
    # squares around it: all (r, c) with r in 0..4, c - 10 - r in -1..1, c in 10..14.
    expected |= {(r, c) for r in range(0, 5) for c in range(10, 15) if abs((c - 10) - r) <= 1}
    assert _cells(cells) == expected


def test_polygon_centres_or_touched_cells(tmp_path: Path) -> None:
    square = shapely.box(*_map(3.2, 6.8), *_map(6.8, 2.2))  # cols 3.2..6.8, rows 2.2..6.8
    path = write_vector(tmp_path / "poly.shp", [square])
    centres = ignition_cells(path, rows=ROWS, cols=COLS, georef=GEOREF)
    touched = ignition_cells(path, rows=ROWS, cols=COLS, georef=GEOREF, polygon_cells=PolygonCells.TOUCHED)
    # Centres at col + 0.5 in 3.5..6.5 and row + 0.5 in 2.5..6.5 are inside; the touched squares reach the
    # partly covered cells around them.
    assert _cells(centres) == {(r, c) for r in range(2, 7) for c in range(3, 7)}
    assert _cells(touched) == {(r, c) for r in range(2, 7) for c in range(3, 7)}
    shifted = shapely.box(*_map(3.7, 6.8), *_map(6.8, 2.2))
    centres = ignition_cells(write_vector(tmp_path / "p2.shp", [shifted]), rows=ROWS, cols=COLS, georef=GEOREF)
    assert _cells(centres) == {(r, c) for r in range(2, 7) for c in range(4, 7)}  # col 3's centre 3.5 < 3.7


def test_a_tiny_polygon_ignites_its_cell(tmp_path: Path) -> None:
    tiny = shapely.box(*_map(8.1, 9.3), *_map(8.3, 9.1))
    cells = ignition_cells(write_vector(tmp_path / "tiny.shp", [tiny]), rows=ROWS, cols=COLS, georef=GEOREF)
    assert _cells(cells) == {(9, 8)}


def test_multi_geometries_and_mixed_types_in_geojson(tmp_path: Path) -> None:
    multi = shapely.MultiPoint([_map(1.5, 1.5), _map(2.5, 18.5)])
    line = shapely.LineString([_map(20.5, 10.5), _map(20.5, 12.5)])
    cells = ignition_cells(write_vector(tmp_path / "m.geojson", [multi, line]), rows=ROWS, cols=COLS, georef=GEOREF)
    assert _cells(cells) == {(1, 1), (18, 2), (10, 20), (11, 20), (12, 20)}


def test_another_crs_is_reprojected(tmp_path: Path) -> None:
    # The same cell centres given in longitude and latitude (EPSG:4326, GeoJSON's own CRS) land in the same
    # cells: a reader that took the degrees as metres would put them far outside the landscape.
    to_lonlat = pyproj.Transformer.from_crs(5070, 4326, always_xy=True)
    wanted = [(3, 4), (17, 25), (0, 29)]
    points = [shapely.Point(to_lonlat.transform(*_map(c + 0.5, r + 0.5))) for r, c in wanted]
    path = write_vector(tmp_path / "ll.geojson", points, crs="EPSG:4326")
    cells = ignition_cells(path, rows=ROWS, cols=COLS, georef=GEOREF)
    assert _cells(cells) == set(wanted)


def test_a_missing_prj_is_refused(tmp_path: Path) -> None:
    path = write_vector(tmp_path / "noprj.shp", [shapely.Point(_map(1, 1))])
    path.with_suffix(".prj").unlink()
    with pytest.raises(DataFileError, match=r"noprj\.shp: the file has no coordinate reference system .*\.prj"):
        ignition_cells(path, rows=ROWS, cols=COLS, georef=GEOREF)


def test_an_ignition_outside_names_the_file_and_feature(tmp_path: Path) -> None:
    inside, outside = shapely.Point(_map(1, 1)), shapely.Point(_map(COLS + 3, 1))
    path = write_vector(tmp_path / "out.shp", [inside, outside])
    with pytest.raises(DataFileError, match=r"out\.shp: feature 1 lies outside the landscape: .*x 500330\.00"):
        ignition_cells(path, rows=ROWS, cols=COLS, georef=GEOREF)
    partly = shapely.LineString([_map(1, 1), _map(1, ROWS + 1)])
    with pytest.raises(DataFileError, match=r"feature 0 lies outside the landscape"):
        ignition_cells(write_vector(tmp_path / "partly.shp", [partly]), rows=ROWS, cols=COLS, georef=GEOREF)


def test_bad_files_and_grids(tmp_path: Path) -> None:
    with pytest.raises(DataFileError, match=r"none\.shp: cannot read the vector file"):
        ignition_cells(tmp_path / "none.shp", rows=ROWS, cols=COLS, georef=GEOREF)
    path = write_vector(tmp_path / "ok.shp", [shapely.Point(_map(1, 1))])
    rotated = GeoReference((CELL, 1.0, X0, 0.0, -CELL, Y0), GEOREF.crs_wkt)
    with pytest.raises(InvalidInputError, match="expected a north-up grid"):
        ignition_cells(path, rows=ROWS, cols=COLS, georef=rotated)
    with pytest.raises(DataFileError, match="the landscape has no coordinate reference system"):
        ignition_cells(path, rows=ROWS, cols=COLS, georef=GeoReference(GEOREF.transform, None))
    bowtie = shapely.Polygon([_map(1, 1), _map(3, 3), _map(3, 1), _map(1, 3)])
    with pytest.raises(DataFileError, match=r"bow\.shp: feature 0: invalid geometry \(Self-intersection"):
        ignition_cells(write_vector(tmp_path / "bow.shp", [bowtie]), rows=ROWS, cols=COLS, georef=GEOREF)


@pytest.mark.skipif(FLATLAND is None, reason=f"reference data farsite-flatland {NO_SHARED_DATA}")
def test_farsite_flatland_ignition_polygon() -> None:
    """FARSITE's flatland ignition is a polygon: its arrival grid has time 0 on exactly the cells it touches."""
    with rasterio.open(FLATLAND / "inputs" / "flatland.lcp") as lcp:
        georef = GeoReference(tuple(lcp.transform)[:6], lcp.crs.to_wkt())
        rows, cols = lcp.shape
    shapefile = FLATLAND / "inputs" / "flatland_centerIgnit.shp"
    touched = _cells(ignition_cells(shapefile, rows=rows, cols=cols, georef=georef, polygon_cells=PolygonCells.TOUCHED))
    centres = _cells(ignition_cells(shapefile, rows=rows, cols=cols, georef=georef))
    run = "flatland_centerIgnit_3mph0deg7hr_RAWS"
    arrival = FLATLAND / "outputs" / run / f"{run}_ArrivalTime.asc"
    with rasterio.open(arrival) as grid:
        assert tuple(grid.transform)[:6] == georef.transform  # FARSITE's output is on the LCP's grid
        at_start = _cells(np.argwhere(grid.read(1) == 0))
    assert len(at_start) == 55
    assert touched == at_start
    assert len(centres) == 39 and centres < touched  # the centres rule takes the 39 cells mostly inside


# --- Barriers ----------------------------------------------------------------------------------------------------

NEIGHBOURHOODS = {
    8: [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)],
    16: [(dr, dc) for dr in range(-2, 3) for dc in range(-2, 3) if {abs(dr), abs(dc)} in ({0, 1}, {1}, {1, 2})],
    24: [(dr, dc) for dr in range(-2, 3) for dc in range(-2, 3) if (dr, dc) != (0, 0)],
}
BARRIER_ROWS = BARRIER_COLS = 40
# Lines across the whole grid, in grid space (col, row): the exact diagonal through the grid's vertices, other
# slopes, a line a hair off the vertices, and two drawn by a seeded random generator.
_RANDOM = np.random.default_rng(20261215).uniform(0.0, BARRIER_COLS, size=(2, 2))
BARRIER_LINES = {
    "diagonal through vertices": ((0.0, 0.0), (40.0, 40.0)),
    "anti-diagonal": ((40.0, 0.0), (0.0, 40.0)),
    "diagonal off vertices": ((0.0, 0.3), (39.7, 40.0)),
    "slope 1/2": ((0.0, 10.0), (40.0, 30.0)),
    "slope 2": ((10.0, 0.0), (30.0, 40.0)),
    "random 1": ((0.0, _RANDOM[0, 0]), (40.0, _RANDOM[0, 1])),
    "random 2": ((_RANDOM[1, 0], 0.0), (_RANDOM[1, 1], 40.0)),
}


def _barrier(tmp_path: Path, line: tuple) -> tuple[np.ndarray, object]:
    grid_line = shapely.LineString(line)
    map_line = shapely.LineString([_map(*p) for p in line])
    path = write_vector(tmp_path / "barrier.shp", [map_line])
    mask = barrier_mask(path, rows=BARRIER_ROWS, cols=BARRIER_COLS, georef=GEOREF)
    return mask, grid_line


def _crossing_moves_unblocked(mask: np.ndarray, grid_line: object, moves: list, *, use_path: bool = True) -> list:
    """Moves between non-barrier cells whose segment meets the line, and none of whose cells is a barrier."""
    rows, cols = mask.shape
    leaks = []
    for r in range(rows):
        for c in range(cols):
            if mask[r, c]:
                continue
            for dr, dc in moves:
                r2, c2 = r + dr, c + dc
                if not (0 <= r2 < rows and 0 <= c2 < cols) or mask[r2, c2]:
                    continue
                segment = shapely.LineString([(c + 0.5, r + 0.5), (c2 + 0.5, r2 + 0.5)])
                if not shapely.intersects(segment, grid_line):
                    continue
                between = move_path_cells(dr, dc) if use_path else ()
                if not any(mask[r + pr, c + pc] for pr, pc in between):
                    leaks.append(((r, c), (r2, c2)))
    return leaks


def _reached_other_side(mask: np.ndarray, grid_line: object, moves: list, *, use_path: bool = True) -> int:
    """Flood the fire from every non-barrier cell on one side of the line; count the cells it reaches beyond."""
    (x0, y0), (x1, y1) = shapely.get_coordinates(grid_line)[[0, -1]]
    rows, cols = mask.shape
    row_index, col_index = np.mgrid[0:rows, 0:cols]
    side = np.sign((x1 - x0) * (row_index + 0.5 - y0) - (y1 - y0) * (col_index + 0.5 - x0))
    burned = (side < 0) & ~mask
    frontier = list(zip(*np.nonzero(burned), strict=True))
    while frontier:
        r, c = frontier.pop()
        for dr, dc in moves:
            r2, c2 = r + dr, c + dc
            if not (0 <= r2 < rows and 0 <= c2 < cols) or burned[r2, c2] or mask[r2, c2]:
                continue
            if use_path and any(mask[r + pr, c + pc] for pr, pc in move_path_cells(dr, dc)):
                continue
            burned[r2, c2] = True
            frontier.append((r2, c2))
    return int((burned & (side > 0)).sum())


@pytest.mark.parametrize("name", BARRIER_LINES)
@pytest.mark.parametrize("neighbourhood", NEIGHBOURHOODS)
def test_no_move_crosses_a_barrier_line(tmp_path: Path, neighbourhood: int, name: str) -> None:
    """Every move whose segment meets the barrier line has a barrier cell among the cells it passes through,
    so a model that moves only through flammable cells (the move's ends and `move_path_cells`) cannot cross:
    the flood fill from one side reaches nothing on the other."""
    mask, grid_line = _barrier(tmp_path, BARRIER_LINES[name])
    moves = NEIGHBOURHOODS[neighbourhood]
    assert _crossing_moves_unblocked(mask, grid_line, moves) == []
    assert _reached_other_side(mask, grid_line, moves) == 0


def test_the_barrier_tests_can_fail(tmp_path: Path) -> None:
    """The checks above catch (1) a barrier rasterized by cell centres (GDAL's default line burning, 8-connected
    on a diagonal), which the 8-neighbourhood crosses diagonally, as the review found; (2) a 16-neighbour model
    that looks only at a move's ends, which jumps a one-cell barrier with a knight's move."""
    line = BARRIER_LINES["diagonal off vertices"]
    mask, grid_line = _barrier(tmp_path, line)
    transform = rasterio.Affine(*GEOREF.transform)
    thin = rasterio.features.rasterize(
        [shapely.LineString([_map(*p) for p in line])], out_shape=mask.shape, transform=transform
    ).astype(bool)
    assert thin.sum() < mask.sum()
    assert _crossing_moves_unblocked(thin, grid_line, NEIGHBOURHOODS[8])
    assert _reached_other_side(thin, grid_line, NEIGHBOURHOODS[8]) > 0
    assert _crossing_moves_unblocked(mask, grid_line, NEIGHBOURHOODS[16], use_path=False)
    assert _reached_other_side(mask, grid_line, NEIGHBOURHOODS[16], use_path=False) > 0


def test_move_path_cells_against_shapely() -> None:
    """The cells whose interior a move's segment crosses, by shapely: those it meets over a positive length."""
    for dr in range(-3, 4):
        for dc in range(-3, 4):
            if (dr, dc) == (0, 0):
                continue
            segment = shapely.LineString([(0.5, 0.5), (dc + 0.5, dr + 0.5)])
            crossed = {
                (r, c)
                for r in range(min(0, dr), max(0, dr) + 1)
                for c in range(min(0, dc), max(0, dc) + 1)
                if shapely.intersection(segment, shapely.box(c, r, c + 1, r + 1)).length > 1e-9
            }
            assert set(move_path_cells(dr, dc)) == crossed - {(0, 0), (dr, dc)}, (dr, dc)
    assert move_path_cells(1, 2) == ((0, 1), (1, 1))  # a knight's move passes two cells, in order
    with pytest.raises(InvalidInputError):
        move_path_cells(0, 0)


def test_barrier_polygons_fill_and_clip(tmp_path: Path) -> None:
    ring = shapely.box(*_map(2.5, 6.5), *_map(5.5, 3.5))
    crossing_edge = shapely.LineString([_map(10.5, -5.0), _map(10.5, 2.5)])  # starts north of the map
    path = write_vector(tmp_path / "b.geojson", [ring, crossing_edge])
    mask = barrier_mask(path, rows=ROWS, cols=COLS, georef=GEOREF)
    expected = np.zeros((ROWS, COLS), dtype=bool)
    expected[3:7, 2:6] = True  # the polygon's squares, interior included
    expected[0:3, 10] = True  # the part of the line inside the map
    np.testing.assert_array_equal(mask, expected)
    outside = shapely.LineString([_map(-5, -5), _map(-1, -9)])
    with pytest.raises(DataFileError, match=r"far\.shp: feature 0 lies outside the landscape"):
        barrier_mask(write_vector(tmp_path / "far.shp", [outside]), rows=ROWS, cols=COLS, georef=GEOREF)


def test_long_barrier_tiles_agree_with_every_cell_tested(tmp_path: Path) -> None:
    """Tiled selection (only the 64 x 64 tiles a line touches) against testing every cell's square."""
    rows, cols = 300, 260
    line = shapely.LineString([(0.0, 3.3), (97.0, 150.0), (260.0, 299.9), (10.0, 290.0)])
    map_line = shapely.LineString([_map(*p) for p in shapely.get_coordinates(line)])
    mask = barrier_mask(write_vector(tmp_path / "long.shp", [map_line]), rows=rows, cols=cols, georef=GEOREF)
    row_index, col_index = np.mgrid[0:rows, 0:cols]
    every = shapely.intersects(line, shapely.box(col_index, row_index, col_index + 1, row_index + 1))
    np.testing.assert_array_equal(mask, every)


def test_a_file_of_several_layers_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "two.gpkg"
    point = shapely.to_wkb(np.array([shapely.Point(_map(1, 1))], dtype=object))
    for layer in ("a", "b"):
        pyogrio.raw.write(path, point, [], [], layer=layer, geometry_type="Point", crs="EPSG:5070", append=layer == "b")
    with pytest.raises(DataFileError, match=r"two\.gpkg: expected one layer of features, got 2"):
        ignition_cells(path, rows=ROWS, cols=COLS, georef=GEOREF)
