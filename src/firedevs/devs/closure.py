"""Closure under coupling: a coupled model as one behaviourally equivalent atomic model.

The construction of the spec's section 2.3 (after Zeigler, Praehofer and Kim, and Shiginah):
the closed model's state is the product of its components' total states, kept as each
component's state and its time of last event on the closed model's own clock (elapsed time
follows from them); its time advance is the least remaining time of its components; its
transitions fire the imminent components, route their outputs through the coupled model's IC,
route external input through its EIC, and its output function sends the imminent components'
outputs through its EOC, all with the simulator's own delivery (``collect``: the same checks,
the same bags). Components with no pending event and no input are not touched.

Nested coupled models are resolved into direct connections first (as the simulator does), which
is the closure of the closures of the inner levels, composed. A closed model is an ``Atomic`` like
any other, so it can be coupled into larger models and closed again.

Time origin. The components' times are absolute: on the clock of whatever drives the closed model
(a simulator, or the closed model it is a component of), which is where the hierarchy would have
them. Until its first transition a closed model does not know that clock's start, so its
components' times are offsets from it; its first transition reads the start (its ``time_last``,
which its simulator sets to ``start_time``) and turns them into absolute times, ``start + ta``, as
the hierarchy's simulator computes them. Each transition then takes its time from its driver:
``time_last + ta(s)`` for an internal or confluent one, ``time_last + e`` for an external one. ``ta``
is the next component's own time advance when that component took its last transition with the
closed model (the driver then adds the very number the hierarchy adds), and otherwise the
``time_until`` that lands ``time_last + ta`` on the next component time.

Equality with the hierarchy. Every component time is computed with the same operations, in the
same order, as the hierarchy's simulator computes it. With exact time arithmetic (integers,
``fractions.Fraction``, or floats whose sums and differences are all exact, such as small dyadic
fractions) the closed form reproduces the hierarchical simulation exactly: same outputs at the
same times, same states. With rounded floating point a driver tells a closed model only
``time_last`` and ``ta`` or ``e``, not the time itself, and two times can then be a unit in the last
place (ulp) off. An input time ``t`` whose ``t - time_last`` was a rounding tie (two times give the
same ``e``) is taken as ``time_last + e`` and corrected at the next transition, when ``time_last``
tells the true one: the components' schedules are then exact again, but elapsed times given at that
input may be one ulp off. And a component time that no ``time_last + ta`` reaches (rare: the closed
model's last transition must have a bit below that time's last place) is met one ulp late. Such a
one-ulp event may fall apart from, or together with, another event. The closed model counts the
events it could not place on the driver's time exactly (``ClosedModel.inexact_event_times``): when
it reports none, the floating-point run equals the hierarchical one exactly.

Parallel DEVS only. A transition of the closed model fires all its imminent components at once,
with bags and confluent transitions: the Parallel DEVS closure. Under Classic DEVS semantics the
hierarchy fires one imminent model at a time; the closed model would not, so it declares
``requires_parallel_semantics`` and a simulator in Classic mode refuses it.
"""

from __future__ import annotations

import heapq
import math
from typing import Any

from firedevs.devs._model import (
    INFINITY,
    Atomic,
    Coupled,
    Inputs,
    Model,
    Outputs,
    claim,
    iter_atomics,
    iter_models,
    time_until,
)
from firedevs.devs._routing import OUTSIDE, RouteTable, route_table_of
from firedevs.devs._simulator import ValueTypes, _RootInputs, collect, resolve_value_types
from firedevs.errors import ModelError, SimulationError

#: ``time_next[i]`` of a component collected for firing: NaN equals no heap entry's time, so every
#: other entry for it is stale (a number such as -1 could be a real time, start times may be negative).
_COLLECTED = math.nan


