"""Regression tests for the kernel defects of issue 8, each against a hand-worked expectation.

Every test here failed (or hung, for the zero-time loop, had it no step limit) on the kernel
before the fix; the docstrings say which wrong implementation each one catches.
"""

from __future__ import annotations

import tracemalloc
from typing import Any

import pytest

from firedevs.devs import (
    INFINITY,
    Atomic,
    Coupled,
    InPort,
    Inputs,
    OutPort,
    OutputEvent,
    Semantics,
    Simulator,
)
from firedevs.errors import CouplingError, ModelError, SimulationError
from tests.devs.models import Generator, Recorder


class Emitter(Atomic):
    """Outputs the bags of ``script[k]`` at time k + 1, then passivates."""

    __slots__ = ("script",)
    out = OutPort()

    def __init__(self, name: str, script: list[Any]) -> None:
        super().__init__(name, 0)
        self.script = script

    def ta(self, s: int) -> float:
        return 1.0 if s < len(self.script) else INFINITY

    def delta_int(self, s: int) -> int:
        return s + 1

    def output(self, s: int) -> dict:
        return {self.out: self.script[s]}


class Ticker(Atomic):
    """Internal event every ``period``; logs each transition it takes."""

    __slots__ = ("period", "log")
    in_ = InPort(name="in")

    def __init__(self, name: str, period: float) -> None:
        super().__init__(name, 0)
        self.period = period
        self.log: list[tuple[str, Any]] = []

    def ta(self, s: int) -> float:
        return self.period

    def delta_int(self, s: int) -> int:
        self.log.append(("int", s))
        return s + 1

    def delta_ext(self, s: int, e: float, x: Inputs) -> int:
        self.log.append(("ext", list(x[self.in_])))
        return s

    def delta_conf(self, s: int, x: Inputs) -> int:
        self.log.append(("conf", list(x[self.in_])))
        return s + 1


def _pair(sender: Atomic, receiver: Atomic, receiver_port: str = "in") -> Coupled:
    top = Coupled("top")
    top.add_components(sender, receiver)
    top.connect(sender, "out", receiver, receiver_port)
    return top


# -- 1. empty bags -----------------------------------------------------------------------------
@pytest.mark.parametrize("empty", [[], ()], ids=["list", "tuple"])
def test_an_empty_bag_is_no_event(empty: Any) -> None:
    """Catches a simulator that delivers an empty bag as input (an external transition for a
    passive receiver, a confluent one for an imminent receiver)."""
    passive = Recorder("passive")
    imminent = Ticker("imminent", period=1.0)
    top = Coupled("top")
    sender = Emitter("sender", [empty, [5]])
    top.add_components(sender, passive, imminent)
    top.connect(sender, "out", passive, "in")
    top.connect(sender, "out", imminent, "in")
    stats = Simulator(top).run(until=2.0)
    # t = 1: the empty bag is nothing; t = 2: the value 5 arrives.
    assert passive.log == [(2.0, [5])]
    assert imminent.log == [("int", 0), ("conf", [5])]
    assert (stats.external_transitions, stats.confluent_transitions, stats.messages) == (1, 1, 2)


# -- 2. zero-time loops ------------------------------------------------------------------------
class Bouncer(Atomic):
    """Answers every input at once (time advance 0), for ever."""

    __slots__ = ()
    in_ = InPort(name="in")
    out = OutPort()

    def __init__(self, name: str, start: bool) -> None:
        super().__init__(name, start)

    def ta(self, s: bool) -> float:
        return 0.0 if s else INFINITY

    def delta_int(self, s: bool) -> bool:
        return False

    def delta_ext(self, s: bool, e: float, x: Inputs) -> bool:
        return True

    def output(self, s: bool) -> dict:
        return {self.out: [1]}


def _ping_pong() -> Coupled:
    top = Coupled("top")
    ping, pong = Bouncer("ping", True), Bouncer("pong", False)
    top.add_components(ping, pong)
    top.connect(ping, "out", pong, "in")
    top.connect(pong, "out", ping, "in")
    return top


