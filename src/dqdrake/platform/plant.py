"""The ASTROS platform with its actuators as one Diagram starting at an initial state, and
the kinematics of its plant state in the seed's variables."""

from __future__ import annotations

import math

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Demultiplexer,
    FirstOrderLowPassFilter,
    Gain,
    MatrixGain,
    Multiplexer,
)
from pydrake.systems.sensors import Accelerometer, Gyroscope

import dqdrake.compiled as compiled
from dqdrake.algebra import dq_from_pose, euler321_to_quat, quat_to_rotation, rotation_to_quat
from dqdrake.algebra.dual_quaternion import dq_from_parent_position
from dqdrake.algebra.quaternion import shepperd
from dqdrake.compiled import fma, inlinable, kernel
from dqdrake.compiled.lapack import dot, gemv
from dqdrake.platform.actuators import (
    ServoGains,
    ValveFault,
    ValveFaults,
    ValveStepInputs,
    VscmgCommandShaper,
    add_balance_drive,
    make_held_valve_lag,
    make_thruster_forces,
    make_valve_faults,
    make_valve_lag,
    make_vscmg_servo,
    thruster_wrench_matrix,
)
from dqdrake.platform.floor import FloorConfig, FloorSlope
from dqdrake.platform.initial_state import (
    PlatformInitialState,
    initial_plant_state,
    servo_reference,
)
from dqdrake.platform.multibody import N_VSCMG, PlatformModel, make_platform_plant
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.systems import set_initial_plant_state
from dqdrake.systems.lean_leaf_system import LeanLeafSystem
from dqdrake.units import RPM

INTEGRATIONS = ("discrete", "continuous")


class PlatformKinematics(LeanLeafSystem):
    """The upper stage's attitude and the platform's translation in the seed's variables.

    .. pydrake_system::

        name: PlatformKinematics
        input_ports:
        - plant_state
        output_ports:
        - kinematics

    ``plant_state`` is the plant's [q; v]. ``kinematics`` is [q_SI, omega_SI_S, r_CR_OI_I,
    v_CR_I_I, pose, dual_velocity] (26; the sizes in ``KINEMATICS``): q_SI (4, scalar first:
    the quaternion of R_I<-S), omega^S_S/I (3), r^I_CR/OI and v^I_CR/I (3 each); ``pose`` q_SI
    as a dual quaternion with r^I_CR/OI (8) and ``dual_velocity`` w^S_S/I = [omega^S_S/I,
    R_S<-I v^I_CR/I] (6), the filters' truth. R_I<-S, r^I, omega^I_S/I and v^I come from the
    floor joint (planar: x, y, yaw in the floor plane; or welded) and the air bearing (roll,
    pitch, yaw of S in L and the angular velocity of S in L, in L; or welded) as the
    MultibodyPlant composes them (:func:`platform_motion`; a test holds them to the plant's
    body poses and velocities bit for bit). One port, evaluated once per plant state:
    :class:`PlatformPlant` splits it with a Demultiplexer.
    """

    def __init__(self, model: PlatformModel) -> None:
        super().__init__()
        plant = model.plant
        n = plant.num_positions() + plant.num_velocities()
        floor = plant.GetJointByName("floor")
        bearing = plant.GetJointByName("air_bearing")
        # Positions of the joints' first coordinates in [q; v], -1 for a welded joint.
        nq = plant.num_positions()
        self._joints = np.array(
            [
                floor.position_start() if floor.num_positions() else -1,
                nq + floor.velocity_start() if floor.num_velocities() else -1,
                bearing.position_start() if bearing.num_positions() else -1,
                nq + bearing.velocity_start() if bearing.num_velocities() else -1,
            ],
            dtype=np.int64,
        )
        # The lower stage's origin with the floor joint at zero: r_CR (welded) or the plane's.
        context = plant.CreateDefaultContext()
        plant.SetPositionsAndVelocities(context, np.zeros(n))
        self._r_0 = plant.EvalBodyPoseInWorld(context, model.lower_stage).translation().copy()
        self._x = self.DeclareVectorInputPort("plant_state", n)
        self.DeclareVectorOutputPort(
            "kinematics",
            sum(KINEMATICS.values()),
            lambda context, out: out.SetFromVector(self._calc_all(context)),
            prerequisites_of_calc={self._x.ticket()},
        )

    def _calc_all(self, context: Context) -> np.ndarray:
        x = self._x.Eval(context)
        if compiled.ENABLED:
            return _state_kinematics(x, self._joints, self._r_0)
        R_z, R_rpy, omega_I, r_I, v_I = platform_motion(
            x.tolist(), *self._joints.tolist(), *self._r_0.tolist()
        )
        # numpy's product: the fused multiply-adds of Drake's (numpy's BLAS, as Eigen's);
        # Fortran-ordered as pydrake gives a matrix, so R_IS^T x calls the kernel's BLAS routine.
        R_IS = np.asfortranarray(np.reshape(R_z, (3, 3)) @ np.reshape(R_rpy, (3, 3)))
        omega_I, r_I, v_I = np.array(omega_I), np.array(r_I), np.array(v_I)
        q_SI = rotation_to_quat(R_IS)
        omega_S = R_IS.T @ omega_I
        pose = dq_from_pose(q_SI, r_I=r_I)
        return np.concatenate((q_SI, omega_S, r_I, v_I, pose, omega_S, R_IS.T @ v_I))


