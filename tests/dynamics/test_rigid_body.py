"""Rigid-body dynamics, Eqs. (66) and (71), against Newton-Euler and a simulated trajectory."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from dqdrake.algebra import dq_from_pose, dual_inertia_matrix, quat_to_rotation
from dqdrake.dynamics import (
    dual_momentum,
    dual_velocity_derivative,
    error_dual_quaternion,
    pose_derivative,
    relative_dual_velocity,
    relative_dual_velocity_derivative,
)

vectors = st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3).map(np.array)


@st.composite
def physical_inertias(draw):
    """R diag(I1, I2, I3) R^T with I3 in [|I1 - I2|, I1 + I2] (the triangle inequality)."""
    I1, I2 = draw(st.floats(0.1, 100.0)), draw(st.floats(0.1, 100.0))
    I3 = abs(I1 - I2) + draw(st.floats(0.05, 1.0)) * (I1 + I2 - abs(I1 - I2))
    q = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4)))
    n = np.linalg.norm(q)
    R = quat_to_rotation(q / n if n > 0.1 else np.array([1.0, 0.0, 0.0, 0.0]))
    return R @ np.diag([I1, I2, I3]) @ R.T


@settings(deadline=None)
@given(
    m=st.floats(0.1, 1000.0),
    inertia=physical_inertias(),
    omega=vectors,
    v=vectors,
    force=vectors,
    torque=vectors,
)
def test_dual_velocity_derivative_is_newton_euler(m, inertia, omega, v, force, torque):
    M = dual_inertia_matrix(m, inertia)
    wdot = dual_velocity_derivative(M, np.concatenate((force, torque)), np.concatenate((omega, v)))
    omega_dot, v_dot = wdot[:3], wdot[3:]
    # Residuals are sums of terms each computed to ~1e-16 relative, after one linear solve
    # (condition number of I^B <= I_max / I_min ~ 2e3 here): 1e-10 relative to the term sizes.
    scale_f = np.abs(force).sum() + m * np.linalg.norm(omega) * np.linalg.norm(v)
    scale_tau = np.abs(torque).sum() + np.linalg.norm(omega) ** 2 * np.abs(inertia).sum()
    np.testing.assert_allclose(
        m * v_dot + np.cross(omega, m * v), force, rtol=0.0, atol=1e-10 * (1.0 + scale_f)
    )
    np.testing.assert_allclose(
        inertia @ omega_dot + np.cross(omega, inertia @ omega),
        torque,
        rtol=0.0,
        atol=1e-10 * (1.0 + scale_tau),
    )


def test_dual_momentum_is_eq_57():
    inertia = np.diag([2.0, 3.0, 4.0])
    w = np.array([0.1, -0.2, 0.3, 1.0, 2.0, -3.0])
    np.testing.assert_allclose(
        dual_momentum(dual_inertia_matrix(5.0, inertia), w),
        np.concatenate((5.0 * w[3:], inertia @ w[:3])),
    )


# A desired frame D with a smooth, known dual velocity w^D_{D/I}(t) and its derivative.
_A = np.array([0.3, 0.2, 0.25, 0.5, 0.0, 0.3])
_NU = np.array([1.3, 0.7, 2.1, 0.9, 0.0, 1.7])
_PHASE = np.array([0.0, np.pi / 2, 0.0, np.pi / 2, 0.0, 0.0])
_BIAS = np.array([0.0, 0.0, 0.1, 0.0, -0.4, 0.0])


def w_DI_D(t):
    return _A * np.sin(_NU * t + _PHASE) + _BIAS


def wdot_DI_D(t):
    return _A * _NU * np.cos(_NU * t + _PHASE)


def f_B(t):
    return np.array(
        [
            3.0 * np.sin(t),
            -2.0,
            1.5 * np.cos(1.5 * t),
            0.4 * np.cos(2 * t),
            0.3 * np.sin(0.8 * t),
            -0.2,
        ]
    )


def test_relative_dual_velocity_derivative_along_trajectory():
    R = quat_to_rotation(np.array([0.9, 0.1, -0.3, 0.2]) / np.linalg.norm([0.9, 0.1, -0.3, 0.2]))
    M = dual_inertia_matrix(12.0, R @ np.diag([2.0, 3.0, 4.0]) @ R.T)

    def rhs(t, x):  # Eqs. (51) and (66) for B, Eq. (51) for D
        q_BI, w_BI_B, q_DI = x[:8], x[8:14], x[14:]
        return np.concatenate(
            (
                pose_derivative(q_BI, w_BI_B),
                dual_velocity_derivative(M, f_B(t), w_BI_B),
                pose_derivative(q_DI, w_DI_D(t)),
            )
        )

    q_D0 = np.array([np.cos(0.2), 0.0, 0.0, np.sin(0.2)])
    x0 = np.concatenate(
        (
            dq_from_pose([1.0, 0.0, 0.0, 0.0], r_I=[1.0, -0.5, 0.2]),
            [0.2, -0.1, 0.3, 0.1, 0.2, -0.3],
            dq_from_pose(q_D0, r_I=[0.0, 0.3, -0.2]),
        )
    )
    sol = solve_ivp(rhs, (0.0, 3.0), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    assert sol.success

    def relative_state(t):
        x = sol.sol(t)
        q_BD = error_dual_quaternion(x[:8], x[14:])
        return q_BD, relative_dual_velocity(q_BD, x[8:14], w_DI_D(t))

    # Five-point central difference of the dense output: truncation h^4 |w^(5)| / 30 ~ 1e-13
    # for h = 1e-3; the integration error (~1e-12 at rtol = atol = 1e-12) divided by h bounds the
    # rest by ~1e-9 (measured: 4e-11). The derivatives are O(1).
    h = 1e-3
    for t in (0.5, 1.2, 2.0, 2.7):
        w = [relative_state(t + k * h)[1] for k in (-2, -1, 1, 2)]
        numerical = (w[0] - 8.0 * w[1] + 8.0 * w[2] - w[3]) / (12.0 * h)
        q_BD, w_BD_B = relative_state(t)
        analytic = relative_dual_velocity_derivative(
            M, f_B(t), q_BD, w_BD_B, w_DI_D(t), wdot_DI_D(t)
        )
        assert np.abs(analytic).max() > 0.1
        np.testing.assert_allclose(analytic, numerical, rtol=0.0, atol=1e-8)