def test_a_zero_time_loop_is_stopped_naming_its_models() -> None:
    """Catches a simulator with no bound on steps at one instant (``run()`` would never return;
    here ``max_steps`` keeps the old code from hanging, and it returns without an error)."""
    sim = Simulator(_ping_pong(), max_steps_per_instant=1000)
    with pytest.raises(SimulationError, match=r"1000 steps at time 0.0 .*zero-time loop.*'top.p[io]ng'"):
        sim.run(max_steps=5000)
    assert sim.stats.steps == 1000


def test_the_step_bound_counts_steps_at_one_instant_only() -> None:
    """Catches a bound on all steps of a run (or one that does not reset when time moves)."""
    gen = Generator("gen", period=1.0, count=50)
    stats = Simulator(gen, max_steps_per_instant=1).run()
    assert stats.steps == 50
    assert Simulator(Generator("g")).max_steps_per_instant == 1_000_000


# -- 3. a time advance that cannot move the clock ------------------------------------------------
class Tiny(Atomic):
    __slots__ = ()

    def __init__(self) -> None:
        super().__init__("tiny", 0)

    def ta(self, s: int) -> float:
        return 1e-12

    def delta_int(self, s: int) -> int:
        return s + 1


def test_a_time_advance_absorbed_by_the_clock_is_an_error() -> None:
    """Catches a simulator that schedules ``t + ta == t`` for a positive ta: every event then
    piles up at a standing clock (1e6 + 1e-12 == 1e6 in binary64)."""
    assert 1e6 + 1e-12 == 1e6
    with pytest.raises(SimulationError, match=r"'tiny': time advance 1e-12 at time 1000000.0 does not advance"):
        Simulator(Tiny(), start_time=1e6).run(max_steps=10)
    # At t = 0 the same model is fine: the clock moves.
    assert Simulator(Tiny()).run(max_steps=10).time == pytest.approx(1e-11, rel=1e-9)  # ten sums of 1e-12


# -- 4. run state ------------------------------------------------------------------------------
def _gen_rec() -> tuple[Coupled, Recorder]:
    rec = Recorder("rec")
    return _pair(Generator("gen", period=1.0, count=3), rec), rec


def test_a_second_simulator_on_a_model_ends_the_first() -> None:
    """Catches two simulators sharing the run state on one model silently (the first would run
    on with the second's ranks and times)."""
    top, rec = _gen_rec()
    first = Simulator(top)
    first.run(until=1.5)
    second = Simulator(top)
    with pytest.raises(SimulationError, match=r"cannot go on: use model 'top' in another Simulator\('top'\) after it was built"):
        first.run()
    with pytest.raises(SimulationError, match="cannot go on"):
        first.inject("x", 1, 2.0)
    second.run()
    # The second starts at time 0 from the states the models had (gen had sent 0): it sends 1
    # and 2 at times 1 and 2, each received 1.0 after the receiver's last event.
    assert rec.log == [(1.0, [0]), (1.0, [1]), (1.0, [2])]


def test_a_dead_simulator_holds_nothing() -> None:
    top, rec = _gen_rec()
    Simulator(top).run()
    top.add_component(Recorder("late"))  # the simulator above is gone: nothing to refuse
    assert Simulator(top).run().external_transitions == 0


def test_a_coupling_added_after_the_simulator_is_built_is_not_ignored() -> None:
    """Catches a ``connect()`` after ``Simulator()`` silently ignored by the resolved routes."""
    top, rec = _gen_rec()
    late = top.add_component(Recorder("late"))
    sim = Simulator(top)
    top.connect("gen", "out", late, "in")
    with pytest.raises(SimulationError, match="add a coupling to model 'top' after it was built"):
        sim.run()
    Simulator(top).run()
    assert late.log == rec.log == [(1.0, [0]), (1.0, [1]), (1.0, [2])]


def test_structure_changes_while_running_are_refused() -> None:
    class Grower(Generator):
        __slots__ = ()

        def delta_int(self, s: Any) -> Any:
            self.add_out_port("more")
            return super().delta_int(s)

    sim = Simulator(Grower("g"))
    with pytest.raises(SimulationError, match="cannot add an output port 'more' to model 'g': a simulator of 'g' is running it"):
        sim.run()


