"""The examples under examples/ run and print their committed output, and the docs quote them verbatim.

Like SimPy's examples: each ``examples/NAME.py`` with an ``examples/NAME.out`` beside it is run as a
user would run it (``python examples/NAME.py``) and must print exactly that file. The code and
output that ``docs/kernel.md`` shows are marked with the file they come from, and must be found in
it word for word, so that the documented example is the tested one.
"""

from __future__ import annotations

import importlib.util
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
GOLDEN = sorted(EXAMPLES.glob("*.out"))
# A marker line, then a fenced block: ``<!-- from examples/gpt.py -->`` then ```python ... ```.
_QUOTED_BLOCK = re.compile(r"<!-- from (\S+) -->\n```[a-z]*\n(.*?)```\n", re.DOTALL)


def test_every_example_has_its_output_committed() -> None:
    assert {path.stem for path in GOLDEN} == {path.stem for path in EXAMPLES.glob("*.py")} >= {"gpt", "gpt_tools"}


@pytest.mark.parametrize("golden", GOLDEN, ids=[path.stem for path in GOLDEN])
def test_example_prints_its_committed_output(golden: Path) -> None:
    script = golden.with_suffix(".py")
    result = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, check=False, cwd=ROOT
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert result.stdout == golden.read_text(encoding="utf-8")


def test_the_docs_quote_the_examples_word_for_word() -> None:
    doc = (ROOT / "docs" / "kernel.md").read_text(encoding="utf-8")
    quoted = _QUOTED_BLOCK.findall(doc)
    sources = {source for source, _ in quoted}
    # Every example and its output is shown somewhere: a doc that stopped quoting one fails here.
    assert sources >= {"examples/gpt.py", "examples/gpt.out", "examples/gpt_tools.py", "examples/gpt_tools.out"}
    for source, block in quoted:
        text = (ROOT / source).read_text(encoding="utf-8")
        assert block in text, f"docs/kernel.md quotes {source}, but this block is not in it:\n{block}"


def _load(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"_example_{name}", EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_the_queue_agrees_with_lindleys_recursion() -> None:
    """An oracle that shares nothing with the DEVS model: a FIFO single server's departures by
    Lindley's recursion, d_k = max(a_k, d_(k-1)) + S. It catches a processor that serves in
    another order, drops a job arriving when the last one leaves, or restarts the service clock
    on each arrival."""
    gpt = _load("gpt")
    from firedevs.devs import Simulator

    simulator = Simulator(gpt.build())
    simulator.run()
    observation, service = gpt.OBSERVATION_TIME_S, gpt.SERVICE_TIME_S
    arrivals, t, k = [], 0.0, 0
    while True:
        t += gpt.INTERARRIVAL_TIMES_S[k % len(gpt.INTERARRIVAL_TIMES_S)]
        if t >= observation:
            # A job due at the very end would be sent, but the transducer, stopping, would not
            # count it: the example has none, and this oracle need not say what happens then.
            assert t > observation
            break
        arrivals.append(t)
        k += 1
    departures, last = [], 0.0
    for arrival in arrivals:
        last = max(arrival, last) + service
        departures.append(last)
    solved = [event for event in simulator.outputs if event.port == "solved"]
    assert [(event.time, event.value) for event in solved] == list(zip(departures, range(len(arrivals))))
    # A job leaving at 20 s exactly is not counted: the report is output before that instant's input.
    within = [d - a for a, d in zip(arrivals, departures) if d < observation]
    assert observation in departures  # the example has such a job: this case is exercised
    (report,) = [event for event in simulator.outputs if event.port == "report"]
    assert report.time == observation
    assert report.value == gpt.Statistics(
        arrived=len(arrivals),
        solved=len(within),
        throughput_per_s=len(within) / observation,
        # Every time is a multiple of 1/4, so the sum of turnarounds is exact in any order.
        mean_turnaround_s=sum(within) / len(within),
    )


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed (apt-get install graphviz)")
def test_graphviz_renders_the_examples_structure() -> None:
    golden = (EXAMPLES / "gpt_tools.out").read_text(encoding="utf-8")
    text = golden[golden.index("digraph {") :]
    result = subprocess.run(["dot", "-Tsvg"], input=text, capture_output=True, text=True, check=False)
    assert result.returncode == 0 and result.stderr == "", result.stderr
    # 6 nodes (3 atomic models, the port nodes ef/in, ef/out, efp/out) and 9 edges, one per coupling.
    assert result.stdout.count('class="node"') == 6 and result.stdout.count('class="edge"') == 9
