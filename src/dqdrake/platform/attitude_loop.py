"""The §6.7.1 closed loop on the 3-DOF platform: the Crossbow IMU's filtered attitude and rate
straight into the inertia-free controller (Eq. 158, gravity terms off for the 1-g testbed,
§6.6), its torque allocated to VSCMGs 1-3 at 100 Hz (§6.3), tracking the Euler-angle sinusoid.

reference ─► controller ─► VSCMG allocator (100 Hz) ─► platform (3dof) ─┬─► IMU ─► controller
                                  ▲                                      └─► encoders, Hall
                                  └──────────────── gamma, Omega ◄──────────────┘
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, Demultiplexer

from dqdrake.allocation import Cluster, VscmgAllocationConfig, VscmgAllocator
from dqdrake.control.euler_reference import EulerAttitudeReference, EulerSinusoid
from dqdrake.control.inertia_free import EnvironmentModel, InertiaFreeGains
from dqdrake.control.inertia_free_tracker import InertiaFreePoseTracker
from dqdrake.platform.parameters import RPM, PlatformParameters
from dqdrake.platform.platform_system import PlatformPlant
from dqdrake.sensors import CrossbowImu, ImuConfig, gimbal_encoders, hall_sensors


class AttitudeMeasurementToPose(LeafSystem):
    """[k, q_SI] and [k, omega] measurements as the controller's pose and dual velocity (the
    translation zero: the 3-DOF stage turns about CR).

    @system
    name: AttitudeMeasurementToPose
    input_ports:
    - attitude_measurement
    - angular_velocity_measurement
    output_ports:
    - pose
    - dual_velocity
    @endsystem
    """

    def __init__(self) -> None:
        super().__init__()
        self._q = self.DeclareVectorInputPort("attitude_measurement", 5)
        self._w = self.DeclareVectorInputPort("angular_velocity_measurement", 4)
        self.DeclareVectorOutputPort("pose", 8, self._calc_pose)
        self.DeclareVectorOutputPort("dual_velocity", 6, self._calc_velocity)

    def _calc_pose(self, context: Context, out: BasicVector) -> None:
        q = self._q.Eval(context)[1:]
        out.SetFromVector(np.concatenate((q / np.linalg.norm(q), np.zeros(4))))

    def _calc_velocity(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(np.concatenate((self._w.Eval(context)[1:], np.zeros(3))))


@dc.dataclass
class AttitudeTrackingCase:
    """§6.7.1: gains, the controller's initial estimate v(M_hat)(0) (not the truth), the
    initial state, VSCMG 4 off, VSCMG mode with w1 = w2 = 0.01 and no equalization."""

    K_r: float = 0.1
    K_q: float = 0.1
    K_v: float = 15.0
    K_omega: float = 15.0
    K_i: float = 1e4
    v_M_0: np.ndarray = dc.field(
        default_factory=lambda: np.array(
            [12.0534, 0.5348, 2.1950, 13.0253, 1.5343, 25.5473, 525.6481]
        )
    )
    omega_0: np.ndarray = dc.field(default_factory=lambda: np.array([0.0161, -0.0020, -0.0045]))
    euler_0_deg: np.ndarray = dc.field(default_factory=lambda: np.array([-6.1477, 0.3568, 1.4642]))
    gamma_0_deg: np.ndarray = dc.field(
        default_factory=lambda: np.array([183.25, 359.37, 124.90, 0.0])
    )
    Omega_0_rpm: np.ndarray = dc.field(
        default_factory=lambda: np.array([1797.0, 1775.0, 1791.0, 0.0])
    )
    operational: tuple = (True, True, True, False)
    seed: int = 1


class AttitudeTrackingLoop(Diagram):
    """The §6.7.1 diagram; ``platform``, ``reference`` and ``controller`` are its subsystems.

    @system
    name: AttitudeTrackingLoop
    output_ports:
    - q_SI
    - omega_SI_S
    - reference_pose
    - reference_dual_velocity
    - gamma
    - Omega
    - wheel_acceleration_command
    - allocation_diagnostics
    - mass_inertia_estimate
    @endsystem
    """

    def __init__(self, case: AttitudeTrackingCase | None = None, parameters=None) -> None:
        super().__init__()
        c = case or AttitudeTrackingCase()
        p = parameters or PlatformParameters()
        builder = DiagramBuilder()
        platform = builder.AddNamedSystem(
            "platform", PlatformPlant(p, "3dof", operational=c.operational)
        )
        self.platform, self.case = platform, c
        zeros = builder.AddNamedSystem("no_thrust", ConstantVectorSource(np.zeros(12)))
        builder.Connect(zeros.get_output_port(), platform.GetInputPort("valve_command"))
        imu = builder.AddNamedSystem("imu", CrossbowImu(ImuConfig(), seed=c.seed))
        self.imu = imu
        for port, source in (
            ("q_SI", "q_SI"),
            ("omega_SI_S", "omega_SI_S"),
            ("acceleration_A_S", "imu_acceleration"),
        ):
            builder.Connect(platform.GetOutputPort(source), imu.GetInputPort(port))
        measured = builder.AddNamedSystem("measured_pose", AttitudeMeasurementToPose())
        builder.Connect(
            imu.GetOutputPort("attitude_measurement"), measured.GetInputPort("attitude_measurement")
        )
        builder.Connect(
            imu.GetOutputPort("angular_velocity_measurement"),
            measured.GetInputPort("angular_velocity_measurement"),
        )
        reference = builder.AddNamedSystem("reference", EulerAttitudeReference(EulerSinusoid()))
        gains = InertiaFreeGains(
            *(g * np.eye(3) for g in (c.K_r, c.K_q, c.K_v, c.K_omega)),
            c.K_i * np.eye(7),
            np.eye(3),
            np.eye(3),
        )
        controller = builder.AddNamedSystem(
            "controller",
            InertiaFreePoseTracker(
                gains, EnvironmentModel(False, False, False), c.v_M_0, np.zeros(6),
                adapt_disturbance=False,
            ),
        )  # fmt: skip
        for port in ("pose", "dual_velocity"):
            builder.Connect(measured.GetOutputPort(port), controller.GetInputPort(port))
        for port in ("pose", "dual_velocity", "dual_acceleration"):
            builder.Connect(
                reference.GetOutputPort(port), controller.GetInputPort(f"reference_{port}")
            )
        torque = builder.AddNamedSystem("control_torque", Demultiplexer([3, 3]))
        builder.Connect(controller.GetOutputPort("dual_force"), torque.get_input_port())
        allocator = builder.AddNamedSystem(
            "vscmg_allocator",
            VscmgAllocator(
                Cluster.from_parameters(p),
                VscmgAllocationConfig(w1=0.01, w2=0.01, operational=c.operational),
            ),
        )
        builder.Connect(torque.get_output_port(1), allocator.GetInputPort("torque_command"))
        for make, port in ((gimbal_encoders, "gamma"), (hall_sensors, "Omega")):
            sensor = builder.AddNamedSystem(f"{port}_sensor", make(seed=c.seed))
            builder.Connect(platform.GetOutputPort(port), sensor.get_input_port())
            strip = builder.AddNamedSystem(f"{port}_value", Demultiplexer([1, 4]))
            builder.Connect(sensor.get_output_port(), strip.get_input_port())
            builder.Connect(strip.get_output_port(1), allocator.GetInputPort(port))
        strip = builder.AddNamedSystem("omega_value", Demultiplexer([1, 3]))
        builder.Connect(imu.GetOutputPort("angular_velocity_measurement"), strip.get_input_port())
        builder.Connect(strip.get_output_port(1), allocator.GetInputPort("omega_SI_S"))
        builder.Connect(platform.GetOutputPort("q_SI"), allocator.GetInputPort("q_SI"))
        for port in ("gimbal_rate_command", "wheel_acceleration_command"):
            builder.Connect(allocator.GetOutputPort(port), platform.GetInputPort(port))
        for name, port in (
            ("q_SI", platform.GetOutputPort("q_SI")),
            ("omega_SI_S", platform.GetOutputPort("omega_SI_S")),
            ("reference_pose", reference.GetOutputPort("pose")),
            ("reference_dual_velocity", reference.GetOutputPort("dual_velocity")),
            ("gamma", platform.GetOutputPort("gamma")),
            ("Omega", platform.GetOutputPort("Omega")),
            ("wheel_acceleration_command", allocator.GetOutputPort("wheel_acceleration_command")),
            ("allocation_diagnostics", allocator.GetOutputPort("diagnostics")),
            ("mass_inertia_estimate", controller.GetOutputPort("mass_inertia_estimate")),
        ):
            builder.ExportOutput(port, name)
        builder.BuildInto(self)

    def set_initial_state(self, context: Context) -> None:
        """The §6.7.1 initial attitude, rates, gimbal angles and wheel speeds; the IMU filters
        in steady state."""
        c, platform = self.case, self.platform
        platform_context = self.GetMutableSubsystemContext(platform, context)
        plant = platform.model.plant
        plant_context = platform.GetMutableSubsystemContext(plant, platform_context)
        ball = plant.GetJointByName("air_bearing")
        # The ball joint's roll-pitch-yaw are the 3-2-1 angles [phi, theta, psi] of R_IS.
        ball.set_angles(plant_context, np.radians(c.euler_0_deg)[::-1])
        R_IS = platform.model.upper_stage.EvalPoseInWorld(plant_context).rotation().matrix()
        ball.set_angular_velocity(plant_context, R_IS @ c.omega_0)
        platform.set_vscmg_state(
            platform_context, np.radians(c.gamma_0_deg), np.zeros(4), c.Omega_0_rpm * RPM
        )
        self.imu.initialize(self.GetMutableSubsystemContext(self.imu, context))
