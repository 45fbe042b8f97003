"""Sphinx extension: the ``.. pydrake_system::`` directive of Drake systems' docstrings, and
links from a package's public names to where they are defined.

A system's docstring lists its ports as pydrake's own docstrings do::

    .. pydrake_system::

        name: DqMekf
        input_ports:
        - dual_velocity_measurement (optional)
        - pose_measurement
        output_ports:
        - pose_estimate

The body is YAML with the keys ``name`` (required), ``input_ports`` and ``output_ports``
(lists of port names, each optionally followed by ``(optional)``). In HTML it is drawn as a
block with the inputs on the left and the outputs on the right (``pydrake_system.css``); other
builders get the same drawing in text. A malformed body is an error, so a ``-W`` build fails
on it.

The second part resolves a reference to a public name, ``dqdrake.platform.PlatformStation``,
to the object's documentation under the module that defines it
(``dqdrake.platform.station.PlatformStation``): the package pages of the API reference list
their public names that way, and the guide may cite them that way.
"""

from __future__ import annotations

import html
import importlib
import re

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx.util import logging

logger = logging.getLogger(__name__)

PORT = re.compile(r"^(?P<name>[A-Za-z_][A-Za-z0-9_]*)(?:\s+\((?P<note>[^()]*)\))?$")
KEYS = {"name", "input_ports", "output_ports"}


class pydrake_system_node(nodes.General, nodes.Element):
    """A system's name and ports: ``name``, ``inputs`` and ``outputs`` (lists of
    ``(port, optional)``)."""


def parse_port(item) -> tuple[str, str]:
    """``(port, note)`` of one list entry: ``name``, ``name (optional)``, ``name (any note)``,
    or ``<a description of a set of ports>``; raises ValueError for anything else."""
    if not isinstance(item, str) or not item.strip():
        raise ValueError(f"{item!r} is not a port name")
    item = item.strip()
    if item.startswith("<") and item.endswith(">"):
        return "", item[1:-1].strip()
    match = PORT.match(item)
    if match is None:
        raise ValueError(f"{item!r} is not a port name, optionally followed by a (note)")
    return match["name"], match["note"] or ""


