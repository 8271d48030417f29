"""Output directories that cannot be written are refused before anything runs (`check_output_dir`), so a
long simulation is not lost to a bad `--out`."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from firedevs.cli import main
from firedevs.forest.outputs import OutputError, check_output_dir, write_directory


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


def test_the_working_directory_is_refused_even_when_it_is_a_previous_output(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Was a run whose replacement failed with EBUSY after the simulation, leaving a '..xxxx.old' directory
    # inside the previous output.
    previous = tmp_path / "previous"
    previous.mkdir()
    (previous / "summary.json").write_text("{}")
    monkeypatch.chdir(previous)
    for given in (".", "..", str(tmp_path)):
        with pytest.raises(OutputError, match="is the working directory or holds it"):
            check_output_dir(Path(given))
    assert sorted(path.name for path in previous.iterdir()) == ["summary.json"]


def test_a_path_through_dot_dot_replaces_the_directory_it_names(tmp_path: Path) -> None:
    # x/old/sub/.. is x/old: its staging sibling must be made in x, not inside x/old/sub (whence it could
    # not be renamed once x/old had been set aside).
    old = tmp_path / "x" / "old"
    old.mkdir(parents=True)
    (old / "summary.json").write_text("{}")
    (old / "sub").mkdir()

    def write_all(staging: Path) -> list[str]:
        (staging / "summary.json").write_text('{"new": true}')
        return ["summary.json"]

    write_directory(old / "sub" / "..", write_all)
    assert sorted(path.name for path in (tmp_path / "x").iterdir()) == ["old"]
    assert sorted(path.name for path in old.iterdir()) == ["summary.json"]
    assert (old / "summary.json").read_text() == '{"new": true}'


@pytest.mark.parametrize("given", ["loop", "loop/out", "broken", "broken/out"])
def test_a_symbolic_link_leading_nowhere_is_refused(tmp_path: Path, given: str) -> None:
    # Was found only once the run was over, when the staging directory could not be renamed or made.
    (tmp_path / "loop").symlink_to(tmp_path / "loop")
    (tmp_path / "broken").symlink_to(tmp_path / "missing" / "target")
    with pytest.raises(OutputError, match="is a symbolic link that leads nowhere"):
        check_output_dir(tmp_path / given)


def test_a_path_the_system_refuses_is_exit_2_without_a_traceback(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Were OSError tracebacks (ENAMETOOLONG) from the first look at the path.
    too_long = str(tmp_path / ("a" * 5000))
    for command in (["scenario", "show", too_long], ["run", "paper-60", "--quiet", "--out", too_long],
                    ["view", too_long]):  # fmt: skip
        assert main(command) == 2
        error = capsys.readouterr().err
        assert error.startswith("firedevs: error: ") and "File name too long" in error and "Traceback" not in error


def test_a_link_followed_by_dot_dot_is_resolved_as_the_system_does(tmp_path: Path, monkeypatch) -> None:
    """``link/../out`` is ``out`` beside the link's target, for ``cd`` and ``mkdir`` alike. Catches a
    check made on the system's path and a write made on the text's (``os.path.abspath`` drops
    ``link/..``): it replaced the working directory's ``out`` and deleted a user's file in it."""
    (tmp_path / "a" / "b").mkdir(parents=True)
    work = tmp_path / "work"
    (work / "out").mkdir(parents=True)
    (work / "out" / "userdata.txt").write_text("precious")
    (work / "link").symlink_to(tmp_path / "a" / "b")
    monkeypatch.chdir(work)

    def write_all(staging: Path) -> list[str]:
        (staging / "summary.json").write_text("{}")
        return ["summary.json"]

    write_directory(Path("link/../out"), write_all)
    assert (work / "out" / "userdata.txt").read_text() == "precious"
    assert (tmp_path / "a" / "out" / "summary.json").is_file()
    assert sorted(path.name for path in (tmp_path / "a").iterdir()) == ["b", "out"]  # no staging left
