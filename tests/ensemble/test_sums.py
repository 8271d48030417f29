"""Partial sums merge to the same bits in any order and grouping, and their statistics match numpy's."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from firedevs.ensemble import EnsembleError, PartialSums, arrival_bin_edges


def _arrivals(seed: int, runs: int) -> np.ndarray:
    generator = np.random.default_rng(seed)
    times = generator.uniform(0.0, 900.0, (runs, 5, 6)) ** generator.uniform(0.5, 1.0)
    return np.where(generator.random((runs, 5, 6)) < 0.6, times, np.nan)


def _reduce(runs: list[np.ndarray], edges: np.ndarray) -> PartialSums:
    """One run at a time, merged: the other way of grouping than of_runs over all of them."""
    total = PartialSums.of_runs(runs[:1], runs[0].shape, edges)
    for arrival in runs[1:]:
        total = total.merge(PartialSums.of_runs([arrival], arrival.shape, edges))
    return total


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_any_order_and_grouping_gives_the_same_bits(seed) -> None:
    # Catches float sums of arrival times, whose rounding depends on the order of additions.
    arrivals = list(_arrivals(seed, 40))
    edges = arrival_bin_edges(1000.0)
    reference = _reduce(arrivals, edges)
    generator = np.random.default_rng(seed + 100)
    order = generator.permutation(40)
    cuts = np.sort(generator.choice(np.arange(1, 40), 5, replace=False))
    groups = [PartialSums.of_runs([arrivals[k] for k in part], (5, 6), edges) for part in np.split(order, cuts)]
    merged = groups[-1]
    for group in reversed(groups[:-1]):
        merged = group.merge(merged)
    for name in ("burned", "arrival_sum", "arrival_min_s", "arrival_max_s", "histogram_keys", "histogram_counts"):
        np.testing.assert_array_equal(getattr(merged, name), getattr(reference, name), err_msg=name)
    assert merged.runs == 40


def test_statistics_match_numpy_within_their_documented_resolution() -> None:
    stack = _arrivals(7, 60)
    edges = arrival_bin_edges(None)
    sums = _reduce(list(stack), edges)
    np.testing.assert_array_equal(sums.burn_probability(), (~np.isnan(stack)).mean(axis=0))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(stack, axis=0)
        median = np.nanpercentile(stack, 50, axis=0, method="inverted_cdf")
    # Arrival times are summed in whole microseconds: the mean is within 0.5 us.
    np.testing.assert_allclose(sums.mean_arrival_s(), mean, rtol=0, atol=5e-7, equal_nan=True)
    # Half a bin of 2^(1/8) either way, or 1 s in the first bin [0, 1).
    read = sums.arrival_percentile_s(0.5, edges)
    big = median >= 1.0
    np.testing.assert_allclose(read[big], median[big], rtol=2 ** (1 / 16) - 1)
    np.testing.assert_allclose(read[~big & ~np.isnan(median)], median[~big & ~np.isnan(median)], atol=1.0)


def test_a_constant_cell_reads_its_exact_value() -> None:
    # The min/max clip: an ignition cell, at 0 s in every run, reads 0, not its bin's middle 0.5 s.
    edges = arrival_bin_edges(100.0)
    arrival = np.array([[0.0, 37.25]])
    sums = _reduce([arrival, arrival, arrival], edges)
    np.testing.assert_array_equal(sums.arrival_percentile_s(0.9, edges), arrival)


def test_arrival_beyond_the_histogram_is_refused() -> None:
    edges = arrival_bin_edges(10.0)
    assert edges[-1] > 10.0 and edges[-2] <= 10.0
    PartialSums.of_runs([np.array([[10.0]])], (1, 1), edges)  # at the horizon: in the last bin
    with pytest.raises(EnsembleError, match="outside the histogram"):
        PartialSums.of_runs([np.array([[edges[-1]]])], (1, 1), edges)
