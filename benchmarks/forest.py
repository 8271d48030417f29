"""The wildfire model in both forms: bytes per cell, ignitions per second, coupled/atomic ratios.

Every measurement is a fresh interpreter (``--one KIND FORM ROWS PRECISION``), one at a time, so
that no run inherits another's heap, compiled code or caches. The fire is the paper's physics
(fuel model 1, 1-h moisture 3 %, wind 1 m/s from 0 degrees, slope 16.7 degrees, aspect 0) on a
square grid of 1 m cells, one ignition at the centre at t = 0, no report times, run until no
event remains; every cell burns.

- ``bytes``: ``firedevs.forest.run.measure_model_bytes`` (tracemalloc peak from before building to
  the end of the simulation, less the baseline, numba compilation excluded by ``warm_up``) divided
  by the cells; for the atomic form also the state's own arrays (``CellSpaceState``: one slot per
  cell, 8 bytes with float64 times, 4 with float32) and ``model_nbytes`` (with the front), from an
  untraced run after the traced one;
- ``time``: ``firedevs.forest.run.simulate`` untraced; ignitions per second = ignited cells /
  ``simulate_s`` (median of ``--repeat`` processes); RSS growth = peak resident set after the run
  less the resident set before it (coarse: allocator and page granularity, and it reads 0 when the
  run never rose above the interpreter's earlier peak).
- ``firedevs compare paper-60 --json`` (``--repeat`` times): the CLI's own time and memory ratios;
- ``hold`` (used by ``benchmarks.paper`` for the largest grid a form holds): build, simulate a
  short fire (``SHORT_FIRE_S``), peak resident set above the baseline taken after the imports and
  the one-off compilation; no result arrays are made before the peak is read.

    python -m benchmarks.forest                  # 60, 200, 600, 3000 (atomic); ~5 minutes
    python -m benchmarks.forest --huge           # and the atomic form on 10,000 x 10,000 (~2 GB)
    python -m benchmarks.forest --json forest.json
    python -m benchmarks.forest --breakdown 60   # the coupled form's memory by source line
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from benchmarks.common import (
    REPO_ROOT,
    BenchmarkError,
    format_table,
    machine,
    machine_line,
    max_rss_bytes,
    median,
    memory_available_bytes,
    rss_bytes,
    run_worker,
)

MODULE = "benchmarks.forest"
ATOMIC_SIZES = (60, 200, 600, 3000)
HUGE_SIZE = 10_000
COUPLED_SIZES = (60, 200)
COUPLED_BIG = 600
PRECISIONS = ("float64", "float32")
# Needed for the 10,000 x 10,000 runs: ~2.1 GB traced (float64), plus interpreter and numba.
HUGE_NEEDS_BYTES = 4 * 2**30
# The short fire of a ``hold`` run: long enough that the front leaves the ignition cell, short
# enough that a grid of 10^9 cells is held, not burnt (the paper's fire covers ~1 m in 60 s).
SHORT_FIRE_S = 60.0
KINDS = ("bytes", "time", "hold")


def bench_scenario(rows: int, until_s: float | None = None) -> Any:
    """The paper's fire (paper-60's physics) on a ``rows`` x ``rows`` grid, ignited at the centre,
    run to its end (``until_s`` None) or to ``until_s``."""
    from firedevs.forest.scenario import BUILTIN_SCENARIOS, Grid, Ignition

    return replace(
        BUILTIN_SCENARIOS["paper-60"],
        name=f"bench-{rows}",
        grid=Grid(rows, rows, 1.0),
        ignitions=(Ignition(rows // 2, rows // 2, 0.0),),
        report_times_s=(),
        until_s=until_s,
    )


# -- workers: one measurement in this fresh interpreter ----------------------------------------




def _cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _threads() -> int:
    with open("/proc/self/status", encoding="ascii") as handle:
        for line in handle:
            if line.startswith("Threads:"):
                return int(line.split()[1])
    return 0


def _hold(form: Any, precision: Any, rows: int) -> dict[str, Any]:
    """Build and simulate a short fire on ``rows`` x ``rows``; the peak RSS above the baseline."""
    import gc

    import numpy as np

    from firedevs.devs import Simulator
    from firedevs.forest.run import build_model
    from firedevs.forest.scenario import Form

    gc.collect()
    rss_before = rss_bytes()
    # If the imports and the compilation peaked above what they now hold, ru_maxrss cannot see a
    # model smaller than that difference: it is reported, so that a small grid's figure is read so.
    peak_hidden_below = max(0, max_rss_bytes() - rss_before)
    started = time.perf_counter()
    top, reader = build_model(bench_scenario(rows, SHORT_FIRE_S), form, precision)
    simulator = Simulator(top)
    built = time.perf_counter()
    simulator.run(until=SHORT_FIRE_S)
    finished = time.perf_counter()
    peak_above = max_rss_bytes() - rss_before
    if form is Form.ATOMIC:
        ignited = reader.state.ignited_count  # type: ignore[union-attr]
    else:
        ignited = int(np.count_nonzero(~np.isnan(reader.arrival())))
    return {
        "peak_rss_above_baseline_bytes": peak_above,
        "rss_bytes_per_cell": peak_above / (rows * rows),
        "peak_hidden_below_bytes": peak_hidden_below,
        "build_s": built - started,
        "simulate_s": finished - built,
        "ignited_cells": ignited,
        "short_fire_s": SHORT_FIRE_S,
    }


def worker(kind: str, form_name: str, rows: int, precision_name: str) -> dict[str, Any]:
    from firedevs.devs import Simulator
    from firedevs.forest.cellspace import TimePrecision
    from firedevs.forest.run import build_model, measure_model_bytes, simulate, warm_up
    from firedevs.forest.scenario import Form

    form, precision = Form(form_name), TimePrecision(precision_name)
    scenario = bench_scenario(rows)
    cells = rows * rows
    out: dict[str, Any] = {"kind": kind, "form": form_name, "precision": precision_name, "rows": rows, "cells": cells}
    started = time.perf_counter()
    if form is Form.ATOMIC:
        warm_up()  # numba from its disk cache, outside every measurement (simulate does it too)
    out["warm_up_s"] = time.perf_counter() - started
    if kind == "hold":
        out.update(_hold(form, precision, rows))
        return out
    if kind == "bytes":
        started = time.perf_counter()
        model_bytes = measure_model_bytes(scenario, form, precision)
        out.update(model_bytes=model_bytes, bytes_per_cell=model_bytes / cells, traced_run_s=time.perf_counter() - started)
        if form is Form.ATOMIC:
            top, reader = build_model(scenario, form, precision)
            Simulator(top).run()
            state = reader.state  # type: ignore[union-attr]
            arrays = state.slots.nbytes
            out.update(
                state_array_bytes_per_cell=arrays / cells,
                state_bytes_per_cell=state.model_nbytes() / cells,
                largest_front=state.largest_front,
            )
        return out
    rss_before, max_rss_before = rss_bytes(), max_rss_bytes()
    cpu_before = _cpu_s()
    result = simulate(scenario, form, precision=precision)
    cpu_s = _cpu_s() - cpu_before
    max_rss_after = max_rss_bytes()
    if result.ignited_cells != cells:
        raise BenchmarkError(f"{form_name} {rows}x{rows}: {result.ignited_cells} of {cells} cells ignited")
    out.update(
        simulate_s=result.simulate_s,
        build_s=result.build_s,
        wall_s=result.wall_s,
        ignited_cells=result.ignited_cells,
        end_time_s=result.end_time_s,
        ignitions_per_s=result.ignited_cells / result.simulate_s,
        rss_growth_bytes=max(0, max_rss_after - rss_before),
        rss_peak_raised=max_rss_after > max_rss_before,
        peak_rss_mib=max_rss_after / 2**20,
        cpu_percent=100.0 * cpu_s / result.wall_s,
        threads=_threads(),
    )
    return out


def breakdown(rows: int, top: int = 16) -> str:
    """The coupled form's memory at the end of its simulation (model alive), by source line."""
    import linecache
    import tracemalloc

    from firedevs.devs import Simulator
    from firedevs.forest.run import build_model
    from firedevs.forest.scenario import Form

    scenario = bench_scenario(rows)
    build_model(bench_scenario(3), Form.COUPLED)  # classes, caches and interned names into the baseline
    tracemalloc.start()
    model, reader = build_model(scenario, Form.COUPLED)
    simulator = Simulator(model)
    simulator.run()
    snapshot = tracemalloc.take_snapshot()
    tracemalloc.stop()
    cells = rows * rows
    stats = snapshot.statistics("lineno")
    total = sum(stat.size for stat in stats)
    header = ["file:line", "B/cell", "blocks/cell", "source"]
    table = []
    for stat in stats[:top]:
        frame = stat.traceback[0]
        name = f"{'/'.join(Path(frame.filename).parts[-2:])}:{frame.lineno}"
        source = linecache.getline(frame.filename, frame.lineno).strip()[:70]
        table.append([name, stat.size / cells, stat.count / cells, source])
    rest = total - sum(stat.size for stat in stats[:top])
    table.append(["(all other lines)", rest / cells, "", ""])
    table.append(["total held at the end", total / cells, "", ""])
    assert reader is not None and simulator is not None
    return (
        f"coupled form, {rows} x {rows}, every cell burnt: memory held at the end of the run by allocating line\n"
        + format_table(header, table)
    )


