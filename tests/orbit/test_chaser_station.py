"""The chaser station starts itself in its initial state (default context + the plant's
initialization event) and refuses a configuration that contradicts that state."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from dqdrake.algebra import DualQuaternion, Quaternion, dq_mul, quat_to_rotation
from dqdrake.config import ConfigError
from dqdrake.control import DualVelocityReference
from dqdrake.control.reference import SinusoidalReference
from dqdrake.dynamics import error_dual_quaternion, relative_dual_velocity
from dqdrake.dynamics.environment import MU_EARTH
from dqdrake.orbit import (
    ChaserStation,
    OrbitalEnvironmentConfig,
    OrbitalReference,
    RelativeInitialState,
    RigidBody,
    TargetReference,
)
from dqdrake.sensors.pose_sensor import PoseSensorConfig

BODY = RigidBody(mass=2.0, inertia=np.array([1.0, 0.63, 0.85]))
Q_BD = Quaternion.from_euler321(0.4, -0.3, 1.1).as_array()
RELATIVE = dict(q_BD=Q_BD, r_BD_B=[20.0, -3.0, 10.0], omega_BD_B=[-0.1, 0.2, -0.3])
RELATIVE["v_BD_B"] = [0.1, -0.2, 0.3]
SINUSOID = SinusoidalReference(
    q_DI_0=Quaternion.from_euler321(-0.5, 0.1, 0.2).as_array(),
    r_DI_I_0=np.array([1.0, 2.0, -3.0]),
    omega_amplitude=np.array([0.1, 0.2, 0.3]),
    omega_frequency_hz=np.full(3, 0.1),
    v_amplitude=np.array([0.3, -0.2, 0.1]),
    v_frequency_hz=np.full(3, 0.1),
    v_phase_deg=np.array([30.0, 60.0, 90.0]),
)
for config in (BODY, SINUSOID):
    config.check()  # as loading a scenario does: the systems take checked configurations


def _loop(station_kwargs=None, reference=None):
    """The station in a diagram with a reference and a zero control force."""
    builder = DiagramBuilder()
    reference = reference or DualVelocityReference.from_config(SINUSOID)
    builder.AddNamedSystem("reference", reference)
    initial_state = RelativeInitialState(**RELATIVE)
    initial_state.check()
    station = builder.AddNamedSystem(
        "station", ChaserStation(BODY, initial_state, reference, **(station_kwargs or {}))
    )
    zero = builder.AddSystem(ConstantVectorSource(np.zeros(6)))
    builder.Connect(zero.get_output_port(), station.GetInputPort("dual_force"))
    if station.HasInputPort("reference_pose"):
        builder.Connect(reference.GetOutputPort("pose"), station.GetInputPort("reference_pose"))
    return builder.Build(), reference, station


def _relative_state(diagram, reference, station, context):
    """(q_BD, w^B_B/D) from the station's truth ports and the reference (Eqs. 54-55)."""
    ports = {}
    for system, names in ((station, ("pose", "dual_velocity")), (reference, ("pose",))):
        for name in names:
            ports[system.get_name(), name] = system.GetOutputPort(name).Eval(
                system.GetMyContextFromRoot(context)
            )
    w_DI_D = reference.GetOutputPort("dual_velocity").Eval(reference.GetMyContextFromRoot(context))
    q_BD = error_dual_quaternion(ports["station", "pose"], ports["reference", "pose"])
    return q_BD, relative_dual_velocity(q_BD, ports["station", "dual_velocity"], w_DI_D)


def test_a_simulator_starts_the_station_in_its_initial_state():
    diagram, reference, station = _loop()
    simulator = Simulator(diagram)  # nothing is set in the context
    simulator.Initialize()
    q_BD, w_BD_B = _relative_state(diagram, reference, station, simulator.get_context())
    expected = DualQuaternion.from_pose(Q_BD, r_B=RELATIVE["r_BD_B"]).as_array()
    # A product and a conjugate product of unit dual quaternions of ~20 m: 1e-13 of rounding.
    np.testing.assert_allclose(q_BD, expected, rtol=0, atol=1e-13)
    np.testing.assert_allclose(
        w_BD_B, np.concatenate((RELATIVE["omega_BD_B"], RELATIVE["v_BD_B"])), rtol=0, atol=1e-13
    )
    # The initial pose is also the default context's (the plant's default positions), and the
    # filters told the initial relative pose get exactly what the pose output gives.
    default = diagram.CreateDefaultContext()
    np.testing.assert_array_equal(
        station.GetOutputPort("pose").Eval(station.GetMyContextFromRoot(default)),
        station.GetOutputPort("pose").Eval(station.GetMyContextFromRoot(simulator.get_context())),
    )
    q_DI_0 = SINUSOID.initial_pose()
    pose_0 = station.GetOutputPort("pose").Eval(station.GetMyContextFromRoot(default))
    np.testing.assert_array_equal(
        station.initial_relative_pose(), error_dual_quaternion(pose_0, q_DI_0)
    )


