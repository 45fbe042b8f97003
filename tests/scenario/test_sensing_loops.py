"""Closed loops with sensing and actuation (§4.7): a pose sensor on q_BD, the velocity-free
law on held measurements, velocity feedback on the DQ-MEKF, a 100 Hz control hold and
saturation, and two branches in one diagram."""

import copy

import numpy as np
import pytest

from dqdrake.algebra import dq_translation_in_body
from dqdrake.config import ConfigError
from dqdrake.orbit.scenario import validate
from dqdrake.scenario import build_diagram, load_scenario, parse_scenario, simulate

PATH = "scenarios/orbit_velocity_free_vs_dq_mekf.yaml"
SCENARIO = load_scenario(PATH)


@pytest.fixture(scope="module")
def short_run():
    return simulate(copy.deepcopy(SCENARIO), duration=30.0)


def _names(diagram):
    return {s.get_name() for s in diagram.GetSystems()}


def test_both_branches_are_wired_with_their_own_sensing():
    diagram = build_diagram(copy.deepcopy(SCENARIO))
    assert {"reference", "run_monitor"} <= _names(diagram)
    for branch in ("velocity_free", "dq_mekf"):
        station = diagram.GetSubsystemByName(f"{branch}_station")
        assert {"chaser", "environment", "pose_sensor"} <= _names(station)
    held = _names(diagram.GetSubsystemByName("velocity_free_flight_computer"))
    estimated = _names(diagram.GetSubsystemByName("dq_mekf_flight_computer"))
    assert {"pose_hold", "controller", "control_hold", "control_limit"} <= held
    assert {"estimator", "controller", "control_hold", "control_limit"} <= estimated


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda s: setattr(s, "pose_sensor", None), "estimator needs a pose_sensor"),
        (
            lambda s: setattr(s.branches[0], "controller", copy.deepcopy(s.branches[1].controller)),
            "needs the dual velocity",
        ),
        (lambda s: setattr(s.branches[1], "name", "velocity_free"), "is used twice"),
        (lambda s: setattr(s, "control_limit", np.array([5.0] * 5 + [-1.0])), "control_limit"),
        (lambda s: setattr(s.branches[1].estimator, "R", np.ones(7)), "estimator.R"),
    ],
)
def test_bad_sensing_fields_are_named(edit, message):
    scenario = copy.deepcopy(SCENARIO)
    edit(scenario)
    with pytest.raises(ConfigError, match=message):
        validate(scenario)


def test_branches_need_no_top_level_controller():
    text = open(PATH).read()
    assert "\ncontroller:" not in text
    assert parse_scenario(text).loops()[1].name == "dq_mekf"


def test_control_is_saturated_per_component(short_run):
    # Characterisation (seed 1, measured): in the first 30 s the largest force and torque
    # components are 0.803 N and 0.655 N m (velocity-free) and 1.087 N and 0.213 N m (DQ-MEKF),
    # about kp/2 |r| = 0.87 N with |r| = 8.7 m plus the velocity and feedforward terms: the
    # 5 N, 5 N m limit is never reached, so these are the laws' demands, unclipped. Within 3%.
    peaks = {"velocity_free": (0.803, 0.655), "dq_mekf": (1.087, 0.213)}
    for branch, (force, torque) in peaks.items():
        f = np.abs(short_run.logs[f"{branch}_dual_force"])
        assert f[:, :3].max() == pytest.approx(force, rel=0.03), (branch, f.max(axis=0))
        assert f[:, 3:].max() == pytest.approx(torque, rel=0.03), (branch, f.max(axis=0))
    # A 0.3 N, 0.3 N m limit must clip that demand, and every component must stay within it.
    tight = copy.deepcopy(SCENARIO)
    tight.control_limit = np.full(6, 0.3)
    f = simulate(tight, duration=5.0).logs["dq_mekf_dual_force"]
    assert np.abs(f).max() == pytest.approx(0.3, abs=1e-15)
    assert np.mean(np.isclose(np.abs(f[:, :3]), 0.3)) > 0.5


def test_dq_mekf_branch_estimates_the_relative_pose_and_velocity(short_run):
    # Table 11: the filter starts with b = 0 while the truth is b = -w_BD = -0.1 per axis.
    logs, t = short_run.logs, short_run.times
    late = t >= 10.0
    q_hat = logs["dq_mekf_estimated_relative_pose"][late]
    r_hat = np.array([dq_translation_in_body(q) for q in q_hat])
    r_err = np.linalg.norm(r_hat - logs["dq_mekf_error_r_BD_B"][late], axis=1)
    w = np.hstack((logs["dq_mekf_error_omega_BD_B"], logs["dq_mekf_error_v_BD_B"]))[late]
    w_err = np.abs(logs["dq_mekf_estimated_relative_velocity"][late] - w)
    # Measured after 10 s: position errors below 4 mm; velocity errors below 0.0035 rad/s and
    # 0.0114 m/s (the filter's random-walk model lags the controlled accelerations).
    assert r_err.max() < 0.01, r_err.max()
    assert w_err[:, :3].max() < 0.01 and w_err[:, 3:].max() < 0.03, w_err.max(axis=0)


def test_measurements_are_held_for_the_velocity_free_branch(short_run):
    held = short_run.logs["velocity_free_measured_relative_pose"]
    # logged at 10 Hz = the sensor rate, so every logged row is a new, unit measurement
    np.testing.assert_allclose(np.linalg.norm(held[:, :4], axis=1), 1.0, atol=1e-12)
    assert len(np.unique(held[:, 0])) > 0.9 * len(held)


@pytest.mark.long
def test_section_4_7_both_track_and_the_dq_mekf_branch_has_smoother_control():
    # Seed §4.7: both succeed; the velocity-free control shows the sensor noise, the DQ-MEKF
    # branch's does not. Measured after 1500 s (2000 s run, kp 0.2 and kd 0.4 leave the
    # translation lightly damped, zeta ~ 0.06): RMS 0.33 / 0.25 m and 0.031 / 0.0026 deg; force
    # noise 0.0091 / 0.0049 N and torque noise 0.00105 / 0.000225 N m (velocity-free / DQ-MEKF).
    result = simulate(copy.deepcopy(SCENARIO))
    m = result.metrics
    assert result.status == "completed"
    for branch in ("velocity_free", "dq_mekf"):
        assert m[f"{branch}_steady_state_rms_position_error_m"] < 0.5
        assert m[f"{branch}_steady_state_rms_attitude_error_deg"] < 0.1
        assert m[f"{branch}_final_position_error_m"] < 0.05 * np.sqrt(75.0)  # from 8.7 m
    for quantity, ratio in (("force_noise_n", 0.7), ("torque_noise_n_m", 0.5)):
        vf = m[f"velocity_free_steady_state_control_{quantity}"]
        dq = m[f"dq_mekf_steady_state_control_{quantity}"]
        assert dq < ratio * vf, (quantity, vf, dq)
    for quantity in ("force_std_n", "torque_std_n_m"):
        assert (
            m[f"dq_mekf_steady_state_control_{quantity}"]
            < m[f"velocity_free_steady_state_control_{quantity}"]
        )
