"""The atomic models around the forest cell space (spec section 4.2): Igniter, GIS interface and
Rothermel. Both forms of the fire model use them unchanged."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from firedevs.devs import INFINITY, Atomic, InPort, Inputs, OutPort, Outputs, step_toward
from firedevs.forest.rates import LandscapeRates
from firedevs.forest.scenario import Scenario
from firedevs.forest.spread import SiteClass, SpreadAnswer, WeatherChange


@dataclasses.dataclass(frozen=True, slots=True)
class IgnitionOrder:
    """Cells (row-major indices) to ignite at ``time_s``."""

    time_s: float
    cells: frozenset[int]


@dataclasses.dataclass(frozen=True, slots=True)
class SpreadRequest:
    """A burning cell asking the Rothermel model for its spread, with its own parameters (its site:
    fuel, slope, aspect) under the weather it knows."""

    cell: int
    site: SiteClass
    weather: WeatherChange


@dataclasses.dataclass(frozen=True, slots=True)
class RatesTable:
    """The landscape's rates under the weather entry ``weather_index``, in force from ``time_s``:
    row k of ``rates_mps`` (classes, K) holds the rates (m/s) toward the K neighbours of site class k
    (the scenario's neighbourhood, in the order of `firedevs.fire.neighbour_offsets`)."""

    time_s: float
    weather_index: int
    rates_mps: np.ndarray


class _Schedule(Atomic):
    """Sends each of its items (each with a ``time_s``) at that time, then passivates.

    It keeps the absolute time of its last transition and steps with ``step_toward``, so that its
    events happen at exactly the scenario's times, not at sums of differences of them: a time no
    float time advance reaches from the last one (``time_until`` would land a unit in the last place
    late, and every receiver would take the item's time for the simulator's, scheduling its own
    events from the wrong clock) is reached in two transitions, the first silent."""

    __slots__ = ("items",)

    def __init__(self, name: str, items: tuple[Any, ...]) -> None:
        self.items = items
        super().__init__(name, (0, 0.0))  # state: (index of the next item, time of the last transition)

    def ta(self, s: tuple[int, float]) -> float:
        index, now = s
        return step_toward(now, self.items[index].time_s) if index < len(self.items) else INFINITY

    def due(self, s: tuple[int, float]) -> bool:
        """Whether the transition at hand sends the next item (not a silent step toward it)."""
        index, now = s
        return now + self.ta(s) == self.items[index].time_s

    def delta_int(self, s: tuple[int, float]) -> tuple[int, float]:
        # now + ta is the simulator's very sum: the time of this transition.
        return (s[0] + 1 if self.due(s) else s[0], s[1] + self.ta(s))


class Igniter(_Schedule):
    """Ignites the scenario's cells at their times: one order per distinct ignition time."""

    __slots__ = ()
    ignite = OutPort(IgnitionOrder)

    def __init__(self, scenario: Scenario, name: str = "igniter") -> None:
        cols = scenario.grid.cols
        by_time: dict[float, set[int]] = {}
        for ignition in scenario.ignitions:
            by_time.setdefault(ignition.time_s, set()).add(ignition.row * cols + ignition.col)
        super().__init__(name, tuple(IgnitionOrder(t, frozenset(cells)) for t, cells in sorted(by_time.items())))

    def output(self, s: tuple[int, float]) -> Outputs:
        return {Igniter.ignite: (self.items[s[0]],)} if self.due(s) else {}


class GISInterface(_Schedule):
    """Holds the landscape and the weather stream; sends each weather change when it comes into force."""

    __slots__ = ("scenario",)
    weather = OutPort(WeatherChange)

    def __init__(self, scenario: Scenario, name: str = "gis") -> None:
        self.scenario = scenario
        super().__init__(name, tuple(WeatherChange(k, entry) for k, entry in enumerate(scenario.weather)))

    def output(self, s: tuple[int, float]) -> Outputs:
        return {GISInterface.weather: (self.items[s[0]],)} if self.due(s) else {}


class RothermelModel(Atomic):
    """Answers spread requests, and turns each weather change into the landscape's rates table.

    Requests come from the cells of the coupled form on ``request``; each cell gets its answer on
    its own port of the ``reply`` array (``add_reply_ports``). Weather changes come on ``weather``
    and leave as a ``RatesTable`` on ``rates`` (the atomic form's cell space listens there).
    Answers take no time: the state is the bag of work to send at the next instant. The fire
    behaviour of every site class under every weather entry is computed once, when the model is
    built (``rates.landscape_rates``), so that both forms read the same numbers.
    """

    __slots__ = ("landscape_rates", "reply_ports", "_answers")
    request = InPort(SpreadRequest)
    weather = InPort(WeatherChange)
    rates = OutPort(RatesTable)

    def __init__(self, landscape_rates: LandscapeRates, name: str = "rothermel") -> None:
        super().__init__(name, ())
        self.landscape_rates = landscape_rates
        self.reply_ports: tuple[Any, ...] = ()
        self._answers: dict[tuple[int, int], SpreadAnswer] = {}

    def add_reply_ports(self, count: int) -> None:
        self.reply_ports = self.add_out_ports("reply", count, SpreadAnswer)

    def answer(self, site: SiteClass, change: WeatherChange) -> SpreadAnswer:
        """The spread of a site under a weather change (one shared answer per site class and change)."""
        key = (change.index, site.index)
        known = self._answers.get(key)
        if known is None:
            table = self.landscape_rates
            known = self._answers[key] = SpreadAnswer(
                ros_max_mps=float(table.ros_max_mps[key]),
                direction_deg=float(table.direction_deg[key]),
                length_to_breadth=float(table.length_to_breadth[key]),
                rates_mps=tuple(table.rates_mps[key].tolist()),
            )
        return known

    def ta(self, s: tuple) -> float:
        return 0.0 if s else INFINITY

    def delta_int(self, s: tuple) -> tuple:
        return ()

    def delta_ext(self, s: tuple, e: float, x: Inputs) -> tuple:
        return s + tuple(x.get(RothermelModel.weather, ())) + tuple(x.get(RothermelModel.request, ()))

    def output(self, s: tuple) -> Outputs:
        out: dict[Any, list[Any]] = {}
        for item in s:
            if isinstance(item, WeatherChange):
                table = RatesTable(item.time_s, item.index, self.landscape_rates.rates_mps[item.index])
                out.setdefault(RothermelModel.rates, []).append(table)
            else:
                out.setdefault(self.reply_ports[item.cell], []).append(self.answer(item.site, item.weather))
        return out
