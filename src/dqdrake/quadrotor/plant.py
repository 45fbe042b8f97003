"""The quadrotor plant: a MultibodyPlant (airframe + four rotor bodies on revolute joints,
gravity on) with its BLDC motors and rotor aerodynamics, as one Diagram.

The rotors are bodies spinning on their joints, so the gyroscopic moments of Eqs. (9)-(12)
and the reaction of the rotors' acceleration on the airframe come out of the multibody
dynamics. Model instances: ``airframe`` (body ``airframe``, a free body: state [q_BI (4),
r_BI_I (3), w_BI_I (3), v_BI_I (3)]) and ``rotors`` (bodies ``rotor_j``, joints ``rotor_j_joint``
about s_j K_B with an actuator each, j = 1..4).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    RevoluteJoint,
    RotationalInertia,
    SpatialInertia,
)
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, Demultiplexer

from dqdrake.algebra import quat_to_rotation
from dqdrake.quadrotor import motor
from dqdrake.quadrotor.parameters import N_ROTORS, SPIN_DIRECTIONS, QuadrotorParameters

BODY_STATE_SIZE = 13
HOVER_BODY_STATE = np.array([1.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0])


def body_state_parts(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(q_BI, r_BI_I, omega_BI_B, v_BI_I) of a ``body_state`` vector."""
    return x[0:4], x[4:7], x[7:10], x[10:13]


def add_quadrotor(plant: MultibodyPlant, p: QuadrotorParameters, fixed_base: bool = False):
    """Adds the airframe, the rotors, their joints and actuators to ``plant`` (not finalized).

    ``fixed_base`` welds the airframe to the world (a motor test stand). Returns
    (airframe body, rotor joints)."""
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
    if fixed_base:
        plant.WeldFrames(plant.world_frame(), airframe.body_frame())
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


class BldcMotors(LeafSystem):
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
        self.DeclareVectorOutputPort("motor_torque", N_ROTORS, self._calc_torque)

    def _calc_torque(self, context, output) -> None:
        u = self._u.Eval(context)
        omega = self._omega.Eval(context)
        output.SetFromVector(motor.motor_torque(self._p, u, omega))


class RotorAerodynamics(LeafSystem):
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
        )
        self.DeclareVectorOutputPort("thrust", N_ROTORS, self._calc_thrust, {self._omega.ticket()})

    def _calc_thrust(self, context, output) -> None:
        output.SetFromVector(motor.thrust(self._p, self._omega.Eval(context)))

    def _calc_forces(self, context, output) -> None:
        omega = self._omega.Eval(context)
        q_BI = self._state.Eval(context)[0:4]
        k_B_I = quat_to_rotation(q_BI)[:, 2]
        T = motor.thrust(self._p, omega)
        delta = self._p.c * T
        forces = []
        for body, T_j, delta_j, s_j in zip(self._bodies, T, delta, SPIN_DIRECTIONS, strict=True):
            force = ExternallyAppliedSpatialForce()
            force.body_index = body
            force.p_BoBq_B = np.zeros(3)
            force.F_Bq_W = SpatialForce(-delta_j * s_j * k_B_I, T_j * k_B_I)
            forces.append(force)
        output.set_value(forces)


class AirframeState(LeafSystem):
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
        self.DeclareVectorOutputPort("body_state", BODY_STATE_SIZE, self._calc)

    def _calc(self, context, output) -> None:
        x = self._x.Eval(context)
        q = x[0:4] / np.linalg.norm(x[0:4])
        omega_B = quat_to_rotation(q).T @ x[7:10]
        output.SetFromVector(np.concatenate((q, x[4:7], omega_B, x[10:13])))


