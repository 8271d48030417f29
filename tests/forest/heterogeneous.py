"""Heterogeneous landscapes for the fire model's tests: a bounded hypothesis strategy and a seeded patchwork.

Layers are drawn from a seed with numpy (every draw of hypothesis is bounded, so the strategy
terminates whatever hypothesis' version): fuel patchworks or per-cell fuels, nonflammable cells
(no fuel or codes 91-99), slope in degrees or percent, as integers (as LANDFIRE stores them) or
floats, and aspect fields.
"""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from firedevs.fire import FuelMoisture, surface_fire_grid
from firedevs.forest.scenario import Ignition, Scenario, WeatherEntry
from firedevs.gis import NO_FUEL, Landscape, SlopeUnits

# Fast grass (FM3, GR1) to slow litter (FM8, TL9), and two fuels whose dead moisture of extinction
# is 12 % (FM1, TU4: code 164), which stop spreading when the drawn dead moisture is above it.
FUELS = (1, 2, 3, 8, 10, 101, 122, 164, 165, 189)


def layers(seed: int, rows: int, cols: int, fuels: tuple[int, ...], *, patches: bool, roads: float,
           slope_percent: bool, integer_layers: bool) -> Landscape:  # fmt: skip
    """A landscape of ``fuels`` (blocks of 2 to 4 cells, or one fuel per cell), with a fraction ``roads``
    of nonflammable cells, a smooth slope field (0-45 degrees) and aspect field."""
    rng = np.random.default_rng(seed)
    if patches:
        block = int(rng.integers(2, 5))
        coarse = rng.integers(0, len(fuels), size=(rows // block + 1, cols // block + 1))
        choice = np.kron(coarse, np.ones((block, block), dtype=np.int64))[:rows, :cols]
    else:
        choice = rng.integers(0, len(fuels), size=(rows, cols))
    fuel = np.array(fuels, dtype=np.int16)[choice]
    barrier = rng.random((rows, cols)) < roads
    fuel[barrier] = np.where(rng.random((rows, cols)) < 0.5, NO_FUEL, 91 + rng.integers(0, 9, (rows, cols)))[barrier]
    # Smooth fields: cumulative sums of noise, rescaled to the wanted ranges.
    ramp = np.cumsum(np.cumsum(rng.normal(size=(rows, cols)), axis=0), axis=1)
    ramp = (ramp - ramp.min()) / (np.ptp(ramp) or 1.0)
    slope_deg = 45.0 * ramp
    aspect = np.mod(360.0 * ramp + rng.normal(0.0, 30.0, size=(rows, cols)), 360.0)
    slope = 100.0 * np.tan(np.radians(slope_deg)) if slope_percent else slope_deg
    if integer_layers:
        slope, aspect = np.round(slope).astype(np.int16), np.round(aspect).astype(np.int16) % 360
    return Landscape(fuel=fuel, slope=slope, aspect_deg=aspect, cell_size_m=1.0,
                     slope_units=SlopeUnits.PERCENT if slope_percent else SlopeUnits.DEGREES)  # fmt: skip


def crossing_time_s(landscape: Landscape, moisture: FuelMoisture, cell_size_m: float) -> float:
    """Time for the slowest spreading fuel of the landscape to cross one cell with no wind (1 s if none spreads)."""
    fuel = np.unique(landscape.fuel[~landscape.nonflammable()])
    if fuel.size == 0:
        return 1.0
    ros = surface_fire_grid(fuel, moisture, 0.0, 0.0, 0.0, 0.0).ros_max_mps
    ros = ros[ros > 0.0]
    return float(cell_size_m / ros.min()) if ros.size else 1.0


@st.composite
def heterogeneous_scenarios(draw: st.DrawFn, max_side: int = 9) -> Scenario:
    """A small scenario on a heterogeneous landscape, with weather changes and ignitions mid-fire."""
    rows = draw(st.integers(1, max_side), label="rows")
    cols = draw(st.integers(1, max_side), label="cols")
    cell_size = draw(st.floats(0.5, 30.0), label="cell_size_m")
    fuels = tuple(draw(st.lists(st.sampled_from(FUELS), min_size=1, max_size=4, unique=True), label="fuels"))
    base = layers(
        draw(st.integers(0, 2**32 - 1), label="seed"), rows, cols, fuels,
        patches=draw(st.booleans(), label="patches"), roads=draw(st.sampled_from([0.0, 0.1, 0.3]), label="roads"),
        slope_percent=draw(st.booleans(), label="percent"), integer_layers=draw(st.booleans(), label="integers"),
    )  # fmt: skip
    landscape = Landscape(fuel=base.fuel, slope=base.slope, aspect_deg=base.aspect_deg, cell_size_m=cell_size,
                          slope_units=base.slope_units)  # fmt: skip
    dead_1h = draw(st.floats(0.03, 0.14), label="dead_1h")
    moisture = FuelMoisture(dead_1h, dead_1h + 0.01, dead_1h + 0.02, 0.7, 1.0)
    span = crossing_time_s(landscape, moisture, cell_size) * max(rows, cols)

    weather_times = [0.0]
    for _ in range(draw(st.integers(0, 3), label="weather changes")):
        weather_times.append(weather_times[-1] + span * draw(st.floats(0.01, 0.5)))
    weather = tuple(WeatherEntry(t, draw(st.floats(0.0, 8.0)), float(draw(st.integers(0, 359)))) for t in weather_times)

    flammable = [(int(r), int(c)) for r, c in zip(*np.nonzero(~landscape.nonflammable()), strict=True)]
    if not flammable:
        landscape.fuel[0, 0] = fuels[0]
        flammable = [(0, 0)]
    ignitions = [
        Ignition(*draw(st.sampled_from(flammable)), span * 0.3 * draw(st.floats(0.0, 1.0)))
        for _ in range(draw(st.integers(1, 3), label="ignitions"))
    ]
    if len(weather) > 1 and draw(st.booleans(), label="at a weather change"):
        ignitions.append(Ignition(*draw(st.sampled_from(flammable)), weather[-1].time_s))
    until = draw(st.one_of(st.none(), st.floats(0.2, 1.5).map(lambda f: span * f)), label="until_s")
    horizon = span if until is None else until
    report_times = sorted({horizon * draw(st.floats(0.0, 1.0)) for _ in range(draw(st.integers(0, 3)))})
    return Scenario(
        name="heterogeneous",
        landscape=landscape,
        moisture=moisture,
        weather=weather,
        ignitions=tuple(ignitions),
        until_s=until,
        report_times_s=tuple(report_times),
        length_to_breadth=draw(st.one_of(st.none(), st.floats(1.0, 4.0)), label="length_to_breadth"),
    )


def patchwork_scenario(seed: int, rows: int, cols: int, weather: tuple[WeatherEntry, ...],
                       ignitions: tuple[Ignition, ...], **fields: object) -> Scenario:  # fmt: skip
    """A seeded patchwork of every fuel of `FUELS`, integer slope and aspect, 10 % nonflammable cells."""
    landscape = layers(seed, rows, cols, FUELS, patches=True, roads=0.1, slope_percent=False, integer_layers=True)
    for ignition in ignitions:
        if landscape.nonflammable()[ignition.row, ignition.col]:
            landscape.fuel[ignition.row, ignition.col] = 2
    return Scenario(name="patchwork", landscape=landscape, moisture=FuelMoisture(0.06, 0.07, 0.08, 0.9, 1.2),
                    weather=weather, ignitions=ignitions, **fields)  # fmt: skip
