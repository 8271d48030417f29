"""Heterogeneous landscapes for tests: fuel patchworks, smooth slope and aspect fields, roads with
gaps, nodata holes; and a hypothesis strategy of whole scenarios on them.

Every generator takes a numpy ``Generator`` (seeded by the caller), so that a landscape is a pure
function of its parameters and seed.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from firedevs import units
from firedevs.fire import FuelMoisture
from firedevs.forest.scenario import Ignition, Scenario, WeatherEntry
from firedevs.gis import NO_FUEL, Landscape, SlopeUnits

# Anderson 1982 (FM1-FM13) and Scott and Burgan 2005 (GR, GS, SH, TU, TL, SB) models, from fast grass
# (FM3, ~0.6 m/s under a light wind) to slow litter (TL1, ~0.005 m/s): rates span two orders of
# magnitude, so a fire crossing a patchwork changes speed by as much from cell to cell.
FUEL_CODES = (1, 2, 3, 4, 5, 8, 9, 10, 101, 102, 104, 107, 122, 124, 142, 145, 147, 161, 165, 181, 186, 189,
              201, 204)  # fmt: skip
#: Codes of nonflammable cells: no data, and the nonburnable models NB1 (urban), NB8 (water), NB9 (bare).
BARRIER_CODES = (NO_FUEL, 91, 98, 99)
MOISTURE = FuelMoisture(dead_1h=0.06, dead_10h=0.07, dead_100h=0.08, live_herb=0.9, live_woody=1.2)
#: A typical rate (m/s) of the fuels above: the unit of the generated scenarios' times, so that weather
#: changes and late ignitions fall while the fire is burning.
TYPICAL_RATE_MPS = 0.1


def patchwork(rows: int, cols: int, codes: tuple[int, ...], patches: int, rng: np.random.Generator) -> np.ndarray:
    """Fuel codes (int16) in Voronoi patches: ``patches`` random centres, each with a code drawn from
    ``codes``; a cell takes the code of its nearest centre."""
    centre_rows = rng.uniform(0.0, rows, patches)
    centre_cols = rng.uniform(0.0, cols, patches)
    centre_codes = rng.choice(np.array(codes, dtype=np.int16), patches)
    row, col = np.mgrid[0:rows, 0:cols]
    squared = (row[..., None] - centre_rows) ** 2 + (col[..., None] - centre_cols) ** 2
    return centre_codes[np.argmin(squared, axis=-1)]


def smooth_field(rows: int, cols: int, low: float, high: float, rng: np.random.Generator, waves: int = 3) -> np.ndarray:
    """A smooth random field over [low, high]: a sum of ``waves`` plane sine waves of random
    direction, wavelength (between 4 cells and twice the grid) and phase, rescaled to span the range."""
    row, col = np.mgrid[0:rows, 0:cols].astype(np.float64)
    field = np.zeros((rows, cols))
    for _ in range(waves):
        angle = rng.uniform(0.0, 2.0 * math.pi)
        wavelength = rng.uniform(4.0, 2.0 * max(rows, cols, 2))
        phase = rng.uniform(0.0, 2.0 * math.pi)
        field += np.sin(2.0 * math.pi * (row * math.cos(angle) + col * math.sin(angle)) / wavelength + phase)
    span = field.max() - field.min()
    unit = (field - field.min()) / span if span > 0.0 else np.zeros_like(field)
    return low + (high - low) * unit


def add_road(fuel: np.ndarray, rng: np.random.Generator, gaps: int, gap_width: int = 2) -> list[tuple[int, int]]:
    """Draw a nonflammable road (in place) across the grid from its west edge to its east edge, at a
    random tilt, 4-connected (it steps one row at a time) so that no fire crosses it diagonally; and
    leave ``gaps`` openings of ``gap_width`` cells. Returns the cells left open."""
    rows, cols = fuel.shape
    start, end = rng.uniform(0.0, rows - 1, 2)
    code = np.int16(rng.choice(BARRIER_CODES))
    road: list[tuple[int, int]] = []
    previous = round(start)
    for col in range(cols):
        row = round(start + (end - start) * col / max(cols - 1, 1))
        step = 1 if row >= previous else -1
        # The rows between the previous column's and this one's, in this column: 4-connected.
        road.extend((r, col) for r in range(previous, row + step, step))
        previous = row
    openings: list[tuple[int, int]] = []
    for _ in range(gaps):
        first = int(rng.integers(0, max(len(road) - gap_width, 1)))
        openings.extend(road[first : first + gap_width])
    for cell in road:
        if cell not in openings:
            fuel[cell] = code
    return openings


def add_holes(fuel: np.ndarray, rng: np.random.Generator, count: int, max_radius: float = 2.5) -> None:
    """Punch ``count`` round nodata holes (NO_FUEL) into the fuel layer, in place."""
    rows, cols = fuel.shape
    row, col = np.mgrid[0:rows, 0:cols]
    for _ in range(count):
        centre_row, centre_col = rng.uniform(0.0, rows), rng.uniform(0.0, cols)
        radius = rng.uniform(0.5, max_radius)
        fuel[(row - centre_row) ** 2 + (col - centre_col) ** 2 <= radius**2] = NO_FUEL


def landscape(
    rows: int,
    cols: int,
    cell_size_m: float,
    rng: np.random.Generator,
    *,
    codes: tuple[int, ...] = FUEL_CODES,
    patches: int = 6,
    max_slope_deg: float = 40.0,
    slope_units: SlopeUnits = SlopeUnits.DEGREES,
    road_gaps: int | None = None,
    holes: int = 0,
) -> Landscape:
    """A heterogeneous landscape: a fuel patchwork, a smooth slope field over [0, max_slope_deg]
    (stored in ``slope_units``, as float32 like a GeoTIFF layer), a smoothly varying aspect
    (wrapping round the compass), an optional road with ``road_gaps`` gaps and ``holes`` nodata holes."""
    fuel = patchwork(rows, cols, codes, patches, rng)
    slope_deg = smooth_field(rows, cols, 0.0, max_slope_deg, rng)
    aspect_deg = smooth_field(rows, cols, 0.0, 540.0, rng) % 360.0
    if road_gaps is not None:
        add_road(fuel, rng, road_gaps)
    add_holes(fuel, rng, holes)
    slope = units.slope_degrees_to_percent(slope_deg) if slope_units is SlopeUnits.PERCENT else slope_deg
    return Landscape(
        fuel=fuel.astype(np.int16),
        slope=slope.astype(np.float32),
        aspect_deg=aspect_deg.astype(np.float32),
        slope_units=slope_units,
        cell_size_m=float(cell_size_m),
    )


def weather_entries(*entries: tuple[float, float, float]) -> tuple[WeatherEntry, ...]:
    """A scenario's weather from (time s, wind speed m/s, wind from deg) triples."""
    return tuple(WeatherEntry(*entry) for entry in entries)


