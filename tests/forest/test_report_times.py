"""A cell whose arrival time equals a report time (or until_s) is burning on that report's map."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pytest

from firedevs.devs import time_until
from firedevs.fire import FuelMoisture
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain, WeatherEntry
from firedevs.gis import Landscape, SlopeUnits


def _scenario(**run: float | tuple[float, ...]) -> Scenario:
    return Scenario(
        name="report-at-arrival", grid=Grid(4, 4, 1.0), fuel_model=1,
        moisture=FuelMoisture(0.03, 0.04, 0.05, 0.7, 1.0), terrain=Terrain(0.0, 0.0),
        weather=(WeatherEntry(0.0, 1.0, 0.0), WeatherEntry(7.3, 2.5, 75.0)),
        ignitions=(Ignition(2, 2, 0.0), Ignition(0, 3, 0.7)), **run,
    )  # fmt: skip


@pytest.mark.parametrize("form", [Form.COUPLED, Form.ATOMIC], ids=lambda form: form.value)
def test_maps_and_until_are_exact_at_arrival_times(form: Form) -> None:
    # Every model lands its events on the times its messages carry (devs.time_until), so a report
    # time equal to an arrival time sees that cell burning, in both forms.
    arrivals = simulate(_scenario(), Form.ATOMIC).arrival_time_s
    for t in sorted(set(arrivals[~np.isnan(arrivals)].tolist()) - {0.0}):
        result = simulate(_scenario(report_times_s=(t,)), form)
        np.testing.assert_array_equal(result.snapshots[t] >= 2, result.arrival_time_s <= t, err_msg=f"t = {t!r}")
        stopped = simulate(_scenario(until_s=t), form)
        np.testing.assert_array_equal(~np.isnan(stopped.arrival_time_s), arrivals <= t, err_msg=f"until_s = {t!r}")


@pytest.mark.parametrize("form", [Form.COUPLED, Form.ATOMIC], ids=lambda form: form.value)
def test_a_cell_with_no_neighbour_turns_to_ash(form: Form) -> None:
    scenario = Scenario(
        name="single", grid=Grid(1, 1, 1.0), fuel_model=1, moisture=FuelMoisture(0.03, 0.04, 0.05, 0.7, 1.0),
        terrain=Terrain(0.0, 0.0), weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(0, 0, 2.0),),
        report_times_s=(1.0, 3.0),
    )  # fmt: skip
    result = simulate(scenario, form)
    assert result.arrival_time_s[0, 0] == 2.0
    assert result.snapshots[1.0][0, 0] == 0 and result.snapshots[3.0][0, 0] == 7  # unburned, then ash


def test_a_weather_change_exactly_when_a_message_leaves() -> None:
    # The weather reaches the cell space through the Rothermel model, a zero-delay step at the
    # very time the front's message is due: both forms must still agree.
    first = simulate(_scenario(), Form.ATOMIC).arrival_time_s
    departure = float(np.nanmin(first[first > 0.7]))
    changed = dataclasses.replace(
        _scenario(), weather=(WeatherEntry(0.0, 1.0, 0.0), WeatherEntry(departure, 3.0, 200.0))
    )
    atomic = simulate(changed, Form.ATOMIC).arrival_time_s
    coupled = simulate(changed, Form.COUPLED).arrival_time_s
    np.testing.assert_array_equal(np.isnan(atomic), np.isnan(coupled))
    np.testing.assert_allclose(atomic, coupled, rtol=1e-12, atol=0)  # same operations: equal but for order


# Two scenarios shrunk from fuzzed ones where the two forms' maps disagreed at an arrival time.
_PREVIOUS_ENTRY_S, _LATE_ENTRY_S = 37.58365992214872, 119.90356542308415
_LATE_WEATHER_ARRIVAL = 120.59091778659469
#: The arrival no float time advance reaches from the arrival before (the report before it).
_UNREACHABLE_ARRIVAL, _ARRIVAL_BEFORE = 168.9041792914896, 40.27353850511368


def _late_weather(**run: float | tuple[float, ...]) -> Scenario:
    """2 x 2: a weather entry at a time that no float time advance from the previous entry reaches
    (``time_until`` lands one ulp late); cell (1, 0) is reached at ``_LATE_WEATHER_ARRIVAL`` after it."""
    land = Landscape(
        fuel=np.full((2, 2), 3, np.int16), slope_units=SlopeUnits.DEGREES, cell_size_m=5.0,
        slope=np.array([[37.40351486206055, 40.94585418701172], [36.174076080322266, 38.546043395996094]], np.float32),
        aspect_deg=np.array([[104.3472900390625, 92.62213897705078], [274.90484619140625, 182.95852661132812]],
                            np.float32),
    )  # fmt: skip
    d1 = 0.10812612728029133
    return Scenario(
        name="late-weather", landscape=land, moisture=FuelMoisture(d1, d1 + 0.01, d1 + 0.02, 0.7, 1.0),
        length_to_breadth=3.305237055366307,
        weather=(WeatherEntry(0.0, 0.0, 226.22461669942504),
                 WeatherEntry(_PREVIOUS_ENTRY_S, 6.997973530795207, 164.96483316783335),
                 WeatherEntry(_LATE_ENTRY_S, 0.0, 86.32453585273764,
                              FuelMoisture(0.12141181314515052, 0.13141181314515052, 0.14141181314515053, 0.7, 1.0))),
        ignitions=(Ignition(0, 1, _PREVIOUS_ENTRY_S),), **run,
    )  # fmt: skip


def _unreachable_message(**run: float | tuple[float, ...]) -> Scenario:
    """3 x 4: no float time advance from the atomic model's last event reaches the message due at
    ``_UNREACHABLE_ARRIVAL`` (cell (2, 0) is reached then); every scenario time is reached exactly."""
    land = Landscape(
        fuel=np.array([[164, -1, 3, 3], [101, 164, 91, -1], [3, 101, 91, 8]], np.int16),
        slope=np.array([[84.36009949159694, 59.22906883890033, 40.54663107988179, 56.214972167942825],
                        [99.48717821155493, 69.15422772524411, 47.03773633702084, 14.770215509001314],
                        [99.99999999999999, 89.17623657656227, 76.40697739122749, 35.048463940587794]]),
        aspect_deg=np.array([[288.058034505601, 249.69642524569684, 157.53435187502393, 205.9203293397272],
                             [6.315079480196914, 275.7364192499324, 189.89456843686384, 49.11657169975845],
                             [353.81535838592447, 323.5439391728508, 264.1245946273016, 111.99200206233678]]),
        cell_size_m=1.0, slope_units=SlopeUnits.PERCENT,
    )  # fmt: skip
    d1 = 0.12406065021070474
    wet = 0.08723380832997418
    return Scenario(
        name="unreachable-message", landscape=land, moisture=FuelMoisture(d1, d1 + 0.01, d1 + 0.02, 0.7, 1.0),
        weather=(WeatherEntry(0.0, 0.0, 87.41888114027694, FuelMoisture(wet, wet + 0.01, wet + 0.02, 0.7, 1.0)),
                 WeatherEntry(7.332231492586198, 0.0, 154.8125911989158)),
        ignitions=(Ignition(2, 1, 0.0), Ignition(0, 3, 0.0)), **run,
    )  # fmt: skip


def test_the_shrunk_cases_have_times_no_time_advance_reaches() -> None:
    # The premise of the cases below: if time_until landed on these times, they would test nothing.
    assert _PREVIOUS_ENTRY_S + time_until(_PREVIOUS_ENTRY_S, _LATE_ENTRY_S) != _LATE_ENTRY_S
    assert _ARRIVAL_BEFORE + time_until(_ARRIVAL_BEFORE, _UNREACHABLE_ARRIVAL) != _UNREACHABLE_ARRIVAL


@pytest.mark.parametrize(
    "case, at", [(_late_weather, _LATE_WEATHER_ARRIVAL), (_unreachable_message, _UNREACHABLE_ARRIVAL)],
    ids=["late-weather", "unreachable-message"],
)
def test_a_map_and_until_at_an_arrival_no_time_advance_reaches(case: Callable[..., Scenario], at: float) -> None:
    """Catches an event run one unit in the last place after its time: the GIS model landing late on
    a weather entry and the models taking the entry's time for the simulator's (then every later
    event, coupled, and the atomic model's next one, came an ulp late), or a model landing late on
    a message time it cannot reach in one time advance. A map or ``until_s`` at the arrival time
    then showed the cell unburned (and the atomic map counted the message as sent: sub-phase 6 of
    its sender against the coupled form's 5). The oracle: the arrival times of a run without report
    or end, every cell with one at or before ``at`` burning or Ash."""
    arrival = simulate(case(), Form.ATOMIC).arrival_time_s
    assert at in arrival and (case is _late_weather or _ARRIVAL_BEFORE in arrival)
    # A report at every arrival time: each stops the run there, which sets the clocks the models
    # schedule from (the unreachable message is so from the atomic model's clock at the report before).
    reports = tuple(sorted(set(arrival[~np.isnan(arrival)].tolist())))
    maps = {}
    for form in Form:
        result = simulate(case(report_times_s=reports), form)
        for t in reports:
            np.testing.assert_array_equal(result.snapshots[t] >= 2, arrival <= t, err_msg=f"{form.value} at {t!r}")
        maps[form] = result.snapshots
        stopped = simulate(case(until_s=at), form)
        np.testing.assert_array_equal(~np.isnan(stopped.arrival_time_s), arrival <= at, err_msg=form.value)
    for t in reports:
        # Sub-phases too: the atomic map counted the late message as sent, the coupled one did not.
        np.testing.assert_array_equal(maps[Form.ATOMIC][t], maps[Form.COUPLED][t], err_msg=f"at {t!r}")
