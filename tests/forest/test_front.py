"""The atomic form's front on heterogeneous landscapes, checked against answers got another way.

* A strip of two fuels, whose arrival times are written down here from each fuel's spread rate:
  catches a message travelling at its receiver's rate instead of its sender's, or one rate for
  the whole grid.
* A Dijkstra over per-cell rates computed cell by cell with the scalar ``surface_fire`` (not the
  models' table): catches a front whose event order assumes uniform rates (the eight FIFO queues
  of the uniform model, wrong on most cells of an 80 x 80 patchwork) and a class index mixed up
  between cells.
* float32 arrival times against float64 on the same fires.
* The 16 and 24 neighbourhoods against the oracle of ``tests/forest/oracle.py`` (its own geometry
  of the moves and its own move-path rule, found by sampling each move's segment) on heterogeneous
  landscapes: catches moves and rates in different orders and a move-path rule missing or wrong
  (``test_a_diagonal_line_stops_the_larger_neighbourhoods``, and the roads and holes); and the
  messages each burning cell has sent after a weather change, counted from the oracle's arrival
  times and travel times: catches done bits of a weather change too narrow for K moves.
"""

from __future__ import annotations

import heapq
import math

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from firedevs.fire import FuelMoisture, Neighbourhood, SpreadOptions, neighbour_rates, surface_fire
from firedevs.errors import InvalidInputError
from firedevs.forest import _front
from firedevs.forest.cellspace import CellSpaceState, TimePrecision
from firedevs.forest.rates import MAX_CLASSES, landscape_rates
from firedevs.devs import Simulator
from firedevs.forest.run import build_model, simulate
from firedevs.forest.scenario import BUILTIN_SCENARIOS, Form, Grid, Ignition, Scenario, WeatherEntry
from firedevs.gis import Landscape, SlopeUnits
from tests.forest import landscapes
from tests.forest.landscapes import weather_entries
from tests.forest.heterogeneous import patchwork_scenario
from tests.forest.oracle import arrival_times as oracle_arrival_times
from tests.forest.oracle import crossed_cells, moves, rates_by_weather, travel_end_s
from tests.forest.oracle_checks import assert_changes_mid_fire, assert_heterogeneous, assert_matches_oracle

MOISTURE = FuelMoisture(0.06, 0.07, 0.08, 0.9, 1.2)
COMPASS_OFFSETS = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))

# Sums of the same delays in another order of additions (Dijkstra) or from the scalar rather than
# the vectorised Rothermel evaluation: a few ulps per cell, ~1e-14 relative over 100-cell paths.
# 1e-9 is far above that and far below a wrong rate on one cell of a path (~1 / path length).
RTOL = 1e-9


def strip(fuels: list[int], weather: tuple[WeatherEntry, ...], side_m: float = 3.0) -> Scenario:
    fuel = np.array([fuels], dtype=np.int16)
    flat = np.zeros_like(fuel)
    landscape = Landscape(fuel=fuel, slope=flat, aspect_deg=flat, slope_units=SlopeUnits.DEGREES, cell_size_m=side_m)
    return Scenario(name="strip", landscape=landscape, moisture=MOISTURE, weather=weather,
                    ignitions=(Ignition(0, 0, 0.0),))  # fmt: skip


def no_wind_ros(fuel: int) -> float:
    return float(surface_fire(fuel, MOISTURE, 0.0, 0.0, 0.0, 0.0).ros_max_mps)


@pytest.mark.parametrize("form", [Form.ATOMIC, Form.COUPLED], ids=lambda form: form.value)
def test_a_strip_of_two_fuels_burns_at_each_senders_rate(form: Form) -> None:
    # No wind, no slope: the ellipse is a circle (eq. 3 gives lw = 1), so a cell of fuel f passes the
    # fire on to its east neighbour after side / R(f). FM3 is about 30 times faster than FM8.
    fuels = [3, 3, 3, 8, 8, 8]
    result = simulate(strip(fuels, (WeatherEntry(0.0, 0.0, 0.0),)), form)
    expected = np.concatenate(([0.0], np.cumsum([3.0 / no_wind_ros(f) for f in fuels[:-1]])))
    np.testing.assert_allclose(result.arrival_time_s[0], expected, rtol=RTOL, atol=0)


