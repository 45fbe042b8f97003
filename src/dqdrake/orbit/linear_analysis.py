"""Linear analysis of a closed loop through Drake's AutoDiffXd.

:func:`build_linear_analysis_loop` wires the reference, the station and the flight computer of
a closed-loop scenario as the scenario's own diagram does, without the loggers, the run
monitor and the delta-v integrator (they observe the loop and are not part of it). Its
systems convert to AutoDiffXd when the loop is the velocity-feedback law (Theorem 1) or the
velocity-free law with its continuous filter (Theorem 2) on the truth around the chaser
plant, tracking a sinusoidal reference, with no orbital environment and no control hold:
the §3.3.1 loops. Drake's ``Linearize`` then differentiates it exactly at any state. (The
inertia-free law, the DQ-MEKF, the orbital environment and the orbital reference are
float-only for now, and a sampled filter or a held control make the loop hybrid: the
builder refuses them by name.) It uses
the factories the closed-loop kind's build uses (``DualVelocityReference.from_config``,
``ChaserStation``, ``TruthFlightComputer``) rather than that module, which sits above this
package (it imports the delta-v system from here).

:func:`equilibrium_context` puts the chaser at the reference's pose at rest (the converged
state of a loop whose reference is constant: omega and v amplitudes zero), and
:func:`chaser_block` / :func:`quaternion_norm_direction` pick out what the poles of the loop
are made of (the chaser's 13 plant states and its controller's, the velocity-free filter's
8; the direction in which only the norm of the plant's quaternion changes, an eigenvector of
eigenvalue 0 that no physical motion has). :func:`loop_poles` is the eigenvalues of that
block without that direction, and :func:`velocity_feedback_poles` /
:func:`velocity_free_poles` the same poles derived by hand.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import Linearize, LinearSystem

from dqdrake.algebra import dq_translation_in_parent
from dqdrake.control.reference import DualVelocityReference, SinusoidalReference
from dqdrake.control.velocity_feedback import VelocityFeedback
from dqdrake.control.velocity_free import VelocityFree
from dqdrake.orbit.flight_computer import TruthFlightComputer, connect_chaser_loop
from dqdrake.orbit.station import ChaserStation

if TYPE_CHECKING:
    from dqdrake.orbit.scenario.schema import OrbitScenario


def _check_convertible(s: OrbitScenario) -> None:
    problems = []
    if not isinstance(s.reference, SinusoidalReference):
        problems.append(f"reference !{type(s.reference).__name__} (needs !SinusoidalReference)")
    if s.environment is not None:
        problems.append("an environment (needs none)")
    if s.pose_sensor is not None:
        problems.append("a pose_sensor (the loop must read the truth)")
    if s.control_rate_hz > 0.0:
        problems.append("control_rate_hz > 0 (a held control is discrete state; needs 0)")
    for loop in s.loops():
        if not isinstance(loop.controller, VelocityFeedback | VelocityFree):
            problems.append(
                f"controller !{type(loop.controller).__name__} (needs !VelocityFeedback or "
                "!VelocityFree)"
            )
        elif isinstance(loop.controller, VelocityFree) and loop.controller.filter != "continuous":
            problems.append(
                f"a {loop.controller.filter} velocity-free filter (discrete state; needs "
                "filter: continuous)"
            )
        if loop.estimator is not None:
            problems.append("an estimator (the loop must read the truth)")
    if problems:
        raise ValueError(
            f"scenario {s.name!r}: linear analysis through AutoDiffXd covers the "
            "velocity-feedback and velocity-free laws on the truth around the chaser plant; "
            "this one has " + "; ".join(problems)
        )


def build_linear_analysis_loop(s: OrbitScenario) -> Diagram:
    """The closed loop(s) of a loaded closed-loop scenario without loggers: ``reference``
    (q_DI, w^D_D/I and its derivative) and, per loop (named with the loop's prefix as in the
    scenario's diagram), ``station`` (the chaser plant) and ``flight_computer`` (the law,
    its hold and its limit), wired as the scenario wires them. The diagram has no input and
    no output port; its continuous state is the reference's q_DI (8) then, per loop, its
    MultibodyPlant state (13) and its controller's (the velocity-free filter's x_p, 8)."""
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


def _filters(diagram: Diagram) -> list[LinearSystem]:
    """The velocity-free filters of the loops (Remark 3's LTI system), if any."""
    found = []
    for computer in diagram.GetSystems():
        if computer.get_name().endswith("flight_computer"):
            controller = computer.GetSubsystemByName("controller")
            if isinstance(controller, Diagram) and controller.HasSubsystemNamed("filter"):
                found.append(controller.GetSubsystemByName("filter"))
    return found


def equilibrium_context(diagram: Diagram) -> Context:
    """A context of :func:`build_linear_analysis_loop`'s diagram at its start time with every
    chaser at the reference's pose q_DI(0), at rest: the converged state of Eq. (79) or (82)
    for a constant reference (w^D_D/I = 0), and q_BD = 1, w^B_B/D = 0 for any reference;
    a velocity-free filter holds x_p = q_BD = 1 (x_p' = kf (q_BD - x_p) = 0, z = 0)."""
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
    for lti in _filters(diagram):
        lti.GetMyMutableContextFromRoot(context).SetContinuousState(np.eye(8)[0])
    return context


def linearize_loop(diagram: Diagram, context: Context) -> LinearSystem:
    """Drake's ``Linearize`` of the loop at ``context`` (an equilibrium: its time derivatives
    must vanish to 1e-6): dx/dt = A (x - x0), through the diagram's AutoDiffXd copy."""
    return Linearize(diagram, context)


def chaser_block(diagram: Diagram, station_index: int = 0) -> slice:
    """The rows and columns of the ``station_index``-th chaser's loop in the diagram's
    continuous state: its plant's 13 states [q_WB (4), p_WB (3), w_WB_W (3), v_WB_W (3)]
    then its flight computer's (none for Theorem 1, the filter's x_p (8) for Theorem 2),
    which the builder adds next."""
    systems = diagram.GetSystems()
    start = 0
    found = 0
    for k, system in enumerate(systems):
        n = system.num_continuous_states()
        if isinstance(system, ChaserStation):
            if found == station_index:
                return slice(start, start + n + systems[k + 1].num_continuous_states())
            found += 1
        start += n
    raise IndexError(f"the diagram has {found} stations, no station {station_index}")


def quaternion_norm_direction(context: Context, diagram: Diagram, station_index: int = 0):
    """The unit vector of the chaser's loop block (:func:`chaser_block`) along its plant's
    quaternion q_WB (a change of its norm alone): the plant integrates four quaternion
    components and every system reads q_WB / |q_WB|, so at rest this is an eigenvector of
    the linearised loop with eigenvalue 0 that no physical motion has."""
    plant = stations(diagram)[station_index].plant
    x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(context))
    block = chaser_block(diagram, station_index)
    e = np.zeros(block.stop - block.start)
    e[:4] = x[:4] / np.linalg.norm(x[:4])
    return e


