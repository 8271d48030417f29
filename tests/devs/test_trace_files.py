"""Traces and outputs written to files: the lines against hand-worked runs, the filters, streaming."""

from __future__ import annotations

import csv
import enum
import io
import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from firedevs.devs import (
    FileFormat,
    OutputEvent,
    OutputWriter,
    PathFilter,
    Simulator,
    TraceKind,
    TraceRecord,
    TraceRecorder,
    TraceWriter,
    to_json_value,
)
from firedevs.errors import InvalidInputError
from tests.devs.models import PIPELINE_TRACE, pipeline


def _json_lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]


def test_a_trace_file_holds_every_record_of_a_hand_worked_run(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    with TraceWriter(path) as trace:
        Simulator(pipeline(), tracer=trace).run()
    assert _json_lines(path) == PIPELINE_TRACE
    assert (trace.written, trace.skipped) == (len(PIPELINE_TRACE), 0)


def test_csv_trace_has_a_header_and_the_detail_as_json_text(tmp_path: Path) -> None:
    path = tmp_path / "trace.csv"
    with TraceWriter(path, file_format=FileFormat.CSV) as trace:
        Simulator(pipeline(), tracer=trace).run()
    with path.open(encoding="utf-8", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert [
        {"time": float(r["time"]), "step": int(r["step"]), "kind": r["kind"], "model": r["model"],
         "detail": json.loads(r["detail"])}
        for r in rows
    ] == PIPELINE_TRACE


@pytest.mark.parametrize(
    ("patterns", "kept_models"),
    [
        # A pattern keeps the model it names and what lies below it, not a model whose name it begins.
        ("top.sub", {"top.sub.rec"}),
        (["top.gen"], {"top.gen"}),
        (["*.rec"], {"top.sub.rec"}),
        (["top"], {"top.gen", "top.sub.rec"}),
        (["top.su"], set()),  # catches a filter by plain string prefix
        (["top.gen", "*.rec"], {"top.gen", "top.sub.rec"}),
    ],
)
def test_the_model_filter_keeps_the_matching_models_and_their_descendants(
    patterns: str | list[str], kept_models: set[str]
) -> None:
    stream = io.StringIO()
    trace = TraceWriter(stream, models=patterns)
    Simulator(pipeline(), tracer=trace).run()
    kept = [json.loads(line) for line in stream.getvalue().splitlines()]
    assert kept == [record for record in PIPELINE_TRACE if record["model"] in kept_models]
    assert trace.written + trace.skipped == len(PIPELINE_TRACE)


def test_the_kind_filter_keeps_only_those_kinds() -> None:
    stream = io.StringIO()
    trace = TraceWriter(stream, kinds=[TraceKind.OUTPUT, TraceKind.EXTERNAL], models="top.sub")
    Simulator(pipeline(), tracer=trace).run()
    kept = [json.loads(line) for line in stream.getvalue().splitlines()]
    assert kept == [
        r for r in PIPELINE_TRACE if r["kind"] in ("output", "external") and r["model"] == "top.sub.rec"
    ]
    assert [r["time"] for r in kept] == [1.0, 1.5, 2.0, 2.5]


def test_each_record_is_written_when_it_arrives() -> None:
    """Streaming: a writer that kept records and wrote them at close would fail here."""

    class LineCounter:
        """A text stream that keeps nothing, only counts the lines written to it."""

        def __init__(self) -> None:
            self.lines = 0

        def write(self, text: str) -> int:
            self.lines += text.count("\n")
            return len(text)

        def flush(self) -> None:
            pass

    sink = LineCounter()
    trace = TraceWriter(sink)
    for i in range(1000):
        trace(TraceRecord(float(i), 0, TraceKind.INTERNAL, "m", i))
        assert sink.lines == i + 1


def test_a_path_written_through_a_file_is_complete_after_flush_and_closed_on_error(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    trace = TraceWriter(path)
    trace(TraceRecord(0.5, 0, TraceKind.INTERNAL, "m", 1))
    trace.flush()
    assert _json_lines(path) == [{"time": 0.5, "step": 0, "kind": "internal", "model": "m", "detail": 1}]
    with pytest.raises(RuntimeError), trace:
        trace(TraceRecord(1.0, 0, TraceKind.INTERNAL, "m", 2))
        raise RuntimeError("a transition failed")
    assert trace.closed
    assert [r["detail"] for r in _json_lines(path)] == [1, 2]  # what came before the error is kept
    with pytest.raises(InvalidInputError, match="closed"):
        trace(TraceRecord(2.0, 0, TraceKind.INTERNAL, "m", 3))
    trace.close()  # twice: nothing happens


def test_a_stream_given_is_left_open() -> None:
    stream = io.StringIO()
    with TraceWriter(stream) as trace:
        trace(TraceRecord(0.0, 0, TraceKind.INPUT, "top", ("in", 3)))
    assert not stream.closed
    assert json.loads(stream.getvalue()) == {"time": 0.0, "step": 0, "kind": "input", "model": "top", "detail": ["in", 3]}


class Colour(enum.Enum):
    RED = "red"


class Opaque:
    def __repr__(self) -> str:
        return "Opaque()"


@pytest.mark.parametrize(
    ("value", "written"),
    [
        (None, None),
        (True, True),
        (7, 7),
        ("text", "text"),
        (0.1, 0.1),
        ((1, (2.5, "a")), [1, [2.5, "a"]]),
        ({"a": [1]}, {"a": [1]}),
        ({1: "x", (2, 3): "y"}, {"1": "x", "(2, 3)": "y"}),  # keys not strings: their repr
        (math.inf, "inf"),
        (-math.inf, "-inf"),
        (math.nan, "nan"),
        (Colour.RED, "<Colour.RED: 'red'>"),
        (Opaque(), "Opaque()"),
        ([Opaque(), {Opaque()}], ["Opaque()", "{Opaque()}"]),  # nested: only the unwritable part
        (np.float64(2.5), 2.5),
        (Fraction(1, 3), "Fraction(1, 3)"),
    ],
)
def test_values_json_cannot_write_become_their_repr(value: object, written: object) -> None:
    stream = io.StringIO()
    with OutputWriter(stream) as outputs:
        outputs(OutputEvent(1.0, "out", value))
    line = stream.getvalue()
    assert line.count("\n") == 1
    # json.loads accepts the non-standard NaN and Infinity tokens: refuse them, the file is standard JSON.
    record = json.loads(line, parse_constant=lambda token: pytest.fail(f"non-standard JSON token {token}"))
    assert record == {"time": 1.0, "port": "out", "value": written}
    assert to_json_value(value) == written


def test_times_read_back_as_the_same_floats() -> None:
    times = [0.1 + 0.2, 1e-300, 123456789.123456789, math.nextafter(1.0, 2.0)]
    stream = io.StringIO()
    with TraceWriter(stream) as trace:
        for t in times:
            trace(TraceRecord(t, 0, TraceKind.INTERNAL, "m", None))
    assert [json.loads(line)["time"] for line in stream.getvalue().splitlines()] == times


def test_output_writer_takes_a_simulators_outputs_one_event_at_a_time(tmp_path: Path) -> None:
    simulator = Simulator(pipeline())
    simulator.run()
    path = tmp_path / "outputs.jsonl"
    with OutputWriter(path) as outputs:
        for event in simulator.outputs:
            outputs(event)
    # By hand: the relay sends 0 at 1.5 and 1 at 2.5 out of top.
    assert _json_lines(path) == [
        {"time": 1.5, "port": "out", "value": 0},
        {"time": 2.5, "port": "out", "value": 1},
    ]


def test_output_writer_in_csv_with_a_port_filter() -> None:
    stream = io.StringIO()
    with OutputWriter(stream, file_format=FileFormat.CSV, ports="fl*") as outputs:
        outputs(OutputEvent(1.0, "flame", [1, 2]))
        outputs(OutputEvent(2.0, "smoke", 3))
        outputs(OutputEvent(3.0, "flux", "hot"))
    assert stream.getvalue() == 'time,port,value\n1.0,flame,"[1, 2]"\n3.0,flux,"""hot"""\n'
    assert (outputs.written, outputs.skipped) == (2, 1)


def test_trace_recorder_and_trace_writer_see_the_same_records() -> None:
    """The writer, as a tracer, is called once per record and in the simulator's order."""
    recorder, stream = TraceRecorder(), io.StringIO()
    trace = TraceWriter(stream)
    Simulator(pipeline(), tracer=lambda record: (recorder(record), trace(record))).run()
    lines = [json.loads(line) for line in stream.getvalue().splitlines()]
    assert [(r["time"], r["step"], r["kind"], r["model"]) for r in lines] == [
        (r.time, r.step, r.kind.value, r.model) for r in recorder.records
    ]


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"kinds": ["output"]}, "TraceKind members"),
        ({"kinds": []}, "TraceKind members"),
        ({"models": ""}, "non-empty strings"),
        ({"models": []}, "non-empty strings"),
        ({"models": ["top", 3]}, "non-empty strings"),
        ({"file_format": "csv"}, "FileFormat member"),
    ],
)
def test_bad_filters_are_refused_and_leave_no_file(tmp_path: Path, arguments: dict, message: str) -> None:
    path = tmp_path / "trace.jsonl"
    with pytest.raises(InvalidInputError, match=message):
        TraceWriter(path, **arguments)
    assert not path.exists()


