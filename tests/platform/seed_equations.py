"""The seed's hand-derived platform equations of motion (§6.1), written out in numpy for the
tests: Eq. (193) (3-DOF), Eqs. (202), (203)_3, (206)_1,2 (5-DOF), Eqs. (211)_1,2, (213)_3
((2+1)-DOF). Each ``*_residual`` is the left-hand side minus the right-hand side; the unknown
accelerations enter linearly, so :func:`solve_linear` finds them.

The centres of mass of the bus, gimbals and wheels are fixed in S (assumption 3), so every
a_{s/S}, v_{s/S}, a_{l/L}, v_{l/L} term of the seed is zero and left out.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


@dc.dataclass
class UpperStage:
    """What the seed's equations need of the upper stage: the CR inertia J(gamma) in S (Eq. 192)
    and its rate (Eq. 194), m_s, r^S_{s/CR} and the VSCMG terms."""

    J: np.ndarray
    m_s: float
    r_s: np.ndarray
    A_g: np.ndarray
    A_s: np.ndarray
    A_t: np.ndarray
    I_ws: np.ndarray
    I_cs: np.ndarray
    I_cg: np.ndarray
    I_ct: np.ndarray

    def J_dot(self, gamma_dot):
        d = np.diag(gamma_dot) @ np.diag(self.I_cs - self.I_ct)
        return self.A_t @ d @ self.A_s.T + self.A_s @ d @ self.A_t.T  # Eq. (194)

    def vscmg_torque(self, gamma_dot, gamma_ddot, Omega, Omega_dot):
        """A_t I_ws diag(Omega) gamma_dot + A_s I_ws Omega_dot + A_g I_cg gamma_ddot."""
        return (
            self.A_t @ np.diag(self.I_ws) @ np.diag(Omega) @ gamma_dot
            + self.A_s @ np.diag(self.I_ws) @ Omega_dot
            + self.A_g @ np.diag(self.I_cg) @ gamma_ddot
        )

    def vscmg_momentum(self, gamma_dot, Omega):
        """A_s I_ws Omega + A_g I_cg gamma_dot."""
        return self.A_s @ np.diag(self.I_ws) @ Omega + self.A_g @ np.diag(self.I_cg) @ gamma_dot


def three_dof_residual(w_dot, u: UpperStage, w, vs, g_S, thrust_torque_S):
    """Eq. (193): the 3-DOF attitude equation, CR fixed."""
    return attitude_residual(u, w, w_dot, vs, g_S, thrust_torque_S, np.zeros(3))


def attitude_residual(u: UpperStage, w, w_dot, vs, g_S, thrust_torque_S, a_CR_S):
    """Eq. (193) (a_CR = 0) or Eq. (202): all in S. ``vs`` = (gamma_dot, gamma_ddot, Omega,
    Omega_dot); g_S = R_S<-I [0, 0, g]."""
    gamma_dot, gamma_ddot, Omega, Omega_dot = vs
    lhs = (
        u.J_dot(gamma_dot) @ w
        + u.J @ w_dot
        + u.vscmg_torque(gamma_dot, gamma_ddot, Omega, Omega_dot)
        + np.cross(w, u.J @ w + u.vscmg_momentum(gamma_dot, Omega))
    )
    rhs = np.cross(u.r_s, u.m_s * g_S) + thrust_torque_S - np.cross(u.r_s, u.m_s * a_CR_S)
    return lhs - rhs


def solve_linear(residual, n: int, *args) -> np.ndarray:
    """x with residual(x, *args) = 0 for a residual affine in x (n unknowns, n equations)."""
    r0 = residual(np.zeros(n), *args)
    A = np.column_stack([residual(e, *args) - r0 for e in np.eye(n)])
    return np.linalg.solve(A, -r0)


def five_dof_residual(x, u: UpperStage, s) -> np.ndarray:
    """(202) (3), (203)_3 and (206)_1,2 for x = [dw^S/dt (3), du/dt, dv/dt, dr_L/dt], with
    v^L_CR = [u, v, 0] and w^L_L/I = [0, 0, r_L]. ``s`` holds the state and inputs."""
    w_dot, uv_dot, r_dot = x[:3], x[3:5], x[5]
    R_SL = s["R_SL"]
    w_L = np.array([0.0, 0.0, s["r_L"]])
    v_L = s["v_CR_L"]
    a_CR_L = np.array([uv_dot[0], uv_dot[1], 0.0]) + np.cross(w_L, v_L)
    e202 = attitude_residual(
        u, s["w_S"], w_dot, s["vscmg"], s["g_S"], s["thrust_torque_S"], R_SL @ a_CR_L
    )
    # (203): the lower stage about CR, in L.
    I_l, m_l, r_l = s["I_l_CR"], s["m_l"], s["r_l"]
    w_L_dot = np.array([0.0, 0.0, r_dot])
    e203 = (
        I_l @ w_L_dot
        + np.cross(w_L, I_l @ w_L)
        + np.cross(r_l, m_l * a_CR_L)
        - np.cross(r_l, m_l * s["g_L"])
    )
    # (206): the translation of CR, in L; the floor force has only a K_L component.
    R_LS = R_SL.T
    w_S_L = R_LS @ s["w_S"]
    r_s_L = R_LS @ u.r_s
    e206 = (
        s["m_t"] * a_CR_L
        + u.m_s * (np.cross(R_LS @ w_dot, r_s_L) + np.cross(w_S_L, np.cross(w_S_L, r_s_L)))
        + m_l * (np.cross(w_L_dot, r_l) + np.cross(w_L, np.cross(w_L, r_l)))
        - (u.m_s + m_l) * s["g_L"]
        - R_LS @ s["thrust_force_S"]
    )
    return np.concatenate((e202, e203[2:3], e206[:2]))


def two_plus_one_residual(x, u: UpperStage, s) -> np.ndarray:
    """(211)_1,2 and (213)_3 for x = [du/dt, dv/dt, dr_L/dt]; the upper stage is locked to the
    lower stage (R_S<-L constant, w_S/I = w_L/I)."""
    uv_dot, r_dot = x[:2], x[2]
    R_SL = s["R_SL"]
    R_LS = R_SL.T
    w_L = np.array([0.0, 0.0, s["r_L"]])
    w_L_dot = np.array([0.0, 0.0, r_dot])
    v_L = s["v_CR_L"]
    a_CR_L = np.array([uv_dot[0], uv_dot[1], 0.0]) + np.cross(w_L, v_L)
    I_l, m_l, r_l = s["I_l_CR"], s["m_l"], s["r_l"]
    gamma_dot, gamma_ddot, Omega, Omega_dot = s["vscmg"]
    J_L = R_LS @ u.J @ R_SL
    r_s_L = R_LS @ u.r_s
    e213 = (
        R_LS @ u.J_dot(gamma_dot) @ R_SL @ w_L
        + I_l @ w_L_dot
        + J_L @ w_L_dot
        + R_LS @ u.vscmg_torque(gamma_dot, gamma_ddot, Omega, Omega_dot)
        + np.cross(w_L, J_L @ w_L + I_l @ w_L + R_LS @ u.vscmg_momentum(gamma_dot, Omega))
        + np.cross(r_s_L * u.m_s + r_l * m_l, a_CR_L)
        - np.cross(r_s_L, u.m_s * s["g_L"])
        - np.cross(r_l, m_l * s["g_L"])
        - R_LS @ s["thrust_torque_S"]
    )
    e211 = (
        s["m_t"] * a_CR_L
        + u.m_s * (np.cross(w_L_dot, r_s_L) + np.cross(w_L, np.cross(w_L, r_s_L)))
        + m_l * (np.cross(w_L_dot, r_l) + np.cross(w_L, np.cross(w_L, r_l)))
        - (u.m_s + m_l) * s["g_L"]
        - R_LS @ s["thrust_force_S"]
    )
    return np.concatenate((e211[:2], e213[2:3]))
