"""The atomic form: the ForestCellSpace atomic model of spec section 4.3.3, the closure under
coupling of the cell space specialised to forest cells.

Cells are state variables in compact arrays and ignitions pass directly from cell to cell, not
as messages. Its inputs are ignition orders and rates tables (X = {ignite, inParam}); it has no
output (Y is empty), so its internal events are invisible outside it and it implements the
kernel's ``internal_run``: given the time of the next event elsewhere, it runs every one of its
own events before it in one compiled call (``_front.run_events``). The next event is the top of a
heap over the burning cells (``_front``), not found by scanning every cell as the spec's delta_int
does. Each cell spreads at the rates of its own site class (``rates.py``) under the weather in
force; a weather change (inParam) recomputes every burning cell's departures from its own class.
"""

from __future__ import annotations

import enum
import math

import numpy as np

from firedevs.devs import Atomic, Coupled, InPort, Inputs, time_until
from firedevs.forest import _front, rates
from firedevs.forest.components import GISInterface, Igniter, IgnitionOrder, RatesTable, RothermelModel
from firedevs.forest.rates import LandscapeRates
from firedevs.forest.scenario import Scenario


class TimePrecision(enum.Enum):
    """How arrival times are stored per cell: float64 (9 bytes per cell of state) or float32 (5)."""

    FLOAT64 = "float64"
    FLOAT32 = "float32"


class CellSpaceState:
    """The state of the ForestCellSpace atomic: per-cell arrays, the rates tables and the front's heap."""

    __slots__ = (
        "rows", "cols", "landscape_rates", "weather_index", "delays", "rates", "arrival", "phase", "classes",
        "aux_val", "aux_done", "h_key", "h_tref", "h_cell", "h_aux", "counters", "clock", "result",
    )  # fmt: skip

    def __init__(self, scenario: Scenario, landscape_rates: LandscapeRates, precision: TimePrecision) -> None:
        rows, cols = scenario.grid.rows, scenario.grid.cols
        self.rows, self.cols = rows, cols
        self.landscape_rates = landscape_rates
        self.classes = landscape_rates.classes
        count = max(landscape_rates.class_count, 1)
        self.weather_index = -1
        self.rates = np.zeros((count, 8))  # no spread until the Rothermel model's first table comes
        self.delays = np.full((count, 8), np.inf)
        self.arrival = np.full(rows * cols, np.nan, dtype=np.dtype(precision.value))
        self.phase = np.zeros(rows * cols, dtype=np.uint8)
        self.phase[landscape_rates.nonflammable()] = _front.NONFLAMMABLE
        self.counters = np.zeros(3, dtype=np.int64)
        self.result = np.zeros(2)
        self.clock = 0.0
        self.aux_val = np.zeros((0, 8))
        self.aux_done = np.zeros(0, dtype=np.uint8)
        # The heap holds the burning cells, which grow with the fire's perimeter, not its area.
        capacity = 2 * (rows + cols) + 16
        self.h_key = np.full(capacity, np.inf)
        self.h_tref = np.zeros(capacity)
        self.h_cell = np.zeros(capacity, dtype=np.int64)
        self.h_aux = np.zeros(capacity, dtype=np.int64)

    @property
    def size(self) -> int:
        return int(self.counters[_front.SIZE])

    def make_room(self) -> None:
        """Double the heap's capacity, one array at a time, so that one old copy is alive at once."""
        capacity = 2 * self.h_key.shape[0]
        for name in ("h_key", "h_tref", "h_cell", "h_aux"):
            old = getattr(self, name)
            new = np.full(capacity, np.inf) if name == "h_key" else np.zeros(capacity, dtype=old.dtype)
            new[: old.shape[0]] = old
            setattr(self, name, new)
            del old

    @property
    def next_event_s(self) -> float:
        return float(self.h_key[0]) if self.size else math.inf

    def _tables(self) -> tuple[np.ndarray, ...]:
        return (self.rows, self.cols, self.arrival, self.phase, self.classes, self.delays, self.rates,
                self.aux_val, self.aux_done, self.h_key, self.h_tref, self.h_cell, self.h_aux, self.counters)  # fmt: skip

    def ignite(self, cell: int, time_s: float) -> None:
        if self.size + 1 > self.h_key.shape[0]:
            self.make_room()
        _front.ignite(cell, time_s, *self._tables())

    def run(self, t_limit: float, at_least_one: bool) -> tuple[int, float]:
        """Run the front's events before ``t_limit``; (events run, time of the last one)."""
        sent, last = 0, -math.inf
        while True:
            status = _front.run_events(t_limit, at_least_one and sent == 0, *self._tables(), self.result)
            if self.result[0]:
                sent += int(self.result[0])
                last = float(self.result[1])
            if status == _front.DONE:
                return sent, last
            self.make_room()

    def change_weather(self, time_s: float, weather_index: int) -> None:
        """The weather entry ``weather_index`` comes into force at ``time_s`` (spec eq. 5)."""
        tables = self.landscape_rates
        rates = tables.rates_mps[weather_index] if tables.class_count else self.rates
        delays = tables.delays_s(weather_index) if tables.class_count else self.delays
        size = self.size
        aux_val, aux_done = np.empty((size, 8)), np.zeros(size, dtype=np.uint8)
        _front.change_rates(time_s, tables.distances_m, self.delays, self.rates, self.aux_val, self.aux_done,
                            delays, rates, aux_val, aux_done, self.rows, self.cols, self.phase, self.classes,
                            self.h_key, self.h_tref, self.h_cell, self.h_aux, size)  # fmt: skip
        self.rates, self.delays, self.aux_val, self.aux_done = rates, delays, aux_val, aux_done
        self.weather_index = weather_index

    def messages_sent(self, time_s: float) -> tuple[np.ndarray, np.ndarray, float]:
        """(cells, messages sent by ``time_s``) of the burning cells, a message to outside the grid
        counting as sent, and the time the last of these messages left (-inf if none)."""
        size = self.size
        cells, sent = np.empty(size, dtype=np.int64), np.empty(size, dtype=np.int64)
        latest = _front.messages_sent(time_s, self.rows, self.cols, self.classes, self.delays, self.rates,
                                      self.aux_val, self.aux_done, self.h_tref, self.h_cell, self.h_aux, size,
                                      cells, sent)  # fmt: skip
        return cells, sent, float(latest)

    def end_time_s(self, time_s: float) -> float:
        """Time of the model's last transition when the simulation has reached ``time_s``: its last
        event, or a later message the front skipped (one toward a burning neighbour)."""
        return max(self.clock, self.messages_sent(time_s)[2])

    @property
    def largest_front(self) -> int:
        """The largest number of burning cells the heap has held."""
        return int(self.counters[_front.LARGEST])

    def model_nbytes(self) -> int:
        """Bytes held by the state's own arrays (per-cell arrays, heap, tables of the weather in
        force); the class index, the landscape's layer, is not counted."""
        own = [getattr(self, name) for name in self.__slots__ if name not in ("classes", "landscape_rates")]
        return sum(value.nbytes for value in own if isinstance(value, np.ndarray))


