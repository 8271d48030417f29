"""The files of an ensemble, all or none: burn probability and arrival-time statistics as GeoTIFFs on the
scenario's grid and CRS, runs.csv, a PNG map of the probability with a colour bar, summary.json and the
scenario as TOML."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

import numpy as np
from PIL import Image, ImageDraw

from firedevs import __version__
from firedevs.ensemble.draws import check_members
from firedevs.ensemble.engine import (
    BatchResult,
    Checkpoint,
    EnsemblePlan,
    EnsembleResult,
    check_workers,
    checkpoint_dir,
    compute_ensemble,
    manifest,
)
from firedevs.ensemble.sums import BINS_PER_OCTAVE, SUM_QUANTUM_S
from firedevs.forest.outputs import MIN_MAP_PIXELS, SCENARIO_FILE, SUMMARY_FILE, check_output_dir, write_directory
from firedevs.forest.scenario import Scenario, scenario_to_toml
from firedevs.gis import write_raster

BURN_PROBABILITY_FILE = "burn_probability.tif"
MEAN_ARRIVAL_FILE = "arrival_time_mean.tif"
PERCENTILES = (10, 50, 90)
RUNS_FILE = "runs.csv"
MAP_FILE = "burn_probability.png"
RUNS_COLUMNS = ("run", "seed", "wind_speed_offset_mps", "wind_from_offset_deg", "dead_moisture_offset",
                "ignition_cells", "burned_ha", "end_time_s")  # fmt: skip

# The map's colour ramp, probability 0 to 1: pale yellow through orange to dark red (a sequential ramp
# readable in grey); linear between these stops.
_RAMP_STOPS = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
_RAMP_COLOURS = np.array([(255, 255, 204), (254, 204, 92), (253, 141, 60), (240, 59, 32), (128, 0, 38)], float)
_BAR_WIDTH_PX = 24
_LEGEND_WIDTH_PX = 80
_MARGIN_PX = 10


def percentile_file(percentile: int) -> str:
    return f"arrival_time_p{percentile}.tif"


def colours(probability: np.ndarray) -> np.ndarray:
    """RGB (uint8) of each probability in [0, 1] on the map's ramp."""
    channels = [np.interp(probability, _RAMP_STOPS, _RAMP_COLOURS[:, k]) for k in range(3)]
    return np.rint(np.stack(channels, axis=-1)).astype(np.uint8)


def probability_map(probability: np.ndarray) -> Image.Image:
    """The probability map, each cell a square of pixels, with a colour bar labelled 0 to 1 on its right."""
    rows, cols = probability.shape
    scale = max(1, math.ceil(MIN_MAP_PIXELS / max(rows, cols)))
    pixels = np.repeat(np.repeat(colours(probability), scale, axis=0), scale, axis=1)
    height, width = pixels.shape[:2]
    image = Image.new("RGB", (width + _LEGEND_WIDTH_PX + 2 * _MARGIN_PX, height + 4 * _MARGIN_PX), "white")
    image.paste(Image.fromarray(pixels, mode="RGB"), (_MARGIN_PX, _MARGIN_PX))
    # The bar: probability 1 at the top, 0 at the bottom.
    ramp = np.linspace(1.0, 0.0, height)[:, None].repeat(_BAR_WIDTH_PX, axis=1)
    bar_left = width + 2 * _MARGIN_PX
    image.paste(Image.fromarray(colours(ramp), mode="RGB"), (bar_left, _MARGIN_PX))
    draw = ImageDraw.Draw(image)
    draw.rectangle((bar_left, _MARGIN_PX, bar_left + _BAR_WIDTH_PX - 1, _MARGIN_PX + height - 1), outline="black")
    for tick in (0.0, 0.25, 0.5, 0.75, 1.0):
        y = _MARGIN_PX + round((1.0 - tick) * (height - 1))
        draw.line((bar_left + _BAR_WIDTH_PX, y, bar_left + _BAR_WIDTH_PX + 4, y), fill="black")
        draw.text((bar_left + _BAR_WIDTH_PX + 7, y - 5), f"{tick:g}", fill="black")
    draw.text((bar_left, _MARGIN_PX + height - 1 + 1), "P(burn)", fill="black")
    return image


def _write_raster(result: EnsembleResult, path: Path, array: np.ndarray, description: str, units_name: str) -> None:
    tags = {"scenario": result.scenario.name, "runs": str(result.plan.runs), "seed": str(result.plan.seed),
            "software": f"firedevs {__version__}"}  # fmt: skip
    write_raster(path, array, result.scenario.georeference(), description=description, units_name=units_name,
                 nodata=math.nan, tags=tags)  # fmt: skip