# -- the driver --------------------------------------------------------------------------------
def measure_one(kind: str, form: str, rows: int, precision: str, timeout: float) -> dict[str, Any]:
    """One measurement (``bytes``, ``time`` or ``hold``) in a fresh interpreter; progress on stderr."""
    started = time.perf_counter()
    result = run_worker(MODULE, ["--one", kind, form, str(rows), precision], timeout=timeout)
    result["process_s"] = time.perf_counter() - started
    figure = {
        "bytes": lambda: f"{result['bytes_per_cell']:9.1f} B/cell",
        "time": lambda: f"{result['ignitions_per_s']:12,.0f} ign/s",
        "hold": lambda: f"{result['rss_bytes_per_cell']:9.1f} RSS B/cell",
    }[kind]()
    print(
        f"  {kind:<5} {form:<7} {precision:<7} {rows:>6} x {rows:<6} {figure}  ({result['process_s']:.1f} s)",
        file=sys.stderr,
        flush=True,
    )
    return result


def _firedevs_command() -> list[str]:
    script = Path(sys.executable).with_name("firedevs")
    if script.exists():
        return [str(script)]
    return [sys.executable, "-c", "import sys; from firedevs.cli import main; sys.exit(main())"]


def _compare(repeat: int) -> list[dict[str, Any]]:
    runs = []
    for _ in range(repeat):
        command = [*_firedevs_command(), "compare", "paper-60", "--json"]
        done = subprocess.run(command, cwd=REPO_ROOT, capture_output=True, text=True, check=False, timeout=600)
        if done.returncode not in (0, 1) or not done.stdout.strip():
            raise BenchmarkError(f"firedevs compare paper-60 --json failed ({done.returncode}):\n{done.stderr}")
        report = json.loads(done.stdout)
        runs.append(report)
        print(f"  firedevs compare paper-60: time {report['time_ratio']:.1f}x, memory {report['memory_ratio']:.1f}x, "
              f"identical {report['identical']}", file=sys.stderr, flush=True)  # fmt: skip
    return runs




