"""Ensembles on a real LocalCluster of 2 worker processes on loopback: the same result as the runs done one
by one, whatever the workers and batch size, through a killed worker and an interruption."""

from __future__ import annotations

import os
import signal
import warnings
from pathlib import Path

import numpy as np
import pytest
import rasterio
from dask.distributed import LocalCluster

from firedevs.ensemble import (
    BatchResult,
    Checkpoint,
    EnsembleError,
    EnsembleResult,
    PartialSums,
    checkpoint_dir,
    compute_ensemble,
    run_batch,
    run_ensemble,
)
from firedevs.ensemble.engine import manifest
from firedevs.ensemble.outputs import BURN_PROBABILITY_FILE, MEAN_ARRIVAL_FILE, PERCENTILES, RUNS_FILE, percentile_file
from firedevs.ensemble.sums import BINS_PER_OCTAVE
from tests.ensemble.small import SMALL, plan, runs_one_by_one


@pytest.fixture(scope="module")
def cluster():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as local:  # fmt: skip
        yield local


@pytest.fixture(scope="module")
def oracle():
    return runs_one_by_one(plan())


def _compute(tmp_path: Path, ensemble, scheduler: str | None, workers: int = 2, on_batch=None) -> EnsembleResult:
    checkpoint = Checkpoint(tmp_path / "checkpoint", manifest(SMALL, ensemble))
    return compute_ensemble(SMALL, ensemble, checkpoint, scheduler=scheduler, workers=workers,
                            progress_stream=None, on_batch=on_batch)  # fmt: skip


def _assert_same_sums(a: PartialSums, b: PartialSums) -> None:
    assert a.runs == b.runs
    assert a.bins == b.bins
    for name in ("burned", "arrival_sum", "arrival_min_s", "arrival_max_s", "histogram_keys", "histogram_counts"):
        left, right = getattr(a, name), getattr(b, name)
        assert left.dtype == right.dtype and left.shape == right.shape, name
        np.testing.assert_array_equal(left, right, err_msg=name)


def test_twenty_runs_on_the_cluster_equal_the_runs_done_one_by_one(tmp_path, cluster, oracle) -> None:
    records, arrivals = oracle
    result = _compute(tmp_path, plan(), cluster.scheduler_address)
    assert result.records == tuple(records)
    # Agreement with the same reduction done without Dask, as one batch of all the runs.
    _assert_same_sums(result.sums, run_batch(SMALL, plan(batch_size=20), 0).sums)
    # Truth from the stack of arrival times by numpy: catches a lost, doubled or misplaced run.
    burned = ~np.isnan(arrivals)
    np.testing.assert_array_equal(result.sums.burned, burned.sum(axis=0))
    np.testing.assert_array_equal(result.sums.burn_probability(), burned.mean(axis=0))
    assert 0 < result.sums.burned.sum() < burned.size  # the spread of inputs gives a spread of fires
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # cells no run burned: NaN, as expected
        mean = np.nanmean(arrivals, axis=0)
        exact_percentiles = {p: np.nanpercentile(arrivals, p, axis=0, method="inverted_cdf") for p in PERCENTILES}
    # Each arrival is rounded to 1 us before it is summed, so the mean is within 0.5 us of numpy's.
    np.testing.assert_allclose(result.sums.mean_arrival_s(), mean, rtol=0, atol=5e-7, equal_nan=True)
    edges = plan().edges()
    bin_ratio = 2 ** (1 / BINS_PER_OCTAVE)
    for percentile in PERCENTILES:
        exact = exact_percentiles[percentile]
        read = result.sums.arrival_percentile_s(percentile / 100, edges)
        assert np.array_equal(np.isnan(read), np.isnan(exact))
        # In the same bin as the exact nearest-rank value, read at the bin's geometric middle: within half
        # a bin's ratio; below 1 s (the first bin, [0, 1)) within 1 s.
        both = ~np.isnan(exact)
        big = both & (exact >= 1.0)
        assert np.all(read[big] / exact[big] <= np.sqrt(bin_ratio) * (1 + 1e-12))
        assert np.all(read[big] / exact[big] >= 1 / np.sqrt(bin_ratio) * (1 - 1e-12))
        assert np.all(np.abs(read[both & ~big] - exact[both & ~big]) < 1.0)


def test_the_result_depends_neither_on_the_workers_nor_on_the_batch_size(tmp_path, cluster) -> None:
    reference = _compute(tmp_path / "a", plan(batch_size=3), cluster.scheduler_address)
    for batch_size, scheduler, workers in ((1, cluster.scheduler_address, 2), (7, None, 1)):
        other = _compute(tmp_path / f"b{batch_size}", plan(batch_size=batch_size), scheduler, workers)
        _assert_same_sums(other.sums, reference.sums)
        assert other.records == reference.records


