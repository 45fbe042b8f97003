"""Pose-tracking control laws that more than one testbed flies (seed Chapters 3 and 5): the
pose error, velocity feedback, velocity-free and inertia-free (adaptive and nonadaptive) laws,
and the sinusoidal dual-velocity reference of §3.3.1."""

from dqdrake.control.inertia_free import EnvironmentModel, InertiaFreeGains
from dqdrake.control.inertia_free_tracker import InertiaFree, InertiaFreePoseTracker
from dqdrake.control.laws import (
    pose_error_feedback,
    tracking_feedforward,
    velocity_feedback_dual_force,
    velocity_free_dual_force,
    velocity_free_filter_matrices,
)
from dqdrake.control.pose_error import PoseError
from dqdrake.control.reference import (
    DualVelocityReference,
    SinusoidalDualVelocity,
    SinusoidalReference,
)
from dqdrake.control.velocity_feedback import VelocityFeedback, VelocityFeedbackPoseTracker
from dqdrake.control.velocity_free import (
    VelocityFree,
    VelocityFreePoseTracker,
    VelocityFreePoseTrackingLaw,
)

__all__ = [
    "DualVelocityReference",
    "EnvironmentModel",
    "InertiaFree",
    "InertiaFreeGains",
    "InertiaFreePoseTracker",
    "PoseError",
    "SinusoidalDualVelocity",
    "SinusoidalReference",
    "VelocityFeedback",
    "VelocityFeedbackPoseTracker",
    "VelocityFree",
    "VelocityFreePoseTracker",
    "VelocityFreePoseTrackingLaw",
    "pose_error_feedback",
    "tracking_feedforward",
    "velocity_feedback_dual_force",
    "velocity_free_dual_force",
    "velocity_free_filter_matrices",
]