def loop_poles(
    diagram: Diagram, context: Context, A: np.ndarray, station_index: int = 0
) -> np.ndarray:
    """The poles of the ``station_index``-th chaser's loop in the linearisation ``A`` of the
    diagram at ``context``: the eigenvalues of its block without the quaternion-norm
    direction (12 for Theorem 1, 20 for Theorem 2)."""
    block = chaser_block(diagram, station_index)
    e = quaternion_norm_direction(context, diagram, station_index)
    return tangent_poles(A[block, block], e)


def tangent_poles(A_chaser: np.ndarray, e: np.ndarray) -> np.ndarray:
    """The eigenvalues of the chaser's n x n block without the quaternion-norm direction
    ``e`` (an eigenvector of eigenvalue 0): those of Q^T A Q for an orthonormal basis Q of
    the n - 1 directions orthogonal to e. In the basis [e, Q] the block is upper triangular
    with 0 in the corner, so these are the other n - 1 eigenvalues exactly."""
    basis = np.linalg.svd(e.reshape(1, -1))[2]  # rows: e (up to sign), then n - 1 orthogonal
    Q = basis[1:].T
    return np.linalg.eigvals(Q.T @ A_chaser @ Q)


def velocity_feedback_poles(
    mass: float, inertia: np.ndarray, kp: float, kd: float
) -> dict[str, np.ndarray]:
    """The 12 poles of Eq. (79) linearised about zero error with a constant reference, by
    hand, per mode: I_i s^2 + kd s + kp/2 = 0 about each principal axis i and
    m s^2 + kd s + kp/2 = 0 along each axis (the 1/2 is the vector part's half angle and
    Eq. 44's 1/2 r; no coupling to first order). Requires principal body axes."""
    return _axis_poles(
        "velocity_feedback_poles", mass, inertia, lambda J: np.roots([J, kd, kp / 2.0])
    )


