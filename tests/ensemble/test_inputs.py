"""The [ensemble] section and the draws: checked against the grid, parsed and written back, drawn the same
for run i whoever asks, and ignitions drawn from the right cells with the right weights."""

from __future__ import annotations

import tomllib
from dataclasses import replace

import numpy as np
import pytest
import shapely

from firedevs.ensemble import draw_inputs, member_scenario, run_seed
from firedevs.errors import ScenarioError
from firedevs.fire import FuelMoisture
from firedevs.forest.scenario import (
    BUILTIN_SCENARIOS,
    DEFAULT_ENSEMBLE,
    IgnitionArea,
    RandomIgnition,
    EnsembleInputs,
    scenario_from_dict,
    scenario_to_toml,
)
from firedevs.gis import write_raster
from tests.ensemble.small import SMALL

PAPER = BUILTIN_SCENARIOS["paper-60"]


def _with(section: str, base_dir=None):
    return scenario_from_dict(tomllib.loads(scenario_to_toml(PAPER) + "\n" + section), base_dir)


def test_the_section_reads_back_from_the_toml_it_writes() -> None:
    scenario = _with('[ensemble]\nwind_speed_mps = { distribution = "uniform", spread = 0.25 }\n'
                     'dead_moisture = { distribution = "normal", spread = 0.01 }\n\n'
                     "[ensemble.ignition]\ncount = 3\npolygon_cells = [[10, 10], [10, 30], [30, 20]]\n")  # fmt: skip
    again = scenario_from_dict(tomllib.loads(scenario_to_toml(scenario)))
    assert again == scenario and again.ensemble.ignition.count == 3
    np.testing.assert_array_equal(again.ensemble.ignition.cells, scenario.ensemble.ignition.cells)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_polygon_cells_are_those_whose_centres_shapely_finds_inside(seed) -> None:
    # The oracle is shapely's point-in-polygon on the cell centres; catches an off-by-half-cell grid or a
    # row/col swap in the even-odd crossing count.
    generator = np.random.default_rng(seed)
    angles = np.sort(generator.uniform(0, 2 * np.pi, 7))
    radii = generator.uniform(5, 25, 7)
    vertices = [(30 + r * np.sin(a), 30 + r * np.cos(a)) for a, r in zip(angles, radii)]  # (row, col)
    ignition = RandomIgnition(IgnitionArea.POLYGON_CELLS, vertices=tuple(vertices))
    scenario = replace(PAPER, ensemble=EnsembleInputs(ignition=ignition))
    polygon = shapely.Polygon([(col, row) for row, col in vertices])
    rows, cols = np.mgrid[0:60, 0:60]
    inside = shapely.contains_xy(polygon, cols.ravel() + 0.5, rows.ravel() + 0.5).reshape(60, 60)
    np.testing.assert_array_equal(scenario.ensemble.ignition.cells, np.argwhere(inside))


def test_a_map_polygon_lies_on_the_scenarios_georeference() -> None:
    # Local grid: y north from the south edge, so y in [0, 3] is the bottom three rows (57 to 59).
    scenario = _with("[ensemble.ignition]\npolygon = [[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0]]\n")
    np.testing.assert_array_equal(scenario.ensemble.ignition.cells, [(r, c) for r in (57, 58, 59) for c in (0, 1)])


def test_nonflammable_cells_are_never_candidates() -> None:
    scenario = _with("[nonflammable]\ncells = [[2, 2]]\n\n[ensemble.ignition]\n"
                     "rectangle = { row_min = 2, row_max = 3, col_min = 2, col_max = 2 }\n")  # fmt: skip
    np.testing.assert_array_equal(scenario.ensemble.ignition.cells, [(3, 2)])
    with pytest.raises(ScenarioError, match=r"\[ensemble.ignition\] rectangle: holds 1 flammable cell"):
        _with("[nonflammable]\ncells = [[2, 2]]\n\n[ensemble.ignition]\ncount = 2\n"
              "rectangle = { row_min = 2, row_max = 3, col_min = 2, col_max = 2 }\n")  # fmt: skip


