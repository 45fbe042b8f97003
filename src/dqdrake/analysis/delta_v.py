"""Delta-v of a control dual force: the integral of |f_c| / m (§3.3.2, §5.3)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Context, ContinuousStateIndex

from dqdrake.systems.lean_leaf_system import LeanLeafSystem


class DeltaV(LeanLeafSystem):
    """Integrates |f_c| / m, with f_c the force part of the control dual force.

    .. pydrake_system::

        name: DeltaV
        input_ports:
        - dual_force
        output_ports:
        - delta_v
    """

    def __init__(self, mass: float) -> None:
        super().__init__()
        self._mass = float(mass)
        self._f = self.DeclareVectorInputPort("dual_force", 6)
        self.DeclareContinuousState(1)
        self.DeclareStateOutputPort("delta_v", ContinuousStateIndex(0))

    def DoCalcTimeDerivatives(self, context: Context, derivatives) -> None:
        f = self._f.Eval(context)[:3]
        derivatives.get_mutable_vector().SetFromVector([np.linalg.norm(f) / self._mass])
