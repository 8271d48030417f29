"""Small models shared by the kernel tests (and by the CLI's, which name them as MODULE:FACTORY)."""

from __future__ import annotations

from typing import Any

from firedevs.devs import INFINITY, Atomic, Coupled, InPort, Inputs, OutPort


class Generator(Atomic):
    """Emits 0, 1, 2, ... on ``out`` every ``period``, ``count`` times, then passivates."""

    __slots__ = ("period", "count")
    out = OutPort(int)

    def __init__(self, name: str, period: float = 1.0, count: int = 3, first: float | None = None) -> None:
        super().__init__(name, (0, period if first is None else first))
        self.period = period
        self.count = count

    def ta(self, s: tuple[int, float]) -> float:
        return s[1] if s[0] < self.count else INFINITY

    def delta_int(self, s: tuple[int, float]) -> tuple[int, float]:
        return (s[0] + 1, self.period)

    def output(self, s: tuple[int, float]) -> dict:
        return {self.out: [s[0]]}


class Recorder(Atomic):
    """Passive; remembers every (elapsed, bag) it receives. Relays what it gets on ``out`` after ``delay``."""

    __slots__ = ("delay", "log")
    in_ = InPort(int, name="in")
    out = OutPort(int)

    def __init__(self, name: str, delay: float = INFINITY) -> None:
        super().__init__(name, ())
        self.delay = delay
        self.log: list[tuple[float, Any]] = []

    def ta(self, s: tuple) -> float:
        return self.delay if s else INFINITY

    def delta_int(self, s: tuple) -> tuple:
        return ()

    def delta_ext(self, s: tuple, e: float, x: Inputs) -> tuple:
        self.log.append((e, list(x[self.in_])))
        return tuple(x[self.in_])

    def output(self, s: tuple) -> dict:
        return {self.out: list(s)}


def nested() -> Coupled:
    """top holds mid (a generator and a relay ``rec``) and a ``sink``; couplings of every kind, at both levels."""
    top, mid = Coupled("top"), Coupled("mid")
    gen, rec, sink = Generator("gen"), Recorder("rec"), Recorder("sink")
    mid.add_components(gen, rec)
    mid.add_in_port("in", int)
    mid.add_out_port("out", int)
    mid.add_out_port("tick", int)
    mid.connect(mid, "in", rec, "in")  # EIC
    mid.connect(gen, "out", rec, "in")  # IC
    mid.connect(rec, "out", mid, "out")  # EOC
    mid.connect(gen, "out", mid, "tick")  # EOC, fan-out with the IC
    top.add_components(mid, sink)
    top.add_in_port("in", int)
    top.add_out_port("out", int)
    top.connect(top, "in", mid, "in")  # EIC into a coupled component
    top.connect(mid, "out", sink, "in")  # IC from a coupled component
    top.connect(mid, "tick", top, "out")  # EOC from a coupled component
    return top


def pipeline() -> Coupled:
    """top: gen (2 values, period 1) -> sub.rec, which relays after 0.5 to top's output ``out``."""
    top, sub = Coupled("top"), Coupled("sub")
    gen, rec = Generator("gen", period=1.0, count=2), Recorder("rec", delay=0.5)
    sub.add_component(rec)
    sub.add_in_port("in", int)
    sub.add_out_port("out", int)
    sub.connect(sub, "in", rec, "in")
    sub.connect(rec, "out", sub, "out")
    top.add_components(gen, sub)
    top.add_out_port("out", int)
    top.connect(gen, "out", sub, "in")
    top.connect(sub, "out", top, "out")
    return top


# The run of pipeline(), worked by hand: gen fires at 1 and 2, rec relays at 1.5 and 2.5.
PIPELINE_TRACE = [
    {"time": 1.0, "step": 0, "kind": "output", "model": "top.gen", "detail": ["out", [0]]},
    {"time": 1.0, "step": 0, "kind": "internal", "model": "top.gen", "detail": [1, 1.0]},
    {"time": 1.0, "step": 0, "kind": "external", "model": "top.sub.rec", "detail": [0]},
    {"time": 1.5, "step": 0, "kind": "output", "model": "top.sub.rec", "detail": ["out", [0]]},
    {"time": 1.5, "step": 0, "kind": "internal", "model": "top.sub.rec", "detail": []},
    {"time": 2.0, "step": 0, "kind": "output", "model": "top.gen", "detail": ["out", [1]]},
    {"time": 2.0, "step": 0, "kind": "internal", "model": "top.gen", "detail": [2, 1.0]},
    {"time": 2.0, "step": 0, "kind": "external", "model": "top.sub.rec", "detail": [1]},
    {"time": 2.5, "step": 0, "kind": "output", "model": "top.sub.rec", "detail": ["out", [1]]},
    {"time": 2.5, "step": 0, "kind": "internal", "model": "top.sub.rec", "detail": []},
]
