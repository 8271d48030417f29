"""The generic closure under coupling (firedevs.devs.closure) applied to the coupled ForestCellSpace
gives the same fire as both forms of the model: closed alone, closed with everything around it,
and closed twice (the closure of a model that holds a closure), on uniform and heterogeneous landscapes."""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np
import pytest

from firedevs.devs import Coupled, Simulator
from firedevs.devs.closure import ClosedModel, close
from firedevs.fire import FuelMoisture
from firedevs.forest.cell import Ash, Burning, ForestCellSpace, build_coupled_model
from firedevs.forest.components import GISInterface, Igniter, RothermelModel
from firedevs.forest.rates import landscape_rates
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain, WeatherEntry
from firedevs.gis import Landscape, SlopeUnits

# The closed model computes the same t_ref + distance / rate as the cells; its own clock sums
# time advances in another order than the simulator's (see the closure module's note on
# rounding), so times may differ in the last bits: 1e-9 relative leaves ample margin.
RTOL = 1e-9

_CELL = re.compile(r"\.c(\d+)_(\d+)$")


def tiny_scenario(**changes: Any) -> Scenario:
    """4 x 5 cells, a wind shift and a calm spell mid-fire, two ignitions and a nonflammable cell."""
    fields: dict[str, Any] = dict(
        name="tiny",
        grid=Grid(4, 5, 2.0),
        fuel_model=1,
        moisture=FuelMoisture(0.05, 0.06, 0.07, 0.8, 1.0),
        terrain=Terrain(10.0, 30.0),
        weather=(WeatherEntry(0.0, 1.5, 270.0), WeatherEntry(4.0, 4.0, 20.0), WeatherEntry(9.5, 0.0, 0.0)),
        ignitions=(Ignition(1, 1, 0.0), Ignition(3, 4, 2.5)),
        nonflammable=((2, 2),),
    )
    fields.update(changes)
    return Scenario(**fields)


def build_with_closed_space(scenario: Scenario) -> tuple[Coupled, ClosedModel]:
    """The coupled form's top model (as build_coupled_model couples it) with the ForestCellSpace
    coupled model replaced by its closure."""
    top = Coupled("wildfire")
    igniter = top.add_component(Igniter(scenario))
    gis = top.add_component(GISInterface(scenario))
    rates = landscape_rates(scenario)
    rothermel = RothermelModel(rates)
    rothermel.add_reply_ports(scenario.cells)
    top.add_component(rothermel)
    space = close(ForestCellSpace(scenario, rates))
    assert isinstance(space, ClosedModel)
    top.add_component(space)
    top.connect(igniter, Igniter.ignite, space, "ignite")
    top.connect(gis, GISInterface.weather, space, "weather")
    top.connect(space, "requests", rothermel, RothermelModel.request)
    for k, reply in enumerate(rothermel.reply_ports):
        top.connect(rothermel, reply, space, f"answer{k}")  # the closure keeps the port names
    return top, space


def arrival_from_states(closed: ClosedModel, scenario: Scenario) -> np.ndarray:
    """Arrival times read off the ForestCell states inside a closed model (NaN where not ignited)."""
    arrival = np.full((scenario.grid.rows, scenario.grid.cols), np.nan)
    cells = 0
    for path, state in closed.component_states().items():
        match = _CELL.search(path)
        if match is None:
            continue  # the igniter, GIS or Rothermel model
        cells += 1
        if isinstance(state, (Burning, Ash)):
            arrival[int(match[1]), int(match[2])] = state.arrival_s
    assert cells == scenario.cells
    return arrival


def assert_same_arrival(actual: np.ndarray, expected: np.ndarray) -> None:
    np.testing.assert_array_equal(np.isnan(actual), np.isnan(expected), err_msg="cells ignited differ")
    burnt = ~np.isnan(expected)
    np.testing.assert_allclose(actual[burnt], expected[burnt], rtol=RTOL, atol=0)


