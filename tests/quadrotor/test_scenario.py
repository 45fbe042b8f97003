"""The kind: quadrotor scenarios: loading with errors that name the field, the paper's claims
on the shipped scenarios (full length: @long; shortened forms always run), and dqdrake run."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from dqdrake.cli import main
from dqdrake.config import ConfigError
from dqdrake.scenario import load_scenario, simulate
from dqdrake.scenario.loading import parse_scenario

ROOT = Path(__file__).parents[2]
HOVER = ROOT / "scenarios" / "quadrotor_hover_step.yaml"
REORIENTATION = ROOT / "scenarios" / "quadrotor_large_reorientation.yaml"


def test_shipped_scenarios_load():
    hover = load_scenario(HOVER)
    assert hover.reference.tolerance_m == 0.05 and len(hover.reference.steps) == 2
    turn = load_scenario(REORIENTATION)
    assert [c.name for c in turn.controllers] == ["eigenaxis", "euler"]
    assert [c.attitude_error for c in turn.controllers] == ["eigenaxis", "euler"]
    # Equal axis dynamics: the same gains on every axis, for both controllers.
    for c in turn.controllers:
        assert len(set(c.kp_attitude)) == 1 and len(set(c.kd_attitude)) == 1


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("tau_up: 0.040", "tau_up: -0.040", "vehicle.tau_up must be positive, got -0.04"),
        (
            "inertia: [0.013, 0.013, 0.023]",
            "inertia: [0.013, 0.013]",
            "vehicle.inertia must be a list of 3",
        ),
        (
            "inertia: [0.013, 0.013, 0.023]",
            "inertia: [0.0001, 0.0001, 0.0002]",
            "vehicle.inertia minus the rotors",
        ),
        ("omega_max: 1100.0", "omega_max: 500.0", "vehicle.omega_max must exceed the hover speed"),
        (
            "q_BI: [1.0, 0.0, 0.0, 0.0]",
            "q_BI: [1.0, 0.1, 0.0, 0.0]",
            "initial_state.q_BI must be a unit",
        ),
        ("time: 8.0", "time: 0.5", "reference.steps[1].time must be after 1.0 s"),
        (
            "attitude_error: eigenaxis",
            "attitude_error: euler321",
            "controllers[0].attitude_error must be one of",
        ),
        (
            "composition: tilt_first",
            "composition: tilt",
            "controllers[0].composition must be one of",
        ),
        ("thrust_law: magnitude", "thrust_law: eq25", "controllers[0].thrust_law must be one of"),
        (
            "kd_attitude: [12.0, 12.0, 12.0]",
            "kd_attitude: [12.0, 0.0, 12.0]",
            "controllers[0].kd_attitude must be three positive",
        ),
        (
            "  tolerance_m: 0.05",
            "  tolerance_m: 0.05\n  tolerance_deg: 1.0",
            "unknown key 'reference.tolerance_deg'",
        ),
        ("reference: !PositionSteps", "reference: !Steps", "reference must be tagged with one of"),
        ("control_rate_hz: 200.0", "control_rate_hz: -1.0", "control_rate_hz must be non-negative"),
    ],
)
def test_bad_fields_are_named(old, new, message):
    text = HOVER.read_text()
    assert old in text
    with pytest.raises(ConfigError, match="^bad.yaml: " + _escape(message)):
        parse_scenario(text.replace(old, new, 1), source="bad.yaml")


def _escape(text):
    import re

    return re.escape(text)


def test_comparison_names_must_be_distinct_identifiers():
    text = REORIENTATION.read_text()
    with pytest.raises(ConfigError, match=r"controllers\[1\].name 'eigenaxis' is used twice"):
        parse_scenario(text.replace("name: euler", "name: eigenaxis"), source="x")
    with pytest.raises(ConfigError, match=r"controllers\[1\].name must be a non-empty identifier"):
        parse_scenario(text.replace("name: euler", 'name: ""'), source="x")


def _scenario(path, duration=None):
    scenario = load_scenario(path)
    if duration is not None:
        scenario.simulation.duration = duration
    return scenario


@pytest.fixture(scope="module")
def reorientation():
    return simulate(_scenario(REORIENTATION))


@pytest.fixture(scope="module")
def hover():
    return simulate(_scenario(HOVER))


def test_reorientation_shortened_the_eigenaxis_holds_its_axis():
    """The first 1.5 s (the error falls from 151 to about 50 deg): the eigenaxis controller's
    error axis has stayed within 2 deg of the initial one; the Euler-angle controller's has
    not (its error vector is not along the eigenaxis)."""
    result = simulate(_scenario(REORIENTATION, duration=1.5))
    m = result.metrics
    assert result.status == "completed"
    assert m["eigenaxis_initial_error_angle_deg"] == pytest.approx(151.1, abs=0.1)
    assert m["eigenaxis_final_attitude_error_deg"] < 80.0
    assert m["eigenaxis_max_axis_deviation_deg"] < 2.0
    assert m["euler_max_axis_deviation_deg"] > 2.0


@pytest.mark.long
def test_reorientation_eigenaxis_fixed_axis_and_shorter_path(reorientation):
    """The paper's claim: with equal axis dynamics, the instantaneous error eigenaxis stays
    within 2 deg of the initial one until the error is below 1 deg, and the eigenaxis
    controller travels a smaller total rotation than the Euler-angle controller (and about
    the initial error angle itself: it is the shortest rotation, less the final error)."""
    m = reorientation.metrics
    assert reorientation.status == "completed"
    assert m["eigenaxis_time_to_attitude_threshold_s"] is not None
    assert m["eigenaxis_max_axis_deviation_deg"] < 2.0
    assert m["euler_time_to_attitude_threshold_s"] is not None
    assert m["eigenaxis_total_rotation_angle_deg"] < m["euler_total_rotation_angle_deg"]
    assert m["eigenaxis_total_rotation_angle_deg"] == pytest.approx(
        m["eigenaxis_initial_error_angle_deg"] - m["eigenaxis_final_attitude_error_deg"], rel=2e-3
    )
    # No rotor saturates (the axis dynamics stay linear and equal).
    T_max = load_scenario(REORIENTATION).vehicle.T_max
    for name in ("eigenaxis", "euler"):
        assert 0.0 < m[f"{name}_min_rotor_thrust_n"] and m[f"{name}_max_rotor_thrust_n"] < T_max


def test_reorientation_without_gyroscopic_cancellation_loses_the_axis():
    """The fixed axis needs equal axis dynamics: leaving Euler's and the rotors' gyroscopic
    coupling in (Eqs. 2, 12) turns the eigenaxis by more than 2 deg within 2 s."""
    scenario = _scenario(REORIENTATION, duration=2.0)
    scenario.controllers = scenario.controllers[:1]
    scenario.controllers[0].gyroscopic_compensation = False
    assert simulate(scenario).metrics["eigenaxis_max_axis_deviation_deg"] > 2.0


def test_hover_shortened_altitude_held_during_the_first_step():
    result = simulate(_scenario(HOVER, duration=4.0))
    scenario = load_scenario(HOVER)
    x = result.logs["body_state"]
    assert result.metrics["max_altitude_error_m"] < scenario.reference.altitude_tolerance_m
    # Moving toward the 2 m set point without overshoot, and hardly sideways (the rotors' lag
    # leaves a little of the gyroscopic coupling: below 1 mm).
    assert 1.0 < x[-1, 4] < 2.0
    assert np.all(np.diff(x[result.times > 1.2, 4]) >= 0.0)
    assert np.max(np.abs(x[:, 5])) < 1e-3


@pytest.mark.long
def test_hover_steps_settle_within_the_stated_tolerance(hover):
    scenario = load_scenario(HOVER)
    m = hover.metrics
    steps = [s.time for s in scenario.reference.steps]
    assert hover.status == "completed"
    # Each step settles within tolerance_m before the next step (or the end of the run).
    assert m["settling_time_s"] is not None
    assert m["settling_time_s"] < min(np.diff([*steps, scenario.simulation.duration]))
    assert m["final_position_error_m"] < scenario.reference.tolerance_m
    assert m["max_altitude_error_m"] < scenario.reference.altitude_tolerance_m
    # The heading stays at the reference (no yaw command).
    q = hover.logs["body_state"][:, 0:4]
    assert np.max(np.abs(2 * np.arctan2(q[:, 3], q[:, 0]))) < math.radians(0.1)


def test_dqdrake_run_writes_summary_plots_and_replay(tmp_path):
    assert (
        main(["run", str(REORIENTATION), "--out", str(tmp_path), "--duration", "0.5", "--quiet"])
        == 0
    )
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["scenario"] == "quadrotor_large_reorientation"
    assert summary["status"] == "completed" and summary["sim_time_s"] == 0.5
    for name in ("eigenaxis", "euler"):
        assert f"{name}_total_rotation_angle_deg" in summary["metrics"]
        assert f"{name}_max_axis_deviation_deg" in summary["metrics"]
    assert all(k.endswith(("_deg", "_s", "_m", "_n")) for k in summary["metrics"])
    for name in ("reorientation.png", "attitude.png", "rotors.png", "motor_step_response.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    assert (tmp_path / "replay.html").read_text().startswith("<!DOCTYPE html>")
    log = np.load(tmp_path / "log.npz")
    assert log["eigenaxis_body_state"].shape == (len(log["t"]), 13)
