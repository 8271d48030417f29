"""The page's data, without a browser: the arrival codes, their exactness, the size of a large grid's
page, the cells where two forms differ, the escaping of the inline data, and the command line."""

from __future__ import annotations

import base64
import json
import math
import re
import zlib

import numpy as np
import pytest

from firedevs.cli import main
from firedevs.cli.forest_commands import compare_arrivals
from firedevs.view.report import (
    MAX_CODE, NONFLAMMABLE_CODE, UNBURNED_CODE, arrival_quantum_s, differing_cells, encode_arrivals, pack,
    render_page,
)  # fmt: skip


def _unpack(text: str, dtype: str) -> np.ndarray:
    return np.frombuffer(zlib.decompress(base64.b64decode(text)), dtype=dtype)


@pytest.mark.parametrize("last_s", [1e-3, 0.5, 1.0, 3184.0, 65533.0, 65534.0, 86400.0 * 30])
def test_quantum_is_the_least_power_of_two_that_fits(last_s: float) -> None:
    quantum = arrival_quantum_s(last_s)
    assert math.log2(quantum).is_integer()
    assert math.ceil(last_s / quantum) <= MAX_CODE < math.ceil(last_s / (quantum / 2))


def test_codes_count_exactly_the_cells_burned_at_every_step() -> None:
    """Oracle: numpy's count of arrival <= m q on the float64 times.  Catches rounding to nearest (a cell
    arriving just after m q counted at m q) and a quantum whose multiples are not exact in binary."""
    rng = np.random.default_rng(13)
    arrival = rng.uniform(0.0, 5000.0, size=(40, 50))
    arrival[rng.random(arrival.shape) < 0.2] = np.nan
    quantum = arrival_quantum_s(float(np.nanmax(arrival)))
    # Some arrivals exactly on, and a hair after, multiples of the quantum: the boundary cases.
    arrival[0, :10] = quantum * np.arange(10)
    arrival[1, :10] = np.nextafter(quantum * np.arange(1, 11), np.inf)
    encoded = encode_arrivals(arrival, np.zeros(arrival.shape, bool), quantum)
    cumulative = np.cumsum(encoded.histogram_counts)
    for m in [0, 1, 2, 5, 9, 10, 11, *rng.integers(0, MAX_CODE, size=50).tolist()]:
        expected = int(np.count_nonzero(arrival <= m * quantum))
        shown = int(cumulative[np.searchsorted(encoded.histogram_codes, m, side="right") - 1]) if m >= encoded.histogram_codes[0] else 0
        assert shown == expected
        assert int(np.count_nonzero(encoded.codes <= m)) == expected  # block 1: the map's codes too


def test_large_grid_is_drawn_in_blocks_but_counted_in_full() -> None:
    arrival = np.full((3000, 100), np.nan)
    arrival[2999, 99] = 7.0  # the only burned cell, in the last, partial block
    nonflammable = np.zeros(arrival.shape, bool)
    nonflammable[0, 0] = True
    encoded = encode_arrivals(arrival, nonflammable, 1.0)
    assert encoded.block == 2 and encoded.codes.shape == (1500, 50)
    assert encoded.codes[-1, -1] == 7 and encoded.codes[0, 0] == NONFLAMMABLE_CODE
    assert np.count_nonzero(encoded.codes == UNBURNED_CODE) == 1500 * 50 - 2
    assert encoded.histogram_codes.tolist() == [7] and encoded.histogram_counts.tolist() == [1]


def test_a_million_cell_fire_packs_into_a_few_megabytes() -> None:
    """A 1000 x 1000 fire of noisy arrival times (the hardest to compress) stays under 3 MB of base64."""
    rng = np.random.default_rng(7)
    rows, cols = np.mgrid[0:1000, 0:1000]
    arrival = np.hypot(rows - 500.0, cols - 300.0) * 4.0 + rng.uniform(0.0, 30.0, size=rows.shape)
    arrival[arrival > 3000.0] = np.nan
    encoded = encode_arrivals(arrival, np.zeros(arrival.shape, bool), arrival_quantum_s(float(np.nanmax(arrival))))
    packed = pack(encoded.codes) + pack(encoded.histogram_codes) + pack(encoded.histogram_counts)
    assert len(packed) < 3_000_000
    np.testing.assert_array_equal(_unpack(pack(encoded.codes), "<u2").reshape(1000, 1000), encoded.codes)


def test_differing_cells_agree_with_compare() -> None:
    """Oracle: compare_arrivals' count, and the cells changed by hand."""
    rng = np.random.default_rng(3)
    a = rng.uniform(0.0, 100.0, size=(20, 30))
    b = a.copy()
    b[2, 3] = np.nan  # ignited by one form only
    b[4, 5] *= 1.0 + 1e-6  # beyond 1e-9 relative
    b[6, 7] *= 1.0 + 1e-12  # within it
    mask = differing_cells(a, b)
    assert sorted(zip(*np.nonzero(mask), strict=True)) == [(2, 3), (4, 5)]
    assert compare_arrivals(a, b).mismatched_cells == 2


def test_inline_data_cannot_end_its_script_element() -> None:
    page = render_page({"title": "<b>t</b>", "note": "</script><script>alert(1)</script> & <!--"})
    data = re.search(r'<script type="application/json" id="report-data">(.*?)</script>', page, re.S).group(1)
    assert "<" not in data and ">" not in data and "&" not in data
    assert json.loads(data)["note"] == "</script><script>alert(1)</script> & <!--"
    assert "<title>&lt;b&gt;t&lt;/b&gt;</title>" in page


def test_view_command_refuses_a_directory_that_is_no_output(tmp_path, capsys) -> None:
    assert main(["view", str(tmp_path)]) == 2
    assert "is not an output of firedevs run or ensemble" in capsys.readouterr().err
    assert not (tmp_path / "report.html").exists()


def test_view_command_writes_the_page_where_asked(tmp_path, capsys) -> None:
    from firedevs.forest.outputs import write_outputs
    from firedevs.forest.run import simulate
    from firedevs.forest.scenario import Form, load_scenario

    out = tmp_path / "run"
    write_outputs(simulate(load_scenario("paper-60"), Form.ATOMIC), out)
    assert main(["view", str(out), "--out", str(tmp_path / "page.html")]) == 0
    page = (tmp_path / "page.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "default-src 'none'" in page
    assert not (out / "report.html").exists()
    assert f"wrote {tmp_path / 'page.html'}" in capsys.readouterr().out
