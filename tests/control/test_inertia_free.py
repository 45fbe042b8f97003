"""Theorem 3 (Eqs. 158-166): the adaptive law's Lyapunov function (164) never increases."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dqdrake.algebra import (
    DualQuaternion,
    Quaternion,
    dq_circle,
    dual_inertia_from_vector,
    dual_inertia_matrix,
    vectorize_dual_inertia,
)
from dqdrake.control import SinusoidalDualVelocity
from dqdrake.control.inertia_free import (
    EnvironmentModel,
    InertiaFreeGains,
    adaptation_rates,
    inertia_free_dual_force,
    pose_error_feedback_rate,
)
from dqdrake.control.laws import pose_error_feedback
from dqdrake.dynamics import (
    desired_velocity_in_body,
    pose_derivative,
    relative_dual_velocity_derivative,
    star6,
    swap6,
)

I3 = np.eye(3)
GAINS = InertiaFreeGains(
    K_r=0.1 * I3,
    K_q=0.25 * I3,
    K_v=15 * I3,
    K_omega=15 * I3,
    K_i=100 * np.eye(7),
    K_f=0.8 * I3,
    K_tau=0.8 * I3,
)
M = dual_inertia_matrix(100.0, [[22, 0.2, 0.5], [0.2, 20, 0.4], [0.5, 0.4, 23]])
F_D = np.full(6, 0.005)
PROFILE = SinusoidalDualVelocity(
    omega_amplitude=np.array([0.01, 0.02, 0.03]),
    omega_frequency=np.full(3, 0.01),
    omega_phase=np.radians([0.0, 45.0, 90.0]),
    v_amplitude=-np.array([0.1, 0.2, 0.3]),
    v_frequency=np.full(3, 0.01),
    v_phase=np.radians([30.0, 60.0, 90.0]),
)
NO_GRAVITY = EnvironmentModel(gravity=False, j2=False, gravity_gradient=False)
Q_BD_0 = DualQuaternion.from_pose(
    Quaternion([0.3320, 0.4618, 0.1917, 0.7999]).normalized(), r_B=[2.0, 2.0, 2.0]
).as_array()
ONE = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])
DUMMY_Q, DUMMY_R = np.array([1.0, 0, 0, 0]), np.array([7e6, 0, 0])


def test_pose_error_feedback_rate_is_the_time_derivative():
    w = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    h = 1e-6
    q_plus = Q_BD_0 + h * pose_derivative(Q_BD_0, w)
    q_minus = Q_BD_0 - h * pose_derivative(Q_BD_0, w)
    fd = (pose_error_feedback(q_plus) - pose_error_feedback(q_minus)) / (2 * h)
    np.testing.assert_allclose(pose_error_feedback_rate(Q_BD_0, w), fd, atol=1e-8)


def _closed_loop(t, x):
    q, w_BD, v_hat, f_hat = x[:8], x[8:14], x[14:21], x[21:27]
    w_DI, wdot_DI = PROFILE.dual_velocity(t), PROFILE.dual_acceleration(t)
    w_BI = w_BD + desired_velocity_in_body(q, w_DI)
    f_c = inertia_free_dual_force(
        dual_inertia_from_vector(v_hat),
        f_hat,
        GAINS,
        NO_GRAVITY,
        q,
        w_BI,
        w_DI,
        wdot_DI,
        DUMMY_Q,
        DUMMY_R,
    )
    dv, df = adaptation_rates(GAINS, NO_GRAVITY, q, w_BI, w_DI, wdot_DI, DUMMY_Q, DUMMY_R)
    return np.concatenate(
        (
            pose_derivative(q, w_BD),
            relative_dual_velocity_derivative(M, f_c + F_D, q, w_BD, w_DI, wdot_DI),
            dv,
            df,
        )
    )


def _lyapunov(x):
    q, w_BD, v_hat, f_hat = x[:8], x[8:14], x[14:21], x[21:27]
    s = w_BD + swap6(GAINS.Kp @ pose_error_feedback(q))
    dv = v_hat - vectorize_dual_inertia(M)
    df = f_hat - F_D
    Kj_inv = np.linalg.inv(GAINS.Kj)
    return (
        dq_circle(q - ONE, q - ONE)
        + 0.5 * swap6(s) @ star6(M, swap6(s))
        + 0.5 * dv @ np.linalg.solve(GAINS.K_i, dv)
        + 0.5 * df @ Kj_inv @ df
    )


def test_theorem_3_lyapunov_function_never_increases():
    x0 = np.concatenate((Q_BD_0, np.full(6, 0.1), np.zeros(7), np.zeros(6)))
    t = np.linspace(0.0, 200.0, 801)
    sol = solve_ivp(_closed_loop, (0, 200.0), x0, t_eval=t, method="DOP853", rtol=1e-10, atol=1e-10)
    assert sol.success
    V = np.array([_lyapunov(x) for x in sol.y.T])
    # V(0) = 69, dominated by the unknown mass (m^2 / 2 K_i = 50); integration noise is
    # ~1e-10 relative. Measured V(200 s) = 34: the mass estimate is still rising.
    assert np.all(np.diff(V) <= 1e-7 * V[0])
    assert V[-1] < 0.6 * V[0]


def test_gains_must_be_positive_definite():
    with pytest.raises(ValueError, match="K_v"):
        InertiaFreeGains(K_r=I3, K_q=I3, K_v=-I3, K_omega=I3, K_i=np.eye(7), K_f=I3, K_tau=I3)


def test_theorem_3_lyapunov_with_the_gravitational_terms():
    # D held still 7000 km from Earth's centre (w_D/I = 0): gravity, J2 and gravity gradient act
    # on B with the true M and are estimated through M_hat. V must still never increase; this
    # checks the gravity-gradient term of Eq. (160) (3 mu r / |r|^5, re-derived).
    from dqdrake.algebra import dq_from_pose, dq_mul, dq_translation_in_parent
    from dqdrake.dynamics.environment import environment_dual_force

    q_DI = dq_from_pose([1.0, 0.0, 0.0, 0.0], r_I=[7.0e6, 1.0e5, -2.0e5])
    model = EnvironmentModel()
    zero = np.zeros(6)

    def rhs(t, x):
        q, w_BD, v_hat, f_hat = x[:8], x[8:14], x[14:21], x[21:27]
        q_BI = dq_mul(q_DI, q)
        r_I = dq_translation_in_parent(q_BI)
        args = (q, w_BD, zero, zero, q_BI[:4] / np.linalg.norm(q_BI[:4]), r_I)
        f_c = inertia_free_dual_force(dual_inertia_from_vector(v_hat), f_hat, GAINS, model, *args)
        dv, df = adaptation_rates(GAINS, model, *args)
        f_env = environment_dual_force(M, args[4], r_I, f_d=F_D)
        return np.concatenate(
            (
                pose_derivative(q, w_BD),
                relative_dual_velocity_derivative(M, f_c + f_env, q, w_BD, zero, zero),
                dv,
                df,
            )
        )

    # Start with the true mass so the test isolates the gravity-gradient and J2 adaptation terms.
    v0 = vectorize_dual_inertia(M) * np.array([0.5, 0, 0, 0.5, 0, 0.5, 1.0])
    x0 = np.concatenate((Q_BD_0, np.full(6, 0.05), v0, np.zeros(6)))
    t = np.linspace(0.0, 100.0, 401)
    sol = solve_ivp(rhs, (0, 100.0), x0, t_eval=t, method="DOP853", rtol=1e-11, atol=1e-11)
    assert sol.success
    V = np.array([_lyapunov(x) for x in sol.y.T])
    assert np.all(np.diff(V) <= 1e-7 * V[0])


def test_adaptation_regressors_match_the_terms_they_cancel():
    # Eq. (160) cancels the M-dependent terms of V' with h (Eq. 160's definition
    # a o (M * b) = h(a, b)^T v(M)) through Lemmas 37, 39, 55:
    #   s^s o (w x (M * w^s)) = h((s x w)^s, w^s)^T v(M)            (first term)
    #   s^s o (c x (M * r^s)) = h((s x c)^s, r^s)^T v(M), c = 3 mu r / |r|^5 (gravity gradient)
    from dqdrake.algebra import dq_swap, h, six_to_dq
    from dqdrake.dynamics import cross6

    rng = np.random.default_rng(7)
    for _ in range(20):
        s, w = rng.normal(size=6), rng.normal(size=6)
        r = rng.normal(size=3) * 7e6
        c = np.concatenate((3.0 * 398600.4418e9 * r / np.linalg.norm(r) ** 5, np.zeros(3)))
        r6 = np.concatenate((r, np.zeros(3)))
        v = vectorize_dual_inertia(M)
        for a, b in ((w, w), (c, r6)):
            lhs = swap6(s) @ cross6(a, star6(M, swap6(b)))
            rhs = h(dq_swap(six_to_dq(cross6(s, a))), dq_swap(six_to_dq(b))) @ v
            np.testing.assert_allclose(lhs, rhs, rtol=1e-10, atol=1e-12 * abs(lhs))
