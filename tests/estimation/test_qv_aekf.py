"""The QV-AEKF of Appendix A: Jacobians against finite differences of the exact error
dynamics and measurement model, and a consistent run on simulated data."""

import numpy as np
import pytest
from finite_differences import jacobian

from dqdrake.algebra import (
    dq_exp,
    dq_from_pose,
    dq_mul,
    dq_translation_in_body,
    dq_translation_in_parent,
    quat_mul,
    quat_to_rotation,
)
from dqdrake.estimation.qv_aekf import (
    QvAekfEstimate,
    measurement_jacobian,
    process_jacobians,
    propagate,
    update,
)


def quat_from_vector(v):
    return np.array([np.sqrt(1.0 - v @ v), *v])


def error_rate(x, w_hat, r_hat, b_hat, eta):
    """d/dt [vec(dq), r - r_hat, b - b_hat] from q' = 1/2 q omega and r' = v - omega x r with
    the true w = w_hat + b_hat - b - eta in body axes (Eq. 245)."""
    dq, r, b = quat_from_vector(x[:3]), r_hat + x[3:6], b_hat + x[6:]
    w = w_hat + b_hat - b - eta
    dq_rate = -0.5 * quat_mul([0.0, *w_hat[:3]], dq) + 0.5 * quat_mul(dq, [0.0, *w[:3]])
    dr = (w[3:] - np.cross(w[:3], r)) - (w_hat[3:] - np.cross(w_hat[:3], r_hat))
    return np.concatenate((dq_rate[1:], dr, np.zeros(6)))


@pytest.mark.parametrize("seed", range(5))
def test_F_G_H_match_finite_differences(seed):
    rng = np.random.default_rng(seed)
    w_hat, r_hat, b_hat = rng.normal(size=6), rng.normal(size=3), rng.normal(size=6)
    q_hat = rng.normal(size=4)
    q_hat /= np.linalg.norm(q_hat)
    F, G = process_jacobians(w_hat, r_hat)
    zero = np.zeros(12)
    np.testing.assert_allclose(
        F, jacobian(lambda x: error_rate(x, w_hat, r_hat, b_hat, np.zeros(6)), zero), atol=1e-8
    )
    G_fd = jacobian(lambda e: error_rate(zero, w_hat, r_hat, b_hat, e[:6]), zero)
    np.testing.assert_allclose(G[:, :6], G_fd[:, :6], atol=1e-8)

    def h(x):  # Eq. (254)
        q = quat_mul(q_hat, quat_from_vector(x[:3]))
        return np.concatenate((q, quat_to_rotation(q) @ (r_hat + x[3:6])))

    np.testing.assert_allclose(measurement_jacobian(q_hat, r_hat), jacobian(h, zero), atol=1e-8)


def test_consistent_on_simulated_data():
    rng = np.random.default_rng(8)
    dt, q_w, q_b = 0.01, 1e-6, 1e-4
    Q = np.diag([q_w] * 6 + [q_b] * 6)
    R = np.diag([1e-6] * 4 + [2.5e-6] * 3)
    truth = dq_from_pose([1.0, 0.0, 0.0, 0.0], r_I=[0.5, -1.0, 1.4])
    b = rng.normal(scale=0.01, size=6)
    est = QvAekfEstimate(
        truth[:4],
        dq_translation_in_body(truth) + 0.05,
        np.zeros(6),
        np.diag([1e-4] * 3 + [1e-2] * 3 + [1e-4] * 6),
    )
    inside, innovations = [], []
    for k in range(6000):
        t = k * dt
        w = np.array([0.1 * np.sin(0.3 * t), 0.05, 0.08, 0.1, 0.05 * np.sin(0.1 * t), 0.0])
        truth = dq_mul(truth, dq_exp(0.5 * dt * w))
        b = b + rng.normal(scale=np.sqrt(q_b * dt), size=6)
        est = propagate(est, w + b + rng.normal(scale=np.sqrt(q_w / dt), size=6), dt, Q)
        if k % 10 == 9:
            q_m = truth[:4] + rng.normal(scale=1e-3, size=4)
            r_m = dq_translation_in_parent(truth) + rng.normal(scale=np.sqrt(2.5e-6), size=3)
            est, nu, S = update(est, q_m, r_m, R)
            innovations.append(np.abs(nu) < 3 * np.sqrt(np.diag(S)))
            assert abs(np.linalg.norm(est.q_hat) - 1.0) < 1e-15
        if t > 20.0:
            dq = quat_mul(est.q_hat * [1, -1, -1, -1], truth[:4])
            e = np.concatenate((dq[1:] * np.sign(dq[0]), dq_translation_in_body(truth) - est.r_hat))
            inside.append(np.abs(e) < 3 * np.sqrt(np.diag(est.P)[:6]))
    assert np.all(np.mean(inside, axis=0) >= 0.95), np.mean(inside, axis=0)
    assert np.all(np.mean(innovations, axis=0) >= 0.95), np.mean(innovations, axis=0)
