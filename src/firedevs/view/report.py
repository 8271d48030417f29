"""Build report.html: one self-contained page (data, script and style inline) for a run, a comparison of
the two forms, or an ensemble, from the files of its output directory.

The arrival times travel as uint16 codes ceil(t / q) with a quantum q that is a power of two seconds (the
least that fits the run's last arrival in 65,533 steps), deflate-compressed and base64-encoded; the page
inflates them with the browser's DecompressionStream.  Because q is a power of two, a slider time t = m q
is exact in binary and "arrival <= t" is exactly "code <= m": the page's burned-cell counts are those of
arrival_time.tif at every slider position.  Grids longer than MAX_PAGE_CELLS on a side are drawn in blocks
(each the earliest arrival of its cells, as firedevs.forest.maps draws large grids), and the page says so;
the counts and the curve come from every cell all the same (a histogram of the codes of the full grid).
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import math
import re
import zlib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from PIL import Image

from firedevs import __version__
from firedevs.errors import FiredevsError
from firedevs.forest.outputs import ARRIVAL_TIME_FILE, MIN_MAP_PIXELS, PHASE_COLOURS, SCENARIO_FILE, SUMMARY_FILE
from firedevs.forest.perimeters import PERIMETERS_FILE
from firedevs.forest.result import CellPhase, FireResult
from firedevs.forest.scenario import BUILTIN_SCENARIOS, Form, Scenario, load_scenario
from firedevs.forest.worker import FormRun
from firedevs.gis import GeoReference, read_raster

REPORT_FILE = "report.html"
#: The page draws at most this many cells (or blocks of cells) along a side.
MAX_PAGE_CELLS = 2048
#: Codes of the arrival grid: 0..MAX_CODE are ceil(t / quantum); then never burned, and nonflammable.
MAX_CODE = 65533
UNBURNED_CODE = 65535
NONFLAMMABLE_CODE = 65534
_COMPARE_FORMS = (Form.COUPLED, Form.ATOMIC)
_ENSEMBLE_PROBABILITY_FILE = "burn_probability.tif"


class ViewError(FiredevsError):
    """The directory holds no output the viewer knows (a run, a comparison or an ensemble)."""


@dataclass(frozen=True)
class EncodedArrivals:
    """Arrival times of a grid as the page receives them."""

    quantum_s: float  # a power of two
    block: int  # cells per drawn pixel along a side
    codes: np.ndarray  # uint16 (rows / block, cols / block)
    histogram_codes: np.ndarray  # uint16: the distinct codes of the burned cells of the full grid
    histogram_counts: np.ndarray  # uint32: how many cells hold each


def arrival_quantum_s(last_arrival_s: float) -> float:
    """The least power of two seconds q with ceil(last_arrival_s / q) <= MAX_CODE."""
    if last_arrival_s <= 0.0:
        return 1.0
    exponent = math.ceil(math.log2(last_arrival_s / MAX_CODE))
    # log2 may round either way: step until the largest code fits and half the quantum would not.
    while math.ceil(last_arrival_s / 2.0**exponent) > MAX_CODE:
        exponent += 1
    while math.ceil(last_arrival_s / 2.0 ** (exponent - 1)) <= MAX_CODE:
        exponent -= 1
    return 2.0**exponent


def page_block(rows: int, cols: int) -> int:
    """The side, in cells, of the blocks a page draws of a rows x cols grid."""
    return max(1, math.ceil(max(rows, cols) / MAX_PAGE_CELLS))


def encode_arrivals(arrival_s: np.ndarray, nonflammable: np.ndarray, quantum_s: float) -> EncodedArrivals:
    """Codes ceil(t / quantum) of the (block-earliest) arrivals, and the histogram of the full grid's codes."""
    from firedevs.forest.maps import earliest_by_block

    burned = ~np.isnan(arrival_s)
    # Division by a power of two is exact, so the ceiling is that of the exact quotient.
    full_codes = np.ceil(arrival_s[burned] / quantum_s)
    if full_codes.size and full_codes.max() > MAX_CODE:
        raise ViewError(f"arrival times up to {arrival_s[burned].max()} s do not fit quantum {quantum_s} s")
    histogram_codes, histogram_counts = np.unique(full_codes.astype(np.uint16), return_counts=True)
    block = page_block(*arrival_s.shape)
    earliest = earliest_by_block(arrival_s, block) if block > 1 else arrival_s
    codes = np.full(earliest.shape, UNBURNED_CODE, dtype=np.uint16)
    codes[nonflammable[::block, ::block]] = NONFLAMMABLE_CODE
    burned_blocks = ~np.isnan(earliest)
    codes[burned_blocks] = np.ceil(earliest[burned_blocks] / quantum_s).astype(np.uint16)
    return EncodedArrivals(quantum_s, block, codes, histogram_codes, histogram_counts.astype(np.uint32))


