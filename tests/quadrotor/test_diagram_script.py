"""diagrams/quadrotor.py, the script a user would write from the public blocks, reproduces the
metrics of the scenario it mirrors (quadrotor_hover_step), shortened, to 1e-12, and writes its
graph where it is told."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dqdrake.scenario import load_scenario, simulate

ROOT = Path(__file__).parents[2]
SCRIPT = ROOT / "diagrams" / "quadrotor.py"
DURATION = 2.0  # [s]: the first position step under way


def test_script_reproduces_the_hover_step_metrics(tmp_path):
    run = subprocess.run(
        [sys.executable, str(SCRIPT), "--duration", str(DURATION), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    )
    printed = json.loads(run.stdout)
    expected = simulate(load_scenario(ROOT / "scenarios" / "quadrotor_hover_step.yaml"), DURATION)
    assert printed.keys() == expected.metrics.keys()
    for name, value in expected.metrics.items():
        if value is None:
            assert printed[name] is None, name
        else:
            assert printed[name] == pytest.approx(value, rel=1e-12, abs=0.0), name
    assert (tmp_path / "quadrotor.dot").read_text().count("station") > 0
