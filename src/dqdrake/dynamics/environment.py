"""Orbital environment dual forces on a spacecraft, seed §2.2.3 (Eqs. 72-78).

Positions are those of the centre of mass B relative to Earth's centre: ``r_B`` = r^B_{B/I}
(body coordinates), ``r_I`` = r^I_{B/I} (ECI coordinates, z along Earth's spin axis). Dual
forces are six-vectors [force, torque about the centre of mass] in body coordinates; ``M`` is the
dual inertia matrix M^B of Eq. (63) and ``q_BI`` the unit attitude quaternion (v^B = q_BI* v^I
q_BI, Eq. 20).
"""

from __future__ import annotations

import math

import numpy as np

from dqdrake.algebra import cross3, quat_to_rotation
from dqdrake.algebra.quaternion import ArrayLike
from dqdrake.dynamics.rigid_body import cross6, star6, swap6

MU_EARTH = 398600.4418e9  # m^3/s^2, §2.2.3 after Eq. (73)
J2_EARTH = 0.0010826267  # §2.2.3 after Eq. (75)
R_EARTH = 6378.137e3  # m, Earth's mean equatorial radius, §2.2.3 after Eq. (75)

_UNIT_TOL = 1e-6


def _position(r: ArrayLike, name: str) -> tuple[np.ndarray, float]:
    r = np.asarray(r, dtype=float)
    if r.shape != (3,):
        raise ValueError(f"{name} must be a position 3-vector in m, got shape {r.shape}")
    if not np.all(np.isfinite(r)):
        raise ValueError(f"{name} must be finite, got {r.tolist()}")
    norm = float(np.linalg.norm(r))
    if norm == 0.0:
        raise ValueError(f"{name} must be non-zero (the field is singular at Earth's centre)")
    return r, norm


def disturbance(f_d: ArrayLike) -> np.ndarray:
    """f_d as a checked dual force six-vector [force, torque]."""
    f_d = np.asarray(f_d, dtype=float)
    if f_d.shape != (6,):
        raise ValueError(
            f"f_d must be a dual force six-vector [force, torque], got shape {f_d.shape}"
        )
    return f_d


def _dual_inertia(M: ArrayLike) -> np.ndarray:
    M = np.asarray(M, dtype=float)
    if M.shape != (8, 8):
        raise ValueError(f"M must be the 8x8 dual inertia matrix of Eq. (63), got shape {M.shape}")
    return M


def _attitude(q_BI: ArrayLike) -> np.ndarray:
    q = np.asarray(q_BI, dtype=float)
    if q.shape != (4,):
        raise ValueError(
            "q_BI must be the unit attitude quaternion [q0, q1, q2, q3], got shape "
            f"{q.shape} (for a pose dual quaternion pass its real part)"
        )
    n = float(np.linalg.norm(q))
    if not np.all(np.isfinite(q)) or abs(n - 1.0) > _UNIT_TOL:
        raise ValueError(f"q_BI must be a unit quaternion, got {q.tolist()}")
    return q / n


def _inertial_to_body(q_BI: np.ndarray, v_I: np.ndarray) -> np.ndarray:
    return quat_to_rotation(q_BI).T @ v_I  # Eq. (20)


def _dual_vector(real: np.ndarray) -> np.ndarray:
    return np.concatenate((real, np.zeros(3)))  # a + eps 0


def _norm(r: np.ndarray) -> float:
    return math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])


def _gravity(r: np.ndarray, norm: float) -> np.ndarray:
    return -MU_EARTH * r / norm**3  # Eq. (73)


def _j2(r_I: np.ndarray, norm: float) -> np.ndarray:
    x, y, z = r_I / norm  # Eq. (75)
    zz = 5.0 * z * z
    factor = -1.5 * MU_EARTH * J2_EARTH * R_EARTH**2 / norm**4
    return factor * np.array([(1.0 - zz) * x, (1.0 - zz) * y, (3.0 - zz) * z])


def _gravity_gradient_dual(M: np.ndarray, r_B: np.ndarray, norm: float) -> np.ndarray:
    r_dual = _dual_vector(r_B)  # Eq. (77)
    return cross6(3.0 * MU_EARTH / norm**5 * r_dual, star6(M, swap6(r_dual)))


