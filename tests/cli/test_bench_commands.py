"""`firedevs bench paper|peers|scale`: bad input is refused before anything is measured."""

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
