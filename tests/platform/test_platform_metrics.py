"""The platform experiments' metrics (kinds.platform.metrics) on synthetic logs with
closed-form answers: every metric they return."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from dqdrake.algebra import (
    dq_from_pose,
    euler321_to_quat,
    quat_mul,
    quat_to_rotation,
)
from dqdrake.platform.scenario.metrics import (
    after_transient_mask,
    platform_metrics,
    tracking_errors,
)
from dqdrake.units import RPM

DT = 0.5
TIMES = np.arange(0.0, 60.0, DT)  # 120 samples
N = len(TIMES)
# Controller on at 10 s; a transient window [20, 25) s: 20 + 10 samples excluded, 90 kept.
ON_AFTER, TRANSIENT = 10.0, (20.0, 25.0)
EXCLUDED = (TIMES < ON_AFTER) | ((TIMES >= TRANSIENT[0]) & (TIMES < TRANSIENT[1]))

Q_DI = euler321_to_quat(math.radians(40.0), 0.0, 0.0)
R_D_I = np.array([1.0, -0.5, -1.2])
OMEGA_D = np.array([0.0, 0.0, 0.05])  # w^D_D/I, rad/s
V_D = np.array([0.02, -0.01, 0.0])  # v^D_D/I, m/s
EULER_ERROR = np.radians([2.0, -1.0, 0.5])  # yaw, pitch, roll of q_DI* q_SI after the transient
RATE_ERROR = np.array([0.001, -0.003, 0.002])  # rad/s
POSITION_ERROR = np.array([0.03, -0.04, 0.25])  # m; z is not a platform error
VELOCITY_ERROR = np.array([0.01, -0.02, 0.3])  # m/s in I


def truth(euler, rate, position, velocity):
    """q_SI and w^S_S/I off the reference by the given errors (q_SD from 3-2-1 angles)."""
    q_SD = euler321_to_quat(*euler)
    q_SI = quat_mul(Q_DI, q_SD)
    R_DS, R_IS, R_ID = quat_to_rotation(q_SD), quat_to_rotation(q_SI), quat_to_rotation(Q_DI)
    omega = R_DS.T @ OMEGA_D + rate
    v = R_IS.T @ (R_ID @ V_D + velocity)
    return dq_from_pose(q_SI, r_I=R_D_I + position), np.concatenate((omega, v))


def logs(configuration="5dof"):
    """Errors: constant after the transient; 10x larger before the switch-on and inside the
    transient window (which the metrics must skip); the last sample's position error is
    [0.06, -0.08] (10 cm). The estimate is 0.5 deg and 3 mm off, its velocity errors constant."""
    poses, velocities = np.empty((N, 8)), np.empty((N, 6))
    for k in range(N):
        scale = 10.0 if EXCLUDED[k] else 1.0
        position = POSITION_ERROR * (2.0 if k == N - 1 else scale)
        poses[k], velocities[k] = truth(
            scale * EULER_ERROR, scale * RATE_ERROR, position, scale * VELOCITY_ERROR
        )
    roll = euler321_to_quat(0.0, 0.0, math.radians(0.5))
    r_hat = R_D_I + np.array([0.0, 0.003, 0.0])
    estimates = np.array([dq_from_pose(quat_mul(q[:4], roll), r_I=r_hat) for q in poses])
    T_max = 0.5
    thrust = np.full((N, 12), 0.2)
    # Three samples over T_max: 1.2 and 1.04 T_max in one, 1.1 and 1.02 T_max in the others.
    thrust[50, 3], thrust[50, 4], thrust[70, 8], thrust[71, 0] = 0.6, 0.52, 0.55, 0.51
    duty = np.zeros((N, 8))
    duty[:, :3] = [0.1, 0.2, 0.3]
    duty[N // 2 :, 3] = 0.4  # total 0.6 for the first half, 1.0 for the second: mean 0.8
    lp_status = np.zeros((N, 3))
    lp_status[:, 2] = np.minimum(np.arange(N), 7)
    diagnostics = np.ones((N, 3))
    diagnostics[30] = [12.0, 3.0, 0.0]
    diagnostics[31] = [2.0, 45.0, 0.0]
    gimbal = np.zeros((N, 4))
    # Operational units 0-2: 10 nonzero commands, 4 inside the 0.01 rad/s deadzone; unit 3 (off)
    # has commands inside the zone that must not count.
    gimbal[:6, 0] = 0.05
    gimbal[6:10, 1] = 0.005
    gimbal[:, 3] = 0.001
    Omega = np.full((N, 4), 100.0)
    Omega[40, 2] = -300.0
    wheel = np.zeros((N, 4))
    wheel[10, 1] = -2.5
    v_M = np.tile(np.arange(1.0, 8.0), (N, 1))
    v_M[-1] = [2.0, 0.1, 0.2, 3.0, 0.3, 4.0, 300.0]
    out = {
        "truth_pose": poses,
        "truth_dual_velocity": velocities,
        "reference_pose": np.tile(dq_from_pose(Q_DI, r_I=R_D_I), (N, 1)),
        "reference_dual_velocity": np.tile(np.concatenate((OMEGA_D, V_D)), (N, 1)),
        "pose_estimate": estimates,
        "dual_velocity_estimate": velocities + np.array([0.002, 0.0, 0.0, 0.0, 0.004, 0.0]),
        "mass_inertia_estimate": v_M,
        "thrust_command": thrust,
        "duty_cycle": duty,
        "lp_status": lp_status,
        "allocation_diagnostics": diagnostics,
        "wheel_acceleration_command": wheel,
        "Omega": Omega,
        "gimbal_rate_command": gimbal,
    }
    scenario = SimpleNamespace(
        configuration=configuration,
        controller_on_after=ON_AFTER,
        transients=[TRANSIENT],
        estimation_settle=30.0,
        platform=SimpleNamespace(T_max=T_max, gimbal_rate_deadzone=0.01),
        actuators=SimpleNamespace(operational=[1.0, 1.0, 1.0, 0.0]),
    )
    return scenario, out


def test_tracking_errors_recover_the_built_errors():
    _, log = logs()
    e = tracking_errors(log)
    assert set(e) == {"euler_error", "rate_error", "position_error", "linear_velocity_error"}
    kept = ~EXCLUDED
    kept[-1] = False
    np.testing.assert_allclose(e["euler_error"][kept], np.tile(EULER_ERROR, (kept.sum(), 1)))
    np.testing.assert_allclose(e["rate_error"][kept], np.tile(RATE_ERROR, (kept.sum(), 1)))
    np.testing.assert_allclose(e["position_error"][-1], 2.0 * POSITION_ERROR[:2], atol=1e-15)
    np.testing.assert_allclose(
        e["linear_velocity_error"][kept], np.tile(VELOCITY_ERROR[:2], (kept.sum(), 1))
    )
    # The other sign of q_SI is the same attitude.
    log["truth_pose"] = -log["truth_pose"]
    np.testing.assert_allclose(tracking_errors(log)["euler_error"][kept][0], EULER_ERROR)


def test_after_transient_mask():
    scenario, _ = logs()
    keep = after_transient_mask(scenario, TIMES)
    np.testing.assert_array_equal(keep, ~EXCLUDED)
    assert keep.sum() == 90


def test_platform_metrics_of_known_logs():
    scenario, log = logs()
    m = platform_metrics(scenario, log, TIMES)
    deg = math.degrees
    expected = {
        "max_abs_euler_error_deg_after_transient": 2.0,
        "max_abs_yaw_error_deg_after_transient": 2.0,
        "max_abs_pitch_error_deg_after_transient": 1.0,
        "max_abs_roll_error_deg_after_transient": 0.5,
        "max_abs_rate_error_deg_s_after_transient": deg(0.003),
        "max_abs_position_error_cm_after_transient": 8.0,  # the last sample, 2 x 4 cm
        "max_abs_linear_velocity_error_m_s_after_transient": 0.02,
        "final_position_error_cm": 10.0,
        "rms_attitude_estimation_error_deg": 0.5,
        "rms_angular_velocity_estimation_error_deg_s": deg(0.002),
        "rms_position_estimation_error_mm": None,  # varies: checked below
        "rms_linear_velocity_estimation_error_mm_s": 4.0,
        "max_lp_thrust_over_T_max": 1.2,
        "fraction_of_time_any_lp_thrust_over_T_max": 3 / N,
        "lp_least_violation_count": 7.0,
        "mean_total_duty_cycle": 0.8,
        "max_condition_number_C": 12.0,
        "max_condition_number_D": 45.0,
        "max_abs_wheel_acceleration_command": 2.5,
        "max_wheel_speed_rpm": 300.0 / RPM,
        "fraction_of_gimbal_commands_in_deadzone": 0.4,
        "final_mass_estimate_kg": 300.0,
        "final_I11_estimate_kg_m2": 2.0,
        "final_I12_estimate_kg_m2": 0.1,
        "final_I13_estimate_kg_m2": 0.2,
        "final_I22_estimate_kg_m2": 3.0,
        "final_I23_estimate_kg_m2": 0.3,
        "final_I33_estimate_kg_m2": 4.0,
    }
    assert set(m) == set(expected)
    # The estimate sits at R_D_I + [0, 3 mm, 0] while the truth is POSITION_ERROR (10x before
    # the switch-on and in the transient) off R_D_I: RMS over t >= 30 s of |error - 3 mm y|.
    settled = TIMES >= 30.0
    offsets = np.tile(POSITION_ERROR, (N, 1))
    offsets[-1] *= 2.0
    rms = math.sqrt(np.mean(np.sum((offsets[settled] - [0.0, 0.003, 0.0]) ** 2, axis=1)))
    expected["rms_position_estimation_error_mm"] = 1e3 * rms
    for name, value in expected.items():
        assert m[name] == pytest.approx(value, rel=1e-9, abs=1e-12), name
    # Log-derived errors are added for the plots.
    assert {"error_euler_error", "error_position_error"} <= set(log)


def test_three_dof_platform_has_no_position_metrics():
    scenario, log = logs("3dof")
    m = platform_metrics(scenario, log, TIMES)
    absent = {
        "max_abs_position_error_cm_after_transient",
        "max_abs_linear_velocity_error_m_s_after_transient",
        "final_position_error_cm",
        "rms_position_estimation_error_mm",
        "rms_linear_velocity_estimation_error_mm_s",
    }
    assert not absent & set(m)
    assert m["max_abs_euler_error_deg_after_transient"] == pytest.approx(2.0)
    assert len(m) == 28 - len(absent)


def test_metrics_without_a_kept_sample_are_none():
    scenario, log = logs()
    scenario.controller_on_after = 100.0  # after the run
    m = platform_metrics(scenario, log, TIMES)
    assert m["max_abs_euler_error_deg_after_transient"] is None
    assert m["max_abs_position_error_cm_after_transient"] is None
    assert m["final_position_error_cm"] == pytest.approx(10.0)
