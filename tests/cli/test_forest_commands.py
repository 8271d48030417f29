"""`firedevs run`, `compare`, `scenarios` and `scenario show` on a tiny scenario, through the dispatcher."""

from __future__ import annotations

import dataclasses
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rasterio
from rasterio.crs import CRS
from rasterio.transform import Affine

from firedevs.cli import forest_commands, main
from firedevs.errors import ScenarioError
from firedevs.forest.scenario import BUILTIN_SCENARIOS, Form, Grid, load_scenario
from firedevs.forest.worker import FormRun

from tests.forest import farsite_projects
from tests.forest.oracle import arrival_times
from tests.forest.scenario_files import edited, on_the_map
from tests.gis.rasters import TRANSFORM, flatland_lcp, landfire, write_layers, write_tif

# 20 x 20 cells: two ignitions at different times, a wind change mid-fire, a nonflammable wall.
TINY = """\
name = "tiny"

[grid]
rows = 20
cols = 20
cell_size_m = 1.0

[fuel]
model = 1

[moisture]
dead_1h = 0.03
dead_10h = 0.04
dead_100h = 0.05
live_herb = 0.7
live_woody = 1.0

[terrain]
slope_deg = 5.0
aspect_deg = 0.0

[[weather]]
time_s = 0.0
wind_speed_mps = 1.0
wind_from_deg = 0.0

[[weather]]
time_s = 30.0
wind_speed_mps = 2.0
wind_from_deg = 270.0

[[ignition]]
row = 4
col = 4
time_s = 0.0

[[ignition]]
row = 15
col = 12
time_s = 20.0

[nonflammable]
cells = [[10, 0], [10, 1], [10, 2], [10, 3], [10, 4], [10, 5], [10, 6]]

[run]
report_times_s = [10.0, 40.0, 200.0]
"""
FIREDEVS = Path(sys.executable).parent / "firedevs"  # the installed console script


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.toml"
    path.write_text(TINY)
    return path


