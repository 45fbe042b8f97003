"""Generic sensor models: sampled, noisy measurements as ``[k, z]`` ports, each seeded from
the scenario seed (a pose sensor, a rigid-body IMU, the sampling and noise helpers)."""

from dqdrake.sensors.imu import RigidBodyImu
from dqdrake.sensors.pose_sensor import PoseSensor

__all__ = ["PoseSensor", "RigidBodyImu"]
