"""The pose-tracking control laws of seed Chapter 3, as plain functions on arrays.

Poses are 8-arrays, dual velocities and dual forces six-vectors ([omega, v] and [f, tau]); z is
the 8-array output of the velocity-free controller's LTI filter.
"""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import dq_conj, dq_mul, dq_swap, dq_to_six
from dqdrake.dynamics import cross6, desired_velocity_in_body, star6, swap6

_ONE_SWAP = np.array([0.0, 0, 0, 0, 1, 0, 0, 0])


def pose_error_feedback(q_BD: np.ndarray) -> np.ndarray:
    """vec(q_BD* (q_BD^s - 1^s)) of Eqs. (79), (82): [1/2 r^B_{B/D}, vec(q_BD)] for unit q_BD."""
    return dq_to_six(dq_mul(dq_conj(q_BD), dq_swap(q_BD) - _ONE_SWAP))


def tracking_feedforward(
    M: np.ndarray, q_BD: np.ndarray, w_DI_D: np.ndarray, wdot_DI_D: np.ndarray
) -> np.ndarray:
    """M * (q_BD* w_dot^D_{D/I} q_BD)^s + w^B_{D/I} x (M * (w^B_{D/I})^s), Eqs. (79), (82)."""
    w_DI_B = desired_velocity_in_body(q_BD, w_DI_D)
    wdot_DI_in_B = desired_velocity_in_body(q_BD, wdot_DI_D)
    return star6(M, swap6(wdot_DI_in_B)) + cross6(w_DI_B, star6(M, swap6(w_DI_B)))


def velocity_feedback_dual_force(
    M: np.ndarray,
    kp: float,
    kd: float,
    q_BD: np.ndarray,
    w_BD_B: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
) -> np.ndarray:
    """f^B of Theorem 1, Eq. (79)."""
    return (
        -kp * pose_error_feedback(q_BD)
        - kd * swap6(w_BD_B)
        + tracking_feedforward(M, q_BD, w_DI_D, wdot_DI_D)
    )


def velocity_free_dual_force(
    M: np.ndarray,
    kp: float,
    q_BD: np.ndarray,
    z: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
) -> np.ndarray:
    """f^B of Theorem 2, Eq. (82): -kp vec(q*(q^s - 1^s)) - 2 vec(q* z^s) + feedforward."""
    return (
        -kp * pose_error_feedback(q_BD)
        - 2.0 * dq_to_six(dq_mul(dq_conj(q_BD), dq_swap(z)))
        + tracking_feedforward(M, q_BD, w_DI_D, wdot_DI_D)
    )


def velocity_free_filter_matrices(
    kf: float, kd: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C, D) of the filter x_p' = A x_p + B q_BD, z = C x_p + D q_BD of Theorem 2.

    Remark 3 chooses A = -kf I8, B = kf I8 and C_seed = kd I8; Theorem 2's output is
    z = (C_seed A) x_p + (C_seed B) q_BD, so z = kd x_p' (a low-passed kd dq_BD/dt).
    """
    if kf <= 0.0 or kd <= 0.0:
        raise ValueError(f"kf and kd must be positive, got kf={kf}, kd={kd}")
    eye = np.eye(8)
    A, B, C_seed = -kf * eye, kf * eye, kd * eye
    return A, B, C_seed @ A, C_seed @ B
