"""Graphviz graphs of diagrams: deterministic .dot text, and .svg when Graphviz is installed."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

_SYSTEM_ID = re.compile(r"(?<![\w])(clusters|cluster|s|_)(\d+)")
_NODE = re.compile(r"^(s\d+) \[shape=none", re.MULTILINE)
HIDDEN = ("log_", "run_monitor")  # name prefixes left out of the graph: loggers, the monitor


def _without_systems(text: str, hidden: tuple[str, ...]) -> str:
    """The Graphviz text without the nodes of systems whose name starts with one of
    ``hidden``, nor their edges."""
    lines = text.split("\n")
    drop: set[str] = set()
    out: list[str] = []
    i = 0
    while i < len(lines):
        match = _NODE.match(lines[i])
        if match:
            j = i
            while not lines[j].endswith(">];"):
                j += 1
            block = lines[i : j + 1]
            if any(line.startswith(f"name={p}") for line in block for p in hidden):
                drop.add(match.group(1))
            else:
                out.extend(block)
            i = j + 1
            continue
        out.append(lines[i])
        i += 1
    if not drop:
        return text
    node = re.compile(r"(?<![\w])(s\d+)(?=[:\s]|$)")
    return "\n".join(
        line for line in out if " -> " not in line or not drop.intersection(node.findall(line))
    )


def canonical_graphviz(diagram, max_depth: int = 2, hidden: tuple[str, ...] = HIDDEN) -> str:
    """``diagram.GetGraphvizString`` made reproducible and readable: the loggers and the run
    monitor are left out (``hidden``), Drake's process-global system ids are renumbered in
    order of appearance and each run of edge lines is sorted (Drake emits edges in an order
    that varies between runs)."""
    text = _without_systems(diagram.GetGraphvizString(max_depth=max_depth), hidden)
    ids: dict[str, str] = {}

    def renumber(match: re.Match) -> str:
        new = ids.setdefault(match.group(2), str(len(ids) + 1))
        return match.group(1) + new

    lines = _SYSTEM_ID.sub(renumber, text).split("\n")
    out: list[str] = []
    edges: list[str] = []
    for line in lines:
        if " -> " in line:
            edges.append(line)
            continue
        out.extend(sorted(edges))
        edges = []
        out.append(line)
    out.extend(sorted(edges))
    return "\n".join(out)


def write_diagram_graph(diagram, out_dir: Path, stem: str, max_depth: int = 2) -> list[Path]:
    """Write ``stem.dot`` and, if Graphviz's ``dot`` is on the PATH, ``stem.svg``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    dot_path = out_dir / f"{stem}.dot"
    dot_path.write_text(canonical_graphviz(diagram, max_depth))
    written = [dot_path]
    dot = shutil.which("dot")
    if dot is not None:
        svg_path = out_dir / f"{stem}.svg"
        subprocess.run([dot, "-Tsvg", str(dot_path), "-o", str(svg_path)], check=True)
        written.append(svg_path)
    return written
