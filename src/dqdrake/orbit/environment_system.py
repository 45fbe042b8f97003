"""The orbital environment of Eq. (72) as a system feeding the chaser plant.

:class:`OrbitalEnvironmentConfig` is its configuration (a scenario's ``environment:``
section); this module is loaded by ``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, Context

from dqdrake.algebra import dq_translation_in_parent, dual_inertia_matrix
from dqdrake.config import vector
from dqdrake.dynamics.environment import disturbance, environment_dual_force_of_arrays
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


@dc.dataclass
class OrbitalEnvironmentConfig:
    """Eq. (72) on the chaser: each term switchable, f_d = [f_d, tau_d] in body axes [N, N m].

    ``known``: the Chapter 3 controllers cancel these forces (their assumption iii); their
    output is the total dual force and the control is f_c = f^B - (known environment).
    """

    gravity: bool = True
    j2: bool = True
    gravity_gradient: bool = True
    f_d: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))
    known: bool = True

    def check(self, path: str = "environment") -> None:
        """Raise ConfigError naming ``<path>.f_d`` unless the disturbance is 6 finite numbers;
        makes it a numpy array."""
        self.f_d = vector(self.f_d, 6, f"{path}.f_d")


class OrbitalEnvironment(LeanLeafSystem):
    """f^B_g + f^B_grad_g + f^B_J2 + f^B_d (Eqs. 72-78) on a body at pose q_BI in ECI.

    .. pydrake_system::

        name: OrbitalEnvironment
        input_ports:
        - pose
        output_ports:
        - dual_force

    ``pose`` is q_BI (8) with I the ECI frame; ``dual_force`` is [force, torque] (6) in body
    coordinates. Each term is switchable; ``f_d`` is the constant disturbance [f_d, tau_d].
    """

    def __init__(
        self,
        mass: float,
        inertia: np.ndarray,
        gravity: bool = True,
        j2: bool = True,
        gravity_gradient: bool = True,
        f_d: np.ndarray | None = None,
    ) -> None:
        super().__init__()
        self._M = dual_inertia_matrix(mass, inertia)
        self._switches = {"gravity": gravity, "j2": j2, "gravity_gradient": gravity_gradient}
        # Checked once here: the per-step calculation skips the argument checks.
        self._f_d = None if f_d is None else disturbance(f_d)
        self._pose = self.DeclareVectorInputPort("pose", 8)
        self.DeclareVectorOutputPort("dual_force", 6, self._calc, {self._pose.ticket()})

    @classmethod
    def from_config(
        cls, config: OrbitalEnvironmentConfig, mass: float, inertia: np.ndarray
    ) -> "OrbitalEnvironment":
        """The environment of a checked :class:`OrbitalEnvironmentConfig` on a body of this
        mass and inertia."""
        return cls(
            mass,
            inertia,
            gravity=config.gravity,
            j2=config.j2,
            gravity_gradient=config.gravity_gradient,
            f_d=config.f_d,
        )

    def _calc(self, context: Context, output: BasicVector) -> None:
        q_BI = self._pose.Eval(context)
        q = q_BI[:4] / np.linalg.norm(q_BI[:4])
        r_I = dq_translation_in_parent(q_BI)
        norm = float(np.linalg.norm(r_I))
        s = self._switches
        output.SetFromVector(
            environment_dual_force_of_arrays(
                self._M, q, r_I, norm, s["gravity"], s["j2"], s["gravity_gradient"], self._f_d
            )
        )
