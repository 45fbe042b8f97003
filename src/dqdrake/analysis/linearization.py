"""Linear analysis of a closed loop through Drake's AutoDiffXd.

:func:`build_linear_analysis_loop` wires the reference, the station and the flight computer of
a closed-loop scenario as the scenario's own diagram does, without the loggers, the run
monitor and the delta-v integrator (they observe the loop and are not part of it). Its
systems convert to AutoDiffXd when the loop is a velocity-feedback law (Theorem 1) on the
truth around the chaser plant, tracking a sinusoidal reference, with no orbital environment:
the §3.3.1 loop. Drake's ``Linearize`` then differentiates it exactly at any state. (The
velocity-free law of Theorem 2, the inertia-free law, the DQ-MEKF, the orbital environment
and the orbital reference are float-only for now: the builder refuses them by name.) It uses
the factories the closed-loop kind's build uses (``DualVelocityReference.from_config``,
``ChaserStation``, ``TruthFlightComputer``) rather than that module, which sits above this
package (it imports the delta-v system from here).

:func:`equilibrium_context` puts the chaser at the reference's pose at rest (the converged
state of a loop whose reference is constant: omega and v amplitudes zero), and
:func:`chaser_block` / :func:`quaternion_norm_direction` pick out what the poles of the loop
are made of (the chaser's 13 states; the direction in which only the norm of the plant's
quaternion changes, an eigenvector of eigenvalue 0 that no physical motion has).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import Linearize, LinearSystem

from dqdrake.algebra import dq_translation_in_parent
from dqdrake.control.reference import DualVelocityReference, SinusoidalReference
from dqdrake.control.velocity_feedback import VelocityFeedback
from dqdrake.flight.chaser import TruthFlightComputer, connect_chaser_loop
from dqdrake.orbit.station import ChaserStation

if TYPE_CHECKING:
    from dqdrake.kinds.closed_loop.schema import Scenario


def _check_convertible(s: Scenario) -> None:
    problems = []
    if not isinstance(s.reference, SinusoidalReference):
        problems.append(f"reference !{type(s.reference).__name__} (needs !SinusoidalReference)")
    if s.environment is not None:
        problems.append("an environment (needs none)")
    if s.pose_sensor is not None:
        problems.append("a pose_sensor (the loop must read the truth)")
    for loop in s.loops():
        if not isinstance(loop.controller, VelocityFeedback):
            problems.append(
                f"controller !{type(loop.controller).__name__} (needs !VelocityFeedback)"
            )
        if loop.estimator is not None:
            problems.append("an estimator (the loop must read the truth)")
    if problems:
        raise ValueError(
            f"scenario {s.name!r}: linear analysis through AutoDiffXd covers the "
            "velocity-feedback law on the truth around the chaser plant; this one has "
            + "; ".join(problems)
        )


def build_linear_analysis_loop(s: Scenario) -> Diagram:
    """The closed loop(s) of a loaded closed-loop scenario without loggers: ``reference``
    (q_DI, w^D_D/I and its derivative) and, per loop (named with the loop's prefix as in the
    scenario's diagram), ``station`` (the chaser plant) and ``flight_computer`` (the law,
    its hold and its limit), wired as the scenario wires them. The diagram has no input and
    no output port; its continuous state is the reference's q_DI (8) then each loop's
    MultibodyPlant state (13)."""
    _check_convertible(s)
    builder = DiagramBuilder()
    reference = builder.AddNamedSystem("reference", DualVelocityReference.from_config(s.reference))
    for loop in s.loops():
        prefix = f"{loop.name}_" if loop.name else ""
        station = builder.AddNamedSystem(
            prefix + "station", ChaserStation(s.body, s.initial_state, reference, seed=s.seed)
        )
        computer = builder.AddNamedSystem(
            prefix + "flight_computer",
            TruthFlightComputer(
                loop.controller,
                s.body,
                control_rate_hz=s.control_rate_hz,
                control_limit=s.control_limit,
                initial_pose_error=station.initial_relative_pose(),
            ),
        )
        connect_chaser_loop(builder, reference, station, computer)
    diagram = builder.Build()
    diagram.set_name(f"{s.name}_linear_analysis")
    return diagram


def stations(diagram: Diagram) -> list[ChaserStation]:
    """The loop's stations, in the order of the continuous state."""
    return [system for system in diagram.GetSystems() if isinstance(system, ChaserStation)]


