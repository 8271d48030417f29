"""The structure of a model as Graphviz DOT text: components, ports and couplings.

``to_dot(model)`` draws the hierarchy left to right. Each coupled model is a cluster (a framed
box labelled with its name in bold) holding its components; its input ports form one node at the
cluster's left, headed ``in``, its output ports one at its right, headed ``out``. Each atomic
model is one node: a table with its input ports on the left, its name in the middle and its output
ports on the right. Every coupling is one edge between two port cells: an EIC from a coupled
model's input port to a component's input port, an IC from one component's output port to
another's input port, an EOC from a component's output port to the coupled model's output port.
IC edges are solid, EIC and EOC edges dashed.

Nodes are named ``m0``, ``m1``, ... in depth-first Select order (a coupled model ``m3`` has the
cluster ``cluster_m3`` and the port nodes ``m3_in`` and ``m3_out``); a port is the cell
``i<k>`` or ``o<k>`` of its node, ``k`` its index among its model's ports of that direction.
Model and port names appear only inside HTML-like labels, escaped, so they may hold any
character. Render with ``dot -Tsvg model.dot -o model.svg``.
"""

from __future__ import annotations

import html

from firedevs.devs._model import Atomic, Coupled, CouplingKind, Model
from firedevs.devs._ports import Port
from firedevs.errors import ModelError

_TABLE = '<TABLE BORDER="0" CELLBORDER="1" CELLSPACING="0" CELLPADDING="3">'


def _port_cells(ports: tuple[Port, ...], prefix: str, rows: int) -> list[str]:
    """One cell per port, one port a row; the last cell spans the rows left, so that a column
    with fewer ports than its neighbour still fills the table."""
    cells = []
    for k, port in enumerate(ports):
        span = rows - k if k == len(ports) - 1 else 1
        rowspan = f' ROWSPAN="{span}"' if span > 1 else ""
        cells.append(f'<TD PORT="{prefix}{port.index}"{rowspan}>{html.escape(port.name)}</TD>')
    return cells


def _atomic_label(model: Atomic) -> str:
    ins, outs = model.in_ports, model.out_ports
    rows = max(len(ins), len(outs), 1)
    in_cells = _port_cells(ins, "i", rows)
    out_cells = _port_cells(outs, "o", rows)
    table_rows = []
    for row in range(rows):
        cells = []
        if row < len(in_cells):
            cells.append(in_cells[row])
        if row == 0:
            span = f' ROWSPAN="{rows}"' if rows > 1 else ""
            cells.append(f'<TD{span} BGCOLOR="lightgrey">{html.escape(model.name)}</TD>')
        if row < len(out_cells):
            cells.append(out_cells[row])
        table_rows.append("<TR>" + "".join(cells) + "</TR>")
    return "<" + _TABLE + "".join(table_rows) + "</TABLE>>"


def _ports_label(ports: tuple[Port, ...], prefix: str, heading: str) -> str:
    rows = [f"<TR><TD><I>{heading}</I></TD></TR>"]
    rows += [f'<TR><TD PORT="{prefix}{port.index}">{html.escape(port.name)}</TD></TR>' for port in ports]
    return "<" + _TABLE + "".join(rows) + "</TABLE>>"


class _DotWriter:
    def __init__(self) -> None:
        self.lines: list[str] = []
        self._node_of: dict[int, str] = {}  # id(model) -> its node (atomic) or cluster stem (coupled)

    def _name(self, model: Model) -> str:
        name = f"m{len(self._node_of)}"
        self._node_of[id(model)] = name
        return name

    def model(self, model: Model, indent: str) -> None:
        if isinstance(model, Coupled):
            self._coupled(model, indent)
        elif isinstance(model, Atomic):
            node = self._name(model)
            self.lines.append(f"{indent}{node} [shape=plain, label={_atomic_label(model)}];")
        else:
            raise ModelError(f"cannot draw {model!r}: it is neither an atomic nor a coupled model")

    def _coupled(self, model: Coupled, indent: str) -> None:
        stem = self._name(model)
        inner = indent + "  "
        self.lines.append(f"{indent}subgraph cluster_{stem} {{")
        self.lines.append(f"{inner}label=<<B>{html.escape(model.name)}</B>>;")
        if model.in_ports:
            self.lines.append(f"{inner}{stem}_in [shape=plain, label={_ports_label(model.in_ports, 'i', 'in')}];")
        for component in model.components:
            self.model(component, inner)
        if model.out_ports:
            self.lines.append(f"{inner}{stem}_out [shape=plain, label={_ports_label(model.out_ports, 'o', 'out')}];")
        for coupling in model.couplings():
            if coupling.kind is CouplingKind.EIC:
                tail = f"{stem}_in:i{coupling.src_port.index}"
            else:
                tail = self._outside_end(coupling.src, coupling.src_port)
            if coupling.kind is CouplingKind.EOC:
                head = f"{stem}_out:o{coupling.dst_port.index}"
            else:
                head = self._outside_end(coupling.dst, coupling.dst_port)
            style = "" if coupling.kind is CouplingKind.IC else " [style=dashed]"
            self.lines.append(f"{inner}{tail} -> {head}{style};")
        self.lines.append(f"{indent}}}")

    def _outside_end(self, model: Model, port: Port) -> str:
        """Where an edge meets ``port`` of the component ``model``: its own node's cell, or the
        cell of its cluster's port node for a coupled component."""
        stem = self._node_of[id(model)]
        if isinstance(model, Coupled):
            return f"{stem}_in:i{port.index}" if port.is_input else f"{stem}_out:o{port.index}"
        return f"{stem}:i{port.index}" if port.is_input else f"{stem}:o{port.index}"


def to_dot(model: Model) -> str:
    """The Graphviz DOT text (a ``digraph``) drawing ``model``'s hierarchy, ports and couplings.

    ``model`` may be atomic (one node) or coupled (nested clusters); see the module documentation
    for the conventions of the drawing. The text ends with a newline.
    """
    if not isinstance(model, Model):
        raise ModelError(f"cannot draw {model!r}: it is not a DEVS model")
    writer = _DotWriter()
    writer.lines += [
        "digraph {",
        "  rankdir=LR;",
        '  node [fontname="Helvetica", fontsize=10];',
        '  graph [fontname="Helvetica", fontsize=11];',
        "  edge [arrowsize=0.6];",
    ]
    writer.model(model, "  ")
    writer.lines.append("}")
    return "\n".join(writer.lines) + "\n"