@inlinable
def platform_motion(x, i_q_floor, i_v_floor, i_q_bearing, i_v_bearing, r_0x, r_0y, r_0z):
    """(R_z, R_rpy, omega^I_S/I, r^I, v^I) of the plant state x = [q; v], the floor joint's
    coordinates at i_q_floor, i_v_floor (x, y, yaw; their rates) and the air bearing's at
    i_q_bearing, i_v_bearing (roll, pitch, yaw; omega^L_S/L), -1 for a welded joint, r_0 the
    lower stage's origin with the floor joint at zero: R_I<-S = R_z R_rpy (each row by row, 9;
    R_z the lower stage's yaw, R_rpy Drake's RollPitchYaw matrix) and omega = omega_L + R_z
    omega^L_S/L, with the MultibodyPlant's operations (its product R_z R_rpy is fused
    multiply-adds: the caller's)."""
    c, s_, yaw_rate = 1.0, 0.0, 0.0
    r = (r_0x, r_0y, r_0z)
    v = (0.0, 0.0, 0.0)
    if i_q_floor >= 0:
        c, s_ = math.cos(x[i_q_floor + 2]), math.sin(x[i_q_floor + 2])
        yaw_rate = x[i_v_floor + 2]
        r = (r_0x + x[i_q_floor], r_0y + x[i_q_floor + 1], r_0z)
        v = (x[i_v_floor], x[i_v_floor + 1], 0.0)
    R_z = (c, -s_, 0.0, s_, c, 0.0, 0.0, 0.0, 1.0)
    R_rpy = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    w = (0.0, 0.0, 0.0)
    if i_q_bearing >= 0:
        roll, pitch, yaw = x[i_q_bearing], x[i_q_bearing + 1], x[i_q_bearing + 2]
        c0, c1, c2 = math.cos(roll), math.cos(pitch), math.cos(yaw)
        s0, s1, s2 = math.sin(roll), math.sin(pitch), math.sin(yaw)
        c2_s1, s2_s1 = c2 * s1, s2 * s1
        R_rpy = (c1 * c2, c2_s1 * s0 - c0 * s2, c2_s1 * c0 + s2 * s0,
                 c1 * s2, s2_s1 * s0 + c0 * c2, s2_s1 * c0 - c2 * s0,
                 -s1, c1 * s0, c1 * c0)  # fmt: skip
        w = (x[i_v_bearing], x[i_v_bearing + 1], x[i_v_bearing + 2])
    omega = (
        0.0 + (R_z[0] * w[0] + R_z[1] * w[1] + R_z[2] * w[2]),
        0.0 + (R_z[3] * w[0] + R_z[4] * w[1] + R_z[5] * w[2]),
        yaw_rate + (R_z[6] * w[0] + R_z[7] * w[1] + R_z[8] * w[2]),
    )
    return R_z, R_rpy, omega, r, v


