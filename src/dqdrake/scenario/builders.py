"""Diagram builders: one function wires the closed loop of a scenario (seed §3.3.1 shape).

reference ─► controller ─► chaser plant ─┐
                 ▲                        │ pose, dual velocity
                 └────────────────────────┘
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from dqdrake.algebra import dq_from_pose, dq_mul
from dqdrake.control import (
    DualVelocityReference,
    SinusoidalDualVelocity,
    VelocityFeedbackPoseTracker,
    VelocityFreePoseTracker,
)
from dqdrake.dynamics import desired_velocity_in_body
from dqdrake.orbit import ChaserPlant
from dqdrake.scenario.schema import (
    Scenario,
    SinusoidalReference,
    VelocityFeedback,
    VelocityFree,
    validate,
)

LOGGED_SIGNALS = {
    "pose": ("chaser", "pose"),
    "dual_velocity": ("chaser", "dual_velocity"),
    "reference_pose": ("reference", "pose"),
    "reference_dual_velocity": ("reference", "dual_velocity"),
    "dual_force": ("controller", "dual_force"),
}


def make_reference_profile(reference: SinusoidalReference) -> SinusoidalDualVelocity:
    return SinusoidalDualVelocity(
        omega_amplitude=reference.omega_amplitude,
        omega_frequency=reference.omega_frequency_hz,
        omega_phase=np.radians(reference.omega_phase_deg),
        v_amplitude=reference.v_amplitude,
        v_frequency=reference.v_frequency_hz,
        v_phase=np.radians(reference.v_phase_deg),
    )


def reference_initial_pose(reference: SinusoidalReference) -> np.ndarray:
    """q_DI(0) from q_DI_0 and r^I_{D/I}(0) (Eq. 44)."""
    return dq_from_pose(reference.q_DI_0, r_I=reference.r_DI_I_0)


def add_controller(builder: DiagramBuilder, scenario: Scenario):
    body, c = scenario.body, scenario.controller
    if isinstance(c, VelocityFeedback):
        system = VelocityFeedbackPoseTracker(body.mass, body.inertia, c.kp, c.kd)
    elif isinstance(c, VelocityFree):
        system = VelocityFreePoseTracker(body.mass, body.inertia, c.kp, c.kd, c.kf)
    else:
        raise TypeError(f"no builder for controller {type(c).__name__}")
    return builder.AddNamedSystem("controller", system)


def build_diagram(scenario: Scenario) -> Diagram:
    """The closed-loop Diagram of ``scenario``, with named subsystems and ``log_*`` loggers."""
    validate(scenario)
    builder = DiagramBuilder()
    chaser = builder.AddNamedSystem(
        "chaser", ChaserPlant(scenario.body.mass, scenario.body.inertia, name="chaser")
    )
    reference = builder.AddNamedSystem(
        "reference",
        DualVelocityReference(
            make_reference_profile(scenario.reference), reference_initial_pose(scenario.reference)
        ),
    )
    controller = add_controller(builder, scenario)
    for port in ("pose", "dual_velocity"):
        if controller.HasInputPort(port):
            builder.Connect(chaser.GetOutputPort(port), controller.GetInputPort(port))
    for port in ("pose", "dual_velocity", "dual_acceleration"):
        builder.Connect(reference.GetOutputPort(port), controller.GetInputPort(f"reference_{port}"))
    builder.Connect(controller.GetOutputPort("dual_force"), chaser.GetInputPort("dual_force"))

    systems = {"chaser": chaser, "reference": reference, "controller": controller}
    for signal, (system, port) in LOGGED_SIGNALS.items():
        logger = LogVectorOutput(
            systems[system].GetOutputPort(port), builder, scenario.simulation.log_period
        )
        logger.set_name(f"log_{signal}")
    diagram = builder.Build()
    diagram.set_name(scenario.name)
    return diagram


def initial_body_state(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """(q_BI(0), w^B_{B/I}(0)) from the relative initial state and the reference at t = 0.

    q_BI = q_DI q_BD (Eq. 54) and w^B_{B/I} = w^B_{B/D} + q_BD* w^D_{D/I} q_BD (Eq. 55).
    """
    s = scenario.initial_state
    q_BD = dq_from_pose(s.q_BD, r_B=s.r_BD_B)
    q_BI = dq_mul(reference_initial_pose(scenario.reference), q_BD)
    w_DI_D = make_reference_profile(scenario.reference).dual_velocity(0.0)
    w_BD_B = np.concatenate((s.omega_BD_B, s.v_BD_B))
    return q_BI, w_BD_B + desired_velocity_in_body(q_BD, w_DI_D)


def create_initial_context(scenario: Scenario, diagram: Diagram):
    """A context of ``diagram`` holding the scenario's initial conditions."""
    context = diagram.CreateDefaultContext()
    chaser = diagram.GetSubsystemByName("chaser")
    chaser.set_pose_and_dual_velocity(context, *initial_body_state(scenario))
    return context
