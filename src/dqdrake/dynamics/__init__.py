"""Dual-quaternion kinematics and rigid-body dynamics (seed §2.2.2-§2.2.3). No Drake imports."""

from dqdrake.dynamics.environment import (
    J2_EARTH,
    MU_EARTH,
    R_EARTH,
    environment_dual_force,
    gravity_acceleration,
    gravity_dual_force,
    gravity_gradient_dual_force,
    gravity_gradient_torque,
    j2_acceleration,
    j2_dual_force,
)
from dqdrake.dynamics.kinematics import (
    body_to_parent_dual_velocity,
    desired_velocity_in_body,
    error_dual_quaternion,
    parent_to_body_dual_velocity,
    pose_derivative,
    relative_dual_velocity,
    six_in_child,
    six_in_parent,
)
from dqdrake.dynamics.rigid_body import (
    cross6,
    dual_momentum,
    dual_velocity_derivative,
    relative_dual_velocity_derivative,
    star6,
    swap6,
)

__all__ = [
    "J2_EARTH",
    "MU_EARTH",
    "R_EARTH",
    "body_to_parent_dual_velocity",
    "cross6",
    "desired_velocity_in_body",
    "dual_momentum",
    "dual_velocity_derivative",
    "environment_dual_force",
    "error_dual_quaternion",
    "gravity_acceleration",
    "gravity_dual_force",
    "gravity_gradient_dual_force",
    "gravity_gradient_torque",
    "j2_acceleration",
    "j2_dual_force",
    "parent_to_body_dual_velocity",
    "pose_derivative",
    "relative_dual_velocity",
    "relative_dual_velocity_derivative",
    "six_in_child",
    "six_in_parent",
    "star6",
    "swap6",
]
