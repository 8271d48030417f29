"""firedevs.gis: the GIS interface of the spec, landscapes read from GeoTIFF and LCP files.

The only package of firedevs that imports rasterio.
"""

from firedevs.gis._landscape import NO_FUEL, NONBURNABLE_CODES, GeoReference, Landscape, SlopeUnits

__all__ = ["NO_FUEL", "NONBURNABLE_CODES", "GeoReference", "Landscape", "SlopeUnits"]
