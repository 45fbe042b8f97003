"""Graphs of diagrams a person can read: Graphviz text drawn from the diagram's own structure.

:func:`diagram_graphviz` draws any Diagram (a whole loop, a station, a flight computer) or a
single system, to a chosen depth: each subsystem is a box named by its system name (its class
in small type under it), with its input ports on the left and its output ports on the right,
one per row, and only the ports that carry a drawn connection (the others are counted in one
row); sub-diagrams within ``max_depth`` open as clusters. Loggers and run monitors are left
out (``hidden``). The text is the same on every build (no process-global ids), so a test can
hold a golden copy. :func:`write_graph` writes it as ``.dot`` and, with Graphviz's ``dot`` on
the PATH, ``.svg``.
"""

from __future__ import annotations

import html
import re
import shutil
import subprocess
from pathlib import Path

from pydrake.systems.framework import Diagram, System

HIDDEN = ("log_", "run_monitor")  # name prefixes left out of the graph: loggers, the monitors
_FILL = {"diagram": "#e8eef7", "leaf": "#f7f7f7"}


def _node_id(path: tuple[str, ...]) -> str:
    return "n_" + "__".join(re.sub(r"\W", "_", p) for p in path)


def _hidden(system: System, hidden: tuple[str, ...]) -> bool:
    return system.get_name().startswith(hidden)


class _Graph:
    """The drawn boxes (leaf or closed diagram, by path) and the edges between their ports."""

    def __init__(self, root: System, max_depth: int, hidden: tuple[str, ...]) -> None:
        self.max_depth, self.hidden = max_depth, hidden
        self.edges: set[tuple[str, int, str, int]] = set()  # (src box, out port, dst box, in port)
        self.root = root
        self.opened: dict[tuple[str, ...], Diagram] = {}  # the clusters, by path
        self.boxes: dict[tuple[str, ...], System] = {}
        self._place(root, (), 0)
        for path, diagram in self.opened.items():
            self._connect(diagram, path)
        self.exported_inputs: list[tuple[int, list]] = []
        self.exported_outputs: list[tuple[int, tuple]] = []
        if () in self.opened:
            for i in range(root.num_input_ports()):
                self.exported_inputs.append((i, self._sinks(root, (), i)))
            for j in range(root.num_output_ports()):
                inner, index = root.get_output_port_locator(root.get_output_port(j).get_index())
                if not _hidden(inner, hidden):
                    self.exported_outputs.append(
                        (j, self._source(inner, (inner.get_name(),), int(index)))
                    )

    def _place(self, system: System, path: tuple[str, ...], depth: int) -> None:
        if isinstance(system, Diagram) and depth < self.max_depth:
            self.opened[path] = system
            for child in system.GetSystems():
                if not _hidden(child, self.hidden):
                    self._place(child, (*path, child.get_name()), depth + 1)
        else:
            self.boxes[path] = system

    def _source(self, system: System, path: tuple[str, ...], port: int):
        """The drawn box and output port that produce ``system``'s output ``port``."""
        while path not in self.boxes:
            inner, index = system.get_output_port_locator(system.get_output_port(port).get_index())
            system, path, port = inner, (*path, inner.get_name()), int(index)
        return path, port

    def _sinks(self, system: System, path: tuple[str, ...], port: int):
        """The drawn boxes and input ports that ``system``'s input ``port`` feeds."""
        if path in self.boxes:
            return [(path, port)]
        sinks = []
        for inner, index in system.GetInputPortLocators(system.get_input_port(port).get_index()):
            if not _hidden(inner, self.hidden):
                sinks += self._sinks(inner, (*path, inner.get_name()), int(index))
        return sinks

    def _connect(self, diagram: Diagram, path: tuple[str, ...]) -> None:
        for (dst, dst_port), (src, src_port) in diagram.connection_map().items():
            if _hidden(dst, self.hidden) or _hidden(src, self.hidden):
                continue
            source = self._source(src, (*path, src.get_name()), int(src_port))
            for sink in self._sinks(dst, (*path, dst.get_name()), int(dst_port)):
                self.edges.add((_node_id(source[0]), source[1], _node_id(sink[0]), sink[1]))

    def used_ports(self, path: tuple[str, ...]) -> tuple[list[int], list[int]]:
        node = _node_id(path)
        inputs = {p for _, _, d, p in self.edges if d == node}
        inputs |= {p for _, sinks in self.exported_inputs for b, p in sinks if b == path}
        outputs = {p for s, p, _, _ in self.edges if s == node}
        outputs |= {p for _, (b, p) in self.exported_outputs if b == path}
        return sorted(inputs), sorted(outputs)


