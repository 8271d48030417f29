"""The grid's orientation error: the head fire's arrival 100 cells out, against the exact ellipse, per neighbourhood.

    python -m benchmarks.orientation [--plot docs/img/orientation.png] [--json] [--model atomic|oracle]
                                     [--distance-cells 100] [--fuel 2] [--wind-mps 2.0 5.0]

A uniform flat landscape of 1 m cells, one fuel (default fuel model 2, timber grass and understory, at
6/7/8 % dead and 90/120 % live moisture), a midflame wind that gives a clear ellipse (by default two: 2 m/s,
length-to-breadth 1.505 by the spec's eq. 3, the paper's Table 3 ellipse; and 5 m/s, 3.19, below the wind
limit), one ignition. For each head direction
from 0 to 45 degrees in steps of 5 (the wind blowing from the opposite direction; by the square grid's
symmetries every other direction is one of these), the cell nearest the point 100 cells from the ignition
along the head direction, p (metres east and north of the ignition's centre, at that cell's centre).

- **Exact**: eq. 1 is the polar equation of the fire ellipse about its rear focus, the ignition point, so
  the exact fire reaches p after |p| / R(phi), phi the angle of p from the head direction and
  R(phi) = R_max (1 - e) / (1 - e cos phi), e = sqrt(lw^2 - 1) / lw.
- **Model**: the arrival time of that cell in the model, for the 8, 16 and 24 neighbourhoods.

The relative error is model / exact - 1 (positive: the model's head fire is late). ``--model atomic`` (the
default) runs the atomic form; ``--model oracle`` the test suite's independent Dijkstra over the same rates
(tests/forest/oracle.py; run from the source checkout), which gives the same times on a uniform landscape.
The grid is the box spanning the ignition and the target with 3 cells of margin: on a uniform landscape
every earliest path uses the two moves whose bearings bracket the target's, so it stays in that box.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from firedevs.fire import FuelMoisture, Neighbourhood, surface_fire
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain, WeatherEntry

HEAD_DIRECTIONS_DEG = tuple(range(0, 46, 5))
MOISTURE = FuelMoisture(dead_1h=0.06, dead_10h=0.07, dead_100h=0.08, live_herb=0.9, live_woody=1.2)
CELL_SIZE_M = 1.0
MARGIN_CELLS = 3


@dataclass(frozen=True)
class Arrival:
    """One head direction and neighbourhood: where the target cell is and when the fire reaches it."""

    head_deg: float
    neighbourhood: int
    target_offset: tuple[int, int]  # (d_row, d_col) from the ignition: row + south, col + east
    target_bearing_deg: float
    target_distance_m: float
    exact_s: float
    model_s: float

    @property
    def relative_error(self) -> float:
        return self.model_s / self.exact_s - 1.0


def target_offset(head_deg: float, distance_cells: int) -> tuple[int, int]:
    """The cell nearest the point ``distance_cells`` from the ignition along ``head_deg`` (clockwise from north)."""
    angle = math.radians(head_deg)
    return -round(distance_cells * math.cos(angle)), round(distance_cells * math.sin(angle))


def scenario_for(head_deg: float, offset: tuple[int, int], neighbourhood: Neighbourhood, fuel: int,
                 wind_mps: float) -> tuple[Scenario, tuple[int, int]]:  # fmt: skip
    """The uniform flat scenario whose head fire runs toward ``head_deg``, and its target cell."""
    d_row, d_col = offset  # d_row <= 0 (north), d_col >= 0 (east) for heads from 0 to 45 degrees
    rows, cols = -d_row + 2 * MARGIN_CELLS + 1, d_col + 2 * MARGIN_CELLS + 1
    ignition = (rows - 1 - MARGIN_CELLS, MARGIN_CELLS)
    scenario = Scenario(
        name=f"orientation-{head_deg:g}",
        grid=Grid(rows, cols, CELL_SIZE_M),
        fuel_model=fuel,
        moisture=MOISTURE,
        terrain=Terrain(0.0, 0.0),
        weather=(WeatherEntry(0.0, wind_mps, (head_deg + 180.0) % 360.0),),
        ignitions=(Ignition(*ignition, 0.0),),
        neighbourhood=neighbourhood,
    )
    return scenario, (ignition[0] + d_row, ignition[1] + d_col)


def exact_arrival_s(offset: tuple[int, int], ros_max_mps: float, head_deg: float, length_to_breadth: float) -> float:
    """|p| / R(phi): the ellipse of eq. 1 about its rear focus (the ignition) reaches p then."""
    d_row, d_col = offset
    east, north = d_col * CELL_SIZE_M, -d_row * CELL_SIZE_M
    phi = math.atan2(east, north) - math.radians(head_deg)
    e = math.sqrt(length_to_breadth**2 - 1.0) / length_to_breadth
    rate = ros_max_mps * (1.0 - e) / (1.0 - e * math.cos(phi))
    return math.hypot(east, north) / rate


def _atomic_arrivals(scenario: Scenario) -> np.ndarray:
    from firedevs.forest.run import simulate

    return simulate(scenario, Form.ATOMIC).arrival_time_s


def _oracle_arrivals(scenario: Scenario) -> np.ndarray:
    from tests.forest.oracle import arrival_times  # the test suite's Dijkstra: run from the source checkout

    return arrival_times(scenario)


MODELS: dict[str, Callable[[Scenario], np.ndarray]] = {"atomic": _atomic_arrivals, "oracle": _oracle_arrivals}


def measure(model: str, distance_cells: int, fuel: int, wind_mps: float) -> list[Arrival]:
    arrivals = []
    run = MODELS[model]
    for head in HEAD_DIRECTIONS_DEG:
        fire = surface_fire(fuel, MOISTURE, wind_mps, (head + 180.0) % 360.0, 0.0, 0.0)
        offset = target_offset(head, distance_cells)
        exact = exact_arrival_s(offset, fire.ros_max_mps, float(fire.direction_deg), float(fire.length_to_breadth))
        for neighbourhood in Neighbourhood:
            scenario, (row, col) = scenario_for(head, offset, neighbourhood, fuel, wind_mps)
            d_row, d_col = offset
            arrivals.append(Arrival(
                head_deg=float(head), neighbourhood=int(neighbourhood), target_offset=offset,
                target_bearing_deg=math.degrees(math.atan2(d_col, -d_row)),
                target_distance_m=math.hypot(d_row, d_col) * CELL_SIZE_M, exact_s=exact,
                model_s=float(run(scenario)[row, col]),
            ))  # fmt: skip
    return arrivals


def table(arrivals: list[Arrival]) -> str:
    """Markdown: one row per head direction, the relative error of each neighbourhood."""
    counts = [int(n) for n in Neighbourhood]
    lines = ["| head (deg) | target (rows N, cols E) | exact (s) | " + " | ".join(f"{k} neighbours" for k in counts)
             + " |", "| --- | --- | --- | " + " | ".join("---" for _ in counts) + " |"]  # fmt: skip
    for head in HEAD_DIRECTIONS_DEG:
        row = [a for a in arrivals if a.head_deg == head]
        d_row, d_col = row[0].target_offset
        errors = " | ".join(f"{100.0 * a.relative_error:+.2f} %" for a in row)
        lines.append(f"| {head} | {-d_row}, {d_col} | {row[0].exact_s:.2f} | {errors} |")
    worst = " | ".join(
        f"{100.0 * max(abs(a.relative_error) for a in arrivals if a.neighbourhood == k):.2f} %" for k in counts
    )
    lines.append(f"| worst abs | | | {worst} |")
    return "\n".join(lines)


@dataclass(frozen=True)
class Case:
    """The head fire of one wind, and its arrivals for every head direction and neighbourhood."""

    wind_mps: float
    ros_max_mps: float
    length_to_breadth: float
    arrivals: list[Arrival]


def plot(cases: list[Case], path: Path, *, fuel: int, model: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, len(cases), figsize=(6 * len(cases), 4.2), squeeze=False)
    for axis, case in zip(axes[0], cases, strict=True):
        _plot_case(axis, case, fuel)
    figure.suptitle(f"Orientation error of the head fire 100 cells out (arrival times: {model} form)"
                    if model == "atomic" else "Orientation error of the head fire 100 cells out (arrival "
                    "times: the tests' oracle)", fontsize=10)  # fmt: skip
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def _plot_case(axis: object, case: Case, fuel: int) -> None:
    arrivals = case.arrivals
    for neighbourhood, marker in zip(Neighbourhood, "osD", strict=True):
        points = [a for a in arrivals if a.neighbourhood == int(neighbourhood)]
        # 24 lies on 16 on a uniform landscape: a smaller marker keeps both visible.
        axis.plot([a.head_deg for a in points], [100.0 * a.relative_error for a in points], marker=marker,
                  markersize=4 if neighbourhood is Neighbourhood.SQUARE_24 else 6,
                  label=f"{int(neighbourhood)} neighbours")  # fmt: skip
    axis.axhline(0.0, color="grey", linewidth=0.8)
    axis.set_xlabel("head fire direction (degrees clockwise from north)")
    axis.set_ylabel("arrival 100 cells out vs the exact ellipse (%)")
    axis.set_xticks(HEAD_DIRECTIONS_DEG)
    axis.set_title(f"fuel model {fuel}, {case.wind_mps:g} m/s midflame wind, length-to-breadth "
                   f"{case.length_to_breadth:.2f}", fontsize=9)  # fmt: skip
    axis.legend()
    axis.grid(alpha=0.3)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", choices=list(MODELS), default="atomic",
                        help="what gives the arrival times: the atomic form (default) or the tests' oracle")  # fmt: skip
    parser.add_argument("--distance-cells", type=int, default=100, help="how far out the target is (default 100)")
    parser.add_argument("--fuel", type=int, default=2, help="fuel model (default 2)")
    parser.add_argument("--wind-mps", type=float, nargs="+", default=[2.0, 5.0],
                        help="midflame wind speeds, m/s, one table each (default 2 and 5)")  # fmt: skip
    parser.add_argument("--plot", type=Path, help="write the plot here (PNG)")
    parser.add_argument("--json", action="store_true", help="print the measurements as JSON instead of a table")
    args = parser.parse_args(argv)
    if args.distance_cells < 1:
        parser.error(f"--distance-cells: must be >= 1, got {args.distance_cells}")
    started = time.perf_counter()
    cases = []
    for wind in args.wind_mps:
        fire = surface_fire(args.fuel, MOISTURE, wind, 180.0, 0.0, 0.0)
        arrivals = measure(args.model, args.distance_cells, args.fuel, wind)
        cases.append(Case(wind, float(fire.ros_max_mps), float(fire.length_to_breadth), arrivals))
    elapsed = time.perf_counter() - started
    if args.json:
        print(json.dumps({"model": args.model, "fuel": args.fuel, "distance_cells": args.distance_cells,
                          "cell_size_m": CELL_SIZE_M, "wall_s": elapsed,
                          "cases": [{"wind_mps": c.wind_mps, "ros_max_mps": c.ros_max_mps,
                                     "length_to_breadth": c.length_to_breadth,
                                     "arrivals": [{**asdict(a), "relative_error": a.relative_error}
                                                  for a in c.arrivals]} for c in cases]},
                         indent=2))  # fmt: skip
    else:
        print(f"{args.distance_cells} cells of {CELL_SIZE_M:g} m; arrival times: {args.model} ({elapsed:.1f} s)")
        for case in cases:
            print(f"\nfuel model {args.fuel}, midflame wind {case.wind_mps:g} m/s: R_max {case.ros_max_mps:.4f} m/s, "
                  f"length-to-breadth {case.length_to_breadth:.3f}\n")  # fmt: skip
            print(table(case.arrivals))
    if args.plot is not None:
        plot(cases, args.plot, fuel=args.fuel, model=args.model)
        print(f"\nwrote {args.plot}", file=sys.stderr if args.json else sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
