"""Partial sums of an ensemble's runs: exact under merging in any order, so that the result depends neither
on the number of workers nor on the batch size, bit for bit.

Counts are integers; arrival times are summed as integers of `SUM_QUANTUM_S` (each run's arrival time
rounded to 1 microsecond), and the per-cell minimum and maximum are exact; percentiles come from a fixed
histogram of arrival times (`arrival_bin_edges`), also integer counts.
"""

from __future__ import annotations

import math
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
    """The reduction of `runs` runs on a (rows, cols) grid; `histogram` is (bins, rows, cols).  Cells never
    burned have min +inf and max -inf."""

    runs: int
    burned: np.ndarray  # uint32: runs that burned the cell
    arrival_sum: np.ndarray  # int64: sum of arrival times, in SUM_QUANTUM_S
    arrival_min_s: np.ndarray  # float64
    arrival_max_s: np.ndarray  # float64
    histogram: np.ndarray  # uint32

    @classmethod
    def empty(cls, shape: tuple[int, int], bins: int) -> PartialSums:
        return cls(0, np.zeros(shape, np.uint32), np.zeros(shape, np.int64), np.full(shape, np.inf),
                   np.full(shape, -np.inf), np.zeros((bins, *shape), np.uint32))  # fmt: skip

    @classmethod
    def of_run(cls, arrival_time_s: np.ndarray, edges: np.ndarray) -> PartialSums:
        """One run's arrival times (NaN: never ignited) as partial sums."""
        burned = ~np.isnan(arrival_time_s)
        times = arrival_time_s[burned]
        if times.size and (times.min() < 0.0 or times.max() >= edges[-1]):
            raise EnsembleError(f"arrival times from {times.min():g} to {times.max():g} s fall outside the "
                                f"histogram's [0, {edges[-1]:g}) s; give --until")  # fmt: skip
        total = np.zeros(arrival_time_s.shape, np.int64)
        total[burned] = np.rint(times / SUM_QUANTUM_S).astype(np.int64)
        histogram = np.zeros((edges.size - 1, *arrival_time_s.shape), np.uint32)
        bins = np.searchsorted(edges, times, side="right") - 1
        rows, cols = np.nonzero(burned)
        histogram[bins, rows, cols] = 1
        return cls(1, burned.astype(np.uint32), total, np.where(burned, arrival_time_s, np.inf),
                   np.where(burned, arrival_time_s, -np.inf), histogram)  # fmt: skip

    def merge(self, other: PartialSums) -> PartialSums:
        """The partial sums of both sets of runs (exact: integer sums, min and max)."""
        if self.histogram.shape != other.histogram.shape:
            raise EnsembleError(f"partial sums of shapes {self.histogram.shape} and {other.histogram.shape} "
                                "do not merge")  # fmt: skip
        if self.runs + other.runs > _UINT32_MAX:
            raise EnsembleError(f"at most {_UINT32_MAX} runs can be counted")
        if np.any(self.arrival_sum > _INT64_MAX - other.arrival_sum):
            raise EnsembleError("the sum of arrival times overflows 64-bit integers of microseconds; use fewer runs "
                                "or a shorter --until")  # fmt: skip
        return PartialSums(
            self.runs + other.runs,
            self.burned + other.burned,
            self.arrival_sum + other.arrival_sum,
            np.minimum(self.arrival_min_s, other.arrival_min_s),
            np.maximum(self.arrival_max_s, other.arrival_max_s),
            self.histogram + other.histogram,
        )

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
        # Nearest rank: the smallest value with at least ceil(fraction * n) of the n values at or below it.
        rank = np.maximum(1, np.ceil(fraction * self.burned.astype(np.float64))).astype(np.int64)
        cumulative = np.cumsum(self.histogram, axis=0, dtype=np.int64)
        bins = np.argmax(cumulative >= rank[None, :, :], axis=0)
        middles = np.concatenate(([0.5], np.sqrt(edges[1:-1] * edges[2:])))
        value = np.clip(middles[bins], self.arrival_min_s, self.arrival_max_s)
        return np.where(self.burned > 0, value, np.nan)
