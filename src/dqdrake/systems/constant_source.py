"""A constant vector source whose consumers compute once.

Drake's ConstantVectorSource declares its output to depend on every source, the time
included, so each system downstream of it recomputes at every time step (measured: a Python
system behind it ran 500 times per simulated second on a 2 ms plant, once behind this one).
"""

from __future__ import annotations

import numpy as np

from dqdrake.systems.lean_leaf_system import LeanLeafSystem


class ConstantSource(LeanLeafSystem):
    """A constant vector.

    .. pydrake_system::

        name: ConstantSource
        output_ports:
        - y0
    """

    def __init__(self, value) -> None:
        super().__init__()
        value = np.array(value, dtype=float).reshape(-1)
        self.DeclareVectorOutputPort(
            "y0",
            value.size,
            lambda context, out: out.SetFromVector(value),
            prerequisites_of_calc={self.nothing_ticket()},
        )
