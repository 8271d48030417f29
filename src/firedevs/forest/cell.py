"""The coupled form: one ForestCell atomic model per cell (spec section 4.3.1) in a ForestCellSpace
coupled model with neighbourhood couplings, beside the Igniter, GIS and Rothermel atomics.

A ForestCell has the spec's 11 input ports (InN ... InNW, InIgn, InPar, InRot) and 9 output ports
(OutN ... OutNW, OutPar). Once ignited it asks the Rothermel model for its spread, giving its own
site (fuel, slope, aspect) and the weather it knows (OutPar, answered on InRot), then sends its neighbours their ignition in time order, each message carrying the time
the fire reaches that neighbour's centre, and turns to Ash after its last message. A weather change
(InPar) makes a burning cell compute what is left of each distance and ask again (spec eq. 5).

Larger neighbourhoods (``[run] neighbourhood``) add one input and one output port per move, named
after the move's compass bearing (`firedevs.fire.move_name`, the names `firedevs rothermel` prints too):

- 16 (``KnightForestCell``): the spec's ports and the knight's moves, two cells along one axis and one
  along the other, named by the 16-point compass point nearest their bearing: NNE (2 north, 1 east;
  26.6 degrees), ENE (1 north, 2 east), ESE, SSE, SSW, WSW, WNW, NNW (InNNE ... InNNW, OutNNE ... OutNNW);
- 24 (``SquareForestCell``): those and the moves two cells away along the 8 compass rays, named by their
  ray and the number of cells: N2 (2 north), NE2 (2 north, 2 east), E2, SE2, S2, SW2, W2, NW2.

A move is coupled only when it is open (`spread.open_move_masks`): it lands inside the grid and its path
crosses no nonflammable cell (the move-path rule, the same in both forms). A closed move is a move to
outside the grid: no coupling, no message, and it counts as sent.

Per-cell memory is kept low (816 bytes per cell at 600 x 600, docs/performance.md): ports are declared
once per class, states of unburned and nonflammable cells are shared objects, the masks of open moves
shared ints, and the Rothermel answers travel on port arrays whose ports are ints; the kernel packs each
cell's couplings in one table that is also its route table (docs/kernel.md, "Memory").
"""

from __future__ import annotations

import dataclasses
import enum
import math
from typing import Any

import numpy as np

from firedevs.devs import INFINITY, Atomic, Coupled, InPort, Inputs, OutPort, Outputs, Port, step_toward
from firedevs.fire import COMPASS, NEIGHBOUR_OFFSETS, Neighbourhood, move_name, neighbour_offsets, opposite_directions
from firedevs.forest.components import GISInterface, Igniter, IgnitionOrder, RothermelModel, SpreadRequest
from firedevs.forest.rates import LandscapeRates, landscape_rates
from firedevs.forest.scenario import Scenario
from firedevs.forest.spread import (
    SiteClass,
    SpreadAnswer,
    WeatherChange,
    message_time,
    open_move_masks,
    remaining_distance,
)

#: The knight's moves' names (NNE, ENE, ..., NNW), clockwise from north as in `neighbour_offsets`.
_KNIGHT_NAMES = tuple(move_name(*m) for m in neighbour_offsets(Neighbourhood.KNIGHT_16) if m not in NEIGHBOUR_OFFSETS)
#: The names of the moves two cells along the compass rays (N2, NE2, ..., NW2).
_TWO_CELL_NAMES = tuple(move_name(2 * d_row, 2 * d_col) for d_row, d_col in NEIGHBOUR_OFFSETS)


class Step(enum.Enum):
    """Where a burning cell is in its cycle."""

    REQUEST = "request"  # ignited or told of new weather: ask the Rothermel model now
    WAIT = "wait"  # waiting for the answer (it comes at the same time)
    SPREAD = "spread"  # sending ignition messages in time order


class Unburned:
    """An unburned cell, knowing the weather in force; one object shared by all such cells."""

    __slots__ = ("weather",)

    def __init__(self, weather: WeatherChange | None) -> None:
        self.weather = weather

    def __repr__(self) -> str:
        return "Unburned"


class Nonflammable:
    __slots__ = ()

    def __repr__(self) -> str:
        return "Nonflammable"


NONFLAMMABLE = Nonflammable()


