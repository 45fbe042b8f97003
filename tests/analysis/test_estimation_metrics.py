"""The estimation metrics (analysis.estimation_metrics) on synthetic logs with closed-form
answers, and their covariance entries against the filter systems' outputs."""

import math

import numpy as np
import pytest

from dqdrake.algebra import dq_from_pose, dq_mul, euler321_to_quat, quat_exp, quat_mul
from dqdrake.analysis.estimation_metrics import (
    POSE_COVARIANCE_ENTRIES,
    estimation_errors,
    inside_3sigma,
    nis_fractions,
    pose_error_state,
    rms_table,
    update_rows,
)
from dqdrake.estimation import DqMekf, DqMekfImu, QvAekf, SqvAekf
from dqdrake.estimation.dq_mekf_imu import ImuModel

AXIS = np.array([2.0, -1.0, 2.0]) / 3.0
Q1 = euler321_to_quat(0.7, -0.2, 0.3)
THETA = math.radians(2.0)
Q2 = quat_mul(Q1, quat_exp(0.5 * THETA * AXIS))  # Q1 turned by 2 deg about AXIS (in B)


def test_multiplicative_pose_error_is_the_vector_part_of_the_error_dual_quaternion():
    # q = q_hat dq with dq = (c, s n) + eps 1/2 (c, s n) rho (rho in B): vec(dq) =
    # [s n, 1/2 (c rho + s n x rho)], c = cos(theta / 2), s = sin(theta / 2).
    rho = np.array([0.01, -0.02, 0.03])
    q_hat = dq_from_pose(Q1, r_I=[1.0, 2.0, -1.4])
    dq = dq_from_pose(quat_exp(0.5 * THETA * AXIS), r_B=rho)
    q = dq_mul(q_hat, dq)
    c, s = math.cos(THETA / 2), math.sin(THETA / 2)
    expected = np.concatenate((s * AXIS, 0.5 * (c * rho + s * np.cross(AXIS, rho))))
    for kind in ("dq_mekf", "dq_mekf_imu"):
        np.testing.assert_allclose(pose_error_state(kind, q_hat, q), expected, atol=1e-15)
        np.testing.assert_allclose(pose_error_state(kind, q_hat, -q), expected, atol=1e-15)


def test_additive_pose_error_is_the_attitude_error_and_the_position_difference():
    r_hat, r = np.array([0.1, 0.2, -1.4]), np.array([0.13, 0.16, -1.38])
    q_hat, q = dq_from_pose(Q1, r_B=r_hat), dq_from_pose(Q2, r_B=r)
    expected = np.concatenate((math.sin(THETA / 2) * AXIS, r - r_hat))
    for kind in ("qv_aekf", "sqv_aekf"):
        np.testing.assert_allclose(pose_error_state(kind, q_hat, q), expected, atol=1e-15)
        np.testing.assert_allclose(pose_error_state(kind, -q_hat, q), expected, atol=1e-15)


def test_estimation_errors_and_their_rms_table():
    # The estimate is 2 deg and |[0.003, -0.004, 0.012]| = 13 mm off at every sample (the second
    # one of the other sign), and its velocity errors are constant.
    n = 10
    p_hat = np.array([1.0, 2.0, -1.4])
    q_hat = dq_from_pose(Q1, r_I=p_hat)
    q_true = dq_from_pose(Q2, r_I=p_hat + np.array([0.003, -0.004, 0.012]))
    w_true = np.tile([0.1, -0.2, 0.3, 0.01, 0.02, 0.03], (n, 1))
    w_hat = w_true + np.array([3e-3, 4e-3, 0.0, 0.0, -6e-3, 8e-3])
    estimates = np.tile(q_hat, (n, 1))
    estimates[1] *= -1.0
    e = estimation_errors(np.tile(q_true, (n, 1)), w_true, estimates, w_hat)
    assert set(e) == {
        "attitude_error_rad",
        "position_error_m",
        "angular_velocity_error",
        "linear_velocity_error",
    }
    np.testing.assert_allclose(e["attitude_error_rad"], THETA, rtol=1e-10)
    np.testing.assert_allclose(e["position_error_m"], 0.013, rtol=1e-12)
    np.testing.assert_allclose(e["angular_velocity_error"], np.tile([3e-3, 4e-3, 0.0], (n, 1)))
    np.testing.assert_allclose(e["linear_velocity_error"], np.tile([0.0, -6e-3, 8e-3], (n, 1)))
    # RMS over the samples kept, after a large first error; the position error a ramp j mm,
    # j = 0..8, whose RMS is sqrt(mean j^2) = sqrt(8 x 17 / 6) mm.
    e["attitude_error_rad"][0] = 1.0
    e["angular_velocity_error"][0] = 1.0
    e["position_error_m"] = 1e-3 * np.concatenate(([100.0], np.arange(9.0)))
    keep = np.arange(n) >= 1
    assert rms_table(e, keep) == pytest.approx(
        {
            "rms_attitude_error_deg": 2.0,
            "rms_position_error_mm": math.sqrt(8 * 17 / 6),
            "rms_angular_velocity_error_deg_s": math.degrees(5e-3),
            "rms_linear_velocity_error_mm_s": 10.0,
        },
        rel=1e-9,
    )
    nothing = rms_table(e, np.zeros(n, bool))
    assert len(nothing) == 4 and all(math.isnan(v) for v in nothing.values())


