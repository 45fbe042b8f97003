"""Orbital elements (Table 2) and the target/desired frame kinematics of §3.3.2 (Eqs. 85-87)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dqdrake.algebra import DualQuaternion, dq_from_pose, dq_mul, six_to_dq
from dqdrake.dynamics import pose_derivative
from dqdrake.dynamics.environment import MU_EARTH, R_EARTH, gravity_acceleration, j2_acceleration
from dqdrake.orbit.elements import GEO, MOLNIYA, OrbitalElements
from dqdrake.orbit.target_frame import (
    desired_dual_acceleration,
    desired_dual_velocity,
    relative_dual_acceleration_in_parent,
    relative_dual_velocity_in_parent,
    target_angular_acceleration,
    target_angular_velocity,
    target_dual_acceleration,
    target_dual_velocity,
    target_frame_pose,
)


def test_molniya_state_has_the_table_2_geometry():
    r, v = MOLNIYA.to_state()
    a, e = MOLNIYA.semi_major_axis, 0.7
    # True anomaly 180 deg: the target starts at apogee, r = a (1 + e).
    assert np.linalg.norm(r) == pytest.approx(a * (1 + e), rel=1e-12)
    assert a * (1 - e) - R_EARTH == pytest.approx(813.2e3, rel=1e-12)
    # Vis-viva energy and the angular momentum direction (inclination, RAAN).
    energy = 0.5 * v @ v - MU_EARTH / np.linalg.norm(r)
    assert energy == pytest.approx(-MU_EARTH / (2 * a), rel=1e-12)
    h = np.cross(r, v)
    assert math.degrees(math.acos(h[2] / np.linalg.norm(h))) == pytest.approx(63.4, abs=1e-10)
    node = np.cross([0.0, 0.0, 1.0], h)
    assert math.degrees(math.atan2(node[1], node[0])) % 360 == pytest.approx(329.6, abs=1e-9)
    # Argument of perigee 270 deg and true anomaly 180 deg: argument of latitude 90 deg, the
    # northernmost point, where z / |r| = sin(i).
    assert r[2] / np.linalg.norm(r) == pytest.approx(math.sin(math.radians(63.4)), rel=1e-12)


def test_geo_is_circular_equatorial_with_a_one_sidereal_day_period():
    r, v = GEO.to_state()
    assert np.linalg.norm(r) == pytest.approx(R_EARTH + 35786e3)
    assert r[2] == 0.0 and v[2] == 0.0
    assert GEO.period() == pytest.approx(86164.0, rel=1e-4)


def test_bad_elements_are_rejected():
    with pytest.raises(ValueError, match="eccentricity"):
        OrbitalElements.from_perigee_altitude(800e3, 1.2, 0, 0, 0, 0)
    with pytest.raises(ValueError, match="perigee_altitude"):
        OrbitalElements.from_perigee_altitude(-1.0, 0.1, 0, 0, 0, 0)


def _propagate_target(t_final, t_eval):
    """The target under gravity + J2 (the translation of §3.3.2), tight tolerances."""

    def rhs(t, x):
        return np.concatenate((x[3:], gravity_acceleration(x[:3]) + j2_acceleration(x[:3])))

    r0, v0 = MOLNIYA.to_state()
    return solve_ivp(
        rhs,
        (0.0, t_final),
        np.concatenate((r0, v0)),
        method="DOP853",
        rtol=1e-12,
        atol=1e-6,
        dense_output=True,
        t_eval=t_eval,
    )


def _acceleration(x):
    return gravity_acceleration(x[:3]) + j2_acceleration(x[:3])


def test_target_frame_is_right_handed_with_i_along_r_and_k_along_h():
    r, v = MOLNIYA.to_state()
    q = DualQuaternion(target_frame_pose(r, v))
    R_IT = q.real.rotation_matrix()
    np.testing.assert_allclose(R_IT[:, 0], r / np.linalg.norm(r), atol=1e-15)
    np.testing.assert_allclose(
        R_IT[:, 2], np.cross(r, v) / np.linalg.norm(np.cross(r, v)), atol=1e-15
    )
    np.testing.assert_allclose(q.translation_in_parent(), r, rtol=1e-15)


def test_eq_85_is_the_derivative_of_the_orbital_angular_velocity():
    sol = _propagate_target(3000.0, None)
    h = 1.0
    for t in (500.0, 1500.0, 2900.0):
        x = sol.sol(t)
        fd = (
            target_angular_velocity(*np.split(sol.sol(t + h), 2))
            - target_angular_velocity(*np.split(sol.sol(t - h), 2))
        ) / (2 * h)
        alpha = target_angular_acceleration(x[:3], x[3:], _acceleration(x))
        # Central differences with h = 1 s on an orbit whose fastest time scale is ~1e3 s leave
        # a relative truncation error ~ (h / 1e3 s)^2 = 1e-6.
        np.testing.assert_allclose(alpha, fd, atol=1e-6 * np.linalg.norm(alpha) + 1e-18)


def test_target_dual_acceleration_is_the_derivative_of_its_dual_velocity():
    sol = _propagate_target(2000.0, None)
    h = 1.0
    for t in (300.0, 1700.0):
        x = sol.sol(t)
        fd = (
            target_dual_velocity(*np.split(sol.sol(t + h), 2))
            - target_dual_velocity(*np.split(sol.sol(t - h), 2))
        ) / (2 * h)
        wdot = target_dual_acceleration(x[:3], x[3:], _acceleration(x))
        np.testing.assert_allclose(wdot, fd, rtol=1e-5, atol=1e-9 * np.abs(wdot).max())


def _ellipse(t, n, ae=10.0, be=20.0):
    """A relative motion of D in T (position, velocity, acceleration, omega, alpha)."""
    c, s = math.cos(n * t), math.sin(n * t)
    r = np.array([ae * c, be * s, 0.0])
    v = np.array([-ae * n * s, be * n * c, 0.0])
    a = np.array([-ae * n * n * c, -be * n * n * s, 0.0])
    return r, v, a, np.array([0.0, 0.0, n]), np.zeros(3)


def test_eqs_86_87_match_the_composed_desired_pose():
    # D's pose in I is q_DI = q_TI q_DT; Eq. (86) must be its dual velocity (Eq. 50) and Eq. (87)
    # the derivative of Eq. (86). q_TI integrates Eq. (50) with w^T_T/I = q_TI* w^I q_TI.
    n = MOLNIYA.mean_motion()
    t_final = 1200.0
    sol_target = _propagate_target(t_final, None)

    def w_DT_T(t):
        r, v, _, om, _ = _ellipse(t, n)
        return relative_dual_velocity_in_parent(r, om, v)

    def rhs(t, y):
        # Eq. (50) in parent-frame form: dq_XY/dt = 1/2 w^Y_X/Y q_XY.
        x = sol_target.sol(t)
        w_TI_I = six_to_dq(target_dual_velocity(x[:3], x[3:]))
        return np.concatenate(
            (0.5 * dq_mul(w_TI_I, y[:8]), 0.5 * dq_mul(six_to_dq(w_DT_T(t)), y[8:]))
        )

    r0, v0 = MOLNIYA.to_state()
    q_DT0 = dq_from_pose([1.0, 0.0, 0.0, 0.0], r_I=_ellipse(0.0, n)[0])
    y0 = np.concatenate((target_frame_pose(r0, v0), q_DT0))
    sol = solve_ivp(
        rhs, (0, t_final), y0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True
    )

    def desired(t):
        y = sol.sol(t)
        x = sol_target.sol(t)
        q_TI, q_DT = y[:8], y[8:]
        q_DI = dq_mul(q_TI, q_DT)
        r, v, a, om, al = _ellipse(t, n)
        w_TI_I = target_dual_velocity(x[:3], x[3:])
        w_DT = relative_dual_velocity_in_parent(r, om, v)
        wdot_TI_I = target_dual_acceleration(x[:3], x[3:], _acceleration(x))
        wdot_DT = relative_dual_acceleration_in_parent(r, om, v, al, a)
        return (
            q_DI,
            desired_dual_velocity(q_DI, q_DT, w_TI_I, w_DT),
            desired_dual_acceleration(q_DI, q_DT, w_TI_I, w_DT, wdot_TI_I, wdot_DT),
        )

    h = 0.5
    for t in (200.0, 900.0):
        q_DI, w_DI_D, wdot_DI_D = desired(t)
        q_fd = (desired(t + h)[0] - desired(t - h)[0]) / (2 * h)
        np.testing.assert_allclose(pose_derivative(q_DI, w_DI_D), q_fd, atol=1e-7)
        w_fd = (desired(t + h)[1] - desired(t - h)[1]) / (2 * h)
        np.testing.assert_allclose(wdot_DI_D, w_fd, atol=1e-7)
