"""The orbital environment and target reference systems against independent integrations."""

import numpy as np
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput
from scipy.integrate import solve_ivp

from dqdrake.algebra import DualQuaternion, dq_from_pose, dual_inertia_matrix
from dqdrake.dynamics import pose_derivative
from dqdrake.dynamics.environment import (
    environment_dual_force,
    gravity_acceleration,
    j2_acceleration,
)
from dqdrake.orbit import ChaserPlant
from dqdrake.orbit.elements import MOLNIYA
from dqdrake.orbit.environment_system import OrbitalEnvironment
from dqdrake.orbit.target_frame import target_frame_pose
from dqdrake.orbit.target_reference import Ellipse, TargetReference

MASS = 100.0
INERTIA = np.array([[22.0, 0.2, 0.5], [0.2, 20.0, 0.4], [0.5, 0.4, 23.0]])
F_D = np.full(6, 0.005)


def _propagate(r0, v0, t_final):
    """The independent reference: r'' = a_g + a_J2 with scipy at tight tolerances."""
    return solve_ivp(
        lambda t, x: np.concatenate((x[3:], gravity_acceleration(x[:3]) + j2_acceleration(x[:3]))),
        (0.0, t_final),
        np.concatenate((r0, v0)),
        method="DOP853",
        rtol=1e-13,
        atol=1e-9,
    )


def test_environment_system_outputs_eq_72():
    env = OrbitalEnvironment(MASS, INERTIA, f_d=F_D)
    context = env.CreateDefaultContext()
    r, _ = MOLNIYA.to_state()
    q = DualQuaternion.from_pose([0.5, 0.5, -0.5, 0.5], r_I=r).as_array()
    env.get_input_port().FixValue(context, q)
    expected = environment_dual_force(dual_inertia_matrix(MASS, INERTIA), q[:4], r, f_d=F_D)
    np.testing.assert_allclose(env.get_output_port().Eval(context), expected, rtol=1e-12)


def test_chaser_in_gravity_and_j2_follows_an_independent_orbit_propagation():
    # Chaser MBP in ECI + environment (gravity, J2) vs scipy on r'' = a_g + a_J2, 2000 s.
    r0, v0 = MOLNIYA.to_state()
    q0 = dq_from_pose([1.0, 0.0, 0.0, 0.0], r_I=r0)
    builder = DiagramBuilder()
    chaser = builder.AddSystem(
        ChaserPlant(MASS, INERTIA, q_BI_0=q0, w_BI_B_0=np.concatenate((np.zeros(3), v0)))
    )
    env = builder.AddSystem(OrbitalEnvironment(MASS, INERTIA, gravity_gradient=False))
    builder.Connect(chaser.GetOutputPort("pose"), env.get_input_port())
    builder.Connect(env.get_output_port(), chaser.GetInputPort("dual_force"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_context()
    ResetIntegratorFromFlags(simulator, "runge_kutta5", 50.0)
    simulator.get_mutable_integrator().set_target_accuracy(1e-13)
    simulator.AdvanceTo(2000.0)
    r_drake = DualQuaternion(
        chaser.GetOutputPort("pose").Eval(chaser.GetMyContextFromRoot(context))
    ).translation_in_parent()

    sol = _propagate(r0, v0, 2000.0)
    # |r| ~ 4e7 m at apogee; both at ~1e-13 relative accuracy: agreement to 1e-3 m is ~1e-11
    # relative (a missing J2 term gives kilometres).
    np.testing.assert_allclose(r_drake, sol.y[:3, -1], atol=1e-3)


def test_target_reference_pose_and_velocity_are_consistent():
    r0, v0 = MOLNIYA.to_state()
    n = MOLNIYA.mean_motion()
    reference = TargetReference(
        r0,
        v0,
        target_frame_pose(r0, v0),
        dq_from_pose([1.0, 0, 0, 0], r_I=[10.0, 0, 0]),
        Ellipse(10.0, 20.0),
        n,
    )
    builder = DiagramBuilder()
    builder.AddSystem(reference)
    pose_log = LogVectorOutput(reference.GetOutputPort("pose"), builder, 1.0)
    velocity_log = LogVectorOutput(reference.GetOutputPort("dual_velocity"), builder, 1.0)
    target_log = LogVectorOutput(reference.GetOutputPort("target_pose"), builder, 1.0)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ResetIntegratorFromFlags(simulator, "runge_kutta5", 1.0)
    simulator.get_mutable_integrator().set_target_accuracy(1e-12)
    simulator.AdvanceTo(600.0)
    context = simulator.get_context()
    t = pose_log.FindLog(context).sample_times()
    q = pose_log.FindLog(context).data().T
    w = velocity_log.FindLog(context).data().T
    # D's pose derivative (central differences of the logged q_DI) equals 1/2 q_DI w^D_D/I.
    for k in (100, 300, 550):
        fd = (q[k + 1] - q[k - 1]) / (t[k + 1] - t[k - 1])
        np.testing.assert_allclose(pose_derivative(q[k], w[k]), fd, atol=1e-5 * np.abs(fd).max())
    # The target frame's origin follows the target's orbit (gravity + J2).
    sol = _propagate(r0, v0, 600.0)
    r_T = DualQuaternion(target_log.FindLog(context).data()[:, -1]).translation_in_parent()
    np.testing.assert_allclose(r_T, sol.y[:3, -1], atol=1e-3)
    # D stays on the ellipse around T: |r_D - r_T| between the semi-axes.
    r_D = DualQuaternion(q[-1]).translation_in_parent()
    assert 10.0 - 1e-6 <= np.linalg.norm(r_D - r_T) <= 20.0 + 1e-6


def test_environment_system_rejects_a_malformed_disturbance():
    import pytest

    from dqdrake.orbit.environment_system import OrbitalEnvironment

    with pytest.raises(ValueError, match="f_d must be a dual force six-vector"):
        OrbitalEnvironment(100.0, INERTIA, f_d=[0.005, 0.005, 0.005])
