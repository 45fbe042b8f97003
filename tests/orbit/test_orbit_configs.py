"""The orbit package's configurations check themselves: a bad field names its dotted path (a
relative motion under its reference's), and a good one comes out as loading a scenario leaves
it."""

import numpy as np
import pytest
from config_checks import assert_check_names_the_field

from dqdrake.orbit import (
    DqMekfEstimator,
    OrbitalEnvironmentConfig,
    OrbitalReference,
    RelativeInitialState,
    RigidBody,
)
from dqdrake.orbit.target_reference import (
    ApproachCircumnavigateDock,
    Ellipse,
    TriangleWaveIdentification,
)

ESTIMATOR = {"P_tilde_0": np.ones(16), "Q": np.ones(12), "R": np.ones(8)}


@pytest.mark.parametrize(
    ("config", "section", "message"),
    [
        (RigidBody(mass=0.0), "body", r"mass must be positive"),
        (RigidBody(inertia=[1.0, 1.0, 3.0]), "body", r"inertia is not physical"),
        (RigidBody(inertia=np.ones((2, 2))), "body", r"inertia must be a 3x3 matrix"),
        (
            RelativeInitialState(q_BD=[1.0, 1.0, 0.0, 0.0]),
            "initial_state",
            r"q_BD must be a unit quaternion",
        ),
        (RelativeInitialState(v_BD_B=[1.0, 2.0]), "initial_state", r"v_BD_B must be a list of 3"),
        (OrbitalEnvironmentConfig(f_d=np.zeros(3)), "environment", r"f_d must be a list of 6"),
        (OrbitalReference(orbit="leo"), "reference", r"orbit must be one of"),
        (OrbitalReference(q_DT_0=[0.9, 0.0, 0.0, 0.0]), "reference", r"q_DT_0 must be a unit"),
        (OrbitalReference(r_DT_T_0=[10.0]), "reference", r"r_DT_T_0 must be a list of 3"),
        (
            OrbitalReference(relative_motion=Ellipse(b_e=0.0)),
            "reference",
            r"relative_motion\.b_e must be positive",
        ),
        (
            OrbitalReference(relative_motion=ApproachCircumnavigateDock(dock_end=-1.0)),
            "reference",
            r"relative_motion\.dock_end must be non-negative",
        ),
        (
            OrbitalReference(relative_motion=TriangleWaveIdentification(rounds=0)),
            "reference",
            r"relative_motion\.rounds must be positive",
        ),
        (Ellipse(a_e=-1.0), "reference.relative_motion", r"a_e must be positive"),
        (ApproachCircumnavigateDock(speed=0.0), "reference.relative_motion", r"speed must be"),
        (
            TriangleWaveIdentification(omega_segment=0.0),
            "reference.relative_motion",
            r"omega_segment must be positive",
        ),
        (DqMekfEstimator(**ESTIMATOR, rate_hz=0.0), "estimator", r"rate_hz must be positive"),
        (
            DqMekfEstimator(**ESTIMATOR | {"P_tilde_0": np.ones(12)}),
            "estimator",
            r"P_tilde_0 must be a list of 16",
        ),
        (DqMekfEstimator(**ESTIMATOR | {"R": -np.ones(8)}), "estimator", r"R must be non-negative"),
        (
            DqMekfEstimator(**ESTIMATOR, q_BD_0=[1.0, 0.0, 0.1, 0.0]),
            "estimator",
            r"q_BD_0 must be a unit quaternion",
        ),
        (DqMekfEstimator(**ESTIMATOR, b_v_0=[0.0] * 4), "estimator", r"b_v_0 must be a list of 3"),
    ],
)
def test_a_bad_field_is_named_by_its_dotted_path(config, section, message):
    assert_check_names_the_field(config, section, message)


def test_a_checked_configuration_is_what_the_systems_take():
    body = RigidBody(mass=2, inertia=[1.0, 0.63, 0.85])
    body.check()
    np.testing.assert_array_equal(body.inertia, np.diag([1.0, 0.63, 0.85]))
    initial = RelativeInitialState(q_BD=[0.0, 0.0, 0.0, 1.00001], r_BD_B=[1, 2, 3])
    initial.check()
    np.testing.assert_array_equal(initial.q_BD, [0.0, 0.0, 0.0, 1.0])
    assert initial.r_BD_B.dtype == float
    environment = OrbitalEnvironmentConfig(f_d=[0, 0, 0, 0, 0, 1])
    environment.check()
    assert isinstance(environment.f_d, np.ndarray)
