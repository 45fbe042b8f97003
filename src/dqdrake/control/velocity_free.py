"""The velocity-free pose-tracking controller of Theorem 2 (seed §3.2, Remark 3)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LinearSystem

from dqdrake.algebra import dual_inertia_matrix
from dqdrake.control.laws import velocity_free_dual_force, velocity_free_filter_matrices
from dqdrake.control.pose_error import PoseError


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

    The filter is Drake's ``LinearSystem`` with state x_p (8, initially 0 as in §3.3.1).
    """

    def __init__(self, mass: float, inertia: np.ndarray, kp: float, kd: float, kf: float) -> None:
        super().__init__()
        builder = DiagramBuilder()
        error = builder.AddNamedSystem("pose_error", PoseError())
        lti = builder.AddNamedSystem("filter", LinearSystem(*velocity_free_filter_matrices(kf, kd)))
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
        self._filter = lti

    def set_filter_state(self, root_context: Context, x_p: np.ndarray) -> None:
        """Set the filter state x_p (8) in a context of the root diagram (e.g. x_p(0) = q_BD(0))."""
        self._filter.GetMyMutableContextFromRoot(root_context).SetContinuousState(x_p)