class Fragile(Generator):
    """A generator whose second internal transition raises once."""

    __slots__ = ("armed",)

    def __init__(self, name: str) -> None:
        super().__init__(name, period=1.0, count=5)
        self.armed = True

    def delta_int(self, s: Any) -> Any:
        if s[0] == 1 and self.armed:
            self.armed = False
            raise ValueError("sensor failed")
        return super().delta_int(s)


def test_after_an_exception_in_a_transition_the_simulator_refuses_to_go_on() -> None:
    """Catches a simulator that, after an exception between two models' transitions, "completes"
    a later ``run()`` with the failed model left marked as taken (it never fires again)."""
    top, rec = _pair(Fragile("gen"), Recorder("rec")), None
    sim = Simulator(top)
    with pytest.raises(ValueError, match="sensor failed"):
        sim.run()
    with pytest.raises(SimulationError, match=r"cannot go on: ValueError at time 2.0 .*sensor failed") as caught:
        sim.run()
    assert isinstance(caught.value.__cause__, ValueError)
    # A new simulator on the model starts afresh from the states the models have.
    assert Simulator(top).run().internal_transitions == 4


def test_a_simulator_cannot_be_built_on_a_model_that_is_running() -> None:
    inner: list[Simulator] = []

    class Nested(Generator):
        __slots__ = ()

        def delta_int(self, s: Any) -> Any:
            inner.append(Simulator(self))
            return super().delta_int(s)

    sim = Simulator(Nested("n"))
    with pytest.raises(SimulationError, match="a simulator of 'n' is running it"):
        sim.run()
    assert inner == []


# -- 5. injection at an instant already run ------------------------------------------------------
def test_input_at_an_instant_already_run_is_refused() -> None:
    """Catches an input accepted at an instant whose transitions are done: it would arrive in
    a second micro-step (internal then external where Parallel DEVS has one confluent)."""
    ticker = Ticker("t", period=1.0)
    sim = Simulator(ticker)
    sim.run(until=1.0)
    with pytest.raises(SimulationError, match="the instant 1.0 has already been simulated"):
        sim.inject("in", 7, 1.0)
    # Injected before that instant runs, the value joins its bag: one confluent transition.
    sim.inject("in", 7, 2.0)
    sim.run(until=2.0)
    assert ticker.log == [("int", 0), ("conf", [7])]


def test_input_at_the_until_time_with_no_step_there_is_accepted() -> None:
    ticker = Ticker("t", period=1.0)
    sim = Simulator(ticker)
    sim.run(until=1.5)
    sim.inject("in", 3, 1.5)
    sim.run(until=1.5)
    assert ticker.log == [("int", 0), ("ext", [3])]


# -- 6. type checks ----------------------------------------------------------------------------
class FloatSink(Atomic):
    __slots__ = ("got",)
    in_ = InPort(float, name="in")

    def __init__(self, name: str = "sink") -> None:
        super().__init__(name, 0)
        self.got: list[Any] = []

    def ta(self, s: int) -> float:
        return INFINITY

    def delta_ext(self, s: int, e: float, x: Inputs) -> int:
        self.got.extend(x[self.in_])
        return s


def _through_untyped_coupled(sender: Atomic) -> Coupled:
    """sender.out -> box.in (untyped) -> sink.in (float)."""
    top, box = Coupled("top"), Coupled("box")
    sink = FloatSink()
    box.add_component(sink)
    box.add_in_port("in")
    box.connect(box, "in", sink, "in")
    top.add_components(sender, box)
    top.connect(sender, "out", box, "in")
    return top


def test_a_value_is_checked_against_the_receivers_type_through_an_untyped_coupled_port() -> None:
    """Catches value checks against the sender's port type only (untyped here)."""
    top = _through_untyped_coupled(Emitter("e", [["x"]]))
    with pytest.raises(SimulationError, match=r"output 'x' on 'out': expected float, on the route top.e.out -> top.box.in -> top.box.sink.in"):
        Simulator(top, check_types=True).run()
    assert Simulator(_through_untyped_coupled(Emitter("e", [[1.5]])), check_types=True).run().messages == 1


