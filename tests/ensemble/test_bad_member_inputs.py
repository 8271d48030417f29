"""Ensemble inputs that pass the scenario's own checks but would make a run's scenario fail on a Dask
worker (a drawn wind speed beyond the bound), a damaged checkpoint and an absurd --runs: each an
`EnsembleError` naming the input, before the cluster starts."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from firedevs.ensemble import EnsembleError, EnsemblePlan, run_ensemble
from firedevs.ensemble.draws import check_members, draw_inputs, member_scenario
from firedevs.ensemble.engine import Checkpoint, manifest
from firedevs.errors import ScenarioError
from firedevs.forest.scenario import Distribution, EnsembleInputs, InputSpread
from tests.ensemble.small import SMALL


def _with_wind_spread(distribution: Distribution, spread: float):
    return dataclasses.replace(SMALL, ensemble=EnsembleInputs(wind_speed_mps=InputSpread(distribution, spread)))


def test_a_wind_spread_that_draws_past_the_bound_is_refused_before_the_cluster(tmp_path: Path) -> None:
    # Was a ScenarioError raised inside a Dask task ("[[weather]] 1: wind_speed_mps: must be < 150"),
    # with Dask's traceback on stderr.
    scenario = _with_wind_spread(Distribution.NORMAL, 1000.0)
    plan = EnsemblePlan(4, 0, scenario.until_s, 2)
    with pytest.raises(EnsembleError, match=r"\[ensemble\] wind_speed_mps spread: run \d draws .* not below 150 m/s"):
        run_ensemble(scenario, plan, tmp_path / "out", workers=1)
    assert list(tmp_path.iterdir()) == []  # no checkpoint, no output


def test_the_check_draws_what_the_runs_draw() -> None:
    # The check's own draw of the speed offset must be the run's, or it would pass a run that then fails:
    # the oracle is the scenario check itself, on every member scenario of the runs.
    scenario = _with_wind_spread(Distribution.NORMAL, 100.0)
    refused = []
    for run in range(40):
        try:
            member_scenario(scenario, draw_inputs(scenario, 3, run), scenario.until_s)
        except ScenarioError:
            refused.append(run)
    assert refused, "a spread of 100 m/s should take some of 40 runs past 150 m/s"
    with pytest.raises(EnsembleError, match=rf"run {refused[0]} draws"):
        check_members(scenario, 3, 40)
    check_members(scenario, 3, refused[0])  # the runs before it pass


def test_a_bounded_uniform_spread_is_accepted_without_drawing() -> None:
    check_members(_with_wind_spread(Distribution.UNIFORM, 100.0), 0, 10**6)


def test_too_many_runs_are_refused() -> None:
    # Was a hang: a list of 1.25e10 batches built before anything ran.
    with pytest.raises(EnsembleError, match=r"--runs: must be at most 1,000,000, got 100,000,000,000"):
        EnsemblePlan(10**11, 0, None, 8)


def test_a_damaged_checkpoint_manifest_is_named(tmp_path: Path) -> None:
    (tmp_path / "manifest.json").write_text('{"runs": ')
    with pytest.raises(EnsembleError, match=r"manifest.json: cannot read the checkpoint's manifest"):
        Checkpoint(tmp_path, manifest(SMALL, EnsemblePlan(2, 0, SMALL.until_s, 1)))


def test_a_damaged_stored_batch_is_named(tmp_path: Path) -> None:
    checkpoint = Checkpoint(tmp_path, manifest(SMALL, EnsemblePlan(2, 0, SMALL.until_s, 1)))
    (tmp_path / "batch-000000.npz").write_bytes(np.zeros(10, dtype=np.uint8).tobytes())
    with pytest.raises(EnsembleError, match=r"batch-000000.npz: cannot read this stored batch .* delete it"):
        checkpoint.read(0)
