"""The generic tracking metrics (analysis.metrics) on synthetic logs with closed-form answers."""

import math

import numpy as np
import pytest

from dqdrake.algebra import (
    dq_conj,
    dq_exp,
    dq_from_pose,
    dq_mul,
    dq_to_six,
    euler321_to_quat,
    quat_exp,
)
from dqdrake.analysis.metrics import (
    moving_mean,
    pose_tracking_metrics,
    steady_state_metrics,
    tracking_errors,
)

AXIS = np.array([1.0, 2.0, 2.0]) / 3.0
Q_DI = dq_from_pose(euler321_to_quat(math.radians(30.0), 0.1, -0.2), r_I=[7.0, -3.0, 2.0])
R_BD_B = np.array([0.3, -0.4, 1.2])  # |r| = 1.3
W_BI_B = np.array([0.01, -0.02, 0.03, 0.4, -0.1, 0.2])
W_DI_D = np.array([0.0, 0.005, 0.02, 0.1, 0.3, -0.2])


def relative_pose(angle_deg):
    """q_BD: a turn by angle_deg about AXIS and the offset R_BD_B (in B)."""
    return dq_from_pose(quat_exp(0.5 * math.radians(angle_deg) * AXIS), r_B=R_BD_B)


def test_tracking_errors_of_a_constant_offset():
    # B sits 2 deg and 1.3 m off D (q_BI = q_DI q_BD, Eq. 54), at every sample; the second
    # sample's q_BI has the other sign (the same pose) and the third is scaled by 1.01 (the
    # attitude error angle ignores the norm).
    q_BD = relative_pose(2.0)
    q_BI = dq_mul(Q_DI, q_BD)
    logs = (
        np.array([q_BI, -q_BI, 1.01 * q_BI]),
        np.tile(W_BI_B, (3, 1)),
        np.tile(Q_DI, (3, 1)),
        np.tile(W_DI_D, (3, 1)),
    )
    e = tracking_errors(*logs)
    assert set(e) == {"q_BD", "r_BD_B", "attitude_error_deg", "omega_BD_B", "v_BD_B"}
    np.testing.assert_allclose(e["q_BD"][0], q_BD, atol=1e-15)
    np.testing.assert_allclose(e["q_BD"][1], -q_BD, atol=1e-15)
    np.testing.assert_allclose(e["r_BD_B"][:2], [R_BD_B, R_BD_B], atol=1e-14)
    np.testing.assert_allclose(e["attitude_error_deg"], 2.0, rtol=1e-12)


def test_relative_velocity_is_the_rate_of_the_relative_pose():
    # w^B_B/D = 2 q_BD* dq_BD/dt (the kinematics q' = 1/2 q w, Eq. 52), by central differences
    # of q_BD(t) = q_DI(t)* q_BI(t) with each frame moving at its constant body dual velocity.
    q_BI = dq_mul(Q_DI, relative_pose(2.0))
    e = tracking_errors(q_BI[None], W_BI_B[None], Q_DI[None], W_DI_D[None])

    def q_BD(t):
        a = dq_mul(q_BI, dq_exp(0.5 * t * W_BI_B))
        d = dq_mul(Q_DI, dq_exp(0.5 * t * W_DI_D))
        return dq_mul(dq_conj(d), a)

    h = 1e-5
    w_BD_B = dq_to_six(2.0 * dq_mul(dq_conj(q_BD(0.0)), (q_BD(h) - q_BD(-h)) / (2 * h)))
    np.testing.assert_allclose(e["omega_BD_B"][0], w_BD_B[:3], atol=1e-9)
    np.testing.assert_allclose(e["v_BD_B"][0], w_BD_B[3:], atol=1e-9)


