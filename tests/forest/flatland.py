"""FARSITE's own flatland runs (reference data, `farsite-flatland`) and the goal firedevs must meet on them,
shared by the test of the 8-neighbourhood and those of the larger neighbourhoods.

The lower bounds are the goal (Sorensen >= 0.95 every hour on every run). The upper bounds say the comparison
is not trivially perfect: a grid cannot draw FARSITE's smooth ellipse, and a Sorensen above 0.995 or a mean
difference of exactly 0 would mean we compared FARSITE with itself (a wrong path, a copied grid). The mean
difference (ours - FARSITE's) lies within 10 minutes every hour, the 90th percentile of the absolute difference
between 3 and 30 minutes (a few cells' time: measured 6 to 27 with 8 neighbours, 6 to 11 with 16 and 24).
"""

from __future__ import annotations

import pytest

from benchmarks import farsite_flatland
from tests.gis.rasters import NO_SHARED_DATA, find_shared_data

FLATLAND = find_shared_data("farsite-flatland")
needs_flatland = pytest.mark.skipif(FLATLAND is None, reason=f"reference data farsite-flatland {NO_SHARED_DATA}")


def assert_meets_the_goal(runs: list[farsite_flatland.RunComparison]) -> None:
    """All four runs, six hours each, every hour within the bounds above."""
    assert len(runs) == 4
    for run in runs:
        assert [hour.time_s for hour in run.hours] == [3600.0 * h for h in range(1, 7)]
        for hour in run.hours:
            assert 0.95 <= hour.sorensen <= 0.995, (run.label, hour)
            assert -10.0 <= hour.mean_difference_min <= 10.0 and hour.mean_difference_min != 0.0, (run.label, hour)
            assert 3.0 <= hour.p90_abs_difference_min <= 30.0, (run.label, hour)  # minutes: a few cells' time
