"""The controller of §III as plain functions: position loop -> target acceleration vector ->
desired attitude and thrust -> error quaternion -> eigenaxis (or Euler-angle) error -> decoupled
axis PD -> body moments.

Quaternions are q_BI (the conventions: R_IB = R(q_BI) maps B coordinates to I coordinates), I with
K_I up (see :mod:`dqdrake.quadrotor.parameters`).
"""

from __future__ import annotations

import math

import numpy as np

from dqdrake.algebra import cross3, quat_conj, quat_log, quat_mul, quat_to_euler321
from dqdrake.quadrotor.parameters import SPIN_DIRECTIONS

E_Z = np.array([0.0, 0.0, 1.0])
COMPOSITIONS = ("tilt_first", "heading_first")
THRUST_LAWS = ("magnitude", "vertical")
ATTITUDE_ERRORS = ("eigenaxis", "euler")


def position_loop(
    r: np.ndarray,
    v: np.ndarray,
    r_ref: np.ndarray,
    v_ref: np.ndarray,
    a_ref: np.ndarray,
    kp: np.ndarray,
    kd: np.ndarray,
) -> np.ndarray:
    """Commanded acceleration [x'', y'', z''] in I: a_ref + kp (r_ref - r) + kd (v_ref - v)."""
    return a_ref + kp * (r_ref - r) + kd * (v_ref - v)


def target_acceleration_vector(a: np.ndarray, g: float) -> np.ndarray:
    """t = [x'', y'', g + z''], Eq. (21): the specific thrust the rotors must produce, in I."""
    return np.array([a[0], a[1], g + a[2]])


def tilt_quaternion(t: np.ndarray) -> np.ndarray:
    """Q_t of Eqs. (21)-(22): the rotation by alpha = arccos(t.[0 0 1] / |t|) that turns the
    thrust axis K_B from [0, 0, 1] onto t / |t|, about the unit axis [0 0 1] x t / |...|.

    (The paper's copy prints the axis as t x [0 0 1] without normalisation; with q_BI rotating I
    onto B, the axis carrying [0, 0, 1] onto t is [0 0 1] x t, normalised: checked by
    R(Q_t) [0, 0, 1] = t / |t|.) For t pointing straight down (alpha = pi) the axis is I_I.
    """
    t = np.asarray(t, dtype=float)
    norm = float(np.linalg.norm(t))
    if not norm > 0.0:
        raise ValueError(f"the target acceleration vector t must be non-zero, got {t.tolist()}")
    t_hat = t / norm
    axis = cross3(E_Z, t_hat)
    s = float(np.linalg.norm(axis))
    # alpha = arccos(t_hat_z), computed as atan2(sin, cos) to keep small tilts accurate.
    alpha = math.atan2(s, float(t_hat[2]))
    if s == 0.0:
        axis, s = np.array([1.0, 0.0, 0.0]), 1.0
    return np.concatenate(([math.cos(alpha / 2)], math.sin(alpha / 2) / s * axis))


def yaw_quaternion(psi: float) -> np.ndarray:
    """Q_psi = [cos(psi/2), 0, 0, sin(psi/2)], Eq. (23): heading psi about the vertical."""
    return np.array([math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2)])


def desired_attitude(t: np.ndarray, psi: float, composition: str = "tilt_first") -> np.ndarray:
    """Q_d of Eq. (24) from the tilt (21-22) and the heading (23).

    tilt_first: Q_d = Q_t Q_psi: tilt first, then heading about the tilted thrust axis; the
        thrust axis is t / |t| in I (absolute accelerations preserved).
    heading_first: Q_d = Q_psi Q_t: heading first, then the tilt in the heading frame; t is
        read relative to the heading (the vehicle flies like a helicopter).
    """
    Q_t, Q_psi = tilt_quaternion(t), yaw_quaternion(psi)
    if composition == "tilt_first":
        return quat_mul(Q_t, Q_psi)
    if composition == "heading_first":
        return quat_mul(Q_psi, Q_t)
    raise ValueError(f"composition must be one of {', '.join(COMPOSITIONS)}, got {composition!r}")


def thrust_axis_cosine(q_BI: np.ndarray) -> float:
    """cos(beta): the vertical component of K_B in I (beta of Eq. 26)."""
    q1, q2 = q_BI[1], q_BI[2]
    return float(1.0 - 2.0 * (q1 * q1 + q2 * q2))


