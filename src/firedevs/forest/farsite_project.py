"""A FARSITE project (inputs file, landscape, ignition, barriers) as a firedevs `Scenario`.

What is taken from the project's own files, nothing fitted (see docs/farsite.md):

- start, end: the run lasts ``FarsiteProject.duration_s``; report times every hour of it (FARSITE's
  perimeters of the flatland runs are hourly);
- the RAWS stream: one `WeatherEntry` per record in force during the run (a record before the start holds
  at time 0), its wind at the stream's height (20 ft for English streams, already in m/s), adjusted to
  midflame by Albini and Baughman's unsheltered factor of each cell's fuel depth, as FARSITE's
  ``windreduct`` does without canopy;
- the dead fuel moistures: with `DeadMoistureModel.FARSITE_NELSON_2000` (the default, since FARSITE always
  conditions) each entry carries the moistures `condition_dead_moistures` gives at the *middle* of the
  entry's interval (docs/fire.md: at the middle the hour's mean rate is met within 0.06 %, at its start it
  is over-stated by up to 2.9 %); an interval longer than ``FARSITE_TIMESTEP`` (or than the conditioning's
  hour) is split into pieces no longer than that, each with its own moistures;
- ignitions: the cells the ignition file's features touch (`PolygonCells.TOUCHED`, what FARSITE's arrival
  grids show), lit at time 0; barriers: the cells a barrier touches become nonflammable (`barrier_mask`),
  which no move of the 8, 16 or 24 neighbourhood crosses (the move-path rule, `forest.spread.move_paths`);
- the neighbourhood is firedevs' own choice (FARSITE's front is a vector one): 8 unless asked for.

What the model does not do (`FarsiteProject.ignored`: spotting, crown fire, acceleration, ...) is returned
as warnings for the caller to print, never dropped.
"""

from __future__ import annotations

import math
import os
import re
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from firedevs.errors import DataFileError, ScenarioError
from firedevs.fire import DeadMoistureModel, FuelMoisture, MoistureSite, Neighbourhood, condition_dead_moistures
from firedevs.forest._toml import check_keys, choice, file_path, neighbourhood_at
from firedevs.forest.scenario import (
    BUILTIN_SCENARIOS,
    MOISTURE_MODEL_KEY,
    Ignition,
    Scenario,
    WeatherEntry,
    barrier_paths_from_document,
    landscape_from_document,
    load_scenario,
    read_scenario_document,
)
from firedevs.gis import (
    Landscape,
    PolygonCells,
    barrier_mask,
    ignition_cells,
    lcp_latitude_deg,
    read_farsite_input,
    read_lcp,
)
from firedevs.gis.farsite import FarsiteFeature, FarsiteProject

#: The conditioning's step for the 10-h stick (FARSITE's ``MoistCalcInterval``: 60 min), s: the longest
#: interval one evaluation of the moistures stands for.
CONDITIONING_STEP_S = 3600.0
#: Report times of a FARSITE project: hourly.
REPORT_INTERVAL_S = 3600.0

#: Relief (m) above which one conditioning site is warned about: FARSITE's elevation classes are 200 m.
_ONE_SITE_RELIEF_M = 200.0

_FARSITE_KEYS = (("input",), ("lcp", "ignition"))
_FARSITE_TOP = ("name", "farsite", "moisture", "barrier", "landscape", "run")
#: What a [farsite] scenario's [run] may say: the project gives the times, firedevs chooses the neighbourhood.
_FARSITE_RUN_KEYS = ("neighbourhood",)


@dataclass(frozen=True)
class FarsiteRun:
    """A FARSITE project made a scenario, and what the caller must warn about (one line each)."""

    scenario: Scenario
    project: FarsiteProject
    dead_moisture: DeadMoistureModel
    warnings: tuple[str, ...]


def _on_map(landscape: Landscape, what: str) -> None:
    if landscape.georef is None:
        raise DataFileError(f"{what} are vector files in map coordinates; the landscape has no georeference")


