"""The velocity-feedback pose-tracking controller of Theorem 1 (seed §3.1).

:class:`VelocityFeedback` is its configuration (``controller: !VelocityFeedback``); this
module is loaded by ``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from dqdrake.algebra import dual_inertia_matrix, dual_vector_in_child
from dqdrake.config import positive
from dqdrake.control.laws import (
    pose_error_feedback,
    tracking_feedforward_any_scalar,
    velocity_feedback_dual_force,
)
from dqdrake.dynamics import (
    error_dual_quaternion,
    relative_dual_velocity,
    swap6,
)
from dqdrake.systems.lean_leaf_system import LeanLeafSystem_


@dc.dataclass
class VelocityFeedback:
    """Theorem 1, Eq. (79): gains kp, kd > 0."""

    kp: float = 0.2
    kd: float = 0.4

    def check(self, path: str = "controller") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless kp and kd are positive."""
        positive(self.kp, f"{path}.kp")
        positive(self.kd, f"{path}.kd")


def velocity_feedback_dual_force_any_scalar(
    M: np.ndarray,
    kp: float,
    kd: float,
    q_BI: np.ndarray,
    w_BI_B: np.ndarray,
    q_DI: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
) -> np.ndarray:
    """f^B of Theorem 1, Eq. (79), from the measured pose and dual velocity and the reference,
    on arrays of any scalar type (AutoDiffXd included), with the feedforward of
    :func:`dqdrake.control.laws.tracking_feedforward_any_scalar`."""
    q_BD = error_dual_quaternion(q_BI, q_DI)  # Eq. (54)
    w_DI_B = dual_vector_in_child(q_BD, w_DI_D)
    return (
        -kp * pose_error_feedback(q_BD)
        - kd * swap6(w_BI_B - w_DI_B)  # Eq. (55)
        + tracking_feedforward_any_scalar(M, q_BD, w_DI_D, wdot_DI_D)
    )


@TemplateSystem.define("VelocityFeedbackPoseTracker_", T_list=(float, AutoDiffXd))
def VelocityFeedbackPoseTracker_(T):
    class Impl(LeanLeafSystem_[T]):
        """f^B of Eq. (79) from the measured pose and dual velocity and the reference.

        .. pydrake_system::

            name: VelocityFeedbackPoseTracker
            input_ports:
            - pose
            - dual_velocity
            - reference_pose
            - reference_dual_velocity
            - reference_dual_acceleration
            output_ports:
            - dual_force

        ``pose`` q_BI (8), ``dual_velocity`` w^B_{B/I} (6), ``reference_pose`` q_DI (8),
        ``reference_dual_velocity`` w^D_{D/I} (6) and its derivative (6); ``dual_force`` is
        f^B = [f, tau] (6) in body coordinates. Parameters: mass, inertia, kp > 0, kd > 0.
        Scalar types: float (the law of :mod:`dqdrake.control.laws`) and AutoDiffXd
        (:func:`velocity_feedback_dual_force_any_scalar`).
        """

        def _construct(
            self, mass: float, inertia: np.ndarray, kp: float, kd: float, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            if kp <= 0.0 or kd <= 0.0:
                raise ValueError(f"kp and kd must be positive, got kp={kp}, kd={kd}")
            self._mass, self._inertia = mass, inertia
            self._M = dual_inertia_matrix(mass, inertia)
            self._kp, self._kd = float(kp), float(kd)
            self._pose = self.DeclareVectorInputPort("pose", 8)
            self._w = self.DeclareVectorInputPort("dual_velocity", 6)
            self._q_DI = self.DeclareVectorInputPort("reference_pose", 8)
            self._w_DI = self.DeclareVectorInputPort("reference_dual_velocity", 6)
            self._wdot_DI = self.DeclareVectorInputPort("reference_dual_acceleration", 6)
            self.DeclareVectorOutputPort(
                "dual_force",
                6,
                self._calc if T is float else self._calc_any_scalar,
                prerequisites_of_calc={self.all_input_ports_ticket()},
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(
                self, other._mass, other._inertia, other._kp, other._kd, converter=converter
            )

        @classmethod
        def from_config(cls, config: VelocityFeedback, mass: float, inertia: np.ndarray):
            """The tracker of a checked :class:`VelocityFeedback` configuration for a body of
            this mass and inertia (the law's feedforward uses them, Eq. 79)."""
            return cls(mass, inertia, config.kp, config.kd)

        def _calc(self, context, output) -> None:
            q_BD = error_dual_quaternion(self._pose.Eval(context), self._q_DI.Eval(context))
            w_DI_D = self._w_DI.Eval(context)
            w_BD_B = relative_dual_velocity(q_BD, self._w.Eval(context), w_DI_D)
            output.SetFromVector(
                velocity_feedback_dual_force(
                    self._M, self._kp, self._kd, q_BD, w_BD_B, w_DI_D, self._wdot_DI.Eval(context)
                )
            )

        def _calc_any_scalar(self, context, output) -> None:
            output.SetFromVector(
                velocity_feedback_dual_force_any_scalar(
                    self._M,
                    self._kp,
                    self._kd,
                    self._pose.Eval(context),
                    self._w.Eval(context),
                    self._q_DI.Eval(context),
                    self._w_DI.Eval(context),
                    self._wdot_DI.Eval(context),
                )
            )

    return Impl


VelocityFeedbackPoseTracker = VelocityFeedbackPoseTracker_[None]
VelocityFeedbackPoseTracker.__qualname__ = "VelocityFeedbackPoseTracker"  # as graphs show it