def test_pose_tracking_metrics_are_the_last_errors_and_the_peak_control():
    errors = {
        "r_BD_B": np.array([[9.0, 9.0, 9.0], [3.0, 4.0, 12.0]]),
        "attitude_error_deg": np.array([40.0, 2.0]),
        "v_BD_B": np.array([[5.0, 5.0, 5.0], [0.1, 0.2, 0.2]]),
        "omega_BD_B": np.array([[1.0, 1.0, 1.0], [0.01, 0.02, 0.02]]),
    }
    f_B = np.array(
        [[1.0, 2.0, 2.0, 0.0, 0.0, 0.0], [3.0, 4.0, 0.0, 0.0, 0.0, 1.0], [0, 0, 0, 2.0, 3.0, 6.0]]
    )
    m = pose_tracking_metrics(errors, f_B)
    assert m == pytest.approx(
        {
            "final_position_error_m": 13.0,
            "final_attitude_error_deg": 2.0,
            "final_linear_velocity_error_m_s": 0.3,
            "final_angular_velocity_error_deg_s": math.degrees(0.03),
            "max_control_force_n": 5.0,
            "max_control_torque_n_m": 7.0,
        },
        rel=1e-12,
    )


def test_moving_mean_is_centred_and_shrinks_at_the_ends():
    k = np.arange(20.0)
    ramp = moving_mean(np.column_stack((k, np.full(20, 3.0))), 5)
    np.testing.assert_allclose(ramp[2:-2, 0], k[2:-2], atol=1e-12)  # a centred mean of a ramp
    np.testing.assert_allclose(ramp[[0, 1, -1], 0], [1.0, 1.5, 18.0], atol=1e-12)  # 3, 4, 3 kept
    np.testing.assert_allclose(ramp[:, 1], 3.0, atol=1e-15)
    alternating = moving_mean((-1.0) ** k[:, None], 4)
    np.testing.assert_allclose(alternating[2:-2, 0], 0.0, atol=1e-15)


def test_steady_state_metrics_of_known_signals():
    # dt = 0.1 s, so the noise window is 100 samples; the steady state starts at 100 s and
    # holds 19000 samples, 95 periods of the 20 s sinusoid.
    times = np.arange(20000) * 0.1
    after = 100.0
    keep = times >= after
    n = int(keep.sum())
    r = np.zeros((len(times), 3))
    r[:, 0] = np.where(keep, 1e-3 * (times - after), 100.0)  # a ramp from 0, 1 mm/s
    errors = {"r_BD_B": r, "attitude_error_deg": np.where(keep, 2.0, 30.0)}
    f = np.zeros((len(times), 6))
    f[:, 0] = 1.0 + 0.2 * (-1.0) ** np.arange(len(times))  # noise at the sample rate
    f[:, 1] = 0.5 * np.sin(2.0 * np.pi * times / 20.0)  # slow tracking motion
    f[:, 2] = 3.0
    f[:, 3] = 0.7
    m = steady_state_metrics(errors, f, times, after)
    # RMS of the ramp 1e-4 j (j = 0 .. n-1): 1e-4 sqrt((n - 1)(2n - 1) / 6).
    rms_ramp = 1e-4 * math.sqrt((n - 1) * (2 * n - 1) / 6.0)
    # The 100-sample mean passes a 20 s sinusoid with the gain g = sin(pi N f dt) /
    # (N sin(pi f dt)) and half a sample's delay (an even window): what is left has the
    # amplitude |1 - g exp(-i phi)|, phi = pi f dt.
    phi = math.pi * 0.1 / 20.0
    g = math.sin(100 * phi) / (100 * math.sin(phi))
    left = abs(1.0 - g * complex(math.cos(phi), -math.sin(phi)))
    expected = {
        "steady_state_rms_position_error_m": rms_ramp,
        "steady_state_rms_attitude_error_deg": 2.0,
        "steady_state_control_force_std_n": math.sqrt(0.2**2 + 0.5**2 / 2.0),
        "steady_state_control_torque_std_n_m": 0.0,
        "steady_state_control_force_noise_n": math.sqrt(0.2**2 + (0.5 * left) ** 2 / 2.0),
        "steady_state_control_torque_noise_n_m": 0.0,
    }
    assert set(m) == set(expected)
    for name in expected:
        # The last 5 s (50 of 19000 samples) see a shrinking window: 0.02% on the force noise.
        rel = 1e-3 if name == "steady_state_control_force_noise_n" else 1e-9
        assert m[name] == pytest.approx(expected[name], rel=rel, abs=1e-12), name
