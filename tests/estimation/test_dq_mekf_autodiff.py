"""The DQ-MEKF's Jacobians (seed §4.3-§4.5) against AutoDiffXd Jacobians of the nonlinear
error dynamics and measurement functions: F and G of Eq. (124), H of Eq. (131), H7 of
Eq. (138), and F15, G15, H of the gyro + accelerometer filter (§4.5).

Central differences (test_dq_mekf.py) check these to ~1e-6 relative; AutoDiffXd carries the
derivative through the same algebra (the products, Eq. 47's scalar parts) without
truncation, so the only error left is the rounding of the forward sweep: a few ulp of the
largest term that enters one entry. The tolerance 1e-12 relative to the largest entry of the
Jacobian is ~5000 ulp, room for sums of ~10 terms of O(|w|^2) each.
"""

import numpy as np
import pytest
from pydrake.autodiffutils import ExtractGradient, InitializeAutoDiff
from test_dq_mekf import error_rate, random_pose
from test_dq_mekf_imu import IMU, random_estimate
from test_dq_mekf_imu import error_rate as imu_error_rate

from dqdrake.algebra import dq_from_vector_parts, dq_mul, dq_translation_in_parent
from dqdrake.estimation import dq_mekf_imu as imu_filter
from dqdrake.estimation import (
    pose_measurement_jacobian,
    pose_position_measurement_jacobian,
    process_jacobians,
)

SEEDS = range(5)


def autodiff_jacobian(f, x0: np.ndarray) -> np.ndarray:
    """d f / d x at x0 by forward-mode AutoDiffXd: x0 seeded with the identity."""
    x = InitializeAutoDiff(np.asarray(x0, dtype=float)).reshape(-1)
    out = np.asarray(f(x), dtype=object).reshape(-1)
    return ExtractGradient(out)


def assert_jacobian(found: np.ndarray, expected: np.ndarray) -> None:
    assert found.shape == expected.shape
    scale = max(1.0, np.abs(expected).max())
    np.testing.assert_allclose(found, expected, rtol=0.0, atol=1e-12 * scale)


@pytest.mark.parametrize("seed", SEEDS)
def test_F_and_G_are_the_autodiff_jacobians_of_the_error_dynamics(seed):
    rng = np.random.default_rng(seed)
    w_hat, b_hat = rng.normal(size=6), rng.normal(size=6)
    F, G = process_jacobians(w_hat)
    eta0 = np.zeros(6)
    assert_jacobian(F, autodiff_jacobian(lambda x: error_rate(x, w_hat, b_hat, eta0), np.zeros(12)))
    G_ad = autodiff_jacobian(lambda e: error_rate(np.zeros(12), w_hat, b_hat, e), eta0)
    assert_jacobian(G[:, :6], G_ad)


@pytest.mark.parametrize("seed", SEEDS)
def test_H_is_the_autodiff_jacobian_of_the_pose_measurement(seed):
    q_hat = random_pose(np.random.default_rng(seed))
    H_ad = autodiff_jacobian(lambda x: dq_mul(q_hat, dq_from_vector_parts(x[:6])), np.zeros(12))
    assert_jacobian(pose_measurement_jacobian(q_hat), H_ad)


@pytest.mark.parametrize("seed", SEEDS)
def test_H7_is_the_autodiff_jacobian_of_the_attitude_and_position_measurement(seed):
    q_hat = random_pose(np.random.default_rng(seed))

    def h(x):  # Eq. (137)
        q = dq_mul(q_hat, dq_from_vector_parts(x[:6]))
        return np.concatenate((q[:4], dq_translation_in_parent(q)))

    assert_jacobian(pose_position_measurement_jacobian(q_hat), autodiff_jacobian(h, np.zeros(12)))


@pytest.mark.parametrize("seed", SEEDS)
def test_imu_F_and_G_are_the_autodiff_jacobians_of_the_error_dynamics(seed):
    rng = np.random.default_rng(seed)
    q_hat, b_hat = random_estimate(rng)
    omega_m, n_m = rng.normal(size=3), rng.normal(size=3)
    F, G = imu_filter.process_jacobians(q_hat, omega_m - b_hat[0:3], b_hat[3:6], IMU)
    args = (q_hat, b_hat, omega_m, n_m)
    assert_jacobian(
        F, autodiff_jacobian(lambda x: imu_error_rate(x, np.zeros(15), *args), np.zeros(15))
    )
    G_ad = autodiff_jacobian(lambda w: imu_error_rate(np.zeros(15), w, *args), np.zeros(15))
    # eta_v has zero covariance (Eq. 147; Q15 of Eq. 153): the seed's G15 keeps only its
    # pose-kinematics rows, as in test_dq_mekf_imu.py.
    used = [k for k in range(15) if k not in (3, 4, 5)]
    assert_jacobian(G[:, used], G_ad[:, used])
    assert_jacobian(G[:6, 3:6], G_ad[:6, 3:6])


@pytest.mark.parametrize("seed", SEEDS)
def test_imu_H_is_the_autodiff_jacobian_of_the_pose_measurement(seed):
    q_hat, _ = random_estimate(np.random.default_rng(seed))
    H_ad = autodiff_jacobian(lambda x: dq_mul(q_hat, dq_from_vector_parts(x[:6])), np.zeros(15))
    assert_jacobian(imu_filter.pose_measurement_jacobian(q_hat), H_ad)


def test_the_autodiff_jacobian_sees_a_wrong_entry():
    """A Jacobian off by 1e-9 in one entry, far below what central differences resolve
    (~1e-6 relative), fails here."""
    rng = np.random.default_rng(0)
    w_hat, b_hat = rng.normal(size=6), rng.normal(size=6)
    F, _ = process_jacobians(w_hat)
    F[1, 2] += 1e-9
    F_ad = autodiff_jacobian(lambda x: error_rate(x, w_hat, b_hat, np.zeros(6)), np.zeros(12))
    with pytest.raises(AssertionError):
        assert_jacobian(F, F_ad)