def _estimate_coupled_big(results: list[dict[str, Any]]) -> dict[str, Any] | None:
    """From the coupled form's build and simulation times at the two smaller sizes, those at 600 x 600."""
    times = {r["rows"]: r for r in results if r["kind"] == "time" and r["form"] == "coupled"}
    sizes = sorted(times)
    if len(sizes) < 2:
        return None
    small, large = times[sizes[0]], times[sizes[-1]]
    growth = (COUPLED_BIG / sizes[-1]) ** 2
    estimate: dict[str, Any] = {}
    for key in ("build_s", "simulate_s"):
        exponent = math.log(large[key] / small[key]) / math.log(large["cells"] / small["cells"])
        estimate[key] = large[key] * growth**exponent
        estimate[f"{key}_exponent"] = exponent
    return estimate


def measure_all(huge: bool, coupled_big: bool, repeat: int) -> dict[str, Any]:
    results: list[dict[str, Any]] = []
    notes: list[str] = []
    atomic_sizes = list(ATOMIC_SIZES)
    if huge:
        available = memory_available_bytes()
        if available >= HUGE_NEEDS_BYTES:
            atomic_sizes.append(HUGE_SIZE)
        else:
            notes.append(f"--huge: skipped, {available / 2**30:.1f} GiB available, {HUGE_NEEDS_BYTES / 2**30:.0f} needed")
    coupled_sizes = [*COUPLED_SIZES, *([COUPLED_BIG] if coupled_big else [])]
    configs = [("atomic", rows, precision) for rows in atomic_sizes for precision in PRECISIONS]
    configs += [("coupled", rows, "float64") for rows in coupled_sizes]
    for form, rows, precision in configs:
        timeout = 3600.0 if rows >= COUPLED_BIG and form == "coupled" else 1800.0
        results.append(measure_one("bytes", form, rows, precision, timeout))
        for _ in range(repeat):
            results.append(measure_one("time", form, rows, precision, timeout))
    estimate = None if coupled_big else _estimate_coupled_big(results)
    if estimate is not None:
        notes.append(
            f"coupled {COUPLED_BIG} x {COUPLED_BIG}: not measured (--coupled-600 to try); extrapolated from "
            f"{COUPLED_SIZES[0]} and {COUPLED_SIZES[-1]}: build ~{estimate['build_s'] / 60:.0f} min "
            f"(time ~ cells^{estimate['build_s_exponent']:.2f}), simulation ~{estimate['simulate_s']:.0f} s "
            f"(~ cells^{estimate['simulate_s_exponent']:.2f})"
        )
    compare = _compare(repeat)
    return {"machine": machine(), "repeat": repeat, "results": results, "compare": compare,
            "coupled_600_estimate": estimate, "notes": notes}  # fmt: skip


