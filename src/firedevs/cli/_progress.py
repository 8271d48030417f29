"""A progress bar for long runs, on a terminal only.

`ProgressBar` is called by the simulation loop as ``progress(sim_time_s, cells_burned)``, as often as it
likes: it draws nothing during the first `DELAY_S` seconds (short runs stay silent), then redraws one line
at most every `REDRAW_S` seconds, and nothing at all when disabled (``--quiet``, or the stream is not a
terminal: a log file or a pipe gets no carriage returns); `due()` says whether a call would draw, for a
loop whose figures cost something to gather.  The bar shows the simulated time against
`until_s` when the scenario has one, else the share of the grid's cells burned (a fire that stops before
burning them all ends short of the end of the bar).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from types import TracebackType
from typing import TextIO

from firedevs.errors import InvalidInputError

#: Runs shorter than this (seconds of wall time) show no bar.
DELAY_S = 2.0
#: The bar is redrawn at most this often (seconds of wall time).
REDRAW_S = 0.1
_BAR_WIDTH = 30


class ProgressBar:
    """``progress(sim_time_s, cells_burned)``: one line on `stream`, rewritten in place; `close` (or the
    end of a ``with`` block) clears it."""

    def __init__(
        self,
        *,
        total_cells: int,
        until_s: float | None,
        stream: TextIO,
        enabled: bool,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if total_cells <= 0:
            raise InvalidInputError(f"progress bar: total_cells must be > 0, got {total_cells}")
        self.total_cells = total_cells
        self.until_s = until_s
        self.stream = stream
        self.enabled = enabled
        self._clock = clock
        self._started = clock()
        self._last_drawn: float | None = None
        self._width = 0

    def due(self) -> bool:
        """Whether a call now would draw: a loop whose figures cost something to gather (a count over the
        grid) can ask first."""
        if not self.enabled:
            return False
        now = self._clock()
        return now - self._started >= DELAY_S and (self._last_drawn is None or now - self._last_drawn >= REDRAW_S)

    def __call__(self, sim_time_s: float, cells_burned: int) -> None:
        if not self.due():
            return
        now = self._clock()
        self._last_drawn = now
        line = self.line(sim_time_s, cells_burned, now - self._started)
        # Pad over what a longer previous line left behind.
        self.stream.write("\r" + line.ljust(self._width))
        self.stream.flush()
        self._width = len(line)

    def line(self, sim_time_s: float, cells_burned: int, wall_s: float) -> str:
        """The text of the bar for these figures."""
        if self.until_s is not None:
            fraction, what = sim_time_s / self.until_s, f"t = {sim_time_s:.0f} of {self.until_s:.0f} s"
        else:
            fraction, what = cells_burned / self.total_cells, f"t = {sim_time_s:.0f} s"
        fraction = min(max(fraction, 0.0), 1.0)
        filled = round(fraction * _BAR_WIDTH)
        bar = "#" * filled + "." * (_BAR_WIDTH - filled)
        return (f"[{bar}] {100 * fraction:3.0f} %  {what}, {cells_burned:,} of {self.total_cells:,} cells burned, "
                f"{wall_s:.1f} s")  # fmt: skip

    def close(self) -> None:
        """Clear the bar's line, if one was drawn."""
        if self._last_drawn is not None:
            self.stream.write("\r" + " " * self._width + "\r")
            self.stream.flush()
            self._last_drawn = None

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None
    ) -> None:
        self.close()


def progress_bar(total_cells: int, until_s: float | None, *, quiet: bool, stream: TextIO | None = None) -> ProgressBar:
    """The bar of `firedevs run`: on stderr, enabled unless `quiet` or stderr is not a terminal."""
    stream = sys.stderr if stream is None else stream
    return ProgressBar(total_cells=total_cells, until_s=until_s, stream=stream, enabled=not quiet and stream.isatty())
