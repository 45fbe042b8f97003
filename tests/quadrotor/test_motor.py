"""The BLDC motor model (§II-B): asymmetric first-order speed response, linearised thrust and
drag (Eq. 8), and the two time constants measured on the MultibodyPlant motor bench."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dqdrake.quadrotor import motor
from dqdrake.quadrotor.motor_bench import measured_time_constant, motor_step_response
from dqdrake.quadrotor.parameters import QuadrotorParameters

P = QuadrotorParameters()


def test_hover_point_of_the_linearisation():
    assert motor.thrust(P, P.omega_0) == pytest.approx(P.mass * P.g / 4, rel=1e-12)
    assert motor.drag_torque(P, P.omega_0) == pytest.approx(P.c * P.mass * P.g / 4, rel=1e-12)
    # n is the slope: a finite difference of Eq. (8).
    h = 1.0
    slope = (motor.thrust(P, P.omega_0 + h) - motor.thrust(P, P.omega_0 - h)) / (2 * h)
    assert slope == pytest.approx(P.n, rel=1e-9)
    assert motor.thrust(P, P.omega_min) == pytest.approx(0.0, abs=1e-12)
    assert motor.duty_for_thrust(P, P.T_0) == pytest.approx(P.u_0, rel=1e-12)


def test_time_constant_depends_on_direction_only():
    omega = np.full(4, P.omega_0)
    u = np.array([P.u_0 + 0.1, P.u_0 - 0.1, P.u_0 + 0.01, P.u_0 - 0.01])
    np.testing.assert_array_equal(
        motor.time_constants(P, u, omega), [P.tau_up, P.tau_down, P.tau_up, P.tau_down]
    )


def test_in_steady_state_the_motor_torque_is_the_drag_torque():
    omega = np.array([400.0, 560.0, 700.0, 900.0])
    u = motor.duty_for_speed(P, omega)
    np.testing.assert_allclose(motor.speed_derivative(P, u, omega), 0.0, atol=1e-9)
    np.testing.assert_allclose(motor.motor_torque(P, u, omega), motor.drag_torque(P, omega))


@pytest.mark.parametrize("omega_end", [700.0, 420.0])
def test_closed_form_step_matches_integrated_model(omega_end):
    # Independent reference: integrate omega' = speed_derivative with scipy.
    u = motor.duty_for_speed(P, omega_end)
    t = np.linspace(0.0, 0.3, 31)
    sol = solve_ivp(
        lambda _, w: motor.speed_derivative(P, u, w),
        (0.0, 0.3),
        [P.omega_0],
        t_eval=t,
        rtol=1e-10,
        atol=1e-8,
    )
    np.testing.assert_allclose(sol.y[0], motor.step_response(P, P.omega_0, omega_end, t), rtol=1e-7)


def test_duty_is_limited_to_the_pwm_range():
    np.testing.assert_allclose(
        motor.steady_state_speed(P, np.array([-0.5, 1.5])), [0.0, P.omega_max]
    )


def test_plant_step_response_shows_the_two_time_constants():
    """Duty step up from hover and back down on the welded motor bench; the 63.2 % times of
    the simulated rotor speed are tau_up and tau_down (to 0.1 %: the airframe is welded, so
    the only difference from the first-order model is integration error)."""
    high = 700.0
    t, up = motor_step_response(P, P.omega_0, high)
    _, down = motor_step_response(P, high, P.omega_0)
    tau_up = measured_time_constant(t, up[:, 0], high)
    tau_down = measured_time_constant(t, down[:, 0], P.omega_0)
    assert tau_up == pytest.approx(P.tau_up, rel=1e-3)
    assert tau_down == pytest.approx(P.tau_down, rel=1e-3)
    assert tau_down / tau_up == pytest.approx(P.tau_down / P.tau_up, rel=2e-3)
    # All four rotors alike, and the speed reaches the duty's steady speed.
    np.testing.assert_allclose(up, up[:, [0]].repeat(4, axis=1), rtol=1e-9)
    assert up[-1, 0] == pytest.approx(high, rel=1e-4)
