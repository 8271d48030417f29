"""to_dot: the DOT text parsed back into clusters, nodes, ports and edges, against models built by hand."""

from __future__ import annotations

import re
import shutil
import subprocess
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field

import pytest

from firedevs.devs import Atomic, Coupled, InPort, close, to_dot
from firedevs.errors import ModelError
from tests.devs.models import Generator, Recorder, nested

_CLUSTER = re.compile(r"^subgraph cluster_(\w+) \{$")
_LABEL = re.compile(r"^label=<(.*)>;$")
_NODE = re.compile(r"^(\w+) \[shape=plain, label=<(.*)>\];$")
_EDGE = re.compile(r"^(\w+):(\w+) -> (\w+):(\w+)( \[style=dashed\])?;$")


@dataclass
class ParsedDot:
    """What the drawing says: each port cell as (model path, port name), each edge between two."""

    models: dict[str, str] = field(default_factory=dict)  # node or cluster stem -> model path
    atomic_nodes: set[str] = field(default_factory=set)
    ports: dict[tuple[str, str], tuple[str, str]] = field(default_factory=dict)  # (node, cell) -> (path, port)
    edges: set[tuple[str, str, str, str, str]] = field(default_factory=set)  # style, src, src port, dst, dst port


def _parse(text: str) -> ParsedDot:
    """A parser for the subset of DOT that to_dot writes, one statement a line."""
    lines = [line.strip() for line in text.splitlines()]
    assert lines[0] == "digraph {" and lines[-1] == "}"
    parsed = ParsedDot()
    clusters: list[tuple[str, str]] = []  # the open clusters: (stem, path)
    raw_edges = []
    for line in lines[1:-1]:
        if match := _CLUSTER.match(line):
            clusters.append((match[1], ""))
        elif line == "}":
            clusters.pop()
        elif (match := _LABEL.match(line)) and clusters:
            name = ElementTree.fromstring(f"<L>{match[1]}</L>").find("B").text
            stem = clusters[-1][0]
            path = f"{clusters[-2][1]}.{name}" if len(clusters) > 1 else name
            clusters[-1] = (stem, path)
            parsed.models[stem] = path
        elif match := _NODE.match(line):
            node, table = match[1], ElementTree.fromstring(match[2])
            cells = table.iter("TD")
            port_node = re.fullmatch(r"(\w+)_(in|out)", node)
            if port_node:
                owner = parsed.models[port_node[1]]
            else:
                name = next(td.text for td in table.iter("TD") if td.get("BGCOLOR"))
                owner = f"{clusters[-1][1]}.{name}" if clusters else name
                parsed.models[node] = owner
                parsed.atomic_nodes.add(node)
            for td in cells:
                if td.get("PORT"):
                    parsed.ports[(node, td.get("PORT"))] = (owner, td.text)
        elif match := _EDGE.match(line):
            raw_edges.append(match)
        elif not re.match(r"^(rankdir|node|graph|edge)\b", line):
            pytest.fail(f"unexpected DOT line {line!r}")
    assert clusters == []
    for match in raw_edges:
        src = parsed.ports[(match[1], match[2])]
        dst = parsed.ports[(match[3], match[4])]
        parsed.edges.add(("dashed" if match[5] else "solid", *src, *dst))
    return parsed


def test_every_coupling_is_one_edge_between_the_right_ports() -> None:
    parsed = _parse(to_dot(nested()))
    # By hand, from the connect() calls of tests.devs.models.nested.
    assert parsed.edges == {
        ("dashed", "top.mid", "in", "top.mid.rec", "in"),
        ("solid", "top.mid.gen", "out", "top.mid.rec", "in"),
        ("dashed", "top.mid.rec", "out", "top.mid", "out"),
        ("dashed", "top.mid.gen", "out", "top.mid", "tick"),
        ("dashed", "top", "in", "top.mid", "in"),
        ("solid", "top.mid", "out", "top.sink", "in"),
        ("dashed", "top.mid", "tick", "top", "out"),
    }
    assert sorted(parsed.models[node] for node in parsed.atomic_nodes) == ["top.mid.gen", "top.mid.rec", "top.sink"]
    assert sorted(set(parsed.models.values()) - {parsed.models[n] for n in parsed.atomic_nodes}) == ["top", "top.mid"]


def test_every_port_is_drawn_even_when_not_coupled() -> None:
    parsed = _parse(to_dot(nested()))
    assert sorted(parsed.ports.values()) == [
        ("top", "in"), ("top", "out"),
        ("top.mid", "in"), ("top.mid", "out"), ("top.mid", "tick"),
        ("top.mid.gen", "out"),
        ("top.mid.rec", "in"), ("top.mid.rec", "out"),
        ("top.sink", "in"), ("top.sink", "out"),  # sink.out is coupled to nothing
    ]


class Odd(Atomic):
    """Names that mean something in DOT and HTML, and a port array."""

    left = InPort(int, name='a<b>&"c"')

    def __init__(self) -> None:
        super().__init__("x{|}\\", 0)
        self.add_out_ports("lane", 3)


def _odd_model() -> Coupled:
    top = Coupled('root "<&>"')
    odd, sink = Odd(), Recorder("sink")
    top.add_components(odd, sink)
    top.connect(odd, "lane2", sink, "in")
    return top


def test_names_that_mean_something_in_dot_or_html_come_back_unchanged() -> None:
    parsed = _parse(to_dot(_odd_model()))
    assert parsed.edges == {("solid", 'root "<&>".x{|}\\', "lane2", 'root "<&>".sink', "in")}
    assert sorted(port for path, port in parsed.ports.values() if path.endswith("\\")) == [
        'a<b>&"c"', "lane0", "lane1", "lane2"
    ]


def test_an_atomic_model_is_one_node_and_a_closed_model_is_atomic() -> None:
    parsed = _parse(to_dot(Generator("gen")))
    assert parsed.models == {"m0": "gen"} and parsed.edges == set()
    closed = _parse(to_dot(close(nested())))
    assert sorted(closed.ports.values()) == [("top", "in"), ("top", "out")]


def test_not_a_model_is_refused() -> None:
    with pytest.raises(ModelError, match="not a DEVS model"):
        to_dot("top")  # type: ignore[arg-type]


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed (apt-get install graphviz)")
@pytest.mark.parametrize("build", [nested, _odd_model])
def test_graphviz_renders_the_text(build) -> None:
    result = subprocess.run(["dot", "-Tsvg"], input=to_dot(build()), capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # no warnings either (a bad HTML label or an unknown port would warn)
    assert "<svg" in result.stdout
