"""The progress bar: silent for short runs, off when not a terminal or quiet, throttled, cleared at the end.

The clock is a counter the test advances, so no test depends on how fast the machine is."""

from __future__ import annotations

import io

import pytest

from firedevs.cli._progress import DELAY_S, REDRAW_S, ProgressBar, progress_bar
from firedevs.errors import InvalidInputError


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


class Terminal(io.StringIO):
    """A stream that says it is a terminal (what progress_bar looks at), keeping what is written."""

    def isatty(self) -> bool:
        return True


def _bar(clock: Clock, stream: io.StringIO, until_s: float | None = None, enabled: bool = True) -> ProgressBar:
    return ProgressBar(total_cells=400, until_s=until_s, stream=stream, enabled=enabled, clock=clock)


def test_short_runs_show_nothing() -> None:
    clock, stream = Clock(), Terminal()
    bar = _bar(clock, stream)
    clock.now += DELAY_S * 0.99
    bar(10.0, 5)
    bar.close()
    assert stream.getvalue() == ""


def test_long_runs_draw_and_clear_one_line() -> None:
    clock, stream = Clock(), Terminal()
    with _bar(clock, stream) as bar:
        clock.now += DELAY_S
        bar(10.0, 100)
        drawn = stream.getvalue()
        assert drawn.startswith("\r[") and "25 %" in drawn and "100 of 400 cells burned" in drawn
        assert "\n" not in drawn  # rewritten in place
    assert stream.getvalue().endswith("\r" + " " * (len(drawn) - 1) + "\r")  # cleared on leaving


def test_redraws_are_throttled() -> None:
    clock, stream = Clock(), Terminal()
    bar = _bar(clock, stream)
    assert not bar.due()
    clock.now += DELAY_S
    assert bar.due()
    bar(1.0, 10)
    clock.now += REDRAW_S / 2
    assert not bar.due()
    bar(2.0, 20)  # too soon: skipped
    assert stream.getvalue().count("\r") == 1
    clock.now += REDRAW_S
    assert bar.due()
    bar(3.0, 30)
    assert stream.getvalue().count("\r") == 2


def test_bar_by_time_when_the_run_has_an_end() -> None:
    bar = _bar(Clock(), Terminal(), until_s=600.0)
    line = bar.line(150.0, 7, 3.0)
    assert line.startswith("[" + "#" * 8 + "." * 22 + "]") and "25 %" in line and "t = 150 of 600 s" in line
    assert bar.line(900.0, 7, 3.0).startswith("[" + "#" * 30 + "]")  # never past the end


def test_disabled_bar_writes_nothing() -> None:
    clock, stream = Clock(), Terminal()
    bar = _bar(clock, stream, enabled=False)
    clock.now += 10 * DELAY_S
    assert not bar.due()
    bar(1.0, 10)
    bar.close()
    assert stream.getvalue() == ""


@pytest.mark.parametrize(("stream", "quiet", "enabled"), [(Terminal(), False, True), (Terminal(), True, False),
                                                           (io.StringIO(), False, False)])  # fmt: skip
def test_progress_bar_is_on_only_on_a_terminal_without_quiet(stream: io.StringIO, quiet: bool, enabled: bool) -> None:
    assert progress_bar(10, None, quiet=quiet, stream=stream).enabled is enabled


def test_empty_grid_is_refused() -> None:
    with pytest.raises(InvalidInputError, match="total_cells"):
        ProgressBar(total_cells=0, until_s=None, stream=Terminal(), enabled=True)