class ForestCellSpaceAtomic(Atomic):
    """The spec's ForestCellSpace atomic model (X = {ignite, inParam}, Y empty)."""

    __slots__ = ("cols",)
    ignite = InPort(IgnitionOrder)
    in_param = InPort(RatesTable, name="inParam")

    def __init__(self, scenario: Scenario, landscape_rates: LandscapeRates,
                 precision: TimePrecision = TimePrecision.FLOAT64, name: str = "forest_cell_space") -> None:  # fmt: skip
        super().__init__(name, CellSpaceState(scenario, landscape_rates, precision))
        self.cols = scenario.grid.cols

    def ta(self, s: CellSpaceState) -> float:
        return time_until(s.clock, s.next_event_s)

    def delta_int(self, s: CellSpaceState) -> CellSpaceState:
        _, last = s.run(-math.inf, at_least_one=True)
        s.clock = last
        return s

    def internal_run(self, s: CellSpaceState, t: float, t_limit: float) -> tuple[CellSpaceState, float, int]:
        """Every internal event before ``t_limit``, starting with the one due at ``t``."""
        events, last = s.run(t_limit, at_least_one=True)
        # The simulator's clock and the cells' own event times may differ in the last bit:
        # report a time inside [t, t_limit) so that its bookkeeping stays consistent.
        last = min(max(last, t), math.nextafter(t_limit, -math.inf))
        s.clock = last
        return s, last, events

    def delta_ext(self, s: CellSpaceState, e: float, x: Inputs) -> CellSpaceState:
        # Both inputs carry the exact time they were sent; clock + e may be off in the last bit.
        s.clock += e
        for table in x.get(ForestCellSpaceAtomic.in_param, ()):
            s.change_weather(table.time_s, table.weather_index)
            s.clock = table.time_s
        for order in x.get(ForestCellSpaceAtomic.ignite, ()):
            for cell in sorted(order.cells):
                s.ignite(cell, order.time_s)
            s.clock = order.time_s
        return s


def build_atomic_model(
    scenario: Scenario, precision: TimePrecision = TimePrecision.FLOAT64
) -> tuple[Coupled, ForestCellSpaceAtomic]:
    """The whole fire model in its atomic form: igniter, GIS, Rothermel and the cell space atomic."""
    top = Coupled("wildfire")
    igniter = top.add_component(Igniter(scenario))
    gis = top.add_component(GISInterface(scenario))
    landscape_rates = rates.landscape_rates(scenario)
    rothermel = top.add_component(RothermelModel(landscape_rates))
    space = ForestCellSpaceAtomic(scenario, landscape_rates, precision)
    top.add_component(space)
    top.connect(igniter, Igniter.ignite, space, ForestCellSpaceAtomic.ignite)
    top.connect(gis, GISInterface.weather, rothermel, RothermelModel.weather)
    top.connect(rothermel, RothermelModel.rates, space, ForestCellSpaceAtomic.in_param)
    return top, space
