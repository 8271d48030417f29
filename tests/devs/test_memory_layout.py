"""The kernel's compact layouts (docs/kernel.md, "Memory"): link tables with one coupling packed in place,
the shared relay of an EOC, route tables shared with the link tables, the ports of a port array as ints,
and the inputs a fan-out's receivers share. Each test checks what a model sees (couplings, routes, the bags
and inputs delivered), so that a layout that loses or mixes up a coupling fails here, and checks that the
memory is shared where the layout says it is.

Wrong implementations these tests catch (each tried by patching the kernel by hand and reverting):
- a relay filled for a model simulated as the root (its parent's EOC is no route out of it):
  ``test_a_component_simulated_alone_sends_out_of_the_root`` gets its output delivered nowhere;
- shared inputs changed in place when one receiver gets more (``extension = box`` in place of a copy in
  ``_extended_inputs``):
  ``test_receivers_of_a_broadcast_share_their_inputs_until_one_gets_more`` sees the second bag at every
  receiver;
- an array port equal to its index (int's ``__eq__``): ``test_array_ports_are_ports_not_numbers`` fails;
- the four defects a review found in 6e9cc13 (each test below names its own): extended inputs cached by the
  id of a mapping not kept alive, array ports hashed by their index, shared inputs a model could change,
  and (a mutation the review tried) relays filled only when empty.
"""

from __future__ import annotations

import random
from typing import Any

import pytest

from firedevs.devs import INFINITY, Atomic, Coupled, CouplingKind, InPort, Inputs, OutPort, Simulator
from firedevs.devs._routing import OUTSIDE
from firedevs.errors import CouplingError, FiredevsError, ModelError, SimulationError
from tests.devs.models import Generator, Recorder


class Listener(Atomic):
    """Passive; keeps every inputs mapping it is given (by identity) and what it held."""

    __slots__ = ("seen",)
    a = InPort(int)
    b = InPort(int)

    def __init__(self, name: str) -> None:
        super().__init__(name, 0)
        self.seen: list[tuple[Inputs, dict[str, list[Any]]]] = []

    def ta(self, s: int) -> float:
        return INFINITY

    def delta_ext(self, s: int, e: float, x: Inputs) -> int:
        self.seen.append((x, {port.name: list(bag) for port, bag in x.items()}))
        return s + 1


def _grid(count: int) -> tuple[Coupled, list[Recorder]]:
    """A row of Recorders, each coupled to the next (IC) and to the row's output (EOC), fed by a Generator."""
    top = Coupled("top")
    row = Coupled("row")
    top.add_component(row)
    row.add_in_port("feed", int)
    row.add_out_port("out", int)
    cells = [Recorder(f"r{k}", delay=1.0) for k in range(count)]
    row.add_components(*cells)
    row.connect(row, "feed", cells[0], Recorder.in_)
    for a, b in zip(cells, cells[1:]):
        row.connect(a, Recorder.out, b, Recorder.in_)
    row.connect(cells[-1], Recorder.out, row, "out")
    top.add_out_port("out", int)
    generator = Generator("gen", count=1)
    top.add_component(generator)
    top.connect(generator, Generator.out, row, "feed")
    top.connect(row, "out", top, "out")
    return top, cells


def test_a_flat_grid_shares_its_link_tables_as_route_tables() -> None:
    top, cells = _grid(4)
    simulator = Simulator(top)
    for cell in cells:
        assert cell._routes is cell._out_links  # one coupling each, to an atomic or alone to the parent
    last = cells[-1]
    assert last._out_links[0] is None  # the EOC: a relay, holding the route the simulator resolved
    assert list(last._out_links[1]) == [OUTSIDE, top.out_port("out")]
    simulator.run()
    assert [event.value for event in simulator.outputs] == [0]
    assert [(c.kind, c.src.name, c.dst.name) for c in top.component("row").couplings()] == [  # type: ignore[attr-defined]
        (CouplingKind.EIC, "row", "r0"), (CouplingKind.IC, "r0", "r1"), (CouplingKind.IC, "r1", "r2"),
        (CouplingKind.IC, "r2", "r3"), (CouplingKind.EOC, "r3", "row"),
    ]  # fmt: skip


