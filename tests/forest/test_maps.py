"""The pictures: valid images of the expected size, burned and unburned cells told apart where they lie
(structural checks, not golden images), the paper's points for paper-260, the GIF's frames."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar
from PIL import Image

from firedevs.forest import maps
from firedevs.forest.outputs import OutputError, georeference, write_outputs
from firedevs.forest.perimeters import perimeters
from firedevs.forest.result import FireResult
from firedevs.forest.scenario import BUILTIN_SCENARIOS, Grid

from .results import ARRIVAL, CELL_M, COLS, ROWS, landscape_result, result

BURNED, UNBURNED, NONFLAMMABLE = (0, 0), (1, 3), (2, 3)  # cells of the hand-made fire
UNBURNED_RGB = tuple(round(255 * c) for c in maps._UNBURNED_RGB)


def _cell_centre(made: FireResult, cell: tuple[int, int]) -> tuple[float, float]:
    return georeference(made).centre_of(*cell)


def _pixel(figure: Figure, path: Path, x: float, y: float) -> tuple[int, ...]:
    """The saved PNG's colour at map point (x, y), located through the figure's own axes transform."""
    axes = figure.axes[0]
    with Image.open(path) as image:
        px, py = axes.transData.transform((x, y))
        return image.convert("RGB").getpixel((int(px), int(image.height - py)))


def _saved(figure: Figure, tmp_path: Path, name: str) -> Path:
    maps.save_figure(figure, tmp_path / name)
    return tmp_path / name


def test_run_writes_every_picture(tmp_path: Path) -> None:
    write_outputs(result(), tmp_path / "out")
    sizes = {"arrival_time.png": (800, 700), "perimeters.png": (800, 700), "burned_area.png": (800, 500)}
    for name, size in sizes.items():
        with Image.open(tmp_path / "out" / name) as image:
            image.verify()  # a complete, valid PNG
        with Image.open(tmp_path / "out" / name) as image:
            assert (image.format, image.size) == ("PNG", size), name
    with Image.open(tmp_path / "out" / "spread.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == maps.MAX_GIF_FRAMES


def test_arrival_map_tells_burned_from_unburned(tmp_path: Path) -> None:
    made = result()
    georef = georeference(made)
    figure = maps.arrival_time_figure(made, georef, maps.picture_grid(made, georef))
    path = _saved(figure, tmp_path, "arrival.png")
    burned, unburned, nonflammable = (
        _pixel(figure, path, *_cell_centre(made, cell)) for cell in (BURNED, UNBURNED, NONFLAMMABLE)
    )
    assert burned != unburned and nonflammable != unburned and burned != nonflammable
    assert unburned == UNBURNED_RGB
    # The latest arrival (60 s, cell (2, 2)) is the top of the colour scale, the first (0 s) its bottom.
    latest = _pixel(figure, path, *_cell_centre(made, (2, 2)))
    assert latest != burned
    assert "minutes" in figure.axes[1].get_ylabel()
    assert made.scenario.name in figure.axes[0].get_title()


def test_map_decorations(tmp_path: Path) -> None:
    made = result()
    georef = georeference(made)
    grid = maps.picture_grid(made, georef)
    for figure in (maps.arrival_time_figure(made, georef, grid),
                   maps.perimeters_figure(made, georef, grid, perimeters(made, georef))):  # fmt: skip
        axes = figure.axes[0]
        assert any(isinstance(artist, AnchoredSizeBar) for artist in axes.artists), "scale bar"
        assert any(text.get_text() == "N" for text in axes.texts), "north arrow"
        assert axes.get_xlim() == (0.0, COLS * CELL_M) and axes.get_ylim() == (0.0, ROWS * CELL_M)
        assert "m east of the grid's west edge" in axes.get_xlabel()


def test_perimeters_map_over_fuel_colours(tmp_path: Path) -> None:
    made = result()
    georef = georeference(made)
    found = perimeters(made, georef)
    figure = maps.perimeters_figure(made, georef, maps.picture_grid(made, georef), found)
    path = _saved(figure, tmp_path, "perimeters.png")
    fuel, nonflammable = (_pixel(figure, path, *_cell_centre(made, c)) for c in (UNBURNED, NONFLAMMABLE))
    assert fuel != nonflammable
    labels = [text.get_text() for text in figure.axes[0].get_legend().get_texts()]
    assert labels[:3] == ["12.5 s: 0.002 ha", "30 s: 0.0028 ha", "75 s (end): 0.004 ha"]
    assert labels[3:] == ["fuel 1", "nonflammable"]  # the scenario's nonflammable cell (2, 3) has no fuel
    assert "12.5 s, 30 s, 75 s" in figure.axes[0].get_title()


def test_perimeters_map_over_a_hillshade(tmp_path: Path) -> None:
    made = landscape_result(tmp_path)
    landscape = made.scenario.landscape
    hill = np.array([[0, 5, 9, 5], [3, 12, 20, 9], [0, 6, 11, 4]], dtype=np.int16)
    made = dataclasses.replace(made, scenario=dataclasses.replace(
        made.scenario, landscape=dataclasses.replace(landscape, elevation_m=hill)))  # fmt: skip
    georef = georeference(made)
    grid = maps.picture_grid(made, georef)
    figure = maps.perimeters_figure(made, georef, grid, perimeters(made, georef))
    background = figure.axes[0].images[0].get_array()
    flammable = background[~grid.nonflammable]
    np.testing.assert_array_equal(flammable[:, 0], flammable[:, 1])  # shades of grey, not fuel colours
    assert np.unique(flammable[:, 0]).size > 1  # lit and shaded slopes differ
    assert figure.axes[0].get_xlabel() == "easting (m)"


def test_flat_elevation_falls_back_to_fuel_colours(tmp_path: Path) -> None:
    made = landscape_result(tmp_path)
    flat = dataclasses.replace(made.scenario.landscape, elevation_m=np.full((ROWS, COLS), 250, np.int16))
    made = dataclasses.replace(made, scenario=dataclasses.replace(made.scenario, landscape=flat))
    georef = georeference(made)
    figure = maps.perimeters_figure(made, georef, maps.picture_grid(made, georef), perimeters(made, georef))
    labels = [text.get_text() for text in figure.axes[0].get_legend().get_texts()]
    assert labels[2:] == ["fuel 1", "fuel 2", "fuel 101", "fuel 102", "fuel 122", "fuel 165", "nonflammable"]
    assert "fuel 98" not in labels  # NB8, open water: nonflammable, not a fuel colour


def _paper_like(scenario_name: str) -> FireResult:
    scenario = BUILTIN_SCENARIOS[scenario_name]
    arrival = np.full((260, 260), np.nan)
    arrival[20:40, 120:140] = np.linspace(0.0, 3000.0, 400).reshape(20, 20)
    return FireResult(scenario=scenario, form=result().form, arrival_time_s=arrival, snapshots={},
                      end_time_s=3000.0, ignited_cells=400, wall_s=1.0, simulate_s=1.0, build_s=0.0,
                      peak_rss_mib=1.0, model_bytes=None)  # fmt: skip


def test_burned_area_plot_has_the_papers_points_for_paper_260() -> None:
    figure = maps.burned_area_figure(_paper_like("paper-260"))
    paper = [line for line in figure.axes[0].get_lines() if line.get_label().startswith("the paper")]
    assert len(paper) == 1
    np.testing.assert_allclose(paper[0].get_xdata(), [5.0, 15.0, 20.0, 3184.0 / 60.0], rtol=1e-12)  # minutes
    np.testing.assert_array_equal(paper[0].get_ydata(), [0.29, 1.17, 4.28, 6.76])
    assert figure.axes[0].get_xlabel() == "time since the start (min)"


def test_no_paper_points_for_other_scenarios() -> None:
    for made in (_paper_like("paper-table3"), result()):
        labels = [line.get_label() for line in maps.burned_area_figure(made).axes[0].get_lines()]
        assert not any(label.startswith("the paper") for label in labels)


def test_burned_area_curve_is_the_staircase_of_the_arrivals() -> None:
    figure = maps.burned_area_figure(result())
    curve = figure.axes[0].get_lines()[0]
    minutes, hectares = np.asarray(curve.get_xdata()), np.asarray(curve.get_ydata())
    # The oracle: count the hand-made arrivals at or before each sampled time.
    counts = [np.count_nonzero(ARRIVAL <= t * 60.0) for t in minutes]
    np.testing.assert_allclose(hectares, np.array(counts) * CELL_M**2 / 10_000.0, rtol=1e-12)


def test_gif_frames(tmp_path: Path) -> None:
    made = result()
    write_outputs(made, tmp_path / "out")
    scale = math.ceil(400 / max(ROWS, COLS))
    with Image.open(tmp_path / "out" / "spread.gif") as gif:
        assert gif.n_frames == maps.MAX_GIF_FRAMES
        assert gif.size == (COLS * scale, ROWS * scale + maps._GIF_TITLE_PIXELS)

        def colour(frame: int, cell: tuple[int, int]) -> tuple[int, ...]:
            gif.seek(frame)
            row, col = cell
            centre = (col * scale + scale // 2, maps._GIF_TITLE_PIXELS + row * scale + scale // 2)
            return gif.convert("RGB").getpixel(centre)

        assert colour(0, BURNED) != colour(0, (0, 1))  # at t = 0 only the igniter's cell has burned
        assert colour(0, (0, 1)) == UNBURNED_RGB
        last = gif.n_frames - 1
        assert colour(last, (0, 1)) != UNBURNED_RGB and colour(last, UNBURNED) == UNBURNED_RGB
        assert colour(last, NONFLAMMABLE) != colour(last, UNBURNED)


def test_gif_of_a_fire_that_ended_at_once() -> None:
    assert maps.gif_frame_times(0.0).tolist() == [0.0]
    assert maps.gif_frame_times(75.0).size == maps.MAX_GIF_FRAMES


def test_earliest_by_block_against_a_loop() -> None:
    """Blocks, partial edge blocks and NaN: against a plain loop over the blocks (catches a block's rows
    and columns mixed up, and the partial blocks dropped)."""
    rng = np.random.default_rng(11)
    values = rng.uniform(0.0, 100.0, (23, 17))
    values[rng.random(values.shape) < 0.5] = np.nan
    values[0:5, 0:5] = np.nan  # a block with no value at all
    for block in (1, 2, 5, 7):
        got = maps.earliest_by_block(values, block)
        expected = np.full((math.ceil(23 / block), math.ceil(17 / block)), np.nan)
        for i in range(expected.shape[0]):
            for j in range(expected.shape[1]):
                part = values[i * block : (i + 1) * block, j * block : (j + 1) * block]
                if not np.all(np.isnan(part)):
                    expected[i, j] = np.nanmin(part)
        np.testing.assert_array_equal(got, expected)


def test_large_grids_are_drawn_in_blocks() -> None:
    assert maps.block_size(1000, 10) == 1 and maps.block_size(1001, 10) == 2 and maps.block_size(10, 2500) == 3
    rows = 2500
    scenario = dataclasses.replace(result().scenario, grid=Grid(rows, 8, 1.0), nonflammable=(), report_times_s=())
    arrival = np.full((rows, 8), np.nan)
    arrival[100:200, 2:5] = 3.0
    made = dataclasses.replace(result(), scenario=scenario, arrival_time_s=arrival, snapshots={})
    georef = georeference(made)
    grid = maps.picture_grid(made, georef)
    assert grid.arrival_s.shape == (834, 3) and grid.block == 3
    figure = maps.arrival_time_figure(made, georef, grid)
    assert "blocks of 3 x 3 cells" in figure.axes[0].get_title()
    assert figure.axes[0].get_ylim() == (0.0, float(rows))  # the grid itself, not the overhanging blocks


@pytest.mark.parametrize(("span_m", "length_m"), [(260.0, 50.0), (3000.0, 500.0), (8.0, 1.0), (100.0, 20.0)])
def test_scale_bar_lengths(span_m: float, length_m: float) -> None:
    assert maps._nice_length_m(span_m) == length_m


@pytest.mark.parametrize(("seconds", "text"), [(12.5, "12.5 s"), (3184.0, "3184 s"), (3600.0, "1 h"),
                                                (5400.0, "1 h 30 min"), (21600.0, "6 h"), (25191.4, "7 h"),
                                                (25100.0, "6 h 58 min")])  # fmt: skip
def test_time_text(seconds: float, text: str) -> None:
    assert maps.time_text(seconds) == text


def test_a_failing_picture_leaves_no_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*args: object) -> None:
        raise OSError("no space left for the pictures")

    monkeypatch.setattr(maps, "save_figure", fail)
    with pytest.raises(OutputError, match="no space left"):
        write_outputs(result(), tmp_path / "out")
    assert list(tmp_path.iterdir()) == []
