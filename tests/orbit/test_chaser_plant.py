"""The chaser MultibodyPlant against independent integrations of Eqs. (51) + (66)."""

import numpy as np
import pytest
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource
from scipy.integrate import solve_ivp

from dqdrake.algebra import DualQuaternion, Quaternion, dual_inertia_matrix
from dqdrake.dynamics import dual_velocity_derivative, pose_derivative
from dqdrake.orbit import ChaserPlant, dq_to_free_body_state, free_body_state_to_dq

MASS = 2.0
INERTIA = np.array([[1.0, 0.1, 0.05], [0.1, 0.63, -0.02], [0.05, -0.02, 0.85]])


def _simulate_chaser(f_B, q0, w0, t_final, accuracy=1e-14):
    builder = DiagramBuilder()
    chaser = builder.AddSystem(ChaserPlant(MASS, INERTIA, q_BI_0=q0, w_BI_B_0=w0))
    force = builder.AddSystem(ConstantVectorSource(f_B))
    builder.Connect(force.get_output_port(), chaser.GetInputPort("dual_force"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_context()
    ResetIntegratorFromFlags(simulator, "runge_kutta5", 0.1)
    simulator.get_mutable_integrator().set_target_accuracy(accuracy)
    simulator.AdvanceTo(t_final)
    chaser_context = chaser.GetMyContextFromRoot(context)
    return (
        chaser.GetOutputPort("pose").Eval(chaser_context),
        chaser.GetOutputPort("dual_velocity").Eval(chaser_context),
    )


def _reference(f_B, q0, w0, t_final):
    M = dual_inertia_matrix(MASS, INERTIA)

    def rhs(t, x):
        return np.concatenate(
            (pose_derivative(x[:8], x[8:]), dual_velocity_derivative(M, f_B, x[8:]))
        )

    sol = solve_ivp(
        rhs, (0.0, t_final), np.concatenate((q0, w0)), method="DOP853", rtol=1e-13, atol=1e-13
    )
    return sol.y[:8, -1], sol.y[8:, -1]


Q0 = DualQuaternion.from_pose(Quaternion.from_euler321(0.3, -0.2, 0.9), r_I=[1, -2, 3]).as_array()
W0 = np.array([0.3, -0.5, 0.8, 0.1, 0.2, -0.3])


def test_torque_free_tumbling_matches_dual_quaternion_equations():
    # Bar: the same pose after 100 s to 1e-8. Drake RK5 at accuracy 1e-14 and DOP853 at
    # rtol 1e-13 agree to ~1e-9 here (measured), so 1e-8 leaves a 10x margin.
    q_drake, w_drake = _simulate_chaser(np.zeros(6), Q0, W0, 100.0)
    q_ref, w_ref = _reference(np.zeros(6), Q0, W0, 100.0)
    np.testing.assert_allclose(q_drake, q_ref, atol=1e-8, rtol=0)
    np.testing.assert_allclose(w_drake, w_ref, atol=1e-8, rtol=0)


def test_constant_body_dual_force_matches_dual_quaternion_equations():
    # A body-fixed force and torque: exercises the dual-force-to-spatial-force conversion.
    f_B = np.array([0.2, -0.1, 0.05, 0.01, 0.02, -0.015])
    q_drake, w_drake = _simulate_chaser(f_B, Q0, W0, 20.0, accuracy=1e-12)
    q_ref, w_ref = _reference(f_B, Q0, W0, 20.0)
    np.testing.assert_allclose(q_drake, q_ref, atol=1e-8, rtol=0)
    np.testing.assert_allclose(w_drake, w_ref, atol=1e-8, rtol=0)


def test_pure_force_without_rotation_is_uniform_acceleration():
    f_B = np.array([1.0, -2.0, 0.5, 0.0, 0.0, 0.0])
    q0 = DualQuaternion.from_pose(Quaternion.from_axis_angle([1, 1, 0], 0.7), r_I=[0, 0, 0])
    q, w = _simulate_chaser(f_B, q0.as_array(), np.zeros(6), 3.0, accuracy=1e-12)
    R_IB = q0.real.rotation_matrix()
    expected_r_I = 0.5 * (R_IB @ f_B[:3]) / MASS * 3.0**2
    np.testing.assert_allclose(DualQuaternion(q).translation_in_parent(), expected_r_I, atol=1e-10)
    np.testing.assert_allclose(w[3:], f_B[:3] / MASS * 3.0, atol=1e-10)


def test_free_body_state_round_trip():
    x = dq_to_free_body_state(Q0, W0)
    q, w = free_body_state_to_dq(x)
    np.testing.assert_allclose(q, Q0, atol=1e-15)
    np.testing.assert_allclose(w, W0, atol=1e-15)


def test_outputs_depend_on_state_only():
    chaser = ChaserPlant(MASS, INERTIA)
    assert not chaser.HasAnyDirectFeedthrough()


def test_non_physical_inertia_is_rejected():
    with pytest.raises(ValueError, match="triangle"):
        ChaserPlant(1.0, np.diag([1.0, 1.0, 3.0]))
