"""The simulator: a root coordinator over a hierarchical model, run on direct connections.

At start the hierarchy is resolved once into routes from each atomic output port to the atomic
input ports (and root output ports) it reaches through any depth of EOC, IC and EIC, so that an
event costs the same at depth 100 as at depth 1. The schedule is a bucket of models per time of
next event, with a binary heap of those times: a step takes a whole bucket and sorts it by
``rank``, the Select order, which makes every run deterministic. A rescheduled model leaves a
stale entry in its old bucket (lazy deletion), compacted away when stale entries outnumber the
models. Simultaneous events are told apart by super-dense time: each step at the same
time gets the next micro-step index.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import heapq
import math
import operator
from collections.abc import Callable, Iterable
from typing import Any, NamedTuple, NoReturn

from firedevs.devs._model import INFINITY, Atomic, Model, claim, iter_models
from firedevs.devs._ports import Port, type_name
from firedevs.devs._routing import OUTSIDE, RouteTable, route_table_of
from firedevs.errors import ModelError, SimulationError


class Semantics(enum.Enum):
    """How simultaneous events are resolved."""

    #: Parallel DEVS: all imminent models output together, then transition (confluent if they
    #: also receive input); receivers get the bag of everything sent to them at that time.
    PARALLEL = "parallel"
    #: Classic DEVS: only the first imminent model by Select fires; its receivers take an external
    #: transition (an imminent receiver's internal event is pre-empted, as Classic DEVS specifies).
    CLASSIC = "classic"


class TraceKind(enum.Enum):
    OUTPUT = "output"
    INTERNAL = "internal"
    EXTERNAL = "external"
    CONFLUENT = "confluent"
    INPUT = "input"


class TraceRecord(NamedTuple):
    """One line of a trace: at super-dense time ``(time, step)``, ``model`` did ``kind``."""

    time: float
    step: int
    kind: TraceKind
    model: str
    detail: Any

    def format(self) -> str:
        return f"{self.time:g}#{self.step} {self.kind.value:<9} {self.model} {self.detail}"


class OutputEvent(NamedTuple):
    """A value that left the root model through one of its output ports."""

    time: float
    port: str
    value: Any


@dataclasses.dataclass(frozen=True)
class SimulationStats:
    """Counts since the simulator was built."""

    internal_transitions: int
    external_transitions: int
    confluent_transitions: int
    #: Values delivered to atomic input ports (one value reaching two ports counts twice).
    messages: int
    #: Steps of the root coordinator (one per super-dense time instant in Parallel DEVS).
    steps: int
    time: float

    @property
    def transitions(self) -> int:
        return self.internal_transitions + self.external_transitions + self.confluent_transitions


#: A model's ``_tn`` while it is taken from the schedule for the step at hand. No bucket has this
#: time (every scheduled time is finite), so an entry of a collected model always reads as stale.
_COLLECTED = -INFINITY

#: Steps at one instant past which a run is taken for a zero-time loop (no sane model gets near).
DEFAULT_MAX_STEPS_PER_INSTANT = 1_000_000


class _Given:
    """States already known to ``_transition``: at the start, or after ``internal_run`` ran
    ``count`` internal transitions from ``start``."""

    __slots__ = ("count", "start")

    def __init__(self, count: int = 0, start: float = 0.0) -> None:
        self.count = count
        self.start = start


_AT_START = _Given()

_rank_of = operator.attrgetter("_rank")


class _Bag(list):  # type: ignore[type-arg]
    """A bag the simulator made by merging several senders' values: its own, so it may grow."""

    __slots__ = ()


class _SharedInputs(dict):  # type: ignore[type-arg]
    """The inputs (port -> bag) of several receivers of one large fan-out, made once for all of them:
    never changed once made (a receiver that gets more inputs is given a new one, made once for all
    the receivers in the same case), so that a broadcast to n models makes no mapping per receiver.

    Read-only: a receiver changing it would change the inputs of every other receiver, so the
    mutating methods raise (the kernel fills one through ``dict.__setitem__`` while making it)."""

    __slots__ = ()

    def _refuse(self, *args: Any, **kwargs: Any) -> NoReturn:
        raise ModelError(
            "a model changed its inputs in delta_ext or delta_conf; they are read-only (a broadcast's "
            "receivers share them): copy them first, e.g. dict(x)"
        )

    __setitem__ = __delitem__ = pop = popitem = clear = update = setdefault = __ior__ = _refuse  # type: ignore[assignment]