@pytest.mark.parametrize("form", ["atomic", "coupled"])
def test_run(tiny: Path, tmp_path: Path, form: str, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["run", str(tiny), "--form", form, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"scenario tiny, {form} form: 20 x 20 cells of 1 m" in printed and f"to {out}" in printed
    names = {path.name for path in out.iterdir()}
    assert names == {"arrival_time.tif", "spread_rate.tif", "fireline_intensity.tif", "burned_area.csv",
                     "summary.json", "scenario.toml", "map_t10.png", "map_t40.png", "map_t200.png",
                     "arrival_time.asc", "perimeters.geojson", "arrival_time.png", "perimeters.png",
                     "burned_area.png", "spread.gif"}  # fmt: skip
    summary = json.loads((out / "summary.json").read_text())
    assert summary["form"] == form and summary["scenario"] == "tiny"
    with rasterio.open(out / "arrival_time.tif") as raster:
        arrival = raster.read(1)
    assert arrival[4, 4] == 0.0 and arrival[15, 12] <= 20.0  # the igniter's cells: at (or before) its times
    assert np.all(np.isnan(arrival[10, :7]))  # the wall never burns
    assert summary["ignited_cells"] == np.count_nonzero(~np.isnan(arrival))
    assert load_scenario(out / "scenario.toml") == load_scenario(tiny)


def test_run_and_compare_write_their_pages_with_view(tiny: Path, tmp_path: Path) -> None:
    # The pages themselves are tested in a browser (tests/view); here, that --view makes them, with the run's data.
    out = tmp_path / "out"
    assert main(["run", str(tiny), "--out", str(out), "--view", "--quiet"]) == 0
    page = (out / "report.html").read_text()
    assert 'id="burned-cells"' in page and "tiny" in page
    compared = tmp_path / "compare.html"
    assert main(["compare", str(tiny), "--json", "--view", str(compared)]) == 0
    assert 'id="burned-cells"' in compared.read_text()


def test_both_forms_write_the_same_arrival_times(tiny: Path, tmp_path: Path) -> None:
    arrivals = {}
    for form in Form:
        assert main(["run", str(tiny), "--form", form.value, "--out", str(tmp_path / form.value)]) == 0
        with rasterio.open(tmp_path / form.value / "arrival_time.tif") as raster:
            arrivals[form] = raster.read(1)
    agreement = forest_commands.compare_arrivals(arrivals[Form.COUPLED], arrivals[Form.ATOMIC])
    assert agreement.identical, agreement


def test_run_default_output_directory(tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(tiny), "--form", "coupled"]) == 0
    assert (tmp_path / "firedevs-out" / "tiny-coupled" / "summary.json").is_file()


BAD_INPUT = [
    ("row = 15\ncol = 12", "row = 20\ncol = 12", "[[ignition]] 2: row 20 is outside the grid (rows 0..19)"),
    ("row = 4\ncol = 4", "row = 10\ncol = 3", "[[ignition]] 1: cell (row 10, col 3) is nonflammable"),
    ("rows = 20", "rows = 0", "[grid] rows: must be an integer >= 1"),
    ("time_s = 30.0\nwind", "time_s = 0.0\nwind", "[[weather]] 2: time_s: 0 is not after"),
    ("model = 1", "model = 42", "[fuel] model: no fuel model has code 42"),
]


@pytest.mark.parametrize(("old", "new", "message"), BAD_INPUT, ids=[m.split(":")[0] for _, _, m in BAD_INPUT])
def test_run_bad_input(
    tiny: Path, tmp_path: Path, old: str, new: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    tiny.write_text(TINY.replace(old, new, 1))
    out = tmp_path / "out"
    assert main(["run", str(tiny), "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.err.startswith("firedevs: error: ") and message in captured.err
    assert captured.out == ""
    assert [path.name for path in tmp_path.iterdir()] == ["tiny.toml"]  # no output directory at all


def test_run_unknown_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "paper-999", "--out", str(tmp_path / "out")]) == 2
    assert "built-ins: paper-260, paper-table3, paper-60" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_run_refuses_a_foreign_directory_before_simulating(
    tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def not_called(*args: object, **kwargs: object) -> None:
        raise AssertionError("simulated although the output could not be written")

    monkeypatch.setattr("firedevs.forest.run.simulate", not_called)
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert main(["run", str(tiny), "--out", str(out)]) == 2
    assert "not a previous firedevs output" in capsys.readouterr().err
    assert [path.name for path in out.iterdir()] == ["notes.txt"]


def test_run_bad_form(tiny: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["run", str(tiny), "--form", "modular"])
    assert caught.value.code == 2 and "--form" in capsys.readouterr().err


# --- compare ---------------------------------------------------------------------------------------------

FORM_KEYS = {"wall_s", "simulate_s", "peak_rss_mib", "bytes_per_cell", "ignited_cells"}


def test_compare_json(tiny: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", str(tiny), "--json"]) == 0
    out = capsys.readouterr().out
    report = json.loads(out)  # the whole of stdout is the one object
    assert {"identical", "max_abs_diff_s", "coupled", "atomic", "time_ratio", "memory_ratio"} <= set(report)
    assert report["identical"] is True and report["neighbourhood"] == 8
    assert 0.0 <= report["max_abs_diff_s"] <= 1e-9 * 1e4  # 1e-9 relative of arrival times well under 1e4 s
    coupled, atomic = report["coupled"], report["atomic"]
    assert FORM_KEYS <= set(coupled) and FORM_KEYS <= set(atomic)
    assert coupled["ignited_cells"] == atomic["ignited_cells"] > 2
    assert coupled["bytes_per_cell"] > 0 and atomic["bytes_per_cell"] > 0  # measured in each worker
    # The ratios are those of the numbers beside them (rounding of one division only).
    assert report["time_ratio"] == pytest.approx(coupled["simulate_s"] / atomic["simulate_s"], rel=1e-12)
    assert report["memory_ratio"] == pytest.approx(coupled["bytes_per_cell"] / atomic["bytes_per_cell"], rel=1e-12)


def test_compare_table(tiny: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", str(tiny)]) == 0
    captured = capsys.readouterr()
    assert "arrival times: identical" in captured.out and "coupled/atomic" in captured.out
    assert "20 x 20 = 400 cells, 8 neighbours" in captured.out
    assert "model memory (B/cell)" in captured.out and "simulation time (s)" in captured.out


def test_compare_bad_scenario_starts_no_worker(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def not_called(*args: object) -> None:
        raise AssertionError("a worker started for a bad scenario")

    monkeypatch.setattr(forest_commands, "run_worker", not_called)
    bad = tmp_path / "bad.toml"
    bad.write_text(TINY.replace("rows = 20", "rows = 0"))
    assert main(["compare", str(bad), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "[grid] rows" in captured.err


def fake_run(form: Form, arrival: np.ndarray, simulate_s: float, bytes_per_cell: float) -> FormRun:
    return FormRun(form=form, arrival_time_s=arrival, wall_s=2 * simulate_s, simulate_s=simulate_s, build_s=0.1,
                   peak_rss_mib=100.0, bytes_per_cell=bytes_per_cell, ignited_cells=int(np.sum(~np.isnan(arrival))),
                   end_time_s=float(np.nanmax(arrival)))  # fmt: skip


def test_compare_disagreement_exits_1(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    atomic = np.array([[0.0, 1.0], [2.0, np.nan]])
    coupled = np.array([[0.0, 1.5], [np.nan, np.nan]])  # one time differs, one cell only the atomic form ignites
    runs = {
        Form.ATOMIC: fake_run(Form.ATOMIC, atomic, 0.5, 8.0),
        Form.COUPLED: fake_run(Form.COUPLED, coupled, 50.0, 800.0),
    }
    monkeypatch.setattr(forest_commands, "run_worker", lambda source, form, directory: runs[form])
    assert main(["compare", "paper-60", "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["identical"] is False and report["mismatched_cells"] == 2
    assert report["max_abs_diff_s"] == 0.5
    assert report["time_ratio"] == 100.0 and report["memory_ratio"] == 100.0
    assert main(["compare", "paper-60"]) == 1
    assert "DIFFERENT in 2 cells" in capsys.readouterr().out


def test_compare_without_memory_measure(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    arrival = np.array([[0.0, 1.0]])
    runs = {form: fake_run(form, arrival, 1.0, 8.0) for form in Form}
    runs[Form.ATOMIC] = dataclasses.replace(runs[Form.ATOMIC], bytes_per_cell=None)
    monkeypatch.setattr(forest_commands, "run_worker", lambda source, form, directory: runs[form])
    assert main(["compare", "paper-60", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["memory_ratio"] is None


@pytest.mark.parametrize(
    ("coupled", "identical"),
    [
        ([0.0, 1000.0, np.nan], True),
        ([0.0, 1000.0 * (1 + 1e-10), np.nan], True),  # within 1e-9 relative
        ([0.0, 1000.0 * (1 - 1e-10), np.nan], True),  # on either side
        ([0.0, 1000.0 * (1 + 1e-8), np.nan], False),  # beyond it, on either side
        ([0.0, 1000.0 * (1 - 1e-8), np.nan], False),
        ([1e-300, 1000.0, np.nan], False),  # relative to the times themselves: 0 only matches 0
        ([0.0, 1000.0, 5.0], False),  # a cell ignited by one form only
        ([np.nan, 1000.0, np.nan], False),
    ],
)
def test_compare_arrivals(coupled: list[float], identical: bool) -> None:
    atomic = np.array([0.0, 1000.0, np.nan])
    assert forest_commands.compare_arrivals(np.array(coupled), atomic).identical is identical


def test_compare_arrivals_of_different_shapes() -> None:
    agreement = forest_commands.compare_arrivals(np.zeros((2, 3)), np.zeros((3, 2)))
    assert not agreement.identical and math.isinf(agreement.max_abs_diff_s)


# --- worker ----------------------------------------------------------------------------------------------


def test_worker_writes_its_result(tiny: Path, tmp_path: Path) -> None:
    directory = tmp_path / "work"
    directory.mkdir()
    run = forest_commands.run_worker(tiny, Form.ATOMIC, directory)
    assert run.arrival_time_s.shape == (20, 20) and run.arrival_time_s[4, 4] == 0.0
    assert run.bytes_per_cell is not None and run.simulate_s > 0.0
    assert json.loads((directory / "result.json").read_text())["form"] == "atomic"


def test_worker_bad_scenario(tmp_path: Path) -> None:
    completed = subprocess.run(
        [sys.executable, "-m", "firedevs.forest.worker", "paper-999", "atomic", str(tmp_path)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert completed.returncode == 2 and "built-ins" in completed.stderr and completed.stdout == ""
    assert list(tmp_path.iterdir()) == []


# --- scenarios -------------------------------------------------------------------------------------------


def test_scenarios_lists_the_builtins(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == list(BUILTIN_SCENARIOS)


def test_scenario_show(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "show", "paper-260"]) == 0
    shown = tmp_path / "shown.toml"
    shown.write_text(capsys.readouterr().out)
    assert load_scenario(shown) == BUILTIN_SCENARIOS["paper-260"]


def test_scenario_show_unknown(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "show", "nope"]) == 2
    assert "no scenario file 'nope'" in capsys.readouterr().err


# --- the installed command -------------------------------------------------------------------------------


def test_console_script_runs(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    completed = subprocess.run(
        [str(FIREDEVS), "run", str(tiny), "--out", str(out)], capture_output=True, text=True, check=False
    )
    assert completed.returncode == 0, completed.stderr
    assert (out / "summary.json").is_file()


def test_closed_stdout_is_no_traceback() -> None:
    process = subprocess.Popen([str(FIREDEVS), "scenarios"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # closed before the command writes: its first print meets a broken pipe
    _, stderr = process.communicate()
    assert process.returncode == 1
    assert b"Traceback" not in stderr


# --- Landscape scenarios: bad input through the installed command ------------------------------------------
# Each case breaks one file or key of a valid landscape scenario and runs `firedevs run scenario.toml --out
# DIR` in its own process: exit status 2, a message naming the file and the problem, and no output.

LAYER_SHAPE = (4, 5)


def _landscape_dir(tmp_path: Path) -> Path:
    directory = tmp_path / "input"
    directory.mkdir()
    write_layers(directory, np.full(LAYER_SHAPE, 102, np.int16), np.full(LAYER_SHAPE, 12.0, np.float32),
                 np.full(LAYER_SHAPE, 90, np.int16))  # fmt: skip
    (directory / "scenario.toml").write_text(on_the_map())
    return directory


def _run_cli(scenario: Path, out: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(FIREDEVS), "run", str(scenario), "--out", str(out)], capture_output=True, text=True,
                          timeout=120)  # fmt: skip


def _bad_slope(value: float):
    def breaks(directory: Path) -> None:
        slope = np.full(LAYER_SHAPE, 12.0, np.float32)
        slope[2, 3] = value
        write_tif(directory / "slope.tif", slope)

    return breaks


def _truncate(name: str):
    def breaks(directory: Path) -> None:
        rng = np.random.default_rng(11)  # noise, so that compression cannot shrink the pixels into the header
        write_tif(directory / name, rng.integers(0, 30, size=(300, 300)).astype(np.int16))
        data = (directory / name).read_bytes()
        (directory / name).write_bytes(data[: len(data) // 2])

    return breaks


def _edit_toml(old: str, new: str):
    def breaks(directory: Path) -> None:
        edited(directory / "scenario.toml", old, new)

    return breaks


LANDSCAPE_BAD_INPUT = {
    "shape": (lambda d: write_tif(d / "slope.tif", np.zeros((4, 6), np.float32)),
              r"slope layer '.*slope.tif': shape \(4, 6\) \(rows, cols\) differs from the fuel layer's \(4, 5\)"),
    "transform": (lambda d: write_tif(d / "aspect.tif", np.zeros(LAYER_SHAPE, np.int16),
                                      transform=TRANSFORM @ Affine.translation(1, 0)),
                  r"aspect layer '.*aspect.tif': transform .* differs from the fuel layer's"),
    "crs": (lambda d: write_tif(d / "aspect.tif", np.zeros(LAYER_SHAPE, np.int16), crs=CRS.from_epsg(4326)),
            r"aspect layer '.*aspect.tif': CRS EPSG:4326 differs from the fuel layer's EPSG:32613"),
    "unreadable": (lambda d: (d / "fuel.tif").write_bytes(b"II*\x00garbage"),
                   r"fuel layer '.*fuel.tif': cannot read it as a raster"),
    "truncated": (_truncate("fuel.tif"), r"fuel layer '.*fuel.tif': cannot read it as a raster"),
    "missing": (lambda d: (d / "aspect.tif").unlink(), r"aspect layer '.*aspect.tif': no such file"),
    "steep": (_bad_slope(91.0), r"slope layer '.*slope.tif': 1 cell is \(first at row 2, col 3, .*outside \[0, 90\)"),
    "negative": (_bad_slope(-1.0), r"slope layer '.*slope.tif': .*outside \[0, 90\) degrees"),
    "nan": (_bad_slope(math.nan), r"slope layer '.*slope.tif': 1 cell is .*NaN but NaN is not the layer's nodata"),
    "fuel codes": (lambda d: write_tif(d / "fuel.tif", np.array([[102, 14, 14, 102, 0]] * 4, np.int16)),
                   r"fuel layer '.*fuel.tif': 12 cells are \(first at row 0, col 1, x 651045, y 4511685\) "
                   r"not a fuel model \(codes 0, 14"),
    "outside": (_edit_toml("x = 651075.0", "x = 651200.0"),
                r"scenario.toml: \[\[ignition\]\] 1: x 651200, y 4511640 is outside the landscape"),
    "outside row": (_edit_toml("x = 651075.0\ny = 4511640.0", "row = 4\ncol = 0"),
                    r"scenario.toml: \[\[ignition\]\] 1: row 4 is outside the grid \(rows 0\.\.3\)"),
    "grid too": (_edit_toml("[moisture]", "[grid]\nrows = 4\ncols = 5\ncell_size_m = 30.0\n\n[moisture]"),
                 r"scenario.toml: \[grid\]: a scenario with a \[landscape\]"),
}  # fmt: skip


@pytest.mark.parametrize("case", LANDSCAPE_BAD_INPUT)
def test_run_bad_landscape(tmp_path: Path, case: str) -> None:
    directory = _landscape_dir(tmp_path)
    breaks, message = LANDSCAPE_BAD_INPUT[case]
    breaks(directory)
    out = tmp_path / "out"
    done = _run_cli(directory / "scenario.toml", out)
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith("firedevs: error: ") and "Traceback" not in done.stderr
    assert re.search(message, done.stderr), done.stderr
    assert str(directory / "scenario.toml") in done.stderr  # which scenario, besides which layer
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["input"]


def test_the_valid_landscape_scenario_loads(tmp_path: Path) -> None:
    # The cases above fail for the one reason each introduces, not for one shared by the unbroken scenario.
    scenario = load_scenario(_landscape_dir(tmp_path) / "scenario.toml")
    assert scenario.grid.rows == 4 and scenario.ignitions[0].row == 2


def test_run_truncated_lcp(tmp_path: Path) -> None:
    cut = tmp_path / "cut.lcp"
    cut.write_bytes(flatland_lcp().read_bytes()[:60_000])
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(on_the_map('lcp = "cut.lcp"\n'))
    done = _run_cli(scenario, tmp_path / "out")
    assert done.returncode == 2 and re.search(r"LCP .*'.*cut\.lcp'.*cannot read", done.stderr), done.stderr
    assert not (tmp_path / "out").exists()


def test_run_landfire_slope_in_the_wrong_units(tmp_path: Path) -> None:
    """LANDFIRE's slope layer is in percent (up to 109 % here); declared as degrees, it is refused."""
    names = {"fuel": "LC22_F40_230", "slope": "LC20_SlpP_220", "aspect": "LC20_Asp_220"}
    table = "\n".join(f'{key} = "{landfire(name)}"' for key, name in names.items())
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(on_the_map(f'{table}\nslope_units = "degrees"\n').replace("x = 651075.0\ny = 4511640.0",
                                                                                "row = 300\ncol = 300"))  # fmt: skip
    done = _run_cli(scenario, tmp_path / "out")
    assert done.returncode == 2, done.stderr
    assert re.search(r"slope layer '.*LC20_SlpP_220.tif': .* outside \[0, 90\) degrees \(values from 90 to 109\)",
                     done.stderr), done.stderr  # fmt: skip
    # Declared as percent, the same files load.
    scenario.write_text(scenario.read_text().replace('slope_units = "degrees"', 'slope_units = "percent"'))
    assert load_scenario(scenario).grid == Grid(613, 549, 30.0)
    assert not (tmp_path / "out").exists()


def test_compare_bad_landscape_starts_no_worker(tmp_path: Path) -> None:
    directory = _landscape_dir(tmp_path)
    (directory / "fuel.tif").write_bytes(b"nothing")
    done = subprocess.run([str(FIREDEVS), "compare", str(directory / "scenario.toml")], capture_output=True,
                          text=True, timeout=120)  # fmt: skip
    assert done.returncode == 2 and "fuel layer" in done.stderr and "running the" not in done.stderr


# --- --neighbourhood -------------------------------------------------------------------------------------

def _run_args(*argv: str) -> tuple:
    """The scenario `firedevs run` would simulate for these arguments, and its warnings (nothing simulated)."""
    from firedevs.cli import build_parser

    return forest_commands._run_scenario(build_parser().parse_args(["run", *argv]))


@pytest.mark.parametrize("command", [["run"], ["compare"], ["ensemble", "--runs", "2"]], ids=lambda c: c[0])
@pytest.mark.parametrize("value", ["12", "0", "moore", "8.0"])
def test_a_bad_neighbourhood_exits_2_before_anything(
    tiny: Path, tmp_path: Path, command: list[str], value: str, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as caught:
        outputs = ["--out", str(out)] if command[0] != "compare" else []
        main([command[0], str(tiny), *command[1:], "--neighbourhood", value, *outputs])
    assert caught.value.code == 2
    err = capsys.readouterr().err
    assert "argument --neighbourhood: must be one of 8, 16, 24 (the cells a burning cell spreads to), got " in err
    assert value in err.rsplit("got ", 1)[1]  # the value typed
    assert not out.exists()


def test_a_bad_neighbourhood_in_the_scenario_file_exits_2(tiny: Path, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    tiny.write_text(TINY.replace("[run]\n", "[run]\nneighbourhood = 12\n"))
    assert main(["run", str(tiny), "--out", str(tmp_path / "out")]) == 2
    assert "[run] neighbourhood: must be one of 8, 16, 24" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_the_option_overrides_the_scenario_s_neighbourhood(tiny: Path) -> None:
    """No option: the file's [run] neighbourhood (or 8); the option replaces it, and nothing else changes."""
    assert _run_args(str(tiny))[0].neighbourhood == 8
    tiny.write_text(TINY.replace("[run]\n", "[run]\nneighbourhood = 16\n"))
    from_file = _run_args(str(tiny))[0]
    assert from_file.neighbourhood == 16
    for count in (8, 24):
        overridden = _run_args(str(tiny), "--neighbourhood", str(count))[0]
        assert overridden.neighbourhood == count
        assert dataclasses.replace(overridden, neighbourhood=from_file.neighbourhood) == from_file
    assert _run_args("paper-60", "--neighbourhood", "24")[0].neighbourhood == 24


def test_the_neighbourhood_of_a_farsite_project(tmp_path: Path) -> None:
    """`--farsite ... --neighbourhood 16`, and the [farsite] TOML form's [run] neighbourhood; a [farsite] scenario's
    [run] takes nothing else (its times are the project's)."""
    files = farsite_projects.project(tmp_path)
    project = ["--farsite", str(files["input"]), "--lcp", str(files["lcp"]), "--ignition", str(files["ignition"])]
    assert _run_args(*project)[0].neighbourhood == 8
    assert _run_args(*project, "--neighbourhood", "16")[0].neighbourhood == 16
    toml = tmp_path / "fire.toml"
    head = 'name = "tiny"\n[farsite]\ninput = "project.input"\nlcp = "land.lcp"\nignition = "ignition.shp"\n'
    toml.write_text(head + "[run]\nneighbourhood = 24\n")
    assert _run_args(str(toml))[0].neighbourhood == 24
    assert load_scenario(toml).neighbourhood == 24
    assert _run_args(str(toml), "--neighbourhood", "8")[0].neighbourhood == 8
    toml.write_text(head + "[run]\nneighbourhood = 10\n")
    with pytest.raises(ScenarioError, match=r"fire\.toml: \[run\] neighbourhood: must be one of 8, 16, 24"):
        _run_args(str(toml))
    toml.write_text(head + "[run]\nuntil_s = 60.0\n")
    with pytest.raises(ScenarioError, match=r"\[run\] \(of a \[farsite\] scenario\): unknown key 'until_s' "
                                            r"\(expected: neighbourhood\)"):  # fmt: skip
        _run_args(str(toml))


@pytest.mark.parametrize("count", [16, 24])
def test_run_and_compare_with_a_larger_neighbourhood(tiny: Path, tmp_path: Path, count: int,
                                                     capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """`run --neighbourhood K` simulates K (its scenario.toml says so, and its arrival times are the oracle's on K
    moves, not the 8-neighbourhood's); `compare --neighbourhood K` finds both forms identical."""
    out = tmp_path / "out"
    assert main(["run", str(tiny), "--neighbourhood", str(count), "--out", str(out), "--quiet"]) == 0
    assert f"20 x 20 cells of 1 m, {count} neighbours" in capsys.readouterr().out  # the table says so too
    ran = load_scenario(out / "scenario.toml")
    assert ran.neighbourhood == count
    with rasterio.open(out / "arrival_time.tif") as raster:
        arrival = raster.read(1)
    expected = arrival_times(ran)
    np.testing.assert_array_equal(np.isnan(arrival), np.isnan(expected))
    # Sums of the same delays in another order (tests/forest/oracle_checks.py's RTOL).
    np.testing.assert_allclose(arrival, expected, rtol=1e-9, atol=0.0)
    eight = arrival_times(dataclasses.replace(ran, neighbourhood=8))
    assert not np.allclose(arrival, eight, rtol=1e-3, equal_nan=True)  # K moves do change the fire
    capsys.readouterr()
    assert main(["compare", str(tiny), "--neighbourhood", str(count), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["identical"] is True


def test_ensemble_runs_the_neighbourhood_asked_for(tmp_path: Path) -> None:
    """`ensemble --neighbourhood 16`: the ensemble's own scenario.toml (what every run simulated) says 16."""
    out = tmp_path / "ensemble"
    assert main(["ensemble", "paper-60", "--runs", "2", "--workers", "1", "--until", "200", "--neighbourhood", "16",
                 "--out", str(out)]) == 0  # fmt: skip
    assert load_scenario(out / "scenario.toml").neighbourhood == 16
