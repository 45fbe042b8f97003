"""The dual quaternion multiplicative extended Kalman filter (DQ-MEKF) of seed §4.3, and its
velocity-free form of §4.4, as plain functions on numpy arrays.

Continuous-discrete (§4.1): the estimate and covariance are propagated between measurements
(Eqs. 89, 92) and updated whenever a pose measurement arrives (Eqs. 95-101, Joseph form).

State: the pose estimate q_hat = q_BI (8, unit), the dual bias estimate b_hat = [b_omega, b_v]
(6) and the covariance P (12x12) of the error state x12 = [vec(dq), b] (Eq. 123), with
dq = q_hat* q (Eq. 114). The measured dual velocity is w_m = w^B_B/I + b + eta (Eq. 103).
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from dqdrake.algebra import (
    dq_conj,
    dq_cross_matrix,
    dq_exp,
    dq_left_matrix,
    dq_left_matrix_8x6,
    dq_mul,
    dq_normalize,
    dq_to_six,
    dq_translation_in_parent,
    quat_left_matrix,
    quat_to_rotation,
    six_to_dq,
)
from dqdrake.estimation.kalman import covariance_step, kalman_update
from dqdrake.estimation.q_mekf import reset_quaternion

_SCALAR = [0, 4, 8, 12]


@dc.dataclass(frozen=True)
class DqMekfEstimate:
    """q_hat (8), b_hat (6) and P (12x12) at one instant."""

    q_hat: np.ndarray
    b_hat: np.ndarray
    P: np.ndarray


def process_jacobians(w_hat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """F_12x12 and G_12x12 of Eq. (124) at the estimated dual velocity w_hat (6)."""
    F = np.zeros((12, 12))
    F[:6, :6] = -dq_cross_matrix(six_to_dq(w_hat))
    F[:6, 6:] = -0.5 * np.eye(6)
    G = np.zeros((12, 12))
    G[:6, :6] = -0.5 * np.eye(6)
    G[6:, 6:] = np.eye(6)
    return F, G


def pose_measurement_jacobian(q_hat: np.ndarray) -> np.ndarray:
    """H_8x12 = [[q_hat]^L_8x6, 0] of Eq. (131)."""
    return np.hstack((dq_left_matrix_8x6(q_hat), np.zeros((8, 6))))


def reset_dual_quaternion(dx: np.ndarray) -> np.ndarray:
    """The unit dual quaternion with vector parts dx (6): Eq. (135), or Eq. (136) when
    |dx_r| > 1 (the scalar part of Eq. 135 would be complex)."""
    q_r, d = reset_quaternion(dx[:3]), dx[3:]
    # The dual scalar part enforces q_r . q_d = 0 (Eq. 46) for the dual vector part d.
    return np.array([*q_r, -float(q_r[1:] @ d) / q_r[0], *d])


def initial_covariance(q_hat: np.ndarray, P16_tilde: np.ndarray) -> np.ndarray:
    """P_12x12(t0) from the covariance of [q, b] (16x16): P16 = S P16~ S^T with
    S = blkdiag([q_hat*]^L, I8) (Eqs. 128-129), without the four scalar rows and columns."""
    if np.shape(P16_tilde) != (16, 16):
        raise ValueError(f"P16_tilde must be 16x16, got shape {np.shape(P16_tilde)}")
    S = np.zeros((16, 16))
    S[:8, :8] = dq_left_matrix(dq_conj(q_hat))
    S[8:, 8:] = np.eye(8)
    P16 = S @ P16_tilde @ S.T
    keep = [k for k in range(16) if k not in _SCALAR]
    return P16[np.ix_(keep, keep)]


def propagate(
    estimate: DqMekfEstimate,
    w_m: np.ndarray,
    dt: float,
    Q: np.ndarray,
    substeps: int = 1,
) -> DqMekfEstimate:
    """Time update over dt (Eqs. 115-117, 92), w_m held.

    w_hat = w_m - b_hat (Eq. 116) and b_hat is constant (Eq. 117), so Eq. (115) has the exact
    solution q_hat(t + dt) = q_hat(t) exp(dt/2 w_hat), renormalised by Eq. (125); P takes
    ``substeps`` RK4 steps. For §4.4 (no velocity measurement) pass w_m = 0 and Q with a zero
    Q_omega block: the estimated dual velocity is then -b_hat.
    """
    q, b, P = estimate.q_hat, estimate.b_hat, estimate.P
    w_hat = w_m - b
    F, G = process_jacobians(w_hat)
    GQG = G @ Q @ G.T
    h = dt / substeps
    for _ in range(substeps):
        P = covariance_step(P, F, GQG, h)
    q = dq_normalize(dq_mul(q, dq_exp(0.5 * dt * w_hat)))
    return DqMekfEstimate(q, b, P)


@dc.dataclass(frozen=True)
class Innovation:
    """nu = z - z_hat (8) and its covariance S = H P H^T + R (Eq. 102)."""

    nu: np.ndarray
    S: np.ndarray


def aligned(z_q: np.ndarray, q_hat: np.ndarray) -> np.ndarray:
    """A measured (dual) quaternion in the sign closest to q_hat: q and -q are the same pose."""
    z_q = np.asarray(z_q, dtype=float)
    return -z_q if z_q[:4] @ q_hat[:4] < 0.0 else z_q


def apply_update(estimate, nu: np.ndarray, H: np.ndarray, R: np.ndarray):
    """The Kalman update for innovation nu (Eqs. 96-101, Joseph form), then the multiplicative
    reset of q_hat (Eqs. 133-136) and the additive update of the biases, for any estimate
    with fields q_hat (8), b_hat and P whose error state starts with vec(dq) (6)."""
    q = estimate.q_hat
    dx, P_plus, S = kalman_update(estimate.P, H, R, nu)  # dx of Eq. (132)
    q_plus = dq_normalize(dq_mul(q, reset_dual_quaternion(dx[:6])))  # Eq. (133)
    return (
        dc.replace(estimate, q_hat=q_plus, b_hat=estimate.b_hat + dx[6:], P=P_plus),
        Innovation(nu, S),
    )


def update_pose(
    estimate: DqMekfEstimate, q_m: np.ndarray, R: np.ndarray
) -> tuple[DqMekfEstimate, Innovation]:
    """Measurement update with a measured pose q_m (8) of covariance R (8x8), Eqs. (130)-(136)
    and the Joseph form (101).

    q_m and -q_m are the same pose: the measurement is taken in the sign closest to q_hat.
    """
    q = estimate.q_hat
    # z_hat = q_hat dq with dq = 1.
    return apply_update(estimate, aligned(q_m, q) - q, pose_measurement_jacobian(q), R)


def pose_position_measurement_jacobian(q_hat: np.ndarray) -> np.ndarray:
    """H_7x12 of Eq. (138) for z7 = [q_r (4), r^I_B/I (3)] (Eq. 137)."""
    H = np.zeros((7, 12))
    H[:4, :3] = quat_left_matrix(q_hat[:4])[:, 1:]
    H[4:, 3:6] = 2.0 * quat_to_rotation(q_hat[:4])
    return H


def update_pose_position(
    estimate: DqMekfEstimate, q_m: np.ndarray, r_m_I: np.ndarray, R: np.ndarray
) -> tuple[DqMekfEstimate, Innovation]:
    """Measurement update with a measured attitude q_m (4) and position r^I_B/I (3) of
    covariance R (7x7), Eqs. (137)-(138); q_m is taken in the sign closest to q_hat."""
    q = estimate.q_hat
    z = np.concatenate((aligned(q_m, q), r_m_I))
    z_hat = np.concatenate((q[:4], dq_translation_in_parent(q)))
    return apply_update(estimate, z - z_hat, pose_position_measurement_jacobian(q), R)


def pose_error(q_hat: np.ndarray, q: np.ndarray) -> np.ndarray:
    """vec(q_hat* q) (6), q taken in the hemisphere of q_hat."""
    dq = dq_mul(dq_conj(q_hat), q)
    return dq_to_six(dq if dq[0] >= 0.0 else -dq)


def error_state(q_hat: np.ndarray, b_hat: np.ndarray, q: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x - x_hat = [vec(q_hat* q), b - b_hat] (Eq. 126; x12, or x15 of §4.5), q in the
    hemisphere of q_hat."""
    return np.concatenate((pose_error(q_hat, q), b - b_hat))
