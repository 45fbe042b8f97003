"""The DQ-MEKF of seed §4.3-§4.4: Jacobians against finite differences of the nonlinear models,
unit estimates after every update, and consistency (NEES/NIS) on simulated data."""

import functools

import numpy as np
import pytest
from consistency_bar import consistency, passes
from finite_differences import jacobian

from dqdrake.algebra import (
    dq_conj,
    dq_exp,
    dq_from_pose,
    dq_from_vector_parts,
    dq_mul,
    dq_translation_in_parent,
    dq_unit_residual,
    six_to_dq,
)
from dqdrake.estimation import (
    DqMekfEstimate,
    error_state,
    initial_covariance,
    pose_measurement_jacobian,
    pose_position_measurement_jacobian,
    process_jacobians,
    propagate,
    reset_dual_quaternion,
    update_pose_position,
)

VECTOR = [1, 2, 3, 5, 6, 7]


def random_pose(rng):
    q = rng.normal(size=4)
    return dq_from_pose(q / np.linalg.norm(q), r_I=rng.uniform(-3.0, 3.0, 3))


def error_rate(x12, w_hat, b_hat, eta):
    """vec(d/dt dq) and db/dt from the exact kinematics: q' = 1/2 q w, q_hat' = 1/2 q_hat w_hat,
    w = w_m - b - eta and w_hat = w_m - b_hat, so dq' = -1/2 w_hat dq + 1/2 dq w (Eq. 120)."""
    dq = dq_from_vector_parts(x12[:6])
    b = b_hat + x12[6:]
    w = w_hat + b_hat - b - eta
    rate = -0.5 * dq_mul(six_to_dq(w_hat), dq) + 0.5 * dq_mul(dq, six_to_dq(w))
    return np.concatenate((rate[VECTOR], np.zeros(6)))


@pytest.mark.parametrize("seed", range(5))
def test_F_and_G_are_the_jacobians_of_the_error_dynamics(seed):
    rng = np.random.default_rng(seed)
    w_hat, b_hat = rng.normal(size=6), rng.normal(size=6)
    F, G = process_jacobians(w_hat)
    x0 = np.concatenate((np.zeros(6), np.zeros(6)))
    F_fd = jacobian(lambda x: error_rate(x, w_hat, b_hat, np.zeros(6)), x0)
    G_fd = jacobian(lambda e: error_rate(x0, w_hat, b_hat, e[:6]), np.zeros(12))
    # Central differences of a quadratic-at-most model: truncation ~0, round-off ~1e-10.
    np.testing.assert_allclose(F, F_fd, atol=1e-6 * np.abs(F).max())
    np.testing.assert_allclose(G[:, :6], G_fd[:, :6], atol=1e-9)
    assert np.all(G[6:, 6:] == np.eye(6))  # b' = eta_b (Eq. 105)


