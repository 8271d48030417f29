"""The atomic form: the ForestCellSpace atomic model of spec section 4.3.3, the closure under
coupling of the cell space specialised to forest cells.

Cells are state variables in compact arrays and ignitions pass directly from cell to cell, not
as messages. Its inputs are ignition orders and rates tables (X = {ignite, inParam}); it has no
output (Y is empty), so its internal events are invisible outside it and it implements the
kernel's ``internal_run``: given the time of the next event elsewhere, it runs every one of its
own events before it in one compiled call (``_front.FRONTS[K].run_events``, K the moves of the
scenario's neighbourhood: 8, 16 or 24). The next event is the top of a heap over the burning cells
(``_front``), not found by scanning every cell as the spec's delta_int does. Each cell spreads at
the rates of its own site class (``rates.py``) under the weather in force; a weather change
(inParam) recomputes every burning cell's departures from its own class.
"""

from __future__ import annotations

import enum
import math

import numpy as np

from firedevs.devs import Atomic, Coupled, InPort, Inputs, step_toward
from firedevs.errors import InvalidInputError
from firedevs.forest import _front, rates
from firedevs.forest.components import GISInterface, Igniter, IgnitionOrder, RatesTable, RothermelModel
from firedevs.forest.rates import LandscapeRates
from firedevs.forest.scenario import Scenario


class TimePrecision(enum.Enum):
    """How each cell's slot (its arrival time, ``_front``) is stored: float64 (8 bytes per cell of
    state) or float32 (4)."""

    FLOAT64 = "float64"
    FLOAT32 = "float32"


