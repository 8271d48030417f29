"""`firedevs ensemble` end to end, and its refusals: exit 2, a message naming the input, nothing written."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest
import rasterio
from PIL import Image

from firedevs.cli import main
from firedevs.ensemble import checkpoint_dir
from firedevs.forest.scenario import BUILTIN_SCENARIOS, scenario_to_toml

# Long enough for the paper's fire to reach the north edge in some runs, not in others.
_PAPER_UNTIL_S = "400"


def _nothing_written(out_dir: Path) -> None:
    assert not out_dir.exists()
    assert not checkpoint_dir(out_dir).exists()
    assert list(out_dir.parent.glob(f".{out_dir.name}*")) == []


def test_paper_60_as_it_stands(tmp_path, capsys) -> None:
    out_dir = tmp_path / "out"
    code = main(["ensemble", "paper-60", "--runs", "8", "--workers", "2", "--until", _PAPER_UNTIL_S, "--batch", "3",
                 "--out", str(out_dir), "--view"])  # fmt: skip
    assert code == 0
    assert "burn probability" in (out_dir / "report.html").read_text().lower()  # --view: the page (tests/view)
    with rasterio.open(out_dir / "burn_probability.tif") as raster:
        probability = raster.read(1)
        assert raster.transform.e == -1.0 and raster.transform.f == 60.0  # the local grid of forest outputs
    # Eighths: a fraction of 8 runs.
    np.testing.assert_array_equal(probability * 8, np.rint(probability * 8))
    assert probability[30, 30] == 1.0 and np.any((probability > 0.0) & (probability < 1.0))
    rows = (out_dir / "runs.csv").read_text().splitlines()
    assert rows[0].startswith("run,seed,wind_speed_offset_mps,wind_from_offset_deg")
    assert len(rows) == 9
    assert json.loads((out_dir / "summary.json").read_text())["manifest"]["runs"] == 8
    image = Image.open(out_dir / "burn_probability.png")
    assert image.width > image.height  # the map and its colour bar beside it
    assert "runs 8/8" in capsys.readouterr().err


def test_an_unreachable_scheduler_is_a_clear_error_without_a_hang(tmp_path, capsys) -> None:
    out_dir = tmp_path / "out"
    started = time.monotonic()
    # Port 9 (discard) on loopback: nothing listens there.
    code = main(["ensemble", "paper-60", "--runs", "2", "--scheduler", "tcp://127.0.0.1:9", "--out", str(out_dir)])
    elapsed = time.monotonic() - started
    assert code == 2
    assert "--scheduler: cannot reach a Dask scheduler at 'tcp://127.0.0.1:9'" in capsys.readouterr().err
    assert elapsed < 10.0  # the bound on giving up, not a speed measurement
    _nothing_written(out_dir)


@pytest.mark.parametrize(("arguments", "message"), [
    (["--runs", "0"], "--runs: must be an integer >= 1, got 0"),
    (["--runs", "-3"], "--runs: must be an integer >= 1, got -3"),
    (["--runs", "2", "--batch", "0"], "--batch: must be an integer >= 1, got 0"),
    (["--runs", "2", "--until", "-5"], "--until: must be a number of seconds > 0 and < 1e+10"),
    (["--runs", "2", "--until", "2e10"], "--until: must be a number of seconds > 0 and < 1e+10"),  # was a worker's
    (["--runs", "2", "--workers", "0"], "--workers: must be an integer >= 1, got 0"),
])  # fmt: skip
def test_bad_numbers_exit_2(tmp_path, capsys, arguments, message) -> None:
    out_dir = tmp_path / "out"
    assert main(["ensemble", "paper-60", *arguments, "--out", str(out_dir)]) == 2
    assert message in capsys.readouterr().err
    _nothing_written(out_dir)


_PAPER_TOML = scenario_to_toml(BUILTIN_SCENARIOS["paper-60"])


@pytest.mark.parametrize(("section", "message"), [
    ('[ensemble]\nwind_speed_mps = { distribution = "normal", spread = -1.0 }\n',
     "[ensemble] wind_speed_mps spread: must be >= 0, got -1"),
    ('[ensemble]\nwind_from_deg = { distribution = "cauchy", spread = 1.0 }\n',
     "[ensemble] wind_from_deg distribution: must be one of 'normal', 'uniform'"),
    ("[ensemble.ignition]\npolygon = [[10.0, 10.0], [70.0, 10.0], [10.0, 30.0]]\n",
     "[ensemble.ignition] polygon 2: vertex (70.0, 10.0) is outside the grid (x from 0 to 60, y from 0 to 60)"),
    ("[ensemble.ignition]\nrectangle = { row_min = 5, row_max = 2, col_min = 0, col_max = 3 }\n",
     "[ensemble.ignition] rectangle: rows 5 to 2, cols 0 to 3 must be in order and inside the grid"),
    ("[ensemble.ignition]\nraster = \"missing.tif\"\n", "[ensemble.ignition] raster: ignition probability layer"),
    ("[ensemble]\nwind = 3\n", "[ensemble]: unknown key 'wind'"),
])  # fmt: skip
def test_an_ensemble_section_that_does_not_fit_the_scenario_exits_2(tmp_path, capsys, section, message) -> None:
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(_PAPER_TOML + "\n" + section)
    out_dir = tmp_path / "out"
    assert main(["ensemble", str(scenario), "--runs", "2", "--out", str(out_dir)]) == 2
    error = capsys.readouterr().err
    assert message in error, error
    _nothing_written(out_dir)
