"""The Drake closed loop against an independent integration of the relative dynamics.

The Drake diagram integrates the inertial motion of B (MultibodyPlant) and D (reference) and
forms q_BD, w^B_{B/D} from them; the reference integrates q_BD, w^B_{B/D} directly with
Eqs. (55) + (71) and the same control law. Agreement checks every frame conversion on the way.
"""

from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from scipy.integrate import solve_ivp

from dqdrake.algebra import dq_from_pose, dual_inertia_matrix
from dqdrake.analysis import tracking_errors
from dqdrake.control import (
    velocity_feedback_dual_force,
    velocity_free_dual_force,
    velocity_free_filter_matrices,
)
from dqdrake.dynamics import pose_derivative, relative_dual_velocity_derivative
from dqdrake.scenario import build_diagram, load_scenario, simulate

SCENARIOS = Path(__file__).parents[2] / "scenarios"
T = 10.0


def _relative_reference(scenario):
    M = dual_inertia_matrix(scenario.body.mass, scenario.body.inertia)
    profile = scenario.reference.profile()
    c = scenario.controller
    s = scenario.initial_state
    x0 = [dq_from_pose(s.q_BD, r_B=s.r_BD_B), s.omega_BD_B, s.v_BD_B]
    velocity_free = hasattr(c, "kf")
    if velocity_free:
        A, B, C, D = velocity_free_filter_matrices(c.kf, c.kd)
        x0.append(np.zeros(8))

    def rhs(t, x):
        q, w = x[:8], x[8:14]
        w_DI, wdot_DI = profile.dual_velocity(t), profile.dual_acceleration(t)
        if velocity_free:
            f = velocity_free_dual_force(M, c.kp, q, C @ x[14:] + D @ q, w_DI, wdot_DI)
        else:
            f = velocity_feedback_dual_force(M, c.kp, c.kd, q, w, w_DI, wdot_DI)
        parts = [
            pose_derivative(q, w),
            relative_dual_velocity_derivative(M, f, q, w, w_DI, wdot_DI),
        ]
        if velocity_free:
            parts.append(A @ x[14:] + B @ q)
        return np.concatenate(parts)

    sol = solve_ivp(
        rhs,
        (0.0, T),
        np.concatenate(x0),
        method="DOP853",
        rtol=1e-11,
        atol=1e-11,
        dense_output=True,
    )
    return sol


@pytest.mark.parametrize(
    "name",
    [
        "rigid_body_sinusoidal_tracking",
        "rigid_body_sinusoidal_tracking_velocity_free_kf1",
        "rigid_body_sinusoidal_tracking_velocity_free_kf10",
    ],
)
def test_drake_closed_loop_matches_relative_dynamics(name):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    scenario.simulation.integrator = "runge_kutta5"
    scenario.simulation.accuracy = 1e-10
    result = simulate(scenario, duration=T)
    sol = _relative_reference(scenario)
    for k in range(0, len(result.times), 25):
        x = sol.sol(result.times[k])
        q_BD = result.logs["error_q_BD"][k]
        sign = np.sign(q_BD @ x[:8])
        # Drake RK5 at accuracy 1e-10 vs DOP853 at 1e-11: measured differences <= 6e-8, so
        # 1e-6 absolute leaves > 10x margin (a wrong frame or sign gives errors of order 1).
        np.testing.assert_allclose(sign * q_BD, x[:8], atol=1e-6)
        np.testing.assert_allclose(result.logs["error_omega_BD_B"][k], x[8:11], atol=1e-6)
        np.testing.assert_allclose(result.logs["error_v_BD_B"][k], x[11:14], atol=1e-6)


@pytest.mark.parametrize(
    "name", ["rigid_body_sinusoidal_tracking", "orbit_velocity_free_vs_dq_mekf"]
)
def test_a_plain_simulator_starts_every_loop_in_the_scenario_initial_state(name):
    # Simulator(build_diagram(s)) with nothing set from outside starts at the scenario's
    # relative state (r^B_B/D(0) = [20, 20, 10] m, [5, 5, 5] m in orbit), not at the identity.
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    diagram = build_diagram(scenario)
    simulator = Simulator(diagram)
    simulator.Initialize()
    context = simulator.get_context()

    def value(system, port):
        return system.GetOutputPort(port).Eval(system.GetMyContextFromRoot(context))[None]

    reference = diagram.GetSubsystemByName("reference")
    s = scenario.initial_state
    for loop in scenario.loops():
        station = diagram.GetSubsystemByName(f"{loop.name}_station" if loop.name else "station")
        errors = tracking_errors(
            value(station, "pose"),
            value(station, "dual_velocity"),
            value(reference, "pose"),
            value(reference, "dual_velocity"),
        )
        # In ECI (|r| ~ 1e7 m) the relative position is resolved to ~1e-8 m.
        np.testing.assert_allclose(errors["r_BD_B"][0], s.r_BD_B, rtol=0, atol=1e-7)
        np.testing.assert_allclose(errors["omega_BD_B"][0], s.omega_BD_B, rtol=0, atol=1e-12)
        np.testing.assert_allclose(errors["v_BD_B"][0], s.v_BD_B, rtol=0, atol=1e-8)
        np.testing.assert_allclose(errors["q_BD"][0, :4], s.q_BD, rtol=0, atol=1e-12)
