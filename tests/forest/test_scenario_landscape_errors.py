"""A scenario's rasters that fit its landscape's grid but not its place on the Earth are refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rasterio.crs import CRS

from firedevs.errors import ScenarioError
from firedevs.forest.scenario import load_scenario
from tests.forest.scenario_files import on_the_map
from tests.gis.rasters import write_layers, write_tif

# tests/gis/rasters.py's 4 x 5 landscape with ignition weights from a raster beside it.
SCENARIO = on_the_map(run='[ensemble.ignition]\nraster = "weights.tif"\n')


@pytest.mark.parametrize("crs", [CRS.from_epsg(32614), None])
def test_ignition_weights_in_another_crs_are_refused(tmp_path: Path, crs: CRS | None) -> None:
    # Was accepted: only the transforms were compared, so UTM 14N weights were drawn on a UTM 13N landscape.
    write_layers(tmp_path, np.ones((4, 5), dtype=np.int16))
    write_tif(tmp_path / "weights.tif", np.ones((4, 5), dtype=np.float32), crs=crs)
    (tmp_path / "s.toml").write_text(SCENARIO)
    with pytest.raises(ScenarioError, match=r"\[ensemble.ignition\] raster: the raster's CRS is not the landscape's"):
        load_scenario(tmp_path / "s.toml")


def test_ignition_weights_in_the_landscapes_crs_are_read(tmp_path: Path) -> None:
    write_layers(tmp_path, np.ones((4, 5), dtype=np.int16))
    write_tif(tmp_path / "weights.tif", np.ones((4, 5), dtype=np.float32))
    (tmp_path / "s.toml").write_text(SCENARIO)
    assert load_scenario(tmp_path / "s.toml").ensemble.ignition.cells.shape == (20, 2)
