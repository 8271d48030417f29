"""report.html in a real headless Chromium: it loads without console errors, its counts equal those of
arrival_time.tif, play advances the time, its map matches the run's PNG map, the compare and ensemble
pages load, and text from the files is shown as text."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from firedevs.forest.outputs import PHASE_COLOURS, map_file_name, write_outputs
from firedevs.forest.result import CellPhase
from firedevs.forest.run import simulate
from firedevs.fire import FuelMoisture
from firedevs.forest.scenario import Form, Ignition, Scenario, WeatherEntry, load_scenario
from firedevs.gis import Landscape, SlopeUnits, read_raster
from firedevs.view import write_report

EVIL = "<img src=x onerror=alert(1)>"


@pytest.fixture(scope="module")
def paper_60(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("view") / "paper-60-atomic"
    write_outputs(simulate(load_scenario("paper-60"), Form.ATOMIC), out)
    write_report(out)
    return out


class Page:
    """A page opened from file://, its console errors and dialogs collected."""

    def __init__(self, browser: object, path: Path) -> None:
        self.page = browser.new_page(viewport={"width": 1400, "height": 1000})
        self.errors: list[str] = []
        self.dialogs: list[str] = []
        self.page.on("console", lambda message: message.type == "error" and self.errors.append(message.text))
        self.page.on("pageerror", lambda error: self.errors.append(str(error)))
        self.page.on("dialog", lambda dialog: (self.dialogs.append(dialog.message), dialog.dismiss()))
        self.page.goto(path.resolve().as_uri())
        self.page.wait_for_selector("body[data-ready=true]", timeout=15_000)

    def set_time(self, time_s: float) -> float:
        """Move the slider to `time_s`, as a user's input event does; the time it shows."""
        self.page.eval_on_selector("#time", "(el, t) => { el.value = String(t); el.dispatchEvent(new Event('input')); }",
                                   time_s)  # fmt: skip
        return float(self.page.input_value("#time"))

    def close(self) -> None:
        self.page.close()


def test_run_page_loads_and_counts_burned_cells_as_the_raster(browser: object, paper_60: Path) -> None:
    """Catches a page whose count drifts from the raster (a float32 arrival rounded down below t, a
    quantum that is not a power of two, an off-by-one in the cumulative histogram)."""
    arrival, _ = read_raster(paper_60 / "arrival_time.tif", "arrival time")
    page = Page(browser, paper_60 / "report.html")
    try:
        assert page.errors == []
        burned_times = np.sort(arrival[~np.isnan(arrival)])
        # Report times, a time between them, and exactly some cells' arrival times (the boundary case).
        times = [0.0, 300.0, 612.5, 900.0, 1600.0, float(burned_times[100]), float(burned_times[-1])]
        for wanted in times:
            shown = page.set_time(wanted)
            assert shown == pytest.approx(wanted, abs=1.0)  # snapped to the slider's step, under a second
            expected = int(np.count_nonzero(arrival <= shown))
            assert int(page.page.text_content("#burned-cells")) == expected
            # 1 m cells: 10,000 cells per hectare, shown to 4 decimals.
            assert float(page.page.text_content("#burned-ha")) == pytest.approx(expected / 10_000, abs=5e-5)
        assert page.errors == []
    finally:
        page.close()


def test_play_advances_the_time(browser: object, paper_60: Path) -> None:
    page = Page(browser, paper_60 / "report.html")
    try:
        page.set_time(0.0)
        page.page.click("#play")
        # Polled from here: playwright's wait_for_function evaluates its string in the page, which the
        # page's Content-Security-Policy (no eval) refuses whenever a second poll is needed.
        for _ in range(250):  # 250 x 20 ms: 5 s
            if float(page.page.input_value("#time")) > 0.0:
                break
            page.page.wait_for_timeout(20)
        page.page.click("#play")  # pause
        paused = float(page.page.input_value("#time"))
        page.page.wait_for_timeout(200)
        assert float(page.page.input_value("#time")) == paused
        assert 0.0 < paused and page.errors == []
    finally:
        page.close()


