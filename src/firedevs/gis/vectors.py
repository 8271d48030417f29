"""Ignitions and barriers from vector files (shapefile, GeoJSON, any format GDAL's OGR reads) on a landscape's grid.

Files are read with pyogrio (GDAL's OGR) into shapely geometries, in map coordinates.  A file in another CRS
than the landscape is reprojected to the landscape's CRS with pyproj (vertices are transformed; edges stay
straight, so draw long edges with intermediate vertices); a file without a CRS (a shapefile without its
``.prj``) is refused, since its coordinates could be in any system.  Geometry outside the landscape is an
error naming the file and the feature (for barriers only a feature wholly outside: a barrier drawn past the
edge of the map is clipped to it).

Cells are selected in grid space, where cell (row, col) is the closed unit square [col, col+1] x [row, row+1]:

- ignitions: a point ignites its cell; a line every cell it touches; a polygon, by `PolygonCells`, the cells
  whose centre it covers (at least the cell of a point inside it, for a polygon smaller than a cell) or every
  cell it touches (as FARSITE's arrival grid shows its ignition polygons: 55 cells on flatland);
- barriers: every cell whose closed square the geometry touches (the "supercover").  Closed squares make a
  barrier line 4-connected where it passes through a grid vertex (all four cells around the vertex are
  barriers), and they give the guarantee checked in tests/gis/test_vectors.py: any move between cell centres
  whose straight segment meets the barrier passes through the interior of a barrier cell (see
  `move_path_cells` and docs/farsite.md).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path

import numpy as np
import pyogrio
import pyogrio.errors
import pyproj
import pyproj.exceptions
import shapely

from firedevs.errors import DataFileError, InvalidInputError
from firedevs.gis._landscape import GeoReference

# Cells are tested tile by tile, and only in tiles the geometry touches, so that a long thin barrier across a
# large grid costs in proportion to its length, not to its bounding box; 64 x 64 keeps each test vectorised.
_TILE = 64


class PolygonCells(enum.Enum):
    """Which cells an ignition polygon ignites."""

    CENTRES = "centres"  # cells whose centre the polygon covers; at least the cell of a point inside it
    TOUCHED = "touched"  # every cell the polygon touches, as FARSITE's arrival grids show


def _check_grid(rows: int, cols: int, georef: GeoReference) -> tuple[float, float, float, float]:
    """The north-up transform's (a, c, e, f), after checking the grid is one."""
    if rows < 1 or cols < 1:
        raise InvalidInputError(f"grid: expected at least one row and one column, got {rows} x {cols}")
    a, b, c, d, e, f = (float(v) for v in georef.transform)
    if b != 0.0 or d != 0.0 or not a > 0.0 or not e < 0.0:
        raise InvalidInputError(
            f"grid transform {georef.transform}: expected a north-up grid (b = d = 0, a > 0, e < 0)"
        )
    return a, c, e, f


def _feature_name(path: Path, fid: int) -> str:
    return f"{path}: feature {fid}"


def _read_in_grid_space(path: str | Path, rows: int, cols: int, georef: GeoReference) -> list[tuple[int, object]]:
    """The file's (feature id, geometry) pairs, reprojected to the grid's CRS and mapped to grid space."""
    path = Path(path)
    a, c, e, f = _check_grid(rows, cols, georef)
    try:
        layers = pyogrio.list_layers(path)
        if len(layers) != 1:
            raise DataFileError(f"{path}: expected one layer of features, got {len(layers)}: {list(layers[:, 0])}")
        meta, fids, wkb, _fields = pyogrio.raw.read(path, return_fids=True)
    except (pyogrio.errors.DataSourceError, pyogrio.errors.DataLayerError, OSError) as error:
        raise DataFileError(f"{path}: cannot read the vector file ({error})") from error
    if meta.get("crs") is None:
        raise DataFileError(
            f"{path}: the file has no coordinate reference system (for a shapefile: no .prj beside it); "
            f"expected one, to place its coordinates on the landscape"
        )
    if georef.crs_wkt is None:
        raise DataFileError(f"{path}: the landscape has no coordinate reference system to place the file's features in")
    try:
        source_crs, grid_crs = pyproj.CRS.from_user_input(meta["crs"]), pyproj.CRS.from_user_input(georef.crs_wkt)
    except pyproj.exceptions.CRSError as error:
        raise DataFileError(f"{path}: cannot interpret a coordinate reference system ({error})") from error
    geometries = shapely.from_wkb(wkb)
    if fids is None:
        fids = np.arange(len(geometries))
    if len(geometries) == 0:
        raise DataFileError(f"{path}: the file has no features")
    if not source_crs.equals(grid_crs):
        transformer = pyproj.Transformer.from_crs(source_crs, grid_crs, always_xy=True)

        def reproject(xy: np.ndarray) -> np.ndarray:
            x, y = transformer.transform(xy[:, 0], xy[:, 1])
            return np.column_stack([x, y])

        geometries = shapely.transform(geometries, reproject)

    def to_grid(xy: np.ndarray) -> np.ndarray:
        return np.column_stack([(xy[:, 0] - c) / a, (xy[:, 1] - f) / e])

    features = []
    for fid, geometry in zip(fids, geometries, strict=True):
        name = _feature_name(path, int(fid))
        if geometry is None or shapely.is_empty(geometry):
            raise DataFileError(f"{name}: expected a geometry, got none")
        if not np.all(np.isfinite(shapely.get_coordinates(geometry))):
            # Non-finite before any grid arithmetic: NaN in the file, or points outside the file's CRS's domain
            # that the reprojection could not place (a GeoJSON file without "crs" is longitude and latitude).
            note = " (a GeoJSON file without \"crs\" is read as longitude and latitude, RFC 7946)" if (
                path.suffix.lower() in (".geojson", ".json")) else ""  # fmt: skip
            raise DataFileError(f"{name}: coordinates that are not finite numbers in the landscape's CRS once read "
                                f"from the file's CRS {source_crs.to_string()}; expected coordinates in that "
                                f"CRS{note}")  # fmt: skip
        if not shapely.is_valid(geometry):
            raise DataFileError(f"{name}: invalid geometry ({shapely.is_valid_reason(geometry)})")
        grid_geometry = shapely.transform(geometry, to_grid)
        if not np.all(np.isfinite(shapely.get_coordinates(grid_geometry))):
            raise DataFileError(f"{name}: its coordinates do not project onto the landscape's CRS")
        features.append((int(fid), grid_geometry))
    return features


