"""Pose estimators (seed Chapter 4): the DQ-MEKF family, and the DQ-UKF on its error state
(with and without the accelerometer), as plain functions and as discrete Drake systems."""

from dqdrake.estimation.covariance import initial_covariance
from dqdrake.estimation.dq_mekf import (
    DqMekfEstimate,
    Innovation,
    error_state,
    pose_measurement_jacobian,
    pose_position_measurement_jacobian,
    process_jacobians,
    propagate,
    reset_dual_quaternion,
    update_pose,
    update_pose_position,
)
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate, ImuModel
from dqdrake.estimation.dq_ukf import UnscentedTransform
from dqdrake.estimation.filter_systems import (
    POSE_MEASUREMENT_SIZE,
    DqMekf,
    DqMekfImu,
    DqUkf,
    DqUkfImu,
    QMekf,
    QvAekf,
    SqvAekf,
)

__all__ = [
    "POSE_MEASUREMENT_SIZE",
    "DqMekf",
    "DqMekfEstimate",
    "DqMekfImu",
    "DqMekfImuEstimate",
    "DqUkf",
    "DqUkfImu",
    "ImuModel",
    "Innovation",
    "QMekf",
    "QvAekf",
    "SqvAekf",
    "UnscentedTransform",
    "error_state",
    "initial_covariance",
    "pose_measurement_jacobian",
    "pose_position_measurement_jacobian",
    "process_jacobians",
    "propagate",
    "reset_dual_quaternion",
    "update_pose",
    "update_pose_position",
]