def test_components_coupled_alone_to_one_parent_port_share_its_relay() -> None:
    row = Coupled("row")
    row.add_out_port("out", int)
    a, b = Recorder("a"), Recorder("b")
    row.add_components(a, b)
    row.connect(a, Recorder.out, row, "out")
    row.connect(b, Recorder.out, row, "out")
    assert a._out_links[1] is b._out_links[1]
    with pytest.raises(CouplingError, match="already exists"):
        row.connect(a, Recorder.out, row, "out")
    c = Recorder("c")
    row.add_component(c)
    row.connect(a, Recorder.out, c, Recorder.in_)  # a second coupling: no longer the relay alone
    assert sorted((x.src.name, x.dst.name) for x in row.couplings()) == [("a", "c"), ("a", "row"), ("b", "row")]


def test_a_component_simulated_alone_sends_out_of_the_root() -> None:
    """A component coupled to its parent's output, simulated as the root: its output leaves the root.
    Then the parent simulated (from the states the models have: the generator's second value)."""
    parent = Coupled("parent")
    parent.add_out_port("out", int)
    generator = Generator("gen", count=2)
    parent.add_component(generator)
    parent.connect(generator, Generator.out, parent, "out")
    alone = Simulator(generator)
    alone.run(max_steps=1)
    assert [(e.port, e.value) for e in alone.outputs] == [("out", 0)]
    whole = Simulator(parent)
    whole.run()
    assert [(e.port, e.value) for e in whole.outputs] == [("out", 1)]


def test_receivers_of_a_broadcast_share_their_inputs_until_one_gets_more() -> None:
    """Two broadcasts at the same instant, one of them also to a third receiver's other port: the
    receivers alike share one inputs mapping, each gets exactly its bags, in Select order."""
    top = Coupled("top")
    first, second = Generator("first", count=1), Generator("second", count=1)
    listeners = [Listener(f"l{k}") for k in range(12)]
    top.add_components(first, second, *listeners)
    for listener in listeners:
        top.connect(first, Generator.out, listener, Listener.a)
        top.connect(second, Generator.out, listener, Listener.a)
    top.connect(second, Generator.out, listeners[0], Listener.b)
    Simulator(top).run()
    (x0, got0), = listeners[0].seen
    assert got0 == {"a": [0, 0], "b": [0]}
    mappings = {id(listener.seen[0][0]) for listener in listeners[1:]}
    assert len(mappings) == 1 and id(x0) not in mappings  # one mapping for the eleven alike
    for listener in listeners[1:]:
        assert listener.seen[0][1] == {"a": [0, 0]}


def test_array_ports_are_ports_not_numbers() -> None:
    model = Coupled("m")
    answers = model.add_in_ports("answer", 3, int)
    others = model.add_in_ports("other", 3, int)
    assert [p.name for p in answers + others] == ["answer0", "answer1", "answer2", "other0", "other1", "other2"]
    assert [p.index for p in answers + others] == [0, 1, 2, 3, 4, 5]
    assert answers[0] != answers[1] and answers[1] == answers[1] and answers[1] != 1
    assert len({answers[0], answers[1], others[0]}) == 3 and all(answers)  # index 0 is still a port
    assert answers[2].owner is model and answers[2].is_input and answers[2].value_type is int
    assert repr(answers[2]) == f"{answers[2]}" == "InPort('answer2', int)"
    assert model.in_port("other1") is others[1] and model.owns(others[1])


class Source(Atomic):
    """Sends its value once, at t = 1."""

    __slots__ = ("value",)
    out = OutPort(int)

    def __init__(self, name: str, value: int) -> None:
        super().__init__(name, 1.0)
        self.value = value

    def ta(self, s: float) -> float:
        return s

    def delta_int(self, s: float) -> float:
        return INFINITY

    def output(self, s: float) -> dict:
        return {Source.out: (self.value,)}


class Sink(Listener):
    __slots__ = ()
    c = InPort(int)


def _broadcast_inputs(couplings: list[tuple[int, int, str]], senders: int, receivers: int) -> list[dict[str, list[int]]]:
    """What each receiver got when sender k (value k) sends once along ``couplings`` (sender, receiver, port)."""
    top = Coupled("top")
    sources = [Source(f"s{k}", k) for k in range(senders)]
    sinks = [Sink(f"r{k}") for k in range(receivers)]
    top.add_components(*sources, *sinks)
    for sender, receiver, port in couplings:
        top.connect(sources[sender], Source.out, sinks[receiver], getattr(Sink, port))
    Simulator(top).run()
    return [sink.seen[0][1] if sink.seen else {} for sink in sinks]


