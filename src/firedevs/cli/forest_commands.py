"""`firedevs run` (one fire, its table and output files), `firedevs compare` (both forms, each in its own
process) and `firedevs scenarios` / `firedevs scenario show` (the built-in scenarios)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firedevs.cli._memory import available_memory_bytes, check_memory
from firedevs.cli._progress import progress_bar
from firedevs.cli.fire_commands import add_neighbourhood_option
from firedevs.errors import InvalidInputError
from firedevs.fire import DeadMoistureModel, Neighbourhood
from firedevs.forest.farsite_project import farsite_scenario, load_scenario_with_warnings
from firedevs.forest.outputs import check_output_dir, describe_output, format_table, write_outputs
from firedevs.forest.scenario import BUILTIN_SCENARIOS, Form, Scenario, load_scenario, scenario_to_toml
from firedevs.forest.worker import FormRun, run_worker

DEFAULT_SCENARIO = "paper-260"
DEFAULT_OUT_ROOT = Path("firedevs-out")
# The agreement criterion between the two forms: arrival times equal to 1e-9 s relative.
RELATIVE_TOLERANCE = 1e-9
_DISAGREE_EXIT = 1


def _form(text: str) -> Form:
    try:
        return Form(text)
    except ValueError:
        choices = " or ".join(form.value for form in Form)
        raise argparse.ArgumentTypeError(f"{text!r} is not a form; choose {choices}") from None


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `run`, `compare`, `scenarios` and `scenario` sub-commands."""
    builtins = ", ".join(BUILTIN_SCENARIOS)
    scenario_help = f"a scenario TOML file or a built-in name ({builtins}); default: %(default)s"

    run = subparsers.add_parser(
        "run",
        help="simulate a wildfire scenario and write its maps, arrival times and burned area",
        description="Simulate one scenario in one form, print a short table, and write into --out: "
        "arrival_time.tif, spread_rate.tif and fireline_intensity.tif (on the landscape's grid and CRS), "
        "arrival_time.asc (minutes, as FARSITE's ArrivalTime.asc), perimeters.geojson (at the report times and "
        "the end), burned_area.csv, summary.json, scenario.toml, the maps arrival_time.png and perimeters.png, "
        "burned_area.png, spread.gif and a map_t<seconds>.png per report time; the files are listed at the end.  "
        "A scenario that cannot be read (its TOML or its landscape's rasters) exits with status 2 and writes "
        "nothing.",
    )
    run.add_argument("scenario", nargs="?", help=scenario_help.replace("%(default)s", DEFAULT_SCENARIO))
    farsite = run.add_argument_group(
        "FARSITE project", "run a FARSITE project as it stands instead of a scenario: its inputs file, landscape and "
        "ignition (and barriers); what firedevs does not model is named in warnings on stderr")
    farsite.add_argument("--farsite", type=Path, metavar="FILE.input", help="FARSITE inputs file")
    farsite.add_argument("--lcp", type=Path, metavar="FILE.lcp", help="the project's landscape")
    farsite.add_argument("--ignition", type=Path, metavar="FILE.shp",
                         help="ignition vector file (default: the inputs file's FARSITE_IGNITION_FILE)")
    farsite.add_argument("--barrier", type=Path, action="append", default=[], metavar="FILE.shp",
                         help="barrier vector file (may be given several times)")
    farsite.add_argument("--dead-moisture", choices=[m.value for m in DeadMoistureModel],
                         help="dead fuel moistures: conditioned by the RAWS stream as FARSITE does (Nelson 2000; "
                         "default), or held at the inputs file's values (none)")
    run.add_argument(
        "--form", type=_form, default=Form.ATOMIC, metavar="{atomic,coupled}",
        help="atomic: the cell space closed under coupling into one atomic model; coupled: one atomic model "
        "per cell (default: atomic)",
    )  # fmt: skip
    add_neighbourhood_option(run, None, "default: the scenario's [run] neighbourhood, else 8")
    run.add_argument("--out", type=Path, metavar="DIR", help="output directory (default: firedevs-out/<scenario>-<form>)")
    run.add_argument("--quiet", action="store_true",
                     help="no progress bar and no list of the files written, only the table")  # fmt: skip
    run.add_argument("--view", action="store_true", help="also write report.html, the run in a browser page")
    run.set_defaults(func=_run)

    compare = subparsers.add_parser(
        "compare",
        help="run both forms, each in its own process; check they agree; compare time and memory",
        description="Run the coupled and the atomic form of one scenario, each in a fresh process, check that "
        f"every cell's arrival time agrees (to {RELATIVE_TOLERANCE:g} relative), and print their time and "
        "memory and the coupled/atomic ratios (the spec's Tables 1 and 2).  Exit status 1 if they disagree.",
    )
    compare.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO, help=scenario_help)
    add_neighbourhood_option(compare, None, "default: the scenario's [run] neighbourhood, else 8")
    compare.add_argument("--json", action="store_true", help="print only one JSON object")
    compare.add_argument("--view", type=Path, metavar="FILE.html", help="also write the comparison as a browser page")
    compare.set_defaults(func=_compare)

    scenarios = subparsers.add_parser("scenarios", help="list the built-in scenarios")
    scenarios.set_defaults(func=_list_scenarios)

    scenario = subparsers.add_parser("scenario", help="show a scenario as TOML")
    actions = scenario.add_subparsers(dest="action", required=True)
    show = actions.add_parser("show", help="print a scenario (built-in or file, checked) as TOML")
    show.add_argument("name", help=f"a built-in name ({builtins}) or a scenario TOML file")
    show.set_defaults(func=_show_scenario)


