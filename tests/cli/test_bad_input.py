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


def test_memory_lower_bounds_refuse_only_beyond_the_memory_given() -> None:
    from firedevs.cli._memory import MIN_BYTES_PER_CELL, check_memory
    from firedevs.errors import InvalidInputError
    from firedevs.forest.scenario import BUILTIN_SCENARIOS, Form

    import dataclasses

    with_maps = BUILTIN_SCENARIOS["paper-60"]  # 3,600 cells, 3 report times
    for scenario, maps in ((dataclasses.replace(with_maps, report_times_s=()), 0), (with_maps, 3)):
        for form in Form:
            needed = int(scenario.cells * (MIN_BYTES_PER_CELL[form] + maps))  # a byte per cell per map
            check_memory(scenario, form, needed)  # exactly enough
            check_memory(scenario, form, None)  # unknown: nothing to check
            with pytest.raises(InvalidInputError, match=rf"3,600 cells in the {form.value} form.* need at least"):
                check_memory(scenario, form, needed - 1)
    # An ensemble's runs keep no report-time maps: they do not count (they refused a grid the runs fit).
    bare = int(with_maps.cells * MIN_BYTES_PER_CELL[Form.ATOMIC])
    check_memory(with_maps, Form.ATOMIC, bare, report_maps=False)
    with pytest.raises(InvalidInputError):
        check_memory(with_maps, Form.ATOMIC, bare)


def test_a_grid_beyond_this_machines_memory_is_refused_before_building(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Was a model build that the kernel's out-of-memory killer ended part-way (no message, no exit status 2).
    from firedevs.cli._memory import MIN_BYTES_PER_CELL, available_memory_bytes
    from firedevs.forest.scenario import BUILTIN_SCENARIOS, Form, scenario_to_toml

    available = available_memory_bytes()
    if available is None:
        pytest.skip("this system says nothing of its available memory (no /proc/meminfo)")
    side = int((available / MIN_BYTES_PER_CELL[Form.COUPLED]) ** 0.5) + 2
    path = tmp_path / "huge.toml"
    path.write_text(scenario_to_toml(BUILTIN_SCENARIOS["paper-60"]).replace("rows = 60", f"rows = {side}")
                    .replace("cols = 60", f"cols = {side}"))  # fmt: skip
    assert main(["run", str(path), "--form", "coupled", "--quiet", "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert "cells in the coupled form and 3 report-time maps (393 B/cell) need at least" in error
    assert "of memory available; use a smaller grid or the atomic form or fewer report times" in error
    assert not (tmp_path / "out").exists()


def test_bench_refuses_models_beyond_memory_before_building(capsys: pytest.CaptureFixture[str]) -> None:
    # Were a hang building 10^16 DEVStone atomics, and a traceback from benchmarks/front.py's own check.
    assert main(["bench", "devstone", "--model", "HO", "--width", "100000000", "--depth", "100000000"]) == 2
    error = capsys.readouterr().err
    assert "DEVStone HO 100000000x100000000: 9,999,999,800,000,002 atomic models (120 B each) need at least" in error
    assert "building" not in error  # refused before the build began
    assert main(["bench", "front", "--cells", "100000000000"]) == 2
    error = capsys.readouterr().err
    assert "--cells: each must be at most 2,147,483,647, got 100,000,000,000" in error and "Traceback" not in error


@pytest.mark.parametrize("value", ["none", "farsite-nelson-2000"])
def test_dead_moisture_without_a_farsite_project_is_refused(
    value: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # It was read and ignored: a run of paper-60 with --dead-moisture none went on at exit 0.
    assert main(["run", "paper-60", "--dead-moisture", value, "--out", str(tmp_path / "out")]) == 2
    assert "--dead-moisture: only with --farsite" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_cgroups_reclaimable_cache_counts_as_available(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """In a cgroup v2 container memory.current counts the page cache (rasters read, outputs written), which
    the kernel reclaims first: catches a check that refuses a run whose memory is only cache. The files
    are a cgroup's, written here (this machine has no memory limit of its own)."""
    from firedevs.cli import _memory

    monkeypatch.setattr(_memory, "_MEMINFO", tmp_path / "no-meminfo")
    cgroup = tmp_path / "cgroup"
    cgroup.mkdir()
    (cgroup / "memory.max").write_text("2147483648\n")
    (cgroup / "memory.current").write_text("2040109465\n")
    monkeypatch.setattr(_memory, "_CGROUP", cgroup)
    assert _memory.available_memory_bytes() == 2147483648 - 2040109465  # no memory.stat: all of it is used
    (cgroup / "memory.stat").write_text("anon 540109465\nfile 1500000000\ninactive_file 1400000000\n")
    assert _memory.available_memory_bytes() == 2147483648 - (2040109465 - 1400000000)
