"""Traces and outputs streamed to a file, one line per record, as JSON Lines or CSV.

``TraceWriter`` is a ``tracer`` for ``Simulator(model, tracer=...)``: it takes each
``TraceRecord`` as the simulator makes it, keeps it if its model and kind pass the filters, and
writes it at once, so memory stays constant however long the run. ``OutputWriter`` does the same
for ``OutputEvent`` values (the root model's outputs), as a plain callable of one event.

Values are written as JSON: ``None``, ``bool``, ``int``, ``str``, finite ``float`` (any float
subclass, e.g. a NumPy float, as a float) as themselves, lists and tuples as arrays, dicts as
objects (a key that is not a string written as its ``repr``); a non-finite float as the string
``"inf"``, ``"-inf"`` or ``"nan"``, which JSON has no number for; anything else (enum members,
dataclasses, ports, NumPy arrays, a model's own state objects) as its ``repr`` string. A reader
cannot tell such a string from a value that was a string: the file is for reading, not for
restoring states. Times are floats written with Python's shortest exact ``repr``, so they read
back to the very same floats.

In CSV the columns are the record's fields; the ``detail`` of a trace record and the ``value`` of
an output are written in their JSON form in one column.
"""

from __future__ import annotations

import csv
import enum
import fnmatch
import json
import math
import os
import re
from collections.abc import Callable, Iterable
from types import TracebackType
from typing import IO, Any, Self

from firedevs.devs._simulator import OutputEvent, TraceKind, TraceRecord
from firedevs.errors import InvalidInputError


class FileFormat(enum.Enum):
    """How a trace or output file is laid out."""

    #: One JSON object per line (https://jsonlines.org).
    JSONL = "jsonl"
    #: Comma-separated values with a header line; nested values as JSON text in their column.
    CSV = "csv"


def to_json_value(value: Any) -> Any:
    """``value`` as something ``json.dumps`` writes as standard JSON (see the module documentation)."""
    return _converted(value, set())


def _converted(value: Any, open_containers: set[int]) -> Any:
    kind = type(value)
    if kind is str or kind is bool or kind is int or value is None:
        return value
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else repr(float(value))
    if kind is list or kind is tuple or kind is dict:
        if id(value) in open_containers:
            return repr(value)  # a container inside itself: Python's repr shows the cycle as [...]
        open_containers.add(id(value))
        try:
            if kind is dict:
                return {
                    key if type(key) is str else repr(key): _converted(item, open_containers)
                    for key, item in value.items()
                }
            return [_converted(item, open_containers) for item in value]
        finally:
            open_containers.discard(id(value))
    return repr(value)


class PathFilter:
    """Which model paths a trace keeps: those matching one of ``patterns``, and their descendants.

    A pattern is a shell-style glob over the dotted path (``fnmatch``: ``*`` also matches dots,
    matching is case-sensitive); ``root.proc`` keeps ``root.proc`` and every model below it,
    ``*.queue`` every model named ``queue`` and what lies below it.
    """

    __slots__ = ("patterns", "_regex")

    def __init__(self, patterns: str | Iterable[str]) -> None:
        self.patterns = _patterns(patterns, "model path")
        self._regex = _globs_regex([p for pattern in self.patterns for p in (pattern, pattern + ".*")])

    def __call__(self, path: str) -> bool:
        return self._regex.match(path) is not None


def _patterns(patterns: str | Iterable[str], what: str) -> tuple[str, ...]:
    """``patterns`` (one string, or several) as a tuple, checked."""
    chosen = (patterns,) if isinstance(patterns, str) else tuple(patterns)
    if not chosen or not all(isinstance(pattern, str) and pattern for pattern in chosen):
        raise InvalidInputError(f"{what} patterns must be non-empty strings, got {patterns!r}")
    return chosen


def _globs_regex(globs: list[str]) -> re.Pattern[str]:
    """One compiled alternation of the globs, so that a name costs one match however many globs."""
    return re.compile("|".join(f"(?:{fnmatch.translate(glob)})" for glob in globs))


def _kinds(kinds: TraceKind | Iterable[TraceKind] | None) -> frozenset[TraceKind] | None:
    if kinds is None:
        return None
    if isinstance(kinds, TraceKind):
        kinds = [kinds]
    chosen = frozenset(kinds)
    strays = [kind for kind in chosen if not isinstance(kind, TraceKind)]
    if strays or not chosen:
        raise InvalidInputError(
            f"trace kinds must be TraceKind members ({', '.join(k.name for k in TraceKind)}), got {kinds!r}"
        )
    return chosen