@pytest.mark.parametrize("form", [Form.ATOMIC, Form.COUPLED], ids=lambda form: form.value)
def test_a_weather_change_keeps_the_distance_still_to_go(form: Form) -> None:
    # Two cells of FM1 3 m apart, calm, then a west wind at t_w while the first message is under way:
    # it has 3 - R0 t_w still to go at the new eastward rate R1 (spec eq. 5).
    calm, windy = surface_fire(1, MOISTURE, 0.0, 0.0, 0.0, 0.0), surface_fire(1, MOISTURE, 2.0, 270.0, 0.0, 0.0)
    r0 = float(calm.ros_max_mps)
    r1 = float(neighbour_rates(windy.ros_max_mps, windy.direction_deg, windy.length_to_breadth)[2])
    t_w = 0.4 * 3.0 / r0
    result = simulate(strip([1, 1], (WeatherEntry(0.0, 0.0, 0.0), WeatherEntry(t_w, 2.0, 270.0))), form)
    assert result.arrival_time_s[0, 1] == pytest.approx(t_w + (3.0 - r0 * t_w) / r1, rel=RTOL, abs=0)


def dijkstra_arrival(scenario: Scenario) -> np.ndarray:
    """Arrival times (NaN where never reached) by Dijkstra from the ignitions, one weather entry,
    each edge at its sender's rate toward that neighbour, rates from the scalar surface_fire."""
    (weather,) = scenario.weather
    landscape = scenario.landscape
    rows, cols, side = landscape.rows, landscape.cols, landscape.cell_size_m
    blocked = landscape.nonflammable()
    slope = np.asarray(landscape.slope, dtype=float)
    if landscape.slope_units is SlopeUnits.PERCENT:
        slope = np.degrees(np.arctan(slope / 100.0))
    options = SpreadOptions(length_to_breadth=scenario.length_to_breadth)
    delays: dict[tuple[int, int], list[float]] = {}
    for row in range(rows):
        for col in range(cols):
            if blocked[row, col]:
                continue
            fire = surface_fire(int(landscape.fuel[row, col]), scenario.moisture, weather.wind_speed_mps,
                                weather.wind_from_deg, float(slope[row, col]), float(landscape.aspect_deg[row, col]),
                                options)  # fmt: skip
            rates = neighbour_rates(fire.ros_max_mps, fire.direction_deg, fire.length_to_breadth).tolist()
            delays[row, col] = [
                side * (math.sqrt(2.0) if dr and dc else 1.0) / rate if rate > 0.0 else math.inf
                for (dr, dc), rate in zip(COMPASS_OFFSETS, rates, strict=True)
            ]
    best = np.full((rows, cols), math.inf)
    queue = []
    for ignition in scenario.ignitions:
        if ignition.time_s < best[ignition.row, ignition.col]:
            best[ignition.row, ignition.col] = ignition.time_s
            heapq.heappush(queue, (ignition.time_s, ignition.row, ignition.col))
    done = np.zeros((rows, cols), dtype=bool)
    while queue:
        t, row, col = heapq.heappop(queue)
        if done[row, col]:
            continue
        done[row, col] = True
        for (dr, dc), delay in zip(COMPASS_OFFSETS, delays[row, col], strict=True):
            r, c = row + dr, col + dc
            if 0 <= r < rows and 0 <= c < cols and not blocked[r, c] and t + delay < best[r, c]:
                best[r, c] = t + delay
                heapq.heappush(queue, (t + delay, r, c))
    return np.where(np.isinf(best), np.nan, best)


@pytest.mark.parametrize(("seed", "wind"), [(0, (0.0, 0.0)), (1, (3.0, 225.0)), (2, (6.0, 80.0))])
def test_the_front_matches_shortest_paths_on_an_80_by_80_patchwork(seed: int, wind: tuple[float, float]) -> None:
    scenario = patchwork_scenario(seed, 80, 80, weather=(WeatherEntry(0.0, *wind),),
                                  ignitions=(Ignition(40, 40, 0.0), Ignition(5, 70, 120.0)))  # fmt: skip
    expected = dijkstra_arrival(scenario)
    actual = simulate(scenario, Form.ATOMIC).arrival_time_s
    np.testing.assert_array_equal(np.isnan(actual), np.isnan(expected), err_msg="cells reached differ")
    reached = ~np.isnan(expected)
    assert reached.sum() > 3000  # most of the patchwork burns
    np.testing.assert_allclose(actual[reached], expected[reached], rtol=RTOL, atol=0)