def test_killing_a_worker_mid_ensemble_loses_no_run_and_changes_no_result(tmp_path, oracle) -> None:
    killed = []

    def kill_one_worker(batch: BatchResult, client) -> None:
        if not killed:
            pids = client.run(os.getpid)
            victim = sorted(pids.values())[0]
            os.kill(victim, signal.SIGKILL)
            killed.append(victim)

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as local:  # fmt: skip
        result = _compute(tmp_path, plan(batch_size=2), local.scheduler_address, on_batch=kill_one_worker)
    assert killed
    records, arrivals = oracle
    assert result.records == tuple(records)
    np.testing.assert_array_equal(result.sums.burned, (~np.isnan(arrivals)).sum(axis=0))
    _assert_same_sums(result.sums, run_batch(SMALL, plan(batch_size=20), 0).sums)


def _read_outputs(out_dir: Path) -> dict[str, object]:
    files = {}
    for name in (BURN_PROBABILITY_FILE, MEAN_ARRIVAL_FILE, *map(percentile_file, PERCENTILES)):
        with rasterio.open(out_dir / name) as raster:
            files[name] = (raster.read(1), raster.transform, raster.tags())
    files[RUNS_FILE] = (out_dir / RUNS_FILE).read_bytes()
    return files


class _Interrupt(Exception):
    pass


def test_a_resumed_ensemble_equals_an_uninterrupted_one_bit_for_bit(tmp_path, cluster) -> None:
    ensemble = plan(batch_size=2)
    whole = tmp_path / "whole"
    run_ensemble(SMALL, ensemble, whole, scheduler=cluster.scheduler_address, progress_stream=None)
    assert not checkpoint_dir(whole).exists()
    stopped = tmp_path / "stopped"
    stored = []

    def interrupt_after_three(batch: BatchResult, client) -> None:
        stored.append(batch.batch)
        if len(stored) == 3:
            raise _Interrupt  # as a Ctrl-C would, between two stored batches

    with pytest.raises(_Interrupt):
        run_ensemble(SMALL, ensemble, stopped, scheduler=cluster.scheduler_address, progress_stream=None,
                     on_batch=interrupt_after_three)  # fmt: skip
    assert not stopped.exists()  # no final output from an unfinished ensemble
    assert len(list(checkpoint_dir(stopped).glob("batch-*.npz"))) == 3
    # Other arguments than the stored ones: refused, not mixed.
    with pytest.raises(EnsembleError, match="other arguments: runs 20"):
        run_ensemble(SMALL, plan(runs=21, batch_size=2), stopped, scheduler=cluster.scheduler_address,
                     progress_stream=None)  # fmt: skip
    resumed = run_ensemble(SMALL, ensemble, stopped, scheduler=cluster.scheduler_address, progress_stream=None)
    assert resumed.computed_batches == ensemble.batch_count - 3
    assert not checkpoint_dir(stopped).exists()
    first, second = _read_outputs(whole), _read_outputs(stopped)
    assert first.keys() == second.keys()
    for name, value in first.items():
        if name == RUNS_FILE:
            assert value == second[name]
        else:
            np.testing.assert_array_equal(value[0], second[name][0], err_msg=name)
            assert value[1:] == second[name][1:]
    # Run again once finished: nothing left to compute.
    assert run_ensemble(SMALL, ensemble, stopped, scheduler=cluster.scheduler_address, progress_stream=None) is None


def test_a_killed_scheduler_keeps_the_finished_batches_for_a_resume(tmp_path, cluster, oracle) -> None:
    local = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                         dashboard_address="127.0.0.1:0")  # fmt: skip
    ensemble = plan(batch_size=2)
    out_dir = tmp_path / "out"

    def kill_the_scheduler(batch: BatchResult, client) -> None:
        local.close()

    try:
        with pytest.raises(EnsembleError, match="the Dask cluster failed .* run the same command again to resume"):
            run_ensemble(SMALL, ensemble, out_dir, scheduler=local.scheduler_address, progress_stream=None,
                         on_batch=kill_the_scheduler)  # fmt: skip
    finally:
        local.close()
    kept = len(list(checkpoint_dir(out_dir).glob("batch-*.npz")))
    assert 1 <= kept < ensemble.batch_count and not out_dir.exists()
    resumed = run_ensemble(SMALL, ensemble, out_dir, scheduler=cluster.scheduler_address, progress_stream=None)
    assert resumed.computed_batches == ensemble.batch_count - kept
    assert resumed.records == tuple(oracle[0])
    _assert_same_sums(resumed.sums, run_batch(SMALL, plan(batch_size=20), 0).sums)