def _box(path: tuple[str, ...], system: System, inputs: list[int], outputs: list[int]) -> str:
    """A box: the system's name over its class, then its drawn inputs (left) and outputs
    (right), and a row counting the ports not drawn."""
    name = html.escape(path[-1] if path else system.get_name())
    kind = html.escape(type(system).__name__.split("_[")[0])
    fill = _FILL["diagram" if isinstance(system, Diagram) else "leaf"]
    rows = [
        f'<TR><TD COLSPAN="{max(bool(inputs) + bool(outputs), 1)}" BGCOLOR="{fill}">'
        f"<B>{name}</B><BR/>"
        f'<FONT POINT-SIZE="10">{kind}</FONT></TD></TR>'
    ]
    sides = [(ports, side, get, align) for ports, side, get, align in (
        (inputs, "u", system.get_input_port, "LEFT"),
        (outputs, "y", system.get_output_port, "RIGHT"),
    ) if ports]  # fmt: skip
    for k in range(max(len(inputs), len(outputs))):
        cells = []
        for ports, side, get, align in sides:
            if k < len(ports):
                label = html.escape(get(ports[k]).get_name())
                cells.append(f'<TD PORT="{side}{ports[k]}" ALIGN="{align}">{label}</TD>')
            else:
                cells.append("<TD></TD>")
        rows.append("<TR>" + "".join(cells) + "</TR>")
    undrawn = [
        f"{n} {what}{'s' * (n > 1)}"
        for n, what in ((system.num_input_ports() - len(inputs), "input"),
                        (system.num_output_ports() - len(outputs), "output")) if n
    ]  # fmt: skip
    if undrawn:
        rows.append(
            f'<TR><TD COLSPAN="{max(len(sides), 1)}"><FONT POINT-SIZE="10">'
            f"+ {', '.join(undrawn)} not connected here</FONT></TD></TR>"
        )
    table = '<TABLE BORDER="0" CELLBORDER="1" CELLSPACING="0" CELLPADDING="3">'
    return f"{_node_id(path)} [shape=none, margin=0, label=<{table}{''.join(rows)}</TABLE>>];"


def _exported_ports(graph: _Graph, system: System) -> list[str]:
    """The opened root's own input ports (a column on the left) and output ports (on the
    right), wired to the boxes inside that they feed or come from."""
    lines = []
    for side, ports, get, rank in (
        ("in", graph.exported_inputs, system.get_input_port, "source"),
        ("out", graph.exported_outputs, system.get_output_port, "sink"),
    ):
        if not ports:
            continue
        cells = "".join(
            f'<TR><TD PORT="p{i}" BGCOLOR="#fff7e0">{html.escape(get(i).get_name())}</TD></TR>'
            for i, _ in ports
        )
        table = '<TABLE BORDER="0" CELLBORDER="1" CELLSPACING="0" CELLPADDING="3">'
        lines.append(f"  {{ rank={rank}; exported_{side} [shape=none, margin=0, "
                     f"label=<{table}{cells}</TABLE>>]; }}")  # fmt: skip
    for i, sinks in graph.exported_inputs:
        lines += [f"  exported_in:p{i}:e -> {_node_id(b)}:u{p}:w;" for b, p in sorted(sinks)]
    for j, (b, p) in graph.exported_outputs:
        lines.append(f"  {_node_id(b)}:y{p}:e -> exported_out:p{j}:w;")
    return lines


def diagram_graphviz(
    system: System, max_depth: int = 1, hidden: tuple[str, ...] = HIDDEN, rankdir: str = "LR"
) -> str:
    """The Graphviz text of ``system`` (a Diagram, or any System: one box) opened
    ``max_depth`` levels deep, without the systems whose names start with one of ``hidden``;
    ``rankdir`` is Graphviz's direction (``LR``: signals flow left to right)."""
    graph = _Graph(system, max_depth, hidden)
    lines = [
        "digraph {",
        f"  rankdir={rankdir}; ranksep=0.35; nodesep=0.2;",
        f'  label="{html.escape(system.get_name())}"; labelloc=t;',
    ]

    def emit(path: tuple[str, ...], indent: str) -> None:
        """The contents of the opened diagram at ``path``: its clusters, then its boxes."""
        for child in sorted(c for c in graph.opened if c and c[:-1] == path):
            lines.append(f"{indent}subgraph cluster_{_node_id(child)} {{")
            lines.append(f'{indent}  label="{html.escape(child[-1])}"; style=rounded;')
            emit(child, indent + "  ")
            lines.append(f"{indent}}}")
        for box in sorted(b for b in graph.boxes if b and b[:-1] == path):
            lines.append(indent + _box(box, graph.boxes[box], *graph.used_ports(box)))

    if () in graph.boxes:  # a single system, or a diagram drawn closed
        lines.append("  " + _box((), system, *graph.used_ports(())))
    else:
        emit((), "  ")
        lines += _exported_ports(graph, system)
    for src, out, dst, inp in sorted(graph.edges):
        lines.append(f"  {src}:y{out}:e -> {dst}:u{inp}:w;")
    lines.append("}")
    return "\n".join(lines) + "\n"


def write_graph(
    system: System, out_dir: Path, stem: str, max_depth: int = 1, hidden: tuple[str, ...] = HIDDEN
) -> list[Path]:
    """Write ``<stem>.dot`` (:func:`diagram_graphviz`) into ``out_dir`` and, if Graphviz's
    ``dot`` is on the PATH, ``<stem>.svg``; the paths written."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    dot_path = out_dir / f"{stem}.dot"
    dot_path.write_text(diagram_graphviz(system, max_depth, hidden))
    written = [dot_path]
    dot = shutil.which("dot")
    if dot is not None:
        svg_path = out_dir / f"{stem}.svg"
        subprocess.run([dot, "-Tsvg", str(dot_path), "-o", str(svg_path)], check=True)
        written.append(svg_path)
    return written


def write_graphs(diagram: Diagram, out_dir: Path, stem: str) -> list[Path]:
    """What ``dqdrake diagram`` writes: ``diagram`` one level deep (``<stem>.dot``: e.g. the
    reference, the station and the flight computer), then each of its sub-diagrams one level
    deep (``<stem>.<name>.dot``: e.g. the station's plant, sensors and targets), each a graph a
    screen can show whole."""
    written = write_graph(diagram, out_dir, stem)
    for child in diagram.GetSystems():
        if isinstance(child, Diagram) and not _hidden(child, HIDDEN):
            written += write_graph(child, out_dir, f"{stem}.{child.get_name()}")
    return written
