"""The quaternion-vector additive EKF (QV-AEKF) of seed Appendix A, for comparison with the
DQ-MEKF.

State: q_hat = q_BI (4, unit), r_hat = r^B_B/I (3, body axes), b_hat = [b_omega, b_v] (6) and
the covariance P (12x12) of [vec(dq), r^B, b_omega, b_v] (Eq. 250). The measured dual
velocity is [omega_m, v_m] = [omega, v] + b + eta. The attitude is reset multiplicatively, the
position and biases additively (Eq. 257).
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from dqdrake.algebra import cross3, quat_left_matrix_4x3, quat_mul, quat_to_rotation, skew
from dqdrake.estimation.kalman import covariance_step, kalman_update
from dqdrake.estimation.q_mekf import reset_quaternion


@dc.dataclass(frozen=True)
class QvAekfEstimate:
    """q_hat (4), r_hat (3, body axes), b_hat (6) and P (12x12) at one instant."""

    q_hat: np.ndarray
    r_hat: np.ndarray
    b_hat: np.ndarray
    P: np.ndarray


def process_jacobians(w_hat: np.ndarray, r_hat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """F_12x12 (Eq. 248) and G_12x12 (Eq. 249) at w_hat = [omega_hat, v_hat] and r_hat."""
    I3 = np.eye(3)
    F = np.zeros((12, 12))
    F[0:3, 0:3] = -skew(w_hat[:3])
    F[0:3, 6:9] = -0.5 * I3
    F[3:6, 3:6] = -skew(w_hat[:3])
    F[3:6, 6:9] = -skew(r_hat)
    F[3:6, 9:12] = -I3
    G = np.zeros((12, 12))
    G[0:3, 0:3] = -0.5 * I3
    G[3:6, 0:3] = -skew(r_hat)
    G[3:6, 3:6] = -I3
    G[6:12, 6:12] = np.eye(6)
    return F, G


def measurement_jacobian(q_hat: np.ndarray, r_hat: np.ndarray) -> np.ndarray:
    """H_7x12 of Eq. (255) for z7 = [q_m (4), r^I_m (3)] (Eq. 254)."""
    R_IB = quat_to_rotation(q_hat)
    H = np.zeros((7, 12))
    H[0:4, 0:3] = quat_left_matrix_4x3(q_hat)
    H[4:7, 0:3] = -2.0 * R_IB @ skew(r_hat)
    H[4:7, 3:6] = R_IB
    return H


def _rates(q: np.ndarray, r: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    omega, v = w[:3], w[3:]
    return 0.5 * quat_mul(q, np.array([0.0, *omega])), v - cross3(omega, r)  # Eq. (245)


def propagate(
    estimate: QvAekfEstimate, w_m: np.ndarray, dt: float, Q: np.ndarray, substeps: int = 1
) -> QvAekfEstimate:
    """Time update over dt (§A.1) with RK4 sub-steps, w_hat = w_m - b_hat held; the quaternion
    renormalised after each; P by Eq. (92) with Q of Eq. (251)."""
    q, r, b, P = estimate.q_hat, estimate.r_hat, estimate.b_hat, estimate.P
    w = w_m - b
    h = dt / substeps
    for _ in range(substeps):
        F, G = process_jacobians(w, r)
        k1 = _rates(q, r, w)
        k2 = _rates(q + 0.5 * h * k1[0], r + 0.5 * h * k1[1], w)
        k3 = _rates(q + 0.5 * h * k2[0], r + 0.5 * h * k2[1], w)
        k4 = _rates(q + h * k3[0], r + h * k3[1], w)
        q = q + h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        q = q / np.linalg.norm(q)
        r = r + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        P = covariance_step(P, F, G @ Q @ G.T, h)
    return QvAekfEstimate(q, r, b, P)


def update(
    estimate: QvAekfEstimate, q_m: np.ndarray, r_m_I: np.ndarray, R: np.ndarray
) -> tuple[QvAekfEstimate, np.ndarray, np.ndarray]:
    """Update with a measured attitude q_m (4, taken in q_hat's hemisphere) and position
    r^I_B/I (3), covariance R (7x7), Eqs. (254)-(258): (estimate, innovation, S)."""
    q, r, b, P = estimate.q_hat, estimate.r_hat, estimate.b_hat, estimate.P
    z_q = np.asarray(q_m, dtype=float)
    if z_q @ q < 0.0:
        z_q = -z_q
    nu = np.concatenate((z_q - q, r_m_I - quat_to_rotation(q) @ r))
    dx, P_plus, S = kalman_update(P, measurement_jacobian(q, r), R, nu)  # dx of Eq. (256)
    q_plus = quat_mul(q, reset_quaternion(dx[0:3]))
    estimate = QvAekfEstimate(q_plus / np.linalg.norm(q_plus), r + dx[3:6], b + dx[6:12], P_plus)
    return estimate, nu, S
