"""The spec's section 5 as one command (``firedevs bench paper``): its Table 1 and Table 2, ours beside the paper's.

Every figure is a fresh interpreter from ``benchmarks.forest`` (its ``bytes``, ``time`` and ``hold``
workers, one copy of the measurement code), one at a time:

- model bytes per cell: ``measure_model_bytes`` / cells (what docs/performance.md defines);
- peak RSS above the interpreter's baseline (the timing process's resident-set growth);
- simulation time, with the atomic form's one-off numba compilation (``warm_up``) reported apart;
- ignitions per second, CPU use and thread count (the spec's Table 2);
- the largest square grid each form holds under ``--memory-budget-gib``: grow the grid (x4 cells a
  step, a short fire each, ``hold``) until the next size would pass the budget by the measured RSS
  bytes per cell, then run the largest side that fits for real on a short fire. The atomic form is
  measured with float32 times (its compact precision), the coupled form as it is. With ``--quick``
  nothing above the measured sizes is run: the maxima are the budget over the measured bytes per
  cell, and the output says so.

    python -m benchmarks.paper --quick          # < 3 minutes on 2 cores
    python -m benchmarks.paper                  # 60 and 600 in both forms and the maxima (long)
    python -m benchmarks.paper --json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from typing import Any

from benchmarks.common import BenchmarkError, format_table, loadavg, machine, machine_line, memory_available_bytes
from benchmarks.forest import measure_one

PAPER_ROWS = 60
BIG_ROWS = 600
QUICK_COUPLED_BIG_ROWS = 200  # --quick: the coupled form's larger grid (600 x 600 takes minutes)
GROWTH_START_ROWS = {"atomic": 2000, "coupled": 200}
HOLD_PRECISION = {"atomic": "float32", "coupled": "float64"}
# The paper's Table 1 and Table 2 (DEVSJAVA): memory in MB, times in s (the spec's "109,131" is 109.131 s).
PAPER = {
    "max_side": {"coupled": 70, "atomic": 2682},
    "memory_mb_60": {"coupled": "8.74", "atomic": "1.23"},
    "memory_mb_600": {"coupled": "Out of Memory Error", "atomic": "12"},
    "time_s_60": {"coupled": "109.131", "atomic": "13.390"},
    "heap_mb_60": {"coupled": "[2, 20]", "atomic": "[2, 8]"},
    "threads_60": {"coupled": "[9, 3500]", "atomic": "[9, 14]"},
    "cpu_percent_60": {"coupled": 100, "atomic": 100},
}
FORMS = ("coupled", "atomic")
GIB = 2**30






def _measure_grid(form: str, rows: int) -> dict[str, Any]:
    timeout = 7200.0
    return {
        "bytes": measure_one("bytes", form, rows, "float64", timeout),
        "time": measure_one("time", form, rows, "float64", timeout),
    }


def largest_grid(form: str, budget_bytes: int, start_rows: int) -> dict[str, Any]:
    """The largest square grid ``form`` holds and runs (a short fire) under ``budget_bytes`` of RSS."""
    precision = HOLD_PRECISION[form]
    steps = []
    rows = start_rows
    while True:
        step = measure_one("hold", form, rows, precision, 7200.0)
        steps.append(step)
        if step["peak_rss_above_baseline_bytes"] > budget_bytes:
            raise BenchmarkError(f"{form} {rows} x {rows} already passes the budget")
        next_rows = rows * 2
        if next_rows**2 * step["rss_bytes_per_cell"] > budget_bytes:
            break
        rows = next_rows
    side = math.isqrt(int(budget_bytes / steps[-1]["rss_bytes_per_cell"]))
    final = measure_one("hold", form, side, precision, 7200.0)
    # Bytes per cell shrink with the grid (fixed parts); one step back if the final run overshoots.
    while final["peak_rss_above_baseline_bytes"] > budget_bytes:
        side = int(side * math.sqrt(budget_bytes / final["peak_rss_above_baseline_bytes"]) * 0.99)
        final = measure_one("hold", form, side, precision, 7200.0)
    return {"side": side, "cells": side * side, "precision": precision, "measured": True,
            "steps": steps, "final": final}  # fmt: skip


def _extrapolated_max(bytes_per_cell: float, budget_bytes: int, precision: str) -> dict[str, Any]:
    side = math.isqrt(int(budget_bytes / bytes_per_cell))
    return {"side": side, "cells": side * side, "precision": precision, "measured": False,
            "from_bytes_per_cell": bytes_per_cell}  # fmt: skip


def measure_all(quick: bool, budget_gib: float) -> dict[str, Any]:
    notes: list[str] = []
    budget_bytes = int(budget_gib * GIB)
    loadavg_before = loadavg()
    coupled_big = QUICK_COUPLED_BIG_ROWS if quick else BIG_ROWS
    grids: dict[str, dict[int, dict[str, Any]]] = {form: {} for form in FORMS}
    for form, rows in (("coupled", PAPER_ROWS), ("atomic", PAPER_ROWS), ("atomic", BIG_ROWS), ("coupled", coupled_big)):
        grids[form][rows] = _measure_grid(form, rows)
    # The atomic form's compact precision at 60 x 60 too (a float32 slot per cell): its own ratio row.
    atomic32_60 = measure_one("bytes", "atomic", PAPER_ROWS, "float32", 600.0)
    maxima: dict[str, Any] = {}
    if quick:
        # Float32 for the atomic form's maximum: the bytes run of 600 x 600 in that precision.
        atomic32 = measure_one("bytes", "atomic", BIG_ROWS, "float32", 600.0)
        maxima["atomic"] = _extrapolated_max(atomic32["bytes_per_cell"], budget_bytes, "float32")
        coupled_bpc = grids["coupled"][coupled_big]["bytes"]["bytes_per_cell"]
        maxima["coupled"] = _extrapolated_max(coupled_bpc, budget_bytes, "float64")
        notes.append(
            f"--quick: the maxima are extrapolated, not run: {budget_gib:g} GiB over the model bytes per cell "
            f"measured at {BIG_ROWS} x {BIG_ROWS} (atomic, float32: {atomic32['bytes_per_cell']:.1f} B) and "
            f"{coupled_big} x {coupled_big} (coupled: {coupled_bpc:.0f} B); the coupled form's 600 x 600 is "
            "not run either"
        )
    else:
        for form in FORMS:
            maxima[form] = largest_grid(form, budget_bytes, GROWTH_START_ROWS[form])
    return {
        "quick": quick,
        "memory_budget_gib": budget_gib,
        "coupled_big_rows": coupled_big,
        "grids": {form: {str(rows): value for rows, value in by_rows.items()} for form, by_rows in grids.items()},
        "atomic_float32_60": atomic32_60,
        "maxima": maxima,
        "notes": notes,
        "loadavg_before": loadavg_before,
        "loadavg_after": loadavg(),
        "machine": machine(),
    }


def summary(measured: dict[str, Any]) -> dict[str, Any]:
    """The --json object: the issue's keys first, then everything measured."""
    grids, big = measured["grids"], str(measured["coupled_big_rows"])
    c60, a60 = grids["coupled"][str(PAPER_ROWS)], grids["atomic"][str(PAPER_ROWS)]
    return {
        "memory_ratio_60": c60["bytes"]["bytes_per_cell"] / a60["bytes"]["bytes_per_cell"],
        "time_ratio_60": c60["time"]["simulate_s"] / a60["time"]["simulate_s"],
        "bytes_per_cell_coupled": grids["coupled"][big]["bytes"]["bytes_per_cell"],
        "bytes_per_cell_coupled_rows": int(big),
        "bytes_per_cell_atomic": grids["atomic"][str(BIG_ROWS)]["bytes"]["bytes_per_cell"],
        "bytes_per_cell_atomic_rows": BIG_ROWS,
        "bytes_per_cell_coupled_60": c60["bytes"]["bytes_per_cell"],
        "bytes_per_cell_atomic_60": a60["bytes"]["bytes_per_cell"],
        "bytes_per_cell_atomic_60_float32": measured["atomic_float32_60"]["bytes_per_cell"],
        "memory_ratio_60_float32": c60["bytes"]["bytes_per_cell"] / measured["atomic_float32_60"]["bytes_per_cell"],
        "max_cells_coupled": measured["maxima"]["coupled"]["cells"],
        "max_cells_atomic": measured["maxima"]["atomic"]["cells"],
        "max_cells_measured": not measured["quick"],
        "paper": PAPER,
        **measured,
    }