#: Flat routes longer than this many slots (two per destination: more than 8 destinations) share
#: their receivers' inputs.
_SHARING_ROUTE_SLOTS = 16


def _merge(box: dict[Port, Any], port: Port, values: Any) -> None:
    """Add ``values`` to the bag of ``port`` in a receiver's own inputs ``box`` (a sender's bag is never
    grown: the first merge copies it into a bag of the simulator's)."""
    bag = box.get(port)
    if bag is None:
        box[port] = values
    elif type(bag) is _Bag:
        bag += values
    else:
        merged = _Bag(bag)
        merged += values
        box[port] = merged


def _extended_inputs(box: _SharedInputs, port: Port, values: Any) -> _SharedInputs:
    """Shared inputs ``box`` with ``values`` added to the bag of ``port``, as new shared inputs."""
    extension = _SharedInputs(box)
    bag = box.get(port)
    if bag is None:
        dict.__setitem__(extension, port, values)
    else:
        merged = _Bag(bag)
        merged += values
        dict.__setitem__(extension, port, merged)
    return extension


def _deliver_fanout(dests: Any, values: Any, inbox: dict[Any, Any]) -> int:
    """Deliver ``values`` to every (model, port) of the flat route ``dests`` (a large fan-out) into
    ``inbox``, as ``collect`` does, the receivers that had no inputs yet sharing one
    mapping per port and those that had the same shared inputs sharing their extension. Returns
    the number of receivers inside the root (``OUTSIDE`` is not one).

    Its loop repeats ``collect``'s per-receiver step, with the sharing. One loop for both, with a
    test of ``sharing`` per receiver, left DEVStone as it was but cost 4.8 % more machine instructions
    per broadcast (two senders to 5,000 cells, valgrind cachegrind): a broadcast to a million cells
    is what this loop is for, so it stays apart (and a call per receiver would cost more still)."""
    fresh: dict[Port, _SharedInputs] = {}
    # Keyed by the id of the shared inputs extended, which the entry keeps alive: once its last
    # receiver has moved on, a freed mapping's id could be reused by one made later in this call.
    extended: dict[tuple[int, Port], tuple[_SharedInputs, _SharedInputs]] = {}
    receivers = 0
    for i in range(0, len(dests), 2):
        dst = dests[i]
        dst_port = dests[i + 1]
        box = inbox.get(dst)
        if box is None:
            shared = fresh.get(dst_port)
            if shared is None:
                shared = fresh[dst_port] = _SharedInputs(((dst_port, values),))
            inbox[dst] = shared
        elif type(box) is _SharedInputs:
            key = (id(box), dst_port)
            entry = extended.get(key)
            if entry is None:
                entry = extended[key] = (box, _extended_inputs(box, dst_port, values))
            inbox[dst] = entry[1]
        else:
            _merge(box, dst_port, values)
        if dst is not OUTSIDE:
            receivers += 1
    return receivers


#: The value types a sender's values must have, by ``(id(sender), output port index)``: for each
#: class, a way that requires it (see ``RouteTable.route_types``).
ValueTypes = dict[tuple[int, int], tuple[tuple[type, str], ...]]