def _nearest_phase(pixels: np.ndarray) -> np.ndarray:
    """The CellPhase whose colour is nearest each RGB pixel."""
    palette = np.array([PHASE_COLOURS[phase] for phase in CellPhase], dtype=np.int32)
    distance = ((pixels[..., None, :].astype(np.int32) - palette) ** 2).sum(axis=-1)
    return distance.argmin(axis=-1), distance.min(axis=-1)


def _compare_with_png(browser: object, out: Path, time_s: float) -> None:
    """The plain map at a report time against map_t<t>.png, pixel by pixel, in the same colours.

    The page draws three states from the arrival times (unburned green, front yellow, burned black); the
    PNG splits burning cells into the spec's five colours by messages sent, which arrival times alone do
    not give.  So: every pixel is within 4 (of 255, per channel) of a palette colour (measured: exactly
    on it; the slack is for a browser's colour management); each phase of unburned, nonflammable and
    burned (any burning phase or ash) agrees on every pixel; every pixel the page shows as front is a
    burning phase in the PNG (a cell with an unburned neighbour has a message left to send); and at most
    10 % of the burned pixels are a burning sub-phase drawn black (measured: 1.5 % at 300 s on paper-60)."""
    png = np.asarray(Image.open(out / map_file_name(time_s)).convert("RGB"))
    page = Page(browser, out / "report.html")
    try:
        page.page.select_option("#background", "plain")
        page.page.uncheck("#overlays")
        page.set_time(time_s)
        shot_path = out.parent / f"shot-{out.name}-{time_s:g}.png"
        # A screenshot of the page where the canvas lies (its box may start at a fractional pixel).
        box = page.page.locator("canvas.map").bounding_box()
        width, height = page.page.eval_on_selector("canvas.map", "el => [el.width, el.height]")
        clip = {"x": round(box["x"]), "y": round(box["y"]), "width": width, "height": height}
        page.page.screenshot(path=str(shot_path), clip=clip)
        shot = np.asarray(Image.open(shot_path).convert("RGB"))
        assert page.errors == []
    finally:
        page.close()
    assert shot.shape == png.shape
    ours, off = _nearest_phase(shot)
    theirs, _ = _nearest_phase(png)
    assert int(off.max()) <= 3 * 4**2
    burned_theirs = theirs >= CellPhase.BURNING_FRONT
    burned_ours = ours >= CellPhase.BURNING_FRONT
    np.testing.assert_array_equal(burned_ours, burned_theirs)
    np.testing.assert_array_equal(ours == CellPhase.NONFLAMMABLE, theirs == CellPhase.NONFLAMMABLE)
    front = ours == CellPhase.BURNING_FRONT
    assert np.all((theirs[front] >= CellPhase.BURNING_FRONT) & (theirs[front] <= CellPhase.BURNING_5))
    black_but_burning = (ours == CellPhase.ASH) & (theirs != CellPhase.ASH)
    assert 0 <= int(black_but_burning.sum()) <= 0.10 * int(burned_ours.sum())


@pytest.mark.parametrize("time_s", [300.0, 900.0])
def test_map_matches_the_runs_png_map(browser: object, paper_60: Path, time_s: float) -> None:
    _compare_with_png(browser, paper_60, time_s)


def _landscape_scenario() -> Scenario:
    """A 40 x 60 landscape: grass (1) with a band of timber litter (8), a nonburnable road (98) with a gap,
    and an elevation ramp with a ridge, so the page's background is a hillshade."""
    rows, cols = np.mgrid[0:40, 0:60]
    fuel = np.where((cols > 35) & (cols < 45), 8, 1).astype(np.int16)
    fuel[20, :] = 98
    fuel[20, 28:31] = 1
    elevation = (200.0 + 2.0 * rows + 15.0 * np.exp(-((cols - 20.0) ** 2) / 50.0)).astype(np.float32)
    flat = np.full(fuel.shape, 5.0, dtype=np.float32)
    landscape = Landscape(fuel=fuel, slope=flat, aspect_deg=np.zeros_like(flat), slope_units=SlopeUnits.DEGREES,
                          cell_size_m=2.0, elevation_m=elevation)  # fmt: skip
    return Scenario(
        name="view-landscape", landscape=landscape, moisture=FuelMoisture(0.03, 0.04, 0.05, 0.7, 1.0),
        weather=(WeatherEntry(0.0, 2.0, 0.0),), ignitions=(Ignition(5, 30, 0.0),), report_times_s=(200.0, 400.0),
    )  # fmt: skip


