"""The pose sensor's configuration checks itself: a bad field names its dotted path."""

import pytest
from config_checks import assert_check_names_the_field

from dqdrake.sensors.pose_sensor import PoseSensorConfig


@pytest.mark.parametrize(
    ("config", "message"),
    [
        (PoseSensorConfig(rate_hz=0.0), r"rate_hz must be positive"),
        (PoseSensorConfig(sigma_q=-1e-3), r"sigma_q must be non-negative"),
        (PoseSensorConfig(sigma_r=float("nan")), r"sigma_r must be non-negative"),
        (PoseSensorConfig(position_frame="world"), r"position_frame must be one of parent, body"),
    ],
)
def test_a_bad_field_is_named_by_its_dotted_path(config, message):
    assert_check_names_the_field(config, "pose_sensor", message)
