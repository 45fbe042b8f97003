"""Sensor models: sampled, noisy measurements as ``[k, z]`` ports (DESIGN.md)."""

from dqdrake.sensors.imu import RigidBodyImu
from dqdrake.sensors.pose_sensor import PoseSensor

__all__ = ["PoseSensor", "RigidBodyImu"]
