"""A scenario's rasters that fit its landscape's grid but not its place on the Earth are refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rasterio.crs import CRS

from firedevs.errors import ScenarioError
from firedevs.forest.scenario import load_scenario
from tests.gis.rasters import write_layers, write_tif

SCENARIO = """name = "weights"
[landscape]
fuel = "fuel.tif"
slope = "slope.tif"
aspect = "aspect.tif"
slope_units = "degrees"
[moisture]
dead_1h = 0.06
dead_10h = 0.07
dead_100h = 0.08
live_herb = 0.6
live_woody = 0.9
[[weather]]
time_s = 0.0
wind_speed_mps = 2.0
wind_from_deg = 270.0
[[ignition]]
row = 2
col = 2
time_s = 0.0
[ensemble.ignition]
raster = "weights.tif"
"""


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