def test_float32_times_are_the_float64_times_rounded() -> None:
    """The front keeps its own times in float64 (each heap entry's t_ref), so storing arrival times in
    float32 rounds each time once and never feeds the rounding back into the fire: the largest
    relative difference is at most half an ulp of float32, 2^-24 (measured: 5.9e-8 on this fire,
    1.1e-4 s at 3,082 s)."""
    rng = np.random.default_rng(7)
    scenario = patchwork_scenario(
        7, 60, 60, weather=(WeatherEntry(0.0, 2.0, 45.0),) + tuple(
            WeatherEntry(t, float(rng.uniform(0, 6)), float(rng.uniform(0, 360))) for t in (40.0, 150.0, 400.0)),
        ignitions=(Ignition(30, 30, 0.0), Ignition(10, 50, 20.0)), report_times_s=(100.0, 500.0),
    )  # fmt: skip
    wide = simulate(scenario, Form.ATOMIC, precision=TimePrecision.FLOAT64)
    narrow = simulate(scenario, Form.ATOMIC, precision=TimePrecision.FLOAT32)
    np.testing.assert_array_equal(np.isnan(wide.arrival_time_s), np.isnan(narrow.arrival_time_s))
    burnt = ~np.isnan(wide.arrival_time_s) & (wide.arrival_time_s > 0.0)
    assert burnt.sum() > 1000
    relative = np.abs(narrow.arrival_time_s[burnt] - wide.arrival_time_s[burnt]) / wide.arrival_time_s[burnt]
    assert 0.0 < relative.max() <= 2.0**-24
    np.testing.assert_array_equal(narrow.arrival_time_s[burnt], wide.arrival_time_s[burnt].astype(np.float32))
    for time_s, phases in wide.snapshots.items():
        np.testing.assert_array_equal(phases, narrow.snapshots[time_s], err_msg=f"map at {time_s} s")
    assert narrow.end_time_s == wide.end_time_s


def test_a_float_layer_with_too_many_distinct_values_is_refused_not_rounded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("firedevs.forest.rates.MAX_CLASSES", 50)
    rng = np.random.default_rng(3)
    fuel = np.full((10, 10), 1, dtype=np.int16)
    landscape = Landscape(fuel=fuel, slope=rng.uniform(0, 40, (10, 10)), aspect_deg=np.zeros((10, 10)),
                          slope_units=SlopeUnits.DEGREES, cell_size_m=1.0)  # fmt: skip
    scenario = Scenario(name="dem", landscape=landscape, moisture=MOISTURE, weather=(WeatherEntry(0.0, 0.0, 0.0),),
                        ignitions=(Ignition(0, 0, 0.0),))  # fmt: skip
    with pytest.raises(Exception, match="100 distinct slopes .* more than the 50 site classes"):
        landscape_rates(scenario)
    assert MAX_CLASSES == 2**20


def test_site_classes_are_the_distinct_triples_of_the_flammable_cells() -> None:
    fuel = np.array([[1, 1, 2], [-1, 1, 93]], dtype=np.int16)
    slope = np.array([[10, 10, 10], [5, 20, 0]], dtype=np.int16)
    aspect = np.array([[90, 90, 90], [0, 90, 0]], dtype=np.int16)
    landscape = Landscape(fuel=fuel, slope=slope, aspect_deg=aspect, slope_units=SlopeUnits.DEGREES, cell_size_m=1.0)
    scenario = Scenario(name="classes", landscape=landscape, moisture=MOISTURE,
                        weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(0, 0, 0.0),))  # fmt: skip
    rates = landscape_rates(scenario)
    # (1, 10, 90), (1, 20, 90), (2, 10, 90), sorted; the no-fuel and NB3 cells have no class.
    assert rates.fuel_code.tolist() == [1, 1, 2] and rates.slope_deg.tolist() == [10.0, 20.0, 10.0]
    no = rates.no_class
    assert rates.classes.tolist() == [0, 0, 2, no, 1, no]
    fire = surface_fire(1, MOISTURE, 1.0, 0.0, 20.0, 90.0)
    np.testing.assert_allclose(rates.rates_mps[0, 1], fire.neighbour_rates(), rtol=1e-12, atol=0)