def pack(array: np.ndarray) -> str:
    """Little-endian bytes of `array`, zlib-deflated, base64: what the page's unpack() reads back."""
    little = array.astype(array.dtype.newbyteorder("<"), copy=False)
    return base64.b64encode(zlib.compress(np.ascontiguousarray(little).tobytes(), 9)).decode("ascii")


def png_data_url(rgb: np.ndarray) -> str:
    """An (h, w, 3) uint8 image as a PNG data: URL."""
    buffer = io.BytesIO()
    Image.fromarray(rgb, mode="RGB").save(buffer, format="PNG", optimize=True)
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def _hex(rgb: tuple[float, ...]) -> str:
    return "#" + "".join(f"{round(float(v) * 255):02x}" for v in rgb[:3])


def _read_json(path: Path) -> dict:
    try:
        document = json.loads(path.read_text())
    except (OSError, ValueError) as error:
        raise ViewError(f"cannot read {str(path)!r}: {error}") from None
    if not isinstance(document, dict):
        raise ViewError(f"{str(path)!r}: expected a JSON object, got {type(document).__name__}")
    return document


# The figures of a run's summary.json that the page needs: each a number (None: not measured, where allowed).
_RUN_NUMBERS = ("end_time_s", "wall_s", "simulate_s", "build_s", "peak_rss_mib")


def _summary_number(path: Path, summary: dict, key: str, *, optional: bool = False) -> float | None:
    value = summary.get(key)
    if value is None and optional and key in summary:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
        raise ViewError(f"{str(path)!r}: {key}: expected a finite number >= 0"
                        f"{' or null' if optional else ''}, got {value!r}{'' if key in summary else ' (missing)'}")  # fmt: skip
    return value


def _summary_form(path: Path, summary: dict) -> Form:
    try:
        return Form(summary.get("form"))
    except ValueError:
        raise ViewError(f"{str(path)!r}: form: expected one of {', '.join(form.value for form in Form)}, "
                        f"got {summary.get('form')!r}") from None  # fmt: skip


def _summary_count(path: Path, summary: dict, key: str) -> int:
    value = summary.get(key)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ViewError(f"{str(path)!r}: {key}: expected a whole number >= 0, got {value!r}")
    return value


def _require_files(out_dir: Path, names: tuple[str, ...]) -> None:
    """Every file of `names` is in `out_dir`: a run's output that lost one is named as such."""
    missing = [name for name in names if not (out_dir / name).is_file()]
    if missing:
        raise ViewError(f"{str(out_dir)!r} lacks {', '.join(missing)}: not a complete firedevs output")


def _arrival_times(out_dir: Path, scenario: Scenario) -> tuple[np.ndarray, GeoReference]:
    """arrival_time.tif, checked against the scenario beside it: its grid's shape, times >= 0 or NaN."""
    path = out_dir / ARRIVAL_TIME_FILE
    arrival, georef = read_raster(path, "arrival time")
    expected = (scenario.grid.rows, scenario.grid.cols)
    if arrival.shape != expected:
        raise ViewError(f"{str(path)!r}: {arrival.shape[0]} x {arrival.shape[1]} cells, but its {SCENARIO_FILE} "
                        f"has a grid of {expected[0]} x {expected[1]}")  # fmt: skip
    bad = ~np.isnan(arrival) & ~(np.isfinite(arrival) & (arrival >= 0.0))
    if np.any(bad):
        row, col = np.unravel_index(int(np.argmax(bad)), bad.shape)
        raise ViewError(f"{str(path)!r}: {int(np.count_nonzero(bad))} cell(s) hold no arrival time (expected a "
                        f"finite time >= 0 s, or NaN), first {float(arrival[row, col])!r} at row {row}, col {col}")  # fmt: skip
    return arrival, georef


