"""The same fire on the systems a user would pick instead (``firedevs bench peers``), side by side.

The fire is ``benchmarks.forest.bench_scenario`` (the paper's physics) on ``--rows`` x ``--rows``
1 m cells, one ignition at the centre, run to the time firedevs's atomic form ends (every cell
burnt). Each system runs in its own fresh interpreter, one after another:

- ``firedevs_atomic``, ``firedevs_coupled``: ``firedevs.forest.run.simulate``;
- ``xdevs``: a coupled grid of cells on PyPI xdevs (one atomic per cell, 8 output ports, a coupling
  to each neighbour), each cell sending to neighbour i at its ignition time + d_i / R_i, the
  delays firedevs's Rothermel model gives (spec eq. 4): the same DEVS model as the coupled form,
  without its Rothermel exchange;
- ``pyretechnics``: its Eulerian level-set surface-fire spread on the same fuel model, dead and
  live moistures, slope and aspect, and the same midflame wind: pyretechnics takes a 10 m wind,
  so it is given the 10 m wind that firedevs's conversion (Albini and Baughman's unsheltered
  factor, 10 m = 1.15 x 20 ft) brings down to the scenario's midflame wind. It spreads a level
  set, not cell-to-cell messages, with its own length-to-breadth ratio: its burned area at the
  same time differs, and is shown.

Time is the simulation alone (build apart); burned cells per second = burned cells / simulation
time; memory = peak RSS above the baseline of the worker (after its imports).

    python -m benchmarks.peers [--rows 60] [--json]
"""

from __future__ import annotations

import argparse
import importlib.metadata as metadata
import json
import math
import sys
import time
from collections.abc import Sequence
from typing import Any

from benchmarks.common import (
    BenchmarkError,
    format_table,
    loadavg,
    machine,
    machine_line,
    max_rss_bytes,
    rss_bytes,
    run_worker,
)
from benchmarks.forest import bench_scenario

MODULE = "benchmarks.peers"
SYSTEMS = ("firedevs_atomic", "firedevs_coupled", "xdevs", "pyretechnics")
PACKAGE = {"firedevs_atomic": "firedevs", "firedevs_coupled": "firedevs", "xdevs": "xdevs",
           "pyretechnics": "pyretechnics"}  # fmt: skip


def _version(system: str) -> str | None:
    try:
        return metadata.version(PACKAGE[system])
    except metadata.PackageNotFoundError:
        return None


def _delays_s(scenario: Any) -> list[float]:
    """The 8 delays d_i / R_i of the scenario's one class and weather, N, NE, ... NW (spec eq. 4)."""
    from firedevs.forest.rates import landscape_rates

    rates = landscape_rates(scenario)
    if rates.class_count != 1:
        raise BenchmarkError(f"the peers' fire has one site class, got {rates.class_count}")
    # The front's own division (forest/_front.py): d_i / R_i, never reached where R_i = 0.
    return [float(d / r) if r > 0.0 else math.inf for d, r in zip(rates.distances_m, rates.rates_mps[0, 0])]


def _firedevs(form_name: str, rows: int, until_s: float) -> dict[str, Any]:
    from firedevs.forest.run import simulate, warm_up
    from firedevs.forest.scenario import Form

    form = Form(form_name)
    warm_up()
    rss_before = rss_bytes()
    result = simulate(bench_scenario(rows, until_s), form)
    burned_mask = result.arrival_time_s <= until_s
    return {"build_s": result.build_s, "simulate_s": result.simulate_s, "burned_cells": int(burned_mask.sum()),
            "arrival_sum_s": float(result.arrival_time_s[burned_mask].sum()),
            "peak_rss_above_baseline_bytes": max(0, max_rss_bytes() - rss_before)}  # fmt: skip