def test_nonflammable_cells_are_marked_chunk_by_chunk(monkeypatch: pytest.MonkeyPatch) -> None:
    """The state marks the nonflammable cells' slots a chunk of cells at a time (no byte per cell beside
    them): with chunks of 7 cells on a 23 x 31 patchwork with roads, exactly the landscape's nonflammable
    cells read so. Catches chunks that skip or repeat cells at their edges."""
    monkeypatch.setattr("firedevs.forest.rates._CHUNK_CELLS", 7)
    scenario = patchwork_scenario(5, 23, 31, weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(0, 0, 0.0),))
    state = CellSpaceState(scenario, landscape_rates(scenario), TimePrecision.FLOAT32)
    expected = scenario.landscape.nonflammable().ravel()
    assert 50 < expected.sum() < expected.size
    np.testing.assert_array_equal(state.slots == _front.NONFLAMMABLE, expected)
    assert np.isnan(state.slots[~expected]).all()


# --- The 16 and 24 neighbourhoods against the oracle ----------------------------------------------------

LARGER = pytest.mark.parametrize("neighbourhood", [Neighbourhood.KNIGHT_16, Neighbourhood.SQUARE_24],
                                 ids=lambda n: str(int(n)))  # fmt: skip


def _on(land: Landscape, weather: tuple[WeatherEntry, ...], ignitions: tuple[Ignition, ...],
        neighbourhood: Neighbourhood) -> Scenario:  # fmt: skip
    return replace(landscapes.on_landscape(land, weather, ignitions), neighbourhood=neighbourhood)


@LARGER
def test_larger_neighbourhoods_on_a_patchwork_with_wind_shifts(neighbourhood: Neighbourhood) -> None:
    """Eight fuels from grass to litter, slopes to 45 degrees and a smooth aspect, the wind turning
    three times while the fire burns."""
    land = landscapes.landscape(36, 40, 5.0, np.random.default_rng(1612), codes=(1, 3, 8, 10, 102, 145, 165, 189),
                                patches=14, max_slope_deg=45.0)  # fmt: skip
    weather = weather_entries((0.0, 2.0, 0.0), (400.0, 5.0, 100.0), (1000.0, 1.0, 250.0), (1800.0, 3.0, 330.0))
    scenario = _on(land, weather, (Ignition(18, 20, 0.0),), neighbourhood)
    assert_heterogeneous(scenario)
    assert_changes_mid_fire(assert_matches_oracle(scenario, Form.ATOMIC), scenario)


@LARGER
def test_larger_neighbourhoods_with_roads_holes_and_several_ignitions(neighbourhood: Neighbourhood) -> None:
    """A road with two gaps, nodata holes, a patchwork on a slope, ignitions at 0, 300 and 900 s
    and the wind turning: the move-path rule closes the long moves over the road and the holes."""
    land = landscapes.landscape(40, 44, 5.0, np.random.default_rng(5), patches=10, max_slope_deg=45.0, road_gaps=2,
                                holes=4)  # fmt: skip
    cells = landscapes.flammable_cells(land)
    ignitions = (Ignition(*cells[100], 0.0), Ignition(*cells[1500], 300.0), Ignition(*cells[900], 900.0))
    scenario = _on(land, weather_entries((0.0, 2.0, 300.0), (300.0, 6.0, 30.0), (900.0, 1.0, 180.0)), ignitions,
                   neighbourhood)  # fmt: skip
    assert_heterogeneous(scenario)
    assert_changes_mid_fire(assert_matches_oracle(scenario, Form.ATOMIC), scenario)


@LARGER
def test_larger_neighbourhoods_on_steep_terrain_in_percent(neighbourhood: Neighbourhood) -> None:
    land = landscapes.landscape(30, 34, 10.0, np.random.default_rng(7), codes=(2, 165), patches=4,
                                max_slope_deg=70.0, slope_units=SlopeUnits.PERCENT)  # fmt: skip
    weather = weather_entries((0.0, 1.5, 45.0), (900.0, 4.0, 200.0))
    scenario = _on(land, weather, (Ignition(15, 17, 0.0),), neighbourhood)
    assert_heterogeneous(scenario)
    assert_matches_oracle(scenario, Form.ATOMIC)


# A failing example is already small and each is a simulation and an oracle run: no shrinking.
@settings(max_examples=40, phases=(Phase.explicit, Phase.generate), deadline=None)
@given(scenario=landscapes.heterogeneous_scenarios(max_side=28),
       neighbourhood=st.sampled_from([Neighbourhood.KNIGHT_16, Neighbourhood.SQUARE_24]))  # fmt: skip