class QuadrotorPlant(Diagram):
    """The quadrotor: motors -> MultibodyPlant <- rotor aerodynamics.

    .. pydrake_system::

        name: QuadrotorPlant
        input_ports:
        - duty
        output_ports:
        - body_state
        - rotor_speed
        - thrust
        - motor_torque

    duty: the four PWM duties u_j in [0, 1]; body_state: [q_BI (4), r_BI_I (3) m, omega_BI_B
    (3) rad/s, v_BI_I (3) m/s]; rotor_speed: omega_j [rad/s]; thrust: T_j [N]; motor_torque:
    tau_m,j [N m]. Parameters: a :class:`QuadrotorParameters`; ``fixed_base`` welds the
    airframe to the world (body_state is then the constant hover pose).
    """

    def __init__(self, p: QuadrotorParameters, fixed_base: bool = False) -> None:
        super().__init__()
        self.parameters = p
        builder = DiagramBuilder()
        plant = builder.AddNamedSystem("plant", MultibodyPlant(0.0))
        self.airframe, self.rotor_joints = add_quadrotor(plant, p, fixed_base)
        plant.Finalize()
        self.plant = plant
        rotors = plant.GetModelInstanceByName("rotors")
        rotor_state = builder.AddNamedSystem("rotor_state", Demultiplexer([N_ROTORS, N_ROTORS]))
        builder.Connect(plant.get_state_output_port(rotors), rotor_state.get_input_port())
        motors = builder.AddNamedSystem("motors", BldcMotors(p))
        aero = builder.AddNamedSystem(
            "rotor_aerodynamics",
            RotorAerodynamics(p, [j.child_body().index() for j in self.rotor_joints]),
        )
        if fixed_base:
            state = builder.AddNamedSystem("airframe_state", ConstantVectorSource(HOVER_BODY_STATE))
            body_state = state.get_output_port()
        else:
            state = builder.AddNamedSystem("airframe_state", AirframeState())
            builder.Connect(
                plant.get_state_output_port(plant.GetModelInstanceByName("airframe")),
                state.get_input_port(),
            )
            body_state = state.get_output_port()
        omega = rotor_state.get_output_port(1)
        builder.Connect(omega, motors.GetInputPort("rotor_speed"))
        builder.Connect(omega, aero.GetInputPort("rotor_speed"))
        builder.Connect(body_state, aero.GetInputPort("body_state"))
        builder.Connect(motors.get_output_port(), plant.get_actuation_input_port(rotors))
        builder.Connect(
            aero.GetOutputPort("spatial_forces"), plant.get_applied_spatial_force_input_port()
        )
        builder.ExportInput(motors.GetInputPort("duty"), "duty")
        builder.ExportOutput(body_state, "body_state")
        builder.ExportOutput(omega, "rotor_speed")
        builder.ExportOutput(aero.GetOutputPort("thrust"), "thrust")
        builder.ExportOutput(motors.get_output_port(), "motor_torque")
        builder.BuildInto(self)

    def set_state(
        self,
        context,
        q_BI=(1.0, 0.0, 0.0, 0.0),
        r_BI_I=(0.0, 0.0, 0.0),
        omega_BI_B=(0.0, 0.0, 0.0),
        v_BI_I=(0.0, 0.0, 0.0),
        rotor_speed=None,
    ) -> None:
        """Sets the airframe's pose and velocity and the rotor speeds (default: hover speed
        omega_0) in the root ``context`` of a diagram holding this system."""
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        if self.airframe.is_floating_base_body():
            q = np.asarray(q_BI, dtype=float)
            R_IB = quat_to_rotation(q)
            self.plant.SetFreeBodyPose(
                plant_context, self.airframe, RigidTransform(DrakeQuaternion(q), r_BI_I)
            )
            self.plant.SetFreeBodySpatialVelocity(
                plant_context,
                self.airframe,
                SpatialVelocity(R_IB @ np.asarray(omega_BI_B, dtype=float), v_BI_I),
            )
        speeds = np.full(N_ROTORS, self.parameters.omega_0) if rotor_speed is None else rotor_speed
        for joint, omega in zip(self.rotor_joints, speeds, strict=True):
            joint.set_angular_rate(plant_context, float(omega))
