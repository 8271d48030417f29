"""Barriers drawn as lines in vector files stop the fire, for every neighbourhood, in both forms of the model.

A diagonal barrier line, written as a GeoJSON or a shapefile in a temporary folder, reaches the model through
``[[barrier]] path`` in a scenario with a [landscape] on the map (GeoTIFF layers), or through a FARSITE project's
barrier file. The fire is lit on one side of the line and left to burn out: it must burn every flammable cell on
its own side (it did reach the barrier, all along it) and none on the other. Which side a cell is on is decided
here from the line's own coordinates, not from the raster the model burns.

Wrong implementations these tests catch:

- **A barrier rasterized by cell centres** (GDAL's default line burning, `rasterio.features.rasterize` without
  ``all_touched``): 8-connected along a diagonal, so the 8-neighbourhood's diagonal steps pass between two of
  its cells. `test_a_cell_centre_barrier_leaks_with_8_neighbours` runs that raster and sees the fire cross, so
  the checks of the other tests fail on it.
- **A model whose long moves look only at their ends** (no move-path rule, `forest.spread.move_paths` ignored):
  a knight's move jumps a one-cell barrier line (`tests/gis/test_vectors.py::test_the_barrier_tests_can_fail`
  shows the jump on the raster itself), and cells beyond the line burn with 16 or 24 neighbours. Checked on
  the oracle so mutated (its ``crossed_cells`` returning nothing), 40 x 40: 780 cells burn beyond the line off
  the vertices with 16 and with 24, 741 beyond the line through them with 24 (with 16 that line's supercover,
  three cells across, is too wide for a knight's move). On the atomic form so mutated (`spread.move_paths`
  giving no cells, patched before the front is compiled; not committed): 7 of the
  tests below fail (16: the line off the vertices, both files; 24: both lines and the FARSITE project).
- **A form that disagrees with the oracle** (`tests/forest/oracle.py`, which finds the move paths by sampling
  the segments) on the times of the cells that do burn.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import rasterio
import rasterio.features
import shapely

from firedevs.fire import Neighbourhood
from firedevs.forest.farsite_project import farsite_scenario
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Scenario, load_scenario

from ..gis.rasters import CELL_M, ORIGIN_X, ORIGIN_Y, TRANSFORM, write_layers
from ..gis.vector_files import write_vector
from . import farsite_projects
from .oracle import arrival_times
from .oracle_checks import RTOL  # the forms against the oracle: the same delays summed in another order
from .scenario_files import landscape_keys

# Lines across the grid in grid space (col, row), from the north-west towards the south-east: through the grid's
# vertices (a supercover of whole diagonal squares) and a hair off them (cells meeting the line at corners).
LINES = {
    "diagonal through vertices": lambda side: ((0.0, 0.0), (float(side), float(side))),
    "diagonal off vertices": lambda side: ((0.0, 0.3), (side - 0.3, float(side))),
}


def _map(col: float, row: float) -> tuple[float, float]:
    return ORIGIN_X + col * CELL_M, ORIGIN_Y - row * CELL_M


def _cases(forms: list[tuple[Form, int]]) -> list:
    """(form, grid side, neighbourhood) for each form and neighbourhood."""
    return [pytest.param(form, side, k, id=f"{form.value}-K{int(k)}") for form, side in forms for k in Neighbourhood]


def _side_of_line(line: tuple, rows: int, cols: int) -> np.ndarray:
    """+1 or -1 per cell by the side of the line its centre is on (0 on it): the line's own geometry."""
    (x0, y0), (x1, y1) = line
    row, col = np.mgrid[0:rows, 0:cols]
    return np.sign((x1 - x0) * (row + 0.5 - y0) - (y1 - y0) * (col + 0.5 - x0))


def _scenario_file(tmp_path: Path, side: int, line: tuple, neighbourhood: Neighbourhood, vector: str) -> Path:
    """A flat FM1 landscape of side x side cells of 30 m (GeoTIFFs), a wind from the south-west pushing the fire
    from the south-west corner onto the barrier line, the line as ``vector`` (.geojson or .shp)."""
    write_layers(tmp_path, np.ones((side, side), np.int16), slope=np.zeros((side, side), np.int16),
                 aspect=np.zeros((side, side), np.int16))  # fmt: skip
    map_line = shapely.LineString([_map(*p) for p in line])
    barrier = write_vector(tmp_path / f"barrier{vector}", [map_line], crs="EPSG:32613")  # the rasters' UTM 13N
    path = tmp_path / "fire.toml"
    path.write_text(f"""\
name = "barrier"

[landscape]
{landscape_keys()}
[moisture]
dead_1h = 0.06
dead_10h = 0.07
dead_100h = 0.08
live_herb = 0.9
live_woody = 1.2

[[weather]]
time_s = 0.0
wind_speed_mps = 2.0
wind_from_deg = 225.0

[[ignition]]
row = {side - 3}
col = 2
time_s = 0.0

[[barrier]]
path = "{barrier.name}"

[run]
neighbourhood = {int(neighbourhood)}
""")
    return path