def _load_run(out_dir: Path) -> tuple[FireResult, GeoReference, str]:
    """The run of a `firedevs run` directory, from its files: scenario, arrival times, figures; the
    georeference of its rasters; the scenario's text."""
    _require_files(out_dir, (SUMMARY_FILE, SCENARIO_FILE, ARRIVAL_TIME_FILE))
    summary_path = out_dir / SUMMARY_FILE
    summary = _read_json(summary_path)
    scenario_path = out_dir / SCENARIO_FILE
    scenario = load_scenario(scenario_path)
    arrival, georef = _arrival_times(out_dir, scenario)
    numbers = {key: _summary_number(summary_path, summary, key) for key in _RUN_NUMBERS}
    result = FireResult(
        scenario=scenario, form=_summary_form(summary_path, summary), arrival_time_s=arrival, snapshots={},
        ignited_cells=_summary_count(summary_path, summary, "ignited_cells"), **numbers,
        model_bytes=_summary_number(summary_path, summary, "model_bytes", optional=True),
    )  # fmt: skip
    return result, georef, scenario_path.read_text()


def _grid_data(scenario: Scenario, georef: GeoReference, block: int) -> dict[str, object]:
    rows, cols = scenario.grid.rows, scenario.grid.cols
    page_rows, page_cols = -(-rows // block), -(-cols // block)
    return {
        "rows": rows, "cols": cols, "block": block, "page_rows": page_rows, "page_cols": page_cols,
        "scale": max(1, math.ceil(MIN_MAP_PIXELS / max(page_rows, page_cols))),
        "cell_size_m": scenario.grid.cell_size_m, "transform": list(georef.transform),
        "map_units_per_m": georef.transform[0] / scenario.grid.cell_size_m, "has_crs": georef.crs_wkt is not None,
    }  # fmt: skip


def _arrival_data(encoded: EncodedArrivals) -> dict[str, object]:
    return {
        "quantum_s": encoded.quantum_s, "codes": pack(encoded.codes),
        "histogram_codes": pack(encoded.histogram_codes), "histogram_counts": pack(encoded.histogram_counts),
    }  # fmt: skip


def _background(result: FireResult, georef: GeoReference, block: int) -> tuple[str, list[dict[str, str]], str]:
    """The landscape under the fire (hillshade, else a colour per fuel model, as perimeters.png draws it):
    a PNG data URL, its legend, and what it is."""
    from firedevs.forest.maps import PictureGrid, _fuel_background

    landscape = result.scenario.cell_landscape()
    every = (slice(None, None, block), slice(None, None, block))
    elevation = None if landscape.elevation_m is None else np.asarray(landscape.elevation_m[every], np.float64)
    grid = PictureGrid(
        block=block, arrival_s=np.empty((0, 0)), fuel=np.asarray(landscape.fuel[every]),
        nonflammable=np.asarray(landscape.nonflammable()[every]), elevation_m=elevation,
        extent=(0.0, 0.0, 0.0, 0.0), bounds=(0.0, 0.0, 0.0, 0.0), map_units_per_m=1.0,
    )  # fmt: skip
    rgb, patches = _fuel_background(result, grid)
    kind = "hillshade of the elevation" if elevation is not None and np.ptp(elevation) > 0 else "fuel models"
    legend = [{"label": patch.get_label(), "colour": _hex(patch.get_facecolor())} for patch in patches]
    return png_data_url(np.rint(np.clip(rgb, 0.0, 1.0) * 255).astype(np.uint8)), legend, kind


def _perimeters(out_dir: Path, georef: GeoReference, block: int) -> list[dict[str, object]]:
    """Each perimeter's rings in page pixels (columns and rows of blocks, fractional), with its time and area."""
    path = out_dir / PERIMETERS_FILE
    if not path.is_file():
        return []
    a, _, c, _, e, f = georef.transform
    found = []
    document = _read_json(path)
    try:
        for feature in document.get("features", []):
            geometry = feature.get("geometry") or {}
            polygons = geometry.get("coordinates", [])
            if geometry.get("type") == "Polygon":
                polygons = [polygons]
            rings = [[[round((float(x) - c) / a / block, 3), round((float(y) - f) / e / block, 3)] for x, y, *_ in ring]
                     for polygon in polygons for ring in polygon]  # fmt: skip
            properties = feature.get("properties", {})
            found.append({"time_s": properties.get("time_s"), "burned_ha": properties.get("burned_ha"),
                          "final": bool(properties.get("final")), "rings": rings})  # fmt: skip
    except (AttributeError, TypeError, ValueError):
        # A feature that is not an object, coordinates that are not rings of [x, y] numbers.
        raise ViewError(f"{str(path)!r}: expected a GeoJSON FeatureCollection of Polygon or MultiPolygon "
                        f"features, as firedevs run writes it; feature {len(found) + 1} is not one") from None  # fmt: skip
    return found


def _run_summary(summary: dict) -> dict[str, object]:
    keys = ("scenario", "form", "rows", "cols", "cells", "ignited_cells", "end_time_s", "wall_s", "simulate_s",
            "build_s", "peak_rss_mib", "bytes_per_cell", "firedevs_version")  # fmt: skip
    return {key: summary.get(key) for key in keys}


def run_page_data(out_dir: Path) -> dict[str, object]:
    """Everything the page of a `firedevs run` directory shows."""
    # Imported here, as forest.outputs does: matplotlib takes most of a second to load.
    from firedevs.forest.maps import PAPER_260_BURNED_HA

    result, georef, scenario_text = _load_run(out_dir)
    quantum = arrival_quantum_s(float(np.nanmax(result.arrival_time_s)) if result.ignited_cells else 0.0)
    nonflammable = np.asarray(result.scenario.cell_landscape().nonflammable())
    encoded = encode_arrivals(result.arrival_time_s, nonflammable, quantum)
    background, legend, background_kind = _background(result, georef, encoded.block)
    paper = result.scenario == BUILTIN_SCENARIOS["paper-260"]
    return {
        "kind": "run", "title": f"{result.scenario.name}, {result.form.value} form",
        "grid": _grid_data(result.scenario, georef, encoded.block), "arrival": _arrival_data(encoded),
        "end_time_s": result.end_time_s, "report_times_s": list(result.scenario.report_times_s),
        "background": background, "background_kind": background_kind, "legend": legend,
        "perimeters": _perimeters(out_dir, georef, encoded.block),
        "paper_points": [list(point) for point in PAPER_260_BURNED_HA] if paper else [],
        "summary": _run_summary(_read_json(out_dir / SUMMARY_FILE)), "scenario_text": scenario_text,
        "source": str(out_dir), "colours": _phase_colours(),
    }  # fmt: skip


def _phase_colours() -> dict[str, str]:
    def hex_of(phase: CellPhase) -> str:
        return "#" + "".join(f"{v:02x}" for v in PHASE_COLOURS[phase])

    return {"unburned": hex_of(CellPhase.UNBURNED), "nonflammable": hex_of(CellPhase.NONFLAMMABLE),
            "front": hex_of(CellPhase.BURNING_FRONT), "burned": hex_of(CellPhase.ASH)}  # fmt: skip


def differing_cells(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The cells where two arrival grids disagree, by `firedevs compare`'s criterion (ignited by one only,
    or beyond its relative tolerance); the count is checked against compare_arrivals."""
    from firedevs.cli.forest_commands import RELATIVE_TOLERANCE, compare_arrivals

    if a.shape != b.shape:
        raise ViewError(f"the two forms' grids differ in shape: {a.shape} and {b.shape}")
    a_nan, b_nan = np.isnan(a), np.isnan(b)
    with np.errstate(invalid="ignore"):
        beyond = np.abs(a - b) > RELATIVE_TOLERANCE * np.maximum(np.abs(a), np.abs(b))
    mask = (a_nan != b_nan) | (~a_nan & ~b_nan & beyond)
    expected = compare_arrivals(a, b).mismatched_cells
    if int(mask.sum()) != expected:
        raise ViewError(f"differing cells: {int(mask.sum())} found, firedevs compare counts {expected}")
    return mask


def compare_page_data(scenario: Scenario, scenario_text: str, coupled: FormRun, atomic: FormRun) -> dict[str, object]:
    """What the comparison page shows: both forms' fires on one slider, their measures, the cells that differ."""
    georef = scenario.georeference()
    arrivals = {run.form: run.arrival_time_s for run in (coupled, atomic)}
    burned = [values[~np.isnan(values)] for values in arrivals.values()]
    last = max((float(values.max()) for values in burned if values.size), default=0.0)
    quantum = arrival_quantum_s(last)
    nonflammable = np.asarray(scenario.cell_landscape().nonflammable())
    encoded = {form: encode_arrivals(values, nonflammable, quantum) for form, values in arrivals.items()}
    block = encoded[Form.ATOMIC].block
    mask = differing_cells(arrivals[Form.COUPLED], arrivals[Form.ATOMIC])
    every = (slice(None, None, block), slice(None, None, block))
    differ_rows, differ_cols = np.nonzero(mask)
    return {
        "kind": "compare", "title": f"{scenario.name}: coupled and atomic forms",
        "grid": _grid_data(scenario, georef, block),
        "forms": [{"form": run.form.value, "arrival": _arrival_data(encoded[run.form]), "measures": run.measures()}
                  for run in (coupled, atomic)],  # fmt: skip
        "end_time_s": max(coupled.end_time_s, atomic.end_time_s),
        "differing_cells": int(mask.sum()),
        "differing_sample": [[int(r), int(c)] for r, c in zip(differ_rows[:20], differ_cols[:20], strict=True)],
        "differ_mask": pack(mask[every].astype(np.uint8)), "scenario_text": scenario_text,
        "summary": {"scenario": scenario.name, "cells": scenario.cells}, "colours": _phase_colours(),
    }  # fmt: skip


def ensemble_page_data(out_dir: Path) -> dict[str, object]:
    """What the ensemble page shows: the burn probability map with its colour bar, the ensemble's figures."""
    from firedevs.ensemble.outputs import colours

    _require_files(out_dir, (SUMMARY_FILE, SCENARIO_FILE, _ENSEMBLE_PROBABILITY_FILE))
    summary = _read_json(out_dir / SUMMARY_FILE)
    probability, georef = read_raster(out_dir / _ENSEMBLE_PROBABILITY_FILE, "burn probability")
    scenario_text = (out_dir / SCENARIO_FILE).read_text()
    scenario = load_scenario(out_dir / SCENARIO_FILE)
    block = page_block(*probability.shape)
    # Each drawn pixel is its block's north-west cell (the page says so when block > 1).
    sampled = probability[::block, ::block]
    ramp = colours(np.linspace(1.0, 0.0, 256))[:, None, :].repeat(16, axis=1)
    return {
        "kind": "ensemble", "title": f"{scenario.name}: burn probability",
        "grid": _grid_data(scenario, georef, block),
        "probability_image": png_data_url(colours(np.nan_to_num(sampled))),
        "probability": pack(np.nan_to_num(sampled).astype(np.float32)), "colour_bar": png_data_url(ramp),
        "summary": {key: value for key, value in summary.items() if not isinstance(value, (dict, list))},
        "scenario_text": scenario_text, "source": str(out_dir),
    }  # fmt: skip


def _static(name: str) -> str:
    return resources.files("firedevs.view").joinpath("static", name).read_text(encoding="utf-8")


def _json_for_script(data: dict[str, object]) -> str:
    """JSON that cannot end its <script> element nor open markup: <, > and & as \\u escapes."""
    text = json.dumps(data, allow_nan=False, separators=(",", ":"))
    return text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")


def render_page(data: dict[str, object]) -> str:
    """The HTML page of `data`: the template with the style, the data and the script inline."""
    import html

    script, style = _static("viewer.js"), _static("viewer.css")
    if "</script" in script.lower() or "</style" in style.lower():
        raise ViewError("the viewer's script or style would end its own element")
    parts = {"title": html.escape(str(data["title"])), "style": style, "data": _json_for_script(data),
             "script": script, "version": html.escape(__version__)}  # fmt: skip
    # One pass, so that nothing substituted is itself searched for placeholders.
    return re.sub(r"\{\{(\w+)\}\}", lambda match: parts[match.group(1)], _static("report.html"))


def check_page_path(out: str | Path) -> Path:
    """Raise a `ViewError` unless a page can be written at `out`: not a directory, in an existing directory."""
    out = Path(out)
    if out.is_dir():
        raise ViewError(f"cannot write the page {str(out)!r}: it is a directory; give a file name (report.html)")
    if not out.absolute().parent.is_dir():
        raise ViewError(f"cannot write the page {str(out)!r}: {str(out.absolute().parent)!r} is not a directory")
    return out


def _write(page: str, out: Path) -> Path:
    out = check_page_path(out)
    temporary = out.with_name(f".{out.name}.partial")
    try:
        temporary.write_text(page, encoding="utf-8")
        temporary.replace(out)
    except OSError as error:
        with contextlib.suppress(OSError):
            temporary.unlink(missing_ok=True)
        raise ViewError(f"cannot write {str(out)!r}: {error}") from None
    return out


def _form_run(directory: Path, form: Form, scenario: Scenario) -> FormRun:
    _require_files(directory, (SUMMARY_FILE, ARRIVAL_TIME_FILE))
    path = directory / SUMMARY_FILE
    summary = _read_json(path)
    arrival, _ = _arrival_times(directory, scenario)
    return FormRun(form=form, arrival_time_s=arrival, **{key: _summary_number(path, summary, key) for key in _RUN_NUMBERS},
                   bytes_per_cell=_summary_number(path, summary, "bytes_per_cell", optional=True),
                   ignited_cells=_summary_count(path, summary, "ignited_cells"))  # fmt: skip


def write_report(out_dir: str | Path, out: str | Path | None = None) -> Path:
    """Write the page of an output directory: of `firedevs run` (summary.json with a form), of
    `firedevs ensemble` (burn_probability.tif), or a comparison (subdirectories coupled/ and atomic/, each
    a `firedevs run` output of one form).  Into `out`, default OUT_DIR/report.html; its path."""
    out_dir = Path(out_dir)
    target = Path(out) if out is not None else out_dir / REPORT_FILE
    if (out_dir / _ENSEMBLE_PROBABILITY_FILE).is_file():
        check_page_path(target)
        data = ensemble_page_data(out_dir)
    elif (out_dir / ARRIVAL_TIME_FILE).is_file() and (out_dir / SUMMARY_FILE).is_file():
        check_page_path(target)
        data = run_page_data(out_dir)
    elif all((out_dir / form.value / ARRIVAL_TIME_FILE).is_file() for form in _COMPARE_FORMS):
        check_page_path(target)
        _require_files(out_dir / Form.ATOMIC.value, (SCENARIO_FILE,))
        scenario_path = out_dir / Form.ATOMIC.value / SCENARIO_FILE
        scenario = load_scenario(scenario_path)
        runs = [_form_run(out_dir / form.value, form, scenario) for form in _COMPARE_FORMS]
        data = compare_page_data(scenario, scenario_path.read_text(), *runs)
    else:
        raise ViewError(f"{str(out_dir)!r} is not an output of firedevs run or ensemble (no {ARRIVAL_TIME_FILE} or "
                        f"{_ENSEMBLE_PROBABILITY_FILE} with a {SUMMARY_FILE}), nor a comparison (coupled/ and "
                        "atomic/ subdirectories holding such outputs)")  # fmt: skip
    return _write(render_page(data), target)


def write_compare_report(out: str | Path, scenario: Scenario, coupled: FormRun, atomic: FormRun) -> Path:
    """Write the comparison page of `firedevs compare`'s two runs into `out`; its path."""
    from firedevs.forest.scenario import scenario_to_toml

    return _write(render_page(compare_page_data(scenario, scenario_to_toml(scenario), coupled, atomic)), Path(out))
