"""Conservation laws on the continuous platform plant: gravity off, no thrust, the gimbals and
wheels driven by internal motor torques (which cannot change the total momentum)."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Sine

from dqdrake.platform.multibody import CR_AT_REST, make_platform_plant
from dqdrake.platform.parameters import PlatformParameters, vscmg_axes_at

PARAMS = PlatformParameters(g=0.0)
ACCURACY = 1e-9  # measured: 8e-10 (3dof), 1e-14 and 6e-10 (5dof) relative drift over 100 s


def run(configuration, duration, torques, omega_0=(0.02, -0.01, 0.03), Omega_0=150.0):
    """Simulate with sinusoidal motor torques [gimbals (4), wheels (4)] of the given
    amplitudes; returns (plant, contexts at t = 0 and t = duration)."""
    builder = DiagramBuilder()
    model = make_platform_plant(PARAMS, configuration, time_step=0.0, builder=builder)
    plant = model.plant
    n_u = plant.num_actuators()
    # Actuator order follows the joints: gimbal_1, wheel_1, gimbal_2, ...
    amplitude = np.zeros(n_u)
    for i in range(4):
        amplitude[plant.GetJointActuatorByName(f"gimbal_{i + 1}_joint").input_start()] = torques[0]
        amplitude[plant.GetJointActuatorByName(f"wheel_{i + 1}_joint").input_start()] = torques[1]
    sine = builder.AddSystem(Sine(amplitude, np.linspace(0.2, 0.9, n_u), np.zeros(n_u)))
    builder.Connect(sine.get_output_port(0), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    v = np.zeros(plant.num_velocities())
    if model.has_ball:
        v[model.joint_velocity_indices("air_bearing")] = omega_0
    if model.has_floor:
        v[model.joint_velocity_indices("floor")] = [0.05, -0.03, 0.02]
    for k, joint in enumerate(model.wheel_joints):
        v[joint.velocity_start()] = Omega_0 * (1 + 0.1 * k)
    plant.SetVelocities(plant_context, v)
    start = plant.CreateDefaultContext()
    start.SetTimeStateAndParametersFrom(plant_context)
    simulator = Simulator(diagram, context)
    integrator = simulator.get_mutable_integrator()
    integrator.set_target_accuracy(ACCURACY)
    simulator.AdvanceTo(duration)
    return model, start, plant_context


def momentum(model, context, about):
    return model.plant.CalcSpatialMomentumInWorldAboutPoint(context, about)


@pytest.mark.parametrize("torques", [(0.002, 0.01)])
def test_3dof_angular_momentum_about_CR_is_conserved(torques):
    model, start, end = run("3dof", 100.0, torques)
    CR = np.array(CR_AT_REST)
    h0 = momentum(model, start, CR).rotational()
    h1 = momentum(model, end, CR).rotational()
    # The gimbals and wheels moved (below).
    assert np.linalg.norm(h1 - h0) < 1e-8 * np.linalg.norm(h0), (h0, h1)
    v0, v1 = model.plant.GetVelocities(start), model.plant.GetVelocities(end)
    assert np.abs(v1 - v0)[model.gimbal_velocity_indices()].max() > 0.01
    assert np.abs(v1 - v0)[model.wheel_velocity_indices()].max() > 0.1


def test_5dof_horizontal_momentum_and_vertical_angular_momentum_are_conserved():
    model, start, end = run("5dof", 100.0, (0.002, 0.01))
    p0, p1 = (momentum(model, c, np.zeros(3)) for c in (start, end))
    L0, L1 = p0.translational(), p1.translational()
    H0, H1 = p0.rotational()[2], p1.rotational()[2]
    assert np.linalg.norm(L1[:2] - L0[:2]) < 1e-8 * np.linalg.norm(L0[:2]), (L0, L1)
    assert abs(H1 - H0) < 1e-8 * abs(H0), (H0, H1)


def test_spinning_up_a_wheel_gives_the_upper_stage_the_opposite_angular_momentum():
    # 3-DOF at rest, wheel 1 (spin axis J_G1 = K_S at gamma = 0) spun up by its motor: the rest
    # of the upper stage turns the other way about the spin axis, and the total stays zero.
    builder = DiagramBuilder()
    model = make_platform_plant(PARAMS, "3dof", time_step=0.0, builder=builder)
    plant = model.plant
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    u = np.zeros(plant.num_actuators())
    u[plant.GetJointActuatorByName("wheel_1_joint").input_start()] = 0.05
    plant.get_actuation_input_port().FixValue(plant_context, u)
    simulator = Simulator(diagram, context)
    simulator.get_mutable_integrator().set_target_accuracy(1e-12)
    simulator.AdvanceTo(10.0)
    Omega_1 = plant.GetVelocities(plant_context)[model.wheel_joints[0].velocity_start()]
    assert Omega_1 > 100.0  # 0.05 N m / 0.004224 kg m^2 for 10 s, less what the stage takes
    R_IS = model.upper_stage.EvalPoseInWorld(plant_context).rotation().matrix()
    omega_S = R_IS.T @ model.upper_stage.EvalSpatialVelocityInWorld(plant_context).rotational()
    q, v = plant.GetPositions(plant_context), plant.GetVelocities(plant_context)
    gamma = np.array([q[j.position_start()] for j in model.gimbal_joints])
    gamma_dot = np.array([v[j.velocity_start()] for j in model.gimbal_joints])
    Omega = np.array([v[j.velocity_start()] for j in model.wheel_joints])
    A_g, A_s, _ = vscmg_axes_at(PARAMS.vscmg_axes(), gamma)
    # Everything but wheel 1's spin (Eq. 179: J(gamma) omega, the gimbal rates, the free wheels'
    # spins, which the stage's turning drags back) balances wheel 1's I_ws Omega_1 along its
    # spin axis, and the stage turns the other way.
    others = A_s[:, 1:] @ (PARAMS.I_ws[1:] * Omega[1:])
    h_stage = PARAMS.upper_stage_inertia(gamma) @ omega_S + A_g @ (PARAMS.I_cg * gamma_dot)
    stage = A_s[:, 0] @ (h_stage + others)
    assert A_s[:, 0] @ omega_S < -0.01
    assert stage == pytest.approx(-PARAMS.I_ws[0] * Omega_1, rel=1e-8)
    CR = np.array(CR_AT_REST)
    assert np.linalg.norm(momentum(model, plant_context, CR).rotational()) < 1e-9


def test_the_shipped_vscmg_plant_step_holds_the_clusters_momentum():
    # The VSCMG experiments' plant as shipped (continuous, fixed-step RK3 at 2 ms, the servo
    # on, gimbals 1-3 turning at 5-7 deg/s, gravity off): the angular momentum about CR moves
    # by 1.3e-10 of itself over 200 s (benchmarks/studies/plant_integration.py); RK2 at 2 ms
    # moves it by 9.8e-9 in these 20 s, and Drake's discrete plant at the same step fails the
    # bound.
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

    from dqdrake.platform import PlatformInitialState, PlatformPlant
    from dqdrake.scenario import load_scenario
    from dqdrake.scenario.simulation_config import simulator_config
    from dqdrake.systems import ConstantSource

    root = Path(__file__).parents[2]
    s = load_scenario(root / "scenarios" / "platform_3dof_vscmg_imu_attitude_tracking.yaml")
    initial = PlatformInitialState(
        omega_deg_s=np.array([1.0, -0.5, 1.5]),
        gamma_deg=np.array([10.0, -20.0, 30.0, 0.0]),
        Omega_rpm=np.array([1500.0, 1600.0, 1700.0, 1800.0]),
    )
    builder = DiagramBuilder()
    platform = builder.AddSystem(
        PlatformPlant(
            PARAMS,
            "3dof",
            s.plant_time_step,
            initial_state=initial,
            integration=s.plant_integration,
        )
    )
    for name, value in (("valve_command", np.zeros(12)),
                        ("gimbal_rate_command", np.radians([5.0, -6.0, 7.0, 0.0]))):  # fmt: skip
        source = builder.AddSystem(ConstantSource(value))
        builder.Connect(source.get_output_port(), platform.GetInputPort(name))
    simulator = Simulator(builder.Build())
    config = simulator_config(s)
    config.start_time = 0.0
    ApplySimulatorConfig(config, simulator)
    simulator.Initialize()
    plant = platform.model.plant
    context = plant.GetMyContextFromRoot(simulator.get_context())
    CR = np.array(CR_AT_REST)
    h0 = plant.CalcSpatialMomentumInWorldAboutPoint(context, CR).rotational().copy()
    simulator.AdvanceTo(20.0)
    h1 = plant.CalcSpatialMomentumInWorldAboutPoint(context, CR).rotational()
    assert np.linalg.norm(h1 - h0) < 1e-7 * np.linalg.norm(h0)
    gamma = platform.GetOutputPort("gamma").Eval(
        platform.GetMyContextFromRoot(simulator.get_context())
    )
    np.testing.assert_allclose(gamma[:3], np.radians([10 + 100, -20 - 120, 30 + 140]), atol=0.01)
