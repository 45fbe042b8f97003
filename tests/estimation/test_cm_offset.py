"""The centre-of-mass offset least squares: against an independent integration of Euler's
equation (scipy), the platform's MultibodyPlant with its IMU and gyros, the shift of the
normal equations, and the prior along an unobserved direction."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dqdrake.algebra import euler321_to_quat, quat_mul, quat_to_rotation, skew
from dqdrake.platform.balancing.cm_offset import (
    OffsetNormalEquations,
    estimate_offset,
    modulating_weights,
    window_terms,
)

M_S, G = 134.0, 9.8
INERTIA = np.array([[12.2, -0.09, -0.05], [-0.09, 13.0, -0.42], [-0.05, -0.42, 16.3]])


def free_motion(r, q_0, h_S, duration, dt=0.01):
    """Euler's equation of the stage about CR with the wheels held, integrated by scipy to
    1e-12: samples of q_SI and omega^S_S/I every dt."""

    def f(_, x):
        q, w = x[:4] / np.linalg.norm(x[:4]), x[4:]
        g_S = quat_to_rotation(q).T @ [0.0, 0.0, G]
        w_dot = np.linalg.solve(INERTIA, M_S * np.cross(r, g_S) - np.cross(w, INERTIA @ w + h_S))
        return np.concatenate((0.5 * quat_mul(q, np.concatenate(([0.0], w))), w_dot))

    t = np.arange(0.0, duration + dt / 2, dt)
    x = solve_ivp(f, (0, t[-1]), np.concatenate((q_0, np.zeros(3))), t_eval=t, rtol=1e-12,
                  atol=1e-14, method="DOP853").y.T  # fmt: skip
    return x[:, :4] / np.linalg.norm(x[:, :4], axis=1, keepdims=True), x[:, 4:]


def test_modulating_weights_vanish_at_the_ends_and_phi_dot_is_the_derivative():
    phi, phi_dot = modulating_weights(401, 0.01)
    assert phi[0] == 0.0 and abs(phi[-1]) < 1e-30
    numeric = np.gradient(phi, 0.01)
    assert np.max(np.abs(numeric[1:-1] - phi_dot[1:-1])) < 1e-3 * np.max(np.abs(phi_dot))


def test_recovers_the_offset_of_an_independently_integrated_free_motion():
    """Noise-free samples at 100 Hz from two tilts, with wheel momentum: the only error is the
    quadrature of the windows' integrals (a few nm)."""
    r = np.array([30e-6, -20e-6, 15e-6])
    h_S = np.array([0.3, -0.2, 0.5])
    records = [free_motion(r, euler321_to_quat(0.0, *tilt), h_S, 8.0)
               for tilt in ((0.0, np.radians(8.0)), (np.radians(8.0), 0.0))]  # fmt: skip
    q = np.concatenate([a for a, _ in records])
    w = np.concatenate([b for _, b in records])
    n = len(records[0][0])
    e = estimate_offset(q, w, np.tile(h_S, (len(q), 1)), INERTIA, M_S, G, 0.01, 200,
                        segments=[(0, n), (n, 2 * n)])  # fmt: skip
    assert np.max(np.abs(e.r_hat - r)) < 5e-9


def test_the_equations_are_those_of_the_truth():
    """One window's A r equals its y for the truth's own samples (the stage's Euler equation
    integrated by parts), within the 100 Hz rectangle rule's error (2e-5 of y here)."""
    r = np.array([-10e-6, 25e-6, 5e-6])
    q, w = free_motion(r, euler321_to_quat(0.0, 0.1, -0.05), np.zeros(3), 4.0)
    phi, phi_dot = modulating_weights(len(q), 0.01)
    A, y = np.zeros((3, 3)), np.zeros(3)
    for k in range(len(q)):
        dA, dy = window_terms(phi[k], phi_dot[k], q[k], w[k], np.zeros(3), INERTIA, M_S, G)
        A, y = A + dA * 0.01, y + dy * 0.01
    assert np.linalg.norm(A @ r - y) < 1e-4 * np.linalg.norm(y)


def test_a_mutant_weight_derivative_breaks_the_estimate():
    """The integration by parts needs phi' with its sign: with -phi' the estimate is wrong."""
    r = np.array([30e-6, -20e-6, 15e-6])
    q, w = free_motion(r, euler321_to_quat(0.0, 0.1, 0.1), np.zeros(3), 8.0)
    phi, phi_dot = modulating_weights(200, 0.01)
    normal = OffsetNormalEquations()
    for a in range(0, len(q) - 200 + 1, 200):
        A, y = np.zeros((3, 3)), np.zeros(3)
        for k in range(200):
            dA, dy = window_terms(phi[k], -phi_dot[k], q[a + k], w[a + k], np.zeros(3),
                                  INERTIA, M_S, G)  # fmt: skip
            A, y = A + dA * 0.01, y + dy * 0.01
        normal.add(A, y)
    assert np.max(np.abs(normal.solve(prior_sigma=1e-4).r_hat - r)) > 5e-6