def _extent(rows: int, cols: int) -> object:
    return shapely.box(0.0, 0.0, float(cols), float(rows))


def _outside_message(name: str, geometry: object, rows: int, cols: int, georef: GeoReference) -> str:
    a, c, e, f = _check_grid(rows, cols, georef)
    u0, v0, u1, v1 = shapely.bounds(geometry)
    return (
        f"{name} lies outside the landscape: it spans x {c + a * u0:.2f} to {c + a * u1:.2f}, "
        f"y {f + e * v1:.2f} to {f + e * v0:.2f}; the landscape spans x {c:.2f} to {c + a * cols:.2f}, "
        f"y {f + e * rows:.2f} to {f:.2f}"
    )


def _cell_range(low: float, high: float, count: int) -> tuple[int, int]:
    """The cells [first, last] whose closed unit intervals meet [low, high], within 0..count-1."""
    first = max(math.ceil(low) - 1, 0)
    last = min(math.floor(high), count - 1)
    return first, last


def _select(
    geometry: object, rows: int, cols: int, in_tile: Callable[[np.ndarray, np.ndarray], np.ndarray]
) -> np.ndarray:
    """A boolean raster of the cells where ``in_tile(row_index, col_index)`` holds, tested only in touched tiles.

    ``in_tile`` gets 2-D index arrays of one tile and returns a mask; a tile the geometry covers is taken whole.
    """
    mask = np.zeros((rows, cols), dtype=bool)
    u0, v0, u1, v1 = shapely.bounds(geometry)
    col_first, col_last = _cell_range(u0, u1, cols)
    row_first, row_last = _cell_range(v0, v1, rows)
    if col_first > col_last or row_first > row_last:
        return mask
    shapely.prepare(geometry)
    tile_rows = np.arange(row_first, row_last + 1, _TILE)
    tile_cols = np.arange(col_first, col_last + 1, _TILE)
    top, left = np.meshgrid(tile_rows, tile_cols, indexing="ij")
    bottom = np.minimum(top + _TILE, row_last + 1)
    right = np.minimum(left + _TILE, col_last + 1)
    tiles = shapely.box(left, top, right, bottom)
    touched = shapely.intersects(geometry, tiles)
    covered = shapely.covers(geometry, tiles)
    for t_row, t_col in zip(*np.nonzero(touched), strict=True):
        r0, r1, c0, c1 = top[t_row, t_col], bottom[t_row, t_col], left[t_row, t_col], right[t_row, t_col]
        if covered[t_row, t_col]:
            mask[r0:r1, c0:c1] = True
            continue
        row_index, col_index = np.meshgrid(np.arange(r0, r1), np.arange(c0, c1), indexing="ij")
        mask[r0:r1, c0:c1] = in_tile(row_index, col_index)
    return mask


def _touched_cells(geometry: object, rows: int, cols: int) -> np.ndarray:
    """The cells whose closed square the geometry meets (its supercover)."""

    def in_tile(row_index: np.ndarray, col_index: np.ndarray) -> np.ndarray:
        return shapely.intersects(geometry, shapely.box(col_index, row_index, col_index + 1, row_index + 1))

    return _select(geometry, rows, cols, in_tile)