def barrier_cells(paths: Sequence[Path], landscape: Landscape) -> list[tuple[int, int]]:
    """The (row, col) cells the barrier files make nonflammable: every cell a barrier touches."""
    _on_map(landscape, "barriers")
    mask = np.zeros((landscape.rows, landscape.cols), dtype=bool)
    for path in paths:
        mask |= barrier_mask(path, rows=landscape.rows, cols=landscape.cols, georef=landscape.georef)
    return [(int(r), int(c)) for r, c in np.argwhere(mask)]


def _scenario_name(project: FarsiteProject) -> str:
    name = re.sub(r"[^A-Za-z0-9._-]", "-", project.path.stem).lstrip("._-")[:64]
    return name or "farsite"


def _moisture(project: FarsiteProject, landscape: Landscape) -> tuple[FuelMoisture, list[str]]:
    """The project's initial moistures: the line of the landscape's fuel models (one uniform moisture)."""
    fuel = np.asarray(landscape.fuel)
    flammable = ~landscape.nonflammable()
    counts = Counter(dict(zip(*np.unique(fuel[flammable], return_counts=True), strict=True)))
    if not counts:
        return project.moisture_for(0), []
    lines = {int(code): project.moisture_for(int(code)) for code in counts}
    most_common = int(counts.most_common(1)[0][0])
    chosen = lines[most_common]
    differing = sorted(code for code, moisture in lines.items() if moisture != chosen)
    if not differing:
        return chosen, []
    # The model burns one moisture everywhere; say which line stands for the others.
    return chosen, [
        f"{project.path}: FUEL_MOISTURES_DATA gives fuel models {', '.join(map(str, differing))} moistures of "
        f"their own; firedevs burns one moisture everywhere, fuel model {most_common}'s (the most common "
        "flammable fuel of the landscape)"
    ]


def _flammable_ignitions(
    path: Path, cells: Sequence[tuple[int, int]], landscape: Landscape, barriers: Sequence[tuple[int, int]]
) -> tuple[list[tuple[int, int]], list[str]]:
    """The cells an ignition file touches that can burn, and a warning naming those left unlit.

    A polygon's touched cells may reach a road, water or a barrier along its edge, which FARSITE does not
    ignite either; an ignition with no cell that can burn is an error naming its file."""
    flammable = ~landscape.nonflammable()
    blocked = set(barriers)
    kept = [(int(r), int(c)) for r, c in cells if flammable[r, c] and (int(r), int(c)) not in blocked]
    unlit = len(cells) - len(kept)
    if not kept:
        raise DataFileError(f"{path}: all {len(cells)} cells its features touch are nonflammable (no data, a "
                            "nonburnable fuel, or a barrier); expected at least one cell that can burn")  # fmt: skip
    note = [f"{path}: {unlit} of the {len(cells)} cells its features touch are nonflammable (no data, a "
            "nonburnable fuel, or a barrier) and are not lit"] if unlit else []  # fmt: skip
    return kept, note


def _intervals(start_s: float, end_s: float, longest_s: float) -> list[tuple[float, float]]:
    pieces = max(1, math.ceil((end_s - start_s) / longest_s - 1e-9))
    edges = np.linspace(start_s, end_s, pieces + 1)
    return list(zip(edges[:-1].tolist(), edges[1:].tolist(), strict=True))


