"""The pose-tracking control laws of seed Chapter 3, as plain functions on arrays.

Poses are 8-arrays, dual velocities and dual forces six-vectors ([omega, v] and [f, tau]); z is
the 8-array output of the velocity-free controller's LTI filter. The velocity-free gains kp and
kd are numbers (Theorem 2, Remark 3) or 8x8 matrices K_p, K_d acting on 8-arrays (the
generalisation in :mod:`dqdrake.control.velocity_free`).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from dqdrake.algebra import dq_conj, dq_mul, dq_swap, dq_to_six, dual_vector_in_child
from dqdrake.dynamics import cross6, desired_velocity_in_body, star6, swap6

_ONE = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])
_ONE_SWAP = np.array([0.0, 0, 0, 0, 1, 0, 0, 0])


def pose_error_feedback(q_BD: np.ndarray) -> np.ndarray:
    """vec(q_BD* (q_BD^s - 1^s)) of Eqs. (79), (82): [1/2 r^B_{B/D}, vec(q_BD)] for unit q_BD."""
    return dq_to_six(dq_mul(dq_conj(q_BD), dq_swap(q_BD) - _ONE_SWAP))


def matrix_pose_error_feedback(K_p: np.ndarray, q_BD: np.ndarray) -> np.ndarray:
    """vec(q_BD* (K_p * (q_BD - 1))^s), the term of Eq. (82) with an 8x8 gain K_p in place of
    kp (for K_p = kp I8 it is kp times :func:`pose_error_feedback`)."""
    return dq_to_six(dq_mul(dq_conj(q_BD), dq_swap(K_p @ (q_BD - _ONE))))


def tracking_feedforward(
    M: np.ndarray, q_BD: np.ndarray, w_DI_D: np.ndarray, wdot_DI_D: np.ndarray
) -> np.ndarray:
    """M * (q_BD* w_dot^D_{D/I} q_BD)^s + w^B_{D/I} x (M * (w^B_{D/I})^s), Eqs. (79), (82)."""
    w_DI_B = desired_velocity_in_body(q_BD, w_DI_D)
    wdot_DI_in_B = desired_velocity_in_body(q_BD, wdot_DI_D)
    return star6(M, swap6(wdot_DI_in_B)) + cross6(w_DI_B, star6(M, swap6(w_DI_B)))


def tracking_feedforward_any_scalar(
    M: np.ndarray, q_BD: np.ndarray, w_DI_D: np.ndarray, wdot_DI_D: np.ndarray
) -> np.ndarray:
    """:func:`tracking_feedforward` on arrays of any scalar type (AutoDiffXd included).

    The float feedforward moves dual vectors between frames on Python floats (Lemma 59 on
    the rotation matrix); here the same q_BD* w q_BD (Eq. 48) is the algebra's dual
    quaternion product, which takes any scalar. On floats and unit poses both agree to
    rounding; off the unit dual quaternions they are different polynomial extensions, so
    their derivatives agree along unit poses (all a plant's normalised pose output can take),
    not in every direction of R^8."""
    w_DI_B = dual_vector_in_child(q_BD, w_DI_D)
    wdot_DI_in_B = dual_vector_in_child(q_BD, wdot_DI_D)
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


def velocity_free_feedback(kp: float | np.ndarray, q_BD: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The feedback of Eq. (82), kp vec(q*(q^s - 1^s)) + 2 vec(q* z^s) (with an 8x8 ``kp``,
    K_p, the first term is vec(q* (K_p * (q - 1))^s)), on any scalar type."""
    if np.ndim(kp) == 0:
        proportional = kp * pose_error_feedback(q_BD)
    else:
        proportional = matrix_pose_error_feedback(kp, q_BD)
    return proportional + 2.0 * dq_to_six(dq_mul(dq_conj(q_BD), dq_swap(z)))


def velocity_free_dual_force(
    M: np.ndarray,
    kp: float | np.ndarray,
    q_BD: np.ndarray,
    z: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
) -> np.ndarray:
    """f^B of Theorem 2, Eq. (82): -kp vec(q*(q^s - 1^s)) - 2 vec(q* z^s) + feedforward."""
    return -velocity_free_feedback(kp, q_BD, z) + tracking_feedforward(M, q_BD, w_DI_D, wdot_DI_D)


def velocity_free_dual_force_any_scalar(
    M: np.ndarray,
    kp: float | np.ndarray,
    q_BD: np.ndarray,
    z: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
) -> np.ndarray:
    """:func:`velocity_free_dual_force` on arrays of any scalar type, with
    :func:`tracking_feedforward_any_scalar`."""
    return -velocity_free_feedback(kp, q_BD, z) + tracking_feedforward_any_scalar(
        M, q_BD, w_DI_D, wdot_DI_D
    )


def _filter_gain(kd: float | np.ndarray) -> np.ndarray:
    """C_seed of Remark 3: kd I8, or the 8x8 K_d itself."""
    if np.ndim(kd) == 0:
        if kd <= 0.0:
            raise ValueError(f"kd must be positive, got kd={kd}")
        return kd * np.eye(8)
    K_d = np.asarray(kd, dtype=float)
    if K_d.shape != (8, 8):
        raise ValueError(f"K_d must be 8x8, got shape {K_d.shape}")
    return K_d


def velocity_free_filter_matrices(
    kf: float, kd: float | np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C, D) of the filter x_p' = A x_p + B q_BD, z = C x_p + D q_BD of Theorem 2.

    Remark 3 chooses A = -kf I8, B = kf I8 and C_seed = kd I8 (or an 8x8 K_d); Theorem 2's
    output is z = (C_seed A) x_p + (C_seed B) q_BD, so z = C_seed x_p' (a low-passed
    C_seed dq_BD/dt).
    """
    if kf <= 0.0:
        raise ValueError(f"kf must be positive, got kf={kf}")
    C_seed = _filter_gain(kd)
    eye = np.eye(8)
    A, B = -kf * eye, kf * eye
    return A, B, C_seed @ A, C_seed @ B


def zoh_velocity_free_filter_matrices(
    kf: float, kd: float | np.ndarray, period: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(Phi, Gamma, C_bar, D_bar) of the filter of Theorem 2 sampled every ``period`` h with
    q_BD held over each period (zero-order hold):

    x_p[k+1] = Phi x_p[k] + Gamma q_BD[k], the exact solution of x_p' = A x_p + B q_BD at
    t_k + h: [[Phi, Gamma], [0, I]] = expm([[A, B], [0, 0]] h) (Van Loan's block exponential);

    z[k] = C_bar x_p[k] + D_bar q_BD[k], the mean over the period of the continuous output
    z = C_seed x_p' under the held input: C_seed (x_p[k+1] - x_p[k]) / h, so C_bar =
    C_seed (Phi - I) / h and D_bar = C_seed Gamma / h. As h -> 0 they tend to the continuous
    (C_seed A, C_seed B). (Holding the continuous output at t_k instead, C_seed (A x + B q),
    would apply kf h / (1 - exp(-kf h)) times that mean damping: 20 times at kf = 10,
    h = 2 s.)
    """
    if not period > 0.0:
        raise ValueError(f"the filter's period must be positive, got {period}")
    A, B, _, _ = velocity_free_filter_matrices(kf, kd)
    C_seed = _filter_gain(kd)
    block = np.zeros((16, 16))
    block[:8, :8], block[:8, 8:] = A, B
    E = expm(block * period)
    Phi, Gamma = E[:8, :8], E[:8, 8:]
    return Phi, Gamma, C_seed @ (Phi - np.eye(8)) / period, C_seed @ Gamma / period
