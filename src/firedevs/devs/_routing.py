"""Direct connection: a hierarchy's couplings resolved into routes between its atomic models.

A route from an atomic output port is a flat tuple ``(dst, dst_port, dst, dst_port, ...)`` of the
atomic input ports it reaches through any depth of EOC, IC and EIC; ``OUTSIDE`` as ``dst`` marks an
output port of the root. Resolving costs one visit per coupling: what a coupled port reaches is
resolved once and shared.

The simulator keeps an atomic model's routes in a *route table* laid out as its link table (two
slots per port, ``firedevs.devs._model``): ``dst, dst_port`` for a route to one input port, else
``None`` and the flat route (``()`` for none). When every coupling of a model already goes to an
atomic input port, or alone to an output port of its parent (whose relay then holds the route),
its link table is its route table, shared rather than copied: the cells of a flat grid hold no
routes of their own.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from typing import Any

from firedevs.devs._model import SMALL_TABLE_PORTS, Atomic, Coupled, Model, _pairs, _Relay, port_links
from firedevs.devs._ports import Port, type_name
from firedevs.errors import CouplingError

#: The destination "model" of a route that leaves the root model.
OUTSIDE = object()


def route_table_of(routes: tuple[tuple[Any, ...], ...]) -> tuple[Any, ...]:
    """Routes by port index, laid out as a route table (see the module docstring)."""
    table: list[Any] = []
    for route in routes:
        table += (route[0], route[1]) if len(route) == 2 else (None, route)
    return tuple(table)


def _depth(root: Model) -> int:
    deepest, stack = 0, [(root, 1)]
    while stack:
        model, level = stack.pop()
        deepest = max(deepest, level)
        if isinstance(model, Coupled):
            stack.extend((component, level + 1) for component in model._components.values())
    return deepest


@contextlib.contextmanager
def _recursion_for(root: Model) -> Iterator[None]:
    """Routes are resolved recursively, a few frames per level: make room for any depth."""
    needed = 4 * _depth(root) + 200
    previous = sys.getrecursionlimit()
    sys.setrecursionlimit(max(previous, needed))
    try:
        yield
    finally:
        sys.setrecursionlimit(previous)


class RouteTable:
    """Routes inside ``root`` (an atomic or coupled model). Use it within ``resolving()``."""

    def __init__(self, root: Model) -> None:
        self.root = root
        self._out: dict[tuple[int, int], tuple[Any, ...]] = {}
        self._in: dict[tuple[int, int], tuple[Any, ...]] = {}
        # Equal routes made for different atomics (several destinations each) are stored once.
        self._interned: dict[tuple[Any, ...], tuple[Any, ...]] = {}
        # The relays given their route while this table made route tables.
        self._filled: set[int] = set()

    def resolving(self) -> contextlib.AbstractContextManager[None]:
        """A context in which routes of a hierarchy of any depth can be resolved."""
        return _recursion_for(self.root)

    def from_output(self, source: Model, port: Port) -> tuple[Any, ...]:
        """Atomic input ports (and root outputs) reached from ``source``'s output ``port``."""
        if source is self.root:
            return (OUTSIDE, port)
        key = (id(source), port.index)
        cached = self._out.get(key)
        if cached is not None:
            return cached
        declared = port_links(source._out_links, port.index)
        _check_unique(declared, source, port)
        if len(declared) == 2:
            # One coupling: its destination's route, shared rather than copied.
            resolved = self._reached(source, declared[0], declared[1])
        else:
            flat: list[Any] = []
            for dst, dst_port in _pairs(declared):
                flat.extend(self._reached(source, dst, dst_port))
            # A flat grid's routes are its declared couplings: share them rather than copy.
            same = len(flat) == len(declared) and all(a is b for a, b in zip(flat, declared))
            if same:
                resolved = declared
            else:
                resolved = tuple(flat)
                if isinstance(source, Atomic):
                    return self._interned.setdefault(resolved, resolved)
        if not isinstance(source, Atomic):
            self._out[key] = resolved
        return resolved

    def _reached(self, source: Model, dst: Model, dst_port: Port) -> tuple[Any, ...]:
        """The route of one coupling of ``source`` to ``dst.dst_port``."""
        if dst is source.parent:
            return self.from_output(dst, dst_port)
        if isinstance(dst, Atomic):
            return (dst, dst_port)
        return self.from_input(dst, dst_port)

    def from_input(self, model: Model, port: Port) -> tuple[Any, ...]:
        """Atomic input ports reached from ``model``'s input ``port`` (itself, if atomic)."""
        if isinstance(model, Atomic):
            return (model, port)
        assert isinstance(model, Coupled)
        declared = port_links(model._in_links, port.index)
        if all(isinstance(dst, Atomic) for dst in declared[::2]):
            # One level down to atomic models: the declared EIC is the route, shared (the list of a
            # broadcast too). Not memoised, so that a port array of a million such ports costs no
            # table (each is reached once).
            _check_unique(declared, model, port)
            return declared  # type: ignore[return-value]
        key = (id(model), port.index)
        cached = self._in.get(key)
        if cached is not None:
            return cached
        _check_unique(declared, model, port)
        flat: list[Any] = []
        for dst, dst_port in _pairs(declared):
            flat.extend(self.from_input(dst, dst_port))
        resolved = tuple(flat)
        self._in[key] = resolved
        return resolved

    def port_routes(self, atomic: Atomic) -> tuple[tuple[Any, ...], ...]:
        """The route of each output port of ``atomic``, by port index."""
        return tuple(self.from_output(atomic, port) for port in atomic._out_ports)

    def route_table(self, atomic: Atomic) -> tuple[Any, ...] | list[Any]:
        """The route table of ``atomic`` (see the module docstring): its link table itself when every
        coupling goes to an atomic input port, or alone to an output port of its parent, whose relay
        is then given its route."""
        if atomic is self.root:
            return route_table_of(self.port_routes(atomic))  # its parent's relays are not its routes
        links = atomic._out_links
        table: list[Any] | None = None
        for port in atomic._out_ports:
            k = 2 * port.index
            head, tail = links[k], links[k + 1]
            if type(tail) is _Relay:
                if id(tail) not in self._filled:
                    tail[:] = self.from_output(tail.model, tail.port)
                    self._filled.add(id(tail))
                continue
            if head is not None and isinstance(head, Atomic):
                continue  # one coupling to an atomic input port: the route is the link
            route = self.from_output(atomic, port)
            if route is tail:
                continue  # several couplings, all to atomic input ports
            if table is None:
                table = list(links)
            table[k : k + 2] = (route[0], route[1]) if len(route) == 2 else (None, route)
        if table is None:
            return links
        return tuple(table) if len(table) <= 2 * SMALL_TABLE_PORTS else table

    def root_input_routes(self) -> tuple[tuple[Any, ...], ...]:
        """The routes of each input port of the root, by port index."""
        return tuple(self.from_input(self.root, port) for port in self.root._in_ports)

    def route_types(self, source: Model, port: Port, *, from_output: bool = True) -> Iterator[tuple[type | None, str]]:
        """For each way from ``source``'s ``port`` (an output port of an atomic model, or an
        input port of the root) to an atomic input port or out of the root: the class its values
        must be instances of (None: any), and the way, shown as its ports.

        Every typed port on the way must take the values of every typed port before it: a
        ``CouplingError`` names the first way where one does not. The class is then that of the
        way's first typed port, the narrowest. This walks every way one by one (a check for
        ``check_types``, not for the speed of building).
        """
        stack: list[tuple[Model, Port, bool, tuple[tuple[Model, Port], ...]]] = [
            (source, port, from_output, ((source, port),))
        ]
        while stack:
            model, at, leaving, way = stack.pop()
            if leaving and model is self.root:
                yield _narrowest(way), _show(way)
                continue
            links = port_links(model._out_links if leaving else model._in_links, at.index)  # type: ignore[attr-defined]
            for dst, dst_port in _pairs(links):
                step = way + ((dst, dst_port),)
                if leaving and dst is model.parent:
                    stack.append((dst, dst_port, True, step))
                elif isinstance(dst, Atomic):
                    yield _narrowest(step), _show(step)
                else:
                    stack.append((dst, dst_port, False, step))