@kernel
def _kinematics_kernel(R_IS, r_I, omega_I, v_I):
    """PlatformKinematics' output from R_I<-S (Fortran-ordered, as pydrake gives it), r^I,
    omega^I_S/I and v^I: rotation_to_quat, R_IS^T x (numpy's dgemv) and dq_from_pose's
    arithmetic, compiled."""
    q = np.array(shepperd(R_IS[0, 0], R_IS[0, 1], R_IS[0, 2], R_IS[1, 0], R_IS[1, 1],
                          R_IS[1, 2], R_IS[2, 0], R_IS[2, 1], R_IS[2, 2]))  # fmt: skip
    if q[0] < 0.0:
        q = -q
    q = q / math.sqrt(dot(q, q))
    out = np.empty(27)
    out[:4] = q
    gemv(1.0, R_IS, omega_I, 0.0, out[4:7], True)
    out[7:10], out[10:13] = r_I, v_I
    out[13:21] = np.array(dq_from_parent_position(q[0], q[1], q[2], q[3], r_I[0], r_I[1], r_I[2]))
    out[21:24] = out[4:7]
    gemv(1.0, R_IS, v_I, 0.0, out[24:27], True)
    return out


@kernel
def _state_kinematics(x, joints, r_0):
    """PlatformKinematics' output from the plant state, compiled: :func:`platform_motion`,
    R_z R_rpy in Eigen's fused multiply-adds, then :func:`_kinematics_kernel`."""
    R_z, R_rpy, omega, r, v = platform_motion(x, joints[0], joints[1], joints[2], joints[3],
                                              r_0[0], r_0[1], r_0[2])  # fmt: skip
    R_IS = np.empty((3, 3)).T  # Fortran-ordered, as the kernel below takes it
    for i in range(3):
        for j in range(3):
            R_IS[i, j] = fma(R_z[3 * i + 2], R_rpy[6 + j],
                             fma(R_z[3 * i + 1], R_rpy[3 + j], R_z[3 * i] * R_rpy[j]))  # fmt: skip
    return _kinematics_kernel(R_IS, np.array(r), np.array(omega), np.array(v))


KINEMATICS = {"q_SI": 4, "omega_SI_S": 3, "r_CR_OI_I": 3, "v_CR_I_I": 3, "pose": 8,
              "dual_velocity": 6}  # fmt: skip


def state_selectors(model: PlatformModel) -> dict[str, MatrixGain]:
    """MatrixGains picking the lower stage's yaw psi_L (1, Eq. 207; 0 without a floor joint),
    the gimbal angles gamma, their rates gamma_dot and the wheel speeds Omega (4 each, rad and
    rad/s), and with balance masses their displacements from home (3, m), out of the plant's
    state [q; v]."""
    plant = model.plant
    nq = plant.num_positions()
    n = nq + plant.num_velocities()
    rows = {
        "psi_L": [plant.GetJointByName("floor").position_start() + 2] if model.has_floor else [],
        "gamma": [j.position_start() for j in model.gimbal_joints],
        "gamma_dot": [nq + j.velocity_start() for j in model.gimbal_joints],
        "Omega": [nq + j.velocity_start() for j in model.wheel_joints],
    }
    if model.balance_joints:
        rows["balance_mass_position"] = model.balance_position_indices()
    selectors = {}
    for name, picked in rows.items():
        D = np.zeros((len(picked) if name != "psi_L" else 1, n))
        for row, column in enumerate(picked):
            D[row, column] = 1.0
        selectors[name] = MatrixGain(D)
    return selectors


