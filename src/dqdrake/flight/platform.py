"""The platform's on-board computer (seed §6.6-§6.7) as subdiagrams a script composes with a
:class:`dqdrake.platform.PlatformStation`: navigation (estimator, the 100 Hz holds, the planar
view), the inertia-free control law, and the actuation (the thruster LP + PWM/Schmitt, or the
VSCMG steering + wheel spin-up), and :class:`PlatformFlightComputer`, the three wired.

Their input ports are named as the station's output ports they read, and the actuation's
outputs as the station's inputs, so a builder connects them by name (:func:`connect_by_name`).

The on-board computer runs at 100 Hz (``CONTROL_PERIOD``): it reads the estimate and the
reference once per cycle (ZeroOrderHolds that start holding their t0 sample), advances the
law's adaptation once per cycle, and allocates at the allocators' rate. The rate gyros'
Butterworth filter (§6.7.2) is software on this computer, so it is navigation's; the IMU's
filters are the AHRS unit's own, so they are the station's. The estimator and controller
sections of a platform scenario are the configurations here. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import (
    BasicVector,
    Context,
    Diagram,
    DiagramBuilder,
    LeafSystem,
    OutputPort,
)
from pydrake.systems.primitives import Demultiplexer, Multiplexer, ZeroOrderHold

from dqdrake.algebra import dq_from_pose
from dqdrake.allocation import (
    N_THRUSTERS,
    Cluster,
    PwmSchmitt,
    ThrusterAllocation,
    ThrusterAllocator,
    ThrusterLp,
    VscmgAllocation,
    VscmgAllocator,
    make_pwm_step_fractions,
)
from dqdrake.control import (
    AllocationCommand,
    EnvironmentModel,
    InertiaFreeGains,
    InertiaFreePoseTracker,
    PlanarPoseEstimate,
    WheelSpinUp,
)
from dqdrake.estimation import DqMekfImu, QMekf
from dqdrake.estimation import dq_mekf_imu as dq_mekf_imu_core
from dqdrake.estimation.dq_mekf_imu import ImuModel
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.platform.station import PlatformSensorsConfig, connect_unused_commands
from dqdrake.sensors.platform_sensors import butterworth
from dqdrake.systems import hold_first_sample
from dqdrake.units import DEG, RPM

CONTROL_PERIOD = 0.01  # the on-board computer's cycle [s] (§6.7: 100 Hz)
ESTIMATE_OUTPUTS = ("pose_estimate", "dual_velocity_estimate", "covariance_diagonal",
                    "bias_estimate", "innovation")  # fmt: skip
REFERENCE_INPUTS = (("reference_pose", 8), ("reference_dual_velocity", 6),
                    ("reference_dual_acceleration", 6))  # fmt: skip


@dc.dataclass
class ImuDirect:
    """§6.7.1: the IMU's filtered attitude and rate go straight to the controller."""


@dc.dataclass
class QMekfEstimator:
    """§6.7.2: the Q-MEKF on the camera's attitude q_ST and the rate gyros (Tables 13-14): the
    initial q_ST, b_omega [deg/s], the diagonals of P (6), Q (6) and R (4, the measured
    quaternion), and the rate [Hz]. The controller then works in T: the reference is q_DT."""

    q_ST_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    b_omega_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    P_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(4))
    rate_hz: float = 100.0


@dc.dataclass
class DqMekfImuEstimator:
    """§4.5 on VICON, the rate gyros and the IMU's accelerometer (Tables 15-17): the initial
    estimate (q_SI, r^I_CR/OI, b_omega [deg/s], b_v, b_n), the diagonals of P_tilde_0 (20,
    Eq. 154), Q (15, Eq. 153) and R (8), and the rate [Hz]."""

    q_SI_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_CR_OI_I_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_omega_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_v: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_n: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    P_tilde_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(20))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(15))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(8))
    rate_hz: float = 100.0