class CellSpaceState:
    """The state of the ForestCellSpace atomic: per-cell arrays, the rates tables of the weather in
    force and the front (a heap and a list of smouldering cells, see ``_front``)."""

    __slots__ = (
        "rows", "cols", "n_moves", "front", "landscape_rates", "slots", "classes",
        "tables", "heap", "smoulder", "counters", "marks", "clock",
    )  # fmt: skip

    def __init__(self, scenario: Scenario, landscape_rates: LandscapeRates, precision: TimePrecision) -> None:
        rows, cols = scenario.grid.rows, scenario.grid.cols
        if rows * cols > _front.MAX_CELLS or landscape_rates.class_count > _front.MAX_CLASSES:
            raise InvalidInputError(f"the atomic form holds at most {_front.MAX_CELLS:,} cells and "
                                    f"{_front.MAX_CLASSES:,} site classes, got {rows * cols:,} and "
                                    f"{landscape_rates.class_count:,}")  # fmt: skip
        self.rows, self.cols = rows, cols
        self.n_moves = int(landscape_rates.neighbourhood)
        self.front = _front.FRONTS[self.n_moves]
        self.landscape_rates = landscape_rates
        self.classes = landscape_rates.classes
        count = max(landscape_rates.class_count, 1)
        moves = self.n_moves
        # (the K move distances, rates, distances kept at the last change, their done bits, the time
        # of that change): no spread until the Rothermel model's first table comes.
        self.tables = (landscape_rates.distances_m, np.zeros((count, moves)), np.zeros((0, moves)),
                       np.zeros(0, _done_bits(moves)), 0.0)  # fmt: skip
        # Per cell: its arrival time once ignited; while unburned, minus the earliest message known to
        # be on its way to it (``_front._claim``), or NaN; -inf if nonflammable.
        self.slots = np.full(rows * cols, np.nan, dtype=np.dtype(precision.value))
        landscape_rates.mark_nonflammable(self.slots, _front.NONFLAMMABLE)
        self.counters = np.zeros(_front.COUNTERS, dtype=np.int64)
        self.marks = np.full(_front.MARKS, -math.inf)
        self.clock = 0.0
        # The front grows with the fire's perimeter, not its area: start small and grow on demand.
        self.heap = _entries(_INITIAL_ENTRIES * moves)
        self.smoulder = _entries(_INITIAL_ENTRIES * moves)

    @property
    def arrival(self) -> np.ndarray:
        """Arrival times (s) per cell, NaN where never ignited: a new array, in the precision of the state."""
        arrival = np.empty_like(self.slots)
        _front.arrival_times(self.slots, arrival)
        return arrival

    def phases(self, time_s: float, unburned: int, nonflammable: int, ignited: int) -> tuple[np.ndarray, ...]:
        """(phases, burning cells, messages each has sent) once settled at ``time_s`` (a time the
        simulation has reached): a new uint8 array holding, per cell, ``unburned``, ``nonflammable`` or
        ``ignited`` (burning or Ash), and the burning cells and their messages as in ``messages_sent``,
        for the caller to write the burning cells' own phases over ``ignited``."""
        cells, sent, _ = self.messages_sent(time_s)
        phases = np.empty(self.slots.shape, dtype=np.uint8)
        _front.settled_phases(self.slots, phases, unburned, nonflammable, ignited)
        return phases, cells, sent

    @property
    def ignited_count(self) -> int:
        """Cells ignited so far."""
        return int(self.counters[_front.IGNITED])

    @property
    def size(self) -> int:
        """Burning cells with a useful message left (heap entries)."""
        return int(self.counters[_front.SIZE])

    @property
    def burning(self) -> int:
        """Burning cells: on the heap or smouldering."""
        return int(self.counters[_front.SIZE] + self.counters[_front.SMOULDERING])

    def make_room(self, time_s: float) -> None:
        """Settle the smouldering cells up to ``time_s`` (a time the run has reached), then grow the
        heap if it has no room for an event, and the list while it is too full (``_front.list_too_full``:
        a settled list must have 1/8 of its capacity free while short, 1/5 once long; the front settles it
        itself when it is full)."""
        self.settle(time_s)
        room = self.n_moves  # as run_events checks: an event adds at most K entries, and its own cell
        while self.counters[_front.SIZE] + room > self.heap[0].shape[0]:
            self._grow("heap", _GROWTH * self.heap[0].shape[0])
        while _front.list_too_full(self.counters[_front.SMOULDERING], room, self.smoulder[0].shape[0]):
            self._grow("smoulder", _GROWTH * self.smoulder[0].shape[0])

    def _grow(self, which: str, capacity: float) -> None:
        """Resize the arrays of ``which`` (``heap`` or ``smoulder``) to ``capacity`` entries in place, one
        at a time: ``ndarray.resize`` is C's realloc, which extends a block where the memory after it is
        free and otherwise moves it, so that the model never holds an old and a new copy of the entries
        (copying them into new arrays did: at 60 x 60 the peak was the last growth, 1.6 KB above the end).
        No view of these arrays is ever made (``refcheck=False`` would leave one pointing at freed memory)."""
        for array in getattr(self, which):
            array.resize(math.ceil(capacity), refcheck=False)

    def settle(self, time_s: float) -> None:
        _front.settle(time_s, self.smoulder, self.counters, self.marks)

    @property
    def next_event_s(self) -> float:
        return float(self.heap[0][0]) if self.size else math.inf

    def ignite(self, cell: int, time_s: float) -> None:
        if not time_s >= 0.0:  # an entry's ref holds a time >= 0 or a kept row (_front._kept_row)
            raise InvalidInputError(f"ignition time: the atomic form's times start at 0 s, got {time_s!r}")
        if not 0 <= cell < self.rows * self.cols:  # the compiled front does not check its indices
            raise InvalidInputError(f"ignition cell: must be a row-major index in [0, {self.rows * self.cols}), "
                                    f"got {cell!r}")  # fmt: skip
        if self.size + 1 > self.heap[0].shape[0] or self.counters[_front.SMOULDERING] + 1 > self.smoulder[0].shape[0]:
            self.make_room(-math.inf)
        self.front.ignite_cell(cell, time_s, self.rows, self.cols, self.slots, self.classes,
                               self.tables, self.heap, self.smoulder, self.counters)  # fmt: skip

    def run(self, t_limit: float, at_least_one: bool) -> tuple[int, float]:
        """Run the front's events before ``t_limit``; (events run, time of the last one)."""
        sent, last = 0, -math.inf
        while True:
            status = self.front.run_events(
                t_limit, at_least_one and sent == 0, self.rows, self.cols, self.slots,
                self.classes, self.tables, self.heap, self.smoulder, self.counters, self.marks,
            )  # fmt: skip
            if self.counters[_front.EVENTS]:
                sent += int(self.counters[_front.EVENTS])
                last = float(self.marks[_front.LAST_EVENT])
            if status == _front.DONE:
                return sent, last
            self.make_room(last)

    def change_weather(self, time_s: float, rates_mps: np.ndarray) -> None:
        """The rates ``rates_mps`` (classes, K; m/s) of a weather entry, the inParam message's, come into
        force at ``time_s`` (spec eq. 5)."""
        self.settle(time_s)
        table = self.landscape_rates
        burning = self.burning
        rates = rates_mps if table.class_count else self.tables[1]
        moves = self.n_moves
        new_tables = (table.distances_m, rates, np.empty((burning, moves)), np.zeros(burning, _done_bits(moves)),
                      float(time_s))  # fmt: skip
        # Every burning cell is placed anew, on the heap or the list, in the same arrays.
        for which in ("heap", "smoulder"):
            if getattr(self, which)[0].shape[0] < burning:
                self._grow(which, burning)
        self.front.change_rates(time_s, table.distances_m, self.tables, new_tables, self.rows, self.cols, self.slots,
                                self.heap, self.smoulder, np.empty(burning, np.int64), self.counters,
                                self.marks)  # fmt: skip
        self.tables = new_tables

    def messages_sent(self, time_s: float) -> tuple[np.ndarray, np.ndarray, float]:
        """(cells, messages sent by ``time_s``) of the burning cells once settled at ``time_s`` (a time
        the simulation has reached), a message to outside the grid counting as sent, and the time
        the last of these messages left (-inf if none)."""
        self.settle(time_s)
        burning = self.burning
        cells, sent = np.empty(burning, dtype=np.int64), np.empty(burning, dtype=np.int64)
        latest = self.front.messages_sent(time_s, self.rows, self.cols, self.slots, self.tables, self.heap,
                                          self.smoulder, self.counters, cells, sent)  # fmt: skip
        return cells, sent, float(latest)

    def end_time_s(self, time_s: float) -> float:
        """Time of the model's last transition when the simulation has reached ``time_s``: its last
        event, or a later message the front did not run as an event (one toward a burning
        neighbour, or a smouldering cell's last)."""
        latest = self.messages_sent(time_s)[2]
        return max(self.clock, latest, float(self.marks[_front.ASH]))

    @property
    def largest_front(self) -> int:
        """The most burning cells (heap and smouldering) the front has held at once."""
        return int(self.counters[_front.LARGEST])

    def model_nbytes(self) -> int:
        """Bytes of the arrays the state owns: the cells' slots, the front (with the
        distances kept at a weather change). Not the class index (the landscape's layer as the
        model reads it) nor the rates, a view of the landscape's table, which the Rothermel model
        holds; the front divides each distance by its rate when it needs a departure."""
        arrays = [self.slots, *self.tables[2:4], *self.heap, *self.smoulder, self.counters, self.marks]
        return sum(array.nbytes for array in arrays if array.base is None)


