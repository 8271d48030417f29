"""Every ill-formed coupled model is refused when it is built, with the model and port named."""

from __future__ import annotations

import pytest

from firedevs.devs import Atomic, Coupled, CouplingKind, InPort, OutPort
from firedevs.errors import CouplingError, ModelError
from tests.devs.models import Generator, Recorder


class FloatSink(Atomic):
    __slots__ = ()
    in_ = InPort(float, name="in")


class StrSource(Atomic):
    __slots__ = ()
    out = OutPort(str)


def _pair() -> tuple[Coupled, Generator, Recorder]:
    top = Coupled("top")
    gen, rec = Generator("gen"), Recorder("rec")
    top.add_components(gen, rec)
    return top, gen, rec


def test_well_formed_couplings_are_listed_by_kind() -> None:
    top, gen, rec = _pair()
    top.add_in_port("start")
    top.add_out_port("done")
    top.connect(top, "start", rec, "in")
    top.connect(gen, gen.out, rec, rec.in_)
    top.connect(rec, "out", top, "done")
    kinds = [(c.kind, c.src.name, c.src_port.name, c.dst.name, c.dst_port.name) for c in top.couplings()]
    assert kinds == [
        (CouplingKind.EIC, "top", "start", "rec", "in"),
        (CouplingKind.IC, "gen", "out", "rec", "in"),
        (CouplingKind.EOC, "rec", "out", "top", "done"),
    ]


def test_unknown_port_names_the_model_and_port() -> None:
    top, gen, rec = _pair()
    with pytest.raises(CouplingError, match=r"'rec' has no input port 'inp'"):
        top.connect(gen, "out", rec, "inp")


def test_port_of_another_model_is_refused() -> None:
    top, gen, rec = _pair()
    other = Recorder("other")
    with pytest.raises(CouplingError, match="'gen' has no output port 'out'"):
        top.connect(gen, other.out, rec, rec.in_)


def test_wrong_direction() -> None:
    top, gen, rec = _pair()
    with pytest.raises(CouplingError, match=r"wrong direction.*rec\.in must be an output port"):
        top.connect(rec, rec.in_, gen, gen.out)


def test_component_coupled_to_itself() -> None:
    top, _, rec = _pair()
    with pytest.raises(CouplingError, match="rec.out -> rec.in: a component may not be coupled to itself"):
        top.connect(rec, "out", rec, "in")


def test_input_straight_to_output_of_same_coupled_model() -> None:
    top, _, _ = _pair()
    top.add_in_port("a")
    top.add_out_port("b")
    with pytest.raises(CouplingError, match="top.a -> top.b"):
        top.connect(top, "a", top, "b")


def test_duplicate_coupling() -> None:
    top, gen, rec = _pair()
    top.connect(gen, "out", rec, "in")
    with pytest.raises(CouplingError, match="already exists"):
        top.connect(gen, "out", rec, "in")


def test_type_mismatch() -> None:
    top = Coupled("top")
    src, sink = StrSource("src"), FloatSink("sink")
    top.add_components(src, sink)
    with pytest.raises(CouplingError, match="type mismatch, str values cannot enter a port of type float"):
        top.connect(src, "out", sink, "in")


def test_subtype_is_accepted() -> None:
    class BoolSource(Atomic):
        __slots__ = ()
        out = OutPort(bool)

    top = Coupled("top")
    src, sink = BoolSource("src"), Recorder("sink")
    top.add_components(src, sink)
    top.connect(src, "out", sink, "in")  # bool is an int
    assert [(c.kind, c.src.name, c.dst.name) for c in top.couplings()] == [(CouplingKind.IC, "src", "sink")]


def test_duplicate_component_names() -> None:
    top = Coupled("top")
    top.add_component(Recorder("a"))
    with pytest.raises(ModelError, match="'top' already has a component named 'a'"):
        top.add_component(Recorder("a"))


def test_component_with_two_parents() -> None:
    first, second = Coupled("first"), Coupled("second")
    shared = Recorder("shared")
    first.add_component(shared)
    with pytest.raises(ModelError, match="already a component of 'first'"):
        second.add_component(shared)


def test_coupling_a_model_outside_the_coupled_model() -> None:
    top, gen, _ = _pair()
    stranger = Recorder("stranger")
    with pytest.raises(CouplingError, match="'stranger' is neither itself nor one of its components"):
        top.connect(gen, "out", stranger, "in")


def test_duplicate_instance_port() -> None:
    top = Coupled("top")
    top.add_in_port("x")
    with pytest.raises(ModelError, match="already has an input port 'x'"):
        top.add_in_port("x")


def test_priority_must_name_every_component_once() -> None:
    top, _, _ = _pair()
    with pytest.raises(ModelError, match="must name each component once"):
        top.set_priority(["gen"])
    top.set_priority(["rec", "gen"])
    assert [c.name for c in top.components] == ["rec", "gen"]


def test_empty_name_is_refused() -> None:
    with pytest.raises(ModelError, match="non-empty string"):
        Recorder("")
