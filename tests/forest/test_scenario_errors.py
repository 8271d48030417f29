"""Scenario values that loaded before but made a run fail late, nameless, or do nothing: each is now a
`ScenarioError` naming the key, at load time (before any array is allocated or any file written)."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import pytest

from firedevs.cli import main
from firedevs.errors import ScenarioError
from firedevs.forest.scenario import BUILTIN_SCENARIOS, Grid, Ignition, WeatherEntry, scenario_from_dict, scenario_to_toml

PAPER = BUILTIN_SCENARIOS["paper-60"]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        # Was a run ending in "the weather at 0 s ... gives no finite spread" (lw^2 overflowed in eq. 2).
        ({"length_to_breadth": 1e300}, r"\[run\] length_to_breadth: must be at most 1000"),
        # Was a run with every area 0 ha and perimeters shapely could not simplify.
        ({"grid": Grid(60, 60, 1e-300)}, r"\[grid\] cell_size_m: must be at least 0.001 m"),
        # Was a run that failed writing arrival_time.asc, after the simulation.
        ({"ignitions": (Ignition(30, 30, 1e300),)}, r"\[\[ignition\]\] 1: time_s: must be < 1e\+10"),
        ({"until_s": 1e300}, r"\[run\] until_s: must be < 1e\+10"),
        ({"weather": (WeatherEntry(0.0, 1.0, 0.0), WeatherEntry(1e11, 1.0, 0.0))}, r"\[\[weather\]\] 2: time_s: must be < 1e\+10"),
        ({"report_times_s": (1e12,)}, r"\[run\] report_times_s 1: must be < 1e\+10"),
    ],
)  # fmt: skip
def test_refused_with_the_key(change: dict, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        dataclasses.replace(PAPER, **change)


@pytest.mark.parametrize("change", [{"length_to_breadth": 1000.0}, {"grid": Grid(60, 60, 1e-3)}, {"until_s": 9.9e9}])
def test_the_bounds_themselves_are_accepted(change: dict) -> None:
    # The checks above fail for being beyond the bounds, not for being near them.
    assert scenario_from_dict(tomllib.loads(scenario_to_toml(dataclasses.replace(PAPER, **change)))) is not None


def test_run_warns_of_an_ignition_after_the_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Was silent: a run that burned nothing.  Allowed (a scenario may be cut short by until_s), but said.
    path = tmp_path / "late.toml"
    path.write_text(scenario_to_toml(dataclasses.replace(PAPER, until_s=100.0, report_times_s=(),
                                                         ignitions=(Ignition(30, 30, 0.0), Ignition(5, 5, 200.0)))))  # fmt: skip
    assert main(["run", str(path), "--quiet", "--out", str(tmp_path / "out")]) == 0
    error = capsys.readouterr().err
    assert "firedevs: warning: [[ignition]] 2 at 200 s is after the end of the run (100 s): it is never lit" in error
    assert "[[ignition]] 1" not in error


def test_more_report_times_than_maps_worth_writing_are_refused() -> None:
    times = tuple(float(t) for t in range(1, 10_002))
    with pytest.raises(ScenarioError, match=r"\[run\] report_times_s: at most 10,000 report times"):
        dataclasses.replace(PAPER, report_times_s=times)
    assert len(dataclasses.replace(PAPER, report_times_s=times[:10_000]).report_times_s) == 10_000
