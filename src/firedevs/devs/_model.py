"""Atomic and coupled Parallel DEVS models.

Memory layout, because grids hold millions of models:
- ports declared in a class body are shared by all its instances;
- a coupling is stored once, on its source, in a *link table*: ``_out_links`` of a component (the
  IC and EOC of its parent) and ``_in_links`` of a coupled model (its EIC) hold two slots per port,
  ``table[2 k]`` and ``table[2 k + 1]`` for port k (see `port_links`):
  - ``dst_model, dst_port`` for a port with one coupling, packed in the table (no tuple per coupling);
  - ``None, (dst_model, dst_port, dst_model, dst_port, ...)`` for several (a list past
    ``_SMALL_FANOUT``, which grows in place), and ``None, ()`` for none;
  - ``None, relay`` for a port whose one coupling goes to an output port of the parent (an EOC):
    the `_Relay` of that port, one per parent output port, shared by every component coupled to it
    alone. The simulator writes the port's resolved route into the relay, so that the link table of
    a flat grid's cells is their route table too (``docs/kernel.md``, "Memory").
  The tables of the models of one class start as one shared tuple.
"""

from __future__ import annotations

import enum
import math
import weakref
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Any, NamedTuple

from firedevs.devs._ports import Direction, NamedPort, Port, port_array_class, type_name
from firedevs.errors import CouplingError, ModelError

INFINITY = math.inf
#: The two slots of a port without couplings in a link table.
_UNCONNECTED = (None, ())

def time_until(now: float, target: float) -> float:
    """A time advance that lands exactly on the absolute time ``target`` from ``now``.

    The simulator schedules a model at ``now + ta``; in floating point ``now + (target - now)`` can
    miss ``target`` by a unit in the last place. A model that knows its absolute schedule (and the
    absolute time of its last transition) uses this so that its events happen at those very times.
    """
    if target == INFINITY:
        return INFINITY
    sigma = max(target - now, 0.0)
    while now + sigma > target and sigma > 0.0:
        sigma = math.nextafter(sigma, -INFINITY)
    while now + sigma < target:
        sigma = math.nextafter(sigma, INFINITY)
    return sigma


def step_toward(now: float, target: float) -> float:
    """A time advance from ``now`` toward the absolute time ``target``: ``time_until``'s when
    ``now + ta`` lands on ``target``, else one to the float just before ``target``, from which
    ``time_until`` lands on it.

    No float time advance reaches some targets from some times: when ``target - now`` is in
    ``target``'s binade and ``now`` has a bit half a unit in the last place (ulp) of ``target``, every
    sum is a rounding tie and lands on an even last bit only (from 37.58365992214872,
    119.90356542308415 is missed and ...416 met). A model whose events must happen at their exact
    times takes a silent internal transition at ``now + step_toward(now, target)`` when that is not
    ``target`` (its output empty, its state unchanged but for its clock), one ulp before it, then
    lands on ``target``: the float before an odd last bit is even, and one ulp is an exact difference.
    """
    sigma = time_until(now, target)
    if sigma == INFINITY or now + sigma == target:
        return sigma
    before = math.nextafter(target, -INFINITY)
    if now < before:
        step = time_until(now, before)
        if now + step == before and before + time_until(before, target) == target:
            return step
    return sigma  # not met in two steps either (a negative now far below target): one ulp late


#: What ``delta_ext`` and ``delta_conf`` receive: each input port with its bag of values (a list
#: or tuple; the bags and the mapping itself may be shared with other receivers: read them, do not
#: change them).
Inputs = Mapping[Port, Sequence[Any]]
#: What ``output`` returns: each output port with its bag (a list or tuple) of values.
Outputs = Mapping[Port, Sequence[Any]]


