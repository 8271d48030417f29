"""The tools of the kernel on the generator-processor-transducer model of ``gpt.py``.

A trace of the processor streamed to a JSON Lines file, filtered by model path and kind; the
root model's outputs written as CSV; the model's structure as Graphviz DOT text.

Run it with ``python examples/gpt_tools.py`` (Python puts ``examples/`` on the import path, so
``gpt`` imports); ``examples/gpt_tools.out`` is what it prints.
"""

from __future__ import annotations

import pathlib
import sys
import tempfile

from gpt import build

from firedevs.devs import FileFormat, OutputWriter, Simulator, TraceKind, TraceWriter, to_dot


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        trace_path = pathlib.Path(folder) / "proc.jsonl"
        # Only the processor's external and confluent transitions: the records carry its new state.
        with TraceWriter(trace_path, models="efp.proc", kinds=[TraceKind.EXTERNAL, TraceKind.CONFLUENT]) as trace:
            simulator = Simulator(build(), tracer=trace)
            simulator.run(until=6.0)
        print(f"trace: {trace.written} records written, {trace.skipped} left out")
        print(trace_path.read_text(encoding="utf-8"), end="")

    # Any OutputEvent callable takes the outputs; here those collected by the simulator, as CSV.
    print("outputs:")
    with OutputWriter(sys.stdout, file_format=FileFormat.CSV) as outputs:
        for event in simulator.outputs:
            outputs(event)

    print("structure:")
    print(to_dot(build()), end="")


if __name__ == "__main__":
    main()
