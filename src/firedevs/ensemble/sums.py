"""Partial sums of an ensemble's runs: exact under merging in any order, so that the result depends neither
on the number of workers nor on the batch size, bit for bit.

Counts are integers; arrival times are summed as integers of `SUM_QUANTUM_S` (each run's arrival time
rounded to 1 microsecond), and the per-cell minimum and maximum are exact; percentiles come from a fixed
histogram of arrival times (`arrival_bin_edges`), sparse, also of integer counts.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from firedevs.errors import FiredevsError

#: The resolution of the arrival-time sums (s): each arrival time is rounded to it before it is summed.
SUM_QUANTUM_S = 1e-6
#: Histogram bins per doubling of time: bins 2^(1/8) = 9 % wide, so a percentile read at a bin's
#: geometric middle is within 4.5 % of the exact nearest-rank percentile.
BINS_PER_OCTAVE = 8
#: The histogram's reach when a run has no end time (until the fire ends): 2^24 s, 194 days.
UNBOUNDED_OCTAVES = 24
_INT64_MAX = np.iinfo(np.int64).max
_UINT32_MAX = np.iinfo(np.uint32).max


class EnsembleError(FiredevsError):
    """An ensemble cannot be run or resumed: its arguments, its cluster, or its stored batches."""


def arrival_bin_edges(horizon_s: float | None) -> np.ndarray:
    """Edges (s) of the arrival-time histogram: [0, 1) then bins of ratio 2^(1/BINS_PER_OCTAVE) up to past
    `horizon_s` (the runs' end time; None: 2^UNBOUNDED_OCTAVES s)."""
    if horizon_s is None:
        steps = UNBOUNDED_OCTAVES * BINS_PER_OCTAVE
    else:
        # The last edge strictly above the horizon, so that an arrival at the horizon has its bin.
        steps = max(0, math.floor(BINS_PER_OCTAVE * math.log2(max(horizon_s, 1.0)))) + 1
    return np.concatenate(([0.0], np.exp2(np.arange(steps + 1) / BINS_PER_OCTAVE)))


@dataclass(frozen=True)
class PartialSums:
    """The reduction of `runs` runs on a (rows, cols) grid, over `bins` histogram bins.  Cells never burned
    have min +inf and max -inf.  The histogram is sparse: `histogram_keys` (int64, sorted, unique) are
    cell * bins + bin, for the cells in row-major order, with `histogram_counts` (uint32) runs each; so
    it holds at most one entry per (cell, bin) that some run arrived in, not bins x cells."""

    runs: int
    bins: int
    burned: np.ndarray  # uint32: runs that burned the cell
    arrival_sum: np.ndarray  # int64: sum of arrival times, in SUM_QUANTUM_S
    arrival_min_s: np.ndarray  # float64
    arrival_max_s: np.ndarray  # float64
    histogram_keys: np.ndarray
    histogram_counts: np.ndarray

    @classmethod
    def of_runs(cls, arrivals: Iterable[np.ndarray], shape: tuple[int, int], edges: np.ndarray) -> PartialSums:
        """The runs' arrival times (each (rows, cols), NaN: never ignited), reduced one at a time."""
        bins = edges.size - 1
        runs = 0
        burned_count = np.zeros(shape, np.uint32)
        total = np.zeros(shape, np.int64)
        low, high = np.full(shape, np.inf), np.full(shape, -np.inf)
        keys = []
        for arrival in arrivals:
            if arrival.shape != shape:
                raise EnsembleError(f"a run's arrival times have shape {arrival.shape}, not the grid's {shape}")
            burned = ~np.isnan(arrival)
            times = arrival[burned]
            if times.size and (times.min() < 0.0 or times.max() >= edges[-1]):
                raise EnsembleError(f"arrival times from {times.min():g} to {times.max():g} s fall outside the "
                                    f"histogram's [0, {edges[-1]:g}) s; give --until")  # fmt: skip
            runs += 1
            burned_count += burned
            total[burned] += np.rint(times / SUM_QUANTUM_S).astype(np.int64)
            np.minimum(low, arrival, out=low, where=burned)
            np.maximum(high, arrival, out=high, where=burned)
            cells = np.flatnonzero(burned)
            keys.append(cells * bins + (np.searchsorted(edges, times, side="right") - 1))
        all_keys = np.concatenate(keys) if keys else np.zeros(0, np.int64)
        unique, counts = np.unique(all_keys, return_counts=True)
        return cls(runs, bins, burned_count, total, low, high, unique.astype(np.int64), counts.astype(np.uint32))

    def merge(self, other: PartialSums) -> PartialSums:
        """The partial sums of both sets of runs (exact: integer sums, min and max)."""
        return merge_all([self, other])

    def burn_probability(self) -> np.ndarray:
        """Fraction of the runs that burned each cell (float64)."""
        return self.burned / self.runs

    def mean_arrival_s(self) -> np.ndarray:
        """Mean arrival time (s) over the runs that burned the cell; NaN where none did."""
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = self.arrival_sum / self.burned * SUM_QUANTUM_S
        return np.where(self.burned > 0, mean, np.nan)

    def arrival_percentile_s(self, fraction: float, edges: np.ndarray) -> np.ndarray:
        """The nearest-rank percentile `fraction` (0.1 for the 10th) of the arrival time over the runs that
        burned the cell, read at its histogram bin's geometric middle (the first bin's: 0.5 s) and clipped
        to the cell's exact min and max; NaN where no run burned it."""
        if not 0.0 < fraction <= 1.0:
            raise EnsembleError(f"percentile fraction: must be in (0, 1], got {fraction:g}")
        if edges.size - 1 != self.bins:
            raise EnsembleError(f"{edges.size - 1} bins given for partial sums of {self.bins}")
        cells, bins = np.divmod(self.histogram_keys, self.bins)
        # The keys are sorted by cell, then bin: counts accumulate along each cell's bins in time order.
        cumulative = np.cumsum(self.histogram_counts, dtype=np.int64)
        starts = np.flatnonzero(np.concatenate(([True], cells[1:] != cells[:-1])))
        before = np.repeat(cumulative[starts] - self.histogram_counts[starts], np.diff(np.append(starts, cells.size)))
        # Nearest rank: the smallest value with at least ceil(fraction * n) of the n values at or below it.
        flat_burned = self.burned.ravel().astype(np.float64)
        rank = np.maximum(1, np.ceil(fraction * flat_burned)).astype(np.int64)
        reached = np.flatnonzero(cumulative - before >= rank[cells])
        first_cells, first = np.unique(cells[reached], return_index=True)
        middles = np.concatenate(([0.5], np.sqrt(edges[1:-1] * edges[2:])))
        value = np.full(self.burned.size, np.nan)
        value[first_cells] = middles[bins[reached[first]]]
        value = value.reshape(self.burned.shape)
        return np.where(self.burned > 0, np.clip(value, self.arrival_min_s, self.arrival_max_s), np.nan)


def merge_all(parts: Sequence[PartialSums]) -> PartialSums:
    """The partial sums of all the parts' runs, at once (exact: integer sums, min and max, in any order)."""
    if not parts:
        raise EnsembleError("no partial sums to merge")
    first = parts[0]
    for part in parts[1:]:
        if (part.bins, part.burned.shape) != (first.bins, first.burned.shape):
            raise EnsembleError(f"partial sums of {first.bins} and {part.bins} bins on grids {first.burned.shape} "
                                f"and {part.burned.shape} do not merge")  # fmt: skip
    runs = sum(part.runs for part in parts)
    if runs > _UINT32_MAX:
        raise EnsembleError(f"at most {_UINT32_MAX} runs can be counted")
    burned = first.burned.copy()
    total = first.arrival_sum.copy()
    low, high = first.arrival_min_s.copy(), first.arrival_max_s.copy()
    for part in parts[1:]:
        if np.any(total > _INT64_MAX - part.arrival_sum):
            raise EnsembleError("the sum of arrival times overflows 64-bit integers of microseconds; use fewer "
                                "runs or a shorter --until")  # fmt: skip
        burned += part.burned
        total += part.arrival_sum
        np.minimum(low, part.arrival_min_s, out=low)
        np.maximum(high, part.arrival_max_s, out=high)
    keys, inverse = np.unique(np.concatenate([part.histogram_keys for part in parts]), return_inverse=True)
    # Float weights are exact here: every count is below 2^32, far under float64's 2^53 of integers.
    counts = np.bincount(inverse, weights=np.concatenate([part.histogram_counts for part in parts]),
                         minlength=keys.size)  # fmt: skip
    return PartialSums(runs, first.bins, burned, total, low, high, keys.astype(np.int64), counts.astype(np.uint32))