def _mb(value: float) -> str:
    return f"{value / 1e6:.3f}"


def format_tables(measured: dict[str, Any], command: str) -> str:
    s = summary(measured)
    grids, big = measured["grids"], str(measured["coupled_big_rows"])
    g60 = {form: grids[form][str(PAPER_ROWS)] for form in FORMS}
    maxima = measured["maxima"]

    def max_cell(form: str) -> str:
        m = maxima[form]
        how = "measured" if m["measured"] else "extrapolated"
        return f"{m['side']:,} x {m['side']:,} ({m['precision']}, {how})"

    def memory(form: str, rows: str) -> str:
        if rows not in grids[form]:
            return "not run"
        g = grids[form][rows]
        return f"{_mb(g['bytes']['model_bytes'])} model, {_mb(g['time']['rss_growth_bytes'])} RSS"

    rows_1 = [
        ["Maximum number of simulated cells", max_cell("coupled"), max_cell("atomic"),
         f"{PAPER['max_side']['coupled']} x {PAPER['max_side']['coupled']}",
         f"{PAPER['max_side']['atomic']} x {PAPER['max_side']['atomic']}"],
        ["Used memory [MB] for 60 x 60 cells", memory("coupled", "60"), memory("atomic", "60"),
         PAPER["memory_mb_60"]["coupled"], PAPER["memory_mb_60"]["atomic"]],
        ["Used memory [MB] for 600 x 600 cells", memory("coupled", "600"), memory("atomic", "600"),
         PAPER["memory_mb_600"]["coupled"], PAPER["memory_mb_600"]["atomic"]],
        ["Simulation execution time [s] for 60 x 60", f"{g60['coupled']['time']['simulate_s']:.4f}",
         f"{g60['atomic']['time']['simulate_s']:.5f}", PAPER["time_s_60"]["coupled"], PAPER["time_s_60"]["atomic"]],
    ]  # fmt: skip
    if big != "600":
        rows_1.append([f"Used memory [MB] for {big} x {big} cells", memory("coupled", big), "", "", ""])
    ratio_rows = [
        ["memory, coupled / atomic, 60 x 60 (model bytes)", f"{s['memory_ratio_60']:.1f}", "7.1"],
        ["the same, the atomic form with float32 times", f"{s['memory_ratio_60_float32']:.1f}", "-"],
        ["time, coupled / atomic, 60 x 60 (simulate_s)", f"{s['time_ratio_60']:.1f}", "8.15"],
        [f"bytes per cell: coupled {big} x {big}, atomic 600 x 600",
         f"{s['bytes_per_cell_coupled']:.0f} / {s['bytes_per_cell_atomic']:.1f}", "-"],
    ]
    rows_2 = [
        ["Simulation execution time [s]", f"{g60['coupled']['time']['simulate_s']:.4f}",
         f"{g60['atomic']['time']['simulate_s']:.5f}", PAPER["time_s_60"]["coupled"], PAPER["time_s_60"]["atomic"]],
        ["One-off compilation [s] (numba, apart)", f"{g60['coupled']['time']['warm_up_s']:.3f}",
         f"{g60['atomic']['time']['warm_up_s']:.3f}", "-", "-"],
        ["Build [s]", f"{g60['coupled']['time']['build_s']:.4f}", f"{g60['atomic']['time']['build_s']:.5f}", "-", "-"],
        ["Used memory [MB] (model, tracemalloc peak)", _mb(g60["coupled"]["bytes"]["model_bytes"]),
         _mb(g60["atomic"]["bytes"]["model_bytes"]), PAPER["heap_mb_60"]["coupled"], PAPER["heap_mb_60"]["atomic"]],
        ["Thread count", g60["coupled"]["time"]["threads"], g60["atomic"]["time"]["threads"],
         PAPER["threads_60"]["coupled"], PAPER["threads_60"]["atomic"]],
        ["CPU usage [%] (CPU time / wall, build + run)", f"{g60['coupled']['time']['cpu_percent']:.0f}",
         f"{g60['atomic']['time']['cpu_percent']:.0f}", PAPER["cpu_percent_60"]["coupled"],
         PAPER["cpu_percent_60"]["atomic"]],
        ["Ignitions per second", f"{g60['coupled']['time']['ignitions_per_s']:,.0f}",
         f"{g60['atomic']['time']['ignitions_per_s']:,.0f}", "-", "-"],
    ]  # fmt: skip
    speed_rows = []
    for form in FORMS:
        for rows, g in sorted(grids[form].items(), key=lambda item: int(item[0])):
            t = g["time"]
            speed_rows.append([form, f"{rows} x {rows}", f"{g['bytes']['bytes_per_cell']:.1f}",
                               f"{t['rss_growth_bytes'] / t['cells']:.1f}" if t["rss_peak_raised"] else "-",
                               f"{t['build_s']:.4f}", f"{t['simulate_s']:.5f}", f"{t['ignitions_per_s']:,.0f}"])  # fmt: skip
    header = ["", "coupled (ours)", "atomic (ours)", "coupled (paper)", "atomic (paper)"]
    lines = [
        f"$ {command}",
        "",
        f"Table 1: comparison results (memory budget {measured['memory_budget_gib']:g} GiB; model = "
        "measure_model_bytes, RSS = peak resident set above the baseline)",
        format_table(header, rows_1),
        "",
        format_table(["ratio", "ours", "paper"], ratio_rows),
        "",
        "Table 2: simulation performance at 60 x 60 (the paper's figures are JVM Monitor ranges)",
        format_table(["indicator", *header[1:]], rows_2),
        "",
        "per grid (float64 times; RSS '-': the run never raised the process's peak)",
        format_table(["form", "grid", "model B/cell", "RSS B/cell", "build s", "simulate s", "ignitions/s"],
                     speed_rows),  # fmt: skip
    ]
    for form in FORMS:
        m = maxima[form]
        if m["measured"]:
            f = m["final"]
            steps = ", ".join(f"{st['rows']}: {st['rss_bytes_per_cell']:.1f}" for st in m["steps"])
            lines.append(
                f"largest {form}: {m['side']:,} x {m['side']:,} held {f['peak_rss_above_baseline_bytes'] / GIB:.2f} GiB "
                f"above baseline (build {f['build_s']:.1f} s, {f['short_fire_s']:g} s fire, "
                f"{f['ignited_cells']} cells ignited); RSS B/cell on the way: {steps}"
            )
    lines += [""] + [f"note: {note}" for note in measured["notes"]]
    lines += [f"load average before: {measured['loadavg_before']}, after: {measured['loadavg_after']}",
              machine_line(measured["machine"])]  # fmt: skip
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="under 3 minutes: maxima extrapolated, coupled 200 x 200")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout instead of the tables")
    parser.add_argument("--memory-budget-gib", type=float, default=20.0, help="the maxima's budget (default 20)")
    args = parser.parse_args(argv)
    if not args.memory_budget_gib > 0:
        parser.error(f"--memory-budget-gib: expected a positive number, got {args.memory_budget_gib}")
    available = memory_available_bytes()
    if not args.quick and args.memory_budget_gib * GIB > available - GIB:
        # A budget the machine cannot give would be measured as swapping or the OOM killer.
        parser.error(f"--memory-budget-gib {args.memory_budget_gib:g}: only {available / GIB:.1f} GiB available "
                     "now; give a budget at least 1 GiB below that (or --quick)")  # fmt: skip
    command = "firedevs bench paper " + " ".join(sys.argv[1:] if argv is None else argv)
    try:
        measured = measure_all(args.quick, args.memory_budget_gib)
    except BenchmarkError as error:
        print(f"FAILED: {error}", file=sys.stderr)
        return 1
    measured["command"] = command.strip()
    print(json.dumps(summary(measured), indent=2) if args.json else format_tables(measured, command.strip()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
