"""Pose estimators (seed Chapter 4): the DQ-MEKF family as plain functions."""

from dqdrake.estimation.dq_mekf import (
    DqMekfEstimate,
    Innovation,
    error_state,
    initial_covariance,
    pose_measurement_jacobian,
    pose_position_measurement_jacobian,
    process_jacobians,
    propagate,
    reset_dual_quaternion,
    update_pose,
    update_pose_position,
)

__all__ = [
    "DqMekfEstimate",
    "Innovation",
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
