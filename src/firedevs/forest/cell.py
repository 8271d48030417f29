"""The coupled form: one ForestCell atomic model per cell (spec section 4.3.1) in a ForestCellSpace
coupled model with Moore-neighbourhood couplings, beside the Igniter, GIS and Rothermel atomics.

A ForestCell has the spec's 11 input ports (InN ... InNW, InIgn, InPar, InRot) and 9 output ports
(OutN ... OutNW, OutPar). Once ignited it asks the Rothermel model for its spread, giving its own
site (fuel, slope, aspect) and the weather it knows (OutPar, answered on InRot), then sends its neighbours their ignition in time order, each message carrying the time
the fire reaches that neighbour's centre, and turns to Ash after its last message. A weather change
(InPar) makes a burning cell compute what is left of each distance and ask again (spec eq. 5).

Per-cell memory is kept low: ports are declared once per class, states of unburned and
nonflammable cells are shared objects, and the Rothermel answers travel on port arrays whose
ports store no name.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from typing import Any

from firedevs.devs import INFINITY, Atomic, Coupled, InPort, Inputs, OutPort, Outputs, time_until
from firedevs.errors import InvalidInputError
from firedevs.fire import Neighbourhood
from firedevs.forest.components import GISInterface, Igniter, IgnitionOrder, RothermelModel, SpreadRequest
from firedevs.forest.rates import LandscapeRates, landscape_rates
from firedevs.forest.scenario import Scenario
from firedevs.forest.spread import (
    OFFSETS,
    OPPOSITE,
    SiteClass,
    SpreadAnswer,
    WeatherChange,
    distances_m,
    message_time,
    neighbour_mask,
    remaining_distance,
)

COMPASS_PORT_NAMES = ("N", "NE", "E", "SE", "S", "SW", "W", "NW")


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

    __slots__ = ("arrival_s", "weather", "t_ref", "rates", "distances", "pending", "clock", "step", "next_key")

    def __init__(self, arrival_s: float, weather: WeatherChange | None, distances: list[float], pending: int) -> None:
        self.arrival_s = arrival_s
        self.weather = weather
        self.t_ref = arrival_s
        self.rates: tuple[float, ...] = (0.0,) * 8
        self.distances = distances
        self.pending = pending
        self.clock = arrival_s
        self.step = Step.REQUEST
        self.next_key = INFINITY  # min over pending directions of distance / rate

    def messages_sent(self) -> int:
        """Messages sent, a message to outside the grid counting as sent (as in the atomic form)."""
        return 8 - bin(self.pending).count("1")

    def update_next_key(self) -> None:
        best = INFINITY
        for i in range(8):
            if self.pending >> i & 1:
                key = self.distances[i] / self.rates[i] if self.rates[i] > 0.0 else INFINITY
                if key < best:
                    best = key
        self.next_key = best

    def __repr__(self) -> str:
        return f"Burning(arrival={self.arrival_s:g}, step={self.step.value}, pending={self.pending:08b})"


class Ash:
    __slots__ = ("arrival_s",)

    def __init__(self, arrival_s: float) -> None:
        self.arrival_s = arrival_s

    def __repr__(self) -> str:
        return f"Ash(arrival={self.arrival_s:g})"


@dataclasses.dataclass
class CellContext:
    """What all the cells of one cell space share."""

    distances: tuple[float, ...]
    unburned: dict[int, Unburned]  # the shared Unburned state per weather change index


class ForestCell(Atomic):
    """The spec's ForestCell atomic model."""

    __slots__ = ("index", "mask", "site", "context")

    in_n, in_ne, in_e, in_se, in_s, in_sw, in_w, in_nw = (InPort(float, name=f"In{n}") for n in COMPASS_PORT_NAMES)
    in_ign = InPort(IgnitionOrder, name="InIgn")
    in_par = InPort(WeatherChange, name="InPar")
    in_rot = InPort(SpreadAnswer, name="InRot")
    out_n, out_ne, out_e, out_se, out_s, out_sw, out_w, out_nw = (
        OutPort(float, name=f"Out{n}") for n in COMPASS_PORT_NAMES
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
        return time_until(s.clock, s.t_ref + s.next_key)

    def output(self, s: Any) -> Outputs:
        if s.step is Step.REQUEST:
            return {ForestCell.out_par: (SpreadRequest(self.index, self.site, s.weather),)}
        out = {}
        for i in self._due(s):
            out[OUT_PORTS[i]] = (message_time(s.t_ref, s.distances[i], s.rates[i]),)
        return out

    def delta_int(self, s: Any) -> Any:
        if s.step is Step.REQUEST:
            s.step = Step.WAIT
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
        for i in range(8):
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
                for i in range(8):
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

    @staticmethod
    def _input_time(x: Inputs, otherwise: float) -> float:
        for port in IN_NEIGHBOUR_PORTS:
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
        for port in IN_NEIGHBOUR_PORTS:
            times = x.get(port)
            if times:
                earliest = min(earliest, min(times))
        for order in x.get(ForestCell.in_ign, ()):
            if self.index in order.cells:
                earliest = min(earliest, order.time_s)
        return None if earliest == math.inf else earliest


IN_NEIGHBOUR_PORTS = (
    ForestCell.in_n, ForestCell.in_ne, ForestCell.in_e, ForestCell.in_se,
    ForestCell.in_s, ForestCell.in_sw, ForestCell.in_w, ForestCell.in_nw,
)  # fmt: skip
OUT_PORTS = (
    ForestCell.out_n, ForestCell.out_ne, ForestCell.out_e, ForestCell.out_se,
    ForestCell.out_s, ForestCell.out_sw, ForestCell.out_w, ForestCell.out_nw,
)  # fmt: skip


class ForestCellSpace(Coupled):
    """The grid of ForestCells, each coupled to its Moore neighbours (row 0 north, column 0 west).

    Ports: ``ignite`` and ``weather`` in (to every cell), ``requests`` out (from every cell to the
    Rothermel model), and the ``answer`` input array (answer k goes to cell k's InRot).
    """

    def __init__(self, scenario: Scenario, rates: LandscapeRates | None = None, name: str = "forest_cell_space") -> None:
        """``rates``: the landscape's site classes (computed from ``scenario`` if not given)."""
        super().__init__(name)
        rates = landscape_rates(scenario) if rates is None else rates
        if rates.neighbourhood is not Neighbourhood.MOORE_8:
            raise InvalidInputError(f"the coupled form runs the 8-neighbourhood only, got [run] neighbourhood = "
                                    f"{int(rates.neighbourhood)}")  # fmt: skip
        rows, cols = scenario.grid.rows, scenario.grid.cols
        self.rows, self.cols = rows, cols
        ignite = self.add_in_port("ignite", IgnitionOrder)
        weather = self.add_in_port("weather", WeatherChange)
        requests = self.add_out_port("requests", SpreadRequest)
        self.answer_ports = self.add_in_ports("answer", rows * cols, SpreadAnswer)
        context = CellContext(distances_m(scenario.grid.cell_size_m), {})
        sites = [
            SiteClass(k, int(rates.fuel_code[k]), float(rates.slope_deg[k]), float(rates.aspect_deg[k]))
            for k in range(rates.class_count)
        ]
        classes, no_class = rates.classes, rates.no_class
        self.cells: list[ForestCell] = []
        for row in range(rows):
            for col in range(cols):
                index = row * cols + col
                k = int(classes[index])
                cell = ForestCell(
                    f"c{row}_{col}", index, neighbour_mask(row, col, rows, cols), context,
                    None if k == no_class else sites[k],
                )  # fmt: skip
                self.add_component(cell)
                self.cells.append(cell)
                self.connect(self, ignite, cell, ForestCell.in_ign)
                self.connect(self, weather, cell, ForestCell.in_par)
                self.connect(cell, ForestCell.out_par, self, requests)
                self.connect(self, self.answer_ports[index], cell, ForestCell.in_rot)
        for cell in self.cells:
            row, col = divmod(cell.index, cols)
            for i, (d_row, d_col) in enumerate(OFFSETS):
                if cell.mask >> i & 1:
                    neighbour = self.cells[(row + d_row) * cols + col + d_col]
                    self.connect(cell, OUT_PORTS[i], neighbour, IN_NEIGHBOUR_PORTS[OPPOSITE[i]])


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
