"""firedevs.gis: the GIS interface of the spec: landscapes from GeoTIFF and LCP files, FARSITE
projects, ignitions and barriers from vector files.

The only package of firedevs that imports rasterio (and the vector stack: pyogrio, shapely, pyproj).
"""

from firedevs.gis._ascii import ASCII_NODATA, AsciiGrid, read_ascii_grid, write_ascii_grid
from firedevs.gis._landscape import MAX_CELLS, NO_FUEL, NONBURNABLE_CODES, GeoReference, Landscape, LandscapeSource, SlopeUnits
from firedevs.gis._raster import (
    lcp_latitude_deg,
    read_geotiff_landscape,
    read_landscape,
    read_lcp,
    read_raster,
    write_raster,
)
from firedevs.gis.farsite import (
    FarsiteFeature,
    FarsiteProject,
    IgnoredFeature,
    RawsRecord,
    WeatherStream,
    read_farsite_input,
    read_raws,
)
from firedevs.gis._vector_out import LOCAL_GRID_CRS_WKT, mask_polygons, polygon_rings, write_polygons_geojson
from firedevs.gis.vectors import PolygonCells, barrier_mask, ignition_cells, move_path_cells

__all__ = [
    "ASCII_NODATA",
    "LOCAL_GRID_CRS_WKT",
    "AsciiGrid",
    "mask_polygons",
    "polygon_rings",
    "read_ascii_grid",
    "write_ascii_grid",
    "write_polygons_geojson",
    "MAX_CELLS",
    "NO_FUEL",
    "NONBURNABLE_CODES",
    "FarsiteFeature",
    "FarsiteProject",
    "GeoReference",
    "IgnoredFeature",
    "Landscape",
    "LandscapeSource",
    "PolygonCells",
    "RawsRecord",
    "SlopeUnits",
    "WeatherStream",
    "barrier_mask",
    "ignition_cells",
    "lcp_latitude_deg",
    "move_path_cells",
    "read_farsite_input",
    "read_geotiff_landscape",
    "read_landscape",
    "read_lcp",
    "read_raster",
    "read_raws",
    "write_raster",
]
