"""A free rigid body (the chaser) as a continuous MultibodyPlant, with dual-quaternion ports.

The plant integrates the Newton-Euler equations of a free body in Drake's world frame, which is
the inertial frame I; the body frame B has its origin at the centre of mass. Uniform gravity is
off: orbital gravity, J2 and gravity gradient enter as applied dual forces.

The two leaf systems of the plant's diagram are templates on the scalar type (float and
AutoDiffXd; the MultibodyPlant converts itself), so ``ToAutoDiffXd()`` of a loop around the
plant works and Drake's ``Linearize`` can differentiate it.

:class:`RigidBody` is the body's configuration (a scenario's ``body:`` section); this module is
loaded by ``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.value import AbstractValue
from pydrake.math import RotationMatrix
from pydrake.multibody.math import SpatialForce, SpatialForce_
from pydrake.multibody.plant import (
    ExternallyAppliedSpatialForce,
    ExternallyAppliedSpatialForce_,
    MultibodyPlant,
)
from pydrake.multibody.tree import BodyIndex, RotationalInertia, SpatialInertia
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from dqdrake.algebra import (
    check_mass_properties,
    dq_from_pose,
    dq_translation_in_parent,
    quat_to_rotation,
)
from dqdrake.config import ConfigError, positive
from dqdrake.systems import set_initial_plant_state
from dqdrake.systems.lean_leaf_system import LeanLeafSystem_

SCALARS = (float, AutoDiffXd)  # the scalar types of this module's systems


@dc.dataclass
class RigidBody:
    """Mass [kg] and inertia [kg m^2] about the centre of mass in body axes: a 3x3 matrix, or
    the three principal moments when the body axes are principal."""

    mass: float = 1.0
    inertia: np.ndarray = dc.field(default_factory=lambda: np.eye(3))

    def check(self, path: str = "body") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless the mass is positive and the
        inertia physical (positive definite, the triangle inequality); makes the inertia a
        3x3 array."""
        positive(self.mass, f"{path}.mass")
        inertia = np.asarray(self.inertia, dtype=float)
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        try:
            self.inertia = check_mass_properties(self.mass, inertia, name=f"{path}.inertia")
        except ValueError as error:
            raise ConfigError(str(error)) from None


def _unit_quaternion(x: np.ndarray) -> np.ndarray:
    """x[0:4] / |x[0:4]| (on AutoDiffXd arrays without np.linalg)."""
    q = x[0:4]
    if q.dtype == object:
        return q / np.sqrt(q @ q)
    return q / np.linalg.norm(q)


def free_body_pose(x: np.ndarray) -> np.ndarray:
    """q_BI (Eq. 44) from a free body's MultibodyPlant state [q_WB, p_WB, w_WB_W, v_WB_W]."""
    return dq_from_pose(_unit_quaternion(x), r_I=x[4:7])


def free_body_dual_velocity(x: np.ndarray) -> np.ndarray:
    """w^B_{B/I} = [R_IB^T w_WB_W, R_IB^T v_WB_W] (Eq. 52) from a free body's state."""
    R_BI = quat_to_rotation(_unit_quaternion(x)).T
    return np.concatenate((R_BI @ x[7:10], R_BI @ x[10:13]))


def free_body_state_to_dq(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q_BI, w^B_{B/I}) from a free body's MultibodyPlant state."""
    return free_body_pose(x), free_body_dual_velocity(x)


def dq_to_free_body_state(q_BI: np.ndarray, w_BI_B: np.ndarray) -> np.ndarray:
    """The inverse of :func:`free_body_state_to_dq` (MultibodyPlant's [q; v] of a free body)."""
    q = np.asarray(q_BI, dtype=float)
    R_IB = quat_to_rotation(q[:4])
    return np.concatenate(
        (q[:4], dq_translation_in_parent(q), R_IB @ w_BI_B[:3], R_IB @ w_BI_B[3:])
    )


