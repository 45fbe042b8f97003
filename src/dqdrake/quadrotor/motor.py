"""The BLDC motor/propeller of §II-B as plain functions (vectorised over the four rotors).

The seed's Eq. (5), I_r omega_j' = f_1(u_j - K omega_j) - B omega_j - f_4(omega_j), has a
sensitivity f_1 that differs when the motor accelerates and when it decelerates (its PWM
drive brakes less than it drives); linearised, the rotor speed is a first-order system from
the duty u_j to omega_j with a pole per direction::

    omega_j' = (omega_ss(u_j) - omega_j) / tau,   tau = tau_up if omega_ss(u_j) > omega_j
                                                  else tau_down,
    omega_ss(u) = omega_max u,  u in [0, 1] (a PWM duty).

The thrust and the drag torque are linearised around the hover speed omega_0 (Eq. 8):
T_j = T_0 + n (omega_j - omega_0) with T_0 = m g / 4, and delta_j = c T_j.

In the MultibodyPlant the rotor is a body: the motor applies the torque tau_m,j on it (and
-tau_m,j on the airframe), the air applies -delta_j. The torque that gives the first-order
response above is tau_m = I_r omega' + delta (Eq. 7 solved for the motor torque); in steady
state tau_m = delta, the reaction torque Q_j of §II-B.
"""

from __future__ import annotations

import numpy as np

from dqdrake.quadrotor.parameters import QuadrotorParameters


def steady_state_speed(p: QuadrotorParameters, u: np.ndarray) -> np.ndarray:
    """omega_ss(u) = omega_max u, with the duty limited to the physical PWM range [0, 1]."""
    return p.omega_max * np.clip(np.asarray(u, dtype=float), 0.0, 1.0)


def duty_for_speed(p: QuadrotorParameters, omega: np.ndarray) -> np.ndarray:
    """The duty whose steady speed is omega (the inverse of :func:`steady_state_speed`)."""
    return np.asarray(omega, dtype=float) / p.omega_max


def time_constants(p: QuadrotorParameters, u: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """tau_up where the rotor accelerates (omega_ss(u) > omega), tau_down elsewhere."""
    return np.where(steady_state_speed(p, u) > omega, p.tau_up, p.tau_down)


def speed_derivative(p: QuadrotorParameters, u: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """omega_j' of the linearised Eq. (5): (omega_ss(u_j) - omega_j) / tau."""
    omega = np.asarray(omega, dtype=float)
    return (steady_state_speed(p, u) - omega) / time_constants(p, u, omega)


def thrust(p: QuadrotorParameters, omega: np.ndarray) -> np.ndarray:
    """T_j = T_0 + n (omega_j - omega_0), Eq. (8) around the hover point."""
    return p.T_0 + p.n * (np.asarray(omega, dtype=float) - p.omega_0)


def drag_torque(p: QuadrotorParameters, omega: np.ndarray) -> np.ndarray:
    """delta_j = c T_j (Eq. 8, linear approximation), opposing the rotor's spin."""
    return p.c * thrust(p, omega)


def motor_torque(p: QuadrotorParameters, u: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """tau_m,j = I_r omega_j' + delta_j (Eq. 7): the torque of the motor on its rotor."""
    return p.rotor_inertia * speed_derivative(p, u, omega) + drag_torque(p, omega)


def speed_for_thrust(p: QuadrotorParameters, T: np.ndarray) -> np.ndarray:
    """The rotor speed giving thrust T (the inverse of Eq. 8)."""
    return p.omega_0 + (np.asarray(T, dtype=float) - p.T_0) / p.n


def duty_for_thrust(p: QuadrotorParameters, T: np.ndarray) -> np.ndarray:
    """The duty whose steady rotor speed gives thrust T: affine, u = u_T0 + T / (n omega_max)."""
    return duty_for_speed(p, speed_for_thrust(p, T))


def step_response(
    p: QuadrotorParameters, omega_start: float, omega_end: float, t: np.ndarray
) -> np.ndarray:
    """Closed-form omega(t) after a duty step from steady omega_start to omega_ss = omega_end:
    an exponential with tau_up (speeding up) or tau_down (slowing down)."""
    tau = p.tau_up if omega_end > omega_start else p.tau_down
    return omega_end + (omega_start - omega_end) * np.exp(-np.asarray(t, dtype=float) / tau)