def test_larger_neighbourhoods_on_generated_landscapes(scenario: Scenario, neighbourhood: Neighbourhood) -> None:
    assert_matches_oracle(replace(scenario, neighbourhood=neighbourhood), Form.ATOMIC)


@pytest.mark.parametrize("neighbourhood", list(Neighbourhood), ids=lambda n: str(int(n)))
def test_a_diagonal_line_stops_the_larger_neighbourhoods(neighbourhood: Neighbourhood) -> None:
    """A diagonal line of nonflammable cells one cell wide, 4-connected (the staircase (i, i), (i, i + 1):
    the thinnest diagonal line no step of the 8 neighbours crosses), the fire lit on its north-east
    side with the wind blowing across it: nothing on the other side burns, whatever the neighbourhood.

    Catches a front without the move-path rule (``_front._path_open`` always True): the knight's move
    (1, -2) from (i, i + 2) lands on (i + 1, i), beyond the line, over the line's cells (i, i + 1) and
    (i + 1, i + 1), and the fire jumps it (checked: with that mutation this test fails for 16 and 24,
    with every one of the cells beyond the line burnt)."""
    side = 24
    fuel = np.full((side, side), 1, np.int16)
    for i in range(side):
        fuel[i, i] = 91
        if i + 1 < side:
            fuel[i, i + 1] = 91
    flat = np.zeros((side, side))
    land = Landscape(fuel=fuel, slope=flat, aspect_deg=flat, slope_units=SlopeUnits.DEGREES, cell_size_m=1.0)
    scenario = _on(land, weather_entries((0.0, 4.0, 45.0)), (Ignition(3, 15, 0.0),), neighbourhood)
    arrival = assert_matches_oracle(scenario, Form.ATOMIC)
    rows, cols = np.indices((side, side))
    beyond, this_side = cols < rows, cols > rows + 1
    assert np.isnan(arrival[beyond]).all()
    assert not np.isnan(arrival[this_side]).any()


def oracle_messages_sent(scenario: Scenario, time_s: float) -> tuple[dict[int, int], float]:
    """{flat cell: messages sent by ``time_s``} of the cells burning at ``time_s``, from the oracle alone:
    a cell lit at a sends move i when the message reaches the neighbour's centre (``travel_end_s`` from a
    over d_i at the sender's rates); a move outside the grid or over a nonflammable cell counts as sent.
    A cell burns until its last open move has left. Also the nearest departure to ``time_s``, so that a
    test can keep clear of departures within rounding of it."""
    land = scenario.cell_landscape()
    rows, cols, side = land.rows, land.cols, land.cell_size_m
    blocked = land.nonflammable()
    arrival = oracle_arrival_times(scenario)
    rates = rates_by_weather(scenario)
    changes = [weather.time_s for weather in scenario.weather]
    offsets = moves(scenario.neighbourhood)
    sent_by_cell, nearest = {}, math.inf
    for row, col in zip(*np.nonzero(arrival <= time_s), strict=True):
        sent, last = 0, -math.inf
        for i, (d_row, d_col) in enumerate(offsets):
            r, c = row + d_row, col + d_col
            inside = 0 <= r < rows and 0 <= c < cols
            if not inside or any(blocked[row + p_row, col + p_col] for p_row, p_col in crossed_cells(d_row, d_col)):
                sent += 1
                continue
            leaves = travel_end_s(float(arrival[row, col]), side * math.hypot(d_row, d_col),
                                  rates[:, row, col, i].tolist(), changes)  # fmt: skip
            last = max(last, leaves)
            nearest = min(nearest, abs(leaves - time_s))
            sent += leaves <= time_s
        if last > time_s:
            sent_by_cell[int(row * cols + col)] = sent
    return sent_by_cell, nearest


@LARGER
def test_messages_sent_across_a_weather_change(neighbourhood: Neighbourhood) -> None:
    """The count of each burning cell's messages sent (the maps' sub-phases) a while after a weather
    change, against the oracle's. Catches done bits of a weather change too narrow for K moves (a uint8
    for 16 or 24: a move i >= 8 gone before the change is taken for one still on its way, its kept
    departure read as a distance, and leaves again after the change), which arrival times cannot show,
    since the neighbour it reached is burning already (checked: with that mutation this test fails)."""
    land = landscapes.landscape(30, 30, 5.0, np.random.default_rng(31), codes=(1, 3, 102, 122), patches=8,
                                max_slope_deg=30.0, holes=3)  # fmt: skip
    weather = weather_entries((0.0, 3.0, 200.0), (150.0, 1.0, 80.0))
    scenario = _on(land, weather, (Ignition(15, 15, 0.0),), neighbourhood)
    time_s = 260.0
    expected, nearest = oracle_messages_sent(scenario, time_s)
    assert nearest > 1e-6 * time_s  # no departure within rounding of the time looked at
    top, reader = build_model(scenario, Form.ATOMIC)
    Simulator(top).run(until=time_s)
    cells, sent, _ = reader.state.messages_sent(time_s)  # type: ignore[union-attr]
    assert len(expected) > 100
    assert dict(zip(cells.tolist(), sent.tolist(), strict=True)) == expected


