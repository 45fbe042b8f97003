"""The platform experiments of seed §6.7 as one Diagram per scenario (``kind: platform``).

reference ───────────────────────────────┐
platform ─► sensors ─► estimator ─► planar view (§6.6) ─► inertia-free law (Eq. 158)
   ▲                                                              │
   │      thrusters: LP (§6.4, 100 Hz) ─► PWM + Schmitt (§6.5) ◄──┤ allocation command
   └───── VSCMGs:    steering (§6.3, 100 Hz) ◄── encoders, Hall ◄─┘ (zero before on_after)

Estimators: the IMU straight in (§6.7.1), or the DQ-MEKF of §4.5 on VICON, the rate gyros and
the IMU's accelerometer (§6.7.3-§6.7.4). Sensor noise streams: rate gyros 10, encoders 11,
Hall 12, VICON 13, vision 14, IMU 15.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Demultiplexer,
    LogVectorOutput,
    ZeroOrderHold,
)

from dqdrake.algebra import dq_conj, dq_from_pose, dq_mul, euler321_to_quat, quat_to_rotation
from dqdrake.allocation import Cluster, VscmgAllocationConfig, VscmgAllocator
from dqdrake.allocation.allocator_systems import ThrusterAllocator
from dqdrake.allocation.pwm import PwmSchmitt
from dqdrake.allocation.thruster_lp import ThrusterLp
from dqdrake.control.euler_reference import EulerSinusoid
from dqdrake.control.inertia_free import EnvironmentModel, InertiaFreeGains
from dqdrake.control.inertia_free_tracker import InertiaFreePoseTracker
from dqdrake.control.platform_control import AllocationCommand, PlanarPoseEstimate, WheelSpinUp
from dqdrake.control.platform_reference import (
    DelayedEulerSinusoid,
    FivePhasePose,
    PlatformReference,
    SteppedAttitude,
)
from dqdrake.dynamics import desired_velocity_in_body
from dqdrake.estimation import DqMekfImu, QMekf, dq_mekf_imu
from dqdrake.estimation.dq_mekf_imu import ImuModel
from dqdrake.platform.parameters import RPM
from dqdrake.platform.platform_system import PlatformPlant
from dqdrake.platform.scenario_schema import (
    DqMekfImuEstimator,
    EulerSinusoidReference,
    FivePhasePoseReference,
    ImuDirect,
    PlatformScenario,
    QMekfEstimator,
    VscmgAllocation,
    validate_platform,
)
from dqdrake.sensors import CrossbowImu, gimbal_encoders, hall_sensors
from dqdrake.sensors.platform_sensors import ImuConfig, butterworth, rate_gyros, vicon, vision

DEG = np.pi / 180.0
CONTROL_PERIOD = 0.01  # the on-board computer's cycle [s] (§6.7: 100 Hz)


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


def make_profile(s: PlatformScenario):
    """The reference profile of the scenario (:mod:`dqdrake.control.platform_reference`)."""
    r = s.reference
    if isinstance(r, EulerSinusoidReference):
        sinusoid = EulerSinusoid(amplitude=r.amplitude_deg * DEG, period=r.period)
        return DelayedEulerSinusoid(sinusoid, r.start, r.hold_deg * DEG, r.r_I)
    if isinstance(r, FivePhasePoseReference):
        return FivePhasePose(
            tuple(r.centre), r.radius, r.filter_only, r.hold, r.arc, r.line, r.final_hold
        )
    raise TypeError(f"unknown reference {type(r).__name__}")


def target_profile(s: PlatformScenario) -> SteppedAttitude:
    """The vision target T's motion relative to I (§6.7.2: turned by hand three times)."""
    v = s.sensors.vision
    return SteppedAttitude(
        v.target_euler_deg * DEG,
        tuple(v.rotation_times),
        tuple(DEG * np.asarray(v.rotations_deg)),
        v.rotation_duration,
        v.r_OT_OI_I,
    )


