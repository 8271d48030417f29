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
    direction; the simulator's routing tables are indexed by it.
    """

    __slots__ = ("name", "value_type", "direction", "index", "owner")

    def __init__(self, direction: Direction, value_type: Any = None, name: str = "") -> None:
        self.direction = direction
        self.value_type = checkable_type(value_type, name)
        self.name = name
        self.index = -1
        # The class that declared the port, or the model instance that added it.
        self.owner: Any = None

    def __set_name__(self, owner: type, name: str) -> None:
        if not self.name:
            self.name = name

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
    return Port(Direction.IN, value_type, name)


def OutPort(value_type: type | None = None, name: str = "") -> Port:  # noqa: N802 - reads as a type
    """Declare an output port in a model's class body: ``out = OutPort(float)``."""
    return Port(Direction.OUT, value_type, name)


class ArrayPort(Port):
    """A port of a port array: named ``prefix`` + its position in the array, a name made only
    when asked for. All the ports of an array share one ``(prefix, first index)`` pair, so that an
    array of a million ports stores no name and no number beyond each port's index."""

    __slots__ = ()

    def __init__(self, direction: Direction, value_type: type | None, array: tuple[str, int], index: int) -> None:
        super().__init__(direction, value_type)
        self.name = array
        self.index = index

    @property  # type: ignore[override]
    def name(self) -> str:
        prefix, first = Port.name.__get__(self)  # type: ignore[attr-defined]
        return f"{prefix}{self.index - first}"

    @name.setter
    def name(self, value: str | tuple[str, int]) -> None:
        Port.name.__set__(self, value)  # type: ignore[attr-defined]
