"""A closed model checks its components' outputs as the hierarchy's simulator checks them.

Each case runs the same model as a hierarchy and closed under coupling, and expects the same
refusal, with the message written out here by hand (the oracle: what the hierarchy promises in
docs/kernel.md, "Bags" and "Type checks"), so that a closure that delivers what the hierarchy
refuses, or refuses it differently, fails.
"""

from __future__ import annotations

from typing import Any

import pytest

from firedevs.devs import INFINITY, Atomic, Coupled, InPort, Inputs, Model, OutPort, Simulator
from firedevs.devs.closure import close
from firedevs.errors import CouplingError, SimulationError
from tests.devs.models import Recorder


class Sender(Atomic):
    """Outputs ``make(self)`` (a whole outputs mapping) once, at time 1, on its port ``out`` of
    ``value_type`` (None: any value)."""

    __slots__ = ("make", "out")

    def __init__(self, name: str, make: Any, value_type: type | None = int) -> None:
        super().__init__(name, 0)
        self.make = make
        self.out = self.add_out_port("out", value_type)

    def ta(self, s: int) -> float:
        return 1.0 if s == 0 else INFINITY

    def delta_int(self, s: int) -> int:
        return 1

    def output(self, s: int) -> dict:
        return self.make(self)


def untyped_sender(name: str, make: Any) -> Sender:
    """A ``Sender`` whose port takes any value: only the receiver's type stands in the way."""
    return Sender(name, make, None)


def _pair(make: Any) -> tuple[Coupled, Recorder]:
    """top: s.out (int) -> r.in (Recorder, int)."""
    top = Coupled("top")
    sender = top.add_component(Sender("s", make))
    recorder = top.add_component(Recorder("r"))
    top.connect(sender, "out", recorder, "in")
    return top, recorder


def _nested_pair(make: Any) -> Coupled:
    """top: s.out (untyped) -> box.in (untyped) -> box.r.in (int); box closed when simulated closed."""
    top, box = Coupled("top"), Coupled("box")
    recorder = box.add_component(Recorder("r"))
    box.add_in_port("in")
    box.connect(box, "in", recorder, "in")
    sender = top.add_component(untyped_sender("s", make))
    top.add_component(box)
    top.connect(sender, "out", box, "in")
    return top


def _forms(build: Any) -> list[tuple[str, Model]]:
    """The hierarchy and its closure, each from a model built afresh."""
    return [("hierarchy", build()), ("closed", close(build()))]


OTHER = Recorder("other")


@pytest.mark.parametrize(
    ("make", "message"),
    [
        # Caught: a closure that iterates whatever the output holds, delivering ('a', 'b', 'c').
        (lambda self: {self.out: "abc"}, "model 'top.s' output 'abc' on 'out': expected a list or tuple of values"),
        # Caught: a closure that accepts any iterable (a set has no order: runs would differ).
        (lambda self: {self.out: {1, 2}}, "model 'top.s' output {1, 2} on 'out': expected a list or tuple of values"),
        # Caught: a closure that routes by the port's index alone: Recorder.out has index 0, as
        # Sender.out, so the value went silently to s's receiver.
        (lambda self: {OTHER.out: [1]}, "model 'top.s' output on OutPort('out', int), which is not one of its output ports"),
        # A port of no model (index -1): a closure that indexes its routes with it took the last one.
        (lambda self: {OutPort(int): [1]}, "model 'top.s' output on OutPort('', int), which is not one of its output ports"),
    ],
)
@pytest.mark.parametrize("form", ["hierarchy", "closed"])
def test_a_bad_output_is_refused_in_both_forms(make: Any, message: str, form: str) -> None:
    model = dict(_forms(lambda: _pair(make)[0]))[form]
    with pytest.raises(SimulationError) as raised:
        Simulator(model).run(until=5)
    assert str(raised.value) == message