def test_a_route_whose_port_types_disagree_is_refused_when_routes_are_resolved() -> None:
    """Catches type checks only between the two ends of one coupling (str -> untyped -> float)."""

    class StrEmitter(Atomic):
        __slots__ = ()
        out = OutPort(str)
        ta, delta_int = Emitter.ta, Emitter.delta_int

        def __init__(self, name: str) -> None:
            super().__init__(name, 0)

        script = [["x"]]
        output = Emitter.output

    top = _through_untyped_coupled(StrEmitter("e"))
    with pytest.raises(CouplingError, match="route top.e.out -> top.box.in -> top.box.sink.in: str values cannot enter a port of type float"):
        Simulator(top, check_types=True)


def test_injected_values_are_checked_along_their_route() -> None:
    top = Coupled("top")
    sink = top.add_component(FloatSink())
    top.add_in_port("in")
    top.connect(top, "in", sink, "in")
    sim = Simulator(top, check_types=True)
    with pytest.raises(SimulationError, match=r"input 'x' on 'in': expected float, on the route top.in -> top.sink.in"):
        sim.inject("in", "x", 1.0)


def test_generic_port_types_are_checked_by_their_origin() -> None:
    """Catches ``isinstance(value, list[int])``, which raises TypeError."""

    class ListSink(Atomic):
        __slots__ = ("got",)
        in_ = InPort(list[int], name="in")
        ta, delta_ext = FloatSink.ta, FloatSink.delta_ext

        def __init__(self) -> None:
            super().__init__("sink", 0)
            self.got: list[Any] = []

    top = _pair(Emitter("e", [[(1, 2)]]), ListSink())
    with pytest.raises(SimulationError, match=r"output \(1, 2\) on 'out': expected list"):
        Simulator(top, check_types=True).run()
    top = _pair(Emitter("e", [[[1, 2]]]), ListSink())
    Simulator(top, check_types=True).run()
    assert top.component("sink").got == [[1, 2]]


def test_a_port_type_that_cannot_be_checked_is_refused_at_once() -> None:
    with pytest.raises(ModelError, match=r"port 'u': value type int \| str cannot be checked with isinstance"):
        Coupled("c").add_in_port("u", int | str)


# -- 7. fan-in ---------------------------------------------------------------------------------
def test_simultaneous_senders_into_one_port_make_one_bag_and_change_no_senders_bag() -> None:
    """Catches a fan-in bag extended in place of the first sender's own bag, which its other
    receivers share (the linear building must copy once, then extend its own list)."""
    top = Coupled("top")
    senders = [Emitter(f"s{i}", [(i, -i)]) for i in range(5)]
    merged, alone = Recorder("merged"), Recorder("alone")
    top.add_components(*senders, merged, alone)
    for sender in senders:
        top.connect(sender, "out", merged, "in")
    top.connect(senders[0], "out", alone, "in")
    Simulator(top).run()
    assert merged.log == [(1.0, [0, 0, 1, -1, 2, -2, 3, -3, 4, -4])]
    assert alone.log == [(1.0, [0, 0])]


# -- 8. stale heap entries ---------------------------------------------------------------------
class Keeper(Atomic):
    """Has one internal event 1000 after its start; inputs do not move it. State: the time
    left until that event, or None once it has happened."""

    __slots__ = ("received",)
    in_ = InPort(name="in")

    def __init__(self) -> None:
        super().__init__("keeper", (1000.0,))
        self.received = 0

    def ta(self, s: tuple[float | None]) -> float:
        return INFINITY if s[0] is None else s[0]

    def delta_int(self, s: tuple[float | None]) -> tuple[float | None]:
        return (None,)

    def delta_ext(self, s: tuple[float | None], e: float, x: Inputs) -> tuple[float | None]:
        self.received += 1
        return s if s[0] is None else (s[0] - e,)


def test_rescheduling_leaves_a_schedule_of_bounded_size() -> None:
    """Catches lazy deletion without compaction: each input to the keeper leaves a dead (or
    duplicate) entry in the schedule, 20,000 of them (over a megabyte) by t = 200."""
    keeper = Keeper()
    top = _pair(Generator("gen", period=0.01, count=20_000), keeper)
    sim = Simulator(top)
    sim.run(until=1.0)  # every structure the run needs has been made once
    tracemalloc.start()
    try:
        held_before = tracemalloc.get_traced_memory()[0]
        sim.run(until=500.0)
        grown = tracemalloc.get_traced_memory()[0] - held_before
    finally:
        tracemalloc.stop()
    assert keeper.received == 20_000
    # Bounded: a few kilobytes of schedule (at most 2 entries per model plus 64), where 19,900
    # stale entries would take over 500 kB even as bare list slots.
    assert grown < 100_000
    sim.run()
    # 20,000 subtractions of 0.01 (each rounded) from 1000: within 1e-6 of it.
    assert keeper.state == (None,) and keeper.time_last == pytest.approx(1000.0, abs=1e-6)


