"""Diagram builders: one function wires the closed loop of a scenario.

reference ─► controller ─► (- known environment) ─► f_c ─► (+ environment) ─► chaser plant ─┐
                 ▲                                                                          │
                 └──────────────────────── pose, dual velocity ◄────────────────────────────┘

Without an environment (§3.3.1) the controller's dual force drives the plant directly.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    Adder,
    Demultiplexer,
    Gain,
    LogVectorOutput,
    Saturation,
    ZeroOrderHold,
)

from dqdrake.algebra import (
    dq_from_pose,
    dq_mul,
    dual_inertia_matrix,
    vectorize_dual_inertia,
)
from dqdrake.analysis.delta_v import DeltaV
from dqdrake.control import (
    DualVelocityReference,
    InertialFromRelative,
    PoseError,
    SinusoidalDualVelocity,
    VelocityFeedbackPoseTracker,
    VelocityFreePoseTracker,
)
from dqdrake.control.inertia_free import EnvironmentModel, InertiaFreeGains
from dqdrake.control.inertia_free_tracker import InertiaFreePoseTracker
from dqdrake.dynamics import desired_velocity_in_body, error_dual_quaternion
from dqdrake.estimation import DqMekf, initial_covariance
from dqdrake.orbit import ChaserPlant
from dqdrake.orbit.elements import GEO, MOLNIYA
from dqdrake.orbit.environment_system import OrbitalEnvironment
from dqdrake.orbit.target_frame import target_frame_pose
from dqdrake.orbit.target_reference import (
    ApproachCircumnavigateDock as ApproachCircumnavigateDockMotion,
)
from dqdrake.orbit.target_reference import (
    EllipseMotion,
    TargetReference,
    TriangleWaveIdentification,
)
from dqdrake.scenario.schema import (
    Branch,
    DqMekfEstimator,
    Ellipse,
    InertiaFree,
    OrbitalReference,
    Scenario,
    SinusoidalReference,
    VelocityFeedback,
    VelocityFree,
    validate,
)
from dqdrake.scenario.schema import TriangleWaveIdentification as TriangleWaveIdentificationConfig
from dqdrake.sensors import PoseSensor

ORBITS = {"molniya": MOLNIYA, "geo": GEO}


def make_reference_profile(reference: SinusoidalReference) -> SinusoidalDualVelocity:
    return SinusoidalDualVelocity(
        omega_amplitude=reference.omega_amplitude,
        omega_frequency=reference.omega_frequency_hz,
        omega_phase=np.radians(reference.omega_phase_deg),
        v_amplitude=reference.v_amplitude,
        v_frequency=reference.v_frequency_hz,
        v_phase=np.radians(reference.v_phase_deg),
    )


def make_reference(reference: SinusoidalReference | OrbitalReference) -> LeafSystem:
    """The system whose outputs are q_DI, w^D_D/I and its derivative."""
    if isinstance(reference, SinusoidalReference):
        q_DI_0 = dq_from_pose(reference.q_DI_0, r_I=reference.r_DI_I_0)
        return DualVelocityReference(make_reference_profile(reference), q_DI_0)
    elements = ORBITS[reference.orbit]
    r, v = elements.to_state()
    motion = reference.relative_motion
    n = elements.mean_motion()
    if isinstance(motion, Ellipse):
        relative = EllipseMotion(motion.a_e, motion.b_e, n)
    elif isinstance(motion, TriangleWaveIdentificationConfig):
        relative = TriangleWaveIdentification(**dc.asdict(motion))
    else:
        relative = ApproachCircumnavigateDockMotion(
            n, motion.start, motion.radius, motion.speed, motion.dock_end
        )
    return TargetReference(
        r,
        v,
        target_frame_pose(r, v),
        dq_from_pose(reference.q_DT_0, r_I=reference.r_DT_T_0),
        relative,
        j2=reference.j2,
    )


def add_controller(
    builder: DiagramBuilder, scenario: Scenario, c=None, name: str = "controller"
) -> LeafSystem | Diagram:
    """The controller ``c`` (default: the scenario's) added as ``name``."""
    body = scenario.body
    c = scenario.controller if c is None else c
    if isinstance(c, InertiaFree):
        gains = InertiaFreeGains(c.K_r, c.K_q, c.K_v, c.K_omega, c.K_i, c.K_f, c.K_tau)
        model = EnvironmentModel(c.model_gravity, c.model_j2, c.model_gravity_gradient)
        if c.adaptive:
            v_M_0, f_d_0 = c.v_M_0, c.f_d_0
        else:
            v_M_0 = vectorize_dual_inertia(dual_inertia_matrix(body.mass, body.inertia))
            e = scenario.environment
            f_d_0 = e.f_d if e is not None else np.zeros(6)
        system = InertiaFreePoseTracker(
            gains,
            model,
            v_M_0,
            f_d_0,
            c.adaptive,
            c.freeze_adaptation_until,
            adapt_disturbance=c.adapt_disturbance,
        )
    elif isinstance(c, VelocityFeedback):
        system = VelocityFeedbackPoseTracker(body.mass, body.inertia, c.kp, c.kd)
    elif isinstance(c, VelocityFree):
        system = VelocityFreePoseTracker(body.mass, body.inertia, c.kp, c.kd, c.kf)
    else:
        raise TypeError(f"no builder for controller {type(c).__name__}")
    return builder.AddNamedSystem(name, system)


def _environment(scenario: Scenario) -> OrbitalEnvironment:
    e = scenario.environment
    return OrbitalEnvironment(
        scenario.body.mass,
        scenario.body.inertia,
        gravity=e.gravity,
        j2=e.j2,
        gravity_gradient=e.gravity_gradient,
        f_d=e.f_d,
    )


def make_estimator(estimator: DqMekfEstimator) -> DqMekf:
    """The velocity-free DQ-MEKF of q_BD (§4.4, §4.7) from its Table 10/11 configuration."""
    q_hat_0 = dq_from_pose(estimator.q_BD_0, r_B=estimator.r_BD_B_0)
    return DqMekf(
        q_hat_0,
        np.concatenate((estimator.b_omega_0, estimator.b_v_0)),
        initial_covariance(q_hat_0, np.diag(estimator.P_tilde_0)),
        np.diag(estimator.Q),
        np.diag(estimator.R),
        period=1.0 / estimator.rate_hz,
        measurement="pose",
    )


def _add_loop(builder: DiagramBuilder, scenario: Scenario, loop: Branch, reference) -> dict:
    """One closed loop (chaser, sensing, controller, actuation) named with the loop's prefix;
    returns the output ports to log, by signal name."""
    prefix = f"{loop.name}_" if loop.name else ""
    log_period = scenario.simulation.log_period

    def add(name: str, system):
        return builder.AddNamedSystem(prefix + name, system)

    chaser = add("chaser", ChaserPlant(scenario.body.mass, scenario.body.inertia, name="chaser"))
    controller = add_controller(builder, scenario, loop.controller, prefix + "controller")
    pose, velocity = chaser.GetOutputPort("pose"), chaser.GetOutputPort("dual_velocity")
    sources = {}
    if scenario.pose_sensor is not None:
        # §4.7: q_BD is measured; the controller sees it held (velocity-free) or estimated.
        p = scenario.pose_sensor
        error = add("pose_error", PoseError())
        builder.Connect(pose, error.GetInputPort("pose"))
        builder.Connect(reference.GetOutputPort("pose"), error.GetInputPort("reference_pose"))
        sensor = add(
            "pose_sensor",
            PoseSensor(p.rate_hz, p.sigma_q, p.sigma_r, scenario.seed, 0, p.position_frame),
        )
        builder.Connect(error.get_output_port(), sensor.get_input_port())
        inertial = add("inertial_from_relative", InertialFromRelative())
        if loop.estimator is None:
            hold = add("pose_hold", ZeroOrderHold(1.0 / p.rate_hz, 9))
            builder.Connect(sensor.GetOutputPort("pose_measurement"), hold.get_input_port())
            measured = add("measured_pose", Demultiplexer([1, 8]))
            builder.Connect(hold.get_output_port(), measured.get_input_port())
            builder.Connect(measured.get_output_port(1), inertial.GetInputPort("relative_pose"))
            sources["measured_relative_pose"] = measured.get_output_port(1)
        else:
            estimator = add("estimator", make_estimator(loop.estimator))
            builder.Connect(
                sensor.GetOutputPort("pose_measurement"), estimator.GetInputPort("pose_measurement")
            )
            for port, target in (
                ("pose_estimate", "relative_pose"),
                ("dual_velocity_estimate", "relative_dual_velocity"),
            ):
                builder.Connect(estimator.GetOutputPort(port), inertial.GetInputPort(target))
            sources["estimated_relative_pose"] = estimator.GetOutputPort("pose_estimate")
            sources["estimated_relative_velocity"] = estimator.GetOutputPort(
                "dual_velocity_estimate"
            )
        for port in ("pose", "dual_velocity"):
            builder.Connect(
                reference.GetOutputPort(port), inertial.GetInputPort(f"reference_{port}")
            )
        pose, velocity = inertial.GetOutputPort("pose"), inertial.GetOutputPort("dual_velocity")
    if controller.HasInputPort("pose"):
        builder.Connect(pose, controller.GetInputPort("pose"))
    if controller.HasInputPort("dual_velocity"):
        builder.Connect(velocity, controller.GetInputPort("dual_velocity"))
    for port in ("pose", "dual_velocity", "dual_acceleration"):
        builder.Connect(reference.GetOutputPort(port), controller.GetInputPort(f"reference_{port}"))

    control = controller.GetOutputPort("dual_force")
    environment = None
    if scenario.environment is not None:
        environment = add("environment", _environment(scenario))
        builder.Connect(chaser.GetOutputPort("pose"), environment.get_input_port())
        if scenario.environment.known and not isinstance(loop.controller, InertiaFree):
            # Assumption iii of Chapter 3: f_c = f^B - (known external dual force); the known
            # model is the environment itself, so its one output serves both sums.
            negate = add("negate_known", Gain(-1.0, 6))
            builder.Connect(environment.get_output_port(), negate.get_input_port())
            compensated = add("control_force", Adder(2, 6))
            builder.Connect(control, compensated.get_input_port(0))
            builder.Connect(negate.get_output_port(), compensated.get_input_port(1))
            control = compensated.get_output_port()
    if scenario.control_rate_hz > 0.0:
        hold = add("control_hold", ZeroOrderHold(1.0 / scenario.control_rate_hz, 6))
        builder.Connect(control, hold.get_input_port())
        control = hold.get_output_port()
    if scenario.control_limit is not None:
        limit = add("control_limit", Saturation(-scenario.control_limit, scenario.control_limit))
        builder.Connect(control, limit.get_input_port())
        control = limit.get_output_port()
    if environment is not None:
        total = add("total_force", Adder(2, 6))
        builder.Connect(control, total.get_input_port(0))
        builder.Connect(environment.get_output_port(), total.get_input_port(1))
        builder.Connect(total.get_output_port(), chaser.GetInputPort("dual_force"))
    else:
        builder.Connect(control, chaser.GetInputPort("dual_force"))
    delta_v = add("delta_v", DeltaV(scenario.body.mass))
    builder.Connect(control, delta_v.get_input_port())
    if controller.HasOutputPort("mass_inertia_estimate"):
        for port in ("mass_inertia_estimate", "disturbance_estimate"):
            sources[port] = controller.GetOutputPort(port)
    sources.update(
        {
            "pose": chaser.GetOutputPort("pose"),
            "dual_velocity": chaser.GetOutputPort("dual_velocity"),
            "dual_force": control,
            "delta_v": delta_v.get_output_port(),
        }
    )
    for signal, port in sources.items():
        LogVectorOutput(port, builder, log_period).set_name(f"log_{prefix}{signal}")
    return sources


def build_loop_diagram(scenario: Scenario) -> Diagram:
    """The Diagram of a closed-loop scenario: one loop, or one per branch."""
    validate(scenario)
    builder = DiagramBuilder()
    reference = builder.AddNamedSystem("reference", make_reference(scenario.reference))
    log_period = scenario.simulation.log_period
    shared = ["pose", "dual_velocity", "dual_acceleration"]
    if reference.HasOutputPort("target_pose"):
        shared += ["target_pose", "relative_pose", "relative_velocity"]
    for port in shared:
        name = port if port.startswith(("target", "relative")) else f"reference_{port}"
        LogVectorOutput(reference.GetOutputPort(port), builder, log_period).set_name(f"log_{name}")
    for loop in scenario.loops():
        _add_loop(builder, scenario, loop, reference)
    diagram = builder.Build()
    diagram.set_name(scenario.name)
    return diagram


def initial_body_state(scenario: Scenario, diagram: Diagram) -> tuple[np.ndarray, np.ndarray]:
    """(q_BI(0), w^B_{B/I}(0)) from the relative initial state and the reference at t = 0.

    q_BI = q_DI q_BD (Eq. 54) and w^B_{B/I} = w^B_{B/D} + q_BD* w^D_{D/I} q_BD (Eq. 55).
    """
    s = scenario.initial_state
    q_BD = dq_from_pose(s.q_BD, r_B=s.r_BD_B)
    reference = diagram.GetSubsystemByName("reference")
    reference_context = reference.CreateDefaultContext()
    q_DI = reference.GetOutputPort("pose").Eval(reference_context)
    w_DI_D = reference.GetOutputPort("dual_velocity").Eval(reference_context)
    w_BD_B = np.concatenate((s.omega_BD_B, s.v_BD_B))
    return dq_mul(q_DI, q_BD), w_BD_B + desired_velocity_in_body(q_BD, w_DI_D)


def create_initial_context(scenario: Scenario, diagram: Diagram) -> Context:
    """A context of ``diagram`` holding the scenario's initial conditions (every loop's chaser
    starts from the same relative state)."""
    context = diagram.CreateDefaultContext()
    state = initial_body_state(scenario, diagram)
    reference = diagram.GetSubsystemByName("reference")
    for loop in scenario.loops():
        prefix = f"{loop.name}_" if loop.name else ""
        chaser = diagram.GetSubsystemByName(prefix + "chaser")
        chaser.set_pose_and_dual_velocity(context, *state)
        if scenario.pose_sensor is not None and loop.estimator is None:
            # The hold starts with the t = 0 sample, not zeros, for whoever reads it at t = 0.
            sensor = diagram.GetSubsystemByName(prefix + "pose_sensor")
            hold = diagram.GetSubsystemByName(prefix + "pose_hold")
            z_0 = sensor.GetOutputPort("pose_measurement").Eval(
                sensor.GetMyContextFromRoot(context)
            )
            hold.SetVectorState(hold.GetMyMutableContextFromRoot(context), z_0)
        c = loop.controller
        if isinstance(c, VelocityFree) and c.filter_initial_state == "pose_error":
            # From the plant's own pose output, so z(0) = 0 to the last bit even in ECI, where
            # re-forming q_BI from the plant state changes it by ~1e-8 m.
            q_BI = chaser.GetOutputPort("pose").Eval(chaser.GetMyContextFromRoot(context))
            q_DI = reference.GetOutputPort("pose").Eval(reference.GetMyContextFromRoot(context))
            diagram.GetSubsystemByName(prefix + "controller").set_filter_state(
                context, error_dual_quaternion(q_BI, q_DI)
            )
    return context
