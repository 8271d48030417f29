"""FARSITE's flatland runs, run by firedevs from the projects' own files and compared with FARSITE's arrival grids.

    python -m benchmarks.farsite_flatland [--data DIR] [--dead-moisture farsite-nelson-2000|none]
                                          [--neighbourhood 8 16 24] [--picture PNG]

For each of the four runs in ``<data>/farsite-flatland`` (steady 3 mph from 0 and 60 degrees, clockwise winds
turning every 1 h and every 3 h) and each neighbourhood asked for (default 8, 16 and 24) the scenario is built
by `firedevs.forest.farsite_project.farsite_scenario` from the run's ``.input``, ``flatland.lcp`` and the
ignition shapefile (nothing fitted), simulated in the atomic form, and compared hour by hour with FARSITE's
``*_ArrivalTime.asc``: Sorensen index of the burned areas, mean (ours - FARSITE's) and 90th percentile of the
absolute arrival-time difference. ``--picture`` draws our hourly perimeters for each neighbourhood above
FARSITE's, run by run.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firedevs.fire import DeadMoistureModel, Neighbourhood
from firedevs.forest.compare import HourAgreement, hourly_agreement
from firedevs.forest.farsite_project import farsite_scenario
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form
from firedevs.gis import AsciiGrid, read_ascii_grid

ROOT = Path(__file__).resolve().parents[1]
#: The runs with FARSITE outputs: (label, inputs file stem, outputs folder).
RUNS = (
    ("steady 3 mph from 0 deg", "flatland_3mph0deg7hr_RAWS", "flatland_centerIgnit_3mph0deg7hr_RAWS"),
    ("steady 3 mph from 60 deg", "flatland_3mph60deg7hr_RAWS", "flatland_centerIgnit_3mph60deg7hr_RAWS"),
    ("clockwise, turning every 1 h", "flatland_clockwise1hr_RAWS", "flatland_centerIgnit_clockwise1hr_RAWS"),
    ("clockwise, turning every 3 h", "flatland_clockwise3hr_RAWS", "flatland_centerIgnit_clockwise3hr_RAWS"),
)


def shared_data() -> Path:
    """The shared reference data: $FIREDEVS_SHARED_DATA, else the first ``shared/data`` beside the repository
    or one of its ancestors (a worktree sits one level deeper than the main checkout)."""
    if "FIREDEVS_SHARED_DATA" in os.environ:
        return Path(os.environ["FIREDEVS_SHARED_DATA"])
    candidates = [parent / "shared" / "data" for parent in ROOT.parents]
    return next((c for c in candidates if c.is_dir()), candidates[0])


@dataclass(frozen=True)
class RunComparison:
    label: str
    hours: list[HourAgreement]
    arrival_s: np.ndarray
    farsite: AsciiGrid
    neighbourhood: Neighbourhood = Neighbourhood.MOORE_8


def compare_run(flatland: Path, label: str, stem: str, outputs: str, dead_moisture: DeadMoistureModel,
                neighbourhood: Neighbourhood = Neighbourhood.MOORE_8) -> RunComparison:  # fmt: skip
    """One run: built from the project's files, simulated, compared with FARSITE's arrival grid."""
    inputs = flatland / "inputs"
    built = farsite_scenario(inputs / f"{stem}.input", lcp=inputs / "flatland.lcp",
                             ignition=inputs / "flatland_centerIgnit.shp", dead_moisture=dead_moisture,
                             neighbourhood=neighbourhood)  # fmt: skip
    scenario = built.scenario
    result = simulate(scenario, Form.ATOMIC)
    theirs = read_ascii_grid(flatland / "outputs" / outputs / f"{outputs}_ArrivalTime.asc")
    hours = hourly_agreement(result.arrival_time_s, scenario.georeference(), theirs, scenario.report_times_s)
    return RunComparison(label, hours, result.arrival_time_s, theirs, neighbourhood)


def compare_all(flatland: Path, dead_moisture: DeadMoistureModel,
                neighbourhood: Neighbourhood = Neighbourhood.MOORE_8) -> list[RunComparison]:  # fmt: skip
    return [compare_run(flatland, *run, dead_moisture, neighbourhood) for run in RUNS]


def table(runs: list[RunComparison]) -> str:
    """Two Markdown tables, one row per run and hour, the neighbourhoods side by side: the burned areas (Sorensen
    index, cells), then the arrival-time differences over the cells both burned (mean, 90th percentile)."""
    counts = sorted({int(run.neighbourhood) for run in runs})
    by = {(run.label, int(run.neighbourhood)): run for run in runs}
    labels = list(dict.fromkeys(run.label for run in runs))

    def header(*columns: str) -> list[str]:
        return ["| " + " | ".join(columns) + " |", "| " + " | ".join("---" for _ in columns) + " |"]

    def each(what: str) -> list[str]:
        return [f"{what}, {k}" for k in counts]

    areas = header("run", "hour", *each("Sorensen"), "cells FARSITE", *each("cells"))
    times = header("run", "hour", *each("mean diff (min)"), *each("p90 abs diff (min)"))
    for label in labels:
        for index, hour in enumerate(by[(label, counts[0])].hours):
            cells = [by[(label, k)].hours[index] for k in counts]
            start = f"| {label} | {hour.time_s / 3600:g} | "
            areas.append(start + " | ".join([*(f"{h.sorensen:.3f}" for h in cells), str(hour.theirs_cells),
                                             *(str(h.ours_cells) for h in cells)]) + " |")  # fmt: skip
            times.append(start + " | ".join([*(f"{h.mean_difference_min:+.1f}" for h in cells),
                                             *(f"{h.p90_abs_difference_min:.1f}" for h in cells)]) + " |")  # fmt: skip
    lowest = " ".join(f"{k}: {min(h.sorensen for run in runs if int(run.neighbourhood) == k for h in run.hours):.3f}"
                      for k in counts)  # fmt: skip
    return "\n".join([*areas, "", *times, "", f"lowest Sorensen index, by neighbourhood: {lowest}"])


def picture(runs: list[RunComparison], path: Path) -> None:
    """Our hourly perimeters (contours of the arrival times at each hour) for each neighbourhood, and FARSITE's
    below them, run by run (one column per run)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    counts = sorted({int(run.neighbourhood) for run in runs})
    labels = list(dict.fromkeys(run.label for run in runs))
    by = {(run.label, int(run.neighbourhood)): run for run in runs}
    figure, axes = plt.subplots(len(counts) + 1, len(labels), figsize=(4 * len(labels), 4 * (len(counts) + 1)),
                                squeeze=False)  # fmt: skip
    for column, label in enumerate(labels):
        first = by[(label, counts[0])]
        a, _, c, _, e, f = first.farsite.georef.transform
        rows, cols = first.arrival_s.shape
        extent = (c, c + a * cols, f + e * rows, f)
        hours = [h.time_s / 60.0 for h in first.hours]
        panels = [(f"firedevs, {k} neighbours", by[(label, k)].arrival_s / 60.0) for k in counts]
        panels.append(("FARSITE", first.farsite.values))
        for row, (name, minutes) in enumerate(panels):
            axis = axes[row][column]
            # Unburned cells as a finite time past the last hour, so that the last contour closes.
            filled = np.where(np.isnan(minutes), hours[-1] + 60.0, minutes)
            axis.contour(filled, levels=hours, extent=extent, origin="upper", cmap="viridis", zorder=2)
            # FARSITE's perimeters in grey behind ours, so that the gap shows in each panel.
            if name != "FARSITE":
                theirs = np.where(np.isnan(first.farsite.values), hours[-1] + 60.0, first.farsite.values)
                axis.contour(theirs, levels=hours, extent=extent, origin="upper", colors="darkgrey",
                             linewidths=2.5, alpha=0.5, zorder=1)  # fmt: skip
            axis.set_title(f"{name}: {label}", fontsize=9)
            axis.set_aspect("equal")
            axis.tick_params(labelsize=6)
    figure.suptitle("FARSITE flatland: hourly perimeters, firedevs per neighbourhood (FARSITE's in grey behind) "
                    "and FARSITE (bottom row)")  # fmt: skip
    figure.tight_layout(rect=(0.0, 0.0, 1.0, 0.98))
    figure.savefig(path, dpi=80)
    plt.close(figure)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=shared_data(), help="the shared data folder")
    parser.add_argument("--dead-moisture", choices=[m.value for m in DeadMoistureModel],
                        default=DeadMoistureModel.FARSITE_NELSON_2000.value)  # fmt: skip
    parser.add_argument("--neighbourhood", type=int, nargs="+", choices=[int(n) for n in Neighbourhood],
                        default=[int(n) for n in Neighbourhood], help="neighbourhoods to run (default: all)")  # fmt: skip
    parser.add_argument("--picture", type=Path, help="write the side-by-side perimeters here (PNG)")
    args = parser.parse_args(argv)
    flatland = args.data / "farsite-flatland"
    if not flatland.is_dir():
        print(f"no farsite-flatland under {args.data}: give --data or set FIREDEVS_SHARED_DATA", file=sys.stderr)
        return 2
    runs = [run for k in args.neighbourhood
            for run in compare_all(flatland, DeadMoistureModel(args.dead_moisture), Neighbourhood(k))]  # fmt: skip
    print(table(runs))
    if args.picture is not None:
        picture(runs, args.picture)
        print(f"\nwrote {args.picture}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