def _collect_class_ports(cls: type) -> tuple[tuple[Port, ...], tuple[Port, ...]]:
    """The ports of ``cls``: those inherited from its one port-declaring base, then its own."""
    inherited_in: tuple[Port, ...] = ()
    inherited_out: tuple[Port, ...] = ()
    for base in cls.__bases__:
        base_in = getattr(base, "_class_in_ports", ())
        base_out = getattr(base, "_class_out_ports", ())
        if not (base_in or base_out):
            continue
        if (inherited_in or inherited_out) and (base_in, base_out) != (inherited_in, inherited_out):
            raise ModelError(f"{cls.__name__}: ports inherited from two bases would share indices")
        inherited_in, inherited_out = base_in, base_out
    in_ports, out_ports = list(inherited_in), list(inherited_out)
    for attribute, value in vars(cls).items():
        if not isinstance(value, Port) or value in in_ports or value in out_ports:
            continue
        if value.owner is not None:
            raise ModelError(f"{cls.__name__}.{attribute}: port already declared by {value.owner!r}")
        value.owner = cls
        ports = in_ports if value.is_input else out_ports
        value.index = len(ports)
        ports.append(value)
    for ports, direction in ((in_ports, "input"), (out_ports, "output")):
        names = [port.name for port in ports]
        duplicates = sorted({name for name in names if names.count(name) > 1})
        if duplicates:
            raise ModelError(f"{cls.__name__}: duplicate {direction} port names {duplicates}")
    return tuple(in_ports), tuple(out_ports)


class Model:
    """What atomic and coupled models share: a name, a parent, ports and outgoing couplings."""

    # ``_claim``: a weak reference to the simulator (or other holder) that uses the model, see claim().
    __slots__ = ("name", "parent", "_in_ports", "_out_ports", "_out_links", "_claim")

    _class_in_ports: tuple[Port, ...] = ()
    _class_out_ports: tuple[Port, ...] = ()
    _class_out_links: tuple[Any, ...] = ()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._class_in_ports, cls._class_out_ports = _collect_class_ports(cls)
        cls._class_out_links = _UNCONNECTED * len(cls._class_out_ports)

    def __init__(self, name: str) -> None:
        if not isinstance(name, str) or not name:
            raise ModelError(f"a model name must be a non-empty string, got {name!r}")
        self.name = name
        self.parent: Coupled | None = None
        self._claim: weakref.ref[Any] | None = None
        cls = type(self)
        self._in_ports = cls._class_in_ports
        self._out_ports = cls._class_out_ports
        self._out_links = cls._class_out_links

    # -- ports ---------------------------------------------------------------------------------
    @property
    def in_ports(self) -> tuple[Port, ...]:
        return self._in_ports

    @property
    def out_ports(self) -> tuple[Port, ...]:
        return self._out_ports

    def add_in_port(self, name: str, value_type: type | None = None) -> Port:
        """Add an input port to this model instance only."""
        return self._add_port(Direction.IN, name, value_type)

    def add_out_port(self, name: str, value_type: type | None = None) -> Port:
        """Add an output port to this model instance only."""
        return self._add_port(Direction.OUT, name, value_type)

    def add_in_ports(self, prefix: str, count: int, value_type: type | None = None) -> tuple[Port, ...]:
        """Add ``count`` input ports ``prefix0``, ``prefix1``, ... in one step (a port array)."""
        return self._add_port_array(Direction.IN, prefix, count, value_type)

    def add_out_ports(self, prefix: str, count: int, value_type: type | None = None) -> tuple[Port, ...]:
        """Add ``count`` output ports ``prefix0``, ``prefix1``, ... in one step (a port array, for a
        model that answers each of many models on its own port)."""
        return self._add_port_array(Direction.OUT, prefix, count, value_type)

    def _add_port_array(self, direction: Direction, prefix: str, count: int, value_type: type | None) -> tuple[Port, ...]:
        if self._claim is not None:  # used by a simulator
            self._changing(f"add {direction.value}put ports {prefix}...")
        if not isinstance(prefix, str) or not prefix or prefix[-1].isdigit():
            raise ModelError(f"model {self.name!r}: a port array prefix must be a name not ending in a digit")
        existing = self._in_ports if direction is Direction.IN else self._out_ports
        if any(port.name.startswith(prefix) for port in existing):
            raise ModelError(f"model {self.name!r} already has {direction.value}put ports named {prefix!r}...")
        first = len(existing)
        array = port_array_class(self, direction, value_type, prefix, first)
        added = [array(index) for index in range(first, first + count)]
        if direction is Direction.IN:
            self._in_ports = existing + tuple(added)
            self._on_in_ports_added(count)
        else:
            self._out_ports = existing + tuple(added)
            self._out_links = _extended(self._out_links, count)
        return tuple(added)

    def _add_port(self, direction: Direction, name: str, value_type: type | None) -> Port:
        if self._claim is not None:  # used by a simulator
            self._changing(f"add an {direction.value}put port {name!r}")
        if not isinstance(name, str) or not name:
            raise ModelError(f"model {self.name!r}: a port name must be a non-empty string")
        existing = self._in_ports if direction is Direction.IN else self._out_ports
        if any(port.name == name for port in existing):
            raise ModelError(f"model {self.name!r} already has an {direction.value}put port {name!r}")
        port = NamedPort(direction, value_type, name)
        port.owner = self
        port.index = len(existing)
        if direction is Direction.IN:
            self._in_ports = existing + (port,)
            self._on_in_ports_added(1)
        else:
            self._out_ports = existing + (port,)
            self._out_links = _extended(self._out_links, 1)
        return port

    def _on_in_ports_added(self, count: int) -> None:
        """Hook for coupled models, which keep EIC per input port."""

    def _changing(self, change: str) -> None:
        """Tell the holder of this model (see ``claim``), if it is alive, that its structure changes."""
        holder = None if self._claim is None else self._claim()
        if holder is not None:
            holder._claim_lost(self, f"{change} to model {self.path!r}")

    def in_port(self, name: str) -> Port:
        """The input port called ``name``."""
        return self._find_port(self._in_ports, name, "input")

    def out_port(self, name: str) -> Port:
        """The output port called ``name``."""
        return self._find_port(self._out_ports, name, "output")

    def _find_port(self, ports: tuple[Port, ...], name: str, direction: str) -> Port:
        for port in ports:
            if port.name == name:
                return port
        known = [port.name for port in ports]
        raise CouplingError(f"model {self.name!r} has no {direction} port {name!r} (it has {known})")

    def owns(self, port: Port) -> bool:
        """Whether ``port`` is one of this model's ports."""
        ports = self._in_ports if port.is_input else self._out_ports
        return 0 <= port.index < len(ports) and ports[port.index] is port

    @property
    def path(self) -> str:
        """The model's full name from the root, parts joined by dots."""
        parts = [self.name]
        model = self.parent
        while model is not None:
            parts.append(model.name)
            model = model.parent
        return ".".join(reversed(parts))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


