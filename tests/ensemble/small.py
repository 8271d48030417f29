"""A small scenario whose runs take milliseconds, with every kind of drawn input."""

from __future__ import annotations

import numpy as np

from firedevs.ensemble import EnsemblePlan, run_one
from firedevs.fire import FuelMoisture
from firedevs.forest.scenario import (
    Distribution,
    EnsembleInputs,
    Grid,
    IgnitionArea,
    Ignition,
    InputSpread,
    RandomIgnition,
    Scenario,
    Terrain,
    WeatherEntry,
)

SMALL = Scenario(
    name="small-ensemble",
    grid=Grid(12, 12, 1.0),
    fuel_model=1,
    moisture=FuelMoisture(0.05, 0.06, 0.07, 0.7, 1.0),
    terrain=Terrain(5.0, 0.0),
    weather=(WeatherEntry(0.0, 1.0, 0.0), WeatherEntry(20.0, 1.5, 45.0)),
    ignitions=(Ignition(6, 6, 0.0),),
    until_s=40.0,
    ensemble=EnsembleInputs(
        wind_speed_mps=InputSpread(Distribution.NORMAL, 0.5),
        wind_from_deg=InputSpread(Distribution.UNIFORM, 30.0),
        dead_moisture=InputSpread(Distribution.NORMAL, 0.01),
        ignition=RandomIgnition(IgnitionArea.RECTANGLE, rectangle=(3, 8, 3, 8), count=2),
    ),
)


def plan(runs: int = 20, batch_size: int = 3, seed: int = 7) -> EnsemblePlan:
    return EnsemblePlan(runs, seed, SMALL.until_s, batch_size)


def runs_one_by_one(ensemble: EnsemblePlan) -> tuple[list, np.ndarray]:
    """The oracle: each run simulated on its own, without Dask; their records and stacked arrival times."""
    pairs = [run_one(SMALL, ensemble, run) for run in range(ensemble.runs)]
    return [record for record, _ in pairs], np.stack([arrival for _, arrival in pairs])
