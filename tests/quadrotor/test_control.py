"""The controller's functional core (§III) against geometric references: Eqs. (21)-(27), (32),
the Euler-angle error, and the fixed eigenaxis of equal axis dynamics on an ideal rigid body."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from dqdrake.algebra import quat_exp, quat_mul, quat_to_rotation
from dqdrake.quadrotor import control_law as control
from dqdrake.quadrotor.scenario.metrics import (
    axis_deviation,
    eigenaxis_errors,
    total_rotation_angle,
)

E_Z = np.array([0.0, 0.0, 1.0])
vectors = st.tuples(*[st.floats(-5.0, 5.0)] * 3).map(np.array)
quaternions = (
    st.tuples(*[st.floats(-1.0, 1.0)] * 4)
    .filter(lambda q: np.linalg.norm(q) > 0.1)
    .map(lambda q: np.array(q) / np.linalg.norm(q))
)
angles = st.floats(-math.pi, math.pi)


@given(a=vectors)
def test_tilt_quaternion_turns_the_thrust_axis_onto_t(a):
    t = control.target_acceleration_vector(a, 9.81)
    Q_t = control.tilt_quaternion(t)
    assert np.linalg.norm(Q_t) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(quat_to_rotation(Q_t) @ E_Z, t / np.linalg.norm(t), atol=1e-12)
    # Eq. (22): angle alpha = arccos(t_z / |t|) about a horizontal axis (no heading part).
    assert 2 * math.acos(min(1.0, Q_t[0])) == pytest.approx(
        math.acos(t[2] / np.linalg.norm(t)), abs=1e-7
    )
    assert Q_t[3] == 0.0


def test_tilt_toward_plus_x_is_a_positive_pitch():
    # t = [g, 0, g]: 45 deg about +J (K_B leans toward +I).
    Q_t = control.tilt_quaternion([9.81, 0.0, 9.81])
    np.testing.assert_allclose(
        Q_t, [math.cos(math.pi / 8), 0, math.sin(math.pi / 8), 0], atol=1e-15
    )


@given(psi=angles)
def test_yaw_quaternion_turns_the_heading(psi):
    R = quat_to_rotation(control.yaw_quaternion(psi))
    np.testing.assert_allclose(R @ [1.0, 0.0, 0.0], [math.cos(psi), math.sin(psi), 0.0], atol=1e-12)
    np.testing.assert_allclose(R @ E_Z, E_Z, atol=1e-12)


@given(a=vectors, psi=angles)
def test_compositions_of_eq_24(a, psi):
    t = control.target_acceleration_vector(a, 9.81)
    t_hat = t / np.linalg.norm(t)
    R_tilt_first = quat_to_rotation(control.desired_attitude(t, psi, "tilt_first"))
    R_heading_first = quat_to_rotation(control.desired_attitude(t, psi, "heading_first"))
    R_psi = quat_to_rotation(control.yaw_quaternion(psi))
    # Tilt first: the thrust axis is t in I. Heading first: t read in the heading frame.
    np.testing.assert_allclose(R_tilt_first @ E_Z, t_hat, atol=1e-12)
    np.testing.assert_allclose(R_heading_first @ E_Z, R_psi @ t_hat, atol=1e-12)


@given(a=vectors, q=quaternions)
def test_thrust_laws(a, q):
    m = 1.2
    t = control.target_acceleration_vector(a, 9.81)
    assert control.thrust_magnitude(m, t) == pytest.approx(m * np.linalg.norm(t))
    cos_beta = (quat_to_rotation(q) @ E_Z)[2]
    assert control.thrust_axis_cosine(q) == pytest.approx(cos_beta, abs=1e-12)
    T = control.thrust_vertical(m, t, q)
    if cos_beta > 1e-3:
        # Eq. (26): the vertical component of the actual thrust is m (g + z'').
        assert T * cos_beta == pytest.approx(m * t[2], rel=1e-9)
    elif cos_beta <= 0.0:
        assert T == pytest.approx(control.thrust_magnitude(m, t))


@given(q=quaternions, q_d=quaternions)
def test_error_quaternion_reaches_the_target_on_the_shortest_path(q, q_d):
    Q_e = control.error_quaternion(q, q_d)
    assert Q_e[0] >= 0.0
    # Q Q_e = Q_d up to sign (the same attitude), Eq. (27).
    product = quat_mul(q, Q_e)
    assert min(np.linalg.norm(product - q_d), np.linalg.norm(product + q_d)) < 1e-12
    # The error angle is the geodesic distance 2 arccos |<q, q_d>| <= pi.
    a = control.eigenaxis_error(Q_e)
    assert np.linalg.norm(a) == pytest.approx(2 * math.acos(min(1.0, abs(q @ q_d))), abs=1e-7)
    assert np.linalg.norm(a) <= math.pi + 1e-12


@given(q=quaternions, q_d=quaternions)
def test_eigenaxis_error_is_the_body_rotation_vector_to_the_target(q, q_d):
    # Eq. (32): rotating B by alpha about e (in B) lands on Q_d.
    a = control.eigenaxis_error(control.error_quaternion(q, q_d))
    reached = quat_mul(q, quat_exp(a / 2))
    assert min(np.linalg.norm(reached - q_d), np.linalg.norm(reached + q_d)) < 1e-9


def test_euler_error_agrees_with_eigenaxis_error_to_first_order_only():
    rng = np.random.default_rng(0)
    q = np.array([1.0, 0, 0, 0])
    small = quat_exp(rng.normal(scale=1e-4, size=3))
    np.testing.assert_allclose(
        control.euler_angle_error(q, small), control.attitude_error(q, small), atol=1e-7
    )
    large = control.desired_attitude([5.0, 3.0, 9.81], math.radians(150.0))
    difference = control.euler_angle_error(q, large) - control.attitude_error(q, large)
    assert np.linalg.norm(difference) > 0.3


def test_euler_error_wraps_the_heading():
    q = control.yaw_quaternion(math.radians(170.0))
    q_d = control.yaw_quaternion(math.radians(-170.0))
    np.testing.assert_allclose(
        control.euler_angle_error(q, q_d), [0, 0, math.radians(20.0)], atol=1e-9
    )


@given(omega=vectors, h=st.floats(-0.05, 0.05))
def test_moment_command_cancels_euler_and_rotor_coupling(omega, h):
    J = np.diag([0.013, 0.013, 0.023])
    omega_dot_c = np.array([0.3, -1.0, 2.0])
    h_r = np.array([0.0, 0.0, h])
    M = control.moment_command(J, omega_dot_c, omega, h_r)
    # Euler's equation with the rotor momentum (Eqs. 2, 12) then gives omega' = omega'_c.
    omega_dot = np.linalg.solve(J, M - np.cross(omega, J @ omega + h_r))
    np.testing.assert_allclose(omega_dot, omega_dot_c, atol=1e-9)


def _rigid_body_run(J, compensate, kind="eigenaxis"):
    """A rigid body (no actuators) under the axis PD: Euler's equations + Eq. (28)."""
    Q_d = control.desired_attitude([5.0, 3.0, 9.81], math.radians(150.0))
    kp, kd = np.full(3, 2.25), np.full(3, 3.0)

    def f(_, x):
        q, omega = x[:4] / np.linalg.norm(x[:4]), x[4:]
        omega_dot_c = control.axis_pd(control.attitude_error(q, Q_d, kind), omega, kp, kd)
        M = control.moment_command(J, omega_dot_c, omega, np.zeros(3) if compensate else None)
        omega_dot = np.linalg.solve(J, M - np.cross(omega, J @ omega))
        return np.concatenate((0.5 * quat_mul(q, np.concatenate(([0.0], omega))), omega_dot))

    t = np.linspace(0.0, 6.0, 601)
    sol = solve_ivp(f, (0.0, 6.0), [1, 0, 0, 0, 0, 0, 0], t_eval=t, rtol=1e-10, atol=1e-12)
    q = sol.y[:4].T / np.linalg.norm(sol.y[:4].T, axis=1, keepdims=True)
    a = eigenaxis_errors(q, np.tile(Q_d, (len(t), 1)))
    alpha = np.linalg.norm(a, axis=1)
    end = int(np.argmax(alpha < math.radians(1.0)))
    return (
        math.degrees(axis_deviation(a[:end]).max()),
        math.degrees(total_rotation_angle(t, sol.y[4:].T)),
        math.degrees(alpha[0] - alpha[-1]),
    )


def test_equal_axis_dynamics_keep_the_eigenaxis_fixed_on_a_rigid_body():
    """§III-D: with the same kp, kd per unit inertia and Euler's coupling cancelled, the
    body turns about the initial eigenaxis (to integration accuracy) and travels only the
    error angle it removes; with the coupling of unequal inertia left in, the axis wanders."""
    J = np.diag([0.013, 0.013, 0.023])
    deviation, travelled, removed = _rigid_body_run(J, compensate=True)
    assert deviation < 1e-4
    # (to the trapezoidal rule's error on 10 ms samples, ~2e-5)
    assert travelled == pytest.approx(removed, rel=1e-4)
    deviation, _, _ = _rigid_body_run(J, compensate=False)
    assert deviation > 2.0
    deviation, euler_travelled, _ = _rigid_body_run(J, compensate=True, kind="euler")
    assert deviation > 10.0 and euler_travelled > travelled + 5.0