@pytest.mark.parametrize("form", ["hierarchy", "closed"])
def test_a_value_of_the_wrong_type_is_refused_with_check_types_in_both_forms(form: str) -> None:
    """Caught: a closure that leaves type checks to its simulator, which sees only the closed model's
    own ports (none of which this value crosses)."""
    model = dict(_forms(lambda: _pair(lambda self: {self.out: ["x"]})[0]))[form]
    with pytest.raises(SimulationError, match=r"^model 'top.s' output 'x' on 'out': expected int, on the route top.s.out -> top.r.in$"):
        Simulator(model, check_types=True).run(until=5)


def test_without_check_types_a_closed_model_delivers_any_value_as_the_hierarchy_does() -> None:
    """Type checks are a debugging aid: caught, a closure that checks types always (or never stops
    once a simulator asked it to)."""
    hierarchy, recorder = _pair(lambda self: {self.out: ["x"]})
    Simulator(hierarchy).run(until=5)
    assert recorder.log == [(1.0, ["x"])]
    closed = close(_pair(lambda self: {self.out: ["x"]})[0])
    Simulator(closed, check_types=True)  # built, never run: the next simulator decides
    Simulator(closed).run(until=5)
    assert closed.component_states()["top.r"] == ("x",)


def test_the_type_is_checked_through_an_untyped_coupled_port_inside_nested_closures() -> None:
    """The value crosses no typed port until box.r.in. Caught: a closed model that checks against
    the sender's port type only, or one that does not pass check_types on to a closed model inside it."""
    hierarchy_message = "model 'top.s' output 'x' on 'out': expected int, on the route top.s.out -> top.box.in -> top.box.r.in"

    def closed_inside_closed() -> Model:
        top, box = Coupled("top"), Coupled("box")
        box.add_component(Recorder("r"))
        box.add_in_port("in")
        box.connect(box, "in", "r", "in")
        sender = top.add_component(untyped_sender("s", lambda self: {self.out: ["x"]}))
        inner = top.add_component(close(box))
        top.connect(sender, "out", inner, "in")
        return close(top)

    cases = [
        (_nested_pair(lambda self: {self.out: ["x"]}), hierarchy_message),
        (close(_nested_pair(lambda self: {self.out: ["x"]})), hierarchy_message),
        # The inner closed model's input port is untyped: the inner one finds it, on its own routes.
        (closed_inside_closed(), "input 'x' on 'in': expected int, on the route box.in -> box.r.in"),
    ]
    for model, message in cases:
        with pytest.raises(SimulationError) as raised:
            Simulator(model, check_types=True).run(until=5)
        assert str(raised.value) == message


def test_a_closed_models_external_input_is_checked_against_its_components_ports() -> None:
    """box.in is untyped, box.r.in takes ints: the hierarchy refuses "x" on the way in. Caught: a
    closure that checks its components' outputs but not the inputs it routes to them."""

    def build(closed: bool) -> Coupled:
        top, box = Coupled("top"), Coupled("box")
        box.add_component(Recorder("r"))
        box.add_in_port("in")
        box.connect(box, "in", "r", "in")
        sender = top.add_component(untyped_sender("s", lambda self: {self.out: ["x"]}))
        inner = top.add_component(close(box) if closed else box)
        top.connect(sender, "out", inner, "in")
        return top

    with pytest.raises(SimulationError, match=r"^model 'top.s' output 'x' on 'out': expected int, on the route top.s.out -> top.box.in -> top.box.r.in$"):
        Simulator(build(closed=False), check_types=True).run(until=5)
    with pytest.raises(SimulationError, match=r"^input 'x' on 'in': expected int, on the route box.in -> box.r.in$"):
        Simulator(build(closed=True), check_types=True).run(until=5)


