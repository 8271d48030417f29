"""An oracle for the fire model: arrival times by a time-dependent shortest path (Dijkstra over
arrival times), written from scratch so that it shares none of the forest package's arithmetic.

The model it checks (spec section 4.3, eqs. 1-5): a cell ignited at t sends each neighbour i a
message that covers the centre-to-centre distance d_i at its sender's rate R_i toward i (eqs. 1-2,
from the sender's own fuel, slope and aspect and the weather in force), so it arrives after
t_i = d_i / R_i (eq. 4); when the weather changes before it arrives, the message keeps the distance
still to go, Delta d_i, and goes on at the new rate, t_new = Delta d_i / R_new (eq. 5). A
neighbour burns at the first message that reaches it, or when the igniter lights it.

Rates come from the fire package only (`surface_fire_grid` over the landscape's layers, then
`SurfaceFire.neighbour_rates`); the travel time over the weather intervals (`travel_end_s`) and
the search are this module's own.

Why Dijkstra is exact here: the distance a message covers between its departure s and a time
tau is the integral of a piecewise-constant, non-negative rate, so a message that leaves later
never arrives earlier (the edge functions are FIFO). For FIFO time-dependent edges, settling
cells in order of arrival time gives the earliest arrival everywhere (Dreyfus 1969; Kaufman and
Smith 1993), as Dijkstra does with constant delays.
"""

from __future__ import annotations

import bisect
import heapq
import math

import numpy as np

from firedevs import units
from firedevs.fire import surface_fire_grid
from firedevs.forest.scenario import Scenario
from firedevs.gis import Landscape, SlopeUnits

# (d_row, d_col) toward N, NE, E, SE, S, SW, W, NW, written out here rather than imported, so that a
# wrong order of the fire package's neighbours would show as a mismatch: row 0 is north, col 0 west.
COMPASS_OFFSETS = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))


def slope_degrees(landscape: Landscape) -> np.ndarray:
    """The landscape's slope layer in degrees, whatever its units."""
    slope = np.asarray(landscape.slope, dtype=np.float64)
    if landscape.slope_units is SlopeUnits.PERCENT:
        return units.slope_percent_to_degrees(slope)
    return slope


def rates_by_weather(scenario: Scenario) -> np.ndarray:
    """Spread rates (m/s) of every cell toward its 8 neighbours under each weather entry, shape
    (weathers, rows, cols, 8): the sender's rate, from its own fuel, slope and aspect (spec eqs. 1-3).
    Nonflammable cells get 0 (they never burn, so they never send)."""
    landscape = scenario.cell_landscape()
    burnable = ~landscape.nonflammable()
    fuel = np.asarray(landscape.fuel)[burnable]
    slope = slope_degrees(landscape)[burnable]
    aspect = np.asarray(landscape.aspect_deg, dtype=np.float64)[burnable]
    rates = np.zeros((len(scenario.weather), landscape.rows, landscape.cols, 8))
    for k, weather in enumerate(scenario.weather):
        fire = surface_fire_grid(fuel, scenario.moisture, weather.wind_speed_mps, weather.wind_from_deg,
                                 slope, aspect, scenario.spread_options())  # fmt: skip
        cell_rates = fire.neighbour_rates()
        if not np.all(np.isfinite(cell_rates) & (cell_rates >= 0.0)):
            raise ValueError(f"weather {k}: the fire package gave rates that are not finite and >= 0")
        rates[k][burnable] = cell_rates
    return rates


def travel_end_s(depart_s: float, distance_m: float, rates_mps: list[float], change_times_s: list[float]) -> float:
    """When a message leaving at ``depart_s`` has covered ``distance_m``, the rate being
    ``rates_mps[k]`` from ``change_times_s[k]`` until the next change (the last one for ever).

    The distance covered is piecewise linear in time; the message keeps what it still has to go at
    each change (spec eq. 5). A rate of 0 covers nothing: the message waits for a weather that
    moves it, or never arrives (math.inf).
    """
    k = bisect.bisect_right(change_times_s, depart_s) - 1
    now, to_go = depart_s, distance_m
    while True:
        rate = rates_mps[k]
        interval_end = change_times_s[k + 1] if k + 1 < len(change_times_s) else math.inf
        if rate > 0.0:
            reached = now + to_go / rate
            if reached <= interval_end:
                return reached
            to_go -= rate * (interval_end - now)
        elif interval_end == math.inf:
            return math.inf
        now = interval_end
        k += 1


def arrival_times(scenario: Scenario) -> np.ndarray:
    """The earliest time the fire reaches each cell (NaN where it never does), shape (rows, cols)."""
    landscape = scenario.cell_landscape()
    rows, cols = landscape.rows, landscape.cols
    blocked = landscape.nonflammable().tolist()
    change_times = [weather.time_s for weather in scenario.weather]
    if change_times[0] != 0.0 or any(b <= a for a, b in zip(change_times, change_times[1:])):
        raise ValueError(f"weather times must start at 0 and increase, got {change_times}")
    # rates[row][col][i] is the list over weathers of the rate toward neighbour i: plain floats, so
    # that the search below is plain Python arithmetic.
    rates = np.moveaxis(rates_by_weather(scenario), 0, -1).tolist()
    side = landscape.cell_size_m
    distances = [side * math.sqrt(2.0) if d_row and d_col else side for d_row, d_col in COMPASS_OFFSETS]

    best = [[math.inf] * cols for _ in range(rows)]
    queue: list[tuple[float, int, int]] = []
    for ignition in scenario.ignitions:
        if blocked[ignition.row][ignition.col]:
            raise ValueError(f"ignition at {ignition} is on a nonflammable cell")
        if ignition.time_s < best[ignition.row][ignition.col]:
            best[ignition.row][ignition.col] = ignition.time_s
            heapq.heappush(queue, (ignition.time_s, ignition.row, ignition.col))
    settled = [[False] * cols for _ in range(rows)]
    while queue:
        time_s, row, col = heapq.heappop(queue)
        if settled[row][col]:
            continue
        settled[row][col] = True
        for i, (d_row, d_col) in enumerate(COMPASS_OFFSETS):
            r, c = row + d_row, col + d_col
            if not (0 <= r < rows and 0 <= c < cols) or blocked[r][c] or settled[r][c]:
                continue
            reached = travel_end_s(time_s, distances[i], rates[row][col][i], change_times)
            if reached < best[r][c]:
                best[r][c] = reached
                heapq.heappush(queue, (reached, r, c))
    arrival = np.array(best)
    arrival[np.isinf(arrival)] = np.nan
    return arrival