# -- tables ------------------------------------------------------------------------------------
def _group(results: list[dict[str, Any]]) -> dict[tuple[str, str, int], dict[str, Any]]:
    groups: dict[tuple[str, str, int], dict[str, Any]] = {}
    for r in results:
        group = groups.setdefault((r["form"], r["precision"], r["rows"]), {"bytes": None, "time": []})
        if r["kind"] == "bytes":
            group["bytes"] = r
        else:
            group["time"].append(r)
    return groups


def summarise(measured: dict[str, Any]) -> dict[tuple[str, str, int], dict[str, Any]]:
    summary = {}
    for key, group in _group(measured["results"]).items():
        runs, mem = group["time"], group["bytes"] or {}
        raised = [r["rss_growth_bytes"] / r["cells"] for r in runs if r["rss_peak_raised"]]
        summary[key] = {
            "cells": key[2] ** 2,
            "bytes_per_cell": mem.get("bytes_per_cell"),
            "state_array_bytes_per_cell": mem.get("state_array_bytes_per_cell"),
            "state_bytes_per_cell": mem.get("state_bytes_per_cell"),
            "rss_bytes_per_cell": median(raised) if raised else None,
            "simulate_s": median([r["simulate_s"] for r in runs]) if runs else None,
            "simulate_s_range": (min(r["simulate_s"] for r in runs), max(r["simulate_s"] for r in runs)) if runs else None,
            "build_s": median([r["build_s"] for r in runs]) if runs else None,
            "ignitions_per_s": median([r["ignitions_per_s"] for r in runs]) if runs else None,
        }
    return summary


def _or_dash(value: Any) -> Any:
    return "-" if value is None else value


