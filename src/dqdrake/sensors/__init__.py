"""Sensor models: sampled, noisy measurements as ``[k, z]`` ports (README, "Measurement
ports"), each seeded from the scenario seed."""

from dqdrake.sensors.imu import RigidBodyImu
from dqdrake.sensors.platform_sensors import (
    BiasedSensor,
    CrossbowImu,
    ImuConfig,
    butterworth,
    gimbal_encoders,
    hall_sensors,
    rate_gyros,
    vicon,
    vision,
)
from dqdrake.sensors.pose_sensor import PoseSensor

__all__ = [
    "BiasedSensor",
    "CrossbowImu",
    "ImuConfig",
    "PoseSensor",
    "RigidBodyImu",
    "butterworth",
    "gimbal_encoders",
    "hall_sensors",
    "rate_gyros",
    "vicon",
    "vision",
]
