"""The split quaternion-vector additive EKF (SQV-AEKF) of seed Appendix B: the QV-AEKF split
into an attitude filter (the Q-MEKF, §B.1) and a position filter (§B.2) that takes the attitude
estimate as known and ignores its uncertainty.

Position filter state: r_hat = r^B_B/I (3, body axes), b_v_hat (3) and P (6x6) (Eq. 274).
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

import dqdrake.estimation.q_mekf as q_mekf
from dqdrake.algebra import cross3, quat_to_rotation, skew
from dqdrake.estimation.kalman import covariance_step, kalman_update
from dqdrake.estimation.q_mekf import QMekfEstimate


@dc.dataclass(frozen=True)
class PositionEstimate:
    """r_hat (3, body axes), b_v_hat (3) and P (6x6)."""

    r_hat: np.ndarray
    b_hat: np.ndarray
    P: np.ndarray


@dc.dataclass(frozen=True)
class SqvAekfEstimate:
    attitude: QMekfEstimate
    position: PositionEstimate


def position_jacobians(omega_hat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """F_6x6 (Eq. 272) and G_6x6 (Eq. 273)."""
    F = np.zeros((6, 6))
    F[:3, :3] = -skew(omega_hat)
    F[:3, 3:] = -np.eye(3)
    G = np.diag([-1.0, -1.0, -1.0, 1.0, 1.0, 1.0])
    return F, G


def position_measurement_jacobian(q_hat: np.ndarray) -> np.ndarray:
    """H_3x6 = [R_I<-B, 0] of Eq. (277)."""
    return np.hstack((quat_to_rotation(q_hat), np.zeros((3, 3))))


def propagate(
    estimate: SqvAekfEstimate, w_m: np.ndarray, dt: float, Q: np.ndarray, substeps: int = 1
) -> SqvAekfEstimate:
    """Both parts over dt. Q is the 12x12 of the QV-AEKF (Eq. 251) split into the attitude
    [Q_omega, Q_b_omega] and position [Q_v, Q_b_v] blocks; omega_hat comes from the attitude
    part (§B.2.1)."""
    a, p = estimate.attitude, estimate.position
    omega_hat = w_m[:3] - a.b_hat
    v_hat = w_m[3:] - p.b_hat
    Q_att = Q[np.ix_([0, 1, 2, 6, 7, 8], [0, 1, 2, 6, 7, 8])]
    Q_pos = Q[np.ix_([3, 4, 5, 9, 10, 11], [3, 4, 5, 9, 10, 11])]
    attitude = q_mekf.propagate(a, w_m[:3], dt, Q_att, substeps)
    F, G = position_jacobians(omega_hat)
    GQG = G @ Q_pos @ G.T
    r, P = p.r_hat, p.P
    h = dt / substeps

    def r_rate(r_: np.ndarray) -> np.ndarray:
        return v_hat - cross3(omega_hat, r_)

    for _ in range(substeps):
        k1 = r_rate(r)
        k2 = r_rate(r + 0.5 * h * k1)
        k3 = r_rate(r + 0.5 * h * k2)
        k4 = r_rate(r + h * k3)
        r = r + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        P = covariance_step(P, F, GQG, h)
    return SqvAekfEstimate(attitude, PositionEstimate(r, p.b_hat, P))


def update(
    estimate: SqvAekfEstimate, q_m: np.ndarray, r_m_I: np.ndarray, R: np.ndarray
) -> tuple[SqvAekfEstimate, np.ndarray, np.ndarray]:
    """The attitude part with q_m (R[:4, :4]), then the position part with r^I_m (R[4:, 4:])
    and the updated attitude (Eqs. 267, 276-278): (estimate, innovation (7), S (7x7), the
    two parts' blocks, uncorrelated by construction)."""
    attitude, nu_q, S_q = q_mekf.update_attitude(estimate.attitude, q_m, R[:4, :4])
    p = estimate.position
    nu = r_m_I - quat_to_rotation(attitude.q_hat) @ p.r_hat
    H = position_measurement_jacobian(attitude.q_hat)
    dx, P_plus, S_r = kalman_update(p.P, H, R[4:, 4:], nu)  # Eq. (278)
    position = PositionEstimate(p.r_hat + dx[:3], p.b_hat + dx[3:], P_plus)
    S = np.zeros((7, 7))
    S[:4, :4], S[4:, 4:] = S_q, S_r
    return SqvAekfEstimate(attitude, position), np.concatenate((nu_q, nu)), S
