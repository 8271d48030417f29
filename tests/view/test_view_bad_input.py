"""`firedevs view` on directories that are not, or no longer, complete outputs: each refused with exit
status 2 and a message naming the file and what it should hold, never a traceback, and no page written."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import rasterio

from firedevs.cli import main
from firedevs.fire import FuelMoisture
from firedevs.forest.outputs import write_outputs
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain, WeatherEntry


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    scenario = Scenario(name="small", grid=Grid(12, 10, 1.0), fuel_model=1,
                        moisture=FuelMoisture(0.03, 0.04, 0.05, 0.7, 1.0), terrain=Terrain(5.0, 0.0),
                        weather=(WeatherEntry(0.0, 1.0, 0.0),), ignitions=(Ignition(3, 4, 0.0),),
                        report_times_s=(30.0,))  # fmt: skip
    out = tmp_path_factory.mktemp("view") / "run"
    write_outputs(simulate(scenario, Form.ATOMIC), out)
    return out


def _rewrite_summary(change: Callable[[dict], object]) -> Callable[[Path], None]:
    def apply(directory: Path) -> None:
        path = directory / "summary.json"
        summary = json.loads(path.read_text())
        path.write_text(json.dumps(change(summary)))

    return apply


def _rewrite_arrival(change: Callable[[np.ndarray], np.ndarray]) -> Callable[[Path], None]:
    def apply(directory: Path) -> None:
        path = directory / "arrival_time.tif"
        with rasterio.open(path) as source:
            profile, values = source.profile, source.read(1)
        values = change(values)
        profile.update(height=values.shape[0], width=values.shape[1])
        with rasterio.open(path, "w", **profile) as target:
            target.write(values, 1)

    return apply


def _set(key: str, value: object) -> Callable[[dict], dict]:
    return lambda summary: {**summary, key: value}


def _drop(key: str) -> Callable[[dict], dict]:
    return lambda summary: {k: v for k, v in summary.items() if k != key}


def _with_value(row: int, col: int, value: float) -> Callable[[np.ndarray], np.ndarray]:
    def change(values: np.ndarray) -> np.ndarray:
        values[row, col] = value
        return values

    return change


# Each was a traceback (TypeError, KeyError, ValueError, OverflowError) or, for the negative times and
# the missing scenario.toml, a page or a message about built-in scenarios, before these checks.
CASES = {
    "summary is a list": (_rewrite_summary(lambda summary: [summary]), "summary.json': expected a JSON object"),
    "summary without form": (_rewrite_summary(_drop("form")), "form: expected one of atomic, coupled, got None"),
    "summary with an unknown form": (_rewrite_summary(_set("form", "both")), "form: expected one of"),
    "summary without end_time_s": (_rewrite_summary(_drop("end_time_s")), "end_time_s: expected a finite number >= 0, got None (missing)"),
    "summary with a null wall_s": (_rewrite_summary(_set("wall_s", None)), "wall_s: expected a finite number >= 0, got None"),
    "summary with a text count": (_rewrite_summary(_set("ignited_cells", "7")), "ignited_cells: expected a whole number >= 0"),
    "no scenario.toml": (lambda directory: (directory / "scenario.toml").unlink(), "lacks scenario.toml"),
    "arrival raster of another shape": (_rewrite_arrival(lambda values: values[:5, :5].copy()), "5 x 5 cells, but its scenario.toml has a grid of 12 x 10"),
    "an infinite arrival time": (_rewrite_arrival(_with_value(0, 0, np.inf)), "first inf at row 0, col 0"),
    "a negative arrival time": (_rewrite_arrival(_with_value(2, 1, -5.0)), "first -5.0 at row 2, col 1"),
    "perimeters that are not polygons": (lambda directory: (directory / "perimeters.geojson").write_text('{"features": [3]}'), "feature 1 is not one"),
}  # fmt: skip


@pytest.mark.parametrize("name", CASES)
def test_a_damaged_run_output_is_refused(name: str, run_dir: Path, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    damage, expected = CASES[name]
    directory = tmp_path / "run"
    shutil.copytree(run_dir, directory)
    damage(directory)
    assert main(["view", str(directory)]) == 2
    error = capsys.readouterr().err
    assert expected in error and "Traceback" not in error
    assert not (directory / "report.html").exists()


def test_the_undamaged_output_gives_a_page(run_dir: Path, tmp_path: Path) -> None:
    # The cases above fail for their damage alone: the same directory untouched is viewed.
    directory = tmp_path / "run"
    shutil.copytree(run_dir, directory)
    assert main(["view", str(directory)]) == 0
    assert (directory / "report.html").stat().st_size > 0


def test_a_page_path_that_is_a_directory_is_refused(run_dir: Path, tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert main(["view", str(run_dir), "--out", str(tmp_path)]) == 2
    assert "is a directory; give a file name" in capsys.readouterr().err


def test_a_page_path_under_a_file_is_refused(run_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Was a NotADirectoryError traceback, raised while cleaning up the temporary page.
    (tmp_path / "afile").write_text("x")
    assert main(["view", str(run_dir), "--out", str(tmp_path / "afile" / "page.html")]) == 2
    error = capsys.readouterr().err
    assert "afile' is not a directory" in error and "Traceback" not in error


def test_a_comparison_missing_a_summary_is_refused(run_dir: Path, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    for form in ("coupled", "atomic"):
        shutil.copytree(run_dir, tmp_path / form)
    (tmp_path / "coupled" / "summary.json").unlink()
    assert main(["view", str(tmp_path)]) == 2
    assert "coupled' lacks summary.json" in capsys.readouterr().err