def _axis_poles(caller: str, mass: float, inertia: np.ndarray, roots) -> dict[str, np.ndarray]:
    """{mode: roots(J)} about each principal axis (J the moment of inertia) and along each
    axis (J the mass); ValueError naming ``caller`` unless the body axes are principal."""
    inertia = np.asarray(inertia, dtype=float)
    if np.any(inertia != np.diag(np.diag(inertia))):
        raise ValueError(f"{caller}: the body axes must be principal")
    poles = {}
    for axis, moment in zip("xyz", np.diag(inertia), strict=True):
        poles[f"rotation {axis} (I = {moment:g} kg m^2)"] = roots(moment)
    for axis in "xyz":
        poles[f"translation {axis} (m = {mass:g} kg)"] = roots(mass)
    return poles


def velocity_free_poles(
    mass: float, inertia: np.ndarray, kp: float, kd: float, kf: float
) -> dict[str, np.ndarray]:
    """The 20 poles of Eq. (82) with the filter of Remark 3, linearised about zero error with
    a constant reference, by hand, per mode. With x the vector part of q_BD's real part
    (theta/2) or dual part (r/2) along one axis, w the filter state x_p's entry there and J
    the moment of inertia or the mass: 2 J x'' = -kp x - 2 kd kf (x - w) and w' = kf (x - w)
    (z = kd kf (q_BD - x_p), and vec(q_BD* z^s) = vec(z^s) to first order), so

        (2 J s^2 + kp)(s + kf) + 2 kd kf s = 0,

    three poles per axis. The filter's two scalar entries see the scalar parts of q_BD, which
    are constant to first order (1 and 0): w' = -kf w, two poles at -kf that nothing feeds
    back. Requires scalar gains and principal body axes."""
    if np.ndim(kp) != 0 or np.ndim(kd) != 0:
        raise ValueError("velocity_free_poles: the hand derivation takes scalar kp and kd")
    poles = _axis_poles(
        "velocity_free_poles",
        mass,
        inertia,
        lambda J: np.roots([2.0 * J, 2.0 * J * kf, kp + 2.0 * kd * kf, kp * kf]),
    )
    poles["filter scalar entries"] = np.full(2, -float(kf))
    return poles


def hand_derived_poles(s: OrbitScenario) -> dict[str, np.ndarray]:
    """:func:`velocity_feedback_poles` or :func:`velocity_free_poles` of the scenario's
    controller, body and gains (the loops of :func:`build_linear_analysis_loop`)."""
    c = s.controller
    if isinstance(c, VelocityFeedback):
        return velocity_feedback_poles(s.body.mass, s.body.inertia, c.kp, c.kd)
    if isinstance(c, VelocityFree):
        return velocity_free_poles(s.body.mass, s.body.inertia, c.kp, c.kd, c.kf)
    raise TypeError(f"no hand-derived poles for !{type(c).__name__}")
