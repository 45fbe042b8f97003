"""tests/golden/diagrams/ holds the current graphs of every shipped scenario, as
``dqdrake diagram`` writes them (regenerate with
``dqdrake diagram --all --out tests/golden/diagrams`` from the repository's root; the .svg
files it also writes when Graphviz is installed are not kept), and each graph of the §6.7.4
loop fits a screen."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from dqdrake.analysis.diagram_graph import diagram_graphviz, write_graphs
from dqdrake.scenario import build_diagram, load_scenario

ROOT = Path(__file__).parents[1]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
GOLDEN = ROOT / "tests" / "golden" / "diagrams"
REGENERATE = "dqdrake diagram --all --out tests/golden/diagrams"
MAIN_JOB = ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_diagram_graphs_are_current(path, tmp_path):
    written = write_graphs(build_diagram(load_scenario(path)), tmp_path, path.stem)
    for dot in (p for p in written if p.suffix == ".dot"):
        golden = GOLDEN / dot.name
        assert golden.exists(), f"missing {golden}: run `{REGENERATE}`"
        assert golden.read_text() == dot.read_text(), f"{golden} is stale: run `{REGENERATE}`"
    stale = {p.name for p in GOLDEN.glob(f"{path.stem}.*dot")} - {p.name for p in written}
    assert not stale, f"{stale} no longer written: run `{REGENERATE}` and remove them"


def test_readme_picture_is_current():
    """docs/station_and_flight_computer.dot: the §6.7.4 diagram one level deep, the picture of
    the station / flight-computer split in the guide (docs/guide/building_diagrams.rst)."""
    dot = ROOT / "docs" / "station_and_flight_computer.dot"
    expected = diagram_graphviz(build_diagram(load_scenario(MAIN_JOB)), max_depth=1)
    assert dot.read_text() == expected, f"{dot} is stale: regenerate it (see this test)"


@pytest.mark.skipif(shutil.which("dot") is None, reason="needs Graphviz (.ci/run installs it)")
@pytest.mark.parametrize("part", [None, "station", "flight_computer"])
def test_the_main_jobs_graphs_fit_a_screen(part):
    """The §6.7.4 loop, its station and its flight computer, each one level deep, render at
    most 1,800 pt wide with Graphviz's default 14-pt labels."""
    diagram = build_diagram(load_scenario(MAIN_JOB))
    system = diagram if part is None else diagram.GetSubsystemByName(part)
    svg = subprocess.run(["dot", "-Tsvg"], input=diagram_graphviz(system), text=True,
                         capture_output=True, check=True).stdout  # fmt: skip
    width, height = map(int, re.search(r'<svg width="(\d+)pt" height="(\d+)pt"', svg).groups())
    assert width <= 1800, (part, width, height)
    assert svg.count('class="node"') >= 3  # the boxes are drawn
