"""The quadrotor station: the truth side of a quadrotor flight as one subdiagram, whose input
is what the flight computer sends (the four motor duties) and which starts itself in its
initial state.

::

    duty ─► motors ─► MultibodyPlant (airframe + rotors) ◄─ rotor aerodynamics
                               │
                               ├─► body_state, rotor_speed   (fed back to the flight computer)
                               └─► thrust, motor_torque      (truth)

The seed's controller feeds back the vehicle's state and its rotor speeds and models no
sensors, so the ports the flight computer reads are the true ``body_state`` and
``rotor_speed``.
"""

import dataclasses as dc
from typing import Optional

import numpy as np
from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Demultiplexer

from dqdrake.algebra import quat_to_rotation
from dqdrake.config import unit_quaternion, vector
from dqdrake.quadrotor.parameters import N_ROTORS, QuadrotorParameters
from dqdrake.quadrotor.plant import AirframeState, BldcMotors, RotorAerodynamics, add_quadrotor
from dqdrake.systems import set_initial_plant_state


@dc.dataclass
class QuadrotorInitialState:
    """The vehicle at the start of a run (SI).

    r_BI_I: position of the centre of mass in I [m]; q_BI: attitude (unit quaternion);
    omega_BI_B: angular velocity in B [rad/s]; v_BI_I: velocity in I [m/s];
    rotor_speed: omega_j [rad/s] (4), each about its own spin axis, within the motors' range
    [0, omega_max]; None: every rotor at the vehicle's hover speed omega_0.
    """

    r_BI_I: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    q_BI: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    omega_BI_B: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    v_BI_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    rotor_speed: Optional[np.ndarray] = None  # noqa: UP045

    def check(self, path: str = "initial_state") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; makes the
        arrays numpy and q_BI unit. (Whether the rotor speeds suit a vehicle:
        :func:`initial_rotor_speed`.)"""
        self.r_BI_I = vector(self.r_BI_I, 3, f"{path}.r_BI_I")
        self.q_BI = unit_quaternion(self.q_BI, f"{path}.q_BI")
        self.omega_BI_B = vector(self.omega_BI_B, 3, f"{path}.omega_BI_B")
        self.v_BI_I = vector(self.v_BI_I, 3, f"{path}.v_BI_I")
        if self.rotor_speed is not None:
            self.rotor_speed = vector(self.rotor_speed, 4, f"{path}.rotor_speed")


def initial_rotor_speed(
    vehicle: QuadrotorParameters, x: QuadrotorInitialState, fixed_base: bool = False
) -> np.ndarray:
    """The rotor speeds a station starts with; ValueError naming the field where the initial
    state contradicts the vehicle (a rotor outside the motors' range [0, omega_max]) or the
    mount (a welded airframe that moves)."""
    if fixed_base:
        for name in ("omega_BI_B", "v_BI_I"):
            value = np.asarray(getattr(x, name), dtype=float)
            if np.any(value != 0.0):
                raise ValueError(
                    f"initial_state.{name} must be zero on a fixed base (the airframe is welded "
                    f"to the world at its initial pose), got {value.tolist()}"
                )
    if x.rotor_speed is None:
        return np.full(N_ROTORS, vehicle.omega_0)
    speed = np.asarray(x.rotor_speed, dtype=float)
    if speed.shape != (N_ROTORS,) or np.any(~(speed >= 0.0)) or np.any(speed > vehicle.omega_max):
        raise ValueError(
            f"initial_state.rotor_speed must be {N_ROTORS} speeds within the motors' range "
            f"[0, vehicle.omega_max = {vehicle.omega_max:g} rad/s], got {speed.tolist()}"
        )
    return speed


def _plant_state(plant, airframe, rotor_joints, x: QuadrotorInitialState, speeds) -> np.ndarray:
    """[q; v] of ``plant`` in the initial state (set on a context of the plant's own)."""
    context = plant.CreateDefaultContext()
    if airframe.is_floating_base_body():
        q = np.asarray(x.q_BI, dtype=float)
        plant.SetFreeBodyPose(context, airframe, RigidTransform(DrakeQuaternion(q), x.r_BI_I))
        plant.SetFreeBodySpatialVelocity(
            context,
            airframe,
            SpatialVelocity(quat_to_rotation(q) @ np.asarray(x.omega_BI_B, dtype=float), x.v_BI_I),
        )
    for joint, omega in zip(rotor_joints, speeds, strict=True):
        joint.set_angular_rate(context, float(omega))
    return plant.GetPositionsAndVelocities(context)


class QuadrotorStation(Diagram):
    """The quadrotor: motors -> MultibodyPlant <- rotor aerodynamics, started in its initial
    state (the plant's initialization event; see :func:`dqdrake.systems.set_initial_plant_state`).

    .. pydrake_system::

        name: QuadrotorStation
        input_ports:
        - duty
        output_ports:
        - body_state
        - rotor_speed
        - thrust
        - motor_torque

    duty: the four PWM duties u_j in [0, 1]; body_state: [q_BI (4), r_BI_I (3) m, omega_BI_B
    (3) rad/s, v_BI_I (3) m/s]; rotor_speed: omega_j [rad/s]; thrust: T_j [N]; motor_torque:
    tau_m,j [N m].
    Parameters: a :class:`QuadrotorParameters` (the vehicle), a :class:`QuadrotorInitialState`
    (default: hover at 1 m), ``fixed_base``: the airframe welded to the world at its initial
    pose (a motor bench; body_state is then that constant pose). An initial state that
    contradicts the vehicle or the mount raises ValueError (:func:`initial_rotor_speed`).
    """

    def __init__(
        self,
        vehicle: QuadrotorParameters,
        initial_state: QuadrotorInitialState | None = None,
        fixed_base: bool = False,
    ) -> None:
        super().__init__()
        x = QuadrotorInitialState() if initial_state is None else initial_state
        speeds = initial_rotor_speed(vehicle, x, fixed_base)
        self.parameters = vehicle
        builder = DiagramBuilder()
        plant = builder.AddNamedSystem("plant", MultibodyPlant(0.0))
        q = np.asarray(x.q_BI, dtype=float)
        X_IB = RigidTransform(DrakeQuaternion(q), x.r_BI_I) if fixed_base else None
        self.airframe, self.rotor_joints = add_quadrotor(plant, vehicle, X_IB)
        plant.Finalize()
        set_initial_plant_state(
            plant, _plant_state(plant, self.airframe, self.rotor_joints, x, speeds)
        )
        self.plant = plant
        rotors = plant.GetModelInstanceByName("rotors")
        rotor_state = builder.AddNamedSystem("rotor_state", Demultiplexer([N_ROTORS, N_ROTORS]))
        builder.Connect(plant.get_state_output_port(rotors), rotor_state.get_input_port())
        motors = builder.AddNamedSystem("motors", BldcMotors(vehicle))
        aero = builder.AddNamedSystem(
            "rotor_aerodynamics",
            RotorAerodynamics(vehicle, [j.child_body().index() for j in self.rotor_joints]),
        )
        if fixed_base:
            pose = np.concatenate((q / np.linalg.norm(q), x.r_BI_I, np.zeros(6)))
            state = builder.AddNamedSystem("airframe_state", ConstantVectorSource(pose))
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
