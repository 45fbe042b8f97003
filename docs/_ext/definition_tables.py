"""Sphinx extension: the ``.. metric_definitions::`` and ``.. signal_definitions::``
directives, which render a scenario kind's tables from its code
(:class:`dqdrake.analysis.definitions.Definitions`, the kind's ``definitions``)::

    .. metric_definitions:: platform

draws one row per metric (name pattern, formula, frame, window, unit, when it is emitted) and
``.. signal_definitions:: platform`` one row per logged array (name pattern, quantity, unit,
frame, when it is logged); each is preceded by the kind's placeholders. An unknown kind, or a
kind without definitions, is an error, so a ``-W`` build fails on it.
"""

from __future__ import annotations

from docutils import nodes
from docutils.parsers.rst import Directive

from dqdrake.scenario.registry import registered_kinds


def _table(header: list[str], rows: list[list[str]], widths: list[int]) -> nodes.table:
    table = nodes.table(classes=["definitions"])
    group = nodes.tgroup(cols=len(header))
    table += group
    for width in widths:
        group += nodes.colspec(colwidth=width)

    def row(cells, literal_first: bool) -> nodes.row:
        r = nodes.row()
        for i, text in enumerate(cells):
            entry = nodes.entry()
            paragraph = nodes.paragraph()
            paragraph += nodes.literal(text, text) if i == 0 and literal_first else nodes.Text(text)
            entry += paragraph
            r += entry
        return r

    head = nodes.thead()
    head += row(header, literal_first=False)
    body = nodes.tbody()
    for cells in rows:
        body += row(cells, literal_first=True)
    group += head
    group += body
    return table


class _Definitions(Directive):
    required_arguments = 1
    has_content = False

    def definitions(self):
        name = self.arguments[0]
        kind = registered_kinds().get(name)
        if kind is None or kind.definitions is None:
            raise self.error(f"{self.name}: no scenario kind {name!r} with definitions")
        return kind.definitions

    def placeholders(self, definitions) -> list[nodes.Node]:
        if not definitions.placeholders:
            return []
        items = nodes.bullet_list()
        for p in definitions.placeholders:
            paragraph = nodes.paragraph()
            paragraph += nodes.literal(f"{{{p.name}}}", f"{{{p.name}}}")
            paragraph += nodes.Text(f": {p.meaning}")
            item = nodes.list_item()
            item += paragraph
            items += item
        intro = nodes.paragraph(text="Placeholders in the names:")
        return [intro, items]


class MetricDefinitions(_Definitions):
    """The metric table of the kind named by the argument."""

    def run(self):
        d = self.definitions()
        rows = [
            [m.name_pattern, m.formula, m.frame, m.window, m.unit, m.only_when or "every run"]
            for m in d.metrics
        ]
        header = ["metric", "formula", "frame", "window", "unit", "emitted with"]
        return [*self.placeholders(d), _table(header, rows, [22, 34, 10, 20, 6, 14])]


class SignalDefinitions(_Definitions):
    """The logged-signal table of the kind named by the argument."""

    def run(self):
        d = self.definitions()
        rows = [
            [s.name_pattern, s.quantity, s.unit, s.frame, s.only_when or "every run"]
            for s in d.signals
        ]
        header = ["logged array", "quantity", "unit", "frame", "logged with"]
        return [_table(header, rows, [22, 36, 18, 14, 14])]


def setup(app):
    app.add_directive("metric_definitions", MetricDefinitions)
    app.add_directive("signal_definitions", SignalDefinitions)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
