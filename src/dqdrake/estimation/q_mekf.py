"""The quaternion MEKF (Q-MEKF): the attitude-only (real) part of the DQ-MEKF of seed §4.3,
used with a camera in §6.7.2.

State: q_hat = q_BI (4, unit), the gyro bias estimate b_hat (3) and the covariance P (6x6) of
[vec(dq), b], dq = q_hat* q. The measured angular velocity is omega_m = omega + b + eta.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

from dqdrake.algebra import quat_conj, quat_left_matrix_4x3, quat_mul, skew
from dqdrake.estimation.kalman import covariance_step, kalman_update


@dc.dataclass(frozen=True)
class QMekfEstimate:
    """q_hat (4), b_hat (3) and P (6x6) at one instant."""

    q_hat: np.ndarray
    b_hat: np.ndarray
    P: np.ndarray


def process_jacobians(omega_hat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """F_6x6 and G_6x6: the real parts of Eq. (124)."""
    F = np.zeros((6, 6))
    F[:3, :3] = -skew(omega_hat)
    F[:3, 3:] = -0.5 * np.eye(3)
    G = np.zeros((6, 6))
    G[:3, :3] = -0.5 * np.eye(3)
    G[3:, 3:] = np.eye(3)
    return F, G


def attitude_measurement_jacobian(q_hat: np.ndarray) -> np.ndarray:
    """H_4x6 = [[q_hat]^L_4x3, 0] for z = q_m = q_hat dq + v (the real part of Eq. 131)."""
    return np.hstack((quat_left_matrix_4x3(q_hat), np.zeros((4, 3))))


def reset_quaternion(dx: np.ndarray) -> np.ndarray:
    """The unit quaternion with vector part dx (3): the real part of Eq. (135), or of (136)
    when |dx| > 1."""
    s2 = float(dx @ dx)
    if s2 <= 1.0:
        return np.array([math.sqrt(1.0 - s2), *dx])
    return np.array([1.0, *dx]) / math.sqrt(1.0 + s2)


def _rate(q: np.ndarray, omega: np.ndarray) -> np.ndarray:
    return 0.5 * quat_mul(q, np.array([0.0, *omega]))  # Eq. (10)


def propagate(
    estimate: QMekfEstimate, omega_m: np.ndarray, dt: float, Q: np.ndarray, substeps: int = 1
) -> QMekfEstimate:
    """Time update over dt with RK4 sub-steps (omega_hat = omega_m - b_hat held), the
    quaternion renormalised after each; P by Eq. (92)."""
    q, b, P = estimate.q_hat, estimate.b_hat, estimate.P
    omega = omega_m - b
    F, G = process_jacobians(omega)
    GQG = G @ Q @ G.T
    h = dt / substeps
    for _ in range(substeps):
        k1 = _rate(q, omega)
        k2 = _rate(q + 0.5 * h * k1, omega)
        k3 = _rate(q + 0.5 * h * k2, omega)
        k4 = _rate(q + h * k3, omega)
        q = q + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        q = q / np.linalg.norm(q)
        P = covariance_step(P, F, GQG, h)
    return QMekfEstimate(q, b, P)


def update_attitude(
    estimate: QMekfEstimate, q_m: np.ndarray, R: np.ndarray
) -> tuple[QMekfEstimate, np.ndarray, np.ndarray]:
    """Update with a measured attitude q_m (4, taken in q_hat's hemisphere) of covariance R
    (4x4): returns the estimate, the innovation nu (4) and its covariance S (4x4)."""
    q, b, P = estimate.q_hat, estimate.b_hat, estimate.P
    z = np.asarray(q_m, dtype=float)
    if z @ q < 0.0:
        z = -z
    nu = z - q
    dx, P_plus, S = kalman_update(P, attitude_measurement_jacobian(q), R, nu)
    q_plus = quat_mul(q, reset_quaternion(dx[:3]))
    return QMekfEstimate(q_plus / np.linalg.norm(q_plus), b + dx[3:], P_plus), nu, S


def error_state(q_hat: np.ndarray, b_hat: np.ndarray, q: np.ndarray, b: np.ndarray) -> np.ndarray:
    """[vec(q_hat* q), b - b_hat], q in the hemisphere of q_hat."""
    dq = quat_mul(quat_conj(q_hat), q)
    if dq[0] < 0.0:
        dq = -dq
    return np.concatenate((dq[1:], b - b_hat))