def _centre_cells(polygon: object, rows: int, cols: int) -> np.ndarray:
    """The cells whose centre the polygon covers; the cell of a point inside it when it covers none."""

    def in_tile(row_index: np.ndarray, col_index: np.ndarray) -> np.ndarray:
        return shapely.intersects_xy(polygon, col_index + 0.5, row_index + 0.5)

    mask = _select(polygon, rows, cols, in_tile)
    if not mask.any():
        inside = shapely.point_on_surface(polygon)
        mask[_point_cell(shapely.get_y(inside), rows), _point_cell(shapely.get_x(inside), cols)] = True
    return mask


def _point_cell(coordinate: float, count: int) -> int:
    """The cell holding a grid-space coordinate in [0, count]; the far edge belongs to the last cell."""
    return min(int(math.floor(coordinate)), count - 1)


def _parts(geometry: object) -> list[object]:
    """The points, lines and polygons of a geometry, collections and multi-parts flattened."""
    parts = [geometry]
    while any(shapely.get_type_id(p) >= 4 for p in parts):  # 4..7: multi-geometries and collections
        parts = [q for p in parts for q in (shapely.get_parts(p) if shapely.get_type_id(p) >= 4 else [p])]
    return [p for p in parts if not shapely.is_empty(p)]


def ignition_cells(
    path: str | Path,
    *,
    rows: int,
    cols: int,
    georef: GeoReference,
    polygon_cells: PolygonCells = PolygonCells.CENTRES,
) -> np.ndarray:
    """The cells a vector file ignites, as an (n, 2) int64 array of (row, col), sorted and unique.

    Points ignite their cell, lines every cell they touch, polygons the cells chosen by ``polygon_cells``.
    Raises `DataFileError` naming the file and the feature for a feature that is not wholly in the landscape,
    an empty or invalid geometry, a file without CRS; `InvalidInputError` for a grid that is not north-up.
    """
    extent = _extent(rows, cols)
    mask = np.zeros((rows, cols), dtype=bool)
    for fid, geometry in _read_in_grid_space(path, rows, cols, georef):
        if not shapely.covers(extent, geometry):
            raise DataFileError(_outside_message(_feature_name(Path(path), fid), geometry, rows, cols, georef))
        for part in _parts(geometry):
            kind = shapely.get_type_id(part)
            if kind == 0:  # point
                mask[_point_cell(shapely.get_y(part), rows), _point_cell(shapely.get_x(part), cols)] = True
            elif kind == 3 and polygon_cells is PolygonCells.CENTRES:
                mask |= _centre_cells(part, rows, cols)
            else:  # lines, rings, polygons' touched cells
                mask |= _touched_cells(part, rows, cols)
    return np.argwhere(mask).astype(np.int64)


def barrier_mask(path: str | Path, *, rows: int, cols: int, georef: GeoReference) -> np.ndarray:
    """A (rows, cols) boolean raster, True on the cells a vector file's barriers make nonflammable.

    Every cell whose closed square a barrier touches (points, lines, polygons with their interior).  Parts
    outside the landscape are clipped; a feature wholly outside raises `DataFileError` naming it.
    """
    extent = _extent(rows, cols)
    mask = np.zeros((rows, cols), dtype=bool)
    for fid, geometry in _read_in_grid_space(path, rows, cols, georef):
        if not shapely.intersects(extent, geometry):
            raise DataFileError(_outside_message(_feature_name(Path(path), fid), geometry, rows, cols, georef))
        mask |= _touched_cells(shapely.intersection(geometry, extent), rows, cols)
    return mask


def move_path_cells(d_row: int, d_col: int) -> tuple[tuple[int, int], ...]:
    """The cells between a move's two ends whose interior its centre-to-centre segment crosses.

    Offsets (row, col) relative to the starting cell, in the order the segment meets them, the start and end
    cells excluded: () for the 8 neighbours (a diagonal step crosses only a corner), two cells for a knight's
    move.  A model whose moves longer than one cell are allowed only when these cells are flammable cannot cross
    a barrier of `barrier_mask` (docs/farsite.md).  Exact: the crossings are computed in rationals.
    """
    if d_row == 0 and d_col == 0:
        raise InvalidInputError("move_path_cells: expected a move to another cell, got (0, 0)")
    # Along an axis the segment is at 0.5 + t * delta for t in [0, 1]: it meets the |delta| grid lines between
    # its ends at t = (2k - 1) / (2 |delta|), k = 1..|delta|, whatever the sign of delta.
    crossings = {Fraction(0), Fraction(1)}
    for delta in (d_row, d_col):
        crossings.update(Fraction(2 * k - 1, 2 * abs(delta)) for k in range(1, abs(delta) + 1))
    ordered = sorted(crossings)
    cells: list[tuple[int, int]] = []
    for t0, t1 in zip(ordered, ordered[1:], strict=False):
        middle = (t0 + t1) / 2
        cell = (math.floor(Fraction(1, 2) + middle * d_row), math.floor(Fraction(1, 2) + middle * d_col))
        if cell not in cells:
            cells.append(cell)
    return tuple(c for c in cells if c not in ((0, 0), (d_row, d_col)))
