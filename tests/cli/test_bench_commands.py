"""`firedevs bench paper|peers|scale`: bad input is refused before anything is measured."""

from __future__ import annotations

import pytest

from firedevs.cli import main


@pytest.mark.parametrize("budget", ["0", "-3"])
def test_paper_refuses_a_budget_that_is_not_positive(budget: str, capsys: pytest.CaptureFixture[str]) -> None:
    # Catches a budget passed on unchecked (a grid search towards 0 bytes would loop or divide by 0).
    assert main(["bench", "paper", "--quick", "--memory-budget-gib", budget]) == 2
    assert "--memory-budget-gib" in capsys.readouterr().err