def equilibrium_context(diagram: Diagram) -> Context:
    """A context of :func:`build_linear_analysis_loop`'s diagram at its start time with every
    chaser at the reference's pose q_DI(0), at rest: the converged state of Eq. (79) for a
    constant reference (w^D_D/I = 0), and q_BD = 1, w^B_B/D = 0 for any reference."""
    context = diagram.CreateDefaultContext()
    reference = diagram.GetSubsystemByName("reference")
    q_DI = reference.GetOutputPort("pose").Eval(reference.GetMyContextFromRoot(context))
    w_DI_D = reference.GetOutputPort("dual_velocity").Eval(reference.GetMyContextFromRoot(context))
    if np.any(w_DI_D != 0.0):
        raise ValueError(
            "equilibrium_context: the reference moves (w^D_D/I != 0 at the start); only a "
            "constant reference has an equilibrium"
        )
    x = np.concatenate((q_DI[:4], dq_translation_in_parent(q_DI), np.zeros(6)))
    for station in stations(diagram):
        plant = station.plant
        plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), x)
    return context


def linearize_loop(diagram: Diagram, context: Context) -> LinearSystem:
    """Drake's ``Linearize`` of the loop at ``context`` (an equilibrium: its time derivatives
    must vanish to 1e-6): dx/dt = A (x - x0), through the diagram's AutoDiffXd copy."""
    return Linearize(diagram, context)


def chaser_block(diagram: Diagram, station_index: int = 0) -> slice:
    """The rows and columns of the ``station_index``-th chaser's 13 plant states
    [q_WB (4), p_WB (3), w_WB_W (3), v_WB_W (3)] in the diagram's continuous state."""
    start = 0
    found = 0
    for system in diagram.GetSystems():
        n = system.num_continuous_states()
        if isinstance(system, ChaserStation):
            if found == station_index:
                return slice(start, start + n)
            found += 1
        start += n
    raise IndexError(f"the diagram has {found} stations, no station {station_index}")


def quaternion_norm_direction(context: Context, diagram: Diagram, station_index: int = 0):
    """The unit 13-vector of the chaser's plant state along its quaternion q_WB (a change of
    its norm alone): the plant integrates four quaternion components and every system reads
    q_WB / |q_WB|, so at rest this is an eigenvector of the linearised loop with eigenvalue 0
    that no physical motion has."""
    plant = stations(diagram)[station_index].plant
    x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(context))
    e = np.zeros(13)
    e[:4] = x[:4] / np.linalg.norm(x[:4])
    return e


def tangent_poles(A_chaser: np.ndarray, e: np.ndarray) -> np.ndarray:
    """The eigenvalues of the chaser's 13x13 block without the quaternion-norm direction
    ``e`` (an eigenvector of eigenvalue 0): those of Q^T A Q for an orthonormal basis Q of
    the 12 directions orthogonal to e. In the basis [e, Q] the block is upper triangular
    with 0 in the corner, so these are the other 12 eigenvalues exactly."""
    basis = np.linalg.svd(e.reshape(1, -1))[2]  # rows: e (up to sign), then 12 orthogonal
    Q = basis[1:].T
    return np.linalg.eigvals(Q.T @ A_chaser @ Q)


def velocity_feedback_poles(
    mass: float, inertia: np.ndarray, kp: float, kd: float
) -> dict[str, np.ndarray]:
    """The 12 poles of Eq. (79) linearised about zero error with a constant reference, by
    hand, per mode: I_i s^2 + kd s + kp/2 = 0 about each principal axis i and
    m s^2 + kd s + kp/2 = 0 along each axis (the 1/2 is the vector part's half angle and
    Eq. 44's 1/2 r; no coupling to first order). Requires principal body axes."""
    inertia = np.asarray(inertia, dtype=float)
    if np.any(inertia != np.diag(np.diag(inertia))):
        raise ValueError("velocity_feedback_poles: the body axes must be principal")
    poles = {}
    for axis, moment in zip("xyz", np.diag(inertia), strict=True):
        poles[f"rotation {axis} (I = {moment:g} kg m^2)"] = np.roots([moment, kd, kp / 2.0])
    for axis in "xyz":
        poles[f"translation {axis} (m = {mass:g} kg)"] = np.roots([mass, kd, kp / 2.0])
    return poles
