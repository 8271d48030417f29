"""Checks of the fire model's forms against the oracle (`tests/forest/oracle.py`), shared by the test modules
that run a scenario and compare its arrival times with the oracle's."""

from __future__ import annotations

import numpy as np

from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Scenario
from tests.forest.oracle import arrival_times, rates_by_weather

# Each arrival is a sum of delays along a path, with the distance left at each weather change
# (d - R (t_change - t_ref)) in between. The oracle adds the same real numbers in another order and,
# where two paths tie to within rounding, may keep the other one: a few ulps per step, so at most
# ~1e-14 relative over the ~100-step paths here (measured on the uniform cases: 0). A distance left
# that is tiny when a message has nearly arrived is divided by the new rate, which can magnify its
# rounding by the ratio of the rates (at most ~1e3 here): still below 1e-11. 1e-9 leaves two
# orders of magnitude over that and is far below a real error (one delay too many or too few on a
# path of n cells is ~1/n relative; a restarted distance at a weather change, ~1/n or more).
RTOL = 1e-9


def assert_matches_oracle(scenario: Scenario, form: Form) -> np.ndarray:
    """Run ``scenario`` in ``form``; its arrival times must be the oracle's. Returns them."""
    arrival = simulate(scenario, form).arrival_time_s
    expected = arrival_times(scenario)
    reached, expected_reached = ~np.isnan(arrival), ~np.isnan(expected)
    differ = np.count_nonzero(reached != expected_reached)
    assert differ == 0, f"{differ} cells burn in one and not the other (model {reached.sum()}, oracle " \
                        f"{expected_reached.sum()})"  # fmt: skip
    wrong = ~np.isclose(arrival, expected, rtol=RTOL, atol=0.0) & expected_reached
    worst = np.nanmax(np.abs(arrival - expected) / np.where(expected > 0, expected, 1.0), initial=0.0)
    assert not wrong.any(), f"{wrong.sum()} of {expected_reached.sum()} cells differ (largest relative {worst:.3g})"
    return arrival


def assert_changes_mid_fire(arrival: np.ndarray, scenario: Scenario) -> None:
    """Every weather change comes while the fire burns: some cells lit before it, some after."""
    for weather in scenario.weather[1:]:
        assert np.nanmin(arrival) < weather.time_s < np.nanmax(arrival), f"no fire across the change at {weather}"


def assert_heterogeneous(scenario: Scenario) -> None:
    """The landscape's cells do not all spread alike (else a uniform model could pass the test)."""
    rates = rates_by_weather(scenario)[0]
    burnable = ~scenario.cell_landscape().nonflammable()
    assert len(np.unique(rates[burnable], axis=0)) > 1
