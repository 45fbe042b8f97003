"""The quadrotor's physical parts: the MultibodyPlant model (airframe + four rotor bodies on
revolute joints, gravity on) and the systems around it, its BLDC motors, the rotor
aerodynamics and the airframe's state in the controller's form (composed by
:class:`~dqdrake.quadrotor.station.QuadrotorStation`).

The rotors are bodies spinning on their joints, so the gyroscopic moments of Eqs. (9)-(12)
and the reaction of the rotors' acceleration on the airframe come out of the multibody
dynamics. Model instances: ``airframe`` (body ``airframe``, a free body: state [q_BI (4),
r_BI_I (3), w_BI_I (3), v_BI_I (3)]) and ``rotors`` (bodies ``rotor_j``, joints ``rotor_j_joint``
about s_j K_B with an actuator each, j = 1..4).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    RevoluteJoint,
    RotationalInertia,
    SpatialInertia,
)

from dqdrake.algebra import quat_to_rotation
from dqdrake.quadrotor.motor import motor_torque, thrust
from dqdrake.quadrotor.parameters import N_ROTORS, SPIN_DIRECTIONS, QuadrotorParameters
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

BODY_STATE_SIZE = 13


def body_state_parts(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(q_BI, r_BI_I, omega_BI_B, v_BI_I) of a ``body_state`` vector."""
    return x[0:4], x[4:7], x[7:10], x[10:13]


def add_quadrotor(
    plant: MultibodyPlant, p: QuadrotorParameters, X_IB: RigidTransform | None = None
):
    """Adds the airframe, the rotors, their joints and actuators to ``plant`` (not finalized).

    ``X_IB`` (given) welds the airframe to the world at that pose (a motor bench); otherwise
    the airframe is a free body. Returns (airframe body, rotor joints)."""
    airframe_instance = plant.AddModelInstance("airframe")
    rotor_instance = plant.AddModelInstance("rotors")
    m_a, J_a = p.airframe_mass_properties()
    airframe = plant.AddRigidBody(
        "airframe",
        airframe_instance,
        SpatialInertia.MakeFromCentralInertia(
            m_a, np.zeros(3), RotationalInertia(J_a[0, 0], J_a[1, 1], J_a[2, 2])
        ),
    )
    if X_IB is not None:
        plant.WeldFrames(plant.world_frame(), airframe.body_frame(), X_IB)
    I_r = p.rotor_inertia
    joints = []
    for j, (r_j, s_j) in enumerate(zip(p.rotor_positions(), SPIN_DIRECTIONS, strict=True)):
        rotor = plant.AddRigidBody(
            f"rotor_{j + 1}",
            rotor_instance,
            SpatialInertia.MakeFromCentralInertia(
                p.rotor_mass, np.zeros(3), RotationalInertia(I_r / 2, I_r / 2, I_r)
            ),
        )
        mount = plant.AddFrame(
            FixedOffsetFrame(f"rotor_{j + 1}_mount", airframe.body_frame(), RigidTransform(r_j))
        )
        joint = plant.AddJoint(
            RevoluteJoint(
                f"rotor_{j + 1}_joint", mount, rotor.body_frame(), np.array([0.0, 0.0, s_j])
            )
        )
        plant.AddJointActuator(f"rotor_{j + 1}_motor", joint)
        joints.append(joint)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -p.g])
    return airframe, tuple(joints)


class BldcMotors(LeanLeafSystem):
    """The four BLDC motors (§II-B): the torque on each rotor that gives the asymmetric
    first-order speed response from the duty (see :mod:`dqdrake.quadrotor.motor`).

    .. pydrake_system::

        name: BldcMotors
        input_ports:
        - duty
        - rotor_speed
        output_ports:
        - motor_torque

    duty: u_j in [0, 1] (4); rotor_speed: omega_j [rad/s] (4), each about its own spin axis;
    motor_torque: tau_m,j [N m] (4), for the rotor joints' actuators.
    Parameters: a :class:`QuadrotorParameters` (omega_max, tau_up, tau_down, I_r, n, c, ...).
    """

    def __init__(self, p: QuadrotorParameters) -> None:
        super().__init__()
        self._p = p
        self._u = self.DeclareVectorInputPort("duty", N_ROTORS)
        self._omega = self.DeclareVectorInputPort("rotor_speed", N_ROTORS)
        self.DeclareVectorOutputPort(
            "motor_torque", N_ROTORS, self._calc_torque, {self.all_input_ports_ticket()}
        )

    def _calc_torque(self, context, output) -> None:
        u = self._u.Eval(context)
        omega = self._omega.Eval(context)
        output.SetFromVector(motor_torque(self._p, u, omega))


