"""The Q-MEKF (the real part of §4.3): Jacobians against finite differences, unit estimates,
and consistency on a simulated tumbling body."""

import numpy as np
import pytest
from consistency_bar import consistency, passes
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


def tumbling_body(tuning=1.0, q_tuning=1.0):
    """The filter on a simulated tumbling body with attitude measurements at 10 Hz; its Q, R
    and P_0 are the truth's times ``tuning``, its Q also times ``q_tuning``. Returns the
    normalised errors x / sigma after 10 s (N, 6), the normalised innovations (updates, 4) and
    the unit residuals after every update."""
    rng = np.random.default_rng(5)
    dt, q_w, q_b, r = 0.01, 1e-6, 1e-8, 1e-6
    Q, R = np.diag([q_w] * 3 + [q_b] * 3), r * np.eye(4)
    q, b = np.array([1.0, 0.0, 0.0, 0.0]), np.array([0.01, -0.02, 0.005])
    est = QMekfEstimate(
        np.array([0.999, 0.03, 0.0, 0.0]) / np.linalg.norm([0.999, 0.03, 0, 0]),
        np.zeros(3),
        tuning * 1e-3 * np.eye(6),
    )
    Q, R = tuning * q_tuning * Q, tuning * R
    nees, nis, units = [], [], []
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
            nis.append(nu / np.sqrt(np.diag(S)))
        if t > 10.0:
            nees.append(error_state(est.q_hat, est.b_hat, q, b) / np.sqrt(np.diag(est.P)))
    return np.array(nees), np.array(nis), np.array(units)


def test_consistent_on_a_simulated_tumbling_body():
    nees, nis, units = tumbling_body()
    assert np.abs(units).max() < 1e-15
    # Every error-state and innovation component inside 3 sigma at least as often as the
    # binomial lower limit for its effective sample count (consistency_bar). Measured: the
    # attitude >= 98.6% (bars 96.8-97.5%; 2999 samples, N_eff 28-48), the biases 100% (bars
    # 94-96%, N_eff 8-15), the innovations >= 99.25% (bar 98.95%; 400 updates, white).
    for name, z in (("NEES", nees), ("NIS", nis)):
        inside, bars, n_eff = consistency(z)
        assert np.all(inside >= bars), (name, inside, bars, n_eff)


@pytest.mark.parametrize(
    "tuning, q_tuning, detected_by",
    [
        # Q, R and P_0 all 2.25x too small: the same gains and estimates, sigma 1.5x too small.
        # Measured: attitude 98.1, 96.3, 94.2% against bars 97.1, 96.8, 97.5%; innovations
        # 93-98% against 98.95%.
        (1.0 / 2.25, 1.0, ("NEES", "NIS")),
        # Q alone 10x too small: NEES 67-88% against bars 94-97%. The innovations (S dominated
        # by R) pass; only the error state shows it.
        (1.0, 0.1, ("NEES",)),
    ],
    ids=["sigma_1.5x_too_small", "Q_10x_too_small"],
)
def test_overconfident_filter_fails_the_bar(tuning, q_tuning, detected_by):
    nees, nis, _ = tumbling_body(tuning, q_tuning)
    for name, z in (("NEES", nees), ("NIS", nis)):
        if name in detected_by:
            assert not np.all(passes(z)), (name, consistency(z))