class _RecordFile:
    """A file of rows with named fields, written one row at a time (the one writing mechanism of
    both writers). It closes a file it opened itself, and leaves a stream it was given open."""

    _FIELDS: tuple[str, ...] = ()

    def __init__(self, destination: str | os.PathLike[str] | IO[str], file_format: FileFormat) -> None:
        if not isinstance(file_format, FileFormat):
            raise InvalidInputError(f"file format must be a FileFormat member, got {file_format!r}")
        self.file_format = file_format
        if isinstance(destination, (str, os.PathLike)):
            self._stream: IO[str] = open(destination, "w", encoding="utf-8", newline="")
            self._owns_stream = True
        elif hasattr(destination, "write"):
            self._stream = destination
            self._owns_stream = False
        else:
            raise InvalidInputError(f"destination must be a file path or a text stream, got {destination!r}")
        self.written = 0
        self.closed = False
        self._write_row: Callable[[tuple[Any, ...]], None]
        if file_format is FileFormat.CSV:
            csv_writer = csv.writer(self._stream, lineterminator="\n")
            csv_writer.writerow(self._FIELDS)
            self._write_row = csv_writer.writerow
        else:
            self._write_row = self._write_json_line

    def _write_json_line(self, row: tuple[Any, ...]) -> None:
        # ``default=repr`` only ever meets a time that is not a float (a ``Fraction``): the nested
        # values were converted already.
        self._stream.write(json.dumps(dict(zip(self._FIELDS, row)), allow_nan=False, default=repr) + "\n")

    def _write(self, row: tuple[Any, ...]) -> None:
        if self.closed:
            raise InvalidInputError(f"{type(self).__name__}: the file is closed, no record may be added")
        self._write_row(row)
        self.written += 1

    def _nested(self, value: Any) -> Any:
        """A nested value for its column: JSON itself in JSON Lines, JSON text in CSV."""
        converted = to_json_value(value)
        if self.file_format is FileFormat.CSV:
            return json.dumps(converted, allow_nan=False)
        return converted

    def flush(self) -> None:
        """Push what was written so far to the file."""
        self._stream.flush()

    def close(self) -> None:
        """Flush, and close the file if this writer opened it; closing twice does nothing."""
        if self.closed:
            return
        self.closed = True
        if self._owns_stream:
            self._stream.close()
        else:
            self._stream.flush()

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.close()


class TraceWriter(_RecordFile):
    """A simulator ``tracer`` that writes each kept ``TraceRecord`` to ``destination`` at once.

    ``destination`` is a file path (opened, and closed by ``close()`` or the ``with`` block) or an
    open text stream (left open). ``models`` keeps only the records of the models whose paths
    match one of these patterns or lie below such a model (see ``PathFilter``; an ``input``
    record carries the root model's name); ``kinds`` keeps only these ``TraceKind`` members.
    Fields: ``time``, ``step`` (the micro-step at that time), ``kind`` (the ``TraceKind`` value,
    e.g. ``"output"``), ``model`` (the dotted path) and ``detail`` (the port and bag of an output
    or input, the new state after a transition).

        with TraceWriter("run.jsonl", models=["root.proc"], kinds=[TraceKind.OUTPUT]) as trace:
            Simulator(root, tracer=trace).run(until=100.0)
    """

    _FIELDS = ("time", "step", "kind", "model", "detail")

    def __init__(
        self,
        destination: str | os.PathLike[str] | IO[str],
        *,
        file_format: FileFormat = FileFormat.JSONL,
        models: str | Iterable[str] | None = None,
        kinds: TraceKind | Iterable[TraceKind] | None = None,
    ) -> None:
        # Checked before the file is opened, so that bad filters leave no empty file behind.
        self.path_filter = None if models is None else PathFilter(models)
        self.kinds = _kinds(kinds)
        super().__init__(destination, file_format)
        #: Records received and left out by the filters.
        self.skipped = 0

    def __call__(self, record: TraceRecord) -> None:
        if (self.kinds is not None and record.kind not in self.kinds) or (
            self.path_filter is not None and not self.path_filter(record.model)
        ):
            self.skipped += 1
            return
        self._write((record.time, record.step, record.kind.value, record.model, self._nested(record.detail)))


class OutputWriter(_RecordFile):
    """Writes each ``OutputEvent`` it is called with to ``destination`` at once.

    A plain callable of one event, so it can take a simulator's outputs as they are made or be
    fed ``sim.outputs`` afterwards (``for event in sim.outputs: writer(event)``). ``ports`` keeps
    only the events of the root output ports whose names match one of these globs. Fields:
    ``time``, ``port``, ``value``; ``destination`` as for ``TraceWriter``.
    """

    _FIELDS = ("time", "port", "value")

    def __init__(
        self,
        destination: str | os.PathLike[str] | IO[str],
        *,
        file_format: FileFormat = FileFormat.JSONL,
        ports: str | Iterable[str] | None = None,
    ) -> None:
        self.ports = None if ports is None else _patterns(ports, "port name")
        self._port_regex = None if self.ports is None else _globs_regex(list(self.ports))
        super().__init__(destination, file_format)
        self.skipped = 0

    def __call__(self, event: OutputEvent) -> None:
        if self._port_regex is not None and self._port_regex.match(event.port) is None:
            self.skipped += 1
            return
        self._write((event.time, event.port, self._nested(event.value)))