def gravity_acceleration(r: ArrayLike) -> np.ndarray:
    """Point-mass gravitational acceleration, Eq. (73), in the coordinates of ``r``."""
    return _gravity(*_position(r, "r"))


def gravity_gradient_torque(r_B: ArrayLike, inertia: ArrayLike) -> np.ndarray:
    """tau^B_{grad g} of Eq. (74); ``inertia`` is I^B (3x3, kg m^2) about the centre of mass."""
    r_B, norm = _position(r_B, "r_B")
    I = np.asarray(inertia, dtype=float)
    if I.shape != (3, 3):
        raise ValueError(f"inertia must be a 3x3 matrix in kg m^2, got shape {I.shape}")
    return 3.0 * MU_EARTH * cross3(r_B, I @ r_B) / norm**5


def j2_acceleration(r_I: ArrayLike) -> np.ndarray:
    """J2 perturbing acceleration a^I_{J2}, Eq. (75), in ECI coordinates."""
    return _j2(*_position(r_I, "r_I"))


def gravity_dual_force(M: ArrayLike, r_B: ArrayLike) -> np.ndarray:
    """f^B_g = M^B * a^B_g, Eq. (76), with a^B_g = a^B_g + eps 0 (73)."""
    return star6(_dual_inertia(M), _dual_vector(_gravity(*_position(r_B, "r_B"))))


def gravity_gradient_dual_force(M: ArrayLike, r_B: ArrayLike) -> np.ndarray:
    """f^B_{grad g} = 3 mu r^B/|r^B|^5 x (M^B * (r^B)^s), Eq. (77), r^B = r^B_{B/I} + eps 0."""
    return _gravity_gradient_dual(_dual_inertia(M), *_position(r_B, "r_B"))


def j2_dual_force(M: ArrayLike, q_BI: ArrayLike, r_I: ArrayLike) -> np.ndarray:
    """f^B_{J2} = M^B * a^B_{J2}, Eq. (78), a^B_{J2} = q_BI* a^I_{J2} q_BI + eps 0."""
    a_J2_B = _inertial_to_body(_attitude(q_BI), j2_acceleration(r_I))
    return star6(_dual_inertia(M), _dual_vector(a_J2_B))


def environment_dual_force(
    M: ArrayLike,
    q_BI: ArrayLike,
    r_I: ArrayLike,
    gravity: bool = True,
    j2: bool = True,
    gravity_gradient: bool = True,
    f_d: ArrayLike | None = None,
) -> np.ndarray:
    """f^B_g + f^B_{grad g} + f^B_{J2} + f^B_d of Eq. (72), the switched-on terms only.

    ``f_d`` is the constant body-frame dual disturbance force [f_d, tau_d]; the control dual
    force f^B_c is not included.
    """
    M = _dual_inertia(M)
    q_BI = _attitude(q_BI)
    r_I, norm = _position(r_I, "r_I")
    if f_d is not None:
        f_d = disturbance(f_d)
    return environment_dual_force_of_arrays(M, q_BI, r_I, norm, gravity, j2, gravity_gradient, f_d)


def environment_dual_force_of_arrays(
    M: np.ndarray,
    q_BI: np.ndarray,
    r_I: np.ndarray,
    norm: float,
    gravity: bool,
    j2: bool,
    gravity_gradient: bool,
    f_d: np.ndarray | None,
) -> np.ndarray:
    """:func:`environment_dual_force` on inputs already in their arrays (M 8x8, a unit q_BI,
    r_I and its norm |r_I| > 0, f_d or None), unchecked: the per-step path of a system."""
    R_BI = quat_to_rotation(q_BI).T
    r_B = R_BI @ r_I
    a = np.zeros(3)
    if gravity:
        a += _gravity(r_B, norm)
    if j2:
        a += R_BI @ _j2(r_I, norm)
    f_B = star6(M, _dual_vector(a))
    if gravity_gradient:
        f_B += _gravity_gradient_dual(M, r_B, norm)
    if f_d is not None:
        f_B += f_d
    return f_B
