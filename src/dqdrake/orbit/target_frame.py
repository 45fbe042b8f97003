"""Target frame T and desired frame D kinematics of seed §3.3.2 (Eqs. 85-87), as functions.

T has I_T = r_hat, K_T = omega_T/I / |omega_T/I|, J_T = K_T x I_T, with
omega_T/I = r x v / |r|^2 from the orbital angular momentum. Dual velocities are six-vectors
[omega, v - omega x r] in the parent frame (Eq. 53) or [omega, v] in the child frame (Eq. 52).
"""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import cross3, dq_from_pose, rotation_to_quat
from dqdrake.dynamics.kinematics import six_in_child
from dqdrake.dynamics.rigid_body import cross6


def target_frame_pose(r_I: np.ndarray, v_I: np.ndarray) -> np.ndarray:
    """q_TI (8) of the frame (r_hat, K_T x r_hat, h_hat) at the target's position r^I."""
    i_T = r_I / np.linalg.norm(r_I)
    h = cross3(r_I, v_I)
    k_T = h / np.linalg.norm(h)
    j_T = cross3(k_T, i_T)
    R_IT = np.column_stack((i_T, j_T, k_T))
    return dq_from_pose(rotation_to_quat(R_IT), r_I=r_I)


def target_angular_velocity(r_I: np.ndarray, v_I: np.ndarray) -> np.ndarray:
    """omega^I_T/I = r x v / |r|^2 (§3.3.2)."""
    return cross3(r_I, v_I) / (r_I @ r_I)


def target_angular_acceleration(r_I: np.ndarray, v_I: np.ndarray, a_I: np.ndarray) -> np.ndarray:
    """alpha^I_T/I = ((r x a) |r|^2 - (r x v) 2 (r . v)) / |r|^4, Eq. (85)."""
    r2 = r_I @ r_I
    return (cross3(r_I, a_I) * r2 - cross3(r_I, v_I) * 2.0 * (r_I @ v_I)) / (r2 * r2)


def relative_dual_velocity_in_parent(
    r_T: np.ndarray, omega_T: np.ndarray, v_T: np.ndarray
) -> np.ndarray:
    """w^T_D/T = omega^T + eps (v^T - omega^T x r^T) of a frame D moving in T (Eq. 53)."""
    return np.concatenate((omega_T, v_T - cross3(omega_T, r_T)))


def relative_dual_acceleration_in_parent(
    r_T: np.ndarray, omega_T: np.ndarray, v_T: np.ndarray, alpha_T: np.ndarray, a_T: np.ndarray
) -> np.ndarray:
    """d/dt w^T_D/T = alpha + eps (a - alpha x r - omega x v) (after Eq. 87)."""
    return np.concatenate((alpha_T, a_T - cross3(alpha_T, r_T) - cross3(omega_T, v_T)))


def target_dual_velocity(r_I: np.ndarray, v_I: np.ndarray) -> np.ndarray:
    """w^I_T/I = omega^I + eps (v^I - omega^I x r^I), Eq. (53)."""
    return relative_dual_velocity_in_parent(r_I, target_angular_velocity(r_I, v_I), v_I)


def target_dual_acceleration(r_I: np.ndarray, v_I: np.ndarray, a_I: np.ndarray) -> np.ndarray:
    """d/dt w^I_T/I = alpha + eps (a - alpha x r - omega x v) (after Eq. 87)."""
    return relative_dual_acceleration_in_parent(
        r_I,
        target_angular_velocity(r_I, v_I),
        v_I,
        target_angular_acceleration(r_I, v_I, a_I),
        a_I,
    )


def desired_dual_velocity(
    q_DI: np.ndarray, q_DT: np.ndarray, w_TI_I: np.ndarray, w_DT_T: np.ndarray
) -> np.ndarray:
    """w^D_D/I = q_DI* w^I_T/I q_DI + q_DT* w^T_D/T q_DT, Eq. (86)."""
    return six_in_child(q_DI, w_TI_I) + six_in_child(q_DT, w_DT_T)


def desired_dual_acceleration(
    q_DI: np.ndarray,
    q_DT: np.ndarray,
    w_TI_I: np.ndarray,
    w_DT_T: np.ndarray,
    wdot_TI_I: np.ndarray,
    wdot_DT_T: np.ndarray,
) -> np.ndarray:
    """d/dt w^D_D/I = q_DI* wdot^I_T/I q_DI - w^D_D/I x w^D_T/I + q_DT* wdot^T_D/T q_DT, (87)."""
    w_TI_D = six_in_child(q_DI, w_TI_I)
    w_DI_D = w_TI_D + six_in_child(q_DT, w_DT_T)
    return six_in_child(q_DI, wdot_TI_I) - cross6(w_DI_D, w_TI_D) + six_in_child(q_DT, wdot_DT_T)