class ClosureState:
    """The total states of every component, on the clock of the closed model's driver.

    ``clock`` is the driver's time of the closed model's last transition (``clock_guessed``: an input
    time recovered from a rounding tie, to be corrected); component ``i`` has state ``states[i]``,
    time advance ``sigma[i]``, last event at ``time_last[i]`` and next event at ``time_next[i]``.
    Until ``anchored``, ``clock`` is 0 and the times are offsets from the driver's start time (see
    the module documentation). ``heap`` orders ``(time_next, i)`` for the imminent search.
    ``inexact`` counts the events whose time could not be the driver's exactly.
    """

    __slots__ = (
        "clock", "clock_guessed", "anchored", "inexact", "states", "sigma", "time_last", "time_next", "heap", "version"
    )

    def __init__(self, states: list[Any], time_next: list[float]) -> None:
        self.clock = 0.0
        self.clock_guessed = False
        self.anchored = False
        self.inexact = 0
        self.states = states
        self.sigma = list(time_next)  # at the start, each time advance is its next time's offset
        self.time_last = [0.0] * len(states)
        self.time_next = time_next
        self.heap = [(tn, i) for i, tn in enumerate(time_next) if tn < INFINITY]
        heapq.heapify(self.heap)
        self.version = 0


class ClosedModel(Atomic):
    """The atomic model equivalent to ``coupled``; see the module documentation."""

    #: Its transitions are Parallel DEVS ones (all imminent components at once): a simulator with
    #: Classic DEVS semantics refuses it.
    requires_parallel_semantics = True

    __slots__ = ("coupled", "components", "_path_suffixes", "_is_closed", "_has_closed", "_inputs", "_value_types", "_cache",
                 "_counts", "_lost", "__weakref__")  # fmt: skip

    def __init__(self, coupled: Coupled, name: str | None = None) -> None:
        if not isinstance(coupled, Coupled):
            raise ModelError(f"closure under coupling takes a coupled model, got {coupled!r}")
        super().__init__(name or coupled.name)
        self.coupled = coupled
        for port in coupled.in_ports:
            self.add_in_port(port.name, port.value_type)
        for port in coupled.out_ports:
            self.add_out_port(port.name, port.value_type)
        components = list(iter_atomics(coupled))
        self.components: tuple[Atomic, ...] = tuple(components)
        root_path = len(coupled.path)
        self._path_suffixes = tuple(component.path[root_path:] for component in components)
        self._is_closed = tuple(isinstance(c, ClosedModel) for c in components)
        self._has_closed = any(self._is_closed)
        #: While a simulator checks types: the types the values sent inside must have (``collect``).
        self._value_types: ValueTypes | None = None
        self._cache: tuple[Any, ...] | None = None
        self._counts = [0, 0, 0, 0]  # internal, external, confluent, messages: of plain components
        time_next = []
        for component in components:
            if component.state is None:
                raise ModelError(f"component {component.path!r} has no initial state")
            time_next.append(_checked_ta(component, component.state))
        self.state = ClosureState([c.state for c in components], time_next)
        # The closed model now holds its components' run state: a simulator built on them, or a
        # change of their structure, would part from it silently, so it ends this closed model.
        self._lost: str | None = None
        claim(self, iter_models(coupled))
        # Outputs travel as in the simulator (``collect``), which reads the run state a simulator
        # keeps on its models: each component's route table and rank (here its index, which is its
        # Select order), written once the models are claimed. The inputs of the closed model are
        # sent along the coupled model's EIC, as a simulator sends injected values.
        table = RouteTable(coupled)
        with table.resolving():
            for rank, component in enumerate(components):
                component._rank = rank
                component._routes = table.route_table(component)
            self._inputs = _RootInputs(self, route_table_of(table.root_input_routes()))

    def _set_type_checks(self, enabled: bool) -> None:
        """Check (or not) the values sent inside, as the simulator driving this closed model checks
        those it routes (``Simulator(check_types=...)`` calls it): each way from a component's output
        port, or from an input port, to a component's input port or out, as the simulator of the
        hierarchy checks the part of its ways that is inside the coupled model."""
        if enabled:
            self._value_types = resolve_value_types(RouteTable(self.coupled), self.components, self._inputs)
        else:
            self._value_types = None
        self._cache = None  # outputs cached were checked, or not, as before
        for component, closed in zip(self.components, self._is_closed):
            if closed:
                component._set_type_checks(enabled)  # type: ignore[attr-defined]

    def _claim_lost(self, model: Model, reason: str) -> None:
        self._lost = reason

    def _refuse_lost(self) -> None:
        raise SimulationError(f"closed model {self.name!r} cannot go on: {self._lost} after it was closed; "
                              "close the coupled model again")  # fmt: skip

    # -- the atomic model's functions -------------------------------------------------------------
    def ta(self, s: ClosureState) -> float:
        if not s.heap:
            return INFINITY
        time_next, i = s.heap[0]
        if s.time_last[i] == s.clock:
            return s.sigma[i]  # it moved with the closed model: its driver adds what the hierarchy adds
        return time_until(s.clock, time_next)

    def output(self, s: ClosureState) -> Outputs:
        if not s.heap:
            return {}
        box = self._collected(s, s.heap[0][0])[0].get(OUTSIDE)
        if not box:
            return {}
        own = self._out_ports
        # A merged bag is a list of the kernel's own: given out as a tuple, which no one changes.
        return {own[port.index]: tuple(bag) for port, bag in box.items()}

    # The simulator gives a transition no time, only ``time_last`` (which it keeps on the model) and
    # ``e``; a closed model inside another gets absolute times from it through ``_step``.
    def delta_int(self, s: ClosureState) -> ClosureState:
        return self._step(s, self.time_last, None, None)

    def delta_ext(self, s: ClosureState, e: float, x: Inputs) -> ClosureState:
        time_last = self.time_last
        input_time, exact = self._input_time(s, time_last, e)
        return self._step(s, time_last, input_time, x, guessed=not exact)

    def delta_conf(self, s: ClosureState, x: Inputs) -> ClosureState:
        return self._step(s, self.time_last, None, x)

    # -- inspection ---------------------------------------------------------------------------------
    def component_states(self, path: str | None = None) -> dict[str, Any]:
        """The state of every innermost atomic model, by the path it would have in the hierarchy
        where this closed model (at ``path``, by default its own) stands in for its coupled model."""
        result: dict[str, Any] = {}
        path = self.path if path is None else path
        for component, closed, suffix, state in zip(
            self.components, self._is_closed, self._path_suffixes, self.state.states
        ):
            if closed:
                saved = component.state
                component.state = state
                result.update(component.component_states(path + suffix))
                component.state = saved
            else:
                result[path + suffix] = state
        return result

    def inexact_event_times(self) -> int:
        """How many events, here and in closed components, could not be placed exactly at the time
        the driver had (floating-point rounding, see the module documentation); 0 means this run
        equals the hierarchical one exactly."""
        return _inexact(self, self.state)

    def transition_counts(self) -> tuple[int, int, int, int]:
        """(internal, external, confluent, messages) of the innermost atomic models so far."""
        internal, external, confluent, messages = self._counts
        for component, closed in zip(self.components, self._is_closed):
            if closed:
                inner = component.transition_counts()
                internal, external, confluent, messages = (
                    internal + inner[0],
                    external + inner[1],
                    confluent + inner[2],
                    messages + inner[3],
                )
        return internal, external, confluent, messages

    # -- the construction ---------------------------------------------------------------------------
    def _step(
        self, s: ClosureState, time_last: float, input_time: float | None, x: Inputs | None, *, guessed: bool = False
    ) -> ClosureState:
        """The transition its driver makes: external at ``input_time`` (``guessed``: recovered from a
        rounding tie), or (None) internal or confluent at ``time_last + ta(s)``; ``time_last`` is the
        driver's time of the closed model's previous transition."""
        if self._lost is not None:
            self._refuse_lost()
        # What the driver added to time_last to schedule this transition, before anything changes.
        driver_time = time_last + self.ta(s) if input_time is None else input_time
        if not s.anchored:
            self._anchor(s, time_last)
        elif s.clock != time_last:
            if not (s.clock_guessed and abs(s.clock - time_last) <= math.ulp(time_last)):
                raise SimulationError(
                    f"closed model {self.path!r}: its last transition was at {s.clock!r} but its simulator "
                    f"says {time_last!r}; a closed model's state belongs to one simulation"
                )
            self._correct_guess(s, time_last)
        if input_time is None:
            if not s.heap:
                raise SimulationError(
                    f"closed model {self.path!r}: an internal transition at {driver_time!r}, but none of its "
                    "components has an event (ta was infinite): its simulator fired it twice"
                )
            t = s.heap[0][0]
            if t != driver_time:
                s.inexact += 1  # time_until could not land on it
            self._advance(s, t, x, imminent=True)
        else:
            t = input_time
            if s.heap and t >= s.heap[0][0]:
                # The driver has the input before the next component event, which it did not reach
                # exactly: the input comes just before it, as the driver has it.
                t = math.nextafter(s.heap[0][0], -INFINITY)
                guessed = True
            self._advance(s, t, x, imminent=False)
            if guessed:
                s.inexact += 1
                for i, closed in enumerate(self._is_closed):
                    if closed and s.time_last[i] == t:
                        s.states[i].clock_guessed = True  # it took the same guess: it corrects it too
        s.clock = driver_time
        s.clock_guessed = guessed
        return s

    def _input_time(self, s: ClosureState, time_last: float, e: float) -> tuple[float, bool]:
        """The time of an external transition ``e`` after ``time_last``, and whether it is sure: the
        float ``t`` with ``t - time_last == e`` before the driver's next internal event, unless a
        rounding tie makes two such floats (then ``time_last + e``, unsure)."""
        t = time_last + e
        if type(t) is not float:
            return t, True  # exact arithmetic (Fraction, int): nothing to recover
        upper = time_last + self.ta(s)  # the driver's next internal event, after this input
        candidates = [
            candidate
            for candidate in (math.nextafter(t, -INFINITY), t, math.nextafter(t, INFINITY))
            if candidate - time_last == e and time_last <= candidate < upper
        ]
        if len(candidates) == 1:
            return candidates[0], True
        return (t if t in candidates or not candidates else candidates[0]), False

    def _correct_guess(self, s: ClosureState, true_time: float) -> None:
        """The driver's ``time_last`` tells the true time of the closed model's last transition, which
        was a guessed input time: the components that moved then get their true times."""
        guess, time_last, time_next, sigma = s.clock, s.time_last, s.time_next, s.sigma
        for i, last in enumerate(time_last):
            if last == guess:
                time_last[i] = true_time
                time_next[i] = true_time + sigma[i]
                if time_next[i] < INFINITY:
                    heapq.heappush(s.heap, (time_next[i], i))
        heap = s.heap
        while heap and time_next[heap[0][1]] != heap[0][0]:
            heapq.heappop(heap)
        s.clock = true_time
        s.version += 1

    def _anchor(self, s: ClosureState, start: float) -> None:
        """Turn component times from offsets into times on the driver's clock, which starts at ``start``."""
        time_next = s.time_next
        for i, offset in enumerate(time_next):
            if offset < INFINITY:
                time_next[i] = start + offset
        s.time_last = [start] * len(time_next)
        s.heap = [(tn, i) for i, tn in enumerate(time_next) if tn < INFINITY]
        heapq.heapify(s.heap)
        s.clock = start
        s.anchored = True

    def _collected(self, s: ClosureState, t: float) -> tuple[dict[Any, Any], int]:
        """The outputs of the components whose next event is at ``t`` (in Select order), checked and
        delivered as the simulator delivers its atomic models' (``collect``): the inputs of each
        receiver (``OUTSIDE``: the closed model's outputs, by the coupled model's ports), and the
        number of values delivered to components. Cached: the closed model's output function and
        its transition both need them."""
        cache = self._cache
        if cache is not None and cache[0] is s and cache[1] == s.version:
            return cache[2]
        heap, time_next = s.heap, s.time_next
        found: set[int] = set()
        stack = [0]
        while stack:  # the entries equal to the minimum form a subtree at the top of the heap
            k = stack.pop()
            if k < len(heap) and heap[k][0] == t:
                i = heap[k][1]
                if time_next[i] == t:
                    found.add(i)
                stack += (2 * k + 1, 2 * k + 2)
        components = self.components
        inbox: dict[Any, Any] = {}
        messages = collect([components[i] for i in sorted(found)], s.states, inbox, self._value_types, None)
        result = (inbox, messages)
        self._cache = (s, s.version, result)
        return result

    def _advance(self, s: ClosureState, t: float, x: Inputs | None, *, imminent: bool) -> ClosureState:
        components, states = self.components, s.states
        time_last, time_next, heap = s.time_last, s.time_next, s.heap
        is_closed, counts = self._is_closed, self._counts
        firing: list[int] = []
        if imminent:
            inbox, messages = self._collected(s, t)
            while heap and heap[0][0] == t:
                _, i = heapq.heappop(heap)
                if time_next[i] == t:
                    time_next[i] = _COLLECTED  # duplicates of its entry are now stale
                    firing.append(i)
        else:
            inbox, messages = {}, 0
        if x:
            # After the components' outputs, as the simulator sends injected values after them.
            inputs = self._inputs
            inputs.state = x
            messages += collect([inputs], None, inbox, self._value_types, None)
            inputs.state = {}
        inbox.pop(OUTSIDE, None)  # sent out by the output function already
        if self._has_closed:
            # A closed component counts the values it delivers to its own components.
            for receiver, bags in inbox.items():
                if is_closed[receiver._rank]:
                    messages -= sum(map(len, bags.values()))
        counts[3] += messages

        for i in firing:
            xi = inbox.pop(components[i], None)
            if is_closed[i]:
                new = components[i]._step(states[i], time_last[i], None, xi)
            elif xi is None:
                new = components[i].delta_int(states[i])
                counts[0] += 1
            else:
                new = components[i].delta_conf(states[i], xi)
                counts[2] += 1
            self._settle(s, i, new, t)
        for receiver, xj in inbox.items():
            j = receiver._rank
            e = t - time_last[j]
            if not 0.0 <= e:
                raise SimulationError(f"{self.name!r}: component {receiver.path!r} would go back in time")
            if is_closed[j]:
                new = receiver._step(states[j], time_last[j], t, xj)
            else:
                new = receiver.delta_ext(states[j], e, xj)
                counts[1] += 1
            self._settle(s, j, new, t)
        while heap and time_next[heap[0][1]] != heap[0][0]:
            heapq.heappop(heap)  # keep the top valid, so that ta is a plain read
        s.version += 1
        return s

    def _settle(self, s: ClosureState, i: int, new: Any, t: float) -> None:
        component = self.components[i]
        sigma = _checked_ta(component, new)
        s.states[i] = new
        s.sigma[i] = sigma
        s.time_last[i] = t
        time_next = t + sigma
        s.time_next[i] = time_next
        if time_next < INFINITY:
            heapq.heappush(s.heap, (time_next, i))


def _inexact(model: ClosedModel, s: ClosureState) -> int:
    return s.inexact + sum(
        _inexact(component, state)  # type: ignore[arg-type]
        for component, closed, state in zip(model.components, model._is_closed, s.states)
        if closed
    )


def _checked_ta(component: Atomic, state: Any) -> float:
    if state is None:
        raise ModelError(f"component {component.path!r}: a transition returned None as state")
    sigma = component.ta(state)
    if not sigma >= 0.0:
        raise SimulationError(f"component {component.path!r}: ta returned {sigma!r}, it must be >= 0")
    return sigma


def close(model: Model, name: str | None = None) -> Atomic:
    """The atomic model equivalent to ``model`` (an atomic model is returned as it is)."""
    if isinstance(model, Atomic):
        return model
    if not isinstance(model, Coupled):
        raise ModelError(f"cannot close {model!r}: it is not a DEVS model")
    return ClosedModel(model, name)