def test_landscape_page_shows_the_hillshade_and_matches_the_png(browser: object, tmp_path: Path) -> None:
    out = tmp_path / "landscape"
    write_outputs(simulate(_landscape_scenario(), Form.ATOMIC), out)
    write_report(out)
    page = Page(browser, out / "report.html")
    try:
        assert page.errors == []
        legend = page.page.text_content("#legend")
        assert "hillshade of the elevation" in legend and "nonflammable" in legend
        arrival, _ = read_raster(out / "arrival_time.tif", "arrival time")
        shown = page.set_time(400.0)
        assert int(page.page.text_content("#burned-cells")) == int(np.count_nonzero(arrival <= shown))
        # 2 m cells: 4 m^2 each.
        assert float(page.page.text_content("#burned-ha")) == pytest.approx(
            np.count_nonzero(arrival <= shown) * 4.0 / 10_000, abs=5e-5)  # fmt: skip
    finally:
        page.close()
    for time_s in (200.0, 400.0):
        _compare_with_png(browser, out, time_s)


def test_text_from_the_files_is_shown_as_text(browser: object, paper_60: Path, tmp_path: Path) -> None:
    """A name that is markup, in summary.json, the scenario text and the directory's path: shown, never run.
    Catches innerHTML anywhere, or a </script> in the data ending the data element."""
    out = tmp_path / EVIL
    shutil.copytree(paper_60, out)
    summary = json.loads((out / "summary.json").read_text())
    summary["scenario"] = EVIL + "</script><script>alert(2)</script>"
    (out / "summary.json").write_text(json.dumps(summary))
    with open(out / "scenario.toml", "a") as stream:
        stream.write(f"# {EVIL}\n")
    write_report(out)
    page = Page(browser, out / "report.html")
    try:
        assert page.dialogs == [] and page.errors == []
        assert page.page.locator("img").count() == 0
        assert page.page.locator("script").count() == 2  # the data and the viewer, nothing injected
        assert EVIL in page.page.text_content("#note")
        assert EVIL in page.page.text_content("#scenario")
        assert EVIL + "</script><script>alert(2)</script>" in page.page.text_content("#summary")
    finally:
        page.close()


def test_compare_page_loads(browser: object, tmp_path: Path) -> None:
    scenario = load_scenario("paper-60")
    for form in (Form.COUPLED, Form.ATOMIC):
        write_outputs(simulate(scenario, form), tmp_path / form.value)
    path = write_report(tmp_path)
    arrival, _ = read_raster(tmp_path / "atomic" / "arrival_time.tif", "arrival time")
    page = Page(browser, path)
    try:
        assert page.errors == []
        assert page.page.locator("canvas.map").count() == 2
        assert "agree in every cell" in page.page.text_content("#differing")
        shown = page.set_time(600.0)
        assert int(page.page.text_content("#burned-cells")) == int(np.count_nonzero(arrival <= shown))
        assert "atomic simulate_s" in page.page.text_content("#summary")
    finally:
        page.close()


def test_ensemble_page_loads(browser: object, tmp_path: Path) -> None:
    from firedevs.ensemble import EnsemblePlan, run_batch, write_ensemble_outputs
    from firedevs.ensemble.engine import EnsembleResult, merge_batches

    scenario = load_scenario("paper-60")
    plan = EnsemblePlan(runs=3, seed=1, until_s=400.0, batch_size=3)
    sums, records = merge_batches([run_batch(scenario, plan, 0)])
    write_ensemble_outputs(EnsembleResult(scenario, plan, sums, records, computed_batches=1), tmp_path / "ens")
    page = Page(browser, write_report(tmp_path / "ens"))
    try:
        assert page.errors == []
        size = page.page.eval_on_selector("#probability", "el => [el.width, el.height]")
        assert size == [540, 540]  # 60 cells, 9 pixels each as the PNG maps
        assert page.page.locator("#colour-bar").count() == 1
        # The centre cell (lit in every run) is dark red, probability 1, on the canvas.
        pixel = page.page.eval_on_selector("#probability", "el => Array.from(el.getContext('2d').getImageData(274, 274, 1, 1).data)")
        assert pixel[:3] == [128, 0, 38]
    finally:
        page.close()
