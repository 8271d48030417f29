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
- an array port equal to its index (int's ``__eq__``): ``test_array_ports_are_ports_not_numbers`` fails.
"""

from __future__ import annotations

from typing import Any

import pytest

from firedevs.devs import INFINITY, Atomic, Coupled, CouplingKind, InPort, Inputs, Simulator
from firedevs.devs._routing import OUTSIDE
from firedevs.errors import CouplingError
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
