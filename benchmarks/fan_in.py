"""Fan-in: N models output at one time into one input port of one model, for growing N.

The receiver gets one bag of N values. Building it must cost O(N): the time per value should
stay flat as N grows (a bag rebuilt for every extra sender costs O(N^2), a time per value that
grows with N). Each size runs in this interpreter, best of ``--repeat``:

    python -m benchmarks.fan_in
    python -m benchmarks.fan_in --sizes 1000,4000,16000,64000 --repeat 3
    PYTHONPATH=../baseline/src python -m benchmarks.fan_in   # another checkout's kernel
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from typing import Any

from benchmarks.common import format_table

from firedevs.devs import INFINITY, Atomic, Coupled, InPort, Inputs, OutPort, Simulator


class Sender(Atomic):
    """Outputs its number once, at time 1."""

    __slots__ = ()
    out = OutPort(int)

    def __init__(self, number: int) -> None:
        super().__init__(f"s{number}", number)

    def ta(self, s: int | None) -> float:
        return 1.0 if s is not None and s >= 0 else INFINITY

    def delta_int(self, s: int) -> int:
        return -1

    def output(self, s: int) -> dict[Any, tuple[int]]:
        return {Sender.out: (s,)}


class Counter(Atomic):
    """Passive; counts the values it receives."""

    __slots__ = ()
    in_ = InPort(int, name="in")

    def __init__(self) -> None:
        super().__init__("counter", 0)

    def ta(self, s: int) -> float:
        return INFINITY

    def delta_ext(self, s: int, e: float, x: Inputs) -> int:
        return s + len(x[Counter.in_])


def run_once(senders: int) -> tuple[float, int]:
    """Seconds to simulate ``senders`` simultaneous senders into one port, and the count received."""
    top = Coupled("fan_in")
    counter = top.add_component(Counter())
    for number in range(senders):
        sender = top.add_component(Sender(number))
        top.connect(sender, "out", counter, "in")
    simulator = Simulator(top)
    started = time.perf_counter()
    simulator.run()
    return time.perf_counter() - started, counter.state


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.fan_in", description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1000,4000,16000,64000", help="comma-separated sender counts")
    parser.add_argument("--repeat", type=int, default=3, help="runs per size; the best is shown (default 3)")
    args = parser.parse_args(argv)
    sizes = [int(size) for size in args.sizes.split(",") if size]
    if not sizes or min(sizes) < 1 or args.repeat < 1:
        parser.error("sizes and repeat must be integers >= 1")
    rows = []
    for size in sizes:
        best = INFINITY
        for _ in range(args.repeat):
            seconds, received = run_once(size)
            if received != size:
                print(f"FAILED: {size} senders, the counter received {received} values", file=sys.stderr)
                return 1
            best = min(best, seconds)
        rows.append([size, best, best / size * 1e9])
    print(format_table(["senders", "simulate s", "ns per value"], rows))
    import firedevs

    print(f"firedevs from {firedevs.__file__}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
