"""The error dual quaternion q_BD = q_DI* q_BI (Eq. 54) as a system."""

from __future__ import annotations

from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from dqdrake.dynamics import error_dual_quaternion
from dqdrake.systems.lean_leaf_system import LeanLeafSystem_


@TemplateSystem.define("PoseError_", T_list=(float, AutoDiffXd))
def PoseError_(T):
    class Impl(LeanLeafSystem_[T]):
        """q_BD = q_DI* q_BI, Eq. (54), on floats and AutoDiffXd.

        .. pydrake_system::

            name: PoseError
            input_ports:
            - pose
            - reference_pose
            output_ports:
            - pose_error
        """

        def _construct(self, converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            q_BI = self.DeclareVectorInputPort("pose", 8)
            q_DI = self.DeclareVectorInputPort("reference_pose", 8)
            self.DeclareVectorOutputPort(
                "pose_error",
                8,
                lambda context, out: out.SetFromVector(
                    error_dual_quaternion(q_BI.Eval(context), q_DI.Eval(context))
                ),
                prerequisites_of_calc={q_BI.ticket(), q_DI.ticket()},
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(self, converter=converter)

    return Impl


PoseError = PoseError_[None]
PoseError.__qualname__ = "PoseError"  # as graphs show it
