"""The inputs of each run of an ensemble, drawn from the scenario's [ensemble] distributions.

Run i draws from its own generator, `numpy.random.default_rng(run_seed(seed, i))`, the seed derived from
(seed, i) by `numpy.random.SeedSequence`, so run i draws the same inputs whoever computes it and in
whatever order; `runs.csv` records each run's seed.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from firedevs.ensemble.sums import EnsembleError
from firedevs.fire import FuelMoisture
from firedevs.fire.moisture import MAX_MOISTURE
from firedevs.forest.scenario import (
    DEFAULT_ENSEMBLE,
    MAX_WIND_MPS,
    Distribution,
    EnsembleInputs,
    Ignition,
    InputSpread,
    Scenario,
)

_FULL_TURN_DEG = 360.0


def run_seed(seed: int, run: int) -> int:
    """The 64-bit seed of run `run` of the ensemble seeded `seed` (both >= 0)."""
    low, high = np.random.SeedSequence([seed, run]).generate_state(2, np.uint32).tolist()
    return low | high << 32


@dataclass(frozen=True)
class RunInputs:
    """What run `run` drew: offsets (0.0 where the input has no spread) and its ignition cells (None: the
    scenario's own ignitions)."""

    run: int
    seed: int
    wind_speed_offset_mps: float
    wind_from_offset_deg: float
    dead_moisture_offset: float
    ignition_cells: tuple[tuple[int, int], ...] | None


def ensemble_inputs(scenario: Scenario) -> EnsembleInputs:
    """The scenario's [ensemble], else the documented default spread of wind speed and direction."""
    return DEFAULT_ENSEMBLE if scenario.ensemble is None else scenario.ensemble


def _offset(generator: np.random.Generator, spread: InputSpread | None) -> float:
    if spread is None:
        return 0.0
    if spread.distribution is Distribution.NORMAL:
        return float(generator.normal(0.0, spread.spread))
    return float(generator.uniform(-spread.spread, spread.spread))


def draw_inputs(scenario: Scenario, seed: int, run: int) -> RunInputs:
    """The inputs of run `run`: drawn in a fixed order (wind speed, wind direction, moisture, ignitions);
    the wind speed first, so that `check_members` can draw it alone."""
    inputs = ensemble_inputs(scenario)
    seed_of_run = run_seed(seed, run)
    generator = np.random.default_rng(seed_of_run)
    speed = _offset(generator, inputs.wind_speed_mps)
    direction = _offset(generator, inputs.wind_from_deg)
    moisture = _offset(generator, inputs.dead_moisture)
    cells = None
    ignition = inputs.ignition
    if ignition is not None:
        chosen = generator.choice(ignition.cells.shape[0], size=ignition.count, replace=False, p=ignition.weights)
        cells = tuple(sorted((int(r), int(c)) for r, c in ignition.cells[chosen]))
    return RunInputs(run, seed_of_run, speed, direction, moisture, cells)


def member_scenario(scenario: Scenario, inputs: RunInputs, until_s: float | None) -> Scenario:
    """The scenario of one run: its drawn inputs applied, stopping at `until_s` (None: the end of the fire),
    with no report-time maps (an ensemble keeps arrival times only)."""
    offset = inputs.dead_moisture_offset
    weather = tuple(
        replace(entry, wind_speed_mps=max(0.0, entry.wind_speed_mps + inputs.wind_speed_offset_mps),
                wind_from_deg=(entry.wind_from_deg + inputs.wind_from_offset_deg) % _FULL_TURN_DEG,
                moisture=None if entry.moisture is None else _dead_moisture_shifted(entry.moisture, offset))
        for entry in scenario.weather
    )  # fmt: skip
    moisture = _dead_moisture_shifted(scenario.moisture, offset)
    ignitions = scenario.ignitions
    if inputs.ignition_cells is not None:
        ignitions = tuple(Ignition(row, col, 0.0) for row, col in inputs.ignition_cells)
    return replace(scenario, weather=weather, moisture=moisture, ignitions=ignitions, until_s=until_s,
                   report_times_s=(), ensemble=None)  # fmt: skip


def _dead_moisture_shifted(moisture: FuelMoisture, offset: float) -> FuelMoisture:
    """`moisture` with `offset` (a fraction) added to its dead classes, kept within [0, MAX_MOISTURE]."""
    if offset == 0.0:
        return moisture

    def dead(value: float) -> float:
        return min(MAX_MOISTURE, max(0.0, value + offset))

    return FuelMoisture(dead(moisture.dead_1h), dead(moisture.dead_10h), dead(moisture.dead_100h),
                        moisture.live_herb, moisture.live_woody)  # fmt: skip


def check_members(scenario: Scenario, seed: int, runs: int) -> None:
    """Raise an `EnsembleError` if a run's scenario would be refused: a drawn wind speed offset that takes a
    weather entry to `MAX_WIND_MPS` or beyond.  Checked before the cluster starts, so that no run fails on a
    worker."""
    spread = ensemble_inputs(scenario).wind_speed_mps
    if spread is None:
        return
    fastest = max(entry.wind_speed_mps for entry in scenario.weather)
    if spread.distribution is Distribution.UNIFORM and fastest + spread.spread < MAX_WIND_MPS:
        return  # every uniform offset is below the spread
    for run in range(runs):
        offset = _offset(np.random.default_rng(run_seed(seed, run)), spread)
        if fastest + offset >= MAX_WIND_MPS:
            raise EnsembleError(f"[ensemble] wind_speed_mps spread: run {run} draws {offset:+.4g} m/s, which takes "
                                f"the weather's {fastest:g} m/s wind to {fastest + offset:.4g} m/s, not below "
                                f"{MAX_WIND_MPS:g} m/s; give a smaller spread")  # fmt: skip
