"""The velocity-feedback pose-tracking controller of Theorem 1 (seed §3.1).

:class:`VelocityFeedback` is its configuration (``controller: !VelocityFeedback``); this
module is loaded by ``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from dqdrake.algebra import dual_inertia_matrix
from dqdrake.control.laws import velocity_feedback_dual_force
from dqdrake.dynamics import error_dual_quaternion, relative_dual_velocity
from dqdrake.scenario.fields import positive


@dc.dataclass
class VelocityFeedback:
    """Theorem 1, Eq. (79): gains kp, kd > 0."""

    kp: float = 0.2
    kd: float = 0.4


def validate_velocity_feedback(c: VelocityFeedback, where: str = "controller") -> VelocityFeedback:
    positive(c.kp, f"{where}.kp")
    positive(c.kd, f"{where}.kd")
    return c


class VelocityFeedbackPoseTracker(LeafSystem):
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
    """

    def __init__(self, mass: float, inertia: np.ndarray, kp: float, kd: float) -> None:
        super().__init__()
        if kp <= 0.0 or kd <= 0.0:
            raise ValueError(f"kp and kd must be positive, got kp={kp}, kd={kd}")
        self._M = dual_inertia_matrix(mass, inertia)
        self._kp, self._kd = float(kp), float(kd)
        self._pose = self.DeclareVectorInputPort("pose", 8)
        self._w = self.DeclareVectorInputPort("dual_velocity", 6)
        self._q_DI = self.DeclareVectorInputPort("reference_pose", 8)
        self._w_DI = self.DeclareVectorInputPort("reference_dual_velocity", 6)
        self._wdot_DI = self.DeclareVectorInputPort("reference_dual_acceleration", 6)
        self.DeclareVectorOutputPort("dual_force", 6, self._calc)

    @classmethod
    def from_config(
        cls, config: VelocityFeedback, mass: float, inertia: np.ndarray
    ) -> "VelocityFeedbackPoseTracker":
        """The tracker of a :class:`VelocityFeedback` configuration for a body of this mass
        and inertia (the law's feedforward uses them, Eq. 79)."""
        validate_velocity_feedback(config)
        return cls(mass, inertia, config.kp, config.kd)

    def _calc(self, context, output: BasicVector) -> None:
        q_BD = error_dual_quaternion(self._pose.Eval(context), self._q_DI.Eval(context))
        w_DI_D = self._w_DI.Eval(context)
        w_BD_B = relative_dual_velocity(q_BD, self._w.Eval(context), w_DI_D)
        output.SetFromVector(
            velocity_feedback_dual_force(
                self._M, self._kp, self._kd, q_BD, w_BD_B, w_DI_D, self._wdot_DI.Eval(context)
            )
        )