def parse_ports(body: str) -> tuple[str, list[tuple[str, str]], list[tuple[str, str]]]:
    """The name and the input and output ports (each ``(port, note)``) of a
    ``pydrake_system`` body; raises ValueError naming what is wrong.

    The body is the YAML subset pydrake's docstrings use: ``name: X``, then ``input_ports:``
    and ``output_ports:`` each followed by ``- entry`` lines. It is read line by line, not by
    a YAML parser, so that an entry may hold a colon (``<the commands: ...>``)."""
    name, lists, current = None, {"input_ports": [], "output_ports": []}, None
    seen = set()
    for number, raw in enumerate(body.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("- "):
            if current is None:
                raise ValueError(f"line {number}: a list entry before input_ports/output_ports")
            try:
                lists[current].append(parse_port(line[2:]))
            except ValueError as error:
                raise ValueError(f"{current}: {error}") from None
            continue
        key, colon, value = line.partition(":")
        key, value = key.strip(), value.strip()
        if not colon or key not in KEYS:
            raise ValueError(f"line {number}: {line!r}; expected one of {sorted(KEYS)}")
        if key in seen:
            raise ValueError(f"{key} is given twice")
        seen.add(key)
        if key == "name":
            if not value:
                raise ValueError("name must be a non-empty string")
            name, current = value, None
        else:
            if value not in ("", "[]"):
                raise ValueError(f"{key}: give the ports as '- name' lines")
            current = key
    if name is None:
        raise ValueError("name is missing")
    return name, lists["input_ports"], lists["output_ports"]


def _label(port: str, note: str) -> str:
    if not port:
        return f"<{note}>"
    return f"{port} ({note})" if note else port


def text_drawing(name: str, inputs, outputs) -> str:
    """The ports as a box drawing: inputs on the left, outputs on the right."""
    left = [f"{_label(*p)} →" for p in inputs]
    right = [f"→ {_label(*p)}" for p in outputs]
    rows = max(len(left), len(right), 1)
    label_row = (rows - 1) // 2
    width_left = max((len(s) for s in left), default=0)
    inner = len(name) + 2
    lines = [" " * (width_left + 1) + "┌" + "─" * inner + "┐"]
    for i in range(rows):
        a = left[i] if i < len(left) else ""
        b = right[i] if i < len(right) else ""
        middle = f" {name} " if i == label_row else " " * inner
        lines.append(f"{a:>{width_left}} │{middle}│ {b}".rstrip())
    lines.append(" " * (width_left + 1) + "└" + "─" * inner + "┘")
    return "\n".join(lines)


def _html_port(port: str, note: str) -> str:
    if not port:
        return f'<span class="note">{html.escape(note)}</span>'
    text = f"<code>{html.escape(port)}</code>"
    if note:
        text += f' <span class="note">({html.escape(note)})</span>'
    return text


def html_drawing(name: str, inputs, outputs) -> str:
    """The ports as an HTML table: one row per port, the system's name spanning the rows."""
    rows = max(len(inputs), len(outputs), 1)
    out = ['<table class="pydrake-system"><tbody>']
    for i in range(rows):
        cells = []
        if i < len(inputs):
            cells.append(f'<td class="input">{_html_port(*inputs[i])} →</td>')
        else:
            cells.append('<td class="input"></td>')
        if i == 0:
            cells.append(f'<td class="system" rowspan="{rows}">{html.escape(name)}</td>')
        if i < len(outputs):
            cells.append(f'<td class="output">→ {_html_port(*outputs[i])}</td>')
        else:
            cells.append('<td class="output"></td>')
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</tbody></table>")
    return "".join(out)


class PydrakeSystem(Directive):
    has_content = True

    def run(self):
        try:
            name, inputs, outputs = parse_ports("\n".join(self.content))
        except ValueError as error:
            raise self.error(f"pydrake_system: {error}") from None
        node = pydrake_system_node()
        node["name"], node["inputs"], node["outputs"] = name, inputs, outputs
        return [node]


def visit_html(self, node):
    self.body.append(html_drawing(node["name"], node["inputs"], node["outputs"]))
    raise nodes.SkipNode


def replace_for_non_html(app, doctree, docname):
    if app.builder.format == "html":
        return
    for node in list(doctree.findall(pydrake_system_node)):
        text = text_drawing(node["name"], node["inputs"], node["outputs"])
        node.replace_self(nodes.literal_block(text, text))


GRID_TABLE = re.compile(r"^\s*(\+[-=+]+\+|\|\s.*\|)\s*$")
INLINE_LITERAL = re.compile(r"``.+?``")
RELATIVE_REF = re.compile(
    r":(?P<role>mod|class|func|meth|obj|data|attr|exc):`(?P<target>\.[A-Za-z_][\w.]*)`"
)


def _escape_bars(line: str) -> str:
    """``|`` outside inline literals, escaped: in dqdrake's docstrings a bar is text (|x| is
    a norm), never a substitution reference."""
    out, end = [], 0
    for match in INLINE_LITERAL.finditer(line):
        out.append(line[end : match.start()].replace("|", "\\|"))
        out.append(match.group())
        end = match.end()
    out.append(line[end:].replace("|", "\\|"))
    return "".join(out)


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def plain_text_bars(lines: list[str]) -> None:
    """Escapes the bars of ``lines`` in place, except in literal blocks (after ``::``),
    directives' bodies and grid tables' lines."""
    literal_indent = None
    for i, line in enumerate(lines):
        stripped = line.strip()
        if literal_indent is not None:
            if not stripped or _indent(line) > literal_indent:
                continue
            literal_indent = None
        if stripped.endswith("::"):
            literal_indent = _indent(line)
        if GRID_TABLE.match(line):
            continue
        lines[i] = _escape_bars(line)


def absolute_relative_refs(name: str, lines: list[str]) -> None:
    """In a module's docstring, ``:mod:`.schema``` becomes ``:mod:`~<module>.schema``` when
    that exists, so that it resolves the same in the summary rows the parent package's page
    draws from it (there the current module is the parent)."""

    def absolute(match):
        target = f"{name}{match['target']}"
        if _exists(target):
            return f":{match['role']}:`~{target}`"
        return match.group()

    for i, line in enumerate(lines):
        lines[i] = RELATIVE_REF.sub(absolute, line)


def _exists(dotted: str) -> bool:
    module_name, _, attr = dotted.rpartition(".")
    try:
        importlib.import_module(dotted)
        return True
    except ImportError:
        pass
    try:
        return hasattr(importlib.import_module(module_name), attr)
    except ImportError:
        return False


def process_docstring(app, what, name, obj, options, lines):
    if not name.startswith("dqdrake"):
        return
    plain_text_bars(lines)
    if what == "module":
        absolute_relative_refs(name, lines)


def defined_name(target: str) -> str | None:
    """``package.Name`` -> ``defining.module.Name`` for an object re-exported by a package
    (None when the target is not such a name)."""
    module_name, _, attr = target.rpartition(".")
    if not module_name.startswith("dqdrake"):
        return None
    try:
        module = importlib.import_module(module_name)
    except ImportError:
        return None
    obj = getattr(module, attr, None)
    defined_in = getattr(obj, "__module__", None)
    qualname = getattr(obj, "__qualname__", None)
    if not defined_in or not qualname or defined_in == module_name:
        return None
    return f"{defined_in}.{qualname}"


def resolve_public_name(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    real = defined_name(target)
    if real is None:
        return None
    domain = env.get_domain("py")
    new = node.deepcopy()
    new["reftarget"] = real
    for role in ("obj", node.get("reftype", "obj")):
        new["reftype"] = role
        resolved = domain.resolve_xref(env, node["refdoc"], app.builder, role, real, new, contnode)
        if resolved is not None:
            return resolved
    return None


def _summaries_past_abbreviations() -> None:
    """Autosummary ends a summary at the first full stop followed by a space: "Eq. (5)",
    "Eqs. (238)", "Fig. 7", "e.g. " would cut it there. Skip those abbreviations."""
    import re

    from sphinx.ext import autosummary

    autosummary.periods_re = re.compile(
        r"(?<!\bEq)(?<!\bEqs)(?<!\bFig)(?<!\bFigs)(?<!\be\.g)(?<!\bi\.e)(?<!\bvs)\.(?:\s+)"
    )


def setup(app):
    _summaries_past_abbreviations()
    app.add_node(pydrake_system_node, html=(visit_html, None))
    app.add_directive("pydrake_system", PydrakeSystem)
    app.connect("doctree-resolved", replace_for_non_html)
    app.connect("missing-reference", resolve_public_name)
    app.connect("autodoc-process-docstring", process_docstring)
    app.add_css_file("pydrake_system.css")
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
