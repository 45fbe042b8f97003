"""The valve chain in Drake library systems (faults, the exact per-step lag, thrust, the
thruster forces) against the Python chain it replaced, on a recorded PWM command sequence:
the impulse of every plant step and the valves' state agree to 1e-12, on the discrete plant
(its output computed at the step instant) and on the continuous one (held over the step)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Gain,
    LogVectorOutput,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from dqdrake.platform import PlatformParameters, PlatformPlant, ValveFault
from dqdrake.platform.actuators import thruster_wrench_matrix
from dqdrake.platform.allocation.pwm import PwmSchmitt
from tests.platform.valve_chain_reference import ValveFaults, ValveLag

P = PlatformParameters(g=0.0)
FAULTS = [ValveFault(3, 0.1, 0.35, "open"), ValveFault(7, 0.2, 0.6, "closed"),
          ValveFault(3, 0.5, 0.52, "closed")]  # fmt: skip
DURATION = 1.0


def recorded_thrust_commands() -> np.ndarray:
    """A thrust command per 10 ms over DURATION as the LP gives them: smooth, crossing the
    Schmitt trigger's thresholds, up to 1.5 T_max, with noise (seeded)."""
    rng = np.random.default_rng(19)
    t = np.arange(round(DURATION / 0.01) + 1)[:, None] * 0.01
    level = 0.75 * (1 + np.sin(2 * np.pi * 1.3 * t + rng.uniform(0, 2 * np.pi, 12))) * P.T_max
    return np.clip(level + rng.normal(0.0, 0.05, level.shape), 0.0, None)


def thrust_logs(h: float, integration: str):
    """The plant's ``thrust`` and the reference chain's, logged every step, driven by the
    same PWM (step h) of the recorded commands."""
    builder = DiagramBuilder()
    rows = recorded_thrust_commands()
    commands = builder.AddSystem(
        TrajectorySource(PiecewisePolynomial.ZeroOrderHold(np.arange(len(rows)) * 0.01, rows.T))
    )
    pwm = builder.AddSystem(PwmSchmitt(P.T_max, step=h))
    builder.Connect(commands.get_output_port(), pwm.get_input_port())
    plant = builder.AddSystem(
        PlatformPlant(P, "3dof", h, valve_faults=FAULTS, integration=integration)
    )
    builder.Connect(pwm.GetOutputPort("valve_command"), plant.GetInputPort("valve_command"))
    for name in ("gimbal_rate_command", "wheel_acceleration_command"):
        zeros = builder.AddSystem(ConstantVectorSource(np.zeros(4)))
        builder.Connect(zeros.get_output_port(), plant.GetInputPort(name))
    faults = builder.AddSystem(ValveFaults(FAULTS))
    lag = builder.AddSystem(ValveLag(np.asarray(P.valve_time_constants), h))
    gain = builder.AddSystem(Gain(P.thrust_factor * np.asarray(P.T_max)))
    builder.Connect(pwm.GetOutputPort("valve_command"), faults.get_input_port())
    builder.Connect(faults.get_output_port(), lag.get_input_port())
    builder.Connect(lag.get_output_port(), gain.get_input_port())
    new = LogVectorOutput(plant.GetOutputPort("thrust"), builder, h)
    old = LogVectorOutput(gain.get_output_port(), builder, h)
    wrench = LogVectorOutput(plant.GetOutputPort("thruster_force_torque_S"), builder, h)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    if integration == "continuous":
        config = SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=h,
                                 use_error_control=False)  # fmt: skip
        ApplySimulatorConfig(config, simulator)
    simulator.AdvanceTo(DURATION)
    context = simulator.get_context()
    return (log.FindLog(context).data().T for log in (new, old, wrench))


@pytest.mark.parametrize("h", [1e-3, 2e-3])
@pytest.mark.parametrize("integration", ["discrete", "continuous"])
def test_every_steps_impulse_equals_the_python_chains(h, integration):
    new, old, wrench = thrust_logs(h, integration)
    np.testing.assert_allclose(wrench, new @ thruster_wrench_matrix(P).T, atol=1e-12)
    # A log at a step instant reads before that instant's updates: the discrete plant's
    # thrust is the mean over the step starting there (computed from the command then), as
    # the Python chain's; the continuous plant's is the mean over the step it just held.
    if integration == "continuous":
        new = new[1:]
        old = old[:-1]
    # The sequence opens and closes valves inside steps, and the faults act.
    fractions_inside = (old > 0.0) & (old < 1.1 * P.T_max)
    assert fractions_inside.mean() > 0.3
    assert np.ptp(old[:, 2]) > 1.0 and np.ptp(old[:, 6]) > 0.1
    np.testing.assert_allclose(new, old, rtol=0.0, atol=1e-12 * P.T_max.max())


def test_the_thruster_forces_are_the_commanded_wrench_about_CR():
    # Drake's Propeller applies each thrust at its thruster: the resultant about CR, in S,
    # is [sum d_i T_i; sum r_i x d_i T_i] at any attitude (Eqs. 241, 243).
    plant = PlatformPlant(P, "3dof", 2e-3, integration="continuous")
    context = plant.CreateDefaultContext()
    model = plant.model
    plant_context = model.plant.GetMyMutableContextFromRoot(context)
    R_IS = RollPitchYaw(0.3, -0.2, 1.1).ToRotationMatrix()
    T = np.linspace(0.1, 1.2, 12)
    thrusters = plant.GetSubsystemByName("thrusters")
    thrusters_context = thrusters.GetMyMutableContextFromRoot(context)
    thrusters.get_command_input_port().FixValue(thrusters_context, T)
    poses = model.plant.get_body_poses_output_port().Eval(plant_context)
    poses[int(model.upper_stage.index())] = RigidTransform(R_IS, [0.0, 0.0, -1.2])
    thrusters.get_body_poses_input_port().FixValue(thrusters_context, poses)
    force, torque = np.zeros(3), np.zeros(3)
    for f in thrusters.get_spatial_forces_output_port().Eval(thrusters_context):
        assert f.body_index == model.upper_stage.index()
        r_W = R_IS.matrix() @ f.p_BoBq_B
        force += f.F_Bq_W.translational()
        torque += f.F_Bq_W.rotational() + np.cross(r_W, f.F_Bq_W.translational())
    B = thruster_wrench_matrix(P)
    np.testing.assert_allclose(R_IS.matrix().T @ force, B[:3] @ T, atol=1e-14)
    np.testing.assert_allclose(R_IS.matrix().T @ torque, B[3:] @ T, atol=1e-14)