def collect(
    senders: list[Any],
    states: list[Any] | None,
    inbox: dict[Any, Any],
    value_types: ValueTypes | None,
    trace_output: Callable[[Any, Port, Any], None] | None,
) -> int:
    """Check the outputs of ``senders`` and deliver them into ``inbox``: receiver -> {input port: bag}.
    Returns the number of values delivered to atomic input ports (not those leaving the root, to
    ``OUTSIDE``).

    The one way outputs travel, for the simulator's atomic models and for a closed model's
    components, so that both refuse the same outputs and make the same bags. A sender's outputs
    are ``sender.output(state)``, its state ``sender.state``, or ``states[sender._rank]`` with
    ``states`` (a closed model's, which keeps its components' states). Each value list is refused
    (``SimulationError``) if its port is not one of the sender's output ports, if it is not a list
    or tuple, or, with ``value_types`` (type checking on), if a value is not of a type its routes
    require; each bag is passed to ``trace_output(sender, port, bag)`` if given, then sent along
    the sender's route table ``sender._routes``.

    Half of every simulation's time is spent here, so it is written for speed: no call per
    value. A bag is the sender's tuple, or a copy of its list (the sender may change its own list
    in its next transition), shared by its receivers and never changed; a second sender to the
    same port makes a ``_Bag`` that later senders extend, so that n senders into one port cost
    O(n). The receivers of a large fan-out (``_deliver_fanout``) share their inputs mapping while
    they receive alike: a broadcast to a million cells makes a few mappings, not a million.
    """
    outside = OUTSIDE
    messages = 0
    for model in senders:
        out = model.output(model.state if states is None else states[model._rank])
        if not out:
            continue
        ports = model._out_ports
        routes = model._routes
        for port, values in out.items():
            try:
                index = port.index
                foreign = ports[index] is not port  # a port of no model has index -1
            except (AttributeError, IndexError, TypeError):  # not a port at all, or one of a larger model
                foreign = True
            if foreign:
                _foreign_port(model, port)
            if type(values) is not tuple:
                # A bag the kernel merged (``_Bag``) is a list too: a closed model's input, or a
                # model relaying its inputs.
                if type(values) is not list and type(values) is not _Bag:
                    _not_a_bag(model, port, values)
                values = list(values)
            count = len(values)
            if not count:
                continue  # an empty bag is no event
            if value_types is not None:
                required = value_types.get((id(model), index))
                if required is not None:
                    check_values(model, port, values, required)
            if trace_output is not None:
                trace_output(model, port, values)
            # The route table: one destination (model, port) in the port's two slots (most
            # routes), or None and the destinations in a flat sequence of pairs.
            k = index + index
            dst = routes[k]
            if dst is None:
                dests = routes[k + 1]
                n = len(dests)
                if n > _SHARING_ROUTE_SLOTS:
                    messages += count * _deliver_fanout(dests, values, inbox)
                    continue
                if not n:
                    continue
                dst = dests[0]
                dst_port = dests[1]
            else:
                dst_port = routes[k + 1]
                n = 2
            i = 2
            while True:
                box = inbox.get(dst)
                if box is None:
                    inbox[dst] = {dst_port: values}
                elif type(box) is _SharedInputs:
                    inbox[dst] = _extended_inputs(box, dst_port, values)
                else:
                    _merge(box, dst_port, values)
                if dst is not outside:
                    messages += count
                if i == n:
                    break
                dst = dests[i]
                dst_port = dests[i + 1]
                i += 2
    return messages


def check_values(sender: Any, port: Port, values: Any, required: tuple[tuple[type, str], ...]) -> None:
    """Refuse (``SimulationError``) a value of ``values`` that is not of each type ``required`` (with
    the way that requires it) for what ``sender`` (an atomic model, or ``_RootInputs``) sends on ``port``."""
    for value_type, path in required:
        for value in values:
            if not isinstance(value, value_type):
                what = "input" if type(sender) is _RootInputs else f"model {sender.path!r} output"
                raise SimulationError(
                    f"{what} {value!r} on {port.name!r}: expected {type_name(value_type)}, on the route {path}"
                )


def resolve_value_types(routes: RouteTable, atomics: Iterable[Atomic], root_inputs: _RootInputs) -> ValueTypes:
    """The types the values sent by each of ``atomics`` and by ``root_inputs`` (into the root of
    ``routes``) must have, for ``collect`` and ``check_values``; a ``CouplingError`` if the types of
    a way disagree (``RouteTable.route_types``)."""
    senders: list[tuple[Any, Model, tuple[Port, ...], bool]] = [(atomic, atomic, atomic._out_ports, True) for atomic in atomics]
    senders.append((root_inputs, routes.root, routes.root._in_ports, False))
    value_types: ValueTypes = {}
    for sender, model, ports, is_output in senders:
        for port in ports:
            constraints: dict[type, str] = {}
            for value_type, path in routes.route_types(model, port, from_output=is_output):
                if value_type is not None:
                    constraints.setdefault(value_type, path)
            if constraints:
                value_types[(id(sender), port.index)] = tuple(constraints.items())
    return value_types


