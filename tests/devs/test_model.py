"""Time advances that land on absolute times: ``time_until`` and ``step_toward``."""

from __future__ import annotations

import math
import random

from firedevs.devs import INFINITY, Atomic, OutPort, Simulator, step_toward, time_until

#: From the GIS model's previous event (a weather entry) to the next entry of a fuzzed scenario:
#: ``now`` has a bit half a unit in the last place of ``target`` and ``target - now`` is in
#: ``target``'s binade, so every ``now + sigma`` is a rounding tie and lands on an even last bit.
UNREACHABLE_NOW, UNREACHABLE_TARGET = 37.58365992214872, 119.90356542308415


def test_some_times_no_time_advance_reaches() -> None:
    # The premise of step_toward (if time_until landed here, the tests below would prove nothing).
    sigma = time_until(UNREACHABLE_NOW, UNREACHABLE_TARGET)
    assert UNREACHABLE_NOW + sigma == math.nextafter(UNREACHABLE_TARGET, INFINITY)
    assert UNREACHABLE_NOW + math.nextafter(sigma, -INFINITY) < UNREACHABLE_TARGET


def test_step_toward_lands_in_two_steps_where_time_until_cannot() -> None:
    first = step_toward(UNREACHABLE_NOW, UNREACHABLE_TARGET)
    middle = UNREACHABLE_NOW + first
    assert middle == math.nextafter(UNREACHABLE_TARGET, -INFINITY)  # the silent step: one ulp before
    assert middle + step_toward(middle, UNREACHABLE_TARGET) == UNREACHABLE_TARGET


def test_step_toward_is_time_until_where_that_lands_and_two_steps_elsewhere() -> None:
    # Oracle: the target is met by repeated addition, as the simulator adds. Catches a step_toward
    # that lands late (time_until alone), stops short for ever, or overshoots.
    rng = random.Random(20261215)
    two_step = 0
    for _ in range(20_000):
        # The target as a product (a sum now + x is reached by x).
        now = rng.uniform(0.0, 1000.0) * rng.choice([1e-3, 1.0, 1e3])
        target = now * rng.uniform(1.0, rng.choice([1.0 + 1e-9, 2.0, 4.0, 1e3]))
        sigma = step_toward(now, target)
        if now + time_until(now, target) == target:
            assert sigma == time_until(now, target)
            continue
        two_step += 1
        middle = now + sigma
        assert middle == math.nextafter(target, -INFINITY)
        assert middle + step_toward(middle, target) == target
    assert two_step > 100  # the two-step case is common (about 1% of these pairs): the loop tests it
    assert step_toward(1.0, INFINITY) == INFINITY


class _Alarm(Atomic):
    """Sends ``at`` once, at that time, stepping with ``step_toward`` (state: the simulator's clock)."""

    alarm = OutPort(float)

    def __init__(self, at: float, start: float) -> None:
        super().__init__("alarm", start)
        self.at = at

    def ta(self, s: float) -> float:
        return step_toward(s, self.at) if s < self.at else INFINITY

    def output(self, s: float) -> dict:
        return {_Alarm.alarm: (self.at,)} if s + self.ta(s) == self.at else {}

    def delta_int(self, s: float) -> float:
        return s + self.ta(s)


def test_a_model_stepping_toward_its_time_outputs_at_that_very_time() -> None:
    simulator = Simulator(_Alarm(UNREACHABLE_TARGET, UNREACHABLE_NOW), start_time=UNREACHABLE_NOW)
    simulator.run()
    assert [(event.time, event.value) for event in simulator.outputs] == [(UNREACHABLE_TARGET, UNREACHABLE_TARGET)]