def test_a_raster_weights_the_ignitions(tmp_path) -> None:
    weights = np.zeros((60, 60))
    weights[10, 10], weights[40, 50] = 1.0, 3.0
    weights[0, 0] = np.nan  # no data: never drawn
    write_raster(tmp_path / "p.tif", weights, PAPER.georeference(), description="w", units_name="1", nodata=np.nan)
    scenario = _with('[ensemble.ignition]\nraster = "p.tif"\n', tmp_path)
    draws = [draw_inputs(scenario, 11, run).ignition_cells for run in range(2000)]
    assert set(draws) == {((10, 10),), ((40, 50),)}
    share = sum(cells == ((40, 50),) for cells in draws) / len(draws)
    # Binomial(2000, 0.75): standard deviation 0.0097; 0.04 is four of them, so this fails by chance 1 in 10^4.
    assert share == pytest.approx(0.75, abs=0.04)
    write_raster(tmp_path / "q.tif", np.ones((5, 5)), PAPER.georeference(), description="w", units_name="1",
                 nodata=None)  # fmt: skip
    with pytest.raises(ScenarioError, match="the raster has 5 x 5 cells, the grid 60 x 60"):
        _with('[ensemble.ignition]\nraster = "q.tif"\n', tmp_path)


def test_run_i_draws_the_same_inputs_in_any_order() -> None:
    forward = [draw_inputs(SMALL, 5, run) for run in range(10)]
    backward = [draw_inputs(SMALL, 5, run) for run in reversed(range(10))][::-1]
    assert forward == backward
    assert len({inputs.seed for inputs in forward}) == 10
    assert forward[3].seed == run_seed(5, 3) and draw_inputs(SMALL, 6, 3) != forward[3]
    # Each run's seed alone reproduces its generator: the first draw is the wind speed offset, normal(0, 0.5).
    assert np.random.default_rng(forward[3].seed).normal(0.0, 0.5) == forward[3].wind_speed_offset_mps


def test_the_drawn_inputs_are_applied_to_the_run() -> None:
    inputs = draw_inputs(SMALL, 5, 0)
    member = member_scenario(SMALL, inputs, 30.0)
    assert member.until_s == 30.0 and member.ensemble is None
    for entry, base in zip(member.weather, SMALL.weather, strict=True):
        assert entry.wind_speed_mps == pytest.approx(max(0.0, base.wind_speed_mps + inputs.wind_speed_offset_mps),
                                                     rel=1e-15)  # fmt: skip
        turned = (entry.wind_from_deg - base.wind_from_deg - inputs.wind_from_offset_deg) % 360
        assert min(turned, 360 - turned) == pytest.approx(0.0, abs=1e-9)  # equal up to a full turn
    assert member.moisture.dead_1h == pytest.approx(SMALL.moisture.dead_1h + inputs.dead_moisture_offset, rel=1e-12)
    assert member.moisture.live_herb == SMALL.moisture.live_herb
    assert tuple((i.row, i.col) for i in member.ignitions) == inputs.ignition_cells


def test_a_weather_entrys_own_moisture_is_kept_and_shifted() -> None:
    """A FARSITE project's conditioned dead moistures ride on its weather entries: a run keeps them, with
    the drawn dead offset added. Catches a member scenario rebuilt from the wind alone, which burnt every
    entry at the scenario's moisture (the expected values by hand)."""
    own = FuelMoisture(0.05, 0.06, 0.30, 0.9, 1.2)
    scenario = replace(SMALL, weather=(*SMALL.weather[:1], replace(SMALL.weather[0], time_s=10.0, moisture=own)))
    inputs = replace(draw_inputs(scenario, 5, 0), dead_moisture_offset=0.02)
    member = member_scenario(scenario, inputs, None)
    assert member.weather[0].moisture is None
    shifted = member.weather[1].moisture
    assert (shifted.dead_1h, shifted.dead_10h, shifted.dead_100h) == pytest.approx((0.07, 0.08, 0.32), abs=1e-15)
    assert (shifted.live_herb, shifted.live_woody) == (0.9, 1.2)
    dry = member_scenario(scenario, replace(inputs, dead_moisture_offset=-0.1), None).weather[1].moisture
    assert (dry.dead_1h, dry.dead_10h, dry.dead_100h) == pytest.approx((0.0, 0.0, 0.2), abs=1e-15)  # floored at 0


def test_without_a_section_the_default_spread_moves_the_wind_only() -> None:
    assert PAPER.ensemble is None and DEFAULT_ENSEMBLE.ignition is None
    offsets = np.array([(i.wind_speed_offset_mps, i.wind_from_offset_deg, i.dead_moisture_offset)
                        for i in (draw_inputs(PAPER, 0, run) for run in range(400))])  # fmt: skip
    # Sample standard deviations of 400 normal draws: within 15 % of the documented 0.5 m/s and 15 degrees
    # (their standard error is 3.5 %).
    assert offsets[:, 0].std() == pytest.approx(0.5, rel=0.15)
    assert offsets[:, 1].std() == pytest.approx(15.0, rel=0.15)
    assert np.all(offsets[:, 2] == 0.0)
    assert draw_inputs(PAPER, 0, 0).ignition_cells is None