def _show(way: tuple[tuple[Model, Port], ...]) -> str:
    return " -> ".join(f"{model.path}.{port.name}" for model, port in way)


def _narrowest(way: tuple[tuple[Model, Port], ...]) -> type | None:
    typed = [port.value_type for _, port in way if port.value_type is not None]
    for before, after in zip(typed, typed[1:]):
        if not issubclass(before, after):
            raise CouplingError(
                f"route {_show(way)}: {type_name(before)} values cannot enter a port of type {type_name(after)}"
            )
    return typed[0] if typed else None


def _check_unique(links: tuple[Any, ...] | list[Any], model: Model, port: Port) -> None:
    """Large fan-outs are not checked for duplicates as they are coupled (see Coupled.connect)."""
    if type(links) is not list:
        return
    # The receivers seen, by port: sets of the models themselves (hashed by identity), so that the
    # check of a broadcast to a million cells makes no object per coupling.
    seen: dict[Port, set[Model]] = {}
    for dst, dst_port in _pairs(links):
        models = seen.get(dst_port)
        if models is None:
            models = seen[dst_port] = set()
        elif dst in models:
            raise CouplingError(
                f"{model.path}.{port.name} -> {dst.name}.{dst_port.name}: this coupling already exists"
            )
        models.add(dst)
