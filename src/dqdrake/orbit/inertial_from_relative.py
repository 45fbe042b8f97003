"""The body pose and dual velocity relative to I from those relative to the desired frame D,
for feeding a measured or estimated q_BD (§4.7) to the controllers, which take q_BI and q_DI
(the inverse is :class:`dqdrake.control.PoseError`)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context

from dqdrake.algebra import dq_mul
from dqdrake.dynamics import desired_velocity_in_body
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


class InertialFromRelative(LeanLeafSystem):
    """q_BI = q_DI q_BD and w^B_B/I = w^B_B/D + q_BD* w^D_D/I q_BD (Eqs. 54-55), from a measured
    or estimated relative pose and dual velocity and the reference.

    .. pydrake_system::

        name: InertialFromRelative
        input_ports:
        - relative_pose
        - relative_dual_velocity (optional)
        - reference_pose
        - reference_dual_velocity
        output_ports:
        - pose
        - dual_velocity

    ``relative_dual_velocity`` w^B_B/D (6) may be left unconnected when only the pose is used:
    ``dual_velocity`` is then the frame D's velocity alone, q_BD* w^D_D/I q_BD (w^B_B/D = 0).
    """

    def __init__(self) -> None:
        super().__init__()
        self._q_BD = self.DeclareVectorInputPort("relative_pose", 8)
        self._w_BD = self.DeclareVectorInputPort("relative_dual_velocity", 6)
        self._q_DI = self.DeclareVectorInputPort("reference_pose", 8)
        self._w_DI = self.DeclareVectorInputPort("reference_dual_velocity", 6)
        self.DeclareVectorOutputPort(
            "pose",
            8,
            lambda context, out: out.SetFromVector(
                dq_mul(self._q_DI.Eval(context), self._q_BD.Eval(context))
            ),
            prerequisites_of_calc={self._q_BD.ticket(), self._q_DI.ticket()},
        )
        self.DeclareVectorOutputPort(
            "dual_velocity",
            6,
            self._calc_velocity,
            prerequisites_of_calc={self._q_BD.ticket(), self._w_BD.ticket(), self._w_DI.ticket()},
        )

    def _calc_velocity(self, context: Context, out: BasicVector) -> None:
        q_BD = self._q_BD.Eval(context)
        w_BD = self._w_BD.Eval(context) if self._w_BD.HasValue(context) else np.zeros(6)
        out.SetFromVector(w_BD + desired_velocity_in_body(q_BD, self._w_DI.Eval(context)))
