"""`firedevs run` lists the files it wrote, each with what it holds; `--quiet` prints the table only."""

from __future__ import annotations

from pathlib import Path

import pytest

from firedevs.cli import main


def test_run_lists_its_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["run", "paper-60", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    listed = [line.split()[0] for line in printed.split(f"files to {out}:\n")[1].splitlines()]
    assert sorted(listed) == sorted(path.name for path in out.iterdir())
    assert "arrival time (min), ESRI ASCII grid" in printed and "map_t900.png" in printed


def test_quiet_prints_the_table_only(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["run", "paper-60", "--out", str(out), "--quiet"]) == 0
    captured = capsys.readouterr()
    assert "scenario paper-60" in captured.out and captured.out.rstrip().endswith(f"files to {out}")
    assert "GeoTIFF" not in captured.out and captured.err == ""