@pytest.mark.parametrize("precision", TimePrecision, ids=lambda p: p.value)
def test_a_fire_stopped_mid_way_reports_only_the_cells_ignited(precision: TimePrecision) -> None:
    """Stopped at ``until_s``, the cells with an arrival time are exactly those the oracle lights by
    then. Catches a reader of the per-cell slots that forgets that an unburned cell's slot holds the
    earliest message on its way to it (``_front._claim``): those cells would show that time."""
    scenario = replace(patchwork_scenario(4, 50, 50, weather=(WeatherEntry(0.0, 3.0, 250.0),),
                                          ignitions=(Ignition(25, 25, 0.0),)), until_s=400.0)  # fmt: skip
    expected = oracle_arrival_times(scenario)
    lit = expected <= 400.0
    assert 200 < lit.sum() < 0.8 * lit.size  # the fire is stopped part-way
    assert np.nanmin(np.abs(expected - 400.0)) > 1e-3  # no arrival within rounding of the stop
    actual = simulate(scenario, Form.ATOMIC, precision=precision).arrival_time_s
    np.testing.assert_array_equal(~np.isnan(actual), lit)
    np.testing.assert_allclose(actual[lit], expected[lit], rtol=RTOL if precision is TimePrecision.FLOAT64 else 2**-24)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_a_cells_slot_says_unburned_ignited_or_nonflammable(dtype: type) -> None:
    """The one slot per cell (``_front``): an arrival time (>= 0, sign bit clear), NaN or a negated claim
    (unburned), -inf (nonflammable). Catches a reader that takes slot >= 0 for ignited (a claim at 0 s,
    -0.0, would read as lit at 0 s) or slot < 0 for unburned (NaN, no claim yet, and -inf would not)."""
    slots = np.array([np.nan, -0.0, -3.5, 0.0, 2.5, -np.inf], dtype=dtype)
    unburned = [True, True, True, False, False, False]
    assert [bool(_front._unburned(slot)) for slot in slots] == unburned
    phases = np.empty(slots.shape, np.uint8)
    _front.settled_phases(slots, phases, 0, 1, 7)
    assert phases.tolist() == [0, 0, 0, 7, 7, 1]
    arrival = np.empty_like(slots)
    _front.arrival_times(slots, arrival)
    np.testing.assert_array_equal(arrival, np.array([np.nan] * 3 + [0.0, 2.5, np.nan], dtype=dtype))
    assert not np.signbit(arrival[3])


def test_a_claim_beyond_float32s_range_is_not_recorded() -> None:
    """A claim is stored negated; in float32 a departure above 3.4e38 s would round to -inf, the
    nonflammable mark, and the cell would never burn. Catches a claim stored without that check: the
    message is kept but no claim recorded (a claim only drops later messages, so none keeps it exact)."""
    slots = np.full(1, np.nan, dtype=np.float32)
    assert _front._claim(0, 1e39, slots) and np.isnan(slots[0])
    assert _front._claim(0, 5.0, slots) and slots[0] == -5.0
    assert not _front._claim(0, 6.0, slots) and slots[0] == -5.0  # a later message is dropped
    slots64 = np.full(1, np.nan)
    assert _front._claim(0, 0.0, slots64) and np.signbit(slots64[0]) and _front._unburned(slots64[0])


