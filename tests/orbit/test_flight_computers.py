"""The chaser's flight computers: what each feeds its law, and the initial conditions they
hold in the default context (the pose hold's first sample, the velocity-free filter)."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from dqdrake.algebra import DualQuaternion, Quaternion
from dqdrake.control import DualVelocityReference
from dqdrake.control.reference import SinusoidalReference
from dqdrake.control.velocity_feedback import VelocityFeedback
from dqdrake.control.velocity_free import VelocityFree
from dqdrake.orbit import (
    ChaserStation,
    DqMekfEstimator,
    DqMekfFlightComputer,
    HeldPoseFlightComputer,
    RelativeInitialState,
    RigidBody,
    TruthFlightComputer,
    connect_chaser_loop,
)
from dqdrake.sensors.pose_sensor import PoseSensorConfig

BODY = RigidBody(mass=1.0, inertia=np.array([1.0, 0.63, 0.85]))
INITIAL = RelativeInitialState(
    q_BD=Quaternion.from_euler321(0.4, -0.3, 1.1).as_array(), r_BD_B=np.array([2.0, -1.0, 3.0])
)
REFERENCE = SinusoidalReference(omega_amplitude=np.full(3, 0.1), omega_frequency_hz=np.full(3, 0.1))
SENSOR = PoseSensorConfig(rate_hz=10.0, sigma_q=1e-3, sigma_r=1e-3, position_frame="body")
for config in (BODY, INITIAL, REFERENCE, SENSOR):
    config.check()  # as loading a scenario does: the systems take checked configurations


def _loop(computer_for, sensor=None):
    """Reference, station and the flight computer ``computer_for(station)``, wired."""
    builder = DiagramBuilder()
    reference = builder.AddNamedSystem("reference", DualVelocityReference.from_config(REFERENCE))
    station = builder.AddNamedSystem(
        "station", ChaserStation(BODY, INITIAL, reference, pose_sensor=sensor, seed=2)
    )
    computer = builder.AddNamedSystem("flight_computer", computer_for(station))
    connect_chaser_loop(builder, reference, station, computer)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.Initialize()
    return station, computer, simulator.get_context()


def _eval(system, port, root_context):
    return system.GetOutputPort(port).Eval(system.GetMyContextFromRoot(root_context))


def test_the_pose_hold_starts_with_the_first_measurement():
    # Without its initialization event the hold would give zeros at t = 0, a dual quaternion of
    # norm 0, to the law's first evaluation.
    station, computer, context = _loop(
        lambda station: HeldPoseFlightComputer(VelocityFree(kf=10.0), BODY, SENSOR.rate_hz),
        SENSOR,
    )
    z = _eval(station, "pose_measurement", context)
    assert z[0] == 1.0
    np.testing.assert_array_equal(_eval(computer, "measured_relative_pose", context), z[1:])


@pytest.mark.parametrize("initial", ["zero", "pose_error"])
def test_the_velocity_free_filter_starts_where_configured(initial):
    # x_p(0) = 0 gives z(0) = kd kf q_BD(0); x_p(0) = q_BD(0) gives z(0) = 0 exactly.
    def computer_for(station):
        controller = VelocityFree(kd=0.4, kf=10.0, filter_initial_state=initial)
        return TruthFlightComputer(
            controller, BODY, initial_pose_error=station.initial_relative_pose()
        )

    station, computer, context = _loop(computer_for)
    z = _eval(computer.GetSubsystemByName("controller"), "filter_output", context)
    q_BD = station.initial_relative_pose()
    expected = np.zeros(8) if initial == "pose_error" else 0.4 * 10.0 * q_BD
    np.testing.assert_allclose(z, expected, rtol=1e-15, atol=0)


def test_the_dq_mekf_computer_starts_from_its_initial_guess():
    guess = Quaternion.from_euler321(0.3, -0.2, 1.0).as_array()
    estimator = DqMekfEstimator(
        P_tilde_0=np.full(16, 1e-3),
        Q=np.full(12, 1e-6),
        R=np.full(8, 1e-6),
        q_BD_0=guess,
        r_BD_B_0=np.array([2.0, -1.0, 3.0]),
    )
    _, computer, context = _loop(
        lambda station: DqMekfFlightComputer(VelocityFeedback(), estimator, BODY), SENSOR
    )
    # Before its first step the filter holds the guess (Table 11's role), b_hat = 0.
    np.testing.assert_allclose(
        _eval(computer, "estimated_relative_pose", context),
        DualQuaternion.from_pose(guess, r_B=[2.0, -1.0, 3.0]).as_array(),
        rtol=0,
        atol=1e-15,
    )
    np.testing.assert_array_equal(_eval(computer, "estimated_relative_velocity", context), 0.0)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: HeldPoseFlightComputer(VelocityFeedback(), BODY, 10.0), "needs the dual velocity"),
        (
            lambda: DqMekfFlightComputer(VelocityFree(), DqMekfEstimator(), BODY),
            "feeds a !VelocityFeedback",
        ),
        (
            lambda: TruthFlightComputer(VelocityFree(filter_initial_state="pose_error"), BODY),
            "needs the initial q_BD",
        ),
        (
            lambda: TruthFlightComputer(VelocityFeedback(), BODY, control_limit=np.ones(5)),
            "control_limit",
        ),
    ],
)
def test_a_computer_refuses_what_it_cannot_fly(make, message):
    with pytest.raises(ValueError, match=message):
        make()
