"""The result of one fire simulation, whichever form ran it: arrival times, maps and measurements."""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from firedevs import units
from firedevs.errors import InvalidInputError
from firedevs.forest.scenario import Form, Scenario


class CellPhase(enum.IntEnum):
    """What a map shows of a cell; the Burning phase split into the spec's five colours (section 5.1)."""

    UNBURNED = 0
    NONFLAMMABLE = 1
    BURNING_FRONT = 2  # yellow: the flaming front
    BURNING_2 = 3  # pink
    BURNING_3 = 4  # orange
    BURNING_4 = 5  # red
    BURNING_5 = 6  # light grey: the last messages, the backing fire
    ASH = 7


# Sub-phase by the number of ignition messages the cell has sent (of 8): 0-1, 2-3, 4-5, 6, 7.
_BURNING_BY_MESSAGES = (
    CellPhase.BURNING_FRONT, CellPhase.BURNING_FRONT, CellPhase.BURNING_2, CellPhase.BURNING_2,
    CellPhase.BURNING_3, CellPhase.BURNING_3, CellPhase.BURNING_4,
)  # fmt: skip


def burning_phase(messages_sent: int) -> CellPhase:
    """The map phase of a burning cell that has sent `messages_sent` of its ignition messages."""
    if messages_sent < 0:
        raise InvalidInputError(f"messages_sent: must be >= 0, got {messages_sent}")
    if messages_sent < len(_BURNING_BY_MESSAGES):
        return _BURNING_BY_MESSAGES[messages_sent]
    return CellPhase.BURNING_5


@dataclass(frozen=True)
class FireResult:
    """One run: `arrival_time_s` (rows, cols) float64, NaN where never ignited; a `CellPhase` map (uint8)
    per report time; the time of the last event; and times (s) and memory measured around the run."""

    scenario: Scenario
    form: Form
    arrival_time_s: np.ndarray
    snapshots: Mapping[float, np.ndarray]
    end_time_s: float
    ignited_cells: int
    wall_s: float
    simulate_s: float
    build_s: float
    peak_rss_mib: float
    model_bytes: int | None
    compile_s: float = 0.0  # numba's one-off compilation (or loading from its disk cache), not in wall_s

    def __post_init__(self) -> None:
        shape = (self.scenario.grid.rows, self.scenario.grid.cols)
        if self.arrival_time_s.shape != shape or self.arrival_time_s.dtype != np.float64:
            raise InvalidInputError(f"arrival_time_s: must be a float64 array of shape {shape}, "
                                    f"got {self.arrival_time_s.dtype} {self.arrival_time_s.shape}")  # fmt: skip
        for time, phases in self.snapshots.items():
            if phases.shape != shape or phases.dtype != np.uint8:
                raise InvalidInputError(f"snapshots[{time:g}]: must be a uint8 array of shape {shape}, "
                                        f"got {phases.dtype} {phases.shape}")  # fmt: skip

    def _cells_to_ha(self, cells: int | np.ndarray) -> float | np.ndarray:
        # Dividing last keeps round areas round: 3600 cells of 1 m^2 are 0.36 ha, not 0.36000000000000004.
        return cells * self.scenario.grid.cell_size_m**2 / units.M2_PER_HA

    def burned_ha_at(self, time_s: float) -> float:
        """Area (ha) of the cells ignited at or before `time_s`."""
        # NaN (never ignited) compares false, so it is not counted.
        return float(self._cells_to_ha(int(np.count_nonzero(self.arrival_time_s <= time_s))))

    def burned_area_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Times (s) and burned areas (ha) after them: one per distinct arrival time and per report time,
        sorted by time.  Arrays, so that large grids need no Python object per row."""
        arrivals = self.arrival_time_s[~np.isnan(self.arrival_time_s)]
        times, counts = np.unique(arrivals, return_counts=True)
        burned_cells = np.cumsum(counts)
        report = np.asarray(self.scenario.report_times_s, dtype=np.float64)
        # Cells burned at each report time: those with arrivals <= it, i.e. up to its right insertion point.
        at_report = np.searchsorted(times, report, side="right")
        report_cells = np.concatenate(([0], burned_cells))[at_report]
        all_times = np.concatenate((times, report))
        all_cells = np.concatenate((burned_cells, report_cells))
        order = np.argsort(all_times, kind="stable")
        all_times, all_cells = all_times[order], all_cells[order]
        keep = np.concatenate((all_times[1:] != all_times[:-1], [True])) if all_times.size else np.zeros(0, bool)
        return all_times[keep], self._cells_to_ha(all_cells[keep])

    def burned_area_series(self) -> list[tuple[float, float]]:
        """(time_s, burned_ha) pairs: one per distinct arrival time and per report time, sorted by time."""
        times, areas = self.burned_area_arrays()
        return list(zip(times.tolist(), areas.tolist(), strict=True))

    @property
    def bytes_per_cell(self) -> float | None:
        """Measured memory of the model divided by its number of cells; None if not measured."""
        return None if self.model_bytes is None else self.model_bytes / self.scenario.cells