def _done_bits(moves: int) -> type[np.unsignedinteger]:
    """The smallest unsigned integer with a bit per move (the done bits of a weather change)."""
    for dtype in (np.uint8, np.uint16, np.uint32):
        if moves <= 8 * np.dtype(dtype).itemsize:
            return dtype
    raise InvalidInputError(f"the atomic form's front holds at most 32 moves per cell, got {moves}")


#: Entries of the heap and of the list at first, per move, and the factor by which each grows when full:
#: 1.125 rather than 1.25 leaves less capacity unused (at 60 x 60, 0.2 KB) for twice the growths, each a
#: realloc of a few arrays (``_grow``), a cost no run shows.
_INITIAL_ENTRIES = 4
_GROWTH = 1.125


def _entries(capacity: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Arrays of front entries (``_front``): key or last departure, ref, cell and class. Only the first
    entries (the counters say how many) are ever read."""
    return np.empty(capacity), np.empty(capacity), np.empty(capacity, np.int64)


class ForestCellSpaceAtomic(Atomic):
    """The spec's ForestCellSpace atomic model (X = {ignite, inParam}, Y empty)."""

    __slots__ = ()
    ignite = InPort(IgnitionOrder)
    in_param = InPort(RatesTable, name="inParam")

    def __init__(self, scenario: Scenario, landscape_rates: LandscapeRates,
                 precision: TimePrecision = TimePrecision.FLOAT64, name: str = "forest_cell_space") -> None:  # fmt: skip
        super().__init__(name, CellSpaceState(scenario, landscape_rates, precision))

    # ``s.clock`` is the simulator's time of the model's last transition, which it adds ``ta`` to; the
    # front's events keep their exact times. ``step_toward`` lands the next one on its time even when
    # no float time advance from the clock reaches it (then a silent transition comes first): landed
    # one unit in the last place late, an event due at T would not have run by a report or an
    # ``until_s`` at T, while the map counts its message at T as sent (the coupled cells land theirs).
    def ta(self, s: CellSpaceState) -> float:
        return step_toward(s.clock, s.next_event_s)

    def delta_int(self, s: CellSpaceState) -> CellSpaceState:
        t = s.clock + self.ta(s)  # the simulator's very sum
        if t < s.next_event_s:
            s.clock = t  # the silent step toward the next event
            return s
        _, last = s.run(-math.inf, at_least_one=True)
        s.clock = last
        return s

    def internal_run(self, s: CellSpaceState, t: float, t_limit: float) -> tuple[CellSpaceState, float, int]:
        """Every internal event before ``t_limit``, starting with the one due at ``t`` (or the silent
        step toward the next event, if that is what is due at ``t``)."""
        if t < s.next_event_s:
            s.clock = t
            return s, t, 1
        events, last = s.run(t_limit, at_least_one=True)
        # The simulator's clock and the cells' own event times may differ in the last bit:
        # report a time inside [t, t_limit) so that its bookkeeping stays consistent.
        last = min(max(last, t), math.nextafter(t_limit, -math.inf))
        s.clock = last
        return s, last, events

    def delta_ext(self, s: CellSpaceState, e: float, x: Inputs) -> CellSpaceState:
        # Both inputs come at the exact time they carry (the igniter and the GIS land on their times,
        # ``components._Schedule``), which the front uses; clock + e may be off in the last bit.
        s.clock += e
        for table in x.get(ForestCellSpaceAtomic.in_param, ()):
            s.change_weather(table.time_s, table.rates_mps)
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