def format_results(measured: dict[str, Any], command: str) -> str:
    summary = summarise(measured)
    header = ["form", "times", "grid", "cells", "model B/cell", "slot B/cell", "+front", "RSS B/cell",
              "build s", "simulate s", "ignitions/s"]  # fmt: skip
    rows = []
    for (form, precision, size), s in sorted(summary.items(), key=lambda item: (item[0][0] != "atomic", item[0][1], item[0][2])):
        rows.append([
            form, precision, f"{size}x{size}", f"{s['cells']:,}", _or_dash(s["bytes_per_cell"]),
            _or_dash(s["state_array_bytes_per_cell"]), _or_dash(s["state_bytes_per_cell"]),
            _or_dash(s["rss_bytes_per_cell"]), _or_dash(s["build_s"]), _or_dash(s["simulate_s"]),
            "-" if s["ignitions_per_s"] is None else f"{s['ignitions_per_s']:,.0f}",
        ])  # fmt: skip
    lines = [
        f"$ {command}",
        "",
        "model B/cell: measure_model_bytes / cells (tracemalloc peak, building to end of simulation, less the "
        "baseline, numba compilation apart); slot B/cell: the atomic state's one slot per cell; +front: with "
        "its front (CellSpaceState.model_nbytes); RSS B/cell: peak RSS growth of the timing "
        "process / cells ('-': the run never raised the peak); simulate s, ignitions/s (ignited cells / "
        f"simulate s): median of {measured['repeat']} untraced processes.",
        format_table(header, rows),
    ]
    c60, a60 = summary.get(("coupled", "float64", 60)), summary.get(("atomic", "float64", 60))
    ratio_rows = []
    if c60 and a60 and c60["simulate_s"] and a60["simulate_s"]:
        ratio_rows.append(["benchmarks.forest 60x60 (medians)", c60["simulate_s"] / a60["simulate_s"],
                           c60["bytes_per_cell"] / a60["bytes_per_cell"], "-"])  # fmt: skip
    for n, report in enumerate(measured["compare"], 1):
        ratio_rows.append([f"firedevs compare paper-60 --json, run {n}", report["time_ratio"], report["memory_ratio"],
                           str(report["identical"])])  # fmt: skip
    if measured["compare"]:
        ratio_rows.append(["firedevs compare paper-60 --json, median",
                           median([r["time_ratio"] for r in measured["compare"]]),
                           median([r["memory_ratio"] for r in measured["compare"]]), ""])  # fmt: skip
    lines += [
        "",
        "coupled / atomic at 60x60 (time: simulate_s; memory: bytes per cell); the paper: 8.15x and 7.1x",
        format_table(["measured by", "time ratio", "memory ratio", "identical"], ratio_rows),
    ]
    lines += [""] + [f"note: {note}" for note in measured["notes"]] + [machine_line(measured["machine"])]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--huge", action="store_true", help=f"also the atomic form on {HUGE_SIZE:,} x {HUGE_SIZE:,}")
    parser.add_argument("--coupled-600", action="store_true",
                        help="also measure the coupled form on 600 x 600 (a few minutes)")  # fmt: skip
    parser.add_argument("--repeat", type=int, default=3, help="timing processes per case (default 3)")
    parser.add_argument("--json", metavar="FILE", help="also write the raw per-run data as JSON to FILE")
    parser.add_argument("--breakdown", type=int, metavar="ROWS", help="print the coupled form's memory by source line")
    parser.add_argument("--one", nargs=4, metavar=("KIND", "FORM", "ROWS", "PRECISION"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)

    if args.one:
        kind, form, rows, precision = args.one
        if kind not in KINDS or form not in ("atomic", "coupled") or precision not in PRECISIONS:
            parser.error(f"unknown measurement {args.one}")
        print(json.dumps(worker(kind, form, int(rows), precision)))
        return 0
    if args.breakdown:
        print(f"$ python -m {MODULE} --breakdown {args.breakdown}\n" + breakdown(args.breakdown))
        return 0

    command = "python -m " + " ".join([MODULE, *(sys.argv[1:] if argv is None else argv)])
    try:
        measured = measure_all(args.huge, args.coupled_600, args.repeat)
    except (BenchmarkError, subprocess.TimeoutExpired) as error:
        print(f"FAILED: {error}", file=sys.stderr)
        return 1
    measured["command"] = command
    print(format_results(measured, command))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(measured, handle, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
