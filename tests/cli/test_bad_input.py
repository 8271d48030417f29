"""Bad command-line values: each refused with exit status 2 and a message naming the option and what it
expects, before any simulation or worker starts, and without a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from firedevs.cli import forest_commands, main


def _refuse_workers(monkeypatch: pytest.MonkeyPatch) -> None:
    def not_called(*args: object) -> None:
        raise AssertionError("a worker started although the command line was bad")

    monkeypatch.setattr(forest_commands, "run_worker", not_called)


@pytest.mark.parametrize("page", ["directory", "under a file"])
def test_compare_refuses_a_bad_page_path_before_its_workers(
    page: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    # Caught before: after both forms had run, as "Is a directory: '/.tmp.partial'".
    _refuse_workers(monkeypatch)
    (tmp_path / "afile").write_text("x")
    target = tmp_path if page == "directory" else tmp_path / "afile" / "compare.html"
    assert main(["compare", "paper-60", "--view", str(target)]) == 2
    error = capsys.readouterr().err
    assert f"cannot write the page {str(target)!r}" in error and "Traceback" not in error


def test_rothermel_refuses_an_overflowing_length_to_breadth(capsys: pytest.CaptureFixture[str]) -> None:
    # Was "rates_mps: must be a finite number, got nan", after numpy's overflow warnings.
    command = ["rothermel", "--fuel", "1", "--m1h", "0.03", "--wind", "1", "--lw"]
    assert main([*command, "1e300"]) == 2
    assert capsys.readouterr().err.strip() == "firedevs: error: --lw: must be in [1, 1000], got 1e+300"
    assert main([*command, "1000"]) == 0  # the bound itself is a ratio
