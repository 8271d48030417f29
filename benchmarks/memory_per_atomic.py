"""Measured memory per atomic model, firedevs.devs and xdevs 3.0.0.

Each figure comes from a fresh interpreter (``--worker``) that imports everything, collects
garbage, takes a baseline, builds the model, collects again and measures, then builds the
simulator and measures once more. Two ways of measuring, each in its own interpreter:

- ``tracemalloc``: bytes Python allocated and still holds (exact, allocator overhead excluded);
- ``rss``: growth of the resident set (``/proc/self/statm``), which includes the allocator's
  overhead and free lists; coarser, but what the machine pays.

Models (N atomics, all components of one coupled model):

- ``cell``: a minimal atomic (one input and one output port, passive), no couplings;
- ``ring``: the same, each output coupled to the next cell's input (N couplings);
- ``grid-cells``: the benchmark grid cell (1 input, 8 output ports) on a square grid, uncoupled;
- ``grid``: the same with its Moore-neighbourhood couplings (about 8 per cell).

xdevs checks each new coupling with a linear search of the component list, so coupling N models
costs O(N**2); its coupled models are therefore measured at a smaller N (``--xdevs-coupled-n``).

    python -m benchmarks.memory_per_atomic
    python -m benchmarks.memory_per_atomic --n 100000 --xdevs-coupled-n 10000 --json memory.json
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import sys
import tracemalloc
from collections.abc import Callable, Sequence
from typing import Any

from firedevs.devs import INFINITY, Atomic, Coupled, InPort, Inputs, OutPort, Outputs

from benchmarks.common import BenchmarkError, format_table, machine, machine_line, rss_bytes, run_worker

MODULE = "benchmarks.memory_per_atomic"
SIMULATORS = ("firedevs", "xdevs")
MODELS = ("cell", "ring", "grid-cells", "grid")
MODES = ("tracemalloc", "rss")


class MinimalCell(Atomic):
    """The smallest useful firedevs atomic model: one input and one output port, passive."""

    __slots__ = ()
    i_in = InPort(int)
    o_out = OutPort(int)

    def __init__(self, name: str) -> None:
        super().__init__(name, 0)

    def ta(self, s: int) -> float:
        return INFINITY if s == 0 else 0.0

    def delta_int(self, s: int) -> int:
        return 0

    def delta_ext(self, s: int, e: float, x: Inputs) -> int:
        return 1

    def output(self, s: int) -> Outputs:
        return {MinimalCell.o_out: (0,)}


def grid_side(n: int) -> int:
    """The side of the square grid closest to ``n`` cells."""
    return max(1, round(math.sqrt(n)))


# -- builders: (model, atomics, couplings) -----------------------------------------------------
def _firedevs_cells(n: int, ring: bool) -> tuple[Any, int, int]:
    top = Coupled("cells")
    cells = [MinimalCell(f"c{i}") for i in range(n)]
    for cell in cells:
        top.add_component(cell)
    if ring:
        for i, cell in enumerate(cells):
            top.connect(cell, MinimalCell.o_out, cells[(i + 1) % n], MinimalCell.i_in)
    return top, n, n if ring else 0


def _xdevs_cells(n: int, ring: bool) -> tuple[Any, int, int]:
    from xdevs.models import Coupled as XCoupled

    from benchmarks.xdevs_models import MinimalCell as XMinimalCell

    top = XCoupled("cells")
    cells = [XMinimalCell(f"c{i}") for i in range(n)]
    for cell in cells:
        top.add_component(cell)
    if ring:
        for i, cell in enumerate(cells):
            top.add_coupling(cell.o_out, cells[(i + 1) % n].i_in)
    return top, n, n if ring else 0


def _grid(simulator: str, n: int, couple: bool) -> tuple[Any, int, int]:
    from benchmarks.grid_spec import coupling_count

    side = grid_side(n)
    if simulator == "firedevs":
        from benchmarks.firedevs_grid import build_grid
    else:
        from benchmarks.xdevs_models import build_grid  # type: ignore[assignment]
    model = build_grid(side, side, couple=couple)
    # The seeder is one more atomic (and one more coupling): counted, it changes nothing visible.
    return model, side * side + 1, coupling_count(side, side) + 1 if couple else 0


def _builder(simulator: str, model: str) -> Callable[[int], tuple[Any, int, int]]:
    if model in ("cell", "ring"):
        cells = _firedevs_cells if simulator == "firedevs" else _xdevs_cells
        return lambda n: cells(n, model == "ring")
    return lambda n: _grid(simulator, n, model == "grid")


def _make_simulator(simulator: str, model: Any) -> Any:
    if simulator == "firedevs":
        from firedevs.devs import Simulator

        return Simulator(model)
    from xdevs.sim import Coordinator

    coordinator = Coordinator(model)
    coordinator.initialize()
    return coordinator


# -- the worker --------------------------------------------------------------------------------


def worker(simulator: str, model_name: str, n: int, mode: str) -> dict[str, Any]:
    build = _builder(simulator, model_name)
    # Import everything the build needs, so that the baseline excludes modules and classes.
    if simulator == "xdevs":
        import xdevs.sim  # noqa: F401
    build(2)
    _make_simulator(simulator, build(2)[0])

    if mode == "tracemalloc":
        tracemalloc.start()

        def measure() -> int:
            gc.collect()
            return tracemalloc.get_traced_memory()[0]

    else:

        def measure() -> int:
            gc.collect()
            return rss_bytes()

    base = measure()
    model, atomics, couplings = build(n)
    after_model = measure()
    sim = _make_simulator(simulator, model)
    after_simulator = measure()
    assert sim is not None and model is not None  # both alive until measured
    return {
        "simulator": simulator,
        "model": model_name,
        "mode": mode,
        "n": n,
        "atomics": atomics,
        "couplings": couplings,
        "model_bytes": after_model - base,
        "simulator_bytes": after_simulator - after_model,
        "model_bytes_per_atomic": (after_model - base) / atomics,
        "with_simulator_bytes_per_atomic": (after_simulator - base) / atomics,
    }


# -- the driver --------------------------------------------------------------------------------
def measure_all(n: int, xdevs_coupled_n: int, progress: bool = True) -> dict[str, Any]:
    results: list[dict[str, Any]] = []
    for model in MODELS:
        for simulator in SIMULATORS:
            size = xdevs_coupled_n if simulator == "xdevs" and model in ("ring", "grid") else n
            for mode in MODES:
                result = run_worker(MODULE, ["--worker", simulator, model, str(size), mode])
                results.append(result)
                if progress:
                    print(
                        f"  {simulator:<8} {model:<10} N={result['atomics']:>7} {mode:<11} "
                        f"{result['model_bytes_per_atomic']:8.1f} B/atomic",
                        file=sys.stderr,
                        flush=True,
                    )
    return {"machine": machine(), "results": results}


def _find(results: list[dict[str, Any]], simulator: str, model: str, mode: str) -> dict[str, Any]:
    for result in results:
        if (result["simulator"], result["model"], result["mode"]) == (simulator, model, mode):
            return result
    raise BenchmarkError(f"no result for {simulator} {model} {mode}")


def format_memory(measured: dict[str, Any]) -> str:
    results = measured["results"]
    header = [
        "simulator",
        "model",
        "atomics",
        "couplings",
        "B/atomic",
        "B/atomic +sim",
        "B/coupling",
        "RSS B/atomic",
        "RSS +sim",
    ]
    rows = []
    uncoupled = {"ring": "cell", "grid": "grid-cells"}
    for simulator in SIMULATORS:
        for model in MODELS:
            traced = _find(results, simulator, model, "tracemalloc")
            rss = _find(results, simulator, model, "rss")
            per_coupling: Any = ""
            if model in uncoupled and traced["couplings"]:
                base = _find(results, simulator, uncoupled[model], "tracemalloc")
                extra = traced["model_bytes_per_atomic"] - base["model_bytes_per_atomic"]
                per_coupling = extra * traced["atomics"] / traced["couplings"]
            rows.append(
                [
                    simulator,
                    model,
                    traced["atomics"],
                    traced["couplings"],
                    traced["model_bytes_per_atomic"],
                    traced["with_simulator_bytes_per_atomic"],
                    per_coupling,
                    rss["model_bytes_per_atomic"],
                    rss["with_simulator_bytes_per_atomic"],
                ]
            )
    title = (
        "memory per atomic model, bytes (tracemalloc, and RSS growth in a separate interpreter); "
        "+sim: after building the simulator too; B/coupling: extra bytes per coupling over the uncoupled model"
    )
    return title + "\n" + format_table(header, rows) + "\n" + machine_line(measured["machine"])


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=100_000, help="atomic models per measurement (default 100000)")
    parser.add_argument(
        "--xdevs-coupled-n", type=int, default=10_000, help="atomics in xdevs's coupled cases (ring, grid; default 10000)"
    )
    parser.add_argument("--json", metavar="PATH", help="also write the measurements as JSON to PATH")
    parser.add_argument("--worker", nargs=4, metavar=("SIMULATOR", "MODEL", "N", "MODE"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)

    if args.worker:
        simulator, model, n, mode = args.worker
        if simulator not in SIMULATORS or model not in MODELS or mode not in MODES:
            parser.error(f"unknown worker {args.worker}")
        print(json.dumps(worker(simulator, model, int(n), mode)))
        return 0

    try:
        measured = measure_all(args.n, args.xdevs_coupled_n)
    except BenchmarkError as error:
        print(f"FAILED: {error}", file=sys.stderr)
        return 1
    measured["n"] = args.n
    measured["xdevs_coupled_n"] = args.xdevs_coupled_n
    print(format_memory(measured))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(measured, handle, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