def thrust_magnitude(mass: float, t: np.ndarray) -> float:
    """T_d = m |t|, Eq. (25)."""
    return mass * float(np.linalg.norm(t))


def thrust_vertical(mass: float, t: np.ndarray, q_BI: np.ndarray) -> float:
    """T_d = m (g + z'') / cos(beta), Eq. (26): the vertical thrust held at m (g + z'') during
    the correction, beta the actual tilt of K_B. Undefined with the thrust axis at or below
    the horizon (cos(beta) <= 0): there Eq. (25) is used."""
    cos_beta = thrust_axis_cosine(q_BI)
    if cos_beta <= 0.0:
        return thrust_magnitude(mass, t)
    return mass * float(t[2]) / cos_beta


def error_quaternion(q_BI: np.ndarray, Q_d: np.ndarray) -> np.ndarray:
    """Q_e = Q^-1 Q_d, Eq. (27) (Q_d = Q Q_e: the rotation from Q to Q_d, in B), with the
    shortest-path choice between Q_e and -Q_e (both reach Q_d): the one with q_e0 >= 0."""
    Q_e = quat_mul(quat_conj(q_BI), Q_d)
    return -Q_e if Q_e[0] < 0.0 else Q_e


def eigenaxis_error(Q_e: np.ndarray) -> np.ndarray:
    """a = 2 ln(Q_e) = alpha e, Eq. (32): the eigenaxis e (in B) scaled by the error angle."""
    return 2.0 * quat_log(Q_e)


def wrap_angle(x: np.ndarray) -> np.ndarray:
    """Angles wrapped to [-pi, pi)."""
    return (np.asarray(x, dtype=float) + math.pi) % (2.0 * math.pi) - math.pi


def euler_angle_error(q_BI: np.ndarray, Q_d: np.ndarray) -> np.ndarray:
    """The avionics error the seed argues against (§III-B): the 3-2-1 Euler-angle differences
    used directly as body-axis errors, [phi_d - phi, theta_d - theta, psi_d - psi] on
    [x, y, z], each wrapped to [-pi, pi)."""
    psi, theta, phi = quat_to_euler321(q_BI)
    psi_d, theta_d, phi_d = quat_to_euler321(Q_d)
    return wrap_angle(np.array([phi_d - phi, theta_d - theta, psi_d - psi]))


def attitude_error(q_BI: np.ndarray, Q_d: np.ndarray, kind: str = "eigenaxis") -> np.ndarray:
    """The three-axis error fed to the axis controllers: Eq. (32) or the Euler-angle error."""
    if kind == "eigenaxis":
        return eigenaxis_error(error_quaternion(q_BI, Q_d))
    if kind == "euler":
        return euler_angle_error(q_BI, Q_d)
    raise ValueError(f"attitude error must be one of {', '.join(ATTITUDE_ERRORS)}, got {kind!r}")


def axis_pd(error: np.ndarray, omega_B: np.ndarray, kp: np.ndarray, kd: np.ndarray):
    """The decoupled axis controllers of §III-E, per unit inertia: omega'_c = kp a - kd omega.

    With the same kp, kd on every axis the three axes have equal dynamics, the condition under
    which the eigenaxis error stays on a fixed axis (§III-D, after Eq. 32).
    """
    return kp * error - kd * omega_B


def rotor_angular_momentum(rotor_inertia: float, rotor_speed: np.ndarray) -> np.ndarray:
    """h_r = I_r sum_j s_j omega_j K_B: the rotors' spin momentum relative to B, in B (its
    cross product with omega gives the gyroscopic moments of Eqs. 10-12)."""
    return np.array([0.0, 0.0, rotor_inertia * float(SPIN_DIRECTIONS @ rotor_speed)])


def moment_command(
    J: np.ndarray,
    omega_dot_c: np.ndarray,
    omega_B: np.ndarray,
    h_r: np.ndarray | None = None,
) -> np.ndarray:
    """M = J omega'_c + omega x (J omega + h_r): the moment that gives the axis acceleration
    omega'_c with Euler's coupling (Eq. 2) and the rotors' gyroscopic moments (Eq. 12)
    cancelled (h_r None: no cancellation, M = J omega'_c)."""
    M = J @ omega_dot_c
    if h_r is not None:
        M = M + cross3(omega_B, J @ omega_B + h_r)
    return M