@pytest.mark.parametrize("seed", range(5))
def test_H_is_the_jacobian_of_the_pose_measurement(seed):
    q_hat = random_pose(np.random.default_rng(seed))
    h = lambda x: dq_mul(q_hat, dq_from_vector_parts(x[:6]))  # noqa: E731, Eq. (130)
    H_fd = jacobian(h, np.zeros(12))
    np.testing.assert_allclose(pose_measurement_jacobian(q_hat), H_fd, atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_H7_is_the_jacobian_of_the_attitude_and_position_measurement(seed):
    q_hat = random_pose(np.random.default_rng(seed))

    def h(x):  # Eq. (137)
        q = dq_mul(q_hat, dq_from_vector_parts(x[:6]))
        return np.concatenate((q[:4], dq_translation_in_parent(q)))

    H_fd = jacobian(h, np.zeros(12))
    np.testing.assert_allclose(pose_position_measurement_jacobian(q_hat), H_fd, atol=1e-8)


@pytest.mark.parametrize("scale", [0.1, 0.9, 1.5, 10.0])
def test_reset_is_a_unit_dual_quaternion_on_both_branches(scale):
    rng = np.random.default_rng(3)
    dx = rng.normal(size=6)
    dx[:3] *= scale / np.linalg.norm(dx[:3])
    r, d = dq_unit_residual(reset_dual_quaternion(dx))
    assert abs(r) < 1e-15 and abs(d) < 1e-14
    if scale <= 1.0:  # Eq. (135) keeps the vector parts
        np.testing.assert_allclose(reset_dual_quaternion(dx)[VECTOR], dx, atol=1e-15)


def test_initial_covariance_is_the_covariance_of_the_error_quaternion():
    # dq = q_hat* q is linear in q ([q_hat*]^L q), so Eq. (128) is exact: the sample
    # covariance of vec(dq) over samples of q with covariance P16~ matches it.
    rng = np.random.default_rng(4)
    q_hat = random_pose(rng)
    sigma = np.array([0.01, 0.02, 0.01, 0.03, 0.1, 0.2, 0.1, 0.3])
    P16 = np.diag(np.concatenate((sigma**2, np.full(8, 1e-6))))
    q = q_hat + rng.normal(size=(200000, 8)) * sigma
    dq = np.array([dq_mul(dq_conj(q_hat), qk) for qk in q[:20000]])
    P12 = initial_covariance(q_hat, P16)
    np.testing.assert_allclose(np.cov(dq[:, VECTOR].T), P12[:6, :6], atol=0.05 * P12.max())
    np.testing.assert_allclose(P12[6:, 6:], 1e-6 * np.eye(6))


class Truth:
    """A rigid body with a smooth dual velocity, integrated exactly per step (exp map)."""

    def __init__(self, rng, dt):
        self.q = dq_from_pose([1.0, 0.0, 0.0, 0.0], r_I=[0.5, -1.0, 1.4])
        self.b = rng.normal(scale=0.01, size=6)
        self.dt = dt
        self.t = 0.0

    def w(self, t):
        return np.array(
            [0.1 * np.sin(0.3 * t), 0.05 * np.cos(0.2 * t), 0.08, 0.1, 0.05 * np.sin(0.1 * t), 0.0]
        )

    def step(self, rng, q_b):
        w = self.w(self.t + 0.5 * self.dt)
        self.q = dq_mul(self.q, dq_exp(0.5 * self.dt * w))  # q(t + dt), w held
        self.b = self.b + rng.normal(scale=np.sqrt(q_b * self.dt), size=6)
        self.t += self.dt
        return w


@functools.cache
def run_filter(duration, pose_every, seed=7, tuning=1.0, q_tuning=1.0):
    """Table 5-like tuning (§4.6 Case 1) with a dual-velocity measurement, on simulated data;
    the filter's Q, R and P_0 are the truth's times ``tuning``, its Q also times ``q_tuning``.
    Returns the normalised errors x / sigma after 20 s (N, 12), the normalised innovations
    after 20 s (updates, 7), and the unit residuals after every update."""
    rng = np.random.default_rng(seed)
    dt = 0.01
    truth = Truth(rng, dt)
    q_w, q_b = 1e-6, 1e-4
    Q = tuning * q_tuning * np.diag([q_w] * 6 + [q_b] * 6)
    R = tuning * np.diag([1e-6] * 4 + [2.5e-6] * 3)
    q0 = truth.q[:4] + np.array([0.0, 0.01, -0.01, 0.02])
    q_hat = dq_from_pose(q0 / np.linalg.norm(q0), r_I=[0.45, -0.95, 1.35])
    P16 = np.diag([0.0069] * 4 + [0.69] * 4 + [0, 1e-4, 1e-4, 1e-4, 0, 1e-4, 1e-4, 1e-4])
    est = DqMekfEstimate(q_hat, np.zeros(6), tuning * initial_covariance(q_hat, P16))
    nees, nis, units = [], [], []
    for k in range(int(duration / dt)):
        w = truth.step(rng, q_b)
        w_m = w + truth.b + rng.normal(scale=np.sqrt(q_w / dt), size=6)
        est = propagate(est, w_m, dt, Q)
        if k % pose_every == pose_every - 1:
            q_m = truth.q[:4] + rng.normal(scale=1e-3, size=4)
            r_m = dq_translation_in_parent(truth.q) + rng.normal(scale=np.sqrt(2.5e-6), size=3)
            est, innovation = update_pose_position(est, q_m, r_m, R)
            units.append(dq_unit_residual(est.q_hat))
            if truth.t > 20.0:
                nis.append(innovation.nu / np.sqrt(np.diag(innovation.S)))
        if truth.t > 20.0:
            e = error_state(est.q_hat, est.b_hat, truth.q, truth.b)
            nees.append(e / np.sqrt(np.diag(est.P)))
    return np.array(nees), np.array(nis), np.array(units)


def test_estimates_are_unit_after_every_update():
    _, _, units = run_filter(10.0, 10)
    assert np.abs(units).max() < 1e-15


def test_filter_is_consistent_on_simulated_data():
    # Seed §4.6 Case 1 (the seed measured 96.7% and 98.8% inside 3 sigma on real data): every
    # error-state and innovation component inside 3 sigma after 20 s at least as often as the
    # binomial lower limit for its effective sample count (consistency_bar). Measured: NEES
    # >= 99.5% (bars 98.1-98.6%; 4001 samples, N_eff 95-189), NIS >= 99.25% (bars 98.9%; 401
    # updates, white).
    nees, nis, _ = run_filter(60.0, 10)
    for name, z in (("NEES", nees), ("NIS", nis)):
        inside, bars, n_eff = consistency(z)
        assert np.all(inside >= bars), (name, inside, bars, n_eff)


@pytest.mark.parametrize(
    "tuning, q_tuning",
    [
        # Q, R and P_0 all 2.25x too small: the gains, hence the estimates, are those of the
        # consistent filter and every sigma is 1.5x too small. Measured: NEES 92.7-98.7% (11 of
        # 12 components below their bars of 98.1-98.6%), NIS 93.5-96.0% (bars 98.9%).
        (1.0 / 2.25, 1.0),
        # Q alone 10x too small: NEES 66-94% (all below their bars of 97.5-98.5%), NIS
        # 97.3-100% (4 of 7 below their bars of 97.9-98.6%).
        (1.0, 0.1),
    ],
    ids=["sigma_1.5x_too_small", "Q_10x_too_small"],
)
def test_overconfident_filter_fails_the_bar(tuning, q_tuning):
    nees, nis, _ = run_filter(60.0, 10, tuning=tuning, q_tuning=q_tuning)
    assert not np.all(passes(nees)), consistency(nees)
    assert not np.all(passes(nis)), consistency(nis)
    if tuning != 1.0:
        consistent, _, _ = run_filter(60.0, 10)
        np.testing.assert_allclose(nees, 1.5 * consistent, rtol=1e-6)


def test_velocity_free_filter_estimates_the_dual_velocity_from_poses():
    # §4.4: no velocity measurement (w_m = 0, Q_omega = 0); the dual bias absorbs -w, so
    # w_hat = -b_hat, with Q_b the assumed rate of change of w (Table 5: 1e-4). Pose + position
    # at 10 Hz (Eq. 137). Measured after 20 s: RMS 0.17-0.46 deg/s and 2.7-2.9 mm/s.
    rng = np.random.default_rng(11)
    dt = 0.01
    truth = Truth(rng, dt)
    Q = np.diag([0.0] * 6 + [1e-4] * 6)
    R = np.diag([1e-6] * 4 + [2.5e-6] * 3)
    P16 = np.diag([0.0069] * 4 + [0.69] * 4 + [0, 1e-2, 1e-2, 1e-2, 0, 1e-2, 1e-2, 1e-2])
    est = DqMekfEstimate(truth.q, np.zeros(6), initial_covariance(truth.q, P16))
    errors = []
    for k in range(6000):
        w = truth.step(rng, 0.0)
        est = propagate(est, np.zeros(6), dt, Q)
        if k % 10 == 9:
            q_m = truth.q[:4] + rng.normal(scale=1e-3, size=4)
            r_m = dq_translation_in_parent(truth.q) + rng.normal(scale=np.sqrt(2.5e-6), size=3)
            est, _ = update_pose_position(est, q_m, r_m, R)
        if truth.t > 20.0:
            errors.append(-est.b_hat - w)
    rms = np.sqrt(np.mean(np.square(errors), axis=0))
    # The truth's dual velocity is 0.05-0.13 in each component; the estimate tracks it to a
    # few percent of that.
    assert np.all(rms[:3] < np.radians(1.0)) and np.all(rms[3:] < 0.01), rms
