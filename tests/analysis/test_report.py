"""The per-run report.html: its content from a summary and a folder of outputs, and the page
as headless Chromium shows it (see conftest.py)."""

import html
import re
import shutil

import numpy as np
import pytest
from matplotlib.figure import Figure

from dqdrake.analysis.plots import save_figure
from dqdrake.analysis.report import write_report
from dqdrake.platform.scenario.definitions import DEFINITIONS

SUMMARY = {
    "scenario": "platform_5dof_thrusters_pose_tracking",
    "seed": 1,
    "status": "stopped",
    "reason": "wheel 2 over speed at t=81.20 s",
    "sim_time_s": 81.2,
    "wall_time_s": 9.125,
    "metrics": {"rms_attitude_estimation_error_deg": 0.2134567, "final_position_error_cm": None},
}
SVG = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="120" height="40">'
    '<rect width="120" height="40" fill="#48c"/></svg>'
)


def plot(path, title: str | None):
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    ax.plot(np.arange(5), np.arange(5) ** 2)
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


@pytest.fixture
def outputs(tmp_path):
    """A run folder: two captioned plots, one without a title, the diagram graph, a replay."""
    plot(tmp_path / "attitude.png", "run: attitude & angular velocity")
    plot(tmp_path / "path.png", "run: path of CR")
    plot(tmp_path / "duty_cycle.png", None)
    (tmp_path / "diagram.dot").write_text("digraph { a -> b }\n")
    (tmp_path / "diagram.svg").write_text(SVG)
    (tmp_path / "replay.html").write_text("<!DOCTYPE html><html><body></body></html>")
    return tmp_path


def table(page: str) -> dict[str, str]:
    """{name: value} of the summary's and the metrics' rows."""
    rows = re.findall(r"<tr><th>(.*?)</th><td[^>]*>(.*?)</td>", page)
    return {html.unescape(k): html.unescape(v) for k, v in rows}


def metric_rows(page: str) -> dict[str, tuple[str, str, str]]:
    """{metric: (tooltip of its value, unit, definition)} of the metrics table."""
    rows = re.findall(
        r'<tr><th>([^<]*)</th><td[^>]*title="([^"]*)">[^<]*</td><td>([^<]*)</td>'
        r'<td class="definition">([^<]*)</td></tr>',
        page,
    )
    return {html.unescape(k): tuple(html.unescape(x) for x in rest) for k, *rest in rows}


def test_report_holds_the_summary_every_plot_the_diagram_and_the_replay(outputs):
    path = write_report(outputs, SUMMARY)
    assert path == outputs / "report.html"
    page = path.read_text()
    assert page.startswith("<!DOCTYPE html>") and "<script" not in page
    assert table(page) == {
        "scenario": "platform_5dof_thrusters_pose_tracking",
        "seed": "1",
        "status": "stopped",
        "reason": "wheel 2 over speed at t=81.20 s",
        "sim time [s]": "81.2",
        "wall time [s]": "9.125",
        "rms_attitude_estimation_error_deg": "0.213457",
        "final_position_error_cm": "n/a",
    }
    figures = re.findall(r'<img src="([^"]+)" alt="[^"]*">\s*<figcaption>(.*?)</figcaption>', page)
    captions = {src: html.unescape(text) for src, text in figures}
    assert captions == {
        "attitude.png": "attitude.png: run: attitude & angular velocity",
        "duty_cycle.png": "duty_cycle.png: duty cycle",  # no title saved: the file's name
        "path.png": "path.png: run: path of CR",
        "diagram.svg": 'The Drake diagram (<a href="diagram.dot">Graphviz source</a>)',
    }
    assert '<a href="replay.html">' in page


def test_report_shows_each_metric_with_its_unit_formula_frame_and_window(outputs):
    metrics = {**SUMMARY["metrics"], "max_abs_yaw_error_deg_after_transient": 0.5, "other": 1.0}
    page = write_report(outputs, {**SUMMARY, "metrics": metrics}, DEFINITIONS).read_text()
    rows = metric_rows(page)
    assert set(rows) == set(metrics)
    tooltip, unit, text = rows["rms_attitude_estimation_error_deg"]
    assert unit == "deg"
    assert text.startswith("sqrt(mean alpha^2), alpha the rotation angle of q_hat_SI* q_SI.")
    assert "Window: the samples at t >= estimation_settle." in text
    assert tooltip == f"{text} Unit: deg."
    tooltip, unit, text = rows["max_abs_yaw_error_deg_after_transient"]
    assert unit == "deg" and "Frame: S relative to D." in text
    assert "t >= controller_on_after" in text and "transients" in text
    assert rows["final_position_error_cm"][1] == "cm"
    assert "Only with configuration 5dof or 2+1dof" in rows["final_position_error_cm"][2]
    assert rows["other"] == ("no definition", "", "no definition")


def test_report_without_definitions_says_so_for_every_metric(outputs):
    rows = metric_rows(write_report(outputs, SUMMARY).read_text())
    assert rows == {k: ("no definition", "", "no definition") for k in SUMMARY["metrics"]}


def test_report_without_svg_links_the_dot_graph_and_without_replay_has_no_link(outputs):
    (outputs / "diagram.svg").unlink()
    (outputs / "replay.html").unlink()
    page = write_report(outputs, {**SUMMARY, "metrics": {}}).read_text()
    assert '<a href="diagram.dot">diagram.dot</a>' in page
    assert "diagram.svg" not in page and "replay.html" not in page
    assert len(re.findall(r"<img ", page)) == 3


IMAGES_PROBE = """
return Array.from(document.images).map((img) => {
  const box = img.getBoundingClientRect();
  return {src: img.getAttribute("src"), width: img.naturalWidth, height: img.naturalHeight,
          shown: box.width > 0 && box.height > 0 && getComputedStyle(img).display !== "none"};
});
"""


def test_report_in_chromium_shows_every_plot_and_the_diagram(outputs, browser_probe):
    write_report(outputs, SUMMARY)
    moved = outputs.with_name(f"{outputs.name}_moved")  # the links are relative to the folder
    shutil.move(outputs, moved)
    images = browser_probe(moved / "report.html", IMAGES_PROBE)
    assert "error" not in images, images
    by_src = {i["src"]: i for i in images}
    assert set(by_src) == {"attitude.png", "path.png", "duty_cycle.png", "diagram.svg"}
    for src in ("attitude.png", "path.png", "duty_cycle.png"):
        # Loaded and decoded (a broken link gives naturalWidth 0), and laid out on the page.
        assert (by_src[src]["width"], by_src[src]["height"]) == (330, 220), by_src[src]
        assert by_src[src]["shown"], by_src[src]
    assert (by_src["diagram.svg"]["width"], by_src["diagram.svg"]["height"]) == (120, 40)
