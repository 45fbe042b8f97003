"""The per-run report: one self-contained HTML page (no script) beside a run's outputs.

``report.html`` shows the run's summary (status, reason, simulated and wall time), every
metric with its unit and definition (formula, frame, window, from the kind's
:class:`~dqdrake.analysis.definitions.Definitions`; also the value's tooltip), every PNG plot
of the folder with its caption (the Title text the plot was saved with, else its file name),
the diagram's graph (``diagram.svg``, else a link to ``diagram.dot``) and a link to
``replay.html``. Files are referenced by relative links, so the folder can be moved or served
as it is.
"""

from __future__ import annotations

import html
import math
from pathlib import Path

STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1200px; color: #222; }
table { border-collapse: collapse; margin-bottom: 1.5em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.7em; text-align: left; }
td.number { text-align: right; font-family: monospace; }
td.definition { font-size: 0.9em; max-width: 40em; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-style: italic; margin-top: 0.3em; }
"""


def png_caption(path: Path) -> str:
    """The Title text stored in the PNG (see ``analysis.plots.save_figure``), else ""."""
    from PIL import Image

    try:
        with Image.open(path) as image:
            return str(image.info.get("Title", ""))
    except OSError:
        return ""


def _value(value) -> tuple[str, str]:
    """(text, css class) of a summary or metric value."""
    if value is None:
        return "n/a", ""
    if isinstance(value, bool):
        return str(value), ""
    if isinstance(value, int | float):
        return (f"{value:.6g}" if math.isfinite(value) else str(value)), "number"
    return str(value), ""


def _rows(summary: dict) -> list[tuple[str, object]]:
    return [
        ("scenario", summary.get("scenario")),
        ("seed", summary.get("seed")),
        ("status", summary.get("status")),
        ("reason", summary.get("reason")),
        ("sim time [s]", summary.get("sim_time_s")),
        ("wall time [s]", summary.get("wall_time_s")),
    ]


def metric_cells(name: str, definitions) -> tuple[str, str, str]:
    """(unit, definition text, tooltip) of metric ``name``: its formula, frame, window and
    condition, or "no definition" when ``definitions`` (None, or a kind's) has none for it."""
    d = definitions.metric(name) if definitions is not None else None
    if d is None:
        return "", "no definition", "no definition"
    text = f"{d.formula}. Frame: {d.frame}. Window: {d.window}."
    if d.only_when is not None:
        text += f" Only with {d.only_when}."
    return d.unit, text, f"{text} Unit: {d.unit}."


def report_html(out: Path, summary: dict, definitions=None) -> str:
    """The text of ``out``/report.html for ``summary`` (the run's summary.json), the metrics
    described by ``definitions`` (a kind's, narrowed to the scenario; None: undescribed)."""
    e = html.escape
    name = str(summary.get("scenario", out.name))
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        f'<head><meta charset="utf-8"><title>{e(name)}: run report</title>',
        f"<style>{STYLE}</style></head>",
        "<body>",
        f"<h1>{e(name)}</h1>",
        '<h2 id="summary">Summary</h2>',
        '<table id="run">',
    ]
    for key, value in _rows(summary):
        text, css = _value(value)
        cell = f'<td class="{css}">' if css else "<td>"
        parts.append(f"<tr><th>{e(str(key))}</th>{cell}{e(text)}</td></tr>")
    parts += [
        "</table>",
        '<h2 id="metrics-heading">Metrics</h2>',
        '<table id="metrics">',
        "<tr><th>metric</th><th>value</th><th>unit</th><th>definition</th></tr>",
    ]
    for key, value in (summary.get("metrics") or {}).items():
        text, css = _value(value)
        unit, definition, tooltip = metric_cells(key, definitions)
        cell = f'<td class="{css}" title="{e(tooltip)}">' if css else f'<td title="{e(tooltip)}">'
        parts.append(
            f"<tr><th>{e(str(key))}</th>{cell}{e(text)}</td><td>{e(unit)}</td>"
            f'<td class="definition">{e(definition)}</td></tr>'
        )
    parts.append("</table>")

    replay = out / "replay.html"
    if replay.is_file():
        parts.append(f'<p id="replay"><a href="{e(replay.name)}">3D replay (Meshcat)</a></p>')

    plots = sorted(p for p in out.glob("*.png") if p.is_file())
    parts.append('<h2 id="plots">Plots</h2>')
    if not plots:
        parts.append("<p>No plots were written for this run.</p>")
    for path in plots:
        caption = png_caption(path) or path.stem.replace("_", " ")
        parts += [
            "<figure>",
            f'<img src="{e(path.name)}" alt="{e(caption)}">',
            f"<figcaption>{e(path.name)}: {e(caption)}</figcaption>",
            "</figure>",
        ]

    parts.append('<h2 id="diagram">Diagram</h2>')
    svg, dot = out / "diagram.svg", out / "diagram.dot"
    if svg.is_file():
        source = f' (<a href="{dot.name}">Graphviz source</a>)' if dot.is_file() else ""
        parts += [
            "<figure>",
            f'<img src="{svg.name}" alt="the run\'s Drake diagram">',
            f"<figcaption>The Drake diagram{source}</figcaption>",
            "</figure>",
        ]
    elif dot.is_file():
        parts.append(
            f'<p>The Drake diagram as Graphviz text: <a href="{dot.name}">{dot.name}</a> '
            "(install Graphviz for the picture).</p>"
        )
    else:
        parts.append("<p>No diagram graph was written for this run.</p>")
    parts += ["</body>", "</html>", ""]
    return "\n".join(parts)


def write_report(out: Path, summary: dict, definitions=None) -> Path:
    """Write ``out``/report.html (see the module docstring) and return its path."""
    out = Path(out)
    path = out / "report.html"
    path.write_text(report_html(out, summary, definitions), encoding="utf-8")
    return path