class Burning:
    """A burning cell. Distances still to go are measured at ``t_ref`` (ignition or last weather
    change); ``clock`` is the time of the cell's last transition, which every message it receives
    carries, so that its messages leave at exactly ``t_ref + distance / rate``."""

    __slots__ = ("arrival_s", "weather", "t_ref", "rates", "distances", "moves", "pending", "clock", "step", "next_key")

    def __init__(self, arrival_s: float, weather: WeatherChange | None, distances: list[float], pending: int) -> None:
        self.arrival_s = arrival_s
        self.weather = weather
        self.t_ref = arrival_s
        self.rates: tuple[float, ...] = (0.0,) * len(distances)
        self.distances = distances
        self.moves = range(len(distances))  # the move indices, iterated by every transition
        self.pending = pending
        self.clock = arrival_s
        self.step = Step.REQUEST
        self.next_key = INFINITY  # min over pending directions of distance / rate

    def messages_sent(self) -> int:
        """Messages sent, a message to outside the grid counting as sent (as in the atomic form)."""
        return len(self.distances) - bin(self.pending).count("1")

    def update_next_key(self) -> None:
        best = INFINITY
        for i in self.moves:
            if self.pending >> i & 1:
                key = self.distances[i] / self.rates[i] if self.rates[i] > 0.0 else INFINITY
                if key < best:
                    best = key
        self.next_key = best

    def __repr__(self) -> str:
        return f"Burning(arrival={self.arrival_s:g}, step={self.step.value}, pending={self.pending:0{len(self.distances)}b})"


class Ash:
    __slots__ = ("arrival_s",)

    def __init__(self, arrival_s: float) -> None:
        self.arrival_s = arrival_s

    def __repr__(self) -> str:
        return f"Ash(arrival={self.arrival_s:g})"


@dataclasses.dataclass
class CellContext:
    """What all the cells of one cell space share."""

    distances: tuple[float, ...]  # centre-to-centre distance (m) of each move, in the order of the moves
    unburned: dict[int, Unburned]  # the shared Unburned state per weather change index
    # The cells' class's move_in_ports and move_out_ports, read here in the cells' transitions (an
    # attribute of the context is found faster than one of the class through an instance).
    in_ports: tuple[Port, ...]
    out_ports: tuple[Port, ...]