@dc.dataclass
class PlatformController:
    """The inertia-free pose tracker on the platform (Eq. 158 without gravity terms, §6.6):
    gains (scalars times identity), the initial v(M_hat) = [I11, I12, I13, I22, I23, I33, m],
    the time the controller is switched on [s] (zero commands and frozen adaptation before),
    an extra adaptation freeze [s], and whether it adapts. ``adapt_disturbance`` (beyond the
    seed's platform code, its §7.1 item 10.3): also adapt f_d_hat = [f_d, tau_d] in S by
    Eq. (161) with K_f, K_tau (scalars times identity) from ``f_d_0``, e.g. against the
    floor's slope; off, f_d_hat stays at ``f_d_0``."""

    K_r: float = 0.1
    K_q: float = 0.1
    K_v: float = 15.0
    K_omega: float = 15.0
    K_i: float = 1e4
    v_M_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(7))
    on_after: float = 0.0
    freeze_adaptation_until: float = 0.0
    adaptive: bool = True
    adapt_disturbance: bool = False
    K_f: float = 1.0
    K_tau: float = 1.0
    f_d_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))


def _input_names(system) -> tuple[str, ...]:
    return tuple(system.get_input_port(i).get_name() for i in range(system.num_input_ports()))


def on_board_hold(builder: DiagramBuilder, name: str, source: OutputPort, sink) -> None:
    """``source`` -> a ZeroOrderHold ``<name>_hold`` at the 100 Hz cycle, holding its t0 sample
    from the start -> ``sink`` (an input port)."""
    hold = builder.AddNamedSystem(
        f"{name}_hold", hold_first_sample(ZeroOrderHold(CONTROL_PERIOD, source.size()))
    )
    builder.Connect(source, hold.get_input_port())
    builder.Connect(hold.get_output_port(), sink)


