"""Rigid-body dynamics with the dual inertia matrix, seed §2.2.3 (Eqs. 56-66, 71).

Dual forces f^B = f^B + eps tau^B are six-vectors [f, tau] (force, then torque about the centre
of mass, both in body coordinates). The swap of a dual vector quaternion with six-vector
[a_r, a_d] has six-vector [a_d, a_r]; with M^B = diag(1, m I3, 1, I^B) the product M * w^s acts
on six-vectors as diag(m I3, I^B) [v, omega].
"""

from __future__ import annotations

import numpy as np

from dqdrake.dynamics.kinematics import desired_velocity_in_body

_VECTOR_BLOCK = np.ix_([1, 2, 3, 5, 6, 7], [1, 2, 3, 5, 6, 7])


def swap6(a: np.ndarray) -> np.ndarray:
    """Six-vector of a^s for the dual vector quaternion with six-vector a (Eq. 30)."""
    return np.concatenate((a[3:], a[:3]))


def star6(M: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Six-vector of M * a for dual vector a when M has the block form of Eq. (42)."""
    return M[_VECTOR_BLOCK] @ a


def cross6(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Six-vector of a x b for dual vector quaternions a, b (Eq. 32 via Eq. 39)."""
    a0, a1, a2, a3, a4, a5 = np.asarray(a).tolist()
    b0, b1, b2, b3, b4, b5 = np.asarray(b).tolist()
    return np.array(
        [
            a1 * b2 - a2 * b1,
            a2 * b0 - a0 * b2,
            a0 * b1 - a1 * b0,
            a4 * b2 - a5 * b1 + a1 * b5 - a2 * b4,
            a5 * b0 - a3 * b2 + a2 * b3 - a0 * b5,
            a3 * b1 - a4 * b0 + a0 * b4 - a1 * b3,
        ]
    )


def dual_momentum(M: np.ndarray, w_BI_B: np.ndarray) -> np.ndarray:
    """H^B_{B/I} = M^B * (w^B_{B/I})^s = m v + eps I omega, Eqs. (57), (64)."""
    return star6(M, swap6(w_BI_B))


def dual_velocity_derivative(M: np.ndarray, f_B: np.ndarray, w_BI_B: np.ndarray) -> np.ndarray:
    """dw^B_{B/I}/dt from Eq. (66): (w_dot)^s = M^-1 * (f^B - w x (M * w^s))."""
    rhs = f_B - cross6(w_BI_B, dual_momentum(M, w_BI_B))
    return swap6(np.linalg.solve(M[_VECTOR_BLOCK], rhs))


def relative_dual_velocity_derivative(
    M: np.ndarray,
    f_B: np.ndarray,
    q_BD: np.ndarray,
    w_BD_B: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
) -> np.ndarray:
    """dw^B_{B/D}/dt from Proposition 3, Eq. (71)."""
    w_DI_B = desired_velocity_in_body(q_BD, w_DI_D)
    wdot_DI_in_B = desired_velocity_in_body(q_BD, wdot_DI_D)
    w_BI_B = w_BD_B + w_DI_B
    rhs = (
        f_B
        - cross6(w_BI_B, star6(M, swap6(w_BI_B)))
        - star6(M, swap6(wdot_DI_in_B))
        - star6(M, swap6(cross6(w_DI_B, w_BD_B)))
    )
    return swap6(np.linalg.solve(M[_VECTOR_BLOCK], rhs))