class ForestCell(Atomic):
    """The spec's ForestCell atomic model, for the 8-neighbourhood.

    ``move_in_ports`` and ``move_out_ports`` (set below for each class of cell): the ports of each move, in
    the order of `neighbour_offsets` of the class's ``neighbourhood``; a message on move i leaves on
    ``move_out_ports[i]`` and enters the neighbour on ``move_in_ports[opposite_directions(n)[i]]``."""

    __slots__ = ("index", "mask", "site", "context")
    neighbourhood = Neighbourhood.MOORE_8
    move_in_ports: tuple[Port, ...] = ()
    move_out_ports: tuple[Port, ...] = ()

    in_n, in_ne, in_e, in_se, in_s, in_sw, in_w, in_nw = (InPort(float, name=f"In{n}") for n in COMPASS)
    in_ign = InPort(IgnitionOrder, name="InIgn")
    in_par = InPort(WeatherChange, name="InPar")
    in_rot = InPort(SpreadAnswer, name="InRot")
    out_n, out_ne, out_e, out_se, out_s, out_sw, out_w, out_nw = (
        OutPort(float, name=f"Out{n}") for n in COMPASS
    )
    out_par = OutPort(SpreadRequest, name="OutPar")

    def __init__(self, name: str, index: int, mask: int, context: CellContext, site: SiteClass | None) -> None:
        """``site`` None: a nonflammable cell."""
        super().__init__(name, NONFLAMMABLE if site is None else context.unburned.setdefault(-1, Unburned(None)))
        self.index = index
        self.mask = mask
        self.site = site
        self.context = context

    def ta(self, s: Any) -> float:
        if type(s) is not Burning:
            return INFINITY
        if s.step is Step.REQUEST:
            return 0.0
        if s.step is Step.WAIT:
            return INFINITY
        # A message time no float time advance from the clock reaches is reached in two steps, the
        # first silent (``step_toward``): landed one unit in the last place late, the message would
        # not have left by a report or an ``until_s`` at its time, and its receiver would take the
        # message's time for the simulator's, scheduling its own from the wrong clock.
        return step_toward(s.clock, s.t_ref + s.next_key)

    def _silent(self, s: Burning) -> bool:
        """Whether the internal transition due is a step toward the next message (not its sending)."""
        target = s.t_ref + s.next_key
        # From a clock at or past half the target, the difference is exact (Sterbenz): ta lands.
        return 2.0 * s.clock < target and s.clock + self.ta(s) < target

    def output(self, s: Any) -> Outputs:
        if s.step is Step.REQUEST:
            return {ForestCell.out_par: (SpreadRequest(self.index, self.site, s.weather),)}
        if self._silent(s):
            return {}
        out = {}
        ports = self.context.out_ports
        for i in self._due(s):
            out[ports[i]] = (message_time(s.t_ref, s.distances[i], s.rates[i]),)
        return out

    def delta_int(self, s: Any) -> Any:
        if s.step is Step.REQUEST:
            s.step = Step.WAIT
            return s
        if self._silent(s):
            s.clock += self.ta(s)  # the simulator's very sum
            return s
        for i in self._due(s):
            s.pending &= ~(1 << i)
        s.clock = s.t_ref + s.next_key
        if not s.pending:
            return Ash(s.arrival_s)
        s.update_next_key()
        return s

    @staticmethod
    def _due(s: Burning) -> list[int]:
        key = s.next_key
        due = []
        for i in s.moves:
            if s.pending >> i & 1 and s.rates[i] > 0.0 and s.distances[i] / s.rates[i] == key:
                due.append(i)
        return due

    def delta_ext(self, s: Any, e: float, x: Inputs) -> Any:
        kind = type(s)
        if kind is Ash or kind is Nonflammable:
            return s  # nothing changes a burnt or nonflammable cell
        changes = x.get(ForestCell.in_par)
        if kind is Unburned:
            if changes:
                change = changes[-1]
                s = self.context.unburned.setdefault(change.index, Unburned(change))
            ignited_at = self._ignition_time(x)
            if ignited_at is None:
                return s
            distances = list(self.context.distances)
            return Burning(ignited_at, s.weather, distances, self.mask)
        # Burning: every input but the Rothermel answer (which comes at once) carries its time.
        s.clock = self._input_time(x, s.clock + e)
        if changes:
            change = changes[-1]
            if s.step is Step.SPREAD:
                for i in s.moves:
                    if s.pending >> i & 1:
                        s.distances[i] = remaining_distance(s.distances[i], s.rates[i], s.t_ref, change.time_s)
            s.t_ref = change.time_s
            s.weather = change
            s.step = Step.REQUEST
            return s
        answers = x.get(ForestCell.in_rot)
        if answers and s.step is Step.WAIT:
            if not s.pending:
                return Ash(s.arrival_s)  # no neighbour: nothing to send
            s.rates = answers[-1].rates_mps
            s.step = Step.SPREAD
            s.update_next_key()
        return s  # ignition messages to a burning cell change nothing

    def _input_time(self, x: Inputs, otherwise: float) -> float:
        for port in self.context.in_ports:
            times = x.get(port)
            if times:
                return times[0]
        for order in x.get(ForestCell.in_ign, ()):
            return order.time_s
        for change in x.get(ForestCell.in_par, ()):
            return change.time_s
        return otherwise

    def _ignition_time(self, x: Inputs) -> float | None:
        earliest = math.inf
        for port in self.context.in_ports:
            times = x.get(port)
            if times:
                earliest = min(earliest, min(times))
        for order in x.get(ForestCell.in_ign, ()):
            if self.index in order.cells:
                earliest = min(earliest, order.time_s)
        return None if earliest == math.inf else earliest


class KnightForestCell(ForestCell):
    """A ForestCell of the 16-neighbourhood: the spec's ports and one in and one out port per knight's move."""

    __slots__ = ()
    neighbourhood = Neighbourhood.KNIGHT_16
    in_nne, in_ene, in_ese, in_sse, in_ssw, in_wsw, in_wnw, in_nnw = (
        InPort(float, name=f"In{n}") for n in _KNIGHT_NAMES
    )
    out_nne, out_ene, out_ese, out_sse, out_ssw, out_wsw, out_wnw, out_nnw = (
        OutPort(float, name=f"Out{n}") for n in _KNIGHT_NAMES
    )


class SquareForestCell(KnightForestCell):
    """A ForestCell of the 24-neighbourhood: those of the 16 and one in and one out port per move two cells
    along a compass ray (N2 ... NW2)."""

    __slots__ = ()
    neighbourhood = Neighbourhood.SQUARE_24
    in_n2, in_ne2, in_e2, in_se2, in_s2, in_sw2, in_w2, in_nw2 = (InPort(float, name=f"In{n}") for n in _TWO_CELL_NAMES)
    out_n2, out_ne2, out_e2, out_se2, out_s2, out_sw2, out_w2, out_nw2 = (
        OutPort(float, name=f"Out{n}") for n in _TWO_CELL_NAMES
    )


