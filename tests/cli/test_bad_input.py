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
