"""Reference generators and pose-tracking controllers (seed Chapters 3 and 5)."""

from dqdrake.control.euler_reference import EulerAttitudeReference, EulerSinusoid
from dqdrake.control.inertia_free import EnvironmentModel, InertiaFreeGains
from dqdrake.control.inertia_free_tracker import InertiaFree, InertiaFreePoseTracker
from dqdrake.control.inertial_from_relative import InertialFromRelative
from dqdrake.control.laws import (
    pose_error_feedback,
    tracking_feedforward,
    velocity_feedback_dual_force,
    velocity_free_dual_force,
    velocity_free_filter_matrices,
)
from dqdrake.control.platform_control import AllocationCommand, PlanarPoseEstimate, WheelSpinUp
from dqdrake.control.platform_reference import (
    EulerSinusoidReference,
    FivePhasePoseReference,
    PlatformReference,
    SteppedAttitude,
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
    "AllocationCommand",
    "DualVelocityReference",
    "EnvironmentModel",
    "EulerAttitudeReference",
    "EulerSinusoid",
    "EulerSinusoidReference",
    "FivePhasePoseReference",
    "InertiaFree",
    "InertiaFreeGains",
    "InertiaFreePoseTracker",
    "InertialFromRelative",
    "PlanarPoseEstimate",
    "PlatformReference",
    "PoseError",
    "SinusoidalDualVelocity",
    "SinusoidalReference",
    "SteppedAttitude",
    "VelocityFeedback",
    "VelocityFeedbackPoseTracker",
    "VelocityFree",
    "VelocityFreePoseTracker",
    "VelocityFreePoseTrackingLaw",
    "WheelSpinUp",
    "pose_error_feedback",
    "tracking_feedforward",
    "velocity_feedback_dual_force",
    "velocity_free_dual_force",
    "velocity_free_filter_matrices",
]