# -- facilities --------------------------------------------------------------------------------
def test_run_stops_before_the_step_at_which_the_predicate_holds() -> None:
    gen = Generator("gen", period=1.0, count=10)
    sim = Simulator(gen)
    stats = sim.run(until=8.0, stop=lambda s: len(s.outputs) >= 3)
    assert [e.value for e in sim.outputs] == [0, 1, 2]
    assert stats.time == 3.0  # not moved on to until
    sim.run()
    assert len(sim.outputs) == 10


def test_outputs_stream_to_a_sink() -> None:
    streamed: list[OutputEvent] = []
    sim = Simulator(Generator("gen", period=1.0, count=4), output_sink=streamed.append)
    sim.run()
    assert streamed == [OutputEvent(float(k + 1), "out", k) for k in range(4)]
    assert sim.outputs == []


def test_collected_outputs_are_bounded() -> None:
    sim = Simulator(Generator("gen", period=1.0, count=10), max_outputs=3)
    with pytest.raises(SimulationError, match="more than max_outputs = 3 values by time 4.0"):
        sim.run()
    assert [e.value for e in sim.outputs] == [0, 1, 2]
    with pytest.raises(SimulationError, match="cannot go on"):
        sim.run()
    with pytest.raises(SimulationError, match="no use with an output_sink"):
        Simulator(Generator("g"), output_sink=print, max_outputs=3)


def test_classic_semantics_refuse_a_model_that_requires_parallel_semantics() -> None:
    class Bagger(Generator):
        __slots__ = ()
        requires_parallel_semantics = True

    top = _pair(Bagger("b"), Recorder("r"))
    with pytest.raises(SimulationError, match=r"'top.b' \(Bagger\) requires Parallel DEVS semantics"):
        Simulator(top, semantics=Semantics.CLASSIC)
    assert Simulator(top).run().messages == 3


def test_classic_semantics_deliver_injected_inputs_of_one_time_as_one_bag() -> None:
    rec = Recorder("rec")
    sim = Simulator(rec, semantics=Semantics.CLASSIC)
    for value in (1, 2, 3):
        sim.inject("in", value, 1.0)
    sim.run()
    assert rec.log == [(1.0, [1, 2, 3])]


def test_a_model_due_at_time_minus_one_fires_once() -> None:
    """Catches a 'taken from the heap' mark that is a possible time (it was -1.0): a model with
    two heap entries at t = -1 (rescheduled to the same time by an input) fired twice there."""
    keeper = Keeper()
    keeper.state = (1.0,)  # due 1 after the start, at -1.0
    top = _pair(Generator("gen", period=0.5, count=1, first=0.5), keeper)
    stats = Simulator(top, start_time=-2.0).run()
    # gen at -1.5 (the keeper, 0.5 in, keeps its time: -1.5 + 0.5 = -1.0); keeper at -1.0.
    assert keeper.received == 1 and keeper.time_last == -1.0
    assert stats.internal_transitions == 2


def test_another_holder_of_run_state_is_told_when_a_simulator_takes_its_models() -> None:
    """The protocol a closed model uses over its components: ``claim`` and ``_claim_lost``."""
    from firedevs.devs import claim, iter_models

    class Holder:
        def __init__(self) -> None:
            self.lost: list[tuple[str, str]] = []

        def _claim_lost(self, model: Any, reason: str) -> None:
            self.lost.append((model.path, reason))

    top, _ = _gen_rec()
    holder = Holder()
    claim(holder, iter_models(top))
    top.connect("gen", "out", top.add_component(Recorder("late")), "in")
    assert holder.lost[:2] == [
        ("top", "add a component 'late' to model 'top'"),
        ("top", "add a coupling to model 'top'"),
    ]
    holder.lost.clear()
    Simulator(top)
    assert holder.lost == [("top", "use model 'top' in another Simulator('top')")]