def test_inside_3sigma_counts_the_bound_as_inside():
    values = np.array([[0.0, 0.5], [3.0, 1.0], [-3.0, 2.0], [3.0001, 0.0], [-6.0, -9.0]])
    variances = np.array([[1.0, -1.0], [1.0, 0.1], [1.0, 4.0], [1.0, 0.0], [4.0, 4.0]])
    # Column 0: |x| <= 3 sigma in rows 0-2 and 4; column 1: rows 2 and 3 (0 <= 0; a negative
    # variance reads as zero, so row 0 is outside).
    np.testing.assert_array_equal(inside_3sigma(values, variances), [0.8, 0.4])
    assert np.all(np.isnan(inside_3sigma(np.zeros((0, 3)), np.zeros((0, 3)))))


def test_nis_counts_each_update_once():
    # The filter holds its last innovation between updates; all-zero rows are before the first.
    nu = np.array([[0, 0], [0, 0], [1, 2], [1, 2], [3, -4], [3, -4], [3, -4], [1, 2.0]])
    rows = update_rows(nu)
    np.testing.assert_array_equal(rows, [2, 4, 7])
    # S (2x2, row-major) with off-diagonal entries that must not be read: sigma 1 and 1.5 at
    # row 2, 1 and 1 at row 4 (|-4| > 3) and 0.2 and 1 at row 7 (|1| > 0.6).
    S = np.tile([9.0, 7.0, 7.0, 9.0], (8, 1))
    S[2], S[4], S[7] = [1.0, 50.0, 50.0, 2.25], [1.0, 50.0, 50.0, 1.0], [0.04, 50, 50, 1.0]
    np.testing.assert_allclose(nis_fractions(nu, S, rows), [2 / 3, 2 / 3])


def test_pose_covariance_entries_pick_the_pose_variances_of_each_filter():
    # Each filter built with P_0 = diag(1, 2, ...): in its error state the six pose components
    # come first ([vec(dq)] or [vec(dq_r), r^B], Eqs. 123, 151, 250), so the entries must pick
    # 1..6 from the filter's covariance_diagonal output, whatever its layout.
    R7, R8 = np.eye(7), np.eye(8)
    q0 = dq_from_pose(Q1, r_I=[0.1, 0.2, -1.4])
    P12, P15 = np.diag(np.arange(1.0, 13.0)), np.diag(np.arange(1.0, 16.0))
    imu = ImuModel(c=9.8, r_AB_B=np.zeros(3))
    systems = {
        "dq_mekf": DqMekf(q0, np.zeros(6), P12, np.eye(12), R8),
        "dq_mekf_imu": DqMekfImu(q0, np.zeros(9), P15, np.eye(15), R8, imu),
        "qv_aekf": QvAekf(Q1, np.zeros(3), np.zeros(6), P12, np.eye(12), R7),
        "sqv_aekf": SqvAekf(Q1, np.zeros(3), np.zeros(6), P12, np.eye(12), R7),
    }
    assert set(systems) == set(POSE_COVARIANCE_ENTRIES)
    for kind, system in systems.items():
        diagonal = system.GetOutputPort("covariance_diagonal").Eval(system.CreateDefaultContext())
        np.testing.assert_array_equal(
            diagonal[POSE_COVARIANCE_ENTRIES[kind]], np.arange(1, 7), kind
        )
