"""A motor bench: the quadrotor station with its airframe welded to the world, one duty step
on all four motors, and the time constant measured from the simulated rotor speed."""

from __future__ import annotations

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from dqdrake.quadrotor.motor import duty_for_speed
from dqdrake.quadrotor.parameters import N_ROTORS, QuadrotorParameters
from dqdrake.quadrotor.station import QuadrotorInitialState, QuadrotorStation


def motor_step_response(
    p: QuadrotorParameters,
    omega_start: float,
    omega_end: float,
    duration: float = 0.4,
    log_period: float = 2e-4,
) -> tuple[np.ndarray, np.ndarray]:
    """(t, omega (N, 4)): the rotors from steady omega_start, the duty stepped at t = 0 to the
    duty whose steady speed is omega_end, simulated through the MultibodyPlant."""
    builder = DiagramBuilder()
    start = QuadrotorInitialState(rotor_speed=np.full(N_ROTORS, omega_start))
    station = builder.AddNamedSystem("station", QuadrotorStation(p, start, fixed_base=True))
    u = np.full((N_ROTORS, 2), duty_for_speed(p, omega_end))
    duty = builder.AddNamedSystem(
        "duty", TrajectorySource(PiecewisePolynomial.ZeroOrderHold([0.0, duration + 1.0], u))
    )
    builder.Connect(duty.get_output_port(), station.GetInputPort("duty"))
    log = LogVectorOutput(station.GetOutputPort("rotor_speed"), builder, log_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-7)
    simulator.AdvanceTo(duration)
    data = log.FindLog(simulator.get_context())
    return data.sample_times().copy(), data.data().T.copy()


def measured_time_constant(t: np.ndarray, omega: np.ndarray, final: float) -> float:
    """The time at which a step response from omega[0] covers 1 - 1/e of its change to
    ``final`` (linear interpolation between samples): a first-order response's time constant."""
    start, end = omega[0], final
    fraction = (omega - start) / (end - start)
    k = int(np.argmax(fraction >= 1.0 - np.exp(-1.0)))
    f0, f1 = fraction[k - 1], fraction[k]
    return float(t[k - 1] + (1.0 - np.exp(-1.0) - f0) / (f1 - f0) * (t[k] - t[k - 1]))