def test_bad_destination_and_port_filter_are_refused() -> None:
    with pytest.raises(InvalidInputError, match="file path or a text stream"):
        TraceWriter(42)  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="port name patterns"):
        OutputWriter(io.StringIO(), ports=[""])


def test_path_filter_alone() -> None:
    keep = PathFilter(["root.a*", "x"])
    assert [p for p in ("root.a", "root.ab.c", "root.b", "x", "x.y", "xy", "root.x") if keep(p)] == [
        "root.a",
        "root.ab.c",
        "x",
        "x.y",
    ]


def test_a_container_inside_itself_is_written_as_its_repr() -> None:
    loop: list = [1]
    loop.append(loop)
    shared = [2]
    # The cycle is cut where it closes; a list that appears twice without a cycle is written twice.
    assert to_json_value({"loop": loop, "twice": [shared, shared]}) == {"loop": [1, "[1, [...]]"], "twice": [[2], [2]]}


# Integers past 2^53 (a conversion through float would round them) and finite floats of any exponent, bounded.
_JSON_NATIVE = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**64), 2**64) | st.floats(-1e300, 1e300) | st.text(max_size=5),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=5), children, max_size=4),
    max_leaves=20,
)


@given(_JSON_NATIVE)
def test_what_json_holds_already_is_written_unchanged(value: object) -> None:
    """Catches a conversion that turns ints into floats, drops keys or reorders items."""
    assert to_json_value(value) == value
    assert json.loads(json.dumps(to_json_value(value), allow_nan=False)) == value


_NAME = st.sampled_from(["a", "b", "ab", "a_1"])


@given(st.lists(_NAME, min_size=1, max_size=4), st.lists(_NAME, min_size=1, max_size=4))
def test_a_pattern_without_wildcards_keeps_a_model_and_its_descendants_only(pattern: list[str], path: list[str]) -> None:
    """Against the definition, by parts of the path: the pattern's parts begin the path's parts."""
    keep = PathFilter(".".join(pattern))
    assert keep(".".join(path)) == (path[: len(pattern)] == pattern)
