"""The quadrotor metrics (kinds.quadrotor.metrics) on synthetic logs with closed-form answers:
a designed error-quaternion path for the eigenaxis claims, designed position errors for the
steps."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from dqdrake.algebra import quat_conj, quat_exp, quat_mul
from dqdrake.quadrotor.scenario.metrics import (
    axis_deviation,
    eigenaxis_errors,
    first_time_below,
    metrics,
    position_step_metrics,
    reorientation_metrics,
    settling_time,
    total_rotation_angle,
)
from dqdrake.quadrotor.scenario.schema import (
    AccelerationTarget,
    PositionStep,
    PositionSteps,
    QuadrotorScenario,
)

DEG = math.pi / 180.0
E0 = np.array([0.0, 0.6, 0.8])  # the initial error eigenaxis; U is perpendicular to it
U = np.array([1.0, 0.0, 0.0])
Q_D = quat_exp(0.5 * 60.0 * DEG * E0)  # the target, 60 deg from the identity
TIMES = np.arange(41) * 0.25  # 0 .. 10 s


def rotate(v, axis, angle):
    """v turned by angle about the unit axis (Rodrigues)."""
    return (
        v * math.cos(angle)
        + np.cross(axis, v) * math.sin(angle)
        + axis * (axis @ v) * (1.0 - math.cos(angle))
    )


def designed_path():
    """The error Q_e = Q^-1 Q_d = exp(1/2 alpha e): alpha = 60 - 10 t deg down to 0.5 deg (from
    t = 5.95 s); e tilts from E0 about U by beta = 3 sin(pi t / 6) deg until 6 s (3 deg at
    3 s), then by 8 deg (after the threshold, where the claim does not look). q_BI = Q_d
    Q_e^-1; |omega| = 10 deg/s before 6 s, 0 after."""
    alpha = np.maximum(60.0 - 10.0 * TIMES, 0.5) * DEG
    beta = np.where(TIMES < 6.0, 3.0 * np.sin(np.pi * TIMES / 6.0), 8.0) * DEG
    axes = np.array([rotate(E0, U, b) for b in beta])
    q_BI = np.array(
        [quat_mul(Q_D, quat_conj(quat_exp(0.5 * a * e))) for a, e in zip(alpha, axes, strict=True)]
    )
    omega = np.where(TIMES[:, None] < 6.0, 10.0 * DEG * np.array([0.0, 0.8, -0.6]), 0.0)
    return q_BI, omega, alpha, axes


def test_eigenaxis_errors_and_their_axis_deviation():
    q_BI, _, alpha, axes = designed_path()
    a = eigenaxis_errors(q_BI, np.tile(Q_D, (len(TIMES), 1)))
    np.testing.assert_allclose(a, alpha[:, None] * axes, atol=1e-12)
    # A 200 deg error is reached the short way: 160 deg about the opposite axis.
    long_way = eigenaxis_errors(np.array([[1.0, 0, 0, 0]]), quat_exp(0.5 * 200.0 * DEG * E0)[None])
    np.testing.assert_allclose(long_way[0], -160.0 * DEG * E0, atol=1e-12)
    beta = np.where(TIMES < 6.0, 3.0 * np.sin(np.pi * TIMES / 6.0), 8.0) * DEG
    np.testing.assert_allclose(axis_deviation(a), beta, atol=1e-7)


def test_total_rotation_angle_is_the_trapezoidal_integral_of_the_speed():
    t = np.linspace(0.0, 4.0, 9)
    ramp = np.column_stack((np.zeros(9), 0.3 * t, 0.4 * t))  # |omega| = 0.5 t: exact
    assert total_rotation_angle(t, ramp) == pytest.approx(0.25 * 16.0, rel=1e-12)


def test_first_time_below_is_strict():
    values = np.array([3.0, 2.0, 1.0, 0.5, 2.0])
    assert first_time_below(TIMES[:5], values, 1.0) == 3
    assert first_time_below(TIMES[:5], values, 0.5) is None


def test_reorientation_metrics_of_the_designed_path():
    q_BI, omega, _, _ = designed_path()
    Q_d = np.tile(Q_D, (len(TIMES), 1))
    m = reorientation_metrics(TIMES, q_BI, omega, Q_d, 1.0 * DEG)
    # Below 1 deg first at 6 s (alpha 0.5; 2.5 deg at 5.75 s); the axis tilts 3 deg at most
    # before; the speed's trapezoidal integral is 10 deg/s x 5.75 s + 10/2 x 0.25 s.
    assert m == pytest.approx(
        {
            "initial_error_angle_deg": 60.0,
            "time_to_attitude_threshold_s": 6.0,
            "max_axis_deviation_deg": 3.0,
            "total_rotation_angle_deg": 58.75,
            "final_attitude_error_deg": 0.5,
        },
        rel=1e-9,
    )
    never = reorientation_metrics(TIMES, q_BI, omega, Q_d, 0.1 * DEG)
    assert never["time_to_attitude_threshold_s"] is None
    assert never["max_axis_deviation_deg"] == pytest.approx(8.0, rel=1e-9)  # the whole run


def test_settling_time():
    t = np.arange(20) * 0.5  # 0 .. 9.5 s
    error = np.where(t < 2.0, 1.0, 0.01)
    error[t == 4.0] = 0.2  # the last excursion in [1, 8): settled from 4.5 s
    error[t == 9.0] = 0.3  # outside the window unless it runs to the end
    assert settling_time(t, error, 1.0, 8.0, 0.05) == pytest.approx(3.5)
    assert settling_time(t, error, 1.0, 9.5, 0.05) == pytest.approx(8.5)  # to the end: 9.5 s
    assert settling_time(t, error, 5.0, 8.0, 0.05) == 0.0  # never outside
    assert settling_time(t, error, 1.0, 4.2, 0.05) is None  # the window ends outside
    assert settling_time(t, error, 20.0, 30.0, 0.05) is None  # no sample


def steps_logs():
    """Two steps (0 and 10 s): the error along x is 0.5 m until 3 s, then 1 m from 10 s until
    14.5 s, else 0.01 m (0.02 m after 14.5 s); z is 3 cm off at 12 s."""
    t = np.arange(40) * 0.5
    r_ref = np.where(t[:, None] < 10.0, [0.0, 0.0, 1.0], [1.0, 0.0, 1.0])
    error = np.where(t < 3.0, 0.5, 0.01)
    error = np.where((t >= 10.0) & (t < 14.5), 1.0, error)
    error = np.where(t >= 14.5, 0.02, error)
    r = r_ref + error[:, None] * [1.0, 0.0, 0.0]
    r[t == 12.0, 2] += 0.03
    return t, r, r_ref


def test_position_step_metrics():
    t, r, r_ref = steps_logs()
    m = position_step_metrics(t, r, r_ref, [0.0, 10.0], 0.05)
    assert m == pytest.approx(
        {"settling_time_s": 4.5, "final_position_error_m": 0.02, "max_altitude_error_m": 0.03},
        rel=1e-9,
    )
    assert position_step_metrics(t, r, r_ref, [0.0, 10.0], 0.015)["settling_time_s"] is None


def test_scenario_metrics_of_each_reference():
    q_BI, omega, _, _ = designed_path()
    n = len(TIMES)
    x = np.zeros((n, 13))
    x[:, 0:4], x[:, 7:10] = q_BI, omega
    x[:, 6] = 10.0 + 0.2 * np.sin(TIMES)  # the altitude wanders by 0.2 sin(t) m
    thrust = np.tile([2.0, 3.0, 4.0, 5.0], (n, 1))
    thrust[7, 2], thrust[9, 0] = 7.5, 0.25
    logs = {
        "eigenaxis_body_state": x,
        "eigenaxis_thrust": thrust,
        "eigenaxis_desired_attitude": np.tile(Q_D, (n, 1)),
    }
    s = QuadrotorScenario(
        reference=AccelerationTarget(threshold_deg=1.0),
        controllers=[SimpleNamespace(name="eigenaxis")],
    )
    m = metrics(s, logs, TIMES)
    expected = {
        "eigenaxis_initial_error_angle_deg": 60.0,
        "eigenaxis_time_to_attitude_threshold_s": 6.0,
        "eigenaxis_max_axis_deviation_deg": 3.0,
        "eigenaxis_total_rotation_angle_deg": 58.75,
        "eigenaxis_final_attitude_error_deg": 0.5,
        "eigenaxis_max_altitude_error_m": float(np.max(np.abs(0.2 * np.sin(TIMES)))),
        "eigenaxis_max_rotor_thrust_n": 7.5,
        "eigenaxis_min_rotor_thrust_n": 0.25,
    }
    assert m == pytest.approx(expected, rel=1e-9)

    t, r, r_ref = steps_logs()
    x = np.zeros((len(t), 13))
    x[:, 0], x[:, 4:7] = 1.0, r
    x[:, 9] = np.where(t < 2.0, 0.5, 0.0)  # |omega| 0.5 rad/s to 1.5 s, 0 from 2 s
    logs = {"body_state": x, "thrust": np.full((len(t), 4), 3.0), "reference": r_ref}
    steps = PositionSteps(steps=[PositionStep(time=10.0)], tolerance_m=0.05)
    s = QuadrotorScenario(reference=steps, controllers=[SimpleNamespace(name="")])
    m = metrics(s, logs, t)
    assert m == pytest.approx(
        {
            "settling_time_s": 4.5,
            "final_position_error_m": 0.02,
            "max_altitude_error_m": 0.03,
            "total_rotation_angle_deg": math.degrees(0.5 * 1.5 + 0.5 * 0.5 * 0.5),
            "max_rotor_thrust_n": 3.0,
            "min_rotor_thrust_n": 3.0,
        },
        rel=1e-9,
    )