class Atomic(Model):
    """A Parallel DEVS atomic model.

    Subclasses define the state's time advance and transitions as functions of the state,
    Cadmium-style: each takes the current state and returns the next one (it may be the same
    object, changed in place, but must not be None), and ``output`` reads the state without
    changing it. The simulator keeps the current state in ``self.state``.

    - ``ta(s)``: time until the next internal event (``INFINITY`` to passivate);
    - ``delta_int(s)``: the internal transition;
    - ``delta_ext(s, e, x)``: the external transition, ``e`` the time elapsed since the last
      transition and ``x`` a mapping from input port to the bag (list) of values received;
    - ``delta_conf(s, x)``: the confluent transition, when inputs arrive at the time of an internal
      event; by default ``delta_ext(delta_int(s), 0, x)`` as in the spec;
    - ``output(s)``: the output bags (port -> list or tuple of values) just before ``delta_int``.

    A model with no output ports may also define ``internal_run`` (see ``docs/kernel.md``).
    Declare ``__slots__`` in subclasses that are instantiated by the million. A class whose
    behaviour needs Parallel DEVS (bags of simultaneous inputs, confluent transitions) sets
    ``requires_parallel_semantics = True``, and the simulator refuses it under Classic DEVS.
    """

    requires_parallel_semantics: bool = False

    __slots__ = ("state", "_tl", "_tn", "_rank", "_routes")

    def __init__(self, name: str, state: Any = None) -> None:
        super().__init__(name)
        self.state = state
        self._tl = 0.0
        self._tn = INFINITY
        self._rank = 0
        self._routes: tuple[Any, ...] | list[Any] = ()  # the route table (see _routing), set by the simulator

    def ta(self, s: Any) -> float:
        raise ModelError(f"atomic model {self.name!r} ({type(self).__name__}) defines no ta")

    def delta_int(self, s: Any) -> Any:
        raise ModelError(f"atomic model {self.name!r} ({type(self).__name__}) defines no delta_int")

    def delta_ext(self, s: Any, e: float, x: Inputs) -> Any:
        raise ModelError(f"atomic model {self.name!r} ({type(self).__name__}) defines no delta_ext")

    def delta_conf(self, s: Any, x: Inputs) -> Any:
        return self.delta_ext(self.delta_int(s), 0.0, x)

    def output(self, s: Any) -> Outputs:
        return {}

    @property
    def time_last(self) -> float:
        """Time of the model's last transition in the current simulation."""
        return self._tl

    @property
    def time_next(self) -> float:
        """Time of the model's next internal event in the current simulation."""
        return self._tn


