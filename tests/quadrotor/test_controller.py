"""The flight computer's systems: the law's outputs against the functional core, and the
yaw prefilter on the welded motor bench, where the airframe's reaction torques are measured."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from dqdrake.quadrotor import control_law as control
from dqdrake.quadrotor.controller import AttitudePositionControl, ControlLaw
from dqdrake.quadrotor.flight_computer import QuadrotorFlightComputer, add_wrench_to_duty
from dqdrake.quadrotor.motor import duty_for_thrust
from dqdrake.quadrotor.parameters import QuadrotorParameters
from dqdrake.quadrotor.station import QuadrotorStation

P = QuadrotorParameters()


def _fix(system, q_BI, r, omega_B, v, reference, rotor_speed):
    context = system.CreateDefaultContext()
    system.GetInputPort("body_state").FixValue(context, np.concatenate((q_BI, r, omega_B, v)))
    system.GetInputPort("reference").FixValue(context, reference)
    system.GetInputPort("rotor_speed").FixValue(context, rotor_speed)
    return context


def test_law_outputs_follow_the_equations():
    law = ControlLaw(thrust_law="vertical", composition="heading_first")
    system = AttitudePositionControl(law, P)
    q = control.desired_attitude([1.0, -2.0, 9.0], 0.4)
    r, v, omega = np.array([0.5, 0.2, 1.1]), np.array([0.1, 0.0, -0.3]), np.array([0.2, -0.1, 0.5])
    reference = np.array([1.0, 0.0, 1.0, 0, 0, 0, 0, 0, 0, 1.2])
    rotor_speed = np.array([600.0, 550.0, 580.0, 540.0])
    context = _fix(system, q, r, omega, v, reference, rotor_speed)
    a = control.position_loop(
        r, v, reference[0:3], reference[3:6], reference[6:9], law.kp_position, law.kd_position
    )
    t = control.target_acceleration_vector(a, P.g)
    Q_d = control.desired_attitude(t, 1.2, "heading_first")
    np.testing.assert_allclose(system.GetOutputPort("desired_attitude").Eval(context), Q_d)
    error = control.eigenaxis_error(control.error_quaternion(q, Q_d))
    np.testing.assert_allclose(system.GetOutputPort("attitude_error").Eval(context), error)
    M = control.moment_command(
        P.J,
        control.axis_pd(error, omega, law.kp_attitude, law.kd_attitude),
        omega,
        control.rotor_angular_momentum(P.rotor_inertia, rotor_speed),
    )
    wrench = system.GetOutputPort("wrench_command").Eval(context)
    np.testing.assert_allclose(wrench, [control.thrust_vertical(P.mass, t, q), *M])


def test_hover_commands_the_hover_duty():
    system = QuadrotorFlightComputer(ControlLaw(), P)
    reference = np.array([0.0, 0.0, 1.0, 0, 0, 0, 0, 0, 0, 0.0])
    context = _fix(
        system, [1.0, 0, 0, 0], [0, 0, 1.0], np.zeros(3), np.zeros(3), reference, np.full(4, 560.0)
    )
    np.testing.assert_allclose(system.GetOutputPort("thrust_command").Eval(context), P.T_0)
    np.testing.assert_allclose(system.GetOutputPort("duty").Eval(context), P.u_0, rtol=1e-12)
    assert duty_for_thrust(P, P.T_0) == pytest.approx(P.u_0)


def _airframe_torque(p, yaw_reaction_compensation, wrench, times):
    """The rotors' moment on the welded airframe (minus the weld's reaction torque) at
    ``times`` after the wrench command steps from hover to ``wrench``."""
    builder = DiagramBuilder()
    quad = builder.AddNamedSystem("quadrotor", QuadrotorStation(p, fixed_base=True))
    wrench_in, duty, _ = add_wrench_to_duty(builder, p, yaw_reaction_compensation)
    source = builder.AddNamedSystem("wrench", ConstantVectorSource(wrench))
    builder.Connect(source.get_output_port(), wrench_in)
    builder.Connect(duty, quad.GetInputPort("duty"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_context()
    simulator.get_mutable_integrator().set_target_accuracy(1e-7)
    plant = quad.plant
    plant_context = plant.GetMyContextFromRoot(context)
    weld = int(plant.GetJointByName("world_welds_to_airframe").index())
    torques = []
    for t in times:
        simulator.AdvanceTo(t)
        reaction = plant.get_reaction_forces_output_port().Eval(plant_context)[weld]
        torques.append(-reaction.rotational())
    return np.array(torques)


def test_yaw_prefilter_gives_every_axis_the_same_motor_lag():
    """Symmetric motors (tau_up = tau_down = tau) so that the closed forms are exact. The roll
    moment follows its command through the motor lag, M_x (1 - exp(-t/tau)). Without the
    prefilter the rotors' acceleration adds a lead to the yaw moment, (1 + k s)/(1 + tau s)
    with k = I_r / (c n): M_z (1 + (k - tau)/tau exp(-t/tau)), a kick of k/tau = 3 times the
    command; with it, M_z (1 - exp(-t/tau)) like roll."""
    tau = 0.05
    p = dc.replace(P, tau_up=tau, tau_down=tau)
    k = p.yaw_reaction_time_constant
    M_x, M_z = 0.05, 0.02
    wrench = np.array([P.mass * P.g, M_x, 0.0, M_z])
    times = np.array([0.005, 0.02, 0.05, 0.1, 0.2, 0.4])
    lag = 1.0 - np.exp(-times / tau)
    with_prefilter = _airframe_torque(p, True, wrench, times)
    np.testing.assert_allclose(with_prefilter[:, 0], M_x * lag, rtol=1e-5)
    np.testing.assert_allclose(with_prefilter[:, 1], 0.0, atol=1e-9)
    np.testing.assert_allclose(with_prefilter[:, 2], M_z * lag, rtol=1e-5)
    without = _airframe_torque(p, False, wrench, times)
    np.testing.assert_allclose(without[:, 0], M_x * lag, rtol=1e-5)
    lead = 1.0 + (k - tau) / tau * np.exp(-times / tau)
    np.testing.assert_allclose(without[:, 2], M_z * lead, rtol=1e-5)
    assert without[0, 2] > 2.5 * M_z


def test_steady_airframe_moment_is_the_commanded_moment():
    """Inverse mixing -> duty -> motors -> thrust and drag -> the moment on the airframe:
    once the rotors settle (1.2 s = 17 tau_down) it is the commanded one."""
    wrench = np.array([P.mass * P.g * 1.1, 0.03, -0.04, 0.01])
    torque = _airframe_torque(P, False, wrench, [1.2])[0]
    np.testing.assert_allclose(torque, wrench[1:], rtol=1e-6)