def with_neighbourhood(scenario: Scenario, neighbourhood: Neighbourhood | None) -> Scenario:
    """The scenario with ``--neighbourhood`` in place of its own, when given."""
    if neighbourhood is None or neighbourhood is scenario.neighbourhood:
        return scenario
    return dataclasses.replace(scenario, neighbourhood=neighbourhood)


def _run(args: argparse.Namespace) -> int:
    # Imported here: the simulator (and its numba code) is loaded only by the commands that simulate.
    from firedevs.forest.run import simulate

    scenario, warnings = _run_scenario(args)
    warn((*warnings, *scenario.unlit_ignitions()))
    out_dir = args.out if args.out is not None else DEFAULT_OUT_ROOT / f"{scenario.name}-{args.form.value}"
    check_output_dir(out_dir)  # refuse now, not after a long simulation
    check_memory(scenario, args.form, available_memory_bytes())
    with progress_bar(scenario.cells, scenario.until_s, quiet=args.quiet) as progress:
        result = simulate(scenario, args.form, progress=progress)
    # Files first: a closed stdout (`firedevs run | head`) must not cost the run its outputs.
    paths = write_outputs(result, out_dir)
    if args.view:
        from firedevs.view import write_report

        paths.append(write_report(out_dir))
    print(format_table(result))
    print(f"\nwrote {len(paths)} files to {out_dir}" + ("" if args.quiet else ":"))
    if not args.quiet:
        width = max(len(path.name) for path in paths)
        for path in paths:
            print(f"  {path.name:<{width}}  {describe_output(path.name)}")
    return 0


def warn(warnings: Iterable[str]) -> None:
    """Print each warning on stderr, as every command does."""
    for warning in warnings:
        print(f"firedevs: warning: {warning}", file=sys.stderr)


def load_and_warn(source: str | Path, neighbourhood: Neighbourhood | None) -> Scenario:
    """The scenario `source` names, in `neighbourhood` (None: its own), after printing what a FARSITE
    project in it does not model (`load_scenario_with_warnings`)."""
    scenario, warnings = load_scenario_with_warnings(source)
    warn(warnings)
    return with_neighbourhood(scenario, neighbourhood)


def _run_scenario(args: argparse.Namespace) -> tuple[Scenario, tuple[str, ...]]:
    """The scenario `run` simulates, a FARSITE project's (--farsite) or a scenario file's, and its warnings."""
    if args.farsite is None:
        given = [f"--{name.replace('_', '-')}" for name in ("lcp", "ignition", "dead_moisture")
                 if getattr(args, name) is not None]  # fmt: skip
        given += ["--barrier"] if args.barrier else []
        if given:
            raise InvalidInputError(f"{', '.join(given)}: only with --farsite FILE.input")
        source = args.scenario if args.scenario is not None else DEFAULT_SCENARIO
        scenario, warnings = load_scenario_with_warnings(source)
        return with_neighbourhood(scenario, args.neighbourhood), warnings
    if args.scenario is not None:
        raise InvalidInputError(f"give a scenario ({args.scenario!r}) or --farsite, not both")
    if args.lcp is None:
        raise InvalidInputError("--farsite needs the project's landscape: --lcp FILE.lcp")
    # Left out, the dead moisture model is farsite_scenario's default (FARSITE's: conditioned, Nelson 2000).
    chosen = {} if args.dead_moisture is None else {"dead_moisture": DeadMoistureModel(args.dead_moisture)}
    built = farsite_scenario(args.farsite, lcp=args.lcp, ignition=args.ignition, barriers=args.barrier,
                             neighbourhood=args.neighbourhood or Neighbourhood.MOORE_8, **chosen)  # fmt: skip
    return built.scenario, built.warnings


@dataclass(frozen=True)
class Agreement:
    """How the arrival times of two runs compare."""

    identical: bool  # same ignited cells, and every arrival time equal to RELATIVE_TOLERANCE
    max_abs_diff_s: float  # over the cells both runs ignited
    mismatched_cells: int  # ignited by one run only, or beyond the tolerance


def compare_arrivals(a: np.ndarray, b: np.ndarray) -> Agreement:
    """Compare two arrival-time arrays (NaN: never ignited)."""
    if a.shape != b.shape:
        return Agreement(identical=False, max_abs_diff_s=math.inf, mismatched_cells=max(a.size, b.size))
    a_nan, b_nan = np.isnan(a), np.isnan(b)
    both = ~a_nan & ~b_nan
    diff = np.abs(a[both] - b[both])
    beyond = diff > RELATIVE_TOLERANCE * np.maximum(np.abs(a[both]), np.abs(b[both]))
    mismatched = int(np.count_nonzero(a_nan != b_nan)) + int(np.count_nonzero(beyond))
    return Agreement(
        identical=mismatched == 0,
        max_abs_diff_s=float(diff.max()) if diff.size else 0.0,
        mismatched_cells=mismatched,
    )