class PlatformPlant(Diagram):
    """The platform MultibodyPlant with thruster valves, the VSCMG servo, the floor slope and
    the IMU's truth, starting at an initial state.

    .. pydrake_system::

        name: PlatformPlant
        input_ports:
        - valve_command
        - gimbal_rate_command (optional)
        - wheel_acceleration_command (optional)
        - balance_mass_command (with balance masses)
        output_ports:
        - q_SI
        - omega_SI_S
        - r_CR_OI_I
        - v_CR_I_I
        - psi_L
        - gamma
        - gamma_dot
        - Omega
        - balance_mass_position (with balance masses)
        - pose
        - dual_velocity
        - imu_acceleration
        - imu_angular_velocity
        - thrust
        - thruster_force_torque_S
        - gimbal_rate_command_applied
        - state
        - query_object

    ``initial_state`` (a :class:`PlatformInitialState`, checked against ``configuration``)
    places CR and is where every run starts: the plant's initial [q; v] and the servo's
    references are the diagram's own (an initialization event and a default state), so a
    default context simulates from it.

    ``time_step`` h is the plant step, and ``integration`` how the plant moves over it:
    ``discrete``, Drake's discrete MultibodyPlant stepping at h (first order); ``continuous``,
    a continuous MultibodyPlant and servo, to be run under a fixed-step Runge-Kutta at h (as
    the scenarios' ``simulation`` section sets it), with the valves still exact over each step.
    ``time_step`` 0: everything continuous, the valves Drake's FirstOrderLowPassFilter of 0/1
    commands (for validation under error control).

    ``valve_command``, per thruster, the fraction of each plant step the valve is commanded
    open (opening at the step's start: 0 closed, 1 open; PwmSchmitt with ``step`` = h gives
    it), with ``time_step`` 0 a 0 or 1; connect it or fix it (on a discrete plant the valve
    chain is Drake library systems, which cannot read an unconnected port; zeros close every
    valve). ``gimbal_rate_command`` [rad/s] and ``wheel_acceleration_command`` [rad/s^2] (4
    each) unconnected are zero. No Python runs per plant step on a discrete plant; on a
    continuous one, only when a valve command changes.
    ``balance_mass_command`` [m] (3, with ``parameters.balance_mass`` > 0): where the balance
    slides are to go, as displacements from home along I_S, J_S, K_S; the drive
    (:func:`~dqdrake.platform.actuators.add_balance_drive`) goes there at the slides' speed
    limit; ``balance_mass_position`` is where they are. To be connected or fixed.
    ``thrust``: the thrusts [N] after the valves' lag (with h > 0 their mean over the step);
    ``thruster_force_torque_S``: their total force and torque about CR in S.
    ``thruster_health``: per thruster, its actual thrust over the nominal 1.1 T_max (12; 0 a
    thruster that delivers nothing, as a failure the allocation does not know of).
    ``gimbal_rate_command_applied`` is the shaped command (deadzone, limits, non-operational
    units) the servo tracks; ``gamma_dot`` is what the gimbals achieve. ``imu_acceleration``
    is the kinematic acceleration a^S_A/I of the IMU point r^S_A/CR in S axes [m/s^2] (Drake's
    Accelerometer with no gravity; the IMU model adds gravity in the seed's convention);
    ``imu_angular_velocity`` is omega^S_S/I at the IMU (Drake's Gyroscope). On a discrete
    plant the acceleration comes from the plant's sampled acceleration output, one plant step
    behind. ``query_object`` is the SceneGraph's, for a
    MeshcatVisualizer (see :func:`add_platform_visualizer`).
    """

    def __init__(
        self,
        parameters: PlatformParameters | None = None,
        configuration: str = "5dof",
        time_step: float = 1e-3,
        initial_state: PlatformInitialState | None = None,
        servo: ServoGains | None = None,
        operational=(True, True, True, True),
        valve_faults: list[ValveFault] = (),
        floor: FloorConfig | None = None,
        thruster_health=None,
        integration: str = "discrete",
    ) -> None:
        super().__init__()
        if integration not in INTEGRATIONS:
            raise ValueError(
                f"integration must be one of {', '.join(INTEGRATIONS)}, got {integration!r}"
            )
        initial = initial_state or PlatformInitialState()
        builder = DiagramBuilder()
        plant_step = time_step if integration == "discrete" else 0.0
        model = make_platform_plant(
            parameters, configuration, plant_step, builder, r_CR_OI_I=initial.r_CR_OI_I
        )
        self.model = model
        scene_graph = builder.GetSubsystemByName("scene_graph")
        plant, p = model.plant, model.parameters
        plant.set_name("plant")
        set_initial_plant_state(plant, initial_plant_state(model, initial))

        tau = np.asarray(p.valve_time_constants, float)
        if time_step == 0.0:
            valves = builder.AddNamedSystem("valves", FirstOrderLowPassFilter(tau))
            valves_in = valves.get_input_port()
        else:
            lag = make_held_valve_lag if integration == "continuous" else make_valve_lag
            steps = builder.AddNamedSystem("valve_steps", ValveStepInputs(tau, time_step))
            valves = builder.AddNamedSystem("valves", lag(tau, time_step))
            builder.Connect(steps.get_output_port(), valves.get_input_port())
            valves_in = steps.get_input_port()
        # Stuck valves, if any (a library system needs a discrete plant: see ValveFaults).
        valve_command = valves_in
        if valve_faults:
            library = integration == "discrete" and time_step > 0.0
            faults = builder.AddNamedSystem(
                "valve_faults",
                make_valve_faults(list(valve_faults)) if library else ValveFaults(valve_faults),
            )
            builder.Connect(faults.get_output_port(), valves_in)
            valve_command = faults.get_input_port()
        health = np.ones(12) if thruster_health is None else np.asarray(thruster_health, float)
        if health.shape != (12,) or np.any(health < 0.0):
            raise ValueError("thruster_health must be 12 non-negative factors")
        thrust = builder.AddNamedSystem(
            "thrust", Gain(p.thrust_factor * health * np.asarray(p.T_max))
        )
        thrusters = builder.AddNamedSystem("thrusters", make_thruster_forces(model))
        wrench = builder.AddNamedSystem("thruster_wrench", MatrixGain(thruster_wrench_matrix(p)))
        builder.Connect(valves.get_output_port(), thrust.get_input_port())
        builder.Connect(thrust.get_output_port(), thrusters.get_command_input_port())
        builder.Connect(thrust.get_output_port(), wrench.get_input_port())
        builder.Connect(plant.get_body_poses_output_port(), thrusters.get_body_poses_input_port())
        builder.Connect(
            thrusters.get_spatial_forces_output_port(),
            plant.get_applied_spatial_force_input_port(),
        )

        shaper = builder.AddNamedSystem("vscmg_commands", VscmgCommandShaper(model, operational))
        servo_system = builder.AddNamedSystem(
            "vscmg_servo", make_vscmg_servo(model, servo or ServoGains())
        )
        servo_system.configure_default_state(servo_reference(initial))
        n_x = plant.num_positions() + plant.num_velocities()
        mux = builder.AddNamedSystem("servo_inputs", Multiplexer([2 * N_VSCMG, n_x]))
        builder.Connect(shaper.GetOutputPort("shaped_command"), mux.get_input_port(0))
        builder.Connect(plant.get_state_output_port(), mux.get_input_port(1))
        builder.Connect(mux.get_output_port(), servo_system.get_input_port())
        balance_command = None
        if model.balance_joints:
            g_S_0 = quat_to_rotation(euler321_to_quat(*np.radians(initial.euler_deg))).T @ [
                0.0,
                0.0,
                p.g,
            ]
            balance_command, balance_force = add_balance_drive(
                builder, model, plant.get_state_output_port(),
                initial.balance_mass_position_m, g_S_0,
            )  # fmt: skip
            actuation = builder.AddNamedSystem("actuation", Adder(2, plant.num_actuators()))
            builder.Connect(servo_system.get_output_port(), actuation.get_input_port(0))
            builder.Connect(balance_force, actuation.get_input_port(1))
            builder.Connect(actuation.get_output_port(), plant.get_actuation_input_port())
        else:
            builder.Connect(servo_system.get_output_port(), plant.get_actuation_input_port())

        if model.has_floor:
            # A constant slope's force is a constant: Drake's source, not a Python system.
            floor_slope = FloorSlope(model, floor)
            force = floor_slope.constant_generalized_force()
            if force is not None:
                slope = builder.AddNamedSystem("floor_slope", ConstantVectorSource(force))
            else:
                slope = builder.AddNamedSystem("floor_slope", floor_slope)
                builder.Connect(plant.get_state_output_port(), slope.get_input_port())
            builder.Connect(
                slope.get_output_port(), plant.get_applied_generalized_force_input_port()
            )

        kinematics = builder.AddNamedSystem("kinematics", PlatformKinematics(model))
        builder.Connect(plant.get_state_output_port(), kinematics.get_input_port())
        split = builder.AddNamedSystem("kinematics_split", Demultiplexer(list(KINEMATICS.values())))
        builder.Connect(kinematics.get_output_port(), split.get_input_port())
        kinematics_port = {name: split.get_output_port(i) for i, name in enumerate(KINEMATICS)}
        X_SA = RigidTransform(p.r_A_CR_S)
        accelerometer = builder.AddNamedSystem(
            "accelerometer", Accelerometer(model.upper_stage, X_SA, np.zeros(3))
        )
        gyroscope = builder.AddNamedSystem("gyroscope", Gyroscope(model.upper_stage, X_SA))
        for sensor in (accelerometer, gyroscope):
            builder.Connect(plant.get_body_poses_output_port(), sensor.get_body_poses_input_port())
            builder.Connect(
                plant.get_body_spatial_velocities_output_port(),
                sensor.get_body_velocities_input_port(),
            )
        builder.Connect(
            plant.get_body_spatial_accelerations_output_port(),
            accelerometer.get_body_accelerations_input_port(),
        )

        builder.ExportInput(valve_command, "valve_command")
        builder.ExportInput(shaper.GetInputPort("gimbal_rate_command"), "gimbal_rate_command")
        builder.ExportInput(
            shaper.GetInputPort("wheel_acceleration_command"), "wheel_acceleration_command"
        )
        if balance_command is not None:
            builder.ExportInput(balance_command, "balance_mass_command")
        for name in ("q_SI", "omega_SI_S", "r_CR_OI_I", "v_CR_I_I"):
            builder.ExportOutput(kinematics_port[name], name)
        for name, selector in state_selectors(model).items():
            builder.AddNamedSystem(name, selector)
            builder.Connect(plant.get_state_output_port(), selector.get_input_port())
            builder.ExportOutput(selector.get_output_port(), name)
        for name in ("pose", "dual_velocity"):
            builder.ExportOutput(kinematics_port[name], name)
        builder.ExportOutput(accelerometer.get_measurement_output_port(), "imu_acceleration")
        builder.ExportOutput(gyroscope.get_measurement_output_port(), "imu_angular_velocity")
        builder.ExportOutput(thrust.get_output_port(), "thrust")
        builder.ExportOutput(wrench.get_output_port(), "thruster_force_torque_S")
        builder.ExportOutput(
            shaper.GetOutputPort("gimbal_rate_command_applied"), "gimbal_rate_command_applied"
        )
        builder.ExportOutput(plant.get_state_output_port(), "state")
        builder.ExportOutput(scene_graph.get_query_output_port(), "query_object")
        builder.BuildInto(self)


def wheel_over_speed(Omega: np.ndarray, limit: float, t: float) -> str | None:
    """Why a run must stop at time t (a wheel at or over its speed limit [rad/s], §6.3.2), or
    None."""
    if max(map(abs, Omega.tolist())) < limit:  # the common case, on Python floats
        return None
    over = np.flatnonzero(np.abs(Omega) >= limit)
    if over.size:
        i = int(over[0])
        return f"wheel {i + 1} over speed at t={t:.2f} s ({abs(Omega[i]) / RPM:.0f} rpm)"
    return None


def add_platform_visualizer(builder: DiagramBuilder, platform: PlatformPlant, meshcat):
    """A MeshcatVisualizer of the platform's geometry; record a run with
    ``visualizer.StartRecording()`` and save it with ``meshcat.StaticHtml()``."""
    from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams

    params = MeshcatVisualizerParams()
    params.publish_period = 0.05
    return MeshcatVisualizer.AddToBuilder(
        builder, platform.GetOutputPort("query_object"), meshcat, params
    )