def _foreign_port(model: Any, port: Any) -> NoReturn:
    raise SimulationError(f"model {model.path!r} output on {port!r}, which is not one of its output ports")


def _not_a_bag(model: Any, port: Port, values: Any) -> NoReturn:
    raise SimulationError(f"model {model.path!r} output {values!r} on {port.name!r}: expected a list or tuple of values")


class _RootInputs:
    """The values injected at one time, sent into the root's input ports as if by a component:
    the step gathers them with the same code as the outputs of the imminent models. (A closed
    model's inputs have one too, which stands for their sender in its type checks.)"""

    __slots__ = ("state", "_out_ports", "_routes", "path")

    def __init__(self, root: Model, routes: tuple[Any, ...]) -> None:
        self.state: dict[Port, list[Any]] = {}
        self._out_ports = root._in_ports
        self._routes = routes  # a route table, as an atomic model's
        self.path = root.name

    def output(self, bags: dict[Port, list[Any]]) -> dict[Port, list[Any]]:
        return bags


class Simulator:
    """Simulates ``model`` (atomic or coupled, any depth) from ``start_time``.

    ``run(until=t)`` processes every event at a time <= t; ``run()`` runs until no event remains
    (the model is passive); ``run(max_steps=n)`` stops after n steps, ``run(stop=predicate)``
    before the first step at which ``predicate(simulator)`` is true. Calls may be repeated to go on.

    - ``tracer``, if given, receives a ``TraceRecord`` for each output and transition;
    - ``check_types`` checks every resolved route's port types once, and every value against the
      types of the ports it travels through;
    - ``output_sink``, if given, receives each ``OutputEvent`` leaving the root model, and
      ``outputs`` stays empty; otherwise they are kept in ``outputs``, at most ``max_outputs`` of
      them (a run that would keep more stops with ``SimulationError``);
    - ``max_steps_per_instant`` bounds the steps at one time: a zero-time loop raises
      ``SimulationError`` naming its models instead of running for ever.

    The simulator keeps its run state (last and next times, ranks, routes) on the models, and the
    models' states in their ``state``: a model belongs to one simulator at a time. Building a
    simulator on a model another one uses (or changing the structure of a model a simulator uses)
    ends that other simulator, which then refuses to go on; so does an exception escaping a
    model's function during a step. See "Run state, limits and errors" in ``docs/kernel.md``.
    """

    def __init__(
        self,
        model: Model,
        *,
        semantics: Semantics = Semantics.PARALLEL,
        tracer: Callable[[TraceRecord], None] | None = None,
        check_types: bool = False,
        start_time: float = 0.0,
        output_sink: Callable[[OutputEvent], None] | None = None,
        max_outputs: int | None = None,
        max_steps_per_instant: int = DEFAULT_MAX_STEPS_PER_INSTANT,
    ) -> None:
        if not isinstance(model, Model):
            raise ModelError(f"cannot simulate {model!r}: it is not a DEVS model")
        if not isinstance(semantics, Semantics):
            raise SimulationError(f"semantics must be a Semantics, got {semantics!r}")
        if not math.isfinite(start_time):
            raise SimulationError(f"start_time must be finite, got {start_time!r}")
        for name, bound in (("max_outputs", max_outputs), ("max_steps_per_instant", max_steps_per_instant)):
            if bound is not None and (not isinstance(bound, int) or isinstance(bound, bool) or bound < 1):
                raise SimulationError(f"{name} must be an integer >= 1, got {bound!r}")
        if output_sink is not None and max_outputs is not None:
            raise SimulationError("max_outputs bounds the collected outputs: it has no use with an output_sink")
        self.model = model
        self.semantics = semantics
        self.tracer = tracer
        self.check_types = check_types
        self.time = start_time
        self.outputs: list[OutputEvent] = []
        self.output_sink = output_sink
        self.max_outputs = max_outputs
        self.max_steps_per_instant = max_steps_per_instant
        self._micro_step = 0
        self._last_step_time = -INFINITY
        self._internal = self._external = self._confluent = self._messages = self._steps = 0
        self._inputs: list[tuple[float, int, Port, Any]] = []
        self._input_seq = 0
        self._running = False
        #: Why the simulator may not go on (and the exception that ended it, if one did).
        self._halted: str | None = None
        self._failure: BaseException | None = None

        models = list(iter_models(model))
        self._atomics = [m for m in models if isinstance(m, Atomic)]
        if semantics is Semantics.CLASSIC:
            for atomic in self._atomics:
                if type(atomic).requires_parallel_semantics:
                    raise SimulationError(
                        f"model {atomic.path!r} ({type(atomic).__name__}) requires Parallel DEVS semantics: "
                        "it cannot be simulated under Semantics.CLASSIC"
                    )
        claim(self, models)
        routes = RouteTable(model)
        with routes.resolving():
            for atomic in self._atomics:
                atomic._routes = routes.route_table(atomic)
            self._root_inputs = _RootInputs(model, route_table_of(routes.root_input_routes()))
        #: With check_types: for each (sender, output port index), the types its values must have.
        self._value_types: ValueTypes = {}
        if check_types:
            self._value_types = resolve_value_types(routes, self._atomics, self._root_inputs)
        # Output-free models that can run their own internal events in one call (Parallel only:
        # Classic DEVS interleaves every event with the others' by Select).
        self._batchers: set[Atomic] = set()
        if semantics is Semantics.PARALLEL:
            self._batchers = {
                atomic for atomic in self._atomics
                if getattr(type(atomic), "internal_run", None) is not None and not atomic._out_ports
            }
        # The schedule: the models due at each time (in the order they were scheduled, stale
        # entries included: a model rescheduled since, or twice), and a heap of those times.
        self._buckets: dict[float, list[Atomic]] = {}
        self._times: list[float] = []
        self._entries = 0  # in all the buckets
        # Live entries are at most one per atomic model: past this many, stale ones are dropped.
        self._entries_bound = 2 * len(self._atomics) + 64
        for rank, atomic in enumerate(self._atomics):
            atomic._rank = rank
            atomic._tn = _COLLECTED
            # A model that routes values inside itself (a closed model) checks them as this
            # simulator would, or not, as this simulator does.
            set_type_checks = getattr(type(atomic), "_set_type_checks", None)
            if set_type_checks is not None:
                set_type_checks(atomic, check_types)
        self._transition(dict.fromkeys(self._atomics), start_time, _AT_START)

    def __repr__(self) -> str:
        return f"Simulator({self.model.name!r})"

    # -- public API ------------------------------------------------------------------------------
    def inject(self, port: Port | str, value: Any, time: float) -> None:
        """Schedule ``value`` to enter the root model's input ``port`` at ``time``.

        Values injected for one time form one bag with the outputs of that time. ``time`` must
        not be before the simulator's time, nor the time of a step already run: that instant's
        transitions are done, and the value cannot join its bag.
        """
        self._check_not_halted()
        if isinstance(port, str):
            port = self.model.in_port(port)
        elif not (isinstance(port, Port) and port.is_input and self.model.owns(port)):
            raise SimulationError(f"{port!r} is not an input port of the root model {self.model.name!r}")
        if not (math.isfinite(time) and time >= self.time):
            raise SimulationError(f"input at time {time!r} on {port.name!r}: the simulation is already at {self.time}")
        if time == self._last_step_time:
            raise SimulationError(
                f"input at time {time!r} on {port.name!r}: the instant {time} has already been simulated "
                f"({self._micro_step + 1} step(s)), so the value cannot join its bag; inject it before "
                "running to that time, or at a later time"
            )
        if self.check_types:
            required = self._value_types.get((id(self._root_inputs), port.index))
            if required is not None:
                check_values(self._root_inputs, port, (value,), required)
        heapq.heappush(self._inputs, (time, self._input_seq, port, value))
        self._input_seq += 1

    @property
    def stats(self) -> SimulationStats:
        return SimulationStats(
            self._internal, self._external, self._confluent, self._messages, self._steps, self.time
        )

    @property
    def time_next(self) -> float:
        """Time of the next event (internal or injected input), infinity when none remains."""
        return min(self._next_model_time(), self._inputs[0][0] if self._inputs else INFINITY)

    def run(
        self,
        until: float = INFINITY,
        *,
        max_steps: int | None = None,
        stop: Callable[[Simulator], bool] | None = None,
    ) -> SimulationStats:
        """Process every event at a time <= ``until``, at most ``max_steps`` steps, stopping before
        a step if ``stop(self)`` is true. Only when it stops at ``until`` (every event up to it
        done) does the clock move to ``until``."""
        self._check_may_go_on()
        if until != until:
            raise SimulationError("until must be a time, got NaN")
        steps_left = math.inf if max_steps is None else max_steps
        step = self._step_parallel if self.semantics is Semantics.PARALLEL else self._step_classic
        self._running = True
        try:
            while steps_left > 0:
                t = self.time_next
                if t > until or t == INFINITY:
                    break
                if stop is not None and stop(self):
                    return self.stats
                if t == self._last_step_time:
                    self._micro_step += 1
                    if self._micro_step >= self.max_steps_per_instant:
                        self._zero_time_loop(t)
                else:
                    self._micro_step = 0
                    self._last_step_time = t
                self.time = t
                step(t, until)
                self._steps += 1
                steps_left -= 1
                if self._entries > self._entries_bound:
                    self._compact_schedule()
            else:
                return self.stats
        except BaseException as error:
            # The step may have stopped between two models' transitions: nothing consistent
            # is left to go on from.
            self._halted = f"{type(error).__name__} at time {self.time} (step {self._micro_step}): {error}"
            self._failure = error
            raise
        finally:
            self._running = False
        if until < INFINITY:
            self.time = max(self.time, until)
        return self.stats

    # -- run state -----------------------------------------------------------------------------
    def _check_not_halted(self) -> None:
        if self._halted is not None:
            raise SimulationError(
                f"this simulator of {self.model.name!r} cannot go on: {self._halted}"
            ) from self._failure

    def _check_may_go_on(self) -> None:
        self._check_not_halted()
        if self._running:
            raise SimulationError(f"the simulator of {self.model.name!r} is already running (a re-entrant call)")

    def _claim_lost(self, model: Model, reason: str) -> None:
        """Called when another simulator takes ``model``, or its structure changes (``reason``)."""
        if self._running:
            raise SimulationError(f"cannot {reason}: a simulator of {self.model.name!r} is running it")
        if self._halted is None:
            self._halted = f"{reason} after it was built"

    def _compact_schedule(self) -> None:
        """Drop the stale entries of the schedule, and all but one entry of each model."""
        buckets: dict[float, list[Atomic]] = {}
        seen: set[int] = set()
        for time_next, bucket in self._buckets.items():
            live = []
            for model in bucket:
                if model._tn == time_next and model._rank not in seen:
                    seen.add(model._rank)
                    live.append(model)
            if live:
                buckets[time_next] = live
        self._buckets = buckets
        self._times = list(buckets)
        heapq.heapify(self._times)
        self._entries = len(seen)

    # -- the step --------------------------------------------------------------------------------
    def _next_model_time(self) -> float:
        times = self._times
        buckets = self._buckets
        while times:
            time_next = times[0]
            bucket = buckets[time_next]
            for model in bucket:
                if model._tn == time_next:
                    return time_next
            # Every model of that time was rescheduled since.
            heapq.heappop(times)
            del buckets[time_next]
            self._entries -= len(bucket)
        return INFINITY

    def _step_parallel(self, t: float, until: float) -> None:
        imminent: list[Any] = []
        times = self._times
        if times and times[0] == t:
            heapq.heappop(times)
            bucket = self._buckets.pop(t)
            self._entries -= len(bucket)
            collected = _COLLECTED
            for model in bucket:
                if model._tn == t:
                    model._tn = collected  # a second entry for it is now stale
                    imminent.append(model)
            imminent.sort(key=_rank_of)  # Select order
        inbox: dict[Any, Any] = dict.fromkeys(imminent)
        if self._inputs and self._inputs[0][0] == t:
            self._collect([*imminent, self._take_inputs(t)], t, inbox)
        else:
            self._collect(imminent, t, inbox)
        if OUTSIDE in inbox:
            self._emit_root_outputs(t, inbox.pop(OUTSIDE))
        deferred = self._transition(inbox, t)
        if deferred:
            self._run_batches(deferred, t, until)

    def _step_classic(self, t: float, until: float) -> None:
        inbox: dict[Any, Any] = {}
        if self._next_model_time() == t:
            # The first by Select of the models due: a scan of that time's models, as Classic
            # DEVS fires one model per step.
            model = min((m for m in self._buckets[t] if m._tn == t), key=_rank_of)
            model._tn = _COLLECTED
            inbox[model] = None
            self._collect([model], t, inbox)
        else:
            self._collect([self._take_inputs(t)], t, inbox)
        if OUTSIDE in inbox:
            self._emit_root_outputs(t, inbox.pop(OUTSIDE))
        self._transition(inbox, t)

    def _take_inputs(self, t: float) -> _RootInputs:
        """The values injected for time ``t``, as the output of the root's inputs."""
        inputs = self._inputs
        bags: dict[Port, list[Any]] = {}
        while inputs and inputs[0][0] == t:
            _, _, port, value = heapq.heappop(inputs)
            bags.setdefault(port, []).append(value)
        self._root_inputs.state = bags
        return self._root_inputs

    def _collect(self, senders: list[Any], t: float, inbox: dict[Any, Any]) -> None:
        """Deliver the outputs of ``senders`` into ``inbox`` (``collect``)."""
        trace_output = None
        if self.tracer is not None:
            trace_output = functools.partial(self._trace_output, t)
        value_types = self._value_types if self.check_types else None
        self._messages += collect(senders, None, inbox, value_types, trace_output)

    def _transition(self, inbox: dict[Any, Any], t: float, given: _Given | None = None) -> list[Atomic]:
        """Every model in ``inbox`` takes its transition at ``t`` and is scheduled; returns the
        output-free imminent models left to ``_run_batches``.

        ``inbox[model]`` is None for an imminent model without input (internal transition), or
        its bags for a receiver (confluent if imminent, else external). With ``given``, every
        model's state is known already (the start, a batch run): then it is only scheduled.
        """
        buckets = self._buckets
        times = self._times
        heappush = heapq.heappush
        tracer = self.tracer
        batchers = self._batchers
        # The rare cases, looked at only for a model without input, with one test.
        special = given is not None or bool(batchers)
        collected = _COLLECTED
        deferred: list[Atomic] = []
        internal = confluent = external = scheduled = 0
        for model, x in inbox.items():
            if x is None:
                if special and (given is not None or model in batchers):
                    if given is None:
                        deferred.append(model)
                        continue
                    state = model.state
                    internal += given.count
                    if tracer is not None and given.count:
                        self._trace(t, TraceKind.INTERNAL, model.path, f"{given.count} internal transitions from {given.start}")
                else:
                    state = model.delta_int(model.state)
                    internal += 1
                    if tracer is not None:
                        self._trace(t, TraceKind.INTERNAL, model.path, state)
            elif model._tn == collected:
                state = model.delta_conf(model.state, x)
                confluent += 1
                if tracer is not None:
                    self._trace(t, TraceKind.CONFLUENT, model.path, state)
            else:
                state = model.delta_ext(model.state, t - model._tl, x)
                external += 1
                if tracer is not None:
                    self._trace(t, TraceKind.EXTERNAL, model.path, state)
            if state is None:
                self._no_state(model)
            sigma = model.ta(state)
            time_next = t + sigma
            # One test for the usual case, a clock that moves: then sigma is positive, not NaN.
            if not (time_next > t or sigma == 0.0):
                self._bad_sigma(model, t, sigma)
            model.state = state
            model._tl = t
            if time_next < INFINITY:
                model._tn = time_next
                bucket = buckets.get(time_next)
                if bucket is None:
                    buckets[time_next] = [model]
                    heappush(times, time_next)
                else:
                    bucket.append(model)
                scheduled += 1
            else:
                model._tn = INFINITY  # one shared float for every passive model
        self._internal += internal
        self._confluent += confluent
        self._external += external
        self._entries += scheduled
        return deferred

    def _run_batches(self, models: list[Atomic], t: float, until: float) -> None:
        """Let output-free models run every internal event before anything else happens."""
        limit = min(self._next_model_time(), self._inputs[0][0] if self._inputs else INFINITY)
        if until < INFINITY:
            limit = min(limit, math.nextafter(until, INFINITY))
        # Another event at this very time: the model may still run its events at t, all of them
        # internal and before any input, which is what its confluent transitions would do.
        limit = max(limit, math.nextafter(t, INFINITY))
        for model in models:
            state, t_last, count = model.internal_run(model.state, t, limit)  # type: ignore[attr-defined]
            if not (t <= t_last < limit) or count < 1:
                raise SimulationError(
                    f"model {model.path!r}: internal_run from {t} before {limit} returned last time "
                    f"{t_last} after {count} transitions"
                )
            model.state = state
            self._transition({model: None}, t_last, _Given(count, t))
            # Nothing else happens before t_last: the clock has reached it, and no input may be
            # injected before it any more.
            self.time = max(self.time, t_last)

    def _emit_root_outputs(self, t: float, box: dict[Port, list[Any]]) -> None:
        sink = self.output_sink
        if sink is not None:
            for port, bag in box.items():
                for value in bag:
                    sink(OutputEvent(t, port.name, value))
            return
        outputs = self.outputs
        outputs.extend(OutputEvent(t, port.name, value) for port, bag in box.items() for value in bag)
        if self.max_outputs is not None and len(outputs) > self.max_outputs:
            del outputs[self.max_outputs :]
            raise SimulationError(
                f"the root model {self.model.name!r} output more than max_outputs = {self.max_outputs} "
                f"values by time {t}: the first {self.max_outputs} are kept in outputs; give an "
                "output_sink to stream them, or a larger max_outputs"
            )

    # -- errors found while stepping -----------------------------------------------------------
    @staticmethod
    def _no_state(model: Atomic) -> None:
        raise ModelError(
            f"model {model.path!r} ({type(model).__name__}): a transition returned None as state "
            "(or the model has no initial state)"
        )

    @staticmethod
    def _bad_sigma(model: Atomic, t: float, sigma: Any) -> None:
        if sigma > 0.0:
            raise SimulationError(
                f"model {model.path!r}: time advance {sigma!r} at time {t!r} does not advance the clock "
                f"({t!r} + {sigma!r} == {t!r} in floating point); use a larger time advance, or 0 for "
                "an immediate event"
            )
        raise SimulationError(f"model {model.path!r}: ta returned {sigma!r}, it must be >= 0")

    def _zero_time_loop(self, t: float) -> None:
        paths = sorted({model.path for model in self._buckets.get(t, ()) if model._tn == t})
        shown = ", ".join(repr(path) for path in paths[:10]) + (f" and {len(paths) - 10} more" if len(paths) > 10 else "")
        raise SimulationError(
            f"{self._micro_step} steps at time {t} (max_steps_per_instant = {self.max_steps_per_instant}): "
            f"a zero-time loop; the models due at that time are {shown or 'none (only injected inputs)'}"
        )

    def _trace_output(self, t: float, sender: Any, port: Port, values: Any) -> None:
        if sender is self._root_inputs:
            for value in values:
                self._trace(t, TraceKind.INPUT, sender.path, (port.name, value))
        else:
            self._trace(t, TraceKind.OUTPUT, sender.path, (port.name, list(values)))

    def _trace(self, t: float, kind: TraceKind, model: str, detail: Any) -> None:
        if self.tracer is not None:
            self.tracer(TraceRecord(t, self._micro_step, kind, model, detail))


class TraceRecorder:
    """A tracer that keeps every record, for debugging and golden tests."""

    def __init__(self) -> None:
        self.records: list[TraceRecord] = []

    def __call__(self, record: TraceRecord) -> None:
        self.records.append(record)

    def lines(self) -> list[str]:
        return [record.format() for record in self.records]
