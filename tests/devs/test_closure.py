"""Closure under coupling: the closed atomic model behaves as the coupled model.

Hand-worked cases and regressions; the random models are in test_closure_properties.py.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import pytest

from firedevs.devs import INFINITY, Atomic, Coupled, Inputs, Model, OutPort, Semantics, Simulator, TraceKind, TraceRecorder
from firedevs.devs.closure import ClosedModel, close
from firedevs.devs.devstone import DevstoneVariant, expected_counts, run_devstone
from firedevs.errors import ModelError, SimulationError
from tests.devs.models import Generator, Recorder


class Timer(Atomic):
    """Fires once after ``delay`` and outputs its name."""

    __slots__ = ("delay",)

    def __init__(self, name: str, delay: float) -> None:
        super().__init__(name, True)
        self.delay = delay
        self.add_out_port("out")

    def ta(self, s: bool) -> float:
        return self.delay if s else INFINITY

    def delta_int(self, s: bool) -> bool:
        return False

    def output(self, s: bool) -> dict:
        return {self._out_ports[0]: [self.name]}


def test_timers_fire_at_their_own_times_when_closed() -> None:
    # xDEVS/Java's coupled-model wrapper fires these at 1 and 4; the closure must say 1 and 3.
    top = Coupled("timers")
    top.add_out_port("out")
    for name, delay in (("t1", 1.0), ("t3", 3.0)):
        timer = top.add_component(Timer(name, delay))
        top.connect(timer, "out", top, "out")
    sim = Simulator(close(top))
    sim.run()
    assert [(event.time, event.value) for event in sim.outputs] == [(1.0, "t1"), (3.0, "t3")]


@pytest.mark.parametrize("variant", list(DevstoneVariant))
@pytest.mark.parametrize(("width", "depth"), [(1, 1), (3, 3), (5, 4), (8, 8)])
def test_devstone_closed_counts(variant: DevstoneVariant, width: int, depth: int) -> None:
    expected = expected_counts(variant, width, depth)
    result = run_devstone(variant, width, depth, wrap=close)
    assert (result.internal_transitions, result.external_transitions, result.events) == (
        expected.internal_transitions,
        expected.external_transitions,
        expected.events,
    )


def test_closed_model_coupled_with_other_atomics_traces_like_the_hierarchy() -> None:
    def build_system(closed: bool) -> Coupled:
        inner = Coupled("inner")
        inner.add_in_port("in")
        inner.add_out_port("out")
        relay = inner.add_component(Recorder("relay", delay=0.5))
        inner.connect(inner, "in", relay, "in")
        inner.connect(relay, "out", inner, "out")
        top = Coupled("top")
        gen = top.add_component(Generator("gen", period=1.0, count=3))
        middle = top.add_component(close(inner) if closed else inner)
        sink = top.add_component(Recorder("sink"))
        top.connect(gen, "out", middle, "in")
        top.connect(middle, "out", sink, "in")
        return top

    logs = []
    for closed in (False, True):
        top = build_system(closed)
        recorder = TraceRecorder()
        Simulator(top, tracer=recorder).run()
        sink = top.component("sink")
        assert isinstance(sink, Recorder)
        logs.append(sink.log)
        outputs = [r for r in recorder.records if r.model == "top.gen"]
        assert [r.time for r in outputs] == [1.0, 1.0, 2.0, 2.0, 3.0, 3.0]
    assert logs[0] == logs[1] == [(1.5, [0]), (1.0, [1]), (1.0, [2])]


def test_closing_an_atomic_returns_it() -> None:
    gen = Generator("gen")
    assert close(gen) is gen


def test_closing_something_else_is_refused() -> None:
    with pytest.raises(ModelError, match="not a DEVS model"):
        close("a coupled model")  # type: ignore[arg-type]


# -- empty bags ---------------------------------------------------------------------------------------
class Talker(Atomic):
    """Fires at 1, 2, 3, ... (``count`` times), sending the bag ``bags[k]`` at its k-th event."""

    __slots__ = ("bags",)
    out = OutPort()

    def __init__(self, name: str, bags: list[list[Any]]) -> None:
        super().__init__(name, 0)
        self.bags = bags

    def ta(self, s: int) -> float:
        return 1.0 if s < len(self.bags) else INFINITY

    def delta_int(self, s: int) -> int:
        return s + 1

    def output(self, s: int) -> dict:
        return {self.out: self.bags[s]}


class Ticker(Recorder):
    """A Recorder that also fires every second: it is imminent when the Talker talks; it logs
    ("conf", bag) for a confluent transition and ("int", None) for an internal one."""

    __slots__ = ()

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.state = ("ticking",)

    def ta(self, s: tuple) -> float:
        return 1.0

    def delta_int(self, s: tuple) -> tuple:
        self.log.append(("int", None))
        return s

    def delta_conf(self, s: tuple, x: Inputs) -> tuple:
        self.log.append(("conf", list(x[self.in_])))
        return s


def test_an_empty_bag_is_no_event_inside_a_closed_model() -> None:
    # The oracle is Parallel DEVS itself: only a non-empty bag is input. Written against the closure
    # alone (the hierarchy's simulator has the same defect until the kernel fix lands). The old
    # closure gave the passive receiver an external transition at 1 (log (1.0, [])), the ticking
    # receiver a confluent one at 1, and put an empty bag on the closed model's output at 1.
    top = Coupled("top")
    top.add_out_port("out")
    talker = top.add_component(Talker("talker", [[], ["x"]]))
    passive = top.add_component(Recorder("passive"))
    ticking = top.add_component(Ticker("ticking"))
    for receiver in (passive, ticking):
        top.connect(talker, "out", receiver, "in")
    top.connect(talker, "out", top, "out")
    closed = close(top)
    recorder = TraceRecorder()
    sim = Simulator(closed, tracer=recorder)
    sim.run(until=2.5)
    assert passive.log == [(2.0, ["x"])]  # elapsed 2: no transition at 1
    assert ticking.log == [("int", None), ("conf", ["x"])]
    outputs = [(r.time, r.detail) for r in recorder.records if r.kind is TraceKind.OUTPUT]
    assert outputs == [(2.0, ("out", ["x"]))]
    # internal: talker 2, ticking 1; external: passive 1; confluent: ticking 1; messages: 2.
    assert closed.transition_counts() == (3, 1, 1, 2)


# -- the time origin ----------------------------------------------------------------------------------
def generator_and_relay(period: float, count: int = 10) -> Coupled:
    """A generator of period ``period`` and a zero-delay relay of the input, both to the output."""
    top = Coupled("top")
    top.add_in_port("in")
    top.add_out_port("out")
    gen = top.add_component(Generator("gen", period=period, count=count))
    relay = top.add_component(Recorder("relay", delay=period * 0))  # zero of the period's type
    top.connect(gen, "out", top, "out")
    top.connect(top, "in", relay, "in")
    top.connect(relay, "out", top, "out")
    return top


def outputs_from(model: Model, start: Any, inputs: list[tuple[Any, int]]) -> list[tuple[Any, Any]]:
    sim = Simulator(model, start_time=start)
    for time, value in inputs:
        sim.inject("in", value, time)
    sim.run()
    return [(event.time, event.value) for event in sim.outputs]


def test_a_closed_model_started_later_gives_the_hierarchys_outputs() -> None:
    # The case: period 0.1 from 0.1 puts the generator's third event at 0.1+0.1+0.1+0.1 = 0.4
    # exactly, with the input. The old closure kept its own clock from 0 and had it at
    # 0.4000000000000001 (0.1+0.1+0.1 = 0.30000000000000004 on its clock, then + 0.1000...03 on the
    # simulator's).
    hierarchy = outputs_from(generator_and_relay(0.1), 0.1, [(0.4, 7)])
    assert (0.4, 2) in hierarchy and (0.4, 7) in hierarchy  # the oracle: both at 0.4
    closed = outputs_from(close(generator_and_relay(0.1)), 0.1, [(0.4, 7)])
    assert sorted(closed) == sorted(hierarchy)


@pytest.mark.parametrize(
    ("period", "start", "input_time"),
    [
        (Fraction(1, 10), Fraction(1, 10), Fraction(2, 5)),
        (Fraction(1, 3), Fraction(-7, 3), Fraction(0)),
        (Fraction(2, 7), Fraction(1000, 7), Fraction(1006, 7) + Fraction(1, 10**9)),
    ],
)
def test_fraction_times_give_exactly_the_hierarchys_outputs(period: Fraction, start: Fraction, input_time: Fraction) -> None:
    # The oracle: the generator's k-th output is at start + (k + 1) * period, exactly, and the relay's
    # at the input time. Closed once and closed twice (the closure of a model holding a closure).
    count = 10
    expected = sorted([(start + (k + 1) * period, k) for k in range(count)] + [(input_time, 7)])
    hierarchy = outputs_from(generator_and_relay(period, count), start, [(input_time, 7)])
    assert sorted(hierarchy) == expected
    assert all(type(time) is Fraction for time, _ in hierarchy)
    assert sorted(outputs_from(close(generator_and_relay(period, count)), start, [(input_time, 7)])) == expected
    outer = Coupled("outer")
    outer.add_in_port("in")
    outer.add_out_port("out")
    inner = outer.add_component(close(generator_and_relay(period, count)))
    outer.connect(outer, "in", inner, "in")
    outer.connect(inner, "out", outer, "out")
    assert sorted(outputs_from(close(outer), start, [(input_time, 7)])) == expected


def test_a_closed_model_belongs_to_one_simulation() -> None:
    # Its state (the components' states and times) is changed in place: a second simulator on it
    # would start from where the first left it, on another clock. It is refused, not run wrong.
    closed = close(generator_and_relay(0.5))
    Simulator(closed).run(until=2.0)
    second = Simulator(closed, start_time=0.0)
    with pytest.raises(SimulationError, match="one simulation"):
        second.run()


# -- Classic DEVS -------------------------------------------------------------------------------------
def test_a_closed_model_declares_that_it_needs_parallel_semantics() -> None:
    assert close(generator_and_relay(0.5)).requires_parallel_semantics is True


def test_a_closed_model_is_refused_under_classic_semantics() -> None:
    # A closed model fires all its imminent components in one transition: under Classic DEVS the
    # hierarchy fires one at a time, so the closure does not preserve Classic semantics.
    with pytest.raises(SimulationError):
        Simulator(close(generator_and_relay(0.5)), semantics=Semantics.CLASSIC)


@pytest.mark.parametrize("reuse", ["simulator on the components", "coupling added"])
def test_a_closed_model_ends_when_its_components_are_used_elsewhere(reuse: str) -> None:
    # The closed model holds its components' run state; a simulator on the same objects, or a change of
    # their structure, would part from it silently (a closure that claims nothing would run on).
    coupled = generator_and_relay(0.5)
    closed_sim = Simulator(close(coupled))
    closed_sim.run(until=0.4)
    if reuse == "simulator on the components":
        Simulator(coupled)
    else:
        coupled.add_component(Timer("late", 1.0))
    with pytest.raises(SimulationError, match="after it was closed"):
        closed_sim.run()


def test_an_input_time_lost_to_a_rounding_tie_is_corrected() -> None:
    # The closed model's last transition is at 0.2 (an input to `idle`); the next input is at 6/7, and
    # 6/7 - 0.2 is a rounding tie: 0.2 + e gives 0.8571428571428572, not 6/7 = 0.857142857142857.
    # The relay, scheduled 1/7 after the input, is due at 6/7 + 1/7 == 1.0 in the hierarchy, with the
    # third input: one confluent transition. Had the closed model kept its guess, the relay would be
    # due at 1.0000000000000002 and the confluent transition would fall apart in two.
    assert 0.2 + (6 / 7 - 0.2) != 6 / 7 and 6 / 7 + 1 / 7 == 1.0  # the premises, in this float arithmetic

    def build() -> Coupled:
        top = Coupled("top")
        top.add_in_port("a")
        top.add_in_port("b")
        top.add_out_port("out")
        idle = top.add_component(Recorder("idle"))
        relay = top.add_component(Recorder("relay", delay=1 / 7))
        top.connect(top, "a", idle, "in")
        top.connect(top, "b", relay, "in")
        top.connect(relay, "out", top, "out")
        return top

    runs = []
    for model in (build(), close(build())):
        sim = Simulator(model)
        for port, value, time in (("a", 0, 0.2), ("b", 1, 6 / 7), ("b", 2, 1.0)):
            sim.inject(port, value, time)
        sim.run()
        coupled = model.coupled if isinstance(model, ClosedModel) else model
        relay = coupled.component("relay")
        assert isinstance(relay, Recorder)
        runs.append(([(event.time, event.value) for event in sim.outputs], relay.log))
    (hierarchy_outputs, hierarchy_log), (closed_outputs, closed_log) = runs
    assert closed_outputs == hierarchy_outputs == [(1.0, 1), (1.0 + 1 / 7, 2)]
    assert closed_log[1] == hierarchy_log[1] == (0.0, [2])  # the relay's confluent transition at 1.0
    # The elapsed time given at the guessed instant may be one ulp off (see the closure module).
    assert closed_log[0][1] == hierarchy_log[0][1] == [1]
    assert closed_log[0][0] == pytest.approx(hierarchy_log[0][0], rel=0, abs=math.ulp(1.0))
