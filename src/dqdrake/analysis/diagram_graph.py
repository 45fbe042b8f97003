"""Graphviz graphs of diagrams: deterministic .dot text, and .svg when Graphviz is installed."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

_SYSTEM_ID = re.compile(r"(?<![\w])(clusters|cluster|s|_)(\d+)")


def canonical_graphviz(diagram, max_depth: int = 2) -> str:
    """``diagram.GetGraphvizString`` made reproducible: Drake's process-global system ids are
    renumbered in order of appearance and each run of edge lines is sorted (Drake emits edges
    in an order that varies between runs)."""
    text = diagram.GetGraphvizString(max_depth=max_depth)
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
