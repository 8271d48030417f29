"""Ports: named, directed, optionally typed points where events enter or leave a model."""

from __future__ import annotations

import enum
import types
import typing
from typing import Any

from firedevs.errors import ModelError


class Direction(enum.Enum):
    """Which way events cross a port."""

    IN = "in"
    OUT = "out"


class Port:
    """A port of a model class (declared in the class body) or of one model instance.

    Declared in a class body, as ``out = OutPort(float)``, a port is shared by every instance
    of the class, so that a model with many instances (the cells of a grid) pays nothing per
    instance for its ports. ``index`` is the port's position among its model's ports of the same
    direction; the simulator's routing tables are indexed by it. Every port has ``name``,
    ``value_type``, ``direction``, ``index`` and ``owner`` (the class that declared it, or the model
    instance that added it); a port of a port array (`ArrayPort`) keeps them in its array.
    """

    __slots__ = ()
    name: str
    value_type: type | None
    direction: Direction
    index: int
    owner: Any

    @property
    def is_input(self) -> bool:
        return self.direction is Direction.IN

    def accepts(self, value: Any) -> bool:
        """Whether ``value`` may travel through this port (always true for an untyped port)."""
        return self.value_type is None or isinstance(value, self.value_type)

    def __repr__(self) -> str:
        kind = "InPort" if self.is_input else "OutPort"
        shown = "" if self.value_type is None else type_name(self.value_type)
        return f"{kind}({self.name!r}{', ' + shown if shown else ''})"


class NamedPort(Port):
    """A port with its own name, declared in a class body (`InPort`, `OutPort`) or added to one
    model instance (`Model.add_in_port`)."""

    __slots__ = ("name", "value_type", "direction", "index", "owner")

    def __init__(self, direction: Direction, value_type: Any = None, name: str = "") -> None:
        self.direction = direction
        self.value_type = checkable_type(value_type, name)
        self.name = name
        self.index = -1
        self.owner: Any = None

    def __set_name__(self, owner: type, name: str) -> None:
        if not self.name:
            self.name = name


def checkable_type(value_type: Any, port_name: str = "") -> type | None:
    """The class a port's values are checked against: ``value_type`` itself, or the origin of a
    generic alias (``list[int]`` is checked as ``list``: its parameters are not checked), or None
    (no check) for ``typing.Any``."""
    if value_type is typing.Any:
        return None
    if value_type is None or isinstance(value_type, type) and not isinstance(value_type, types.GenericAlias):
        return value_type
    origin = typing.get_origin(value_type)
    if isinstance(origin, type) and origin is not types.UnionType:
        return origin
    where = f"port {port_name!r}: " if port_name else "port: "
    raise ModelError(
        f"{where}value type {value_type!r} cannot be checked with isinstance; give a class "
        "(a generic alias such as list[int] is checked by its origin, list)"
    )


def type_name(value_type: type) -> str:
    """How error messages name a port's type."""
    return getattr(value_type, "__qualname__", None) or repr(value_type)


def InPort(value_type: type | None = None, name: str = "") -> Port:  # noqa: N802 - reads as a type
    """Declare an input port in a model's class body: ``in_ = InPort(float, name="in")``."""
    return NamedPort(Direction.IN, value_type, name)


def OutPort(value_type: type | None = None, name: str = "") -> Port:  # noqa: N802 - reads as a type
    """Declare an output port in a model's class body: ``out = OutPort(float)``."""
    return NamedPort(Direction.OUT, value_type, name)


class ArrayPort(int, Port):
    """A port of a port array (`Model.add_in_ports`, `add_out_ports`): an int, its index, and nothing
    else. Its name (``prefix`` + its position in the array), direction, value type and owner are
    its array's, held by the class of the array's ports (one made per array, `port_array_class`),
    so that an array of a million ports costs a million ints and nothing more. It is a port, not a
    number: compared and hashed by identity, and always true."""

    __slots__ = ()
    # Set on the class of each array by `port_array_class`.
    prefix: str
    first: int
    direction: Direction
    value_type: type | None
    owner: Any

    def __new__(cls, index: int) -> ArrayPort:
        return super().__new__(cls, index)

    # Read by the simulator for every value sent: a property of int's own method, not a Python one.
    index = property(int.__index__)  # type: ignore[assignment]

    @property
    def name(self) -> str:  # type: ignore[override]
        return f"{self.prefix}{int(self) - self.first}"

    # Hashed by identity, as it compares: int's hash (the index) would give port k of every array the
    # same hash, and a broadcast to n models with arrays of their own n colliding keys (quadratic).
    # object's hash is a C function too, as fast in the dicts of outputs. Equality is identity:
    __hash__ = object.__hash__

    # not object's, whose NotImplemented would let int's compare the index with a number.
    def __eq__(self, other: object) -> bool:
        return self is other

    def __ne__(self, other: object) -> bool:
        return self is not other

    __repr__ = Port.__repr__
    __str__ = Port.__repr__
    __format__ = object.__format__

    def __bool__(self) -> bool:
        return True


def port_array_class(owner: Any, direction: Direction, value_type: Any, prefix: str, first: int) -> type[ArrayPort]:
    """The class of the ports of one array of ``owner``: ``prefix``0, ``prefix``1, ... at indices
    ``first``, ``first`` + 1, ..."""
    attributes = {"__slots__": (), "owner": owner, "direction": direction, "value_type": checkable_type(value_type, prefix),
                  "prefix": prefix, "first": first}  # fmt: skip
    return type("ArrayPort", (ArrayPort,), attributes)