def assert_stopped_at_the_line(scenario: Scenario, line: tuple, arrival: np.ndarray) -> None:
    """Every flammable cell on the ignition's side burned, no cell on the other side did."""
    rows, cols = arrival.shape
    side = _side_of_line(line, rows, cols)
    ignition = scenario.ignitions[0]
    own = side == side[ignition.row, ignition.col]
    barrier = np.zeros((rows, cols), dtype=bool)
    for row, col in scenario.nonflammable:
        barrier[row, col] = True
    burned = ~np.isnan(arrival)
    beyond = burned & ~own
    assert not beyond.any(), f"{beyond.sum()} cells burned beyond the barrier, e.g. {np.argwhere(beyond)[:3].tolist()}"
    np.testing.assert_array_equal(burned, own & ~barrier, err_msg="the fire did not burn its own side up to the line")


@pytest.mark.parametrize("vector", [".geojson", ".shp"])
@pytest.mark.parametrize("line_name", LINES)
@pytest.mark.parametrize(("form", "side", "neighbourhood"), _cases([(Form.ATOMIC, 40), (Form.COUPLED, 14)]))
def test_a_diagonal_barrier_line_stops_the_fire(tmp_path: Path, form: Form, side: int, neighbourhood: Neighbourhood,
                                                 line_name: str, vector: str) -> None:  # fmt: skip
    line = LINES[line_name](side)
    scenario = load_scenario(_scenario_file(tmp_path, side, line, neighbourhood, vector))
    assert scenario.neighbourhood == neighbourhood and len(scenario.nonflammable) >= side
    arrival = simulate(scenario, form).arrival_time_s
    assert_stopped_at_the_line(scenario, line, arrival)
    expected = arrival_times(scenario)
    np.testing.assert_array_equal(np.isnan(arrival), np.isnan(expected))
    np.testing.assert_allclose(arrival, expected, rtol=RTOL, atol=0.0)


@pytest.mark.parametrize("form", [Form.ATOMIC, Form.COUPLED], ids=lambda form: form.value)
def test_a_cell_centre_barrier_leaks_with_8_neighbours(tmp_path: Path, form: Form) -> None:
    """The mutation: the same line burned by cell centres (8-connected on the diagonal) instead of every cell it
    touches. The fire gets through between two barrier cells touching at a corner, so the check above fails."""
    side = 14
    line = LINES["diagonal off vertices"](side)
    scenario = load_scenario(_scenario_file(tmp_path, side, line, Neighbourhood.MOORE_8, ".geojson"))
    thin = rasterio.features.rasterize([shapely.LineString([_map(*p) for p in line])], out_shape=(side, side),
                                       transform=TRANSFORM).astype(bool)  # fmt: skip
    assert thin.sum() < len(scenario.nonflammable)
    leaky = dataclasses.replace(scenario, nonflammable=tuple(map(tuple, np.argwhere(thin).tolist())))
    arrival = simulate(leaky, form).arrival_time_s
    with pytest.raises(AssertionError, match="cells burned beyond the barrier"):
        assert_stopped_at_the_line(leaky, line, arrival)


@pytest.mark.parametrize(("form", "side", "neighbourhood"), _cases([(Form.ATOMIC, 30), (Form.COUPLED, 30)]))
def test_a_farsite_project_s_barrier_line_stops_the_fire(tmp_path: Path, form: Form, side: int,
                                                         neighbourhood: Neighbourhood) -> None:  # fmt: skip
    """The same through a FARSITE project (`farsite_scenario`, its ``--barrier`` shapefile) on its 20 x ``side``
    (30) grid, the winds turning through the afternoon: nothing burns on the far side of a diagonal line."""
    files = farsite_projects.project(tmp_path)
    # From the north edge at column 12 to the east edge at row 18: the ignition, cell (10, 5), is west of it.
    assert side == farsite_projects.COLS
    line = ((12.0, 0.0), (30.0, 18.0))
    road = write_vector(tmp_path / "road.shp", [shapely.LineString([farsite_projects.map_point(*p) for p in line])])
    scenario = farsite_scenario(files["input"], lcp=files["lcp"], ignition=files["ignition"], barriers=[road],
                                neighbourhood=neighbourhood).scenario  # fmt: skip
    arrival = simulate(scenario, form).arrival_time_s
    sides = _side_of_line(line, *arrival.shape)
    burned = ~np.isnan(arrival)
    assert burned.sum() > 50
    assert not (burned & (sides != sides[10, 5])).any()
