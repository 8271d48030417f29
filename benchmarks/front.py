"""The atomic form's front on a synthetic heterogeneous landscape and on a uniform one.

    firedevs bench front [--cells N] [--json] [--baseline DIR]     (from a source checkout)
    python -m benchmarks.front [--cells N] [--json] [--baseline DIR]

Both landscapes are square grids of 1 m cells with the paper's moisture and wind (1 m/s from the
north), one ignition at the centre at t = 0, run until no event remains.

- ``uniform``: the paper's fire (fuel model 1, slope 16.7 degrees, aspect 0), the uniform
  landscape as broadcast layers, as ``benchmarks.forest`` runs it;
- ``patchwork``: patches of 40 x 40 cells of the 53 burnable fuel models (Anderson 13 and Scott
  and Burgan 40), slope 0-45 degrees and aspect from smooth random fields (sums of plane waves),
  all stored as int16, as LANDFIRE stores its layers. Every cell burns.

Each case runs in a fresh interpreter (``--one CASE SIDE``): numba's first call (loading the
compiled front from its disk cache, or compiling it) is timed apart (``compile_s``), as are the
landscape's synthesis (``landscape_s``) and the model's build (``build_s``: site classes, rates
tables, per-cell arrays). Ignitions per second = cells ignited / ``simulate_s``; on a shared
machine ``ignitions_per_cpu_s`` (over the process's CPU time while it simulates) is the steadier
figure, since other processes' load stretches the wall time but not the CPU time.
``bytes_per_cell`` is the model's own state (``CellSpaceState.model_nbytes``: one slot per cell,
the front at its largest capacity) over the cells;
the class index (the model's landscape layer), the scenario's layers and the Rothermel model's
rates table are reported apart.

``--baseline DIR``: a checkout of the code before per-cell rates (with its own ``.venv``) runs
the uniform case too, through its own ``benchmarks.forest`` worker, in the same run.

Default sizes: 4 x 10^6 and 10^8 cells (the latter needs ~3 GB and a few minutes per case).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.common import BenchmarkError, format_table, machine, machine_line, run_worker

MODULE = "benchmarks.front"
DEFAULT_CELLS = (4_000_000, 100_000_000)
CASES = ("uniform", "patchwork")
PATCH_CELLS = 40
_WAVES = 6
_CHUNK_ROWS = 512


def _field(side: int, rng: np.random.Generator, rows: slice) -> np.ndarray:
    """A smooth random field in [-1, 1] on the rows ``rows`` of a ``side`` x ``side`` grid: a sum of
    plane waves with wavelengths of 200 to 2,000 cells, each split as sin(a r + b c + p) =
    sin(a r + p) cos(b c) + cos(a r + p) sin(b c) so that a chunk costs two outer products per wave."""
    r = np.arange(rows.start, rows.stop, dtype=np.float64)
    c = np.arange(side, dtype=np.float64)
    total = np.zeros((r.size, side))
    for a, b, phase, weight in rng.uniform((-0.03, -0.03, 0.0, 0.5), (0.03, 0.03, 2 * math.pi, 1.0), (_WAVES, 4)):
        total += weight * (np.multiply.outer(np.sin(a * r + phase), np.cos(b * c))
                           + np.multiply.outer(np.cos(a * r + phase), np.sin(b * c)))  # fmt: skip
    return total / _WAVES


def synthetic_landscape(side: int, seed: int = 0) -> Any:
    """Fuel patches of the 53 burnable models, slope 0-45 degrees and aspect 0-359 degrees, int16."""
    from firedevs.fire import FUEL_MODELS
    from firedevs.gis import Landscape, SlopeUnits

    codes = np.array([code for code, model in FUEL_MODELS.items() if model.burnable], dtype=np.int16)
    rng = np.random.default_rng(seed)
    patches = -(-side // PATCH_CELLS)
    coarse = codes[rng.integers(0, codes.size, size=(patches, patches))]
    fuel = np.repeat(np.repeat(coarse, PATCH_CELLS, axis=0), PATCH_CELLS, axis=1)[:side, :side].copy()
    slope = np.empty((side, side), dtype=np.int16)
    aspect = np.empty((side, side), dtype=np.int16)
    # One generator per field, so that chunks draw the same waves.
    seeds = rng.integers(0, 2**32, size=3)
    for start in range(0, side, _CHUNK_ROWS):
        rows = slice(start, min(start + _CHUNK_ROWS, side))
        height = _field(side, np.random.default_rng(seeds[0]), rows)
        slope[rows] = np.clip(np.rint(22.5 + 22.5 * height * 1.6), 0, 45)
        east = _field(side, np.random.default_rng(seeds[1]), rows)
        north = _field(side, np.random.default_rng(seeds[2]), rows)
        aspect[rows] = np.rint(np.degrees(np.arctan2(east, north))).astype(np.int16) % 360
    return Landscape(fuel=fuel, slope=slope, aspect_deg=aspect, slope_units=SlopeUnits.DEGREES, cell_size_m=1.0)


def bench_scenario(case: str, side: int) -> Any:
    from dataclasses import replace

    from firedevs.forest.scenario import BUILTIN_SCENARIOS, Grid, Ignition

    paper = BUILTIN_SCENARIOS["paper-60"]
    common = dict(name=f"front-{case}-{side}", ignitions=(Ignition(side // 2, side // 2, 0.0),), report_times_s=(),
                  until_s=None)  # fmt: skip
    if case == "uniform":
        return replace(paper, grid=Grid(side, side, 1.0), **common)
    return replace(paper, grid=None, fuel_model=None, terrain=None, landscape=synthetic_landscape(side), **common)


def _layer_bytes(array: np.ndarray) -> int:
    return 0 if any(stride == 0 for stride in array.strides) else int(array.nbytes)


def worker(case: str, side: int) -> dict[str, Any]:
    """One case in this fresh interpreter."""
    import resource

    from firedevs.devs import Simulator
    from firedevs.forest.run import build_model, warm_up
    from firedevs.forest.scenario import Form

    started = time.perf_counter()
    warm_up()
    compile_s = time.perf_counter() - started
    started = time.perf_counter()
    scenario = bench_scenario(case, side)
    landscape = scenario.cell_landscape()
    landscape_s = time.perf_counter() - started
    started = time.perf_counter()
    top, reader = build_model(scenario, Form.ATOMIC)
    build_s = time.perf_counter() - started
    started, cpu_started = time.perf_counter(), time.process_time()
    Simulator(top).run()
    simulate_s = time.perf_counter() - started
    simulate_cpu_s = time.process_time() - cpu_started
    state = reader.state  # type: ignore[union-attr]
    cells = side * side
    ignited = state.ignited_count
    if ignited != cells:
        raise BenchmarkError(f"{case} {side}x{side}: {ignited} of {cells} cells ignited")
    rates = state.landscape_rates
    per_cell = state.slots.nbytes
    kept_distances, kept_done = state.tables[2:4]
    front = sum(array.nbytes for array in (*state.heap, *state.smoulder, kept_distances, kept_done))
    return {
        "case": case,
        "side": side,
        "cells": cells,
        "compile_s": compile_s,
        "landscape_s": landscape_s,
        "build_s": build_s,
        "simulate_s": simulate_s,
        "ignited_cells": ignited,
        "ignitions_per_s": ignited / simulate_s,
        "simulate_cpu_s": simulate_cpu_s,
        "ignitions_per_cpu_s": ignited / simulate_cpu_s,
        "bytes_per_cell": state.model_nbytes() / cells,
        "per_cell_state_bytes_per_cell": per_cell / cells,
        "front_bytes": front,
        "class_index_bytes_per_cell": _layer_bytes(state.classes) / cells,
        "landscape_layers_bytes_per_cell": sum(_layer_bytes(layer) for layer in
                                               (landscape.fuel, landscape.slope, landscape.aspect_deg)) / cells,
        "site_classes": rates.class_count,
        "rates_table_bytes": int(rates.rates_mps.nbytes + rates.head_fire.nbytes),
        "largest_front_cells": state.largest_front,
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }  # fmt: skip


def baseline_uniform(directory: Path, side: int) -> dict[str, Any]:
    """The uniform case with the code in ``directory`` (its own venv and ``benchmarks.forest`` worker)."""
    python = directory / ".venv" / "bin" / "python"
    command = [str(python), "-m", "benchmarks.forest", "--one", "time", "atomic", str(side), "float64"]
    done = subprocess.run(command, cwd=directory, capture_output=True, text=True, check=False, timeout=3600)
    if done.returncode != 0:
        raise BenchmarkError(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    result: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    commit = subprocess.run(["git", "-C", str(directory), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True, check=False).stdout.strip()  # fmt: skip
    return {"commit": commit, "side": side, "cells": side * side, "ignitions_per_s": result["ignitions_per_s"],
            "simulate_s": result["simulate_s"]}  # fmt: skip


def measure(cells: Sequence[int], baseline: Path | None) -> dict[str, Any]:
    runs: dict[str, dict[str, Any]] = {}
    for count in cells:
        side = math.isqrt(count)
        entry: dict[str, Any] = {}
        for case in CASES:
            print(f"front {case} {side}x{side}...", file=sys.stderr, flush=True)
            entry[case] = run_worker(MODULE, ["--one", case, str(side)], timeout=3600)
        if baseline is not None:
            print(f"baseline uniform {side}x{side}...", file=sys.stderr, flush=True)
            entry["baseline_uniform"] = baseline_uniform(baseline, side)
        runs[str(side * side)] = entry
    largest = runs[str(math.isqrt(max(cells)) ** 2)]
    return {"machine": machine(), **largest, "by_cells": runs}


def format_report(measured: dict[str, Any]) -> str:
    header = ["cells", "case", "M ign/s", "M ign/CPU s", "B/cell state", "B/cell class idx", "classes", "largest front",
              "compile s", "build s", "simulate s", "peak RSS MiB"]  # fmt: skip
    rows = []
    for entry in measured["by_cells"].values():
        for case in CASES:
            run = entry[case]
            rows.append([f"{run['cells']:,}", case, f"{run['ignitions_per_s'] / 1e6:.2f}",
                         f"{run['ignitions_per_cpu_s'] / 1e6:.2f}", f"{run['bytes_per_cell']:.3f}",
                         f"{run['class_index_bytes_per_cell']:.0f}", run["site_classes"],
                         f"{run['largest_front_cells']:,}", f"{run['compile_s']:.2f}", f"{run['build_s']:.1f}",
                         f"{run['simulate_s']:.1f}", f"{run['peak_rss_mib']:.0f}"])  # fmt: skip
        if "baseline_uniform" in entry:
            base = entry["baseline_uniform"]
            rows.append([f"{base['cells']:,}", f"uniform @ {base['commit']}", f"{base['ignitions_per_s'] / 1e6:.2f}",
                         "", "", "", "", "", "", "", f"{base['simulate_s']:.1f}", ""])  # fmt: skip
    return machine_line(measured["machine"]) + "\n" + format_table(header, rows)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.front", description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, action="append", help="cells of the square grid (repeatable; "
                        "default 4,000,000 and 100,000,000)")  # fmt: skip
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.add_argument("--baseline", type=Path, help="a checkout of older code to run the uniform case with too")
    parser.add_argument("--one", nargs=2, metavar=("CASE", "SIDE"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        case, side = args.one
        if case not in CASES:
            parser.error(f"--one: CASE must be one of {CASES}, got {case!r}")
        print(json.dumps(worker(case, int(side))))
        return 0
    cells = tuple(args.cells) if args.cells else DEFAULT_CELLS
    if any(count < 9 for count in cells):
        parser.error(f"--cells: each must be at least 9 (a 3 x 3 grid), got {min(cells)}")
    if args.baseline is not None and not (args.baseline / ".venv" / "bin" / "python").exists():
        parser.error(f"--baseline: {args.baseline} has no .venv/bin/python")
    measured = measure(cells, args.baseline)
    print(json.dumps(measured) if args.json else format_report(measured))
    return 0


if __name__ == "__main__":
    sys.exit(main())