def _xdevs(rows: int, until_s: float) -> dict[str, Any]:
    from xdevs.models import Atomic, Coupled, Port
    from xdevs.sim import Coordinator

    from firedevs.fire import NEIGHBOUR_OFFSETS

    delays = _delays_s(bench_scenario(rows))
    order = sorted(range(8), key=lambda i: delays[i])

    class FireCell(Atomic):  # type: ignore[misc]
        """Unburnt until its first input at t; then sends on port i at t + delays[i], then ash."""

        def __init__(self, name: str) -> None:
            super().__init__(name)
            self.i_in: Port[int] = Port(int, "i_in")
            self.add_in_port(self.i_in)
            for i in range(8):
                self.add_out_port(Port(int, f"o_{i}"))
            self.arrival = math.inf
            self.next_send = 0  # index into ``order`` of the next message
            self.clock = 0.0
            self.passivate()

        def initialize(self) -> None:
            pass

        def exit(self) -> None:
            pass

        def _schedule(self) -> None:
            if self.next_send < 8 and math.isfinite(delays[order[self.next_send]]):
                self.hold_in("burning", self.arrival + delays[order[self.next_send]] - self.clock)
            else:
                self.passivate()

        def deltext(self, e: float) -> None:
            self.clock += e
            if math.isinf(self.arrival):
                self.arrival = self.clock
                self._schedule()
            else:
                self.continuef(e)

        def deltint(self) -> None:
            self.clock += self.sigma
            send_time = self.arrival + delays[order[self.next_send]]
            while self.next_send < 8 and self.arrival + delays[order[self.next_send]] == send_time:
                self.next_send += 1
            self._schedule()

        def lambdaf(self) -> None:
            send_time = self.arrival + delays[order[self.next_send]]
            k = self.next_send
            while k < 8 and self.arrival + delays[order[k]] == send_time:
                self.out_ports[order[k]].add(0)
                k += 1

    class Igniter(Atomic):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__("igniter")
            self.o_out: Port[int] = Port(int, "o_out")
            self.add_out_port(self.o_out)
            self.activate()

        def initialize(self) -> None:
            pass

        def exit(self) -> None:
            pass

        def deltint(self) -> None:
            self.passivate()

        def deltext(self, e: float) -> None:
            raise AssertionError("the igniter has no input")

        def lambdaf(self) -> None:
            self.o_out.add(0)

    rss_before = rss_bytes()
    started = time.perf_counter()
    top = Coupled("forest")
    cells = [FireCell(f"c{r}_{c}") for r in range(rows) for c in range(rows)]
    for cell in cells:
        top.add_component(cell)
    igniter = Igniter()
    top.add_component(igniter)
    for r in range(rows):
        for c in range(rows):
            for i, (d_row, d_col) in enumerate(NEIGHBOUR_OFFSETS):
                nr, nc = r + d_row, c + d_col
                if 0 <= nr < rows and 0 <= nc < rows:
                    top.add_coupling(cells[r * rows + c].out_ports[i], cells[nr * rows + nc].i_in)
    top.add_coupling(igniter.o_out, cells[(rows // 2) * rows + rows // 2].i_in)
    coordinator = Coordinator(top)
    coordinator.initialize()
    built = time.perf_counter()
    coordinator.simulate_time(until_s * (1 + 1e-12))
    finished = time.perf_counter()
    burned = [cell.arrival for cell in cells if cell.arrival <= until_s]
    return {"build_s": built - started, "simulate_s": finished - built, "burned_cells": len(burned),
            "arrival_sum_s": math.fsum(burned),
            "peak_rss_above_baseline_bytes": max(0, max_rss_bytes() - rss_before)}  # fmt: skip


def _pyretechnics(rows: int, until_s: float) -> dict[str, Any]:
    import numpy as np
    from pyretechnics.eulerian_level_set import SpreadState, spread_fire_with_phi_field
    from pyretechnics.space_time_cube import SpaceTimeCube

    from firedevs.units import MPS_PER_KMH, S_PER_MIN

    from firedevs.fire.fuel_models import get_fuel_model
    from firedevs.fire.spread import SpreadOptions, WindHeight, midflame_wind_mps

    scenario = bench_scenario(rows)
    weather, moisture = scenario.weather[0], scenario.moisture
    if scenario.wind_height is not WindHeight.MIDFLAME:
        raise BenchmarkError(f"the peers' fire has a midflame wind, got {scenario.wind_height}")
    # Midflame wind per m/s of 10 m wind over this fuel bed (linear in the speed).
    midflame_per_10m = float(midflame_wind_mps(1.0, get_fuel_model(scenario.fuel_model).depth_m,
                                               SpreadOptions(wind_height=WindHeight.TEN_METRE)))  # fmt: skip
    shape = (1, rows, rows)
    constants = {
        "slope": math.tan(math.radians(scenario.terrain.slope_deg)),
        "aspect": scenario.terrain.aspect_deg,
        "fuel_model": scenario.fuel_model,
        "canopy_cover": 0.0, "canopy_height": 0.0, "canopy_base_height": 0.0, "canopy_bulk_density": 0.0,
        "wind_speed_10m": weather.wind_speed_mps / midflame_per_10m / MPS_PER_KMH,
        "upwind_direction": weather.wind_from_deg,
        "fuel_moisture_dead_1hr": moisture.dead_1h, "fuel_moisture_dead_10hr": moisture.dead_10h,
        "fuel_moisture_dead_100hr": moisture.dead_100h, "fuel_moisture_live_herbaceous": moisture.live_herb,
        "fuel_moisture_live_woody": moisture.live_woody, "foliar_moisture": 1.0,
    }  # fmt: skip
    rss_before = rss_bytes()
    started = time.perf_counter()
    cubes = {name: SpaceTimeCube(shape, value) for name, value in constants.items()}
    state = SpreadState(shape).ignite_cell((rows // 2, rows // 2))
    built = time.perf_counter()
    duration_min = until_s / S_PER_MIN
    spread_fire_with_phi_field(cubes, state, (duration_min * 2, scenario.grid.cell_size_m, scenario.grid.cell_size_m),
                               0.0, duration_min, surface_lw_ratio_model="rothermel")  # fmt: skip
    finished = time.perf_counter()
    phi = state.get_full_matrices(["phi"])["phi"]
    return {"build_s": built - started, "simulate_s": finished - built, "burned_cells": int(np.count_nonzero(phi <= 0)),
            "peak_rss_above_baseline_bytes": max(0, max_rss_bytes() - rss_before)}  # fmt: skip


def worker(system: str, rows: int, until_s: float) -> dict[str, Any]:
    if system.startswith("firedevs_"):
        out = _firedevs(system.removeprefix("firedevs_"), rows, until_s)
    elif system == "xdevs":
        out = _xdevs(rows, until_s)
    else:
        out = _pyretechnics(rows, until_s)
    out.update(system=system, version=_version(system), rows=rows, cells=rows * rows, until_s=until_s,
               burned_cells_per_s=out["burned_cells"] / out["simulate_s"])  # fmt: skip
    return out


def _end_time_s(rows: int) -> float:
    """When firedevs's atomic form burns the last cell of the peers' grid: the time every system runs."""
    from firedevs.forest.run import simulate
    from firedevs.forest.scenario import Form

    return float(simulate(bench_scenario(rows), Form.ATOMIC).end_time_s)


def measure_all(rows: int) -> dict[str, Any]:
    until_s = _end_time_s(rows)
    systems: dict[str, Any] = {}
    for system in SYSTEMS:
        if _version(system) is None:
            systems[system] = {"installed": False, "version": None, "burned_cells_per_s": None,
                               "note": f"{PACKAGE[system]} is not installed (pip install -e '.[bench]')"}  # fmt: skip
            print(f"  {system}: not installed", file=sys.stderr, flush=True)
            continue
        result = run_worker(MODULE, ["--one", system, str(rows), repr(until_s)], timeout=3600.0)
        result["installed"] = True
        systems[system] = result
        print(f"  {system}: {result['burned_cells_per_s']:,.0f} burned cells/s", file=sys.stderr, flush=True)
    return {"rows": rows, "until_s": until_s, "systems": systems, "loadavg": loadavg(), "machine": machine()}


def format_peers(measured: dict[str, Any], command: str) -> str:
    header = ["system", "version", "build s", "simulate s", "burned cells", "burned cells/s", "RSS MB",
              "atomic is x faster", "sum of arrivals s"]  # fmt: skip
    atomic = measured["systems"]["firedevs_atomic"]
    rows = []
    for name, s in measured["systems"].items():
        if not s["installed"]:
            rows.append([name, "not installed", "-", "-", "-", "-", "-", "-", "-"])
            continue
        rows.append([name, s["version"], f"{s['build_s']:.4f}", f"{s['simulate_s']:.5f}", f"{s['burned_cells']:,}",
                     f"{s['burned_cells_per_s']:,.0f}", f"{s['peak_rss_above_baseline_bytes'] / 1e6:.2f}",
                     f"{atomic['burned_cells_per_s'] / s['burned_cells_per_s']:.1f}",
                     f"{s['arrival_sum_s']:.6f}" if "arrival_sum_s" in s else "-"])  # fmt: skip
    return "\n".join([
        f"$ {command}", "",
        f"the paper's fire on {measured['rows']} x {measured['rows']} cells to t = {measured['until_s']:.1f} s "
        "(firedevs's end of fire); each system in its own process",
        format_table(header, rows), "",
        "sum of arrivals: the cells' arrival times added up, the same for the three DEVS models when "
        "they burn the same cells at the same times (pyretechnics keeps no arrival per message)", "",
        f"load average after: {measured['loadavg']}", machine_line(measured["machine"]),
    ])  # fmt: skip


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", type=int, default=60, help="side of the square grid (default 60)")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.add_argument("--one", nargs=3, metavar=("SYSTEM", "ROWS", "UNTIL_S"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        system, rows, until_s = args.one
        if system not in SYSTEMS:
            parser.error(f"unknown system {system!r}")
        print(json.dumps(worker(system, int(rows), float(until_s))))
        return 0
    if args.rows < 3:
        parser.error(f"--rows: expected at least 3, got {args.rows}")
    try:
        measured = measure_all(args.rows)
    except BenchmarkError as error:
        print(f"FAILED: {error}", file=sys.stderr)
        return 1
    command = "firedevs bench peers " + " ".join(sys.argv[1:] if argv is None else argv)
    print(json.dumps(measured, indent=2) if args.json else format_peers(measured, command.strip()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
