"""The balance slides on the upper stage: the mass properties against MultibodyPlant's, the
drive's speed limit and accuracy, and the checks of their configuration."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, VectorLogSink

from dqdrake.config import ConfigError
from dqdrake.platform import PlatformInitialState, PlatformParameters, PlatformStation
from dqdrake.platform.multibody import make_platform_plant

UPPER = ["upper_stage", *(f"{kind}_{i}" for kind in ("gimbal", "wheel") for i in range(1, 5))]
CR = np.array([0.0, 0.0, -1.2])


def _upper_stage(plant, context, names):
    """Mass, centre of mass from CR and inertia about CR of the bodies ``names``, in I."""
    m, first, I_CR = 0.0, np.zeros(3), np.zeros((3, 3))
    for name in names:
        body = plant.GetBodyByName(name)
        X = plant.EvalBodyPoseInWorld(context, body)
        M = body.CalcSpatialInertiaInBodyFrame(context)
        M_W = M.ReExpress(X.rotation()).Shift(-(X.translation() - CR))
        m += M.get_mass()
        first += M.get_mass() * (X @ M.get_com() - CR)
        I_CR += M_W.CalcRotationalInertia().CopyToFullMatrix3()
    return m, first / m, I_CR


@pytest.mark.parametrize("balance_mass", [0.0, 1.0])
def test_the_upper_stage_keeps_the_seed_totals_at_home(balance_mass):
    p = PlatformParameters(balance_mass=balance_mass, r_s_CR_S=np.array([5e-6, 5e-6, 0.0]))
    model = make_platform_plant(p, "3dof", 1e-3)
    context = model.plant.CreateDefaultContext()
    names = UPPER + [f"balance_mass_{a}" for a in "xyz"] * (balance_mass > 0)
    m, r, I_CR = _upper_stage(model.plant, context, names)
    assert m == pytest.approx(134.0, rel=1e-12)
    np.testing.assert_allclose(r, p.r_s_CR_S, atol=1e-15)
    np.testing.assert_allclose(I_CR, p.upper_stage_inertia(np.zeros(4)), atol=1e-12)


def test_moving_the_slides_moves_the_centre_of_mass_by_m_b_d_over_m_s():
    p = PlatformParameters(balance_mass=1.5)
    model = make_platform_plant(p, "3dof", 1e-3)
    context = model.plant.CreateDefaultContext()
    d = np.array([0.012, -0.031, 0.004])
    for joint, d_i in zip(model.balance_joints, d, strict=True):
        joint.set_translation(context, d_i)
    _, r, _ = _upper_stage(model.plant, context, UPPER + [f"balance_mass_{a}" for a in "xyz"])
    np.testing.assert_allclose(r, p.centre_of_mass_offset(d), atol=1e-15)
    assert np.linalg.norm(r - p.r_s_CR_S) == pytest.approx(1.5 * np.linalg.norm(d) / 134.0)


@pytest.mark.parametrize("integration,step", [("discrete", 1e-3), ("continuous", 2e-3)])
def test_the_drive_reaches_the_command_at_its_speed_limit(integration, step):
    """Level stage, centred: the slides go 6 mm at 5 mm/s (1.2 s), then hold to 2 um while
    the stage, now unbalanced by 45 um, falls and turns their gravity load (2 um of slide is
    0.015 um of centre of mass). The
    slides' reference is speed-limited; the slides follow it with the PID's transient (up to
    25% over the limit as the reference starts and stops)."""
    from pydrake.systems.analysis import ResetIntegratorFromFlags

    p = PlatformParameters(balance_mass=1.0, r_s_CR_S=np.zeros(3))
    station = PlatformStation("3dof", PlatformInitialState(), parameters=p, time_step=step,
                              measurements=(), integration=integration)  # fmt: skip
    builder = DiagramBuilder()
    builder.AddSystem(station)
    command = np.array([0.006, -0.003, 0.0015])
    source = builder.AddSystem(ConstantVectorSource(command))
    builder.Connect(source.get_output_port(), station.GetInputPort("balance_mass_command"))
    valves = builder.AddSystem(ConstantVectorSource(np.zeros(12)))
    builder.Connect(valves.get_output_port(), station.GetInputPort("valve_command"))
    log = builder.AddSystem(VectorLogSink(3, 0.01))
    builder.Connect(station.GetOutputPort("balance_mass_position"), log.get_input_port())
    simulator = Simulator(builder.Build())
    if integration == "continuous":
        ResetIntegratorFromFlags(simulator, "runge_kutta3", step)
        simulator.get_mutable_integrator().set_fixed_step_mode(True)
    simulator.AdvanceTo(4.0)
    data = log.FindLog(simulator.get_context())
    t, d = data.sample_times(), data.data().T
    speed = np.abs(np.diff(d, axis=0)) / np.diff(t)[:, None]
    assert np.max(speed) <= 1.25 * p.balance_speed_limit
    assert t[np.argmax(np.abs(d[:, 0] - command[0]) < 1e-5)] >= 1.2
    np.testing.assert_allclose(d[-1], command, atol=2e-6)


def test_the_slides_configuration_is_checked():
    no_masses = make_platform_plant(PlatformParameters(), "3dof", 1e-3)
    assert no_masses.balance_joints == () and no_masses.plant.num_actuators() == 8
    with pytest.raises(ValueError, match="balance_mass_position_m must be zero"):
        PlatformStation("3dof", PlatformInitialState(balance_mass_position_m=[0.01, 0, 0]),
                        measurements=())  # fmt: skip
    beyond = PlatformInitialState(balance_mass_position_m=[0.06, 0, 0])
    with pytest.raises(ValueError, match="travel"):
        PlatformStation(
            "3dof", beyond, parameters=PlatformParameters(balance_mass=1.0), measurements=()
        )
    with pytest.raises(ConfigError, match=r"platform\.balance_mass must be non-negative"):
        PlatformParameters(balance_mass=-1.0).check()
