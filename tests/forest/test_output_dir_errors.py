"""Output directories that cannot be written are refused before anything runs (`check_output_dir`), so a
long simulation is not lost to a bad `--out`."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from firedevs.cli import main
from firedevs.forest.outputs import OutputError, check_output_dir


def test_a_parent_that_is_a_file_is_refused(tmp_path: Path) -> None:
    # Caught before: only once the simulation had run, when the staging directory could not be made.
    (tmp_path / "afile").write_text("x")
    with pytest.raises(OutputError, match=r"afile' is not a directory"):
        check_output_dir(tmp_path / "afile" / "deeper" / "out")


def test_missing_parents_under_a_directory_are_accepted(tmp_path: Path) -> None:
    check_output_dir(tmp_path / "a" / "b" / "out")
    assert not (tmp_path / "a").exists()  # checking creates nothing


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into any directory, whatever its mode")
def test_a_read_only_parent_is_refused(tmp_path: Path) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        with pytest.raises(OutputError, match="no permission to create files in"):
            check_output_dir(locked / "out")
    finally:
        locked.chmod(0o755)


def test_run_refuses_an_out_under_a_file_before_simulating(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "afile").write_text("x")
    assert main(["run", "paper-60", "--quiet", "--out", str(tmp_path / "afile" / "out")]) == 2
    captured = capsys.readouterr()
    assert "is not a directory" in captured.err and "Traceback" not in captured.err
    assert captured.out == ""  # no table: nothing was simulated
    assert sorted(path.name for path in tmp_path.iterdir()) == ["afile"]


def test_ensemble_refuses_an_out_under_a_file_before_its_cluster(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Caught before: by the Dask cluster's first batch, which blamed the cluster and its checkpoint.
    (tmp_path / "afile").write_text("x")
    assert main(["ensemble", "paper-60", "--runs", "1", "--workers", "1", "--out", str(tmp_path / "afile" / "o")]) == 2
    captured = capsys.readouterr()
    assert "is not a directory" in captured.err and "Dask" not in captured.err
    assert sorted(path.name for path in tmp_path.iterdir()) == ["afile"]
