"""The laws' and the reference's configurations check themselves: a bad field names its
dotted path, and a good configuration comes out as loading a scenario leaves it (numpy arrays,
unit quaternions, gains as floats or matrices)."""

import numpy as np
import pytest
from config_checks import assert_check_names_the_field

from dqdrake.control.inertia_free_tracker import InertiaFree
from dqdrake.control.reference import SinusoidalReference
from dqdrake.control.velocity_feedback import VelocityFeedback
from dqdrake.control.velocity_free import VelocityFree


@pytest.mark.parametrize(
    ("config", "section", "message"),
    [
        (SinusoidalReference(q_DI_0=[1.0, 0.1, 0.0, 0.0]), "reference", r"q_DI_0 must be a unit"),
        (SinusoidalReference(r_DI_I_0=[1.0, 2.0]), "reference", r"r_DI_I_0 must be a list of 3"),
        (
            SinusoidalReference(v_frequency_hz=[0.1, -0.1, 0.0]),
            "reference",
            r"v_frequency_hz must be non-negative",
        ),
        (VelocityFeedback(kp=0.0), "controller", r"kp must be positive"),
        (VelocityFeedback(kd=-0.4), "controller", r"kd must be positive"),
        (VelocityFree(kf=0.0), "controller", r"kf must be positive"),
        (VelocityFree(kd=np.eye(8) * -1.0), "controller", r"kd must be positive definite"),
        (
            VelocityFree(filter_initial_state="one"),
            "controller",
            r"filter_initial_state must be one of",
        ),
        (
            InertiaFree(K_q=[0.25, -0.25, 0.25]),
            "controller",
            r"K_q must be symmetric positive definite",
        ),
        (
            InertiaFree(K_i=np.ones(6)),
            "controller",
            r"K_i must be a number times the identity, 7 diagonal entries or a 7x7",
        ),
        (InertiaFree(v_M_0=np.zeros(6)), "controller", r"v_M_0 must be a list of 7"),
        (InertiaFree(f_d_0=[0.0] * 5), "controller", r"f_d_0 must be a list of 6"),
        (
            InertiaFree(freeze_adaptation_until=-1.0),
            "controller",
            r"freeze_adaptation_until must be non-negative",
        ),
    ],
)
def test_a_bad_field_is_named_by_its_dotted_path(config, section, message):
    assert_check_names_the_field(config, section, message)


def test_a_checked_configuration_is_what_the_systems_take():
    reference = SinusoidalReference(q_DI_0=[0.99999, 0.0, 0.0, 0.0], omega_amplitude=[1, 2, 3])
    reference.check()
    assert isinstance(reference.omega_amplitude, np.ndarray)
    np.testing.assert_array_equal(reference.q_DI_0, [1.0, 0.0, 0.0, 0.0])
    law = InertiaFree(K_r=[1.0, 2.0, 3.0])
    law.check()
    np.testing.assert_array_equal(law.K_r, [1.0, 2.0, 3.0])  # kept as given, for dispersions
    np.testing.assert_array_equal(law.gains().K_r, np.diag([1.0, 2.0, 3.0]))
    assert law.gains().K_i.shape == (7, 7)
    gains = VelocityFree(kp=1, kd=np.eye(8).tolist())
    gains.check()
    assert type(gains.kp) is float
    np.testing.assert_array_equal(gains.kd, np.eye(8))
