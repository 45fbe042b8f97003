"""diagrams/ holds the current graph of every shipped scenario (regenerate with
``dqdrake diagram --all``)."""

from pathlib import Path

import pytest

from dqdrake.analysis.diagram_graph import canonical_graphviz
from dqdrake.scenario import build_diagram, load_scenario

ROOT = Path(__file__).parents[1]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_diagram_graph_is_current(path):
    dot = ROOT / "diagrams" / f"{path.stem}.dot"
    assert dot.exists(), f"missing {dot}: run `dqdrake diagram --all`"
    expected = canonical_graphviz(build_diagram(load_scenario(path)))
    assert dot.read_text() == expected, f"{dot} is stale: run `dqdrake diagram --all`"