#: The class of cell for each neighbourhood.
CELL_CLASSES: dict[Neighbourhood, type[ForestCell]] = {
    cls.neighbourhood: cls for cls in (ForestCell, KnightForestCell, SquareForestCell)
}
for _cls in CELL_CLASSES.values():
    _names = [move_name(*move) for move in neighbour_offsets(_cls.neighbourhood)]
    _cls.move_in_ports = tuple(next(p for p in _cls._class_in_ports if p.name == f"In{n}") for n in _names)
    _cls.move_out_ports = tuple(next(p for p in _cls._class_out_ports if p.name == f"Out{n}") for n in _names)


class ForestCellSpace(Coupled):
    """The grid of ForestCells, each coupled to its neighbours along its open moves (row 0 north, column 0
    west), the cells of the class of the landscape's neighbourhood (`CELL_CLASSES`).

    Ports: ``ignite`` and ``weather`` in (to every cell), ``requests`` out (from every cell to the
    Rothermel model), and the ``answer`` input array (answer k goes to cell k's InRot).
    """

    def __init__(self, scenario: Scenario, rates: LandscapeRates | None = None, name: str = "forest_cell_space") -> None:
        """``rates``: the landscape's site classes (computed from ``scenario`` if not given)."""
        super().__init__(name)
        rates = landscape_rates(scenario) if rates is None else rates
        rows, cols = scenario.grid.rows, scenario.grid.cols
        self.rows, self.cols = rows, cols
        ignite = self.add_in_port("ignite", IgnitionOrder)
        weather = self.add_in_port("weather", WeatherChange)
        requests = self.add_out_port("requests", SpreadRequest)
        self.answer_ports = self.add_in_ports("answer", rows * cols, SpreadAnswer)
        cell_class = CELL_CLASSES[rates.neighbourhood]
        context = CellContext(tuple(float(d) for d in rates.distances_m), {}, cell_class.move_in_ports,
                              cell_class.move_out_ports)  # fmt: skip
        sites = [
            SiteClass(k, int(rates.fuel_code[k]), float(rates.slope_deg[k]), float(rates.aspect_deg[k]))
            for k in range(rates.class_count)
        ]
        classes, no_class = rates.classes, rates.no_class
        masks = open_move_masks(np.asarray(classes == no_class).reshape(rows, cols), rates.neighbourhood).tolist()
        shared_masks: dict[int, int] = {}  # one int object per distinct mask (past 256, ints are objects)
        self.cells: list[ForestCell] = []
        for row in range(rows):
            for col in range(cols):
                index = row * cols + col
                k = int(classes[index])
                mask = masks[index]
                cell = cell_class(
                    f"c{row}_{col}", index, shared_masks.setdefault(mask, mask), context,
                    None if k == no_class else sites[k],
                )  # fmt: skip
                self.add_component(cell)
                self.cells.append(cell)
                self.connect(self, ignite, cell, ForestCell.in_ign)
                self.connect(self, weather, cell, ForestCell.in_par)
                self.connect(cell, ForestCell.out_par, self, requests)
                self.connect(self, self.answer_ports[index], cell, ForestCell.in_rot)
        moves = tuple(enumerate(zip(neighbour_offsets(rates.neighbourhood), opposite_directions(rates.neighbourhood),
                                    strict=True)))  # fmt: skip
        out_ports, in_ports = cell_class.move_out_ports, cell_class.move_in_ports
        for cell in self.cells:
            row, col = divmod(cell.index, cols)
            for i, ((d_row, d_col), back) in moves:
                if cell.mask >> i & 1:
                    neighbour = self.cells[(row + d_row) * cols + col + d_col]
                    self.connect(cell, out_ports[i], neighbour, in_ports[back])


def build_coupled_model(scenario: Scenario) -> tuple[Coupled, ForestCellSpace]:
    """The whole fire model in its coupled form: igniter, GIS, Rothermel and the cell space."""
    top = Coupled("wildfire")
    igniter = top.add_component(Igniter(scenario))
    gis = top.add_component(GISInterface(scenario))
    rates = landscape_rates(scenario)
    rothermel = RothermelModel(rates)
    rothermel.add_reply_ports(scenario.grid.rows * scenario.grid.cols)
    top.add_component(rothermel)
    space = ForestCellSpace(scenario, rates)
    top.add_component(space)
    top.connect(igniter, Igniter.ignite, space, "ignite")
    top.connect(gis, GISInterface.weather, space, "weather")
    top.connect(space, "requests", rothermel, RothermelModel.request)
    for reply, answer in zip(rothermel.reply_ports, space.answer_ports):
        top.connect(rothermel, reply, space, answer)
    return top, space