def test_a_route_inside_a_closed_model_whose_types_disagree_is_refused_with_check_types() -> None:
    """str -> untyped -> int inside the closed model. Caught: a closure whose inner routes are never
    checked when the simulator resolves its routes' types."""

    def build() -> Coupled:
        top, box = Coupled("top"), Coupled("box")
        box.add_component(Recorder("r"))
        box.add_in_port("in")
        box.connect(box, "in", "r", "in")
        top.add_components(Sender("s", lambda self: {self.out: ["x"]}, str), box)
        top.connect("s", "out", box, "in")
        return top

    for model in (build(), close(build())):
        with pytest.raises(CouplingError, match="route top.s.out -> top.box.in -> top.box.r.in: str values cannot enter a port of type int"):
            Simulator(model, check_types=True)


def test_good_outputs_give_the_same_bags_in_both_forms_with_check_types() -> None:
    """A tuple, a list the sender changes afterwards, and an empty bag (no event): the receiver's
    log, written out by hand. Caught: a closure whose checks refuse tuples or deliver empty bags,
    or that shares the sender's list (the sender clears it after its output)."""

    class Changing(Sender):
        __slots__ = ("sent",)

        def __init__(self, name: str) -> None:
            super().__init__(name, lambda self: {self.out: self.sent})
            self.sent = [1, 2]

        def delta_int(self, s: int) -> int:
            self.sent.clear()
            return 1

    class Two(Atomic):
        """Sends (3,) then [] on ``out``, at 1 and 2."""

        __slots__ = ()
        out = OutPort(int)
        in_ = InPort(int, name="in")

        def __init__(self, name: str) -> None:
            super().__init__(name, 0)

        def ta(self, s: int) -> float:
            return 1.0 if s < 2 else INFINITY

        def delta_int(self, s: int) -> int:
            return s + 1

        def delta_ext(self, s: int, e: float, x: Inputs) -> int:
            return s

        def output(self, s: int) -> dict:
            return {self.out: (3,) if s == 0 else []}

    def build() -> tuple[Coupled, Recorder]:
        top = Coupled("top")
        top.add_components(Changing("a"), Two("b"))
        recorder = top.add_component(Recorder("r"))
        top.connect("a", "out", recorder, "in")
        top.connect("b", "out", recorder, "in")
        return top, recorder

    hierarchy, recorder = build()
    Simulator(hierarchy, check_types=True).run(until=5)
    assert recorder.log == [(1.0, [1, 2, 3])]
    closed = close(build()[0])
    Simulator(closed, check_types=True).run(until=5)
    # The recorder's state is the last bag it took: the closure's bag holds the same values.
    assert sorted(closed.component_states()["top.r"]) == [1, 2, 3]
    assert closed.transition_counts() == (3, 1, 0, 3)  # a at 1, b at 1 and 2; r once; 3 values


def test_a_bag_merged_from_two_senders_enters_a_closed_model() -> None:
    """Two generators send at 1 into one input of a closed model: the simulator merges their values
    into one bag of its own (a list subclass), which the closed model sends on to its component.
    Caught: a closed model whose check of its inputs refuses the simulator's merged bag as "not a
    list or tuple". The bag, by hand: both generators' first value, 0."""
    from tests.devs.models import Generator

    def build(closed: bool) -> tuple[Coupled, Model]:
        top, box = Coupled("top"), Coupled("box")
        box.add_component(Recorder("r"))
        box.add_in_port("in", int)
        box.connect(box, "in", "r", "in")
        inner = close(box) if closed else box
        top.add_components(Generator("g1", count=1), Generator("g2", count=1), inner)
        top.connect("g1", "out", inner, "in")
        top.connect("g2", "out", inner, "in")
        return top, inner

    hierarchy, box = build(closed=False)
    Simulator(hierarchy, check_types=True).run()
    assert box.component("r").log == [(1.0, [0, 0])]  # type: ignore[attr-defined]
    top, closed = build(closed=True)
    Simulator(top, check_types=True).run()
    assert closed.component_states()["top.box.r"] == (0, 0)  # type: ignore[attr-defined]
