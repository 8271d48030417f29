"""A FARSITE project's ignition file whose cells cannot burn (a barrier over it, no data, a nonburnable
fuel): the unlit cells are named in a warning, and an ignition with no cell that can burn is an error
naming the ignition file, not "[[ignition]] 1" (a table the user never wrote)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyogrio.raw
import pytest
import rasterio
import rasterio.shutil
import shapely
from rasterio.crs import CRS
from rasterio.transform import Affine

from firedevs.cli import main
from firedevs.errors import DataFileError
from firedevs.fire import DeadMoistureModel
from firedevs.forest.farsite_project import farsite_scenario

ROWS, COLS, CELL = 10, 12, 30.0
X0, Y0 = 1000.0, 2000.0
RAWS = "RAWS_ELEVATION: 500\nRAWS_UNITS: English\nRAWS: 2\n2013 4 26 1200 77 25 0.00 3 0 25\n2013 4 26 1300 77 25 0.00 3 0 25\n"


def _lcp(path: Path, fuel: np.ndarray) -> Path:
    bands = np.zeros((5, ROWS, COLS), dtype=np.int16)  # elevation, slope, aspect, fuel, canopy cover
    bands[0], bands[3] = 100, fuel
    staging = path.with_suffix(".staging.tif")
    with rasterio.open(staging, "w", driver="GTiff", width=COLS, height=ROWS, count=5, dtype="int16",
                       crs=CRS.from_epsg(5070), transform=Affine(CELL, 0.0, X0, 0.0, -CELL, Y0)) as raster:  # fmt: skip
        raster.write(bands)
    rasterio.shutil.copy(staging, path, driver="LCP", LATITUDE=45, LINEAR_UNIT="METER")
    return path


def _polygon(path: Path, col0: float, row0: float, col1: float, row1: float) -> Path:
    """A rectangle over cells [row0, row1) x [col0, col1), a little inside their edges."""
    x0, x1 = X0 + (col0 + 0.1) * CELL, X0 + (col1 - 0.1) * CELL
    y0, y1 = Y0 - (row1 - 0.1) * CELL, Y0 - (row0 + 0.1) * CELL
    geometry = shapely.box(x0, y0, x1, y1)
    pyogrio.raw.write(path, shapely.to_wkb(np.array([geometry], dtype=object)), [], [], geometry_type="Polygon",
                      crs="EPSG:5070")  # fmt: skip
    return path


def _project(tmp_path: Path, fuel: np.ndarray) -> dict[str, Path]:
    (tmp_path / "weather.raws").write_text(RAWS)
    inputs = tmp_path / "project.input"
    inputs.write_text("FARSITE INPUTS FILE VERSION 1.0\nFARSITE_START_TIME: 04 26 1200\nFARSITE_END_TIME: 04 26 1300\n"
                      "FARSITE_TIMESTEP: 60\nFUEL_MOISTURES_DATA: 1\n0 3 4 6 70 100\nRAWS_FILE: weather.raws\n")  # fmt: skip
    return {"input": inputs, "lcp": _lcp(tmp_path / "land.lcp", fuel),
            "ignition": _polygon(tmp_path / "ignition.shp", 2, 2, 4, 4)}  # fmt: skip


def test_unlit_cells_of_an_ignition_are_warned_about(tmp_path: Path) -> None:
    fuel = np.ones((ROWS, COLS), dtype=np.int16)
    fuel[2, 2] = 98  # open water under one of the polygon's 4 cells
    files = _project(tmp_path, fuel)
    run = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"], dead_moisture=DeadMoistureModel.NONE)
    assert sorted((i.row, i.col) for i in run.scenario.ignitions) == [(2, 3), (3, 2), (3, 3)]
    assert f"{files['ignition']}: 1 of the 4 cells its features touch are nonflammable" in "\n".join(run.warnings)


def test_an_ignition_under_a_barrier_is_an_error_naming_its_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Was "[[ignition]] 1: cell (row 2, col 2) is nonflammable and cannot be ignited".
    files = _project(tmp_path, np.ones((ROWS, COLS), dtype=np.int16))
    barrier = _polygon(tmp_path / "barrier.shp", 1, 1, 5, 5)
    with pytest.raises(DataFileError, match=rf"{files['ignition']}: all 4 cells its features touch are nonflammable"):
        farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"], barriers=[barrier])
    out = tmp_path / "out"
    assert main(["run", "--farsite", str(files["input"]), "--lcp", str(files["lcp"]), "--ignition",
                 str(files["ignition"]), "--barrier", str(barrier), "--quiet", "--out", str(out)]) == 2  # fmt: skip
    error = capsys.readouterr().err
    assert "ignition.shp: all 4 cells" in error and "[[ignition]]" not in error and not out.exists()