class CouplingKind(enum.Enum):
    """The three kinds of coupling of a DEVS coupled model."""

    EIC = "external input"
    IC = "internal"
    EOC = "external output"


class Coupling(NamedTuple):
    """One coupling, for introspection: ``(src, src_port) -> (dst, dst_port)``."""

    kind: CouplingKind
    src: Model
    src_port: Port
    dst: Model
    dst_port: Port


_SMALL_FANOUT = 8


class _Relay(list):  # type: ignore[type-arg]
    """The coupling of a component's output port to the output port ``port`` of its parent ``model``
    (an EOC), one object shared by every component whose port has that coupling alone. The list is
    run state: the route that a simulator resolved for it (flat pairs, as in a route table)."""

    __slots__ = ("model", "port")

    def __init__(self, model: Model, port: Port) -> None:
        super().__init__()
        self.model = model
        self.port = port


def port_links(table: tuple[Any, ...] | list[Any], index: int) -> tuple[Any, ...] | list[Any]:
    """The couplings of port ``index`` in a link table (see the module docstring), as a flat
    sequence ``(dst, dst_port, dst, dst_port, ...)``: a tuple, or the list of a large fan-out."""
    head = table[2 * index]
    tail = table[2 * index + 1]
    if head is not None:
        return (head, tail)
    if type(tail) is _Relay:
        # The relay's coupling, never its contents: those are the route the last simulator resolved.
        return (tail.model, tail.port)
    return tail  # type: ignore[no-any-return]


def _link_contains(links: tuple[Any, ...] | list[Any], model: Model, port: Port) -> bool:
    index = 0
    while True:
        try:
            index = links.index(model, index)
        except ValueError:
            return False
        if index % 2 == 0 and links[index + 1] is port:
            return True
        index += 1


