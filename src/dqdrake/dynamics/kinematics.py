"""Dual-quaternion kinematics, seed §2.2.2 (Eqs. 50-55).

Dual velocities are six-vectors [omega, v] (the vector parts of omega + eps v); poses are
8-arrays [q_r, q_d].
"""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import (
    dq_conj,
    dq_mul,
    six_to_dq,
)


def pose_derivative(q_XY: np.ndarray, w_XY_X: np.ndarray) -> np.ndarray:
    """dq_XY/dt = 1/2 q_XY w^X_{X/Y}, Eq. (50)-(51), with w^X_{X/Y} = omega^X + eps v^X (52)."""
    return 0.5 * dq_mul(q_XY, six_to_dq(w_XY_X))


def _transform_six(q: np.ndarray, v: np.ndarray, to_child: bool) -> np.ndarray:
    """Lemma 59 on floats for a unit q: v_r' = R v_r, v_d' = R v_d -+ v_r' x r, with R the
    rotation of q_r (transposed for the child) and r the translation in the target frame.
    Equal to the dual quaternion products of Eqs. (48)-(49) to rounding, ~4x cheaper."""
    q0, q1, q2, q3, d0, d1, d2, d3 = np.asarray(q, dtype=float).tolist()
    a0, a1, a2, b0, b1, b2 = np.asarray(v, dtype=float).tolist()
    # Homogeneous rotation matrix of q_r (R_YX: child to parent), Eq. (20).
    s00, s11, s22, s33 = q0 * q0, q1 * q1, q2 * q2, q3 * q3
    r00, r11, r22 = s00 + s11 - s22 - s33, s00 - s11 + s22 - s33, s00 - s11 - s22 + s33
    r01, r10 = 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q2 + q0 * q3)
    r02, r20 = 2 * (q1 * q3 + q0 * q2), 2 * (q1 * q3 - q0 * q2)
    r12, r21 = 2 * (q2 * q3 - q0 * q1), 2 * (q2 * q3 + q0 * q1)
    if to_child:
        r01, r10, r02, r20, r12, r21 = r10, r01, r20, r02, r21, r12
        # r^X = 2 vec(q_r* q_d)
        t0 = 2 * (q0 * d1 - d0 * q1 - (q2 * d3 - q3 * d2))
        t1 = 2 * (q0 * d2 - d0 * q2 - (q3 * d1 - q1 * d3))
        t2 = 2 * (q0 * d3 - d0 * q3 - (q1 * d2 - q2 * d1))
        sign = 1.0
    else:
        # r^Y = 2 vec(q_d q_r*)
        t0 = 2 * (d1 * q0 - q1 * d0 - (d2 * q3 - d3 * q2))
        t1 = 2 * (d2 * q0 - q2 * d0 - (d3 * q1 - d1 * q3))
        t2 = 2 * (d3 * q0 - q3 * d0 - (d1 * q2 - d2 * q1))
        sign = -1.0
    u0 = r00 * a0 + r01 * a1 + r02 * a2
    u1 = r10 * a0 + r11 * a1 + r12 * a2
    u2 = r20 * a0 + r21 * a1 + r22 * a2
    return np.array(
        (
            u0,
            u1,
            u2,
            r00 * b0 + r01 * b1 + r02 * b2 + sign * (u1 * t2 - u2 * t1),
            r10 * b0 + r11 * b1 + r12 * b2 + sign * (u2 * t0 - u0 * t2),
            r20 * b0 + r21 * b1 + r22 * b2 + sign * (u0 * t1 - u1 * t0),
        )
    )


def six_in_child(q_XY: np.ndarray, v_Y: np.ndarray) -> np.ndarray:
    """The six-vector of q_XY* v^Y q_XY: a dual vector of Y coordinates in X (Eq. 48)."""
    return _transform_six(q_XY, v_Y, to_child=True)


def six_in_parent(q_XY: np.ndarray, v_X: np.ndarray) -> np.ndarray:
    """The six-vector of q_XY v^X q_XY*: a dual vector of X coordinates in Y (Eq. 49)."""
    return _transform_six(q_XY, v_X, to_child=False)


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