class AttitudeMeasurementToPose(LeafSystem):
    """[k, q_SI] and [k, omega] measurements as the controller's pose and dual velocity (the
    translation zero: the 3-DOF stage turns about CR).

    .. pydrake_system::

        name: AttitudeMeasurementToPose
        input_ports:
        - attitude_measurement
        - angular_velocity_measurement
        output_ports:
        - pose
        - dual_velocity
    """

    def __init__(self) -> None:
        super().__init__()
        self._q = self.DeclareVectorInputPort("attitude_measurement", 5)
        self._w = self.DeclareVectorInputPort("angular_velocity_measurement", 4)
        self.DeclareVectorOutputPort(
            "pose", 8, self._calc_pose, prerequisites_of_calc={self._q.ticket()}
        )
        self.DeclareVectorOutputPort(
            "dual_velocity", 6, self._calc_velocity, prerequisites_of_calc={self._w.ticket()}
        )

    def _calc_pose(self, context: Context, out: BasicVector) -> None:
        q = self._q.Eval(context)[1:]
        out.SetFromVector(np.concatenate((q / np.linalg.norm(q), np.zeros(4))))

    def _calc_velocity(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(np.concatenate((self._w.Eval(context)[1:], np.zeros(3))))


def make_dq_mekf_imu(
    e: DqMekfImuEstimator, sensors: PlatformSensorsConfig, parameters: PlatformParameters
) -> DqMekfImu:
    """§4.5's filter with the seed's IMU sign convention, n = (a + R g)/c: g_I = -[0, 0, g]."""
    q_hat_0 = dq_from_pose(e.q_SI_0, r_I=e.r_CR_OI_I_0)
    P_0 = dq_mekf_imu_core.initial_covariance(q_hat_0, np.diag(e.P_tilde_0))
    b_0 = np.concatenate((e.b_omega_deg_s * DEG, e.b_v, e.b_n))
    imu = ImuModel(c=sensors.imu.c, r_AB_B=np.array(parameters.r_A_CR_S, float),
                   g_I=[0.0, 0.0, -parameters.g])  # fmt: skip
    return DqMekfImu(q_hat_0, b_0, P_0, np.diag(e.Q), np.diag(e.R), imu, 1.0 / e.rate_hz)


def make_q_mekf(e: QMekfEstimator) -> QMekf:
    """§6.7.2's Q-MEKF (Tables 13-14)."""
    return QMekf(e.q_ST_0, e.b_omega_deg_s * DEG, np.diag(e.P_0), np.diag(e.Q), np.diag(e.R),
                 1.0 / e.rate_hz)  # fmt: skip


class PlatformNavigation(Diagram):
    """The on-board estimate of the platform's pose and velocity, as the controller reads it.

    .. pydrake_system::

        name: PlatformNavigation
        input_ports:
        - <the station's measurement ports the estimator reads>
        output_ports:
        - pose
        - dual_velocity
        - q_SI
        - omega_SI_S
        - <the estimator's outputs>

    Inputs, by ``estimator``: :class:`ImuDirect` reads ``imu_attitude_measurement`` and
    ``imu_angular_velocity_measurement``; :class:`DqMekfImuEstimator` (the DQ-MEKF of §4.5)
    reads ``vicon_pose_measurement``, ``gyro_measurement`` and
    ``imu_specific_force_measurement``; :class:`QMekfEstimator` reads
    ``vision_attitude_position_measurement`` and ``gyro_measurement`` (and estimates q_ST:
    the pose relative to the target). The gyro samples pass the on-board Butterworth filter
    when ``sensors.rate_gyros.filter_cutoff_hz`` > 0.

    Outputs: ``pose`` (8) and ``dual_velocity`` (6), the estimate read once per 100 Hz cycle
    (the filter's a priori estimate for that instant, with the gyro sample of that instant)
    with the third coordinates of r^I_CR/OI and v^I_CR/I zeroed (§6.6); ``q_SI`` (4), the
    estimate's attitude, and ``omega_SI_S`` (3), the on-board angular velocity, for the
    allocators. With a filter, also its ``pose_estimate``, ``dual_velocity_estimate``,
    ``covariance_diagonal``, ``bias_estimate``, ``innovation`` and, for the DQ-MEKF,
    ``pose_covariance``.
    """

    def __init__(
        self,
        estimator,
        sensors: PlatformSensorsConfig | None = None,
        parameters: PlatformParameters | None = None,
    ) -> None:
        super().__init__()
        sensors = sensors or PlatformSensorsConfig()
        parameters = parameters or PlatformParameters()
        builder = DiagramBuilder()
        if isinstance(estimator, ImuDirect):
            measured = builder.AddNamedSystem("measured_pose", AttitudeMeasurementToPose())
            for port in ("attitude_measurement", "angular_velocity_measurement"):
                builder.ExportInput(measured.GetInputPort(port), f"imu_{port}")
            pose, velocity = measured.GetOutputPort("pose"), measured.GetOutputPort("dual_velocity")
            rate = builder.AddNamedSystem("imu_rate_value", Demultiplexer([1, 3]))
            builder.ConnectInput("imu_angular_velocity_measurement", rate.get_input_port())
            omega = rate.get_output_port(1)
            filter_ = None
        else:
            omega = self._gyros(builder, sensors)
            if isinstance(estimator, DqMekfImuEstimator):
                filter_ = builder.AddNamedSystem(
                    "estimator", make_dq_mekf_imu(estimator, sensors, parameters)
                )
                builder.ExportInput(filter_.GetInputPort("pose_measurement"),
                                    "vicon_pose_measurement")  # fmt: skip
                force = builder.AddNamedSystem("specific_force_value", Demultiplexer([1, 3]))
                builder.ExportInput(force.get_input_port(), "imu_specific_force_measurement")
                builder.Connect(
                    force.get_output_port(1), filter_.GetInputPort("specific_force_measurement")
                )
            elif isinstance(estimator, QMekfEstimator):
                filter_ = builder.AddNamedSystem("estimator", make_q_mekf(estimator))
                split = builder.AddNamedSystem("vision_split", Demultiplexer([5, 3]))
                builder.ExportInput(split.get_input_port(), "vision_attitude_position_measurement")
                builder.Connect(split.get_output_port(0), filter_.GetInputPort("pose_measurement"))
            else:
                raise TypeError(f"unknown estimator {type(estimator).__name__}")
            builder.Connect(omega, filter_.GetInputPort("gyro_measurement"))
            pose = filter_.GetOutputPort("pose_estimate")
            velocity = filter_.GetOutputPort("dual_velocity_estimate")
        planar = builder.AddNamedSystem("planar_view", PlanarPoseEstimate())
        for port, source in (("pose", pose), ("dual_velocity", velocity)):
            on_board_hold(builder, f"estimate_{port}", source, planar.GetInputPort(port))
            builder.ExportOutput(planar.GetOutputPort(port), port)
        attitude = builder.AddNamedSystem("onboard_attitude", Demultiplexer([4, 4]))
        builder.Connect(pose, attitude.get_input_port())
        builder.ExportOutput(attitude.get_output_port(0), "q_SI")
        builder.ExportOutput(omega, "omega_SI_S")
        if filter_ is not None:
            for port in ESTIMATE_OUTPUTS:
                builder.ExportOutput(filter_.GetOutputPort(port), port)
            if filter_.HasOutputPort("pose_covariance"):
                builder.ExportOutput(filter_.GetOutputPort("pose_covariance"), "pose_covariance")
        builder.BuildInto(self)
        self.measurements = _input_names(self)

    @staticmethod
    def _gyros(builder: DiagramBuilder, sensors: PlatformSensorsConfig) -> OutputPort:
        """The ``gyro_measurement`` input's omega_m, through the on-board Butterworth filter
        when the configuration has one."""
        g = sensors.rate_gyros
        split = builder.AddNamedSystem("gyro_value", Demultiplexer([1, 3]))
        builder.ExportInput(split.get_input_port(), "gyro_measurement")
        omega = split.get_output_port(1)
        if g.filter_cutoff_hz > 0.0:
            low_pass = builder.AddNamedSystem(
                "gyro_filter", butterworth(4, g.filter_cutoff_hz, g.rate_hz, 3)
            )
            builder.Connect(omega, low_pass.get_input_port())
            omega = low_pass.get_output_port()
        return omega


def make_inertia_free_tracker(c: PlatformController) -> InertiaFreePoseTracker:
    """Eq. (158) on the platform (§6.6): no gravity, J2 or gravity-gradient terms, the
    disturbance adapted only with ``adapt_disturbance``, the adaptation advanced once per
    100 Hz cycle."""
    gains = InertiaFreeGains(
        *(x * np.eye(3) for x in (c.K_r, c.K_q, c.K_v, c.K_omega)),
        c.K_i * np.eye(7),
        c.K_f * np.eye(3),
        c.K_tau * np.eye(3),
    )
    return InertiaFreePoseTracker(
        gains,
        EnvironmentModel(False, False, False),
        c.v_M_0,
        np.asarray(c.f_d_0, float),
        adaptive=c.adaptive,
        freeze_until=max(c.on_after, c.freeze_adaptation_until),
        adapt_disturbance=c.adapt_disturbance,
        period=CONTROL_PERIOD,
    )


class PlatformControlLaw(Diagram):
    """The inertia-free pose tracker (Eq. 158) on the on-board estimate, with the reference
    read once per 100 Hz cycle (with every input held, the law's once-per-cycle adaptation
    update is the exact integral over the cycle).

    .. pydrake_system::

        name: PlatformControlLaw
        input_ports:
        - pose
        - dual_velocity
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        output_ports:
        - dual_force
        - mass_inertia_estimate
        - disturbance_estimate

    ``pose``, ``dual_velocity``: :class:`PlatformNavigation`'s; the reference: a
    :class:`dqdrake.control.PlatformReference`'s ports. Outputs: the
    :class:`dqdrake.control.InertiaFreePoseTracker`'s.
    """

    def __init__(self, controller: PlatformController | None = None) -> None:
        super().__init__()
        builder = DiagramBuilder()
        tracker = builder.AddNamedSystem(
            "controller", make_inertia_free_tracker(controller or PlatformController())
        )
        for port in ("pose", "dual_velocity"):
            builder.ExportInput(tracker.GetInputPort(port), port)
        for port, size in REFERENCE_INPUTS:
            hold = builder.AddNamedSystem(
                f"{port}_hold", hold_first_sample(ZeroOrderHold(CONTROL_PERIOD, size))
            )
            builder.ExportInput(hold.get_input_port(), port)
            builder.Connect(hold.get_output_port(), tracker.GetInputPort(port))
        for port in ("dual_force", "mass_inertia_estimate", "disturbance_estimate"):
            builder.ExportOutput(tracker.GetOutputPort(port), port)
        builder.BuildInto(self)


class ThrusterActuation(Diagram):
    """The control dual force to valve commands (§6.4-§6.6): the allocators' command u, the
    LP at its rate, then PWM + Schmitt trigger.

    .. pydrake_system::

        name: ThrusterActuation
        input_ports:
        - dual_force
        - q_SI
        output_ports:
        - valve_command
        - force_torque_command
        - thrust_command
        - lp_status
        - first_infeasible_time
        - duty_cycle

    ``dual_force``: f^S_c = [f, tau] (6); ``q_SI``: the on-board attitude (4); with a plume
    ``keep_out`` also ``pose``, the estimated pose (8, CR's height included), and the output
    ``plume_hits`` (:class:`ThrusterAllocator`). The command is zero before ``on_after`` [s];
    ``plant_time_step``: the valves' sampling step (the open
    fraction of each step is commanded; 0: a continuous plant, 0/1 commands). For a discrete
    plant (``plant_integration``) the fractions come from a library system
    (:func:`make_pwm_step_fractions`), so no Python runs per plant step.
    """

    def __init__(
        self,
        actuators: ThrusterAllocation | None = None,
        parameters: PlatformParameters | None = None,
        configuration: str = "5dof",
        on_after: float = 0.0,
        plant_time_step: float = 1e-3,
        plant_integration: str = "discrete",
    ) -> None:
        super().__init__()
        a = actuators or ThrusterAllocation()
        p = parameters or PlatformParameters()
        builder = DiagramBuilder()
        command = builder.AddNamedSystem(
            "allocation_command", AllocationCommand(configuration, on_after)
        )
        T_max = np.asarray(p.T_max, float)
        keep_out = a.keep_out if a.keep_out is not None and a.keep_out.enforce else None
        lp = ThrusterLp(p.thruster_directions, p.thruster_positions, a.lp_margin * T_max,
                        weights=a.weights, policy=a.policy, solver=a.solver)  # fmt: skip
        allocator = builder.AddNamedSystem(
            "thruster_allocator",
            ThrusterAllocator(lp, 1.0 / a.rate_hz, configuration, keep_out),
        )
        pwm = builder.AddNamedSystem(
            "pwm_schmitt",
            PwmSchmitt(T_max, a.T_on, a.T_off, a.carrier_hz,
                       step=plant_time_step if plant_time_step > 0.0 else None),
        )  # fmt: skip
        builder.ExportInput(command.GetInputPort("dual_force"), "dual_force")
        builder.ExportInput(command.GetInputPort("q_SI"), "q_SI")
        builder.ConnectInput("q_SI", allocator.GetInputPort("q_SI"))
        if keep_out is not None:
            builder.ExportInput(allocator.GetInputPort("pose"), "pose")
            builder.ExportOutput(allocator.GetOutputPort("plume_hits"), "plume_hits")
        builder.Connect(command.GetOutputPort("force_torque_command"),
                        allocator.GetInputPort("force_torque_command"))  # fmt: skip
        builder.Connect(allocator.GetOutputPort("thrust_command"), pwm.get_input_port())
        valve_command = pwm.GetOutputPort("valve_command")
        if plant_integration == "discrete" and plant_time_step > 0.0:
            fractions = builder.AddNamedSystem(
                "pwm_step_fractions",
                make_pwm_step_fractions(T_max, a.T_on, a.T_off, a.carrier_hz, plant_time_step),
            )
            period = builder.AddNamedSystem(
                "pwm_period", Multiplexer([N_THRUSTERS, 2 * N_THRUSTERS + 1])
            )
            builder.Connect(allocator.GetOutputPort("thrust_command"), period.get_input_port(0))
            builder.Connect(pwm.GetOutputPort("period_state"), period.get_input_port(1))
            builder.Connect(period.get_output_port(), fractions.get_input_port())
            valve_command = fractions.get_output_port()
        builder.ExportOutput(valve_command, "valve_command")
        builder.ExportOutput(command.GetOutputPort("force_torque_command"), "force_torque_command")
        for port in ("thrust_command", "lp_status", "first_infeasible_time"):
            builder.ExportOutput(allocator.GetOutputPort(port), port)
        builder.ExportOutput(pwm.GetOutputPort("duty_cycle"), "duty_cycle")
        builder.BuildInto(self)
        self.measurements, self.commands = (), ("valve_command",)


class VscmgActuation(Diagram):
    """The control torque to gimbal-rate and wheel-acceleration commands (§6.3, §6.6): the
    steering law at its rate on the measured gimbal angles and wheel speeds, after the wheel
    spin-up (§6.7.2) when there is one.

    .. pydrake_system::

        name: VscmgActuation
        input_ports:
        - dual_force
        - q_SI
        - omega_SI_S
        - gamma_measurement
        - Omega_measurement
        output_ports:
        - gimbal_rate_command
        - wheel_acceleration_command
        - force_torque_command
        - allocation_diagnostics

    ``dual_force``: f^S_c (6); ``q_SI`` (4) and ``omega_SI_S`` (3): the on-board attitude and
    rate; ``gamma_measurement``, ``Omega_measurement``: the station's encoders and Hall sensors
    [k, z (4)]. The torque is zero before ``on_after`` [s], when the spin-up (if any) ends.
    """

    def __init__(
        self,
        actuators: VscmgAllocation | None = None,
        parameters: PlatformParameters | None = None,
        configuration: str = "3dof",
        on_after: float = 0.0,
    ) -> None:
        super().__init__()
        a = actuators or VscmgAllocation()
        p = parameters or PlatformParameters()
        builder = DiagramBuilder()
        command = builder.AddNamedSystem(
            "allocation_command", AllocationCommand(configuration, on_after)
        )
        allocator = builder.AddNamedSystem(
            "vscmg_allocator",
            VscmgAllocator(Cluster.from_parameters(p), a, two_plus_one=configuration == "2+1dof"),
        )
        builder.ExportInput(command.GetInputPort("dual_force"), "dual_force")
        builder.ExportInput(command.GetInputPort("q_SI"), "q_SI")
        builder.ConnectInput("q_SI", allocator.GetInputPort("q_SI"))
        builder.ExportInput(allocator.GetInputPort("omega_SI_S"), "omega_SI_S")
        builder.Connect(command.GetOutputPort("torque_command"),
                        allocator.GetInputPort("torque_command"))  # fmt: skip
        measured = {}
        for port in ("gamma", "Omega"):
            split = builder.AddNamedSystem(f"{port}_value", Demultiplexer([1, 4]))
            builder.ExportInput(split.get_input_port(), f"{port}_measurement")
            measured[port] = split.get_output_port(1)
            builder.Connect(measured[port], allocator.GetInputPort(port))
        commands = allocator
        if a.spin_up_rpm > 0.0:
            operational = np.asarray(a.operational, float)
            commands = builder.AddNamedSystem(
                "wheel_spin_up",
                WheelSpinUp(on_after, a.spin_up_rpm * RPM * operational, a.spin_up_acceleration),
            )
            for port in ("gimbal_rate_command", "wheel_acceleration_command"):
                builder.Connect(allocator.GetOutputPort(port), commands.GetInputPort(port))
            builder.Connect(measured["Omega"], commands.GetInputPort("Omega"))
        for port in ("gimbal_rate_command", "wheel_acceleration_command"):
            builder.ExportOutput(commands.GetOutputPort(port), port)
        builder.ExportOutput(command.GetOutputPort("force_torque_command"), "force_torque_command")
        builder.ExportOutput(allocator.GetOutputPort("diagnostics"), "allocation_diagnostics")
        builder.BuildInto(self)
        self.measurements = ("gamma_measurement", "Omega_measurement")
        self.commands = ("gimbal_rate_command", "wheel_acceleration_command")


def make_actuation(
    actuators,
    parameters: PlatformParameters,
    configuration: str,
    on_after: float,
    plant_time_step: float,
    plant_integration: str = "discrete",
) -> Diagram:
    """:class:`ThrusterActuation` or :class:`VscmgActuation`, by the type of ``actuators``."""
    if isinstance(actuators, ThrusterAllocation):
        return ThrusterActuation(actuators, parameters, configuration, on_after, plant_time_step,
                                 plant_integration)  # fmt: skip
    if isinstance(actuators, VscmgAllocation):
        return VscmgActuation(actuators, parameters, configuration, on_after)
    raise TypeError(f"unknown actuators {type(actuators).__name__}")


def connect_by_name(builder: DiagramBuilder, source, sink, names) -> None:
    """Connect ``source``'s output port to ``sink``'s input port of the same name, for each
    of ``names`` (e.g. a flight computer's ``measurements`` from a station, its ``commands``
    to the station)."""
    for name in names:
        builder.Connect(source.GetOutputPort(name), sink.GetInputPort(name))


def connect_platform_loop(builder: DiagramBuilder, reference, station, computer) -> None:
    """Wire a :class:`PlatformFlightComputer` between its station and the reference: the
    station's ``measurements`` into the computer, the reference's pose, dual velocity and
    dual acceleration into its ``reference_*`` inputs, its ``commands`` into the station, and
    the station's other commands held (:func:`connect_unused_commands`)."""
    connect_by_name(builder, station, computer, computer.measurements)
    for port in ("pose", "dual_velocity", "dual_acceleration"):
        builder.Connect(reference.GetOutputPort(port), computer.GetInputPort(f"reference_{port}"))
    connect_by_name(builder, computer, station, computer.commands)
    connect_unused_commands(builder, station, computer.commands)


class PlatformFlightComputer(Diagram):
    """The on-board computer of a platform experiment: :class:`PlatformNavigation`, then
    :class:`PlatformControlLaw`, then the actuation (:class:`ThrusterActuation` or
    :class:`VscmgActuation`).

    .. pydrake_system::

        name: PlatformFlightComputer
        input_ports:
        - <the station's measurement ports the estimator and the actuation read>
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        output_ports:
        - <the commands: valve_command, or gimbal_rate_command and wheel_acceleration_command>
        - <every output of the navigation, the law and the actuation but the commands>

    Inputs are named as the station's outputs (``measurements``: their names) and as a
    :class:`dqdrake.control.PlatformReference`'s, prefixed ``reference_``; outputs as the
    station's inputs (``commands``), plus what the parts report (the estimator's outputs,
    ``dual_force``, ``mass_inertia_estimate``, ``force_torque_command``, the LP status, ...).
    Subsystems: ``navigation``, ``control_law``, ``actuation``.
    """

    def __init__(
        self,
        estimator,
        controller: PlatformController,
        actuators,
        configuration: str,
        sensors: PlatformSensorsConfig | None = None,
        parameters: PlatformParameters | None = None,
        plant_time_step: float = 1e-3,
        plant_integration: str = "discrete",
    ) -> None:
        super().__init__()
        parameters = parameters or PlatformParameters()
        builder = DiagramBuilder()
        navigation = builder.AddNamedSystem(
            "navigation", PlatformNavigation(estimator, sensors, parameters)
        )
        law = builder.AddNamedSystem("control_law", PlatformControlLaw(controller))
        actuation = builder.AddNamedSystem(
            "actuation",
            make_actuation(actuators, parameters, configuration, controller.on_after,
                           plant_time_step, plant_integration),
        )  # fmt: skip
        for port in ("pose", "dual_velocity"):
            builder.Connect(navigation.GetOutputPort(port), law.GetInputPort(port))
        builder.Connect(law.GetOutputPort("dual_force"), actuation.GetInputPort("dual_force"))
        for port in ("q_SI", "omega_SI_S"):
            if actuation.HasInputPort(port):
                builder.Connect(navigation.GetOutputPort(port), actuation.GetInputPort(port))
        if actuation.HasInputPort("pose"):  # the plume keep-out: the estimate, height included
            estimate = "pose_estimate" if navigation.HasOutputPort("pose_estimate") else "pose"
            builder.Connect(navigation.GetOutputPort(estimate), actuation.GetInputPort("pose"))
        # The station's measurements (the actuation's encoder and Hall ports too) and the
        # reference are the computer's inputs.
        self.measurements = navigation.measurements + actuation.measurements
        self.commands = actuation.commands
        for name in self.measurements:
            part = navigation if navigation.HasInputPort(name) else actuation
            builder.ExportInput(part.GetInputPort(name), name)
        for name, _ in REFERENCE_INPUTS:
            builder.ExportInput(law.GetInputPort(name), name)
        for part, skip in ((navigation, ("pose", "dual_velocity", "q_SI", "omega_SI_S")),
                           (law, ()), (actuation, ())):  # fmt: skip
            for i in range(part.num_output_ports()):
                port = part.get_output_port(i)
                if port.get_name() not in skip:
                    builder.ExportOutput(port, port.get_name())
        builder.BuildInto(self)