def test_an_ignition_at_minus_zero_is_at_zero_and_a_negative_time_is_refused() -> None:
    """An ignition's time is stored as the cell's slot, and -0.0 (which ``>= 0`` lets through) is a claim's
    mark: catches a front that stores it as given, which would leave the cell unburned (NaN) and its
    neighbours unlit. A negative time would read as a claim, or as a kept row of a weather change."""
    scenario = BUILTIN_SCENARIOS["paper-60"]  # its igniter is not built: the state is driven directly
    state = CellSpaceState(scenario, landscape_rates(scenario), TimePrecision.FLOAT64)
    state.change_weather(0.0, state.landscape_rates.rates_mps[0])
    state.ignite(30 * 60 + 30, -0.0)
    state.run(math.inf, at_least_one=False)
    arrival = state.arrival
    assert arrival[30 * 60 + 30] == 0.0 and not np.signbit(arrival[30 * 60 + 30])
    assert state.ignited_count == 3600 and not np.isnan(arrival).any()
    with pytest.raises(InvalidInputError, match="ignition time: the atomic form's times start at 0 s, got -1.0"):
        state.ignite(0, -1.0)


@pytest.mark.parametrize("precision", TimePrecision, ids=lambda p: p.value)
def test_the_atomic_state_is_one_slot_per_cell_and_a_front(precision: TimePrecision) -> None:
    """The state holds one float per cell and a front that grows with the perimeter: on a 1,000 x 1,000 fire
    all arrays but the slots stay under 0.25 B per cell (measured: 0.11). Catches a second per-cell array
    (a phase byte per cell would add 1 B) and a front sized by the grid's area."""
    scenario = replace(BUILTIN_SCENARIOS["paper-60"], grid=Grid(1000, 1000, 1.0), ignitions=(Ignition(500, 500, 0.0),),
                       report_times_s=())  # fmt: skip
    top, reader = build_model(scenario, Form.ATOMIC, precision)
    Simulator(top).run()
    state = reader.state
    cells = 1000 * 1000
    assert state.ignited_count == cells
    assert state.slots.nbytes == cells * np.dtype(precision.value).itemsize
    assert 0 < state.model_nbytes() - state.slots.nbytes < 0.25 * cells


_STALE_CACHE_PROBE = """
import os, sys
import numpy as np
if sys.argv[1] == "mutant":  # the move-path tables emptied while the front is built: its cache then holds them
    import firedevs.forest.spread as spread
    real = spread.move_paths
    spread.move_paths = lambda n: tuple(() for _ in real(n))
    import firedevs.forest._front
    spread.move_paths = real
from firedevs.fire import FuelMoisture, Neighbourhood
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain, WeatherEntry
line = tuple((row, 5) for row in range(12))
scenario = Scenario(name="probe", grid=Grid(12, 12, 1.0), fuel_model=1, moisture=FuelMoisture(0.06, 0.07, 0.08, 0.9, 1.2),
                    terrain=Terrain(0.0, 0.0), weather=(WeatherEntry(0.0, 2.0, 270.0),),
                    ignitions=(Ignition(6, 2, 0.0),), nonflammable=line, neighbourhood=Neighbourhood.KNIGHT_16)
print(int(np.count_nonzero(~np.isnan(simulate(scenario, Form.ATOMIC).arrival_time_s[:, 6:]))))
"""


@pytest.mark.slow  # two cold compilations of the 16-move front (about a minute)
def test_changed_move_tables_are_not_run_from_a_stale_cache(tmp_path) -> None:
    """numba freezes the front's move tables (computed from other modules) into the code it caches, keyed on
    _front.py alone: a front compiled with other tables (here with no move paths, so knights jump a one-cell
    line) must not be loaded from the cache by a process whose tables differ (the fingerprint closure
    variable of `_front._compiled`). Without it the second run burned 72 cells beyond the line."""
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    burned = [subprocess.run([sys.executable, "-c", _STALE_CACHE_PROBE, kind], env=env, capture_output=True, text=True,
                             check=True).stdout.split()[-1] for kind in ("mutant", "real")]  # fmt: skip
    assert burned == ["72", "0"]


@pytest.mark.parametrize("cell", [-1, 3600, 10**12])
def test_an_ignition_outside_the_grid_is_refused(cell: int) -> None:
    """The compiled front reads its arrays without bounds checks: cell 3600 of a 3,600-cell grid read past
    the slots, and -1 lit the last cell. Catches a state that hands the order's index on unchecked."""
    scenario = BUILTIN_SCENARIOS["paper-60"]
    state = CellSpaceState(scenario, landscape_rates(scenario), TimePrecision.FLOAT64)
    state.change_weather(0.0, state.landscape_rates.rates_mps[0])
    with pytest.raises(InvalidInputError, match=r"ignition cell: must be a row-major index in \[0, 3600\)"):
        state.ignite(cell, 0.0)
    assert state.ignited_count == 0