def _random_windows(rng, r, k=12, noise=1e-4):
    normal = OffsetNormalEquations()
    for _ in range(k):
        A = -M_S * skew(rng.normal(size=3) * [0.5, 0.5, 0.0] + [0.0, 0.0, G])
        normal.add(A, A @ r + noise * rng.normal(size=3))
    return normal


def test_shift_gives_the_equations_of_the_moved_offset():
    rng = np.random.default_rng(3)
    r, delta = np.array([5e-6, -3e-6, 2e-6]), np.array([-4e-6, 1e-6, 3e-6])
    shifted = _random_windows(np.random.default_rng(3), r)
    shifted.shift(delta)
    normal = OffsetNormalEquations()
    for _ in range(12):
        A = -M_S * skew(rng.normal(size=3) * [0.5, 0.5, 0.0] + [0.0, 0.0, G])
        normal.add(A, A @ (r + delta) + 1e-4 * rng.normal(size=3))
    np.testing.assert_allclose(shifted.pack(), normal.pack(), rtol=1e-9, atol=1e-18)


def test_three_sigma_covers_the_error_in_most_trials():
    """The residuals' variance makes a covariance whose 3 sigma holds the error on each axis
    in (close to) 99.7% of trials: at least 97% of 300 x 3 here."""
    rng = np.random.default_rng(7)
    r = np.array([5e-6, -3e-6, 2e-6])
    inside = [np.abs(e.r_hat - r) <= e.three_sigma
              for e in (_random_windows(rng, r).solve() for _ in range(300))]  # fmt: skip
    assert np.mean(inside) >= 0.97


def test_a_constant_gravity_direction_leaves_the_offset_along_it_to_the_prior():
    g_S = np.array([0.0, np.sin(0.1), np.cos(0.1)]) * G
    normal = OffsetNormalEquations()
    rng = np.random.default_rng(1)
    r = np.array([3e-6, 2e-6, 1e-6])
    for _ in range(6):
        A = -M_S * skew(g_S)
        normal.add(A, A @ r + 1e-5 * rng.normal(size=3))
    with pytest.raises(ValueError, match="not observable"):
        normal.solve()
    mean = np.array([1e-6, 1e-6, 1e-6])
    e = normal.solve(prior_mean=mean, prior_sigma=1e-4)
    along = g_S / G
    assert abs((e.r_hat - mean) @ along) < 1e-12
    across = e.r_hat - (e.r_hat @ along) * along
    np.testing.assert_allclose(across, r - (r @ along) * along, atol=5e-8)


def test_the_stated_sigma_matches_the_error_under_gyro_noise():
    """The estimator's sigma, made from the windows' residuals, against the spread of its
    error when white noise of the rate gyros' size (0.05 deg/s per 100 Hz sample) passes
    through the regression (-phi' I omega and phi omega x (I omega + h), not the i.i.d.
    isotropic y noise the model assumes): over 200 noise draws on four 12 s releases, the RMS
    of the error over sigma per axis. Measured 0.89-0.98 (the band [0.75, 1.15] is fitted to
    it: a characterisation bound); a "3 sigma" that were 2.5 sigma gives 1.07-1.18 and fails,
    1.5 sigma 1.8-2.0, 4.5 sigma 0.59-0.66."""
    r = np.array([3e-6, -2e-6, 1.5e-6])
    h_S = np.array([0.3, -0.2, 0.5])
    tilts = ((0.0, 0.17), (0.17, 0.0), (0.0, -0.17), (-0.17, 0.0))
    dt, window = 0.01, 400
    phi, phi_dot = modulating_weights(window, dt)
    releases = []
    for tilt in tilts:
        q, w = free_motion(r, euler321_to_quat(0.0, *tilt), h_S, 12.0)
        for a in range(0, len(q) - window + 1, window):
            q_w, w_w = q[a : a + window], w[a : a + window]
            A = sum(window_terms(phi[k], 0.0, q_w[k], np.zeros(3), h_S, INERTIA, M_S, G)[0]
                    for k in range(window)) * dt  # fmt: skip
            releases.append((A, w_w))
    rng = np.random.default_rng(11)
    z = []
    for _ in range(200):
        normal = OffsetNormalEquations()
        for A, w_w in releases:
            w_m = w_w + np.radians(0.05) * rng.standard_normal(w_w.shape)
            I_w = w_m @ INERTIA.T
            y = (-phi_dot @ I_w + phi @ np.cross(w_m, I_w + h_S)) * dt
            normal.add(A, y)
        e = normal.solve()
        z.append((e.r_hat - r) / (e.three_sigma / 3.0))
    rms = np.sqrt(np.mean(np.square(z), axis=0))
    assert np.all((0.75 <= rms) & (rms <= 1.15)), rms