def test_the_initial_state_is_relative_to_the_reference_at_the_start():
    # Eq. (54): q_BI(0) = q_DI(0) q_BD(0), with D where the reference starts.
    diagram, _, station = _loop()
    simulator = Simulator(diagram)
    simulator.Initialize()
    pose = station.GetOutputPort("pose").Eval(station.GetMyContextFromRoot(simulator.get_context()))
    q_BD = DualQuaternion.from_pose(Q_BD, r_B=RELATIVE["r_BD_B"]).as_array()
    np.testing.assert_allclose(pose, dq_mul(SINUSOID.initial_pose(), q_BD), rtol=0, atol=1e-14)


def test_the_pose_sensor_measures_the_relative_pose_from_the_first_sample():
    sensor = PoseSensorConfig(rate_hz=10.0, sigma_q=0.0, sigma_r=0.0, position_frame="body")
    diagram, _, station = _loop({"pose_sensor": sensor, "seed": 3})
    simulator = Simulator(diagram)
    simulator.Initialize()
    z = station.GetOutputPort("pose_measurement").Eval(
        station.GetMyContextFromRoot(simulator.get_context())
    )
    assert z[0] == 1.0  # the sample k = 1, taken at t = 0
    expected = DualQuaternion.from_pose(Q_BD, r_B=RELATIVE["r_BD_B"]).as_array()
    np.testing.assert_allclose(z[1:], expected, rtol=0, atol=1e-13)


def test_the_station_exports_the_environment_acting_on_the_chaser():
    reference = TargetReference.from_config(OrbitalReference(orbit="geo", j2=False))
    environment = OrbitalEnvironmentConfig(j2=False, gravity_gradient=False)
    diagram, _, station = _loop({"environment": environment}, reference)
    context = station.GetMyContextFromRoot(diagram.CreateDefaultContext())
    f_B = station.GetOutputPort("environment_dual_force").Eval(context)
    q_BI = DualQuaternion(station.GetOutputPort("pose").Eval(context))
    r_I = q_BI.translation_in_parent()
    f_I = quat_to_rotation(q_BI.as_array()[:4]) @ f_B[:3]  # R_IB f^B
    # Point-mass gravity on 2 kg at the chaser's position, towards the Earth's centre.
    g = MU_EARTH * BODY.mass / (r_I @ r_I)
    # Rounding of the rotations: ~1e-16 of the 0.45 N force.
    np.testing.assert_allclose(f_I, -g * r_I / np.linalg.norm(r_I), rtol=1e-12, atol=1e-14)
    np.testing.assert_array_equal(f_B[3:], np.zeros(3))


@pytest.mark.parametrize(
    ("make", "message"),
    [
        # A sinusoidal reference near I's origin puts the chaser inside the Earth: gravity
        # there contradicts the initial state (the environment needs an orbital reference).
        (lambda: _loop({"environment": OrbitalEnvironmentConfig()}), "inside the Earth"),
        # A reference pose whose real part is not unit cannot place the chaser.
        (
            lambda: _loop(
                reference=DualVelocityReference(SINUSOID.profile(), 1.01 * SINUSOID.initial_pose())
            ),
            "unit dual quaternion",
        ),
    ],
)
def test_a_configuration_contradicting_the_initial_state_is_refused(make, message):
    with pytest.raises(ConfigError, match=message):
        make()


def test_an_orbital_chaser_with_gravity_is_accepted():
    reference = TargetReference.from_config(OrbitalReference())
    _loop({"environment": OrbitalEnvironmentConfig()}, reference)