class RotorAerodynamics(LeanLeafSystem):
    """Thrust and drag torque of the four propellers, linearised around hover (Eq. 8), as
    forces on the rotor bodies: T_j along K_B at the rotor's centre, -delta_j = -c T_j about
    its spin axis s_j K_B.

    .. pydrake_system::

        name: RotorAerodynamics
        input_ports:
        - rotor_speed
        - body_state
        output_ports:
        - spatial_forces
        - thrust

    rotor_speed: omega_j [rad/s] (4); body_state: [q_BI, r_BI_I, omega_BI_B, v_BI_I] (13);
    spatial_forces: list of ExternallyAppliedSpatialForce (for the plant's applied spatial
    force input); thrust: T_j [N] (4).
    Parameters: a :class:`QuadrotorParameters`; the rotor bodies' indices.
    """

    def __init__(self, p: QuadrotorParameters, rotor_body_indices) -> None:
        super().__init__()
        self._p = p
        self._bodies = list(rotor_body_indices)
        self._omega = self.DeclareVectorInputPort("rotor_speed", N_ROTORS)
        self._state = self.DeclareVectorInputPort("body_state", BODY_STATE_SIZE)
        self.DeclareAbstractOutputPort(
            "spatial_forces",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_forces,
            {self.all_input_ports_ticket()},
        )
        self.DeclareVectorOutputPort("thrust", N_ROTORS, self._calc_thrust, {self._omega.ticket()})

    def _calc_thrust(self, context, output) -> None:
        output.SetFromVector(thrust(self._p, self._omega.Eval(context)))

    def _calc_forces(self, context, output) -> None:
        omega = self._omega.Eval(context)
        q_BI = self._state.Eval(context)[0:4]
        k_B_I = quat_to_rotation(q_BI)[:, 2]
        T = thrust(self._p, omega)
        delta = self._p.c * T
        forces = []
        for body, T_j, delta_j, s_j in zip(self._bodies, T, delta, SPIN_DIRECTIONS, strict=True):
            force = ExternallyAppliedSpatialForce()
            force.body_index = body
            force.p_BoBq_B = np.zeros(3)
            force.F_Bq_W = SpatialForce(-delta_j * s_j * k_B_I, T_j * k_B_I)
            forces.append(force)
        output.set_value(forces)


class AirframeState(LeanLeafSystem):
    """The airframe's free-body state as the controller's ``body_state``.

    .. pydrake_system::

        name: AirframeState
        input_ports:
        - airframe_state
        output_ports:
        - body_state

    airframe_state: the plant's state of the ``airframe`` instance, [q_BI (4), r_BI_I (3),
    w_BI_I (3), v_BI_I (3)] (Drake's quaternion floating joint); body_state: [q_BI, r_BI_I,
    omega_BI_B = R_IB^T w_BI_I, v_BI_I] (13). No parameters.
    """

    def __init__(self) -> None:
        super().__init__()
        self._x = self.DeclareVectorInputPort("airframe_state", BODY_STATE_SIZE)
        self.DeclareVectorOutputPort("body_state", BODY_STATE_SIZE, self._calc, {self._x.ticket()})

    def _calc(self, context, output) -> None:
        x = self._x.Eval(context)
        q = x[0:4] / np.linalg.norm(x[0:4])
        omega_B = quat_to_rotation(q).T @ x[7:10]
        output.SetFromVector(np.concatenate((q, x[4:7], omega_B, x[10:13])))
