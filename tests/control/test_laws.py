"""The Chapter 3 control laws: closed forms and the Lyapunov functions of Theorems 1 and 2."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from section_3_3_1 import INERTIA, MASS, PROFILE

from dqdrake.algebra import (
    DualQuaternion,
    Quaternion,
    dq_circle,
    dual_inertia_matrix,
)
from dqdrake.control import (
    pose_error_feedback,
    velocity_feedback_dual_force,
    velocity_free_dual_force,
    velocity_free_filter_matrices,
)
from dqdrake.dynamics import pose_derivative, relative_dual_velocity_derivative, star6, swap6

M = dual_inertia_matrix(MASS, INERTIA)
Q_BD_0 = DualQuaternion.from_pose(
    Quaternion([0.3320, 0.4618, 0.1917, 0.7999]).normalized(), r_B=[20.0, 20.0, 10.0]
).as_array()
W_BD_0 = np.array([-0.1, 0.2, -0.3, 0.1, -0.2, 0.3])
ONE = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])


def test_pose_error_feedback_is_half_position_and_attitude_vector():
    # Proof of Theorem 1: vec(q*(q^s - 1^s)) = vec(1/2 r^B - eps q*) for a unit q_BD.
    q = Quaternion.from_euler321(0.4, -1.0, 2.5)
    r_B = np.array([3.0, -1.0, 0.5])
    term = pose_error_feedback(DualQuaternion.from_pose(q, r_B=r_B).as_array())
    np.testing.assert_allclose(term[:3], 0.5 * r_B, atol=1e-14)
    np.testing.assert_allclose(term[3:], q.vector, atol=1e-14)


def test_velocity_feedback_is_pure_pd_for_a_still_reference():
    # Remark 2: with w_D/I = 0 the law does not depend on M.
    w_BD = np.array([0.1, 0.2, 0.3, -1.0, 0.5, 0.2])
    f = velocity_feedback_dual_force(M, 0.2, 0.4, Q_BD_0, w_BD, np.zeros(6), np.zeros(6))
    other_M = dual_inertia_matrix(7.0, np.diag([2.0, 3.0, 4.0]))
    f_other = velocity_feedback_dual_force(
        other_M, 0.2, 0.4, Q_BD_0, w_BD, np.zeros(6), np.zeros(6)
    )
    np.testing.assert_allclose(f, f_other, atol=1e-15)
    np.testing.assert_allclose(f, -0.2 * pose_error_feedback(Q_BD_0) - 0.4 * swap6(w_BD))


def test_filter_output_is_kd_times_filter_state_derivative():
    kf, kd = 3.0, 0.7
    A, B, C, D = velocity_free_filter_matrices(kf, kd)
    rng = np.random.default_rng(0)
    x, u = rng.normal(size=8), rng.normal(size=8)
    np.testing.assert_allclose(C @ x + D @ u, kd * (A @ x + B @ u), atol=1e-14)
    with pytest.raises(ValueError, match="kf"):
        velocity_free_filter_matrices(0.0, kd)


def _lyapunov_feedback(q, w, kp):
    ws = swap6(w)
    return kp * dq_circle(q - ONE, q - ONE) + 0.5 * ws @ star6(M, ws)


def test_theorem_1_lyapunov_function_never_increases():
    kp, kd = 0.2, 0.4

    def rhs(t, x):
        q, w = x[:8], x[8:]
        w_DI, wdot_DI = PROFILE.dual_velocity(t), PROFILE.dual_acceleration(t)
        f = velocity_feedback_dual_force(M, kp, kd, q, w, w_DI, wdot_DI)
        return np.concatenate(
            (pose_derivative(q, w), relative_dual_velocity_derivative(M, f, q, w, w_DI, wdot_DI))
        )

    t = np.linspace(0.0, 60.0, 601)
    sol = solve_ivp(
        rhs, (0, 60), np.concatenate((Q_BD_0, W_BD_0)), t_eval=t, rtol=1e-11, atol=1e-11
    )
    V = np.array([_lyapunov_feedback(x[:8], x[8:], kp) for x in sol.y.T])
    # V' = -kd |w^s|^2 <= 0: allow integration noise of 1e-8 (V(0) ~ 1e2, rtol 1e-11).
    assert np.all(np.diff(V) <= 1e-8)
    assert V[-1] < 1e-2 * V[0]


def test_theorem_2_lyapunov_function_never_increases():
    kp, kd, kf = 0.2, 0.4, 1.0
    A, B, C, D = velocity_free_filter_matrices(kf, kd)

    def rhs(t, x):
        q, w, xp = x[:8], x[8:14], x[14:]
        w_DI, wdot_DI = PROFILE.dual_velocity(t), PROFILE.dual_acceleration(t)
        z = C @ xp + D @ q
        f = velocity_free_dual_force(M, kp, q, z, w_DI, wdot_DI)
        return np.concatenate(
            (
                pose_derivative(q, w),
                relative_dual_velocity_derivative(M, f, q, w, w_DI, wdot_DI),
                A @ xp + B @ q,
            )
        )

    def V(x):
        # Theorem 2: V = V_1 + 2 x_sp o (P * x_sp), x_sp = x_p', P = kd B^-T (Remark 3).
        q, w, xp = x[:8], x[8:14], x[14:]
        x_sp = A @ xp + B @ q
        return _lyapunov_feedback(q, w, kp) + 2.0 * x_sp @ ((kd / kf) * x_sp)

    t = np.linspace(0.0, 60.0, 601)
    x0 = np.concatenate((Q_BD_0, W_BD_0, np.zeros(8)))
    sol = solve_ivp(rhs, (0, 60), x0, t_eval=t, rtol=1e-11, atol=1e-11)
    values = np.array([V(x) for x in sol.y.T])
    assert np.all(np.diff(values) <= 1e-8)
    assert values[-1] < 1e-2 * values[0]


def test_velocity_free_damping_dissipates_like_velocity_feedback():
    # With z = kd q_BD' (the filter's limit as kf -> inf), the damping term of Eq. (82) does
    # power (w^B_B/D)^s o (-2 vec(q* z^s)) = -2 (q w) o z = -4 kd |q_BD'|^2 <= 0 (Lemma 33,
    # as in the proof of Theorem 2, with q w = 2 q_BD').
    w_DI, wdot_DI = PROFILE.dual_velocity(1.0), PROFILE.dual_acceleration(1.0)
    rng = np.random.default_rng(3)
    for _ in range(20):
        w_BD = rng.normal(size=6)
        q_dot = pose_derivative(Q_BD_0, w_BD)
        z = 0.4 * q_dot
        damping = velocity_free_dual_force(M, 0.2, Q_BD_0, z, w_DI, wdot_DI) - (
            velocity_free_dual_force(M, 0.2, Q_BD_0, np.zeros(8), w_DI, wdot_DI)
        )
        np.testing.assert_allclose(swap6(w_BD) @ damping, -4 * 0.4 * q_dot @ q_dot, rtol=1e-12)
