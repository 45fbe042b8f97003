"""The Q-MEKF (the real part of §4.3): Jacobians against finite differences, unit estimates,
and consistency on a simulated tumbling body."""

import numpy as np
import pytest
from finite_differences import jacobian

from dqdrake.algebra import quat_exp, quat_mul
from dqdrake.estimation.q_mekf import (
    QMekfEstimate,
    attitude_measurement_jacobian,
    error_state,
    process_jacobians,
    propagate,
    reset_quaternion,
    update_attitude,
)


def quat_from_vector(v):
    return np.array([np.sqrt(1.0 - v @ v), *v])


def error_rate(x, omega_hat, b_hat, eta):
    """vec(dq') and b' from q' = 1/2 q omega, omega = omega_hat + b_hat - b - eta."""
    dq = quat_from_vector(x[:3])
    omega = omega_hat + b_hat - (b_hat + x[3:]) - eta
    rate = -0.5 * quat_mul(np.array([0.0, *omega_hat]), dq) + 0.5 * quat_mul(
        dq, np.array([0.0, *omega])
    )
    return np.concatenate((rate[1:], np.zeros(3)))


@pytest.mark.parametrize("seed", range(5))
def test_jacobians_match_finite_differences(seed):
    rng = np.random.default_rng(seed)
    omega_hat, b_hat = rng.normal(size=3), rng.normal(size=3)
    q_hat = rng.normal(size=4)
    q_hat /= np.linalg.norm(q_hat)
    F, G = process_jacobians(omega_hat)
    np.testing.assert_allclose(
        F, jacobian(lambda x: error_rate(x, omega_hat, b_hat, np.zeros(3)), np.zeros(6)), atol=1e-9
    )
    G_fd = jacobian(lambda e: error_rate(np.zeros(6), omega_hat, b_hat, e[:3]), np.zeros(6))
    np.testing.assert_allclose(G[:, :3], G_fd[:, :3], atol=1e-9)
    H_fd = jacobian(lambda x: quat_mul(q_hat, quat_from_vector(x[:3])), np.zeros(6))
    np.testing.assert_allclose(attitude_measurement_jacobian(q_hat), H_fd, atol=1e-9)


@pytest.mark.parametrize("norm", [0.5, 2.0])
def test_reset_is_unit(norm):
    dx = np.array([1.0, -2.0, 0.5])
    dx *= norm / np.linalg.norm(dx)
    assert abs(np.linalg.norm(reset_quaternion(dx)) - 1.0) < 1e-15


def test_consistent_on_a_simulated_tumbling_body():
    rng = np.random.default_rng(5)
    dt, q_w, q_b, r = 0.01, 1e-6, 1e-8, 1e-6
    Q, R = np.diag([q_w] * 3 + [q_b] * 3), r * np.eye(4)
    q, b = np.array([1.0, 0.0, 0.0, 0.0]), np.array([0.01, -0.02, 0.005])
    est = QMekfEstimate(
        np.array([0.999, 0.03, 0.0, 0.0]) / np.linalg.norm([0.999, 0.03, 0, 0]),
        np.zeros(3),
        1e-3 * np.eye(6),
    )
    inside, innovations, units = [], [], []
    for k in range(4000):
        t = k * dt
        omega = np.array([0.2 * np.sin(0.5 * t), 0.1, -0.15 * np.cos(0.3 * t)])
        q = quat_mul(q, quat_exp(0.5 * dt * omega))
        b = b + rng.normal(scale=np.sqrt(q_b * dt), size=3)
        omega_m = omega + b + rng.normal(scale=np.sqrt(q_w / dt), size=3)
        est = propagate(est, omega_m, dt, Q)
        if k % 10 == 9:
            est, nu, S = update_attitude(est, q + rng.normal(scale=np.sqrt(r), size=4), R)
            units.append(np.linalg.norm(est.q_hat) - 1.0)
            innovations.append(np.abs(nu) < 3 * np.sqrt(np.diag(S)))
        if t > 10.0:
            inside.append(
                np.abs(error_state(est.q_hat, est.b_hat, q, b)) < 3 * np.sqrt(np.diag(est.P))
            )
    assert np.abs(units).max() < 1e-15
    # >= 95% inside 3 sigma, as for the DQ-MEKF (our bar).
    assert np.all(np.mean(inside, axis=0)[:3] >= 0.95), np.mean(inside, axis=0)
    assert np.all(np.mean(innovations, axis=0) >= 0.95), np.mean(innovations, axis=0)
