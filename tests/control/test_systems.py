"""The controller and reference LeafSystems against their functional cores."""

import numpy as np
from pydrake.systems.analysis import Simulator
from scipy.integrate import solve_ivp
from section_3_3_1 import INERTIA, MASS, PROFILE

from dqdrake.algebra import DualQuaternion, Quaternion, dual_inertia_matrix
from dqdrake.control import (
    DualVelocityReference,
    PoseError,
    VelocityFeedbackPoseTracker,
    VelocityFreePoseTracker,
    velocity_feedback_dual_force,
    velocity_free_dual_force,
)
from dqdrake.dynamics import error_dual_quaternion, pose_derivative, relative_dual_velocity

Q_BI = DualQuaternion.from_pose(Quaternion.from_euler321(0.2, 0.3, -0.4), r_I=[1, 2, 3]).as_array()
Q_DI = DualQuaternion.from_pose(Quaternion.from_euler321(-0.5, 0.1, 0.2), r_I=[0, -1, 2]).as_array()
W_BI = np.array([0.1, -0.2, 0.05, 0.3, 0.0, -0.1])


def _fix_reference(system, context, t=2.0):
    system.GetInputPort("reference_pose").FixValue(context, Q_DI)
    system.GetInputPort("reference_dual_velocity").FixValue(context, PROFILE.dual_velocity(t))
    system.GetInputPort("reference_dual_acceleration").FixValue(
        context, PROFILE.dual_acceleration(t)
    )


def test_velocity_feedback_tracker_wires_its_ports_to_eq_79():
    tracker = VelocityFeedbackPoseTracker(MASS, INERTIA, kp=0.2, kd=0.4)
    context = tracker.CreateDefaultContext()
    tracker.GetInputPort("pose").FixValue(context, Q_BI)
    tracker.GetInputPort("dual_velocity").FixValue(context, W_BI)
    _fix_reference(tracker, context)
    q_BD = error_dual_quaternion(Q_BI, Q_DI)
    w_DI = PROFILE.dual_velocity(2.0)
    expected = velocity_feedback_dual_force(
        dual_inertia_matrix(MASS, INERTIA),
        0.2,
        0.4,
        q_BD,
        relative_dual_velocity(q_BD, W_BI, w_DI),
        w_DI,
        PROFILE.dual_acceleration(2.0),
    )
    np.testing.assert_allclose(tracker.GetOutputPort("dual_force").Eval(context), expected)


def test_velocity_free_tracker_filter_starts_at_zero_and_wires_eq_82():
    kp, kd, kf = 0.2, 0.4, 10.0
    tracker = VelocityFreePoseTracker(MASS, INERTIA, kp, kd, kf)
    context = tracker.CreateDefaultContext()
    tracker.GetInputPort("pose").FixValue(context, Q_BI)
    _fix_reference(tracker, context)
    np.testing.assert_array_equal(context.get_continuous_state_vector().CopyToVector(), 0.0)
    q_BD = error_dual_quaternion(Q_BI, Q_DI)
    z = tracker.GetOutputPort("filter_output").Eval(context)
    np.testing.assert_allclose(z, kd * kf * q_BD, atol=1e-15)  # x_p(0) = 0
    expected = velocity_free_dual_force(
        dual_inertia_matrix(MASS, INERTIA),
        kp,
        q_BD,
        z,
        PROFILE.dual_velocity(2.0),
        PROFILE.dual_acceleration(2.0),
    )
    np.testing.assert_allclose(tracker.GetOutputPort("dual_force").Eval(context), expected)
    derivative = tracker.EvalTimeDerivatives(context).CopyToVector()
    np.testing.assert_allclose(derivative, kf * q_BD, atol=1e-15)


def test_pose_error_system():
    system = PoseError()
    context = system.CreateDefaultContext()
    system.GetInputPort("pose").FixValue(context, Q_BI)
    system.GetInputPort("reference_pose").FixValue(context, Q_DI)
    np.testing.assert_allclose(
        system.get_output_port().Eval(context), error_dual_quaternion(Q_BI, Q_DI)
    )


def test_reference_integrates_the_dual_kinematics():
    q0 = DualQuaternion.from_pose(Quaternion.identity(), r_I=[1.0, 0.0, -2.0]).as_array()
    reference = DualVelocityReference(PROFILE, q0)
    assert not reference.HasAnyDirectFeedthrough()
    simulator = Simulator(reference)
    simulator.get_mutable_integrator().set_target_accuracy(1e-12)
    simulator.AdvanceTo(25.0)
    context = simulator.get_context()
    sol = solve_ivp(
        lambda t, q: pose_derivative(q, PROFILE.dual_velocity(t)),
        (0, 25.0),
        q0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    # Both integrators run at ~1e-12 local accuracy over 25 s: agreement to 1e-8.
    np.testing.assert_allclose(
        reference.GetOutputPort("pose").Eval(context), sol.y[:, -1], atol=1e-8
    )
    np.testing.assert_allclose(
        reference.GetOutputPort("dual_velocity").Eval(context), PROFILE.dual_velocity(25.0)
    )


def test_sinusoid_acceleration_is_the_derivative_of_velocity():
    h = 1e-6
    for t in (0.0, 1.3, 7.7):
        fd = (PROFILE.dual_velocity(t + h) - PROFILE.dual_velocity(t - h)) / (2 * h)
        np.testing.assert_allclose(PROFILE.dual_acceleration(t), fd, atol=1e-9)
