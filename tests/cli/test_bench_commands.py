"""`firedevs bench paper|peers|scale`: bad input is refused before anything is measured; peers runs end to end."""

from __future__ import annotations

import pytest

from firedevs.cli import main


@pytest.mark.parametrize("budget", ["0", "-3"])
def test_paper_refuses_a_budget_that_is_not_positive(budget: str, capsys: pytest.CaptureFixture[str]) -> None:
    # Catches a budget passed on unchecked (a grid search towards 0 bytes would loop or divide by 0).
    assert main(["bench", "paper", "--quick", "--memory-budget-gib", budget]) == 2
    assert "--memory-budget-gib" in capsys.readouterr().err


def test_peers_refuses_a_grid_below_three_rows(capsys: pytest.CaptureFixture[str]) -> None:
    # Catches --rows passed on unchecked: a 1 x 1 or 2 x 2 grid has no centre cell to ignite apart from its edge.
    assert main(["bench", "peers", "--rows", "2"]) == 2
    assert "--rows" in capsys.readouterr().err


def test_scale_refuses_a_plot_that_is_not_png(capsys: pytest.CaptureFixture[str]) -> None:
    # Catches a --plot path handed to matplotlib unchecked (it would pick a format from the suffix).
    assert main(["bench", "scale", "--plot", "scale.pdf"]) == 2
    assert "--plot" in capsys.readouterr().err


def test_peers_run_the_same_fire_end_to_end() -> None:
    # A smoke run on a 6 x 6 grid (3 s): it caught bench peers reading a rates method that no longer
    # existed. The three DEVS systems run the same delays, so they burn the same cells at the same
    # times; a peer that read other delays (or none) would differ in the sum of arrival times.
    import json
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[2]
    done = subprocess.run([sys.executable, "-m", "benchmarks.peers", "--rows", "6", "--json"], cwd=repo,
                          capture_output=True, text=True, timeout=300, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    systems = json.loads(done.stdout)["systems"]
    devs = [systems[name] for name in ("firedevs_atomic", "firedevs_coupled", "xdevs")]
    assert [system["burned_cells"] for system in devs] == [36, 36, 36]
    assert devs[0]["arrival_sum_s"] > 0.0
    # The same 36 arrival times, each a sum of delays the simulators may add in another order: a few ulps apart.
    assert all(system["arrival_sum_s"] == pytest.approx(devs[0]["arrival_sum_s"], rel=1e-12) for system in devs)
