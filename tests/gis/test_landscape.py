"""GeoReference's map arithmetic and LandscapeSource's checks (the Landscape value itself is tested with
the scenario that holds it)."""

from __future__ import annotations

from pathlib import Path

import pytest

from firedevs.errors import InvalidInputError
from firedevs.gis import GeoReference, Landscape, LandscapeSource, SlopeUnits

GEOREF = GeoReference((30.0, 0.0, 651000.0, 0.0, -30.0, 4511700.0), None)


def test_cell_of_a_point() -> None:
    # Worked by hand: x 651125 is 125 m east of the west edge (col 4), y 4511545 is 155 m south (row 5).
    assert GEOREF.cell_of(651125.0, 4511545.0) == (5, 4)
    assert GEOREF.cell_of(651000.0, 4511700.0) == (0, 0)  # the north-west corner is inside cell (0, 0)
    assert GEOREF.cell_of(650999.0, 4511701.0) == (-1, -1)  # outside: the caller checks the bounds


def test_centre_is_in_its_cell() -> None:
    for row, col in ((0, 0), (3, 7), (12, 2)):
        assert GEOREF.cell_of(*GEOREF.centre_of(row, col)) == (row, col)
    assert GEOREF.centre_of(0, 0) == (651015.0, 4511685.0)


def test_local_grid() -> None:
    local = GeoReference.local(rows=4, cell_size_m=2.0)
    assert local.transform == (2.0, 0.0, 0.0, 0.0, -2.0, 8.0) and local.crs_wkt is None
    assert local.cell_of(1.0, 7.0) == (0, 0)


def test_rotated_georeference_has_no_cells() -> None:
    with pytest.raises(InvalidInputError, match="not north-up"):
        GeoReference((30.0, 1.0, 0.0, 0.0, -30.0, 0.0), None).cell_of(0.0, 0.0)


def test_source_paths_are_absolute(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert LandscapeSource(lcp=Path("a.lcp")).lcp == tmp_path / "a.lcp"


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"lcp": Path("a.lcp"), "fuel": Path("f.tif")}, "not both"),
        ({"fuel": Path("f.tif"), "slope": Path("s.tif")}, "need fuel, slope, slope_units and aspect"),
    ],
)
def test_source_checks(fields: dict, message: str) -> None:
    with pytest.raises(InvalidInputError, match=message):
        LandscapeSource(**fields)


def test_complete_geotiff_source() -> None:
    source = LandscapeSource(fuel=Path("/f.tif"), slope=Path("/s.tif"), aspect=Path("/a.tif"),
                             slope_units=SlopeUnits.DEGREES)  # fmt: skip
    assert source.elevation is None and source.lcp is None


def test_a_window_outside_the_landscape_is_refused() -> None:
    land = Landscape.uniform(4, 5, 30.0, 1, 0.0, 0.0)
    assert land.window(1, 2, 3, 3).fuel.shape == (3, 3)
    for window in ((0, 0, 5, 1), (0, 3, 1, 3), (-1, 0, 1, 1), (0, 0, 0, 1)):
        with pytest.raises(InvalidInputError, match="landscape window"):
            land.window(*window)
