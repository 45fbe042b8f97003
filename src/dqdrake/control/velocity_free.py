"""The velocity-free pose-tracking controller of Theorem 2 (seed §3.2, Remark 3).

:class:`VelocityFree` is its configuration (``controller: !VelocityFree``); this module is
loaded by ``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LinearSystem

from dqdrake.algebra import dual_inertia_matrix
from dqdrake.control.laws import velocity_free_dual_force, velocity_free_filter_matrices
from dqdrake.control.pose_error import PoseError
from dqdrake.scenario.fields import one_of, positive

FILTER_INITIAL_STATES = ("zero", "pose_error")


@dc.dataclass
class VelocityFree:
    """Theorem 2, Eq. (82), with the filter of Remark 3 (A = -kf I, B = kf I, C = kd I):
    gains kp, kd, kf > 0, and the filter's initial state x_p(0): ``zero`` (§3.3.1) or
    ``pose_error`` (x_p(0) = q_BD(0), so z(0) = 0: §3.3.2)."""

    kp: float = 0.2
    kd: float = 0.4
    kf: float = 1.0
    filter_initial_state: str = "zero"


def validate_velocity_free(c: VelocityFree, where: str = "controller") -> VelocityFree:
    for gain in ("kp", "kd", "kf"):
        positive(getattr(c, gain), f"{where}.{gain}")
    one_of(c.filter_initial_state, FILTER_INITIAL_STATES, f"{where}.filter_initial_state")
    return c


class VelocityFreePoseTrackingLaw(LeafSystem):
    """f^B of Eq. (82) from the pose error and the filter output z.

    .. pydrake_system::

        name: VelocityFreePoseTrackingLaw
        input_ports:
        - pose_error
        - filter_output
        - reference_dual_velocity
        - reference_dual_acceleration
        output_ports:
        - dual_force

    ``pose_error`` q_BD (8), ``filter_output`` z (8), reference w^D_{D/I} and its derivative
    (6 each); ``dual_force`` f^B = [f, tau] (6). Parameters: mass, inertia, kp > 0.
    """

    def __init__(self, mass: float, inertia: np.ndarray, kp: float) -> None:
        super().__init__()
        if kp <= 0.0:
            raise ValueError(f"kp must be positive, got {kp}")
        self._M = dual_inertia_matrix(mass, inertia)
        self._kp = float(kp)
        self._q_BD = self.DeclareVectorInputPort("pose_error", 8)
        self._z = self.DeclareVectorInputPort("filter_output", 8)
        self._w_DI = self.DeclareVectorInputPort("reference_dual_velocity", 6)
        self._wdot_DI = self.DeclareVectorInputPort("reference_dual_acceleration", 6)
        self.DeclareVectorOutputPort("dual_force", 6, self._calc)

    def _calc(self, context, output: BasicVector) -> None:
        output.SetFromVector(
            velocity_free_dual_force(
                self._M,
                self._kp,
                self._q_BD.Eval(context),
                self._z.Eval(context),
                self._w_DI.Eval(context),
                self._wdot_DI.Eval(context),
            )
        )


class VelocityFreePoseTracker(Diagram):
    """Theorem 2's controller: pose error, the LTI filter of Remark 3, and the law (82).

    .. pydrake_system::

        name: VelocityFreePoseTracker
        input_ports:
        - pose
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        output_ports:
        - dual_force
        - filter_output

    The filter is Drake's ``LinearSystem`` with state x_p (8), starting at ``x_p_0`` (default
    0, as in §3.3.1).
    """

    def __init__(
        self,
        mass: float,
        inertia: np.ndarray,
        kp: float,
        kd: float,
        kf: float,
        x_p_0: np.ndarray | None = None,
    ) -> None:
        super().__init__()
        builder = DiagramBuilder()
        error = builder.AddNamedSystem("pose_error", PoseError())
        lti = builder.AddNamedSystem("filter", LinearSystem(*velocity_free_filter_matrices(kf, kd)))
        if x_p_0 is not None:
            lti.configure_default_state(np.asarray(x_p_0, dtype=float))
        law = builder.AddNamedSystem("law", VelocityFreePoseTrackingLaw(mass, inertia, kp))
        builder.Connect(error.get_output_port(), lti.get_input_port())
        builder.Connect(error.get_output_port(), law.GetInputPort("pose_error"))
        builder.Connect(lti.get_output_port(), law.GetInputPort("filter_output"))
        builder.ExportInput(error.GetInputPort("pose"), "pose")
        builder.ExportInput(error.GetInputPort("reference_pose"), "reference_pose")
        builder.ExportInput(law.GetInputPort("reference_dual_velocity"), "reference_dual_velocity")
        builder.ExportInput(
            law.GetInputPort("reference_dual_acceleration"), "reference_dual_acceleration"
        )
        builder.ExportOutput(law.get_output_port(), "dual_force")
        builder.ExportOutput(lti.get_output_port(), "filter_output")
        builder.BuildInto(self)

    @classmethod
    def from_config(
        cls,
        config: VelocityFree,
        mass: float,
        inertia: np.ndarray,
        initial_pose_error: np.ndarray | None = None,
    ) -> "VelocityFreePoseTracker":
        """The tracker of a :class:`VelocityFree` configuration for a body of this mass and
        inertia; ``filter_initial_state: pose_error`` needs q_BD(0), ``initial_pose_error``."""
        validate_velocity_free(config)
        x_p_0 = None
        if config.filter_initial_state == "pose_error":
            if initial_pose_error is None:
                raise ValueError("filter_initial_state pose_error needs the initial q_BD (8)")
            x_p_0 = initial_pose_error
        return cls(mass, inertia, config.kp, config.kd, config.kf, x_p_0)