class Coupled(Model):
    """A Parallel DEVS coupled model: components, EIC, IC, EOC and a Select priority.

    Couplings are checked as they are made. ``Select`` is the order of ``set_priority``
    (insertion order by default): simultaneous outputs enter bags in that order, traces list
    transitions in that order, and the Classic DEVS semantics pick the first imminent by it.
    """

    __slots__ = ("_components", "_in_links", "_relays", "__dict__")

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._components: dict[str, Model] = {}
        self._in_links: tuple[Any, ...] | list[Any] = _UNCONNECTED * len(self._in_ports)
        self._relays: dict[int, _Relay] = {}  # by output port index

    def _on_in_ports_added(self, count: int) -> None:
        self._in_links = _extended(self._in_links, count)

    # -- components ----------------------------------------------------------------------------
    def add_component(self, model: Model) -> Model:
        """Add ``model`` as a component; returns it."""
        if self._claim is not None:  # used by a simulator
            self._changing(f"add a component {getattr(model, 'name', model)!r}")
        if not isinstance(model, Model):
            raise ModelError(f"coupled model {self.name!r}: {model!r} is not a DEVS model")
        if model.parent is not None:
            raise ModelError(
                f"coupled model {self.name!r}: {model.name!r} is already a component of "
                f"{model.parent.name!r}"
            )
        if model is self:
            raise ModelError(f"coupled model {self.name!r} cannot contain itself")
        if model.name in self._components:
            raise ModelError(f"coupled model {self.name!r} already has a component named {model.name!r}")
        self._components[model.name] = model
        model.parent = self
        return model

    def add_components(self, *models: Model) -> None:
        for model in models:
            self.add_component(model)

    @property
    def components(self) -> tuple[Model, ...]:
        """The components, in Select order."""
        return tuple(self._components.values())

    def component(self, name: str) -> Model:
        try:
            return self._components[name]
        except KeyError:
            raise ModelError(f"coupled model {self.name!r} has no component {name!r}") from None

    def set_priority(self, names: Sequence[str]) -> None:
        """Select: the priority of components among simultaneous events, highest first."""
        if self._claim is not None:  # used by a simulator
            self._changing("change the priority of components")
        if sorted(names) != sorted(self._components) or len(set(names)) != len(names):
            raise ModelError(
                f"coupled model {self.name!r}: the priority must name each component once, "
                f"got {list(names)} for components {list(self._components)}"
            )
        self._components = {name: self._components[name] for name in names}

    # -- couplings -----------------------------------------------------------------------------
    def connect(self, src: Model | str, src_port: Port | str, dst: Model | str, dst_port: Port | str) -> None:
        """Couple ``src.src_port`` to ``dst.dst_port``; ``self`` as ``src`` makes an EIC,
        ``self`` as ``dst`` an EOC, two components an IC. Models and ports may be given by name."""
        if self._claim is not None:  # used by a simulator
            self._changing("add a coupling")
        src_model = self._member(src)
        dst_model = self._member(dst)
        from_self, to_self = src_model is self, dst_model is self
        # An EIC leaves an input port of self; everything else leaves an output port.
        sp = self._port_of(src_model, src_port, want_input=from_self, role="source")
        dp = self._port_of(dst_model, dst_port, want_input=not to_self, role="destination")
        where = f"coupled model {self.name!r}: {src_model.name}.{sp.name} -> {dst_model.name}.{dp.name}"
        if from_self and to_self:
            raise CouplingError(f"{where}: an input may not feed an output of the same coupled model directly")
        if src_model is dst_model:
            raise CouplingError(f"{where}: a component may not be coupled to itself")
        if sp.value_type is not None and dp.value_type is not None and not issubclass(sp.value_type, dp.value_type):
            raise CouplingError(
                f"{where}: type mismatch, {type_name(sp.value_type)} values cannot enter a port "
                f"of type {type_name(dp.value_type)}"
            )
        self._add_link(self if from_self else src_model, from_self, sp.index, dst_model, dp, where)

    def _add_link(self, owner: Model, eic: bool, index: int, dst: Model, dst_port: Port, where: str) -> None:
        # One coupling is packed in the table (an EOC as the parent port's shared relay); small
        # fan-outs are compact tuples, checked for duplicates here; past _SMALL_FANOUT destinations a
        # port's links become a list that grows in place, so that a broadcast to n models costs O(n),
        # and its duplicates are found when a simulator resolves the routes.
        table = owner._in_links if eic else owner._out_links  # type: ignore[attr-defined]
        links = port_links(table, index)
        if type(links) is list:
            links += (dst, dst_port)
            return
        if _link_contains(links, dst, dst_port):
            raise CouplingError(f"{where}: this coupling already exists")
        if not links:
            slots: tuple[Any, Any] = (None, self._relay(dst_port)) if dst is self else (dst, dst_port)
        elif len(links) < 2 * _SMALL_FANOUT:
            slots = (None, (*links, dst, dst_port))
        else:
            slots = (None, [*links, dst, dst_port])
        if eic:
            self._in_links = _replace(self._in_links, index, slots)
        else:
            owner._out_links = _replace(owner._out_links, index, slots)

    def _relay(self, port: Port) -> _Relay:
        """The shared coupling to this model's output ``port``."""
        relay = self._relays.get(port.index)
        if relay is None:
            relay = self._relays[port.index] = _Relay(self, port)
        return relay

    def _member(self, model: Model | str) -> Model:
        if isinstance(model, str):
            return self if model == self.name and model not in self._components else self.component(model)
        if model is self or (isinstance(model, Model) and model.parent is self):
            return model
        name = getattr(model, "name", model)
        raise CouplingError(f"coupled model {self.name!r}: {name!r} is neither itself nor one of its components")

    def _port_of(self, model: Model, port: Port | str, *, want_input: bool, role: str) -> Port:
        direction = "input" if want_input else "output"
        if isinstance(port, str):
            return model.in_port(port) if want_input else model.out_port(port)
        if not isinstance(port, Port):
            raise CouplingError(f"coupled model {self.name!r}: {port!r} is not a port")
        if port.is_input != want_input:
            raise CouplingError(
                f"coupled model {self.name!r}: wrong direction, the {role} {model.name}.{port.name} "
                f"must be an {direction} port"
            )
        if not model.owns(port):
            raise CouplingError(f"coupled model {self.name!r}: model {model.name!r} has no {direction} port {port.name!r}")
        return port

    def couplings(self) -> Iterator[Coupling]:
        """Every coupling of this model: EIC, then IC and EOC by source component."""
        for port in self._in_ports:
            for dst, dst_port in _pairs(port_links(self._in_links, port.index)):
                yield Coupling(CouplingKind.EIC, self, port, dst, dst_port)
        for component in self._components.values():
            for port in component._out_ports:
                for dst, dst_port in _pairs(port_links(component._out_links, port.index)):
                    kind = CouplingKind.EOC if dst is self else CouplingKind.IC
                    yield Coupling(kind, component, port, dst, dst_port)