def farsite_scenario(
    input_path: str | Path,
    *,
    lcp: str | Path | None = None,
    landscape: Landscape | None = None,
    ignition: str | Path | None = None,
    barriers: Sequence[str | Path] = (),
    dead_moisture: DeadMoistureModel = DeadMoistureModel.FARSITE_NELSON_2000,
    name: str | None = None,
    neighbourhood: Neighbourhood = Neighbourhood.MOORE_8,
) -> FarsiteRun:
    """The scenario of a FARSITE project: its inputs file, its landscape (an `.lcp` file, or a landscape read
    otherwise), its ignition file (default: the inputs file's ``FARSITE_IGNITION_FILE``) and barriers, run on
    ``neighbourhood``."""
    project = read_farsite_input(input_path)
    if landscape is None:
        if lcp is None:
            raise DataFileError(f"{project.path}: a FARSITE project needs its landscape (an .lcp file)")
        landscape = read_lcp(lcp)
    _on_map(landscape, "ignitions and barriers")
    ignition_path = Path(ignition) if ignition is not None else project.ignition_path
    if ignition_path is None:
        raise DataFileError(f"{project.path}: no ignition file given, and the inputs file names none "
                            "(FARSITE_IGNITION_FILE)")  # fmt: skip
    barrier_paths = [Path(p) for p in barriers] or ([project.barrier_path] if project.barrier_path else [])
    cells = ignition_cells(ignition_path, rows=landscape.rows, cols=landscape.cols, georef=landscape.georef,
                           polygon_cells=PolygonCells.TOUCHED)  # fmt: skip
    nonflammable = barrier_cells(barrier_paths, landscape)
    cells, ignition_note = _flammable_ignitions(ignition_path, cells, landscape, nonflammable)
    initial, warnings = _moisture(project, landscape)
    warnings += ignition_note
    duration = project.duration_s
    stream = project.weather
    records = stream.records
    # The record in force at the start (the last at or before it), then each later one before the end.
    in_force = [k for k, record in enumerate(records) if record.time_s <= 0.0][-1:]
    in_force += [k for k, record in enumerate(records) if 0.0 < record.time_s < duration]
    times = [max(records[k].time_s, 0.0) for k in in_force] + [duration]
    history = None
    if dead_moisture is not DeadMoistureModel.NONE:
        site, site_note = _moisture_site(landscape, lcp, stream.elevation_m)
        if site_note:
            warnings.append(site_note)
        history = condition_dead_moistures(dead_moisture, initial, records, project.start, stream.elevation_m, site,
                                           end_s=duration)  # fmt: skip
    longest = min(project.time_step_s, CONDITIONING_STEP_S)
    weather = []
    for k, begin, end in zip(in_force, times[:-1], times[1:], strict=True):
        record = records[k]
        pieces = _intervals(begin, end, longest) if history is not None else [(begin, end)]
        for low, high in pieces:
            moisture = None if history is None else history.moisture_at(0.5 * (low + high))
            weather.append(WeatherEntry(low, record.wind_speed_mps, record.wind_from_deg, moisture))
    ignored = [f for f in project.ignored
               if not (history is not None and f.feature is FarsiteFeature.FUEL_MOISTURE_CONDITIONING)]  # fmt: skip
    warnings = [f"{project.path}: {feature.message}" for feature in ignored] + warnings
    report_times = tuple(float(t) for t in np.arange(REPORT_INTERVAL_S, duration + 0.5, REPORT_INTERVAL_S))
    scenario = Scenario(
        name=name if name is not None else _scenario_name(project),
        moisture=initial,
        weather=tuple(weather),
        ignitions=tuple(Ignition(int(r), int(c), 0.0) for r, c in cells),
        nonflammable=tuple(nonflammable),
        until_s=duration,
        report_times_s=report_times,
        landscape=landscape,
        wind_height=stream.wind_height,
        neighbourhood=neighbourhood,
    )
    return FarsiteRun(scenario, project, dead_moisture, tuple(warnings))


def _moisture_site(landscape: Landscape, lcp: str | Path | None, station_elevation_m: float) -> tuple[MoistureSite, str]:
    """One conditioning site for the whole landscape: the LCP header's latitude, the median elevation of
    the flammable cells, flat and open.  FARSITE keeps one stick per (elevation, slope, aspect, cover)
    class; a landscape with relief gets a warning saying the moistures are those of one site."""
    source = lcp if lcp is not None else (landscape.source.lcp if landscape.source is not None else None)
    if source is None:
        raise DataFileError("dead fuel moisture conditioning needs the latitude, which firedevs reads from an .lcp "
                            "file's header; give the landscape as an .lcp file, or choose the moisture model 'none'")
    latitude = lcp_latitude_deg(source)
    flammable = ~landscape.nonflammable()
    elevation, relief = station_elevation_m, 0.0
    if landscape.elevation_m is not None and flammable.any():
        heights = np.asarray(landscape.elevation_m)[flammable]
        elevation, relief = float(np.median(heights)), float(np.ptp(heights))
    sloped = flammable.any() and float(np.asarray(landscape.slope)[flammable].max()) > 0.0
    note = ""
    if sloped or relief > _ONE_SITE_RELIEF_M:
        note = (f"dead fuel moistures are conditioned for one site (latitude {latitude:g}, elevation "
                f"{elevation:.0f} m, flat, open): FARSITE's per-site classes of slope, aspect and elevation are "
                "not modelled")  # fmt: skip
    return MoistureSite(latitude_deg=latitude, elevation_m=elevation), note