SCENARIOS = {
    "tiny": tiny_scenario(),
    # Stopped while burning; the second ignition falls on a cell still burning from the first.
    "tiny-until": tiny_scenario(
        until_s=6.0, ignitions=(Ignition(0, 0, 0.0), Ignition(0, 0, 1.5), Ignition(3, 4, 2.0))
    ),
    # A fast fuel and a length-to-breadth override, three ignitions at one time.
    "fm3-lw": tiny_scenario(
        fuel_model=3, length_to_breadth=2.5, ignitions=(Ignition(0, 4, 1.0), Ignition(3, 0, 1.0), Ignition(1, 3, 1.0))
    ),
    # A heterogeneous 5 x 6 landscape: grass, shrub and timber fuels, a road (no fuel, NB1), integer
    # slopes and aspects, a wind shift and two ignitions.
    "patchwork": Scenario(
        name="patchwork",
        landscape=Landscape(
            fuel=np.array([[1, 1, 3, 3, 8, 8], [1, 1, 3, 3, 8, 8], [-1, 91, -1, 91, -1, 91],
                           [122, 122, 102, 102, 165, 165], [122, 10, 10, 102, 165, 2]], dtype=np.int16),
            slope=np.array([[0, 5, 10, 15, 20, 25], [0, 5, 10, 15, 20, 25], [0] * 6, [30, 20, 10, 0, 10, 20],
                            [40, 30, 20, 10, 0, 5]], dtype=np.int16),
            aspect_deg=np.array([[0, 45, 90, 135, 180, 225], [270, 315, 0, 45, 90, 135], [0] * 6,
                                 [180, 180, 200, 220, 240, 260], [90, 90, 90, 90, 90, 90]], dtype=np.int16),
            slope_units=SlopeUnits.DEGREES, cell_size_m=3.0,
        ),
        moisture=FuelMoisture(0.05, 0.06, 0.07, 0.8, 1.0),
        weather=(WeatherEntry(0.0, 2.0, 270.0), WeatherEntry(6.0, 3.0, 10.0)),
        ignitions=(Ignition(0, 0, 0.0), Ignition(4, 5, 1.5)),
    ),  # fmt: skip
}
EACH_SCENARIO = pytest.mark.parametrize("name", SCENARIOS, ids=str)


def _run(model: Coupled | ClosedModel, scenario: Scenario) -> None:
    Simulator(model).run(until=math.inf if scenario.until_s is None else scenario.until_s)


@EACH_SCENARIO
def test_closed_cell_space_agrees_with_both_forms(name: str) -> None:
    scenario = SCENARIOS[name]
    top, space = build_with_closed_space(scenario)
    _run(top, scenario)
    arrival = arrival_from_states(space, scenario)
    assert np.count_nonzero(~np.isnan(arrival)) > 2  # the fire spread beyond its ignitions
    assert_same_arrival(arrival, simulate(scenario, Form.COUPLED).arrival_time_s)
    assert_same_arrival(arrival, simulate(scenario, Form.ATOMIC).arrival_time_s)


@EACH_SCENARIO
def test_closed_top_model_agrees_with_both_forms(name: str) -> None:
    scenario = SCENARIOS[name]
    top, _ = build_coupled_model(scenario)
    closed = close(top)
    assert isinstance(closed, ClosedModel)
    _run(closed, scenario)
    arrival = arrival_from_states(closed, scenario)
    assert_same_arrival(arrival, simulate(scenario, Form.COUPLED).arrival_time_s)
    assert_same_arrival(arrival, simulate(scenario, Form.ATOMIC).arrival_time_s)


@EACH_SCENARIO
def test_closure_of_a_model_holding_the_closed_cell_space(name: str) -> None:
    """Closure composes: the top model with the closed cell space inside, closed in its turn."""
    scenario = SCENARIOS[name]
    top, _ = build_with_closed_space(scenario)
    closed = close(top)
    assert isinstance(closed, ClosedModel)
    _run(closed, scenario)
    assert_same_arrival(arrival_from_states(closed, scenario), simulate(scenario, Form.ATOMIC).arrival_time_s)
