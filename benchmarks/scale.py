"""How the atomic form's cost grows with the burned area (``firedevs bench scale``): 10^4 to 10^8 cells.

Each size and landscape is ``benchmarks.front``'s worker (one copy of the measurement) in a fresh
interpreter: ``uniform`` (the paper's fire, broadcast layers) and ``patchwork`` (53 fuel models,
slope and aspect fields, int16 layers), every cell burnt. Time is the simulation alone (the
one-off compilation, the landscape's synthesis and the build apart); memory is the model's own
state per cell and the process's peak RSS.

10^9 cells (``--billion``): the uniform fire with float32 times (``benchmarks.forest``'s time
worker), run only when the memory available now covers the estimate (state 5 B/cell, the
result's float64 arrival array 8 B/cell, 2 GiB for the interpreter and the front); otherwise the
output says what it needed and what there was.

    python -m benchmarks.scale [--max-cells 100000000] [--billion] [--json] [--plot scale.png]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from benchmarks.common import (
    BenchmarkError,
    format_table,
    loadavg,
    machine,
    machine_line,
    memory_available_bytes,
    run_worker,
)
from benchmarks.forest import measure_one

FRONT_MODULE = "benchmarks.front"
CASES = ("uniform", "patchwork")
DECADES = (4, 5, 6, 7, 8)
BILLION = 10**9
# --billion's estimate per cell: the float32 slot (4 B) and the result's float64 arrivals (8 B).
BILLION_BYTES_PER_CELL = 12
BILLION_MARGIN_BYTES = 2 * 2**30
GIB = 2**30


def measure_all(max_cells: int, billion: bool) -> dict[str, Any]:
    loadavg_before = loadavg()
    runs = []
    for decade in DECADES:
        if 10**decade > max_cells:
            break
        side = math.isqrt(10**decade)
        for case in CASES:
            result = run_worker(FRONT_MODULE, ["--one", case, str(side)], timeout=7200.0)
            runs.append(result)
            print(f"  {case:<9} {side:>6} x {side:<6} {result['ignitions_per_s']:12,.0f} ign/s "
                  f"({result['simulate_s']:.2f} s)", file=sys.stderr, flush=True)  # fmt: skip
    notes = []
    billion_run = None
    if billion:
        side = math.isqrt(BILLION)
        needed = side * side * BILLION_BYTES_PER_CELL + BILLION_MARGIN_BYTES
        available = memory_available_bytes()
        if available >= needed:
            billion_run = measure_one("time", "atomic", side, "float32", 7200.0)
        else:
            notes.append(f"10^9 cells (float32, uniform) not run: needs ~{needed / GIB:.1f} GiB, "
                         f"{available / GIB:.1f} GiB available now")  # fmt: skip
    return {"runs": runs, "billion": billion_run, "notes": notes, "loadavg_before": loadavg_before,
            "loadavg_after": loadavg(), "machine": machine()}  # fmt: skip


def format_scale(measured: dict[str, Any], command: str) -> str:
    header = ["landscape", "cells", "classes", "simulate s", "ignitions/s", "ns/ignition", "model B/cell",
              "peak RSS MiB", "build s", "compile s"]  # fmt: skip
    rows = [[r["case"], f"{r['cells']:,}", r["site_classes"], f"{r['simulate_s']:.4f}", f"{r['ignitions_per_s']:,.0f}",
             f"{1e9 / r['ignitions_per_s']:.0f}", f"{r['bytes_per_cell']:.2f}", f"{r['peak_rss_mib']:.0f}",
             f"{r['build_s']:.3f}", f"{r['compile_s']:.2f}"] for r in measured["runs"]]  # fmt: skip
    b = measured["billion"]
    if b is not None:
        rows.append(["uniform f32", f"{b['cells']:,}", 1, f"{b['simulate_s']:.2f}", f"{b['ignitions_per_s']:,.0f}",
                     f"{1e9 / b['ignitions_per_s']:.0f}", "-", f"{b['peak_rss_mib']:.0f}", f"{b['build_s']:.3f}",
                     f"{b['warm_up_s']:.2f}"])  # fmt: skip
    lines = [f"$ {command}", "",
             "the atomic form, every cell burnt; model B/cell: CellSpaceState.model_nbytes / cells",
             format_table(header, rows), ""]  # fmt: skip
    lines += [f"note: {note}" for note in measured["notes"]]
    lines += [f"load average before: {measured['loadavg_before']}, after: {measured['loadavg_after']}",
              machine_line(measured["machine"])]  # fmt: skip
    return "\n".join(lines)


def plot(measured: dict[str, Any], path: Path) -> None:
    """Simulation time and peak RSS against cells, log-log, one line per landscape."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (time_axes, memory_axes) = plt.subplots(1, 2, figsize=(10, 4))
    for case in CASES:
        runs = [r for r in measured["runs"] if r["case"] == case]
        cells = [r["cells"] for r in runs]
        time_axes.loglog(cells, [r["simulate_s"] for r in runs], "o-", label=case)
        memory_axes.loglog(cells, [r["peak_rss_mib"] for r in runs], "o-", label=case)
    time_axes.set(xlabel="cells (all burnt)", ylabel="simulation time (s)", title="time")
    memory_axes.set(xlabel="cells (all burnt)", ylabel="peak RSS (MiB)", title="memory")
    for axes in (time_axes, memory_axes):
        axes.grid(True, which="both", alpha=0.3)
        axes.legend()
    figure.suptitle("firedevs atomic form: cost against burned area")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-cells", type=int, default=10**8, help="largest grid, cells (default 10^8)")
    parser.add_argument("--billion", action="store_true", help="also 10^9 cells, float32, if memory allows")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.add_argument("--plot", type=Path, metavar="FILE.png", help="write the log-log plot to FILE.png")
    args = parser.parse_args(argv)
    if args.max_cells < 10**DECADES[0]:
        parser.error(f"--max-cells: expected at least {10**DECADES[0]}, got {args.max_cells}")
    if args.plot is not None and args.plot.suffix.lower() != ".png":
        parser.error(f"--plot: expected a .png file, got {args.plot}")
    try:
        measured = measure_all(args.max_cells, args.billion)
    except BenchmarkError as error:
        print(f"FAILED: {error}", file=sys.stderr)
        return 1
    command = "firedevs bench scale " + " ".join(sys.argv[1:] if argv is None else argv)
    if args.plot is not None:
        plot(measured, args.plot)
    print(json.dumps(measured, indent=2) if args.json else format_scale(measured, command.strip()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