def scenario_from_farsite_document(document: Mapping[str, Any], base_dir: Path) -> Scenario:
    """A scenario from a TOML document with a [farsite] table (paths relative to `base_dir`); its warnings
    are dropped here: a caller that reports them uses `load_scenario_with_warnings`."""
    return farsite_run_from_document(document, base_dir).scenario


def load_scenario_with_warnings(source: str | os.PathLike[str]) -> tuple[Scenario, tuple[str, ...]]:
    """`load_scenario`, and for a scenario file with a [farsite] table the project's warnings."""
    if isinstance(source, str) and source in BUILTIN_SCENARIOS:
        return BUILTIN_SCENARIOS[source], ()
    path = Path(source)
    document = read_scenario_document(path)
    if "farsite" not in document:
        return load_scenario(path), ()
    try:
        run = farsite_run_from_document(document, path.parent)
    except (ScenarioError, DataFileError) as error:
        raise type(error)(f"{path}: {error}") from None
    return run.scenario, run.warnings


def farsite_run_from_document(document: Mapping[str, Any], base_dir: Path) -> FarsiteRun:
    """[farsite] input, lcp, ignition; optional [moisture] model, [[barrier]] path, [landscape] for lcp,
    [run] neighbourhood."""
    check_keys("scenario", document, ("name", "farsite"), _FARSITE_TOP[2:])
    table = document["farsite"]
    if not isinstance(table, dict):
        raise ScenarioError(f"farsite: must be a table [farsite], got {type(table).__name__}")
    check_keys("[farsite]", table, *_FARSITE_KEYS)
    moisture = document.get("moisture", {})
    if not isinstance(moisture, dict):
        raise ScenarioError(f"moisture: must be a table [moisture], got {type(moisture).__name__}")
    check_keys("[moisture]", moisture, (), (MOISTURE_MODEL_KEY,))
    model = DeadMoistureModel(choice(f"[moisture] {MOISTURE_MODEL_KEY}",
                                     moisture.get(MOISTURE_MODEL_KEY, DeadMoistureModel.FARSITE_NELSON_2000.value),
                                     tuple(m.value for m in DeadMoistureModel)))  # fmt: skip
    run = document.get("run", {})
    if not isinstance(run, dict):
        raise ScenarioError(f"run: must be a table [run], got {type(run).__name__}")
    # The project's own files give the times and report times; only the neighbourhood is firedevs' choice.
    check_keys("[run] (of a [farsite] scenario)", run, (), _FARSITE_RUN_KEYS)
    neighbourhood = neighbourhood_at("[run] neighbourhood", run.get("neighbourhood", Neighbourhood.MOORE_8))
    if ("lcp" in table) == ("landscape" in document):
        raise ScenarioError("[farsite]: give the landscape either as [farsite] lcp or as a [landscape] table")
    landscape = landscape_from_document(document, base_dir) if "landscape" in document else None
    barriers = barrier_paths_from_document(document, base_dir)
    return farsite_scenario(
        file_path("[farsite] input", table["input"], base_dir),
        lcp=file_path("[farsite] lcp", table["lcp"], base_dir) if "lcp" in table else None,
        landscape=landscape,
        ignition=file_path("[farsite] ignition", table["ignition"], base_dir) if "ignition" in table else None,
        barriers=barriers,
        dead_moisture=model,
        name=document["name"],
        neighbourhood=neighbourhood,
    )
