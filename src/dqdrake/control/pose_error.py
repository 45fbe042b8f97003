"""The error dual quaternion q_BD = q_DI* q_BI (Eq. 54) as a system."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from dqdrake.dynamics import error_dual_quaternion


class PoseError(LeafSystem):
    """q_BD = q_DI* q_BI, Eq. (54).

    .. pydrake_system::

        name: PoseError
        input_ports:
        - pose
        - reference_pose
        output_ports:
        - pose_error
    """

    def __init__(self) -> None:
        super().__init__()
        q_BI = self.DeclareVectorInputPort("pose", 8)
        q_DI = self.DeclareVectorInputPort("reference_pose", 8)
        self.DeclareVectorOutputPort(
            "pose_error",
            8,
            lambda context, out: out.SetFromVector(
                error_dual_quaternion(q_BI.Eval(context), q_DI.Eval(context))
            ),
        )