def test_a_receiver_reached_twice_by_a_broadcast_gets_its_own_couplings_only() -> None:
    """Sender 1 to ten receivers' ``a``; sender 2 to their ``b`` and to the last receiver's ``c`` and ``b``. The
    last one must get {c: [2], b: [2]}. Catches a cache of extended inputs keyed by the id of a mapping it does
    not keep alive: once the ten have moved on, a freed mapping's id was reused, and the last receiver got
    {a: [1], b: [2]} (review of 6e9cc13, fixed since)."""
    couplings = [(0, k, "a") for k in range(10)] + [(1, k, "b") for k in range(10)] + [(1, 10, "c"), (1, 10, "b")]
    got = _broadcast_inputs(couplings, 2, 11)
    assert got[:10] == [{"a": [0], "b": [1]}] * 10
    assert got[10] == {"c": [1], "b": [1]}


@pytest.mark.parametrize("seed", range(12))
def test_broadcast_inputs_are_what_the_couplings_say(seed: int) -> None:
    """Random senders, receivers and couplings (fan-outs from 1 to 30, so both the shared and the plain
    delivery run): each receiver gets, per port, the values of the senders coupled to it, as computed here
    from the coupling list. Bags are compared as multisets (their order is checked below)."""
    rng = random.Random(seed)
    senders, receivers = rng.randint(2, 6), rng.randint(1, 30)
    couplings = sorted({(rng.randrange(senders), rng.randrange(receivers), rng.choice("abc"))
                        for _ in range(rng.randint(1, 4 * receivers))})  # fmt: skip
    expected: list[dict[str, list[int]]] = [{} for _ in range(receivers)]
    for sender, receiver, port in couplings:
        expected[receiver].setdefault(port, []).append(sender)
    got = _broadcast_inputs(couplings, senders, receivers)
    assert [{p: sorted(bag) for p, bag in x.items()} for x in got] == [{p: sorted(b) for p, b in x.items()} for x in expected]


def test_bags_keep_their_order_whether_or_not_receivers_share_inputs() -> None:
    """Two senders into one port of 3 receivers (plain delivery) and of 12 (shared inputs): the same order of
    values in the bag. Catches a shared-inputs merge that concatenates in the other order."""
    for receivers in (3, 12):
        couplings = [(sender, k, "a") for sender in (0, 1) for k in range(receivers)]
        assert _broadcast_inputs(couplings, 2, receivers) == [{"a": [0, 1]}] * receivers


def test_a_model_may_not_change_inputs_it_shares() -> None:
    """A receiver of a broadcast that pops its inputs would take them from every other receiver: refused."""

    class Greedy(Listener):
        __slots__ = ()

        def delta_ext(self, s: int, e: float, x: Inputs) -> int:
            x.pop(Listener.a)  # type: ignore[attr-defined]
            return s

    top = Coupled("top")
    source = Source("s", 1)
    greedy = [Greedy(f"g{k}") for k in range(12)]
    top.add_components(source, *greedy)
    for model in greedy:
        top.connect(source, Source.out, model, Listener.a)
    with pytest.raises(FiredevsError) as raised:
        Simulator(top).run()
    chain = [raised.value, raised.value.__cause__]
    assert any(isinstance(error, ModelError) and "read-only" in str(error) for error in chain)


def test_ports_of_different_arrays_hash_apart() -> None:
    """Port k of every array hashed alike (int's hash, the index) made a broadcast to n models with arrays of
    their own quadratic in n; ports now hash as they compare, by identity."""
    models = [Coupled(f"m{k}") for k in range(50)]
    first_ports = [model.add_in_ports("p", 2, int)[0] for model in models]
    assert len({hash(port) for port in first_ports}) == len(first_ports)


def test_a_sub_model_simulated_after_its_parent_sends_out_of_itself() -> None:
    """The parent's simulator fills the relay of the sub-model's EOC with the parent's route (to a sink); a
    simulator built on the sub-model afterwards must route its outputs out of the sub-model. Catches a
    simulator that fills only empty relays (the sub-model's output then goes to the parent's sink)."""
    parent, inner = Coupled("parent"), Coupled("inner")
    inner.add_out_port("out", int)
    generators = [Generator(f"g{k}", count=1) for k in range(3)]
    inner.add_components(*generators)
    for generator in generators:
        inner.connect(generator, Generator.out, inner, "out")
    sink = Recorder("sink")
    parent.add_components(inner, sink)
    parent.connect(inner, "out", sink, Recorder.in_)
    first = Simulator(parent)
    second = Simulator(inner)
    with pytest.raises(SimulationError):
        first.run()  # the sub-model's simulator took the models
    second.run()
    assert [(event.port, event.value) for event in second.outputs] == [("out", 0)] * 3
    assert sink.state == Recorder("fresh").state  # nothing reached the parent's sink