@TemplateSystem.define("FreeBodyDualQuaternionState_", T_list=SCALARS)
def FreeBodyDualQuaternionState_(T):
    class Impl(LeanLeafSystem_[T]):
        """Pose and dual velocity of a free body from its MultibodyPlant state.

        .. pydrake_system::

            name: FreeBodyDualQuaternionState
            input_ports:
            - state
            output_ports:
            - pose
            - dual_velocity

        ``state`` is [q_WB (4), p_WB (3), w_WB_W (3), v_WB_W (3)]; ``pose`` is q_BI (8,
        Eq. 44) and ``dual_velocity`` is w^B_{B/I} = [omega^B_{B/I}, v^B_{B/I}] (Eq. 52).
        Scalar types: float and AutoDiffXd.
        """

        def _construct(self, converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._state = self.DeclareVectorInputPort("state", 13)
            prerequisites = {self.input_port_ticket(self._state.get_index())}

            def pose(context, output) -> None:
                output.SetFromVector(free_body_pose(self._state.Eval(context)))

            def dual_velocity(context, output) -> None:
                output.SetFromVector(free_body_dual_velocity(self._state.Eval(context)))

            self.DeclareVectorOutputPort("pose", 8, pose, prerequisites_of_calc=prerequisites)
            self.DeclareVectorOutputPort(
                "dual_velocity", 6, dual_velocity, prerequisites_of_calc=prerequisites
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(self, converter=converter)

    return Impl


FreeBodyDualQuaternionState = FreeBodyDualQuaternionState_[None]
FreeBodyDualQuaternionState.__qualname__ = "FreeBodyDualQuaternionState"  # as graphs show it


@TemplateSystem.define("BodyDualForceToSpatialForce_", T_list=SCALARS)
def BodyDualForceToSpatialForce_(T):
    class Impl(LeanLeafSystem_[T]):
        """Turns a body-frame dual force into an ExternallyAppliedSpatialForce at the centre
        of mass.

        .. pydrake_system::

            name: BodyDualForceToSpatialForce
            input_ports:
            - dual_force
            - pose
            output_ports:
            - spatial_forces

        ``dual_force`` is f^B = f^B + eps tau^B as the six-vector [f, tau] (Eq. 58), body
        coordinates; ``pose`` is q_BI, used for R_IB. Scalar types: float and AutoDiffXd.
        """

        def _construct(self, body_index: BodyIndex, converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._body_index = body_index
            self._f = self.DeclareVectorInputPort("dual_force", 6)
            self._pose = self.DeclareVectorInputPort("pose", 8)
            self.DeclareAbstractOutputPort(
                "spatial_forces",
                lambda: AbstractValue.Make([ExternallyAppliedSpatialForce_[T]()]),
                self._calc if T is float else self._calc_any_scalar,
                prerequisites_of_calc={self.all_input_ports_ticket()},
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(self, other._body_index, converter=converter)

        def _calc(self, context, output) -> None:
            f_B = self._f.Eval(context)
            q_BI = self._pose.Eval(context)[:4]
            R_IB = RotationMatrix(quat_to_rotation(q_BI / np.linalg.norm(q_BI)))
            force = ExternallyAppliedSpatialForce()
            force.body_index = self._body_index
            force.p_BoBq_B = np.zeros(3)
            force.F_Bq_W = SpatialForce(R_IB @ f_B[3:], R_IB @ f_B[:3])
            output.set_value([force])

        def _calc_any_scalar(self, context, output) -> None:
            """:meth:`_calc` on object arrays: R_IB as a numpy matrix of scalars."""
            f_B = self._f.Eval(context)
            q_BI = self._pose.Eval(context)[:4]
            R_IB = quat_to_rotation(q_BI / np.sqrt(q_BI @ q_BI))
            force = ExternallyAppliedSpatialForce_[T]()
            force.body_index = self._body_index
            force.p_BoBq_B = np.zeros(3)
            force.F_Bq_W = SpatialForce_[T](R_IB @ f_B[3:], R_IB @ f_B[:3])
            output.set_value([force])

    return Impl


BodyDualForceToSpatialForce = BodyDualForceToSpatialForce_[None]
BodyDualForceToSpatialForce.__qualname__ = "BodyDualForceToSpatialForce"  # as graphs show it


class ChaserPlant(Diagram):
    """A free rigid body driven by a body-frame dual force.

    .. pydrake_system::

        name: ChaserPlant
        input_ports:
        - dual_force
        output_ports:
        - pose
        - dual_velocity
        - state

    ``pose`` and ``dual_velocity`` depend on state only, so a controller may close the loop
    around this plant directly.

    With ``q_BI_0`` (8) and ``w_BI_B_0`` (6) the plant starts there in every context a
    Simulator initialises (an initialization event of the MultibodyPlant); without them it
    starts at the identity pose at rest.
    """

    def __init__(
        self,
        mass: float,
        inertia: np.ndarray,
        name: str = "chaser",
        q_BI_0: np.ndarray | None = None,
        w_BI_B_0: np.ndarray | None = None,
    ) -> None:
        super().__init__()
        I = check_mass_properties(mass, inertia)
        builder = DiagramBuilder()
        plant = builder.AddNamedSystem("plant", MultibodyPlant(time_step=0.0))
        plant.mutable_gravity_field().set_gravity_vector(np.zeros(3))
        body = plant.AddRigidBody(
            name,
            SpatialInertia.MakeFromCentralInertia(
                mass,
                np.zeros(3),
                RotationalInertia(I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]),
            ),
        )
        plant.Finalize()
        if (q_BI_0 is None) != (w_BI_B_0 is None):
            raise ValueError("give both q_BI_0 and w_BI_B_0 (the initial state), or neither")
        if q_BI_0 is not None:
            set_initial_plant_state(plant, dq_to_free_body_state(q_BI_0, w_BI_B_0))
        to_dq = builder.AddNamedSystem("dual_quaternion_state", FreeBodyDualQuaternionState())
        forces = builder.AddNamedSystem(
            "dual_force_to_spatial_force", BodyDualForceToSpatialForce(body.index())
        )
        builder.Connect(plant.get_state_output_port(), to_dq.get_input_port())
        builder.Connect(to_dq.GetOutputPort("pose"), forces.GetInputPort("pose"))
        builder.Connect(forces.get_output_port(), plant.get_applied_spatial_force_input_port())
        builder.ExportInput(forces.GetInputPort("dual_force"), "dual_force")
        builder.ExportOutput(to_dq.GetOutputPort("pose"), "pose")
        builder.ExportOutput(to_dq.GetOutputPort("dual_velocity"), "dual_velocity")
        builder.ExportOutput(plant.get_state_output_port(), "state")
        builder.BuildInto(self)
        self.set_name(name)
        self.plant = plant
        self.body = body
        self.mass = float(mass)
        self.inertia = I

    @classmethod
    def from_config(
        cls,
        body: RigidBody,
        name: str = "chaser",
        q_BI_0: np.ndarray | None = None,
        w_BI_B_0: np.ndarray | None = None,
    ) -> "ChaserPlant":
        """The plant of a checked :class:`RigidBody` configuration."""
        return cls(body.mass, body.inertia, name, q_BI_0, w_BI_B_0)