def _write_runs(result: EnsembleResult, path: Path) -> None:
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(RUNS_COLUMNS)
        for record in result.records:
            inputs = record.inputs
            cells = "" if inputs.ignition_cells is None else " ".join(f"{r}:{c}" for r, c in inputs.ignition_cells)
            # repr: the shortest text that reads back as the same float.
            writer.writerow((inputs.run, inputs.seed, repr(inputs.wind_speed_offset_mps),
                             repr(inputs.wind_from_offset_deg), repr(inputs.dead_moisture_offset), cells,
                             repr(record.burned_ha), repr(record.end_time_s)))  # fmt: skip


def ensemble_summary(scenario: Scenario, plan: EnsemblePlan) -> dict[str, object]:
    """The content of summary.json: the ensemble's arguments (its manifest) and what its files hold."""
    return {
        "kind": "ensemble",
        "scenario": scenario.name,
        "manifest": manifest(scenario, plan),
        "rasters": {"burn_probability": BURN_PROBABILITY_FILE, "arrival_time_mean_s": MEAN_ARRIVAL_FILE,
                    **{f"arrival_time_p{p}_s": percentile_file(p) for p in PERCENTILES}},
        "percentile_method": f"nearest rank, read on a histogram of {BINS_PER_OCTAVE} bins per doubling of time",
        "arrival_sum_quantum_s": SUM_QUANTUM_S,
        "runs_file": RUNS_FILE,
        "map": MAP_FILE,
    }  # fmt: skip


def write_ensemble_outputs(result: EnsembleResult, out_dir: Path) -> list[Path]:
    """Write every file of `result` into `out_dir` at once (missing, empty or a previous firedevs output)."""
    sums, edges = result.sums, result.plan.edges()

    def write_all(staging: Path) -> list[str]:
        probability = sums.burn_probability()
        _write_raster(result, staging / BURN_PROBABILITY_FILE, probability, "fraction of the runs that burned the cell", "1")
        _write_raster(result, staging / MEAN_ARRIVAL_FILE, sums.mean_arrival_s(),
                      "mean arrival time over the runs that burned the cell; NaN: none did", "s")  # fmt: skip
        names = [BURN_PROBABILITY_FILE, MEAN_ARRIVAL_FILE]
        for percentile in PERCENTILES:
            name = percentile_file(percentile)
            _write_raster(result, staging / name, sums.arrival_percentile_s(percentile / 100, edges),
                          f"{percentile}th percentile of the arrival time over the runs that burned the cell", "s")  # fmt: skip
            names.append(name)
        _write_runs(result, staging / RUNS_FILE)
        probability_map(probability).save(staging / MAP_FILE)
        text = json.dumps(ensemble_summary(result.scenario, result.plan), indent=2, allow_nan=False)
        (staging / SUMMARY_FILE).write_text(text + "\n")
        (staging / SCENARIO_FILE).write_text(scenario_to_toml(result.scenario, relative_to=staging))
        return [*names, RUNS_FILE, MAP_FILE, SUMMARY_FILE, SCENARIO_FILE]

    return write_directory(out_dir, write_all)


def completed_output(out_dir: Path, scenario: Scenario, plan: EnsemblePlan) -> bool:
    """Whether `out_dir` already holds the finished outputs of this very ensemble."""
    path = out_dir / SUMMARY_FILE
    if not path.is_file():
        return False
    try:
        stored = json.loads(path.read_text())
    except (OSError, ValueError):
        return False
    return isinstance(stored, dict) and stored.get("manifest") == manifest(scenario, plan)


def run_ensemble(
    scenario: Scenario,
    plan: EnsemblePlan,
    out_dir: Path,
    *,
    scheduler: str | None = None,
    workers: int = 2,
    progress_stream: TextIO | None = None,
    on_batch: Callable[[BatchResult, object], None] | None = None,
) -> EnsembleResult | None:
    """Run (or resume) the ensemble and write its outputs into `out_dir`; None when `out_dir` already held
    the finished outputs of the same ensemble (nothing to compute)."""
    out_dir = Path(out_dir)
    check_output_dir(out_dir)  # refuse now, not after the runs
    if scheduler is None:
        check_workers(workers)
    check_members(scenario, plan.seed, plan.runs)  # no run may fail on a worker for its inputs
    checkpoint_path = checkpoint_dir(out_dir)
    if not checkpoint_path.exists() and completed_output(out_dir, scenario, plan):
        return None
    checkpoint = Checkpoint(checkpoint_path, manifest(scenario, plan))
    result = compute_ensemble(scenario, plan, checkpoint, scheduler=scheduler, workers=workers,
                              progress_stream=progress_stream, on_batch=on_batch)
    write_ensemble_outputs(result, out_dir)
    checkpoint.remove()
    return result
