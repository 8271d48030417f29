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

Larger neighbourhoods (16: and the knight's moves; 24: the 5 x 5 square) are described here by
their geometry (`moves`), and each rate the fire package gives is checked against the ellipse
(eq. 1) at the move's bearing computed here, so that a fire package whose rates and moves were in
different orders fails loudly. The move-path rule (a move is open only when no cell whose interior
its segment crosses is nonflammable) is found here by sampling the segment, not by the rational
crossings of `firedevs.gis.move_path_cells`.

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
from firedevs.fire import Neighbourhood, surface_fire_grid
from firedevs.forest.scenario import Scenario
from firedevs.gis import Landscape, SlopeUnits

# (d_row, d_col) toward N, NE, E, SE, S, SW, W, NW, written out here rather than imported, so that a
# wrong order of the fire package's neighbours would show as a mismatch: row 0 is north, col 0 west.
COMPASS_OFFSETS = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))
_SAMPLES_PER_MOVE = 1000  # points along a move's segment; even, so that none falls on a grid vertex


def move_bearing_deg(d_row: int, d_col: int) -> float:
    """Degrees clockwise from north of a move (row 0 north): the argument of north + i east."""
    return math.degrees(math.atan2(d_col, -d_row)) % 360.0


def moves(neighbourhood: Neighbourhood) -> tuple[tuple[int, int], ...]:
    """The neighbourhood's moves in the fire package's order: the compass eight for Moore; for the others
    every cell with max(|d_row|, |d_col|) <= 2 of the kind the neighbourhood adds, by bearing then length."""
    if neighbourhood is Neighbourhood.MOORE_8:
        return COMPASS_OFFSETS
    square = [(r, c) for r in range(-2, 3) for c in range(-2, 3) if (r, c) != (0, 0)]
    if neighbourhood is Neighbourhood.KNIGHT_16:
        square = [(r, c) for r, c in square if max(abs(r), abs(c)) == 1 or abs(r * c) == 2]
    # Bearings of moves on a common ray are equal numbers here (atan2 of proportional arguments is the same
    # correctly rounded angle for these small integers), so sorting keeps a ray's moves together.
    return tuple(sorted(square, key=lambda m: (round(move_bearing_deg(*m), 9), abs(m[0]) + abs(m[1]))))


def crossed_cells(d_row: int, d_col: int) -> tuple[tuple[int, int], ...]:
    """Cells between a move's ends whose interior its centre-to-centre segment passes through, by sampling."""
    cells = set()
    for j in range(_SAMPLES_PER_MOVE):
        t = (j + 0.5) / _SAMPLES_PER_MOVE
        cells.add((math.floor(0.5 + t * d_row), math.floor(0.5 + t * d_col)))
    return tuple(sorted(cells - {(0, 0), (d_row, d_col)}))


def slope_degrees(landscape: Landscape) -> np.ndarray:
    """The landscape's slope layer in degrees, whatever its units."""
    slope = np.asarray(landscape.slope, dtype=np.float64)
    if landscape.slope_units is SlopeUnits.PERCENT:
        return units.slope_percent_to_degrees(slope)
    return slope


def rates_by_weather(scenario: Scenario) -> np.ndarray:
    """Spread rates (m/s) of every cell toward its K neighbours under each weather entry, shape
    (weathers, rows, cols, K): the sender's rate, from its own fuel, slope and aspect (spec eqs. 1-3) and the
    entry's moisture (its own when it carries one, else the scenario's).
    Nonflammable cells get 0 (they never burn, so they never send)."""
    landscape = scenario.cell_landscape()
    burnable = ~landscape.nonflammable()
    fuel = np.asarray(landscape.fuel)[burnable]
    slope = slope_degrees(landscape)[burnable]
    aspect = np.asarray(landscape.aspect_deg, dtype=np.float64)[burnable]
    neighbourhood = scenario.neighbourhood
    bearings = np.array([move_bearing_deg(*m) for m in moves(neighbourhood)])
    rates = np.zeros((len(scenario.weather), landscape.rows, landscape.cols, len(bearings)))
    for k, weather in enumerate(scenario.weather):
        # An entry may carry its own moistures (FARSITE projects' conditioned dead moistures).
        moisture = scenario.moisture if weather.moisture is None else weather.moisture
        fire = surface_fire_grid(fuel, moisture, weather.wind_speed_mps, weather.wind_from_deg,
                                 slope, aspect, scenario.spread_options())  # fmt: skip
        cell_rates = fire.neighbour_rates(neighbourhood)
        if not np.all(np.isfinite(cell_rates) & (cell_rates >= 0.0)):
            raise ValueError(f"weather {k}: the fire package gave rates that are not finite and >= 0")
        # Eq. 1 at this module's bearings: R_max (1 - e) / (1 - e cos theta), e = sqrt(lw^2 - 1) / lw.
        lw = np.maximum(np.asarray(fire.length_to_breadth, dtype=np.float64), 1.0)[..., None]
        e = np.sqrt(lw * lw - 1.0) / lw
        theta = np.radians(bearings - np.asarray(fire.direction_deg, dtype=np.float64)[..., None])
        expected = np.asarray(fire.ros_max_mps, dtype=np.float64)[..., None] * (1.0 - e) / (1.0 - e * np.cos(theta))
        # Both are eq. 1 in float64; they differ by the rounding of the angle (a few ulps of cos).
        if not np.allclose(cell_rates, expected, rtol=1e-9, atol=0.0):
            raise ValueError(f"weather {k}: the fire package's rates are not the ellipse's along {moves(neighbourhood)}")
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
    offsets = moves(scenario.neighbourhood)
    distances = [side * math.sqrt(d_row * d_row + d_col * d_col) for d_row, d_col in offsets]
    paths = [crossed_cells(d_row, d_col) for d_row, d_col in offsets]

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
        for i, (d_row, d_col) in enumerate(offsets):
            r, c = row + d_row, col + d_col
            if not (0 <= r < rows and 0 <= c < cols) or blocked[r][c] or settled[r][c]:
                continue
            if any(blocked[row + p_row][col + p_col] for p_row, p_col in paths[i]):
                continue  # the move-path rule: it would cross a nonflammable cell
            reached = travel_end_s(time_s, distances[i], rates[row][col][i], change_times)
            if reached < best[r][c]:
                best[r][c] = reached
                heapq.heappush(queue, (reached, r, c))
    arrival = np.array(best)
    arrival[np.isinf(arrival)] = np.nan
    return arrival
