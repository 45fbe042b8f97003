"""The DqMekf system: the core functions behind a 100 Hz discrete update, and each pose
measurement used exactly once."""

import numpy as np
import pytest

from dqdrake.algebra import dq_exp, dq_from_pose, dq_mul
from dqdrake.estimation import (
    DqMekf,
    DqMekfEstimate,
    DqMekfImu,
    dq_mekf_imu,
    propagate,
    update_pose,
)
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate, ImuModel

Q = np.diag([1e-6] * 6 + [1e-4] * 6)
R = 1e-6 * np.eye(8)
Q_HAT_0 = dq_from_pose([1.0, 0.0, 0.0, 0.0], r_I=[0.0, 0.0, -1.4])
P_0 = 1e-3 * np.eye(12)
W_M = np.array([0.01, 0.02, -0.01, 0.1, 0.0, 0.05])


def make():
    system = DqMekf(Q_HAT_0, np.zeros(6), P_0, Q, R, period=0.01)
    context = system.CreateDefaultContext()
    system.GetInputPort("dual_velocity_measurement").FixValue(context, W_M)
    return system, context


def step(system, context):
    update = system.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(update.get_vector(0).CopyToVector())


def test_steps_equal_the_core_functions_and_each_measurement_is_used_once():
    system, context = make()
    q_m = dq_mul(Q_HAT_0, dq_exp(np.array([0.0, 0.01, 0.0, 0.0, 0.0, 0.02]) * 0.5))
    port = system.GetInputPort("pose_measurement")
    port.FixValue(context, np.concatenate(([0.0], np.zeros(8))))  # none yet
    expected = DqMekfEstimate(Q_HAT_0, np.zeros(6), P_0)
    for k in range(5):
        if k == 2:
            port.FixValue(context, np.concatenate(([1.0], q_m)))  # sample 1 arrives
        step(system, context)
        expected = propagate(expected, W_M, 0.01, Q)
        if k == 2:
            expected, innovation = update_pose(expected, q_m, R)
        # Steps 3 and 4 still see sample 1 on the port: it must not be applied again.
    out = {p: system.GetOutputPort(p).Eval(context) for p in ("pose_estimate", "bias_estimate")}
    np.testing.assert_allclose(out["pose_estimate"], expected.q_hat, atol=1e-15)
    np.testing.assert_allclose(out["bias_estimate"], expected.b_hat, atol=1e-15)
    np.testing.assert_allclose(
        system.GetOutputPort("covariance_diagonal").Eval(context), np.diag(expected.P), atol=1e-18
    )
    np.testing.assert_allclose(system.GetOutputPort("innovation").Eval(context), innovation.nu)
    S = system.GetOutputPort("innovation_covariance").Eval(context).reshape(8, 8)
    np.testing.assert_allclose(S, innovation.S)
    np.testing.assert_allclose(
        system.GetOutputPort("dual_velocity_estimate").Eval(context), W_M - expected.b_hat
    )


def test_velocity_free_without_a_velocity_input():
    system = DqMekf(Q_HAT_0, np.full(6, 0.1), P_0, Q, R)
    context = system.CreateDefaultContext()
    # §4.4: no dual velocity measurement; the estimate is w_hat = -b_hat.
    np.testing.assert_allclose(
        system.GetOutputPort("dual_velocity_estimate").Eval(context), np.full(6, -0.1)
    )
    step(system, context)
    assert system.GetOutputPort("pose_estimate").Eval(context)[0] < 1.0  # it turned


def test_outputs_other_than_velocity_depend_on_state_only():
    system, _ = make()
    for port in ("pose_estimate", "bias_estimate", "covariance_diagonal", "innovation"):
        for k in range(system.num_input_ports()):
            assert not system.HasDirectFeedthrough(k, system.GetOutputPort(port).get_index())


def test_period_must_be_positive():
    with pytest.raises(ValueError, match="period"):
        DqMekf(Q_HAT_0, np.zeros(6), P_0, Q, R, period=0.0)


def test_imu_filter_steps_equal_the_core_functions():
    imu = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]))
    Q15 = np.diag([7e-7] * 3 + [0.0] * 3 + [2e-6] * 3 + [1.9e-5] * 3 + [1.6e-5] * 3)  # Table 9
    P15 = 1e-3 * np.eye(15)
    b0 = np.full(9, 0.01)
    system = DqMekfImu(Q_HAT_0, b0, P15, Q15, R, imu)
    context = system.CreateDefaultContext()
    omega_m, n_m = np.array([0.02, -0.01, 0.1]), np.array([0.01, 0.0, -1.0])
    system.GetInputPort("gyro_measurement").FixValue(context, omega_m)
    system.GetInputPort("specific_force_measurement").FixValue(context, n_m)
    q_m = dq_mul(Q_HAT_0, dq_exp(np.array([0.0, 0.01, 0.0, 0.0, 0.0, 0.02]) * 0.5))
    system.GetInputPort("pose_measurement").FixValue(context, np.concatenate(([1.0], q_m)))
    expected = DqMekfImuEstimate(Q_HAT_0, b0, P15)
    for k in range(3):
        step(system, context)
        expected = dq_mekf_imu.propagate(expected, omega_m, n_m, 0.01, Q15, imu)
        if k == 0:
            expected, _ = dq_mekf_imu.update_pose(expected, q_m, R)
    np.testing.assert_allclose(
        system.GetOutputPort("pose_estimate").Eval(context), expected.q_hat, atol=1e-15
    )
    np.testing.assert_allclose(
        system.GetOutputPort("bias_estimate").Eval(context), expected.b_hat, atol=1e-15
    )
    np.testing.assert_allclose(
        system.GetOutputPort("covariance_diagonal").Eval(context), np.diag(expected.P)
    )
    np.testing.assert_allclose(
        system.GetOutputPort("dual_velocity_estimate").Eval(context),
        dq_mekf_imu.dual_velocity(expected, omega_m),
    )
