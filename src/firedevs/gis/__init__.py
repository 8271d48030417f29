"""firedevs.gis: the GIS interface of the spec, landscapes read from GeoTIFF and LCP files.

The only package of firedevs that imports rasterio.
"""

from firedevs.gis._landscape import NO_FUEL, NONBURNABLE_CODES, GeoReference, Landscape, LandscapeSource, SlopeUnits
from firedevs.gis._raster import read_geotiff_landscape, read_landscape, read_lcp, write_raster

__all__ = [
    "NO_FUEL",
    "NONBURNABLE_CODES",
    "GeoReference",
    "Landscape",
    "LandscapeSource",
    "SlopeUnits",
    "read_geotiff_landscape",
    "read_landscape",
    "read_lcp",
    "write_raster",
]