class RelativePose(LeafSystem):
    """The platform's pose and dual velocity relative to a moving frame T.

    .. pydrake_system::

        name: RelativePose
        input_ports:
        - pose
        - dual_velocity
        - target_pose
        - target_dual_velocity
        output_ports:
        - pose
        - dual_velocity

    q_ST = q_TI* q_SI (8) and w^S_S/T = w^S_S/I - q_ST* w^T_T/I q_ST (6, Eq. 55).
    """

    def __init__(self) -> None:
        super().__init__()
        self._q = self.DeclareVectorInputPort("pose", 8)
        self._w = self.DeclareVectorInputPort("dual_velocity", 6)
        self._q_T = self.DeclareVectorInputPort("target_pose", 8)
        self._w_T = self.DeclareVectorInputPort("target_dual_velocity", 6)
        poses = {self._q.ticket(), self._q_T.ticket()}
        self.DeclareVectorOutputPort("pose", 8, self._calc_pose, prerequisites_of_calc=poses)
        self.DeclareVectorOutputPort(
            "dual_velocity",
            6,
            self._calc_velocity,
            prerequisites_of_calc=poses | {self._w.ticket(), self._w_T.ticket()},
        )

    def _q_ST(self, context: Context) -> np.ndarray:
        return dq_mul(dq_conj(self._q_T.Eval(context)), self._q.Eval(context))

    def _calc_pose(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(self._q_ST(context))

    def _calc_velocity(self, context: Context, out: BasicVector) -> None:
        w_T = desired_velocity_in_body(self._q_ST(context), self._w_T.Eval(context))
        out.SetFromVector(self._w.Eval(context) - w_T)


def platform_parameters(s: PlatformScenario):
    """The scenario's parameters with CR at the initial state's height (K_I down)."""
    return dc.replace(s.platform, cr_height=float(s.initial_state.r_CR_OI_I[2]))


def imu_config(s: PlatformScenario) -> ImuConfig:
    c = s.sensors.imu
    return ImuConfig(
        rate_hz=c.rate_hz,
        gyro_sigma=c.gyro_sigma_deg_s * DEG,
        gyro_bias=c.gyro_bias_deg_s * DEG,
        gyro_drift=c.gyro_drift_deg_s2 * DEG,
        attitude_sigma=c.attitude_sigma,
        accel_sigma=c.accel_sigma,
        accel_bias=c.accel_bias,
        c=c.c,
        g=s.platform.g,
        R_I_Itrue=quat_to_rotation(euler321_to_quat(*(c.misalignment_deg * DEG))),
        filter_cutoff_hz=c.filter_cutoff_hz,
        filter_order=c.filter_order,
    )


def make_dq_mekf_imu(s: PlatformScenario, e: DqMekfImuEstimator) -> DqMekfImu:
    """§4.5's filter with the seed's IMU sign convention, n = (a + R g)/c: g_I = -[0, 0, g]."""
    q_hat_0 = dq_from_pose(e.q_SI_0, r_I=e.r_CR_OI_I_0)
    P_0 = dq_mekf_imu.initial_covariance(q_hat_0, np.diag(e.P_tilde_0))
    b_0 = np.concatenate((e.b_omega_deg_s * DEG, e.b_v, e.b_n))
    imu = ImuModel(c=s.sensors.imu.c, r_AB_B=s.platform.r_A_CR_S, g_I=[0.0, 0.0, -s.platform.g])
    return DqMekfImu(q_hat_0, b_0, P_0, np.diag(e.Q), np.diag(e.R), imu, 1.0 / e.rate_hz)


def _strip_counter(builder: DiagramBuilder, name: str, port, size: int):
    """The value part z of a [k, z] measurement port."""
    split = builder.AddNamedSystem(name, Demultiplexer([1, size]))
    builder.Connect(port, split.get_input_port())
    return split.get_output_port(1)


def _on_board_hold(builder: DiagramBuilder, name: str, source, sink, size: int) -> None:
    """``source`` -> a ZeroOrderHold at the on-board computer's 100 Hz cycle -> ``sink``."""
    hold = builder.AddNamedSystem(f"{name}_hold", ZeroOrderHold(CONTROL_PERIOD, size))
    builder.Connect(source, hold.get_input_port())
    builder.Connect(hold.get_output_port(), sink)


def _add_rate_gyros(builder: DiagramBuilder, s: PlatformScenario, platform):
    """The rate gyros on the platform's omega^S_S/I, through their Butterworth filter if
    the scenario has one; returns the port of the on-board angular velocity (3)."""
    g = s.sensors.rate_gyros
    gyros = builder.AddNamedSystem(
        "rate_gyros",
        rate_gyros(s.seed, rate_hz=g.rate_hz, sigma=g.sigma_deg_s * DEG,
                   bias=g.bias_deg_s * DEG, drift=g.drift_deg_s2 * DEG),
    )  # fmt: skip
    builder.Connect(platform.GetOutputPort("omega_SI_S"), gyros.get_input_port())
    omega = _strip_counter(builder, "gyro_value", gyros.get_output_port(), 3)
    if g.filter_cutoff_hz > 0.0:
        low_pass = builder.AddNamedSystem(
            "gyro_filter", butterworth(4, g.filter_cutoff_hz, g.rate_hz, 3)
        )
        builder.Connect(omega, low_pass.get_input_port())
        omega = low_pass.get_output_port()
    return omega


def build_platform_diagram(s: PlatformScenario) -> Diagram:
    """The Diagram of a platform scenario, with ``log_*`` loggers."""
    validate_platform(s)
    builder = DiagramBuilder()
    p = platform_parameters(s)
    a = s.actuators
    vscmgs = isinstance(a, VscmgAllocation)
    operational = tuple(bool(x) for x in a.operational) if vscmgs else (False,) * 4
    f = s.floor
    slope_map = (f.map_x, f.map_y, f.map_f_x, f.map_f_y) if np.size(f.map_x) else None
    floor = {"slope": f.slope, "slope_map": slope_map} if s.configuration != "3dof" else {}
    platform = builder.AddNamedSystem(
        "platform",
        PlatformPlant(
            p,
            s.configuration,
            s.plant_time_step,
            operational=operational,
            thruster_health=s.thruster_health,
            **floor,
        ),
    )
    logs = {}
    for name in ("pose", "dual_velocity", "q_SI", "omega_SI_S", "r_CR_OI_I", "v_CR_I_I",
                 "gamma", "gamma_dot", "Omega", "state"):  # fmt: skip
        logs[f"truth_{name}" if name in ("pose", "dual_velocity") else name] = (
            platform.GetOutputPort(name)
        )

    imu = builder.AddNamedSystem("imu", CrossbowImu(imu_config(s), seed=s.seed))
    for port, source in (("q_SI", "q_SI"), ("omega_SI_S", "omega_SI_S"),
                         ("acceleration_A_S", "imu_acceleration")):  # fmt: skip
        builder.Connect(platform.GetOutputPort(source), imu.GetInputPort(port))

    e = s.estimator
    if isinstance(e, ImuDirect):
        measured = builder.AddNamedSystem("measured_pose", AttitudeMeasurementToPose())
        for port in ("attitude_measurement", "angular_velocity_measurement"):
            builder.Connect(imu.GetOutputPort(port), measured.GetInputPort(port))
        pose, velocity = measured.GetOutputPort("pose"), measured.GetOutputPort("dual_velocity")
        omega_onboard = _strip_counter(
            builder, "imu_rate_value", imu.GetOutputPort("angular_velocity_measurement"), 3
        )
    elif isinstance(e, DqMekfImuEstimator):
        omega_onboard = _add_rate_gyros(builder, s, platform)
        v = s.sensors.vicon
        camera = builder.AddNamedSystem(
            "vicon",
            vicon(
                s.seed,
                rate_hz=v.rate_hz,
                sigma_q=v.sigma_q,
                sigma_r=v.sigma_r,
                dropout_windows=[tuple(w) for w in v.dropout_windows],
                dropout_probability=v.dropout_probability,
            ),
        )
        builder.Connect(platform.GetOutputPort("pose"), camera.get_input_port())
        estimator = builder.AddNamedSystem("estimator", make_dq_mekf_imu(s, e))
        builder.Connect(
            camera.GetOutputPort("pose_measurement"), estimator.GetInputPort("pose_measurement")
        )
        builder.Connect(omega_onboard, estimator.GetInputPort("gyro_measurement"))
        builder.Connect(
            _strip_counter(
                builder, "specific_force_value", imu.GetOutputPort("specific_force_measurement"), 3
            ),
            estimator.GetInputPort("specific_force_measurement"),
        )
        logs["pose_covariance"] = estimator.GetOutputPort("pose_covariance")
    elif isinstance(e, QMekfEstimator):
        # §6.7.2: the controller works relative to the target T (its reference is q_DT).
        omega_onboard = _add_rate_gyros(builder, s, platform)
        target = builder.AddNamedSystem("target", PlatformReference(target_profile(s)))
        relative = builder.AddNamedSystem("relative_pose", RelativePose())
        for port in ("pose", "dual_velocity"):
            builder.Connect(platform.GetOutputPort(port), relative.GetInputPort(port))
            builder.Connect(target.GetOutputPort(port), relative.GetInputPort(f"target_{port}"))
            logs[f"truth_{port}"] = relative.GetOutputPort(port)
        logs["target_pose"] = target.GetOutputPort("pose")
        v = s.sensors.vision
        camera = builder.AddNamedSystem(
            "vision", vision(None, s.seed, rate_hz=v.rate_hz, sigma_q=v.sigma_q,
                             sigma_r=v.sigma_r, latency=v.latency),
        )  # fmt: skip
        builder.Connect(relative.GetOutputPort("pose"), camera.get_input_port())
        split = builder.AddNamedSystem("vision_split", Demultiplexer([5, 3]))
        builder.Connect(
            camera.GetOutputPort("attitude_position_measurement"), split.get_input_port()
        )
        estimator = builder.AddNamedSystem(
            "estimator",
            QMekf(e.q_ST_0, e.b_omega_deg_s * DEG, np.diag(e.P_0), np.diag(e.Q), np.diag(e.R),
                  1.0 / e.rate_hz),
        )  # fmt: skip
        builder.Connect(split.get_output_port(0), estimator.GetInputPort("pose_measurement"))
        builder.Connect(omega_onboard, estimator.GetInputPort("gyro_measurement"))
    else:
        raise TypeError(f"unknown estimator {type(e).__name__}")
    if not isinstance(e, ImuDirect):
        pose = estimator.GetOutputPort("pose_estimate")
        velocity = estimator.GetOutputPort("dual_velocity_estimate")
        for port in ("pose_estimate", "dual_velocity_estimate", "covariance_diagonal",
                     "bias_estimate", "innovation"):  # fmt: skip
            logs[port] = estimator.GetOutputPort(port)

    # The on-board computer reads the estimate once per 100 Hz cycle (the filter's a priori
    # estimate for that instant, with the gyro sample of that instant).
    planar = builder.AddNamedSystem("planar_view", PlanarPoseEstimate())
    for port, source, size in (("pose", pose, 8), ("dual_velocity", velocity, 6)):
        _on_board_hold(builder, f"estimate_{port}", source, planar.GetInputPort(port), size)
    reference = builder.AddNamedSystem("reference", PlatformReference(make_profile(s)))
    c = s.controller
    gains = InertiaFreeGains(
        *(x * np.eye(3) for x in (c.K_r, c.K_q, c.K_v, c.K_omega)),
        c.K_i * np.eye(7),
        np.eye(3),
        np.eye(3),
    )
    controller = builder.AddNamedSystem(
        "controller",
        InertiaFreePoseTracker(
            gains,
            EnvironmentModel(False, False, False),
            c.v_M_0,
            np.zeros(6),
            adaptive=c.adaptive,
            freeze_until=max(c.on_after, c.freeze_adaptation_until),
            adapt_disturbance=False,
            period=CONTROL_PERIOD,
        ),
    )
    for port in ("pose", "dual_velocity"):
        builder.Connect(planar.GetOutputPort(port), controller.GetInputPort(port))
    # The reference is sampled at the same cycle: with every input held, the law's once-per-
    # cycle adaptation update is the exact integral over the cycle.
    for port, size in (("pose", 8), ("dual_velocity", 6), ("dual_acceleration", 6)):
        _on_board_hold(builder, f"reference_{port}", reference.GetOutputPort(port),
                       controller.GetInputPort(f"reference_{port}"), size)  # fmt: skip
    command = builder.AddNamedSystem(
        "allocation_command", AllocationCommand(s.configuration, c.on_after)
    )
    builder.Connect(controller.GetOutputPort("dual_force"), command.GetInputPort("dual_force"))
    attitude = builder.AddNamedSystem("onboard_attitude", Demultiplexer([4, 4]))
    builder.Connect(pose, attitude.get_input_port())
    q_onboard = attitude.get_output_port(0)
    builder.Connect(q_onboard, command.GetInputPort("q_SI"))
    logs.update(
        reference_pose=reference.GetOutputPort("pose"),
        reference_dual_velocity=reference.GetOutputPort("dual_velocity"),
        dual_force=controller.GetOutputPort("dual_force"),
        mass_inertia_estimate=controller.GetOutputPort("mass_inertia_estimate"),
        disturbance_estimate=controller.GetOutputPort("disturbance_estimate"),
        force_torque_command=command.GetOutputPort("force_torque_command"),
    )

    if vscmgs:
        zeros = builder.AddNamedSystem("no_thrust", ConstantVectorSource(np.zeros(12)))
        builder.Connect(zeros.get_output_port(), platform.GetInputPort("valve_command"))
        allocator = builder.AddNamedSystem(
            "vscmg_allocator",
            VscmgAllocator(
                Cluster.from_parameters(p),
                VscmgAllocationConfig(
                    mode=a.mode,
                    w1=a.w1,
                    w2=a.w2,
                    k2=a.k2,
                    operational=operational,
                    deadzone_compensation=np.radians(a.deadzone_compensation_deg_s),
                ),
                period=1.0 / a.rate_hz,
                two_plus_one=s.configuration == "2+1dof",
            ),
        )
        builder.Connect(
            command.GetOutputPort("torque_command"), allocator.GetInputPort("torque_command")
        )
        sigmas = {
            "gamma": DEG * s.sensors.encoder_sigma_deg,
            "Omega": RPM * s.sensors.hall_sigma_rpm,
        }
        for make, port in ((gimbal_encoders, "gamma"), (hall_sensors, "Omega")):
            sensor = builder.AddNamedSystem(
                f"{port}_sensor",
                make(seed=s.seed, sigma=sigmas[port] * np.asarray(operational, float)),
            )
            builder.Connect(platform.GetOutputPort(port), sensor.get_input_port())
            measured = _strip_counter(builder, f"{port}_value", sensor.get_output_port(), 4)
            builder.Connect(measured, allocator.GetInputPort(port))
            if port == "Omega":
                Omega_measured = measured
        builder.Connect(omega_onboard, allocator.GetInputPort("omega_SI_S"))
        builder.Connect(q_onboard, allocator.GetInputPort("q_SI"))
        commands = allocator
        if a.spin_up_rpm > 0.0:
            commands = builder.AddNamedSystem(
                "wheel_spin_up",
                WheelSpinUp(c.on_after, a.spin_up_rpm * RPM * np.asarray(operational, float),
                            a.spin_up_acceleration),
            )  # fmt: skip
            for port in ("gimbal_rate_command", "wheel_acceleration_command"):
                builder.Connect(allocator.GetOutputPort(port), commands.GetInputPort(port))
            builder.Connect(Omega_measured, commands.GetInputPort("Omega"))
        for port in ("gimbal_rate_command", "wheel_acceleration_command"):
            builder.Connect(commands.GetOutputPort(port), platform.GetInputPort(port))
            logs[port] = commands.GetOutputPort(port)
        logs["allocation_diagnostics"] = allocator.GetOutputPort("diagnostics")
    else:
        for port in ("gimbal_rate_command", "wheel_acceleration_command"):
            zeros = builder.AddNamedSystem(f"no_{port}", ConstantVectorSource(np.zeros(4)))
            builder.Connect(zeros.get_output_port(), platform.GetInputPort(port))
        T_max = np.asarray(p.T_max, float)
        lp = ThrusterLp(
            p.thruster_directions,
            p.thruster_positions,
            a.lp_margin * T_max,
            weights=a.weights,
            policy=a.policy,
            solver=a.solver,
        )
        allocator = builder.AddNamedSystem(
            "thruster_allocator", ThrusterAllocator(lp, 1.0 / a.rate_hz, s.configuration)
        )
        builder.Connect(
            command.GetOutputPort("force_torque_command"),
            allocator.GetInputPort("force_torque_command"),
        )
        builder.Connect(q_onboard, allocator.GetInputPort("q_SI"))
        pwm = builder.AddNamedSystem(
            "pwm_schmitt", PwmSchmitt(T_max, a.T_on, a.T_off, a.carrier_hz, step=s.plant_time_step)
        )
        builder.Connect(allocator.GetOutputPort("thrust_command"), pwm.get_input_port())
        builder.Connect(pwm.GetOutputPort("valve_command"), platform.GetInputPort("valve_command"))
        logs.update(
            thrust_command=allocator.GetOutputPort("thrust_command"),
            lp_status=allocator.GetOutputPort("lp_status"),
            duty_cycle=pwm.GetOutputPort("duty_cycle"),
            thrust=platform.GetOutputPort("thrust"),
        )
    for name, port in logs.items():
        LogVectorOutput(port, builder, s.simulation.log_period).set_name(f"log_{name}")
    diagram = builder.Build()
    diagram.set_name(s.name)
    return diagram


def create_platform_context(s: PlatformScenario, diagram: Diagram) -> Context:
    """The scenario's initial platform state, VSCMG state and servo references, and the IMU
    filters in steady state for the t = 0 sample."""
    context = diagram.CreateDefaultContext()
    context.SetTime(s.start_time)
    context.SetAccuracy(s.simulation.accuracy)
    i = s.initial_state
    platform = diagram.GetSubsystemByName("platform")
    platform_context = platform.GetMyMutableContextFromRoot(context)
    model = platform.model
    plant = model.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    R_IS = quat_to_rotation(euler321_to_quat(*(i.euler_deg * DEG)))
    if model.has_floor:
        floor = plant.GetJointByName("floor")
        floor.set_translation(plant_context, i.r_CR_OI_I[:2])
        floor.set_rotation(plant_context, 0.0)
        floor.set_translational_velocity(plant_context, i.v_CR_I_I[:2])
    if model.has_ball:
        ball = plant.GetJointByName("air_bearing")
        # With the lower stage at zero yaw, the ball's roll-pitch-yaw are S's 3-2-1 angles.
        ball.set_angles(plant_context, (i.euler_deg * DEG)[::-1])
        ball.set_angular_velocity(plant_context, R_IS @ (i.omega_deg_s * DEG))
    platform.set_vscmg_state(platform_context, i.gamma_deg * DEG, np.zeros(4), i.Omega_rpm * RPM)
    imu = diagram.GetSubsystemByName("imu")
    imu.initialize(imu.GetMyMutableContextFromRoot(context))
    # The on-board holds start with the t0 sample, not zeros, for whoever reads them at t0.
    for hold in diagram.GetSystems():
        if isinstance(hold, ZeroOrderHold):
            hold_context = hold.GetMyMutableContextFromRoot(context)
            hold_context.SetDiscreteState(hold.get_input_port().Eval(hold_context))
    return context


def platform_stop_check(diagram: Diagram):
    """Stops the run at a wheel over its speed limit or an infeasible LP under ``stop``."""
    platform = diagram.GetSubsystemByName("platform")
    allocator = (
        diagram.GetSubsystemByName("thruster_allocator")
        if diagram.HasSubsystemNamed("thruster_allocator")
        else None
    )

    def check(context: Context) -> str | None:
        reason = platform.limit_violation(platform.GetMyContextFromRoot(context))
        if reason is None and allocator is not None:
            reason = allocator.stop_reason(allocator.GetMyContextFromRoot(context))
        return reason

    return check


REQUIRED_KEYS = ("kind", "name", "configuration", "initial_state", "reference", "estimator",
                 "controller", "actuators", "simulation")  # fmt: skip


def _register() -> None:
    from dqdrake.analysis.platform_metrics import platform_metrics
    from dqdrake.analysis.platform_plots import write_platform_outputs
    from dqdrake.scenario.kinds import ScenarioKind, register_kind

    register_kind(
        ScenarioKind(
            name="platform",
            schema=PlatformScenario,
            required_keys=REQUIRED_KEYS,
            validate=validate_platform,
            build_diagram=build_platform_diagram,
            metrics=platform_metrics,
            write_outputs=write_platform_outputs,
        )
    )


_register()
