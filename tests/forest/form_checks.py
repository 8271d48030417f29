"""The two forms of the fire model (coupled ForestCells, the ForestCellSpace atomic) checked against each other,
shared by the test modules that run one scenario in both forms."""

from __future__ import annotations

import numpy as np
import pytest

from firedevs.forest.result import FireResult

# Both forms evaluate t_ref + distance / rate with the same float64 operations (spread.py and
# _front.py); arrival times can differ only where the simulator's clock (sums of time advances)
# and the cells' own times are added in a different order, a few ulps. 1e-9 relative is the
# issue's criterion and leaves ~7 orders of magnitude of margin over that rounding.
RTOL = 1e-9


def assert_same_fire(coupled: FireResult, atomic: FireResult) -> None:
    """Same cells ignited, same arrival times to RTOL, same maps at the report times, same end."""
    a, b = coupled.arrival_time_s, atomic.arrival_time_s
    np.testing.assert_array_equal(np.isnan(a), np.isnan(b), err_msg="cells ignited differ")
    burnt = ~np.isnan(a)
    np.testing.assert_allclose(a[burnt], b[burnt], rtol=RTOL, atol=0)
    assert coupled.ignited_cells == atomic.ignited_cells
    assert coupled.snapshots.keys() == atomic.snapshots.keys()
    for time_s, phases in coupled.snapshots.items():
        np.testing.assert_array_equal(phases, atomic.snapshots[time_s], err_msg=f"map at {time_s} s")
    assert coupled.end_time_s == pytest.approx(atomic.end_time_s, rel=RTOL, abs=0.0)
