"""The scripts in diagrams/ that mirror a shipped scenario: each, shortened, runs Drake's own
Simulator on blocks composed by hand and reproduces the metrics of ``simulate()`` of that
scenario over the same duration, and writes its graph."""

import importlib.util
import math
from pathlib import Path

import pytest

from dqdrake.scenario import load_scenario, simulate

ROOT = Path(__file__).parents[2]
# (script, the scenario it mirrors, shortened duration [s]): the bench's RMS errors count
# after its 20 s settle time, so it runs past it.
MIRRORS = [
    ("orbit_tracking", "orbit_molniya_ellipse_tracking", 20.0),
    ("filter_bench", "filter_bench_case1_10hz", 20.5),
]


def load_script(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "diagrams" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(("script", "scenario", "duration"), MIRRORS, ids=[m[0] for m in MIRRORS])
def test_script_reproduces_the_scenario_metrics(script, scenario, duration, tmp_path, capsys):
    metrics = load_script(script).main(["--duration", str(duration), "--graph-dir", str(tmp_path)])
    assert (tmp_path / f"{script}.dot").read_text().startswith("digraph")
    assert scenario in capsys.readouterr().out
    expected = simulate(load_scenario(ROOT / "scenarios" / f"{scenario}.yaml"), duration).metrics
    assert metrics.keys() == expected.keys()
    for name, value in expected.items():
        assert value is not None and math.isfinite(value), name
        assert metrics[name] == pytest.approx(value, rel=1e-12, abs=1e-300), name
