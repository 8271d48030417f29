"""The paper's validation run beside firedevs and the exact ellipse of the same rates.

    python -m benchmarks.paper_validation

For ``paper-260`` (lw from the spec's eq. 3) and ``paper-table3`` (lw = 1.5), prints the burned area
at the paper's report times: the paper's figures, firedevs's atomic form, and the area of the
exact elliptical fire (spec eq. 1 from the ignition point, the ignition at a focus) clipped to the
grid, integrated on a raster of 0.1 m.
"""

from __future__ import annotations

import numpy as np

from firedevs.forest.rates import landscape_rates
from firedevs.forest.run import simulate
from firedevs.forest.scenario import BUILTIN_SCENARIOS, Form, Scenario
from firedevs.units import M2_PER_HA

PAPER_HA = {300.0: 0.29, 900.0: 1.17, 1200.0: 4.28, 3184.0: 6.76}
_SAMPLE_M = 0.1


def ellipse_area_ha(scenario: Scenario, time_s: float) -> float:
    """Area (ha) of the exact elliptical fire at ``time_s``, clipped to the scenario's grid."""
    rates = landscape_rates(scenario)  # a uniform landscape: one site class
    lw = float(rates.length_to_breadth[0, 0])
    eccentricity = np.sqrt(lw**2 - 1.0) / lw
    side = scenario.grid.cell_size_m
    ignition = scenario.ignitions[0]
    x0, y0 = (ignition.col + 0.5) * side, (ignition.row + 0.5) * side
    xs = np.arange(_SAMPLE_M / 2, scenario.grid.cols * side, _SAMPLE_M)
    ys = np.arange(_SAMPLE_M / 2, scenario.grid.rows * side, _SAMPLE_M)
    dx, dy = np.meshgrid(xs - x0, ys - y0)  # y grows southward, as rows do
    bearing = np.arctan2(dx, -dy)  # clockwise from north
    theta = bearing - np.deg2rad(rates.direction_deg[0, 0])
    rate = rates.ros_max_mps[0, 0] * (1.0 - eccentricity) / (1.0 - eccentricity * np.cos(theta))
    inside = np.hypot(dx, dy) <= rate * time_s
    return float(inside.sum() * _SAMPLE_M**2 / M2_PER_HA)


def main() -> None:
    for name in ("paper-260", "paper-table3"):
        scenario = BUILTIN_SCENARIOS[name]
        result = simulate(scenario, Form.ATOMIC)
        lw = float(landscape_rates(scenario).length_to_breadth[0, 0])
        print(f"{name} (lw = {lw:.4f}); burned area in ha")
        print(f"{'time (s)':>9} {'paper':>7} {'firedevs':>9} {'ellipse':>8}")
        for time_s in scenario.report_times_s:
            print(f"{time_s:9.0f} {PAPER_HA[time_s]:7.2f} {result.burned_ha_at(time_s):9.3f} "
                  f"{ellipse_area_ha(scenario, time_s):8.3f}")  # fmt: skip
        print()


if __name__ == "__main__":
    main()
