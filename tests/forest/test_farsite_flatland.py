"""firedevs against FARSITE on its own flatland runs (`../shared/data/farsite-flatland`), every parameter
from the projects' files: the figures of the README's table, checked hour by hour with two-sided bounds.

The lower bounds are the goal (Sorensen >= 0.95 every hour on every run). The upper bounds say the
comparison is not trivially perfect: an 8-neighbour grid cannot draw FARSITE's smooth ellipse, and a
Sorensen above 0.995 or a mean difference of exactly 0 would mean we compared FARSITE with itself (a
wrong path, a copied grid). The mean difference (ours - FARSITE's) lies within 10 minutes every hour.
With the moistures held at the inputs file's values the fire is too fast and the later hours fall below
0.95 on the turning winds: the conditioning is what brings them there.
"""

from __future__ import annotations

import pytest

from benchmarks import farsite_flatland
from firedevs.fire import DeadMoistureModel

FLATLAND = farsite_flatland.shared_data() / "farsite-flatland"
pytestmark = pytest.mark.skipif(not FLATLAND.is_dir(), reason=f"no farsite-flatland under {FLATLAND.parent} "
                                "(set FIREDEVS_SHARED_DATA to the shared data)")  # fmt: skip


@pytest.fixture(scope="module")
def conditioned() -> list[farsite_flatland.RunComparison]:
    return farsite_flatland.compare_all(FLATLAND, DeadMoistureModel.FARSITE_NELSON_2000)


def test_sorensen_at_least_095_every_hour_on_all_four_runs(conditioned: list[farsite_flatland.RunComparison]) -> None:
    assert len(conditioned) == 4
    for run in conditioned:
        assert [hour.time_s for hour in run.hours] == [3600.0 * h for h in range(1, 7)]
        for hour in run.hours:
            assert 0.95 <= hour.sorensen <= 0.995, (run.label, hour)
            assert -10.0 <= hour.mean_difference_min <= 10.0 and hour.mean_difference_min != 0.0, (run.label, hour)
            assert 3.0 <= hour.p90_abs_difference_min <= 30.0, (run.label, hour)  # minutes: a few cells' time


def test_held_moistures_fall_short_of_the_goal() -> None:
    """The same runs without conditioning: the fire runs ahead (mean difference < 0 in every hour after
    the first) and the turning winds' last hour falls below 0.95. Catches a conditioning option that
    changes nothing."""
    held = farsite_flatland.compare_all(FLATLAND, DeadMoistureModel.NONE)
    assert all(hour.mean_difference_min < 0.0 for run in held for hour in run.hours)
    assert min(run.hours[-1].sorensen for run in held) < 0.95
