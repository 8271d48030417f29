"""firedevs against FARSITE on its own flatland runs (`../shared/data/farsite-flatland`), every parameter
from the projects' files: the figures of the README's table, checked hour by hour with two-sided bounds
(tests/forest/flatland.py says why each is where it is).

With the moistures held at the inputs file's values the fire is too fast and the later hours fall below
0.95 on the turning winds: the conditioning is what brings them there.
"""

from __future__ import annotations

import pytest

from benchmarks import farsite_flatland
from firedevs.fire import DeadMoistureModel
from tests.forest.flatland import FLATLAND, assert_meets_the_goal, needs_flatland

pytestmark = needs_flatland


@pytest.fixture(scope="module")
def conditioned() -> list[farsite_flatland.RunComparison]:
    return farsite_flatland.compare_all(FLATLAND, DeadMoistureModel.FARSITE_NELSON_2000)


def test_sorensen_at_least_095_every_hour_on_all_four_runs(conditioned: list[farsite_flatland.RunComparison]) -> None:
    assert_meets_the_goal(conditioned)


def test_held_moistures_fall_short_of_the_goal() -> None:
    """The same runs without conditioning: the fire runs ahead (mean difference < 0 in every hour after
    the first) and the turning winds' last hour falls below 0.95. Catches a conditioning option that
    changes nothing."""
    held = farsite_flatland.compare_all(FLATLAND, DeadMoistureModel.NONE)
    assert all(hour.mean_difference_min < 0.0 for run in held for hour in run.hours)
    assert min(run.hours[-1].sorensen for run in held) < 0.95
