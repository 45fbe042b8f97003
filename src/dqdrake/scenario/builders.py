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
from pydrake.systems.primitives import Adder, Gain, LogVectorOutput

from dqdrake.algebra import (
    dq_from_pose,
    dq_mul,
    dual_inertia_matrix,
    vectorize_dual_inertia,
)
from dqdrake.analysis.delta_v import DeltaV
from dqdrake.control import (
    DualVelocityReference,
    SinusoidalDualVelocity,
    VelocityFeedbackPoseTracker,
    VelocityFreePoseTracker,
)
from dqdrake.control.inertia_free import EnvironmentModel, InertiaFreeGains
from dqdrake.control.inertia_free_tracker import InertiaFreePoseTracker
from dqdrake.dynamics import desired_velocity_in_body, error_dual_quaternion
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
    Ellipse,
    FilterBench,
    InertiaFree,
    OrbitalReference,
    Scenario,
    SinusoidalReference,
    VelocityFeedback,
    VelocityFree,
    validate,
)
from dqdrake.scenario.schema import TriangleWaveIdentification as TriangleWaveIdentificationConfig

LOGGED_SIGNALS = (
    "pose",
    "dual_velocity",
    "reference_pose",
    "reference_dual_velocity",
    "reference_dual_acceleration",
    "dual_force",
    "delta_v",
)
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


def add_controller(builder: DiagramBuilder, scenario: Scenario) -> LeafSystem | Diagram:
    body, c = scenario.body, scenario.controller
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
    return builder.AddNamedSystem("controller", system)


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


def build_diagram(scenario: Scenario | FilterBench) -> Diagram:
    """The Diagram of ``scenario`` (a closed loop, or a filter bench), with named subsystems
    and ``log_*`` loggers."""
    if isinstance(scenario, FilterBench):
        from dqdrake.scenario.bench import build_bench_diagram

        return build_bench_diagram(scenario)
    validate(scenario)
    builder = DiagramBuilder()
    chaser = builder.AddNamedSystem(
        "chaser", ChaserPlant(scenario.body.mass, scenario.body.inertia, name="chaser")
    )
    reference = builder.AddNamedSystem("reference", make_reference(scenario.reference))
    controller = add_controller(builder, scenario)
    for port in ("pose", "dual_velocity"):
        if controller.HasInputPort(port):
            builder.Connect(chaser.GetOutputPort(port), controller.GetInputPort(port))
    for port in ("pose", "dual_velocity", "dual_acceleration"):
        builder.Connect(reference.GetOutputPort(port), controller.GetInputPort(f"reference_{port}"))

    control = controller.GetOutputPort("dual_force")
    if scenario.environment is not None:
        environment = builder.AddNamedSystem("environment", _environment(scenario))
        builder.Connect(chaser.GetOutputPort("pose"), environment.get_input_port())
        if scenario.environment.known and not isinstance(scenario.controller, InertiaFree):
            # Assumption iii of Chapter 3: f_c = f^B - (known external dual force); the known
            # model is the environment itself, so its one output serves both sums.
            negate = builder.AddNamedSystem("negate_known", Gain(-1.0, 6))
            builder.Connect(environment.get_output_port(), negate.get_input_port())
            compensated = builder.AddNamedSystem("control_force", Adder(2, 6))
            builder.Connect(control, compensated.get_input_port(0))
            builder.Connect(negate.get_output_port(), compensated.get_input_port(1))
            control = compensated.get_output_port()
        total = builder.AddNamedSystem("total_force", Adder(2, 6))
        builder.Connect(control, total.get_input_port(0))
        builder.Connect(environment.get_output_port(), total.get_input_port(1))
        builder.Connect(total.get_output_port(), chaser.GetInputPort("dual_force"))
    else:
        builder.Connect(control, chaser.GetInputPort("dual_force"))
    delta_v = builder.AddNamedSystem("delta_v", DeltaV(scenario.body.mass))
    builder.Connect(control, delta_v.get_input_port())

    if reference.HasOutputPort("target_pose"):
        for port in ("target_pose", "relative_pose", "relative_velocity"):
            logger = LogVectorOutput(
                reference.GetOutputPort(port), builder, scenario.simulation.log_period
            )
            logger.set_name(f"log_{port}")
    if controller.HasOutputPort("mass_inertia_estimate"):
        for port in ("mass_inertia_estimate", "disturbance_estimate"):
            logger = LogVectorOutput(
                controller.GetOutputPort(port), builder, scenario.simulation.log_period
            )
            logger.set_name(f"log_{port}")
    sources = {
        "pose": chaser.GetOutputPort("pose"),
        "dual_velocity": chaser.GetOutputPort("dual_velocity"),
        "reference_pose": reference.GetOutputPort("pose"),
        "reference_dual_velocity": reference.GetOutputPort("dual_velocity"),
        "reference_dual_acceleration": reference.GetOutputPort("dual_acceleration"),
        "dual_force": control,
        "delta_v": delta_v.get_output_port(),
    }
    for signal in LOGGED_SIGNALS:
        logger = LogVectorOutput(sources[signal], builder, scenario.simulation.log_period)
        logger.set_name(f"log_{signal}")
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
    """A context of ``diagram`` holding the scenario's initial conditions."""
    context = diagram.CreateDefaultContext()
    chaser = diagram.GetSubsystemByName("chaser")
    chaser.set_pose_and_dual_velocity(context, *initial_body_state(scenario, diagram))
    c = scenario.controller
    if isinstance(c, VelocityFree) and c.filter_initial_state == "pose_error":
        # From the plant's own pose output, so z(0) = 0 to the last bit even in ECI, where
        # re-forming q_BI from the plant state changes it by ~1e-8 m.
        q_BI = chaser.GetOutputPort("pose").Eval(chaser.GetMyContextFromRoot(context))
        reference = diagram.GetSubsystemByName("reference")
        q_DI = reference.GetOutputPort("pose").Eval(reference.GetMyContextFromRoot(context))
        diagram.GetSubsystemByName("controller").set_filter_state(
            context, error_dual_quaternion(q_BI, q_DI)
        )
    return context
