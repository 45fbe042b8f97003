"""tests/golden/diagrams/ holds the current graph of every shipped scenario (regenerate with
``dqdrake diagram --all --out tests/golden/diagrams`` from the repository's root; the .svg
files it also writes when Graphviz is installed are not kept)."""

from pathlib import Path

import pytest

from dqdrake.analysis.diagram_graph import canonical_graphviz
from dqdrake.scenario import build_diagram, load_scenario

ROOT = Path(__file__).parents[1]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
GOLDEN = ROOT / "tests" / "golden" / "diagrams"
REGENERATE = "dqdrake diagram --all --out tests/golden/diagrams"


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_diagram_graph_is_current(path):
    dot = GOLDEN / f"{path.stem}.dot"
    assert dot.exists(), f"missing {dot}: run `{REGENERATE}`"
    expected = canonical_graphviz(build_diagram(load_scenario(path)))
    assert dot.read_text() == expected, f"{dot} is stale: run `{REGENERATE}`"


def test_readme_picture_is_current():
    """docs/station_and_flight_computer.dot: the §6.7.4 diagram one level deep, the picture of
    the station / flight-computer split in the guide (docs/guide/building_diagrams.rst)."""
    dot = ROOT / "docs" / "station_and_flight_computer.dot"
    scenario = load_scenario(ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml")
    expected = canonical_graphviz(build_diagram(scenario), max_depth=1)
    assert dot.read_text() == expected, f"{dot} is stale: regenerate it (see this test)"