def on_landscape(land: Landscape, weather: tuple[WeatherEntry, ...], ignitions: tuple[Ignition, ...],
                 moisture: FuelMoisture = MOISTURE) -> Scenario:  # fmt: skip
    """A scenario on ``land`` (its grid, fuel and terrain) with this weather, these ignitions and ``moisture``."""
    return Scenario(name="oracle-landscape", moisture=moisture, weather=weather, ignitions=ignitions, landscape=land)


def flammable_cells(land: Landscape) -> list[tuple[int, int]]:
    """The (row, col) of every cell that can burn."""
    return [(int(r), int(c)) for r, c in zip(*np.nonzero(~land.nonflammable()), strict=True)]


@st.composite
def heterogeneous_scenarios(draw: st.DrawFn, *, max_side: int, max_weather: int = 4) -> Scenario:
    """A scenario on a generated landscape of at most ``max_side`` x ``max_side`` cells: a fuel
    patchwork, slope (up to steep) and aspect fields, maybe a road with gaps and nodata holes, one
    to three ignitions at different times, and a wind that changes speed and direction mid-fire."""
    rows = draw(st.integers(2, max_side), label="rows")
    cols = draw(st.integers(2, max_side), label="cols")
    cell_size = draw(st.sampled_from((1.0, 5.0, 30.0)), label="cell_size_m")
    seed = draw(st.integers(0, 2**32 - 1), label="landscape seed")
    land = landscape(
        rows, cols, cell_size, np.random.default_rng(seed),
        codes=tuple(draw(st.lists(st.sampled_from(FUEL_CODES), min_size=1, max_size=6, unique=True), label="codes")),
        patches=draw(st.integers(1, 12), label="patches"),
        max_slope_deg=draw(st.sampled_from((0.0, 15.0, 45.0, 70.0)), label="max slope"),
        slope_units=draw(st.sampled_from(SlopeUnits), label="slope units"),
        road_gaps=draw(st.none() | st.integers(0, 2), label="road gaps"),
        holes=draw(st.integers(0, 3), label="holes"),
    )  # fmt: skip
    cells = flammable_cells(land)
    if not cells:  # all barrier: start again from a landscape with no road and no holes
        land = landscape(rows, cols, cell_size, np.random.default_rng(seed))
        cells = flammable_cells(land)
    # Times in units of the time a typical fire takes to cross one cell, up to the time to cross the grid.
    unit_s = cell_size / TYPICAL_RATE_MPS
    span = st.floats(0.0, float(max(rows, cols)))
    sources = draw(st.lists(st.sampled_from(cells), min_size=1, max_size=3, unique=True), label="ignited cells")
    ignitions = [Ignition(row, col, 0.0 if k == 0 else draw(span, label="ignition time") * unit_s)
                 for k, (row, col) in enumerate(sources)]  # fmt: skip
    changes = sorted(draw(st.lists(span.filter(lambda x: x > 0.0), min_size=1, max_size=max_weather - 1, unique=True),
                          label="changes"))
    winds = draw(st.lists(st.tuples(st.floats(0.0, 10.0), st.floats(0.0, 359.9)), min_size=len(changes) + 1,
                          max_size=len(changes) + 1), label="winds (m/s, from deg)")  # fmt: skip
    weather = [WeatherEntry(time * unit_s, speed, direction)
               for time, (speed, direction) in zip([0.0, *changes], winds, strict=True)]  # fmt: skip
    return Scenario(name="oracle-generated", moisture=MOISTURE, weather=tuple(weather), ignitions=tuple(ignitions),
                    landscape=land)  # fmt: skip