def _pairs(links: tuple[Any, ...] | list[Any]) -> Iterator[tuple[Any, Any]]:
    iterator = iter(links)
    return zip(iterator, iterator)


#: Link tables (and the route tables shared with them) of models with more output ports than this are
#: lists, changed in place (a port array's model); smaller ones are tuples, shared until changed.
SMALL_TABLE_PORTS = 64


def _extended(table: tuple[Any, ...] | list[Any], count: int) -> tuple[Any, ...] | list[Any]:
    """The link table ``table`` with ``count`` unconnected ports more."""
    if type(table) is list:
        table.extend(_UNCONNECTED * count)
        return table
    return table + _UNCONNECTED * count


def _replace(table: tuple[Any, ...] | list[Any], index: int, slots: tuple[Any, Any]) -> tuple[Any, ...] | list[Any]:
    """The link table ``table`` with the two slots of port ``index`` set to ``slots``: a new tuple
    for the few ports of most models (a shared tuple is never changed), in place in a list for a
    model with a port array."""
    k = 2 * index
    if type(table) is list:
        table[k : k + 2] = slots
        return table
    if len(table) > 2 * SMALL_TABLE_PORTS:
        changed = list(table)
        changed[k : k + 2] = slots
        return changed
    return table[:k] + slots + table[k + 2 :]


def iter_atomics(model: Model) -> Iterator[Atomic]:
    """Every atomic model below ``model`` (itself if atomic), depth first in Select order."""
    stack = [model]
    while stack:
        current = stack.pop()
        if isinstance(current, Atomic):
            yield current
        elif isinstance(current, Coupled):
            stack.extend(reversed(current._components.values()))
        else:
            raise ModelError(f"{current!r} is neither an atomic nor a coupled model")


def iter_models(model: Model) -> Iterator[Model]:
    """Every model in the hierarchy of ``model``, itself first, depth first in Select order."""
    stack = [model]
    while stack:
        current = stack.pop()
        if isinstance(current, Coupled):
            stack.extend(reversed(current._components.values()))
        elif not isinstance(current, Atomic):
            raise ModelError(f"{current!r} is neither an atomic nor a coupled model")
        yield current


def claim(holder: Any, models: Iterable[Model]) -> None:
    """Make ``holder`` (a simulator, or anything that keeps run state on ``models``) their user.

    A model has one user at a time, held by a weak reference (a user that is gone holds nothing).
    The previous live user of each model, and later the user of a model whose structure changes
    (a component, coupling, port or priority added or changed), is told by a call of its
    ``_claim_lost(model, reason)``, once per model: it may raise to refuse (a running simulator
    does), else it must stop using its models. ``holder`` must support weak references.
    """
    models = list(models)
    reference = weakref.ref(holder)
    previous: dict[int, tuple[Any, Model]] = {}
    for model in models:
        user = None if model._claim is None else model._claim()
        if user is not None and user is not holder:
            previous.setdefault(id(user), (user, model))
    for user, model in previous.values():
        user._claim_lost(model, f"use model {model.path!r} in another {holder!r}")
    for model in models:
        model._claim = reference
