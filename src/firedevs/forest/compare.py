"""Hour by hour agreement of a firedevs run with FARSITE's own arrival grid (``*_ArrivalTime.asc``).

For each report time t: the Sorensen index 2 |A & B| / (|A| + |B|) of the cells burned by t in each run
(A ours, B FARSITE's), and over the cells both burned by t the mean signed arrival-time difference (ours
minus FARSITE's, minutes) and the 90th percentile of its absolute value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from firedevs import units
from firedevs.errors import InvalidInputError
from firedevs.gis import AsciiGrid, GeoReference

#: Transforms agreeing to this fraction of a cell are the same grid (ASCII grids print rounded corners).
_GRID_TOLERANCE_CELLS = 1e-6


@dataclass(frozen=True)
class HourAgreement:
    """One report time's agreement: `time_s`; `sorensen` in [0, 1]; `ours_cells`, `theirs_cells` burned;
    `mean_difference_min` (ours - theirs) and `p90_abs_difference_min` over the cells both burned."""

    time_s: float
    sorensen: float
    ours_cells: int
    theirs_cells: int
    mean_difference_min: float
    p90_abs_difference_min: float


def sorensen_index(a: np.ndarray, b: np.ndarray) -> float:
    """2 |a & b| / (|a| + |b|) of two boolean masks; 1 when both are empty."""
    total = int(np.count_nonzero(a)) + int(np.count_nonzero(b))
    return 1.0 if total == 0 else 2.0 * int(np.count_nonzero(a & b)) / total


def _same_grid(ours: GeoReference, shape: tuple[int, int], theirs: AsciiGrid) -> None:
    if theirs.values.shape != shape:
        raise InvalidInputError(f"FARSITE's arrival grid is {theirs.values.shape[0]} x {theirs.values.shape[1]} cells, "
                                f"ours {shape[0]} x {shape[1]}: not the same grid")  # fmt: skip
    cell = abs(ours.transform[0])
    if not np.allclose(ours.transform, theirs.georef.transform, rtol=0.0, atol=_GRID_TOLERANCE_CELLS * cell):
        raise InvalidInputError(f"FARSITE's arrival grid lies at {theirs.georef.transform}, ours at "
                                f"{ours.transform}: not the same grid")  # fmt: skip


def hourly_agreement(
    arrival_s: np.ndarray, georef: GeoReference, farsite: AsciiGrid, times_s: tuple[float, ...]
) -> list[HourAgreement]:
    """The agreement at each of `times_s` of our arrival times (s, NaN unburned) with FARSITE's (minutes)."""
    _same_grid(georef, arrival_s.shape, farsite)
    ours_min = arrival_s / units.S_PER_MIN
    theirs_min = farsite.values
    rows = []
    for time_s in times_s:
        minutes = time_s / units.S_PER_MIN
        ours = ours_min <= minutes  # NaN compares False: unburned
        theirs = theirs_min <= minutes
        both = ours & theirs
        difference = ours_min[both] - theirs_min[both]
        rows.append(HourAgreement(
            time_s=time_s,
            sorensen=sorensen_index(ours, theirs),
            ours_cells=int(np.count_nonzero(ours)),
            theirs_cells=int(np.count_nonzero(theirs)),
            mean_difference_min=float(difference.mean()) if difference.size else float("nan"),
            p90_abs_difference_min=float(np.percentile(np.abs(difference), 90)) if difference.size else float("nan"),
        ))  # fmt: skip
    return rows
