"""FARSITE's flatland runs, run by firedevs from the projects' own files and compared with FARSITE's arrival grids.

    python -m benchmarks.farsite_flatland [--data DIR] [--dead-moisture farsite-nelson-2000|none] [--picture PNG]

For each of the four runs in ``<data>/farsite-flatland`` (steady 3 mph from 0 and 60 degrees, clockwise winds
turning every 1 h and every 3 h) the scenario is built by `firedevs.forest.farsite_project.farsite_scenario`
from the run's ``.input``, ``flatland.lcp`` and the ignition shapefile (nothing fitted), simulated in the
atomic form, and compared hour by hour with FARSITE's ``*_ArrivalTime.asc``: Sorensen index of the burned
areas, mean (ours - FARSITE's) and 90th percentile of the absolute arrival-time difference. ``--picture``
draws ours and FARSITE's hourly perimeters side by side for each run.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firedevs.fire import DeadMoistureModel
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


def compare_run(flatland: Path, label: str, stem: str, outputs: str, dead_moisture: DeadMoistureModel) -> RunComparison:
    """One run: built from the project's files, simulated, compared with FARSITE's arrival grid."""
    inputs = flatland / "inputs"
    built = farsite_scenario(inputs / f"{stem}.input", lcp=inputs / "flatland.lcp",
                             ignition=inputs / "flatland_centerIgnit.shp", dead_moisture=dead_moisture)  # fmt: skip
    scenario = built.scenario
    result = simulate(scenario, Form.ATOMIC)
    theirs = read_ascii_grid(flatland / "outputs" / outputs / f"{outputs}_ArrivalTime.asc")
    hours = hourly_agreement(result.arrival_time_s, scenario.georeference(), theirs, scenario.report_times_s)
    return RunComparison(label, hours, result.arrival_time_s, theirs)


def compare_all(flatland: Path, dead_moisture: DeadMoistureModel) -> list[RunComparison]:
    return [compare_run(flatland, *run, dead_moisture) for run in RUNS]


def table(runs: list[RunComparison]) -> str:
    """A Markdown table: one row per run and hour."""
    lines = ["| run | hour | Sorensen | cells ours / FARSITE | mean diff (min) | p90 abs diff (min) |",
             "| --- | --- | --- | --- | --- | --- |"]  # fmt: skip
    for run in runs:
        for hour in run.hours:
            lines.append(f"| {run.label} | {hour.time_s / 3600:g} | {hour.sorensen:.3f} | "
                         f"{hour.ours_cells} / {hour.theirs_cells} | {hour.mean_difference_min:+.1f} | "
                         f"{hour.p90_abs_difference_min:.1f} |")  # fmt: skip
    return "\n".join(lines)


def picture(runs: list[RunComparison], path: Path) -> None:
    """Ours and FARSITE's hourly perimeters (contours of the arrival times at each hour), run by run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(2, len(runs), figsize=(4 * len(runs), 8), squeeze=False)
    for column, run in enumerate(runs):
        a, _, c, _, e, f = run.farsite.georef.transform
        rows, cols = run.arrival_s.shape
        extent = (c, c + a * cols, f + e * rows, f)
        hours = [h.time_s / 60.0 for h in run.hours]
        for row, (name, minutes) in enumerate((("firedevs", run.arrival_s / 60.0), ("FARSITE", run.farsite.values))):
            axis = axes[row][column]
            # Unburned cells as a finite time past the last hour, so that the last contour closes.
            filled = np.where(np.isnan(minutes), hours[-1] + 60.0, minutes)
            axis.contour(filled, levels=hours, extent=extent, origin="upper", cmap="viridis")
            axis.set_title(f"{name}: {run.label}", fontsize=9)
            axis.set_aspect("equal")
            axis.tick_params(labelsize=6)
    figure.suptitle("FARSITE flatland: hourly perimeters, firedevs (top, Moore-8) and FARSITE (bottom)")
    figure.tight_layout()
    figure.savefig(path, dpi=90)
    plt.close(figure)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=shared_data(), help="the shared data folder")
    parser.add_argument("--dead-moisture", choices=[m.value for m in DeadMoistureModel],
                        default=DeadMoistureModel.FARSITE_NELSON_2000.value)  # fmt: skip
    parser.add_argument("--picture", type=Path, help="write the side-by-side perimeters here (PNG)")
    args = parser.parse_args(argv)
    flatland = args.data / "farsite-flatland"
    if not flatland.is_dir():
        print(f"no farsite-flatland under {args.data}: give --data or set FIREDEVS_SHARED_DATA", file=sys.stderr)
        return 2
    runs = compare_all(flatland, DeadMoistureModel(args.dead_moisture))
    print(table(runs))
    if args.picture is not None:
        picture(runs, args.picture)
        print(f"\nwrote {args.picture}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
