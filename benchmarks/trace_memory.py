"""Peak memory of a run traced to a file by ``TraceWriter``, against the same run untraced and
traced into a list by ``TraceRecorder``: the writer's memory must not grow with the run.

The model: a generator sending one value every 0.25 s to a passive sink (three trace records a
step); the trace goes to ``os.devnull``, so that only the writer's own memory is measured.
Peaks are ``tracemalloc``'s (bytes Python allocated, allocator overhead excluded), each from its
own ``start()``.

    python -m benchmarks.trace_memory
    python -m benchmarks.trace_memory --steps 10000 100000 1000000
"""

from __future__ import annotations

import argparse
import os
import tracemalloc
from collections.abc import Callable, Sequence
from typing import Any

from firedevs.devs import (
    INFINITY,
    Atomic,
    Coupled,
    InPort,
    Inputs,
    OutPort,
    Outputs,
    Simulator,
    TraceRecorder,
    TraceWriter,
)


class Ticker(Atomic):
    """Sends its count every 0.25 s, ``steps`` times."""

    out = OutPort(int)

    def __init__(self, steps: int) -> None:
        super().__init__("ticker", 0)
        self.steps = steps

    def ta(self, s: int) -> float:
        return 0.25 if s < self.steps else INFINITY

    def delta_int(self, s: int) -> int:
        return s + 1

    def output(self, s: int) -> Outputs:
        return {self.out: (s,)}


class Sink(Atomic):
    """Passive; forgets what it receives."""

    in_ = InPort(int, name="in")

    def __init__(self) -> None:
        super().__init__("sink", 0)

    def ta(self, s: int) -> float:
        return INFINITY

    def delta_ext(self, s: int, e: float, x: Inputs) -> int:
        return s


def _model(steps: int) -> Coupled:
    top = Coupled("top")
    ticker, sink = Ticker(steps), Sink()
    top.add_components(ticker, sink)
    top.connect(ticker, ticker.out, sink, sink.in_)
    return top


def _peak_kib(steps: int, tracer: Callable[[Any], None] | None) -> float:
    tracemalloc.start()
    Simulator(_model(steps), tracer=tracer).run()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 1024


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    args = parser.parse_args(argv)
    print(f"{'steps':>9} {'records':>9} {'untraced KiB':>13} {'TraceWriter KiB':>16} {'TraceRecorder KiB':>18}")
    for steps in args.steps:
        with TraceWriter(os.devnull) as trace:
            writer = _peak_kib(steps, trace)
        untraced = _peak_kib(steps, None)
        recorder = _peak_kib(steps, TraceRecorder())
        print(f"{steps:>9} {trace.written:>9} {untraced:>13.1f} {writer:>16.1f} {recorder:>18.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
