"""The quadrotor's configurations check themselves: a bad field names its dotted path (the
schema's reference sections as well), and the initial state's rotor speeds are checked against
the vehicle by the scenario, which holds both."""

import numpy as np
import pytest
from config_checks import assert_check_names_the_field

from dqdrake.quadrotor import ControlLaw, QuadrotorInitialState, QuadrotorParameters
from dqdrake.quadrotor.scenario.schema import AccelerationTarget, PositionStep, PositionSteps


@pytest.mark.parametrize(
    ("config", "section", "message"),
    [
        (QuadrotorParameters(mass=0.0), "vehicle", r"mass must be positive"),
        (QuadrotorParameters(inertia=[0.013, 0.013]), "vehicle", r"inertia must be a list of 3"),
        (QuadrotorParameters(inertia=[0.01, 0.01, 0.05]), "vehicle", r"inertia is not physical"),
        (QuadrotorParameters(n=0.001), "vehicle", r"n must be at least T_0 / omega_0"),
        (QuadrotorParameters(rotor_mass=0.3), "vehicle", r"rotor_mass: four rotors of 0.3 kg"),
        (QuadrotorInitialState(q_BI=[0.9, 0, 0, 0]), "initial_state", r"q_BI must be a unit"),
        (QuadrotorInitialState(r_BI_I=[0.0, 1.0]), "initial_state", r"r_BI_I must be a list of 3"),
        (
            QuadrotorInitialState(rotor_speed=[560.0] * 3),
            "initial_state",
            r"rotor_speed must be a list of 4",
        ),
        (ControlLaw(thrust_law="eq25"), "controller", r"thrust_law must be one of"),
        (
            ControlLaw(kp_position=[1.0, -1.0, 1.0]),
            "controller",
            r"kp_position must be three positive gains",
        ),
        (PositionStep(position=[1.0]), "reference.steps[0]", r"position must be a list of 3"),
        (PositionSteps(tolerance_m=0.0), "reference", r"tolerance_m must be positive"),
        (
            PositionSteps(steps=[PositionStep(time=2.0), PositionStep(time=1.0)]),
            "reference",
            r"steps\[1\]\.time must be after 2.0 s",
        ),
        (
            PositionSteps(steps=[PositionStep(time=1.0, position=[0.0, 0.0])]),
            "reference",
            r"steps\[0\]\.position must be a list of 3",
        ),
        (AccelerationTarget(acceleration=[0.0, 1.0]), "reference", r"acceleration must be a list"),
        (AccelerationTarget(threshold_deg=0.0), "reference", r"threshold_deg must be positive"),
    ],
)
def test_a_bad_field_is_named_by_its_dotted_path(config, section, message):
    assert_check_names_the_field(config, section, message)


def test_a_checked_configuration_is_what_the_systems_take():
    vehicle = QuadrotorParameters(inertia=[0.013, 0.013, 0.023])
    vehicle.check()
    assert isinstance(vehicle.inertia, np.ndarray)
    start = QuadrotorInitialState(q_BI=[0.0, 1.00001, 0.0, 0.0], rotor_speed=[500, 500, 500, 500])
    start.check()
    np.testing.assert_array_equal(start.q_BI, [0.0, 1.0, 0.0, 0.0])
    assert start.rotor_speed.dtype == float
