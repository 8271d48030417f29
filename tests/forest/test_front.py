"""The atomic form's front on heterogeneous landscapes, checked against answers got another way.

* A strip of two fuels, whose arrival times are written down here from each fuel's spread rate:
  catches a message travelling at its receiver's rate instead of its sender's, or one rate for
  the whole grid.
* A Dijkstra over per-cell rates computed cell by cell with the scalar ``surface_fire`` (not the
  models' table): catches a front whose event order assumes uniform rates (the eight FIFO queues
  of the uniform model, wrong on most cells of an 80 x 80 patchwork) and a class index mixed up
  between cells.
* float32 arrival times against float64 on the same fires.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest

from firedevs.fire import FuelMoisture, SpreadOptions, neighbour_rates, surface_fire
from firedevs.forest.cellspace import TimePrecision
from firedevs.forest.rates import MAX_CLASSES, landscape_rates
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Ignition, Scenario, WeatherEntry
from firedevs.gis import Landscape, SlopeUnits
from tests.forest.heterogeneous import patchwork_scenario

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
