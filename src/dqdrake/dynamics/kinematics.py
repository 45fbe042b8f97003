"""Dual-quaternion kinematics, seed §2.2.2 (Eqs. 50-55).

Dual velocities are six-vectors [omega, v] (the vector parts of omega + eps v); poses are
8-arrays [q_r, q_d].
"""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import (
    dq_conj,
    dq_mul,
    dq_to_six,
    dual_vector_in_child,
    dual_vector_in_parent,
    six_to_dq,
)


def pose_derivative(q_XY: np.ndarray, w_XY_X: np.ndarray) -> np.ndarray:
    """dq_XY/dt = 1/2 q_XY w^X_{X/Y}, Eq. (50)-(51), with w^X_{X/Y} = omega^X + eps v^X (52)."""
    return 0.5 * dq_mul(q_XY, six_to_dq(w_XY_X))


def six_in_child(q_XY: np.ndarray, v_Y: np.ndarray) -> np.ndarray:
    """The six-vector of q_XY* v^Y q_XY: a dual vector of Y coordinates in X (Eq. 48)."""
    return dq_to_six(dual_vector_in_child(q_XY, six_to_dq(v_Y)))


def six_in_parent(q_XY: np.ndarray, v_X: np.ndarray) -> np.ndarray:
    """The six-vector of q_XY v^X q_XY*: a dual vector of X coordinates in Y (Eq. 49)."""
    return dq_to_six(dual_vector_in_parent(q_XY, six_to_dq(v_X)))


def body_to_parent_dual_velocity(q_BI: np.ndarray, w_BI_B: np.ndarray) -> np.ndarray:
    """w^I_{B/I} = q_BI w^B_{B/I} q_BI* = omega^I + eps (v^I - omega^I x r^I), Eq. (53)."""
    return six_in_parent(q_BI, w_BI_B)


def parent_to_body_dual_velocity(q_BI: np.ndarray, w_BI_I: np.ndarray) -> np.ndarray:
    """w^B_{B/I} = q_BI* w^I_{B/I} q_BI, the inverse of Eq. (53)."""
    return six_in_child(q_BI, w_BI_I)


def error_dual_quaternion(q_BI: np.ndarray, q_DI: np.ndarray) -> np.ndarray:
    """q_BD = q_DI* q_BI, Eq. (54)."""
    return dq_mul(dq_conj(q_DI), q_BI)


def desired_velocity_in_body(q_BD: np.ndarray, w_DI_D: np.ndarray) -> np.ndarray:
    """w^B_{D/I} = q_BD* w^D_{D/I} q_BD (§2.2.2, after Eq. 55)."""
    return six_in_child(q_BD, w_DI_D)


def relative_dual_velocity(q_BD: np.ndarray, w_BI_B: np.ndarray, w_DI_D: np.ndarray) -> np.ndarray:
    """w^B_{B/D} = w^B_{B/I} - q_BD* w^D_{D/I} q_BD, Eq. (55)."""
    return w_BI_B - desired_velocity_in_body(q_BD, w_DI_D)