def _ratio(numerator: float | None, denominator: float | None) -> float | None:
    if numerator is None or denominator is None or denominator == 0:
        return None
    return numerator / denominator


def _compare(args: argparse.Namespace) -> int:
    # A bad scenario or page path fails here, before any worker starts.
    scenario = load_and_warn(args.scenario, args.neighbourhood)
    check_memory(scenario, Form.COUPLED, available_memory_bytes())  # the larger of the two
    if args.view is not None:
        from firedevs.view.report import check_page_path

        check_page_path(args.view)
    runs: dict[Form, FormRun] = {}
    with tempfile.TemporaryDirectory(prefix="firedevs-compare-") as temporary:
        root = Path(temporary)
        # Both workers read the same checked file, so they run the very same scenario.
        source = root / "scenario.toml"
        source.write_text(scenario_to_toml(scenario))
        for form in (Form.COUPLED, Form.ATOMIC):
            if not args.json:
                print(f"running the {form.value} form ...", file=sys.stderr, flush=True)
            directory = root / form.value
            directory.mkdir()
            runs[form] = run_worker(source, form, directory)
    coupled, atomic = runs[Form.COUPLED], runs[Form.ATOMIC]
    agreement = compare_arrivals(coupled.arrival_time_s, atomic.arrival_time_s)
    if args.view is not None:
        from firedevs.view import write_compare_report

        write_compare_report(args.view, scenario, coupled, atomic)
    report = {
        "scenario": scenario.name,
        "cells": scenario.cells,
        "neighbourhood": int(scenario.neighbourhood),
        "identical": agreement.identical,
        "max_abs_diff_s": agreement.max_abs_diff_s,
        "mismatched_cells": agreement.mismatched_cells,
        "coupled": coupled.measures(),
        "atomic": atomic.measures(),
        "time_ratio": _ratio(coupled.simulate_s, atomic.simulate_s),
        "memory_ratio": _ratio(coupled.bytes_per_cell, atomic.bytes_per_cell),
    }
    if args.json:
        # Infinity (arrays of different shapes) is not JSON; null says "no number" there.
        if math.isinf(agreement.max_abs_diff_s):
            report["max_abs_diff_s"] = None
        print(json.dumps(report, indent=2, allow_nan=False))
    else:
        print(_compare_table(scenario, agreement, coupled, atomic))
    return 0 if agreement.identical else _DISAGREE_EXIT


def _number(value: float | None, digits: int) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def _compare_table(scenario: Scenario, agreement: Agreement, coupled: FormRun, atomic: FormRun) -> str:
    verdict = "identical" if agreement.identical else f"DIFFERENT in {agreement.mismatched_cells} cells"
    rows, cols = scenario.grid.rows, scenario.grid.cols
    lines = [
        f"scenario {scenario.name}: {rows} x {cols} = {rows * cols} cells, {int(scenario.neighbourhood)} neighbours",
        f"arrival times: {verdict} (max |difference| {agreement.max_abs_diff_s:.3g} s, "
        f"tolerance {RELATIVE_TOLERANCE:g} relative)",
        "",
        f"{'':<26}{'coupled':>12}{'atomic':>12}{'coupled/atomic':>16}",
    ]
    table = (
        ("simulation time (s)", coupled.simulate_s, atomic.simulate_s, 4),
        ("build time (s)", coupled.build_s, atomic.build_s, 4),
        ("wall time (s)", coupled.wall_s, atomic.wall_s, 4),
        ("model memory (B/cell)", coupled.bytes_per_cell, atomic.bytes_per_cell, 1),
        ("peak RSS (MiB)", coupled.peak_rss_mib, atomic.peak_rss_mib, 1),
    )
    for label, left, right, digits in table:
        ratio = _ratio(left, right)
        lines.append(f"{label:<26}{_number(left, digits):>12}{_number(right, digits):>12}"
                     f"{'n/a' if ratio is None else f'{ratio:.2f}x':>16}")  # fmt: skip
    lines.append(f"{'cells ignited':<26}{coupled.ignited_cells:>12}{atomic.ignited_cells:>12}")
    return "\n".join(lines)


def _list_scenarios(args: argparse.Namespace) -> int:
    for name, scenario in BUILTIN_SCENARIOS.items():
        grid = scenario.grid
        times = ", ".join(f"{t:g}" for t in scenario.report_times_s)
        lw = "eq. 3" if scenario.length_to_breadth is None else f"{scenario.length_to_breadth:g}"
        print(f"{name:<14}{grid.rows} x {grid.cols} cells of {grid.cell_size_m:g} m, fuel model "
              f"{scenario.fuel_model}, length-to-breadth {lw}, report times {times} s")  # fmt: skip
    return 0


def _show_scenario(args: argparse.Namespace) -> int:
    print(scenario_to_toml(load_scenario(args.name)), end="")
    return 0
