"""The scripts in diagrams/: each, shortened, composes public blocks, runs Drake's own Simulator
and writes its graph into the folder given by ``--out`` (by default results/diagrams/); those
that mirror a shipped scenario reproduce the metrics of ``simulate()`` of it over the same
duration to 1e-12, and the custom controller tracks the §6.7.4 reference.
(diagrams/quadrotor.py: tests/quadrotor/test_diagram_script.py.)"""

import importlib.util
import math
from pathlib import Path

import pytest

from dqdrake.scenario import load_scenario, simulate

ROOT = Path(__file__).parents[1]
# (script, the scenario it mirrors, shortened duration [s], how many metrics must be finite:
# None for all of them; else metrics still without samples must be None in both):
# - the bench's RMS errors count after its 20 s settle time, so it runs past it;
# - §6.7.4 runs past its controller's switch-on (20 s) and first transient window (to 30 s).
MIRRORS = [
    ("orbit_tracking", "orbit_molniya_ellipse_tracking", 20.0, None),
    ("filter_bench", "filter_bench_case1_10hz", 20.5, None),
    ("platform_thrusters", "platform_5dof_thrusters_pose_tracking", 12.6, 12),
    ("platform_vscmg", "platform_3dof_vscmg_imu_attitude_tracking", 3.0, 12),
]


def load_script(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "diagrams" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    ("script", "scenario", "duration", "min_finite"), MIRRORS, ids=[m[0] for m in MIRRORS]
)
def test_script_reproduces_the_scenario_metrics(
    script, scenario, duration, min_finite, tmp_path, capsys
):
    metrics = load_script(script).main(["--duration", str(duration), "--out", str(tmp_path)])
    assert (tmp_path / f"{script}.dot").read_text().startswith("digraph")
    assert scenario in capsys.readouterr().out
    expected = simulate(load_scenario(ROOT / "scenarios" / f"{scenario}.yaml"), duration).metrics
    assert metrics.keys() == expected.keys()
    finite = 0
    for name, value in expected.items():
        if value is None and min_finite is not None:  # no sample yet: None in both
            assert metrics[name] is None, name
            continue
        finite += 1
        assert value is not None and math.isfinite(value), name
        assert metrics[name] == pytest.approx(value, rel=1e-12, abs=1e-300), name
    assert finite >= (len(expected) if min_finite is None else min_finite), finite


def test_custom_controller_tracks_the_five_phase_reference(tmp_path, capsys):
    # 17.5 s to 34 s: the PD is on from 20 s; from 30 s the errors are the hold phase's, where
    # the floor slope's 1.3 N rests against the PD's position gain (40 N/m: about 3 cm).
    errors = load_script("platform_custom_controller").main(
        ["--duration", "16.5", "--out", str(tmp_path)]
    )
    assert "max_position_error_cm" in capsys.readouterr().out
    assert (tmp_path / "platform_custom_controller.dot").read_text().startswith("digraph")
    assert 0.5 < errors["max_position_error_cm"] < 5.0, errors
    assert errors["max_attitude_error_deg"] < 1.0, errors


def test_custom_controller_script_composes_public_names_in_forty_lines():
    text = (ROOT / "diagrams" / "platform_custom_controller.py").read_text()
    imports = [line for line in text.splitlines() if line.startswith("from dqdrake")]
    assert imports and all(line.split()[1].count(".") == 1 for line in imports), imports
    body = text[text.index("def build(") : text.index("def tracking_errors(")].strip()
    assert len(body.splitlines()) <= 40
