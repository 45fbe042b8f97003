"""The filter systems: the core functions behind a 100 Hz discrete update (a new measurement
first, then the propagation), and each pose measurement used exactly once."""

import numpy as np
import pytest

import dqdrake.compiled
from dqdrake.algebra import (
    dq_exp,
    dq_from_pose,
    dq_mul,
    dq_translation_in_body,
    dq_translation_in_parent,
)
from dqdrake.estimation import (
    DqMekf,
    DqMekfEstimate,
    DqMekfImu,
    QMekf,
    QvAekf,
    SqvAekf,
    dq_mekf_imu,
    propagate,
    q_mekf,
    qv_aekf,
    sqv_aekf,
    update_pose,
    update_pose_position,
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
        # A measurement first, then the propagation to the next step time.
        if k == 2:
            expected, innovation = update_pose(expected, q_m, R)
        expected = propagate(expected, W_M, 0.01, Q)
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
    # One 10 ms step of the screw w_hat = -0.1 [1, 1, 1 | 1, 1, 1] (v parallel to omega): a
    # turn by 0.01 x 0.1 sqrt(3) rad about -[1, 1, 1] / sqrt(3) and a shift of 0.01 x -0.1
    # along each axis, from the identity at r^I = [0, 0, -1.4].
    pose = system.GetOutputPort("pose_estimate").Eval(context)
    half = 0.5 * 0.01 * 0.1 * np.sqrt(3.0)
    np.testing.assert_allclose(pose[:4], [np.cos(half), *np.full(3, -np.sin(half) / np.sqrt(3))])
    np.testing.assert_allclose(dq_translation_in_parent(pose), [-0.001, -0.001, -1.401])
    expected = propagate(DqMekfEstimate(Q_HAT_0, np.full(6, 0.1), P_0), np.zeros(6), 0.01, Q)
    np.testing.assert_allclose(pose, expected.q_hat, atol=1e-15)
    np.testing.assert_array_equal(system.GetOutputPort("bias_estimate").Eval(context), 0.1)
    np.testing.assert_allclose(
        system.GetOutputPort("covariance_diagonal").Eval(context), np.diag(expected.P)
    )


def test_outputs_other_than_velocity_depend_on_state_only():
    system, _ = make()
    for port in ("pose_estimate", "bias_estimate", "covariance_diagonal", "innovation"):
        for k in range(system.num_input_ports()):
            assert not system.HasDirectFeedthrough(k, system.GetOutputPort(port).get_index())


@pytest.mark.parametrize(
    "make_system, reads",
    [
        (lambda: make()[0], {"dual_velocity_measurement"}),
        (
            lambda: DqMekfImu(Q_HAT_0, np.zeros(9), 1e-3 * np.eye(15), np.eye(15), R, ImuModel()),
            {"gyro_measurement"},
        ),
        (
            lambda: QMekf([1.0, 0, 0, 0], np.zeros(3), np.eye(6), np.eye(6), np.eye(4)),
            {"gyro_measurement"},
        ),
    ],
)
def test_the_velocity_estimate_depends_on_the_inputs_it_reads_only(make_system, reads):
    # w_hat = [omega_m - b_omega, ...] depends on the gyro or dual velocity input at the same
    # instant; the specific force and the pose measurement enter through the state only.
    system = make_system()
    velocity = system.GetOutputPort("dual_velocity_estimate").get_index()
    for k in range(system.num_input_ports()):
        name = system.get_input_port(k).get_name()
        assert system.HasDirectFeedthrough(k, velocity) == (name in reads), name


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
        if k == 0:
            expected, _ = dq_mekf_imu.update_pose(expected, q_m, R)
        expected = dq_mekf_imu.propagate(expected, omega_m, n_m, 0.01, Q15, imu)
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


@pytest.mark.parametrize("name", ["dq_mekf", "qv_aekf", "sqv_aekf"])
def test_attitude_position_filters_step_as_their_cores(name):
    # Every output slice against the core's estimate; distinct biases and variances, so that
    # two slices swapped (position and bias, attitude and position blocks) differ.
    R7 = np.diag([1e-6] * 4 + [2.5e-6] * 3)
    q0 = np.array([0.7071, 0.0, 0.0, 0.7071]) / np.linalg.norm([0.7071, 0.0, 0.0, 0.7071])
    r0_I = np.array([0.1, 0.2, -1.4])
    r0_B = dq_translation_in_body(dq_from_pose(q0, r_I=r0_I))
    P12 = np.diag(1e-3 * np.arange(1.0, 13.0))
    b0 = np.array([0.01, 0.02, 0.03, -0.01, -0.02, -0.03])
    if name == "dq_mekf":
        system = DqMekf(dq_from_pose(q0, r_I=r0_I), b0, P12, Q, R7, measurement="attitude_position")
        expected = DqMekfEstimate(dq_from_pose(q0, r_I=r0_I), b0, P12)

        def update(e, q, r):
            e, innovation = update_pose_position(e, q, r, R7)
            return e, innovation.nu, innovation.S

        core = (propagate, update)
    elif name == "qv_aekf":
        system = QvAekf(q0, r0_B, b0, P12, Q, R7)
        expected = qv_aekf.QvAekfEstimate(q0, r0_B, b0, P12)
        core = (qv_aekf.propagate, lambda e, q, r: qv_aekf.update(e, q, r, R7))
    else:
        system = SqvAekf(q0, r0_B, b0, P12, Q, R7)
        a, p = [0, 1, 2, 6, 7, 8], [3, 4, 5, 9, 10, 11]
        expected = sqv_aekf.SqvAekfEstimate(
            q_mekf.QMekfEstimate(q0, b0[:3], P12[np.ix_(a, a)]),
            sqv_aekf.PositionEstimate(r0_B, b0[3:], P12[np.ix_(p, p)]),
        )
        core = (sqv_aekf.propagate, lambda e, q, r: sqv_aekf.update(e, q, r, R7))
    context = system.CreateDefaultContext()
    system.GetInputPort("dual_velocity_measurement").FixValue(context, W_M)
    q_m, r_m = np.array([0.70, 0.01, 0.0, 0.714]), r0_I + 0.01
    system.GetInputPort("pose_measurement").FixValue(context, np.concatenate(([1.0], q_m, r_m)))
    for k in range(3):
        step(system, context)
        if k == 0:
            expected, nu, S = core[1](expected, q_m, r_m)
        expected = core[0](expected, W_M, 0.01, Q)
    assert system.last_measurement_count(context) == 1
    out = {p.get_name(): p.Eval(context) for p in map(system.get_output_port, range(6))}
    if name == "dq_mekf":
        q_hat, b_hat, P_diagonal = expected.q_hat, expected.b_hat, np.diag(expected.P)
        np.testing.assert_allclose(out["pose_estimate"], q_hat, atol=1e-15)
    else:
        if name == "qv_aekf":
            q_hat, r_hat, b_hat, P_diagonal = (
                expected.q_hat,
                expected.r_hat,
                expected.b_hat,
                np.diag(expected.P),
            )
        else:
            attitude, position = expected.attitude, expected.position
            q_hat, r_hat = attitude.q_hat, position.r_hat
            b_hat = np.concatenate((attitude.b_hat, position.b_hat))  # [b_omega, b_v]
            # [vec(dq_r), b_omega | r^B, b_v]
            P_diagonal = np.concatenate((np.diag(attitude.P), np.diag(position.P)))
        np.testing.assert_allclose(out["pose_estimate"][:4], q_hat, atol=1e-15)
        np.testing.assert_allclose(dq_translation_in_body(out["pose_estimate"]), r_hat, atol=1e-14)
    np.testing.assert_allclose(out["bias_estimate"], b_hat, atol=1e-15)
    np.testing.assert_allclose(out["covariance_diagonal"], P_diagonal, rtol=1e-14)
    np.testing.assert_allclose(out["innovation"], nu, rtol=1e-14)
    np.testing.assert_allclose(out["innovation_covariance"], np.ravel(S), rtol=1e-14)
    np.testing.assert_allclose(out["dual_velocity_estimate"], W_M - b_hat, atol=1e-15)


def test_measurement_kind_must_be_known():
    with pytest.raises(ValueError, match="measurement must be one of"):
        DqMekf(Q_HAT_0, np.zeros(6), P_0, Q, R, measurement="position")


def test_q_mekf_system_steps_as_its_core():
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    Q6, R4 = np.diag([1e-6] * 3 + [1e-8] * 3), 1e-6 * np.eye(4)
    P6 = 1e-3 * np.eye(6)
    system = QMekf(q0, np.zeros(3), P6, Q6, R4)
    context = system.CreateDefaultContext()
    omega_m = np.array([0.01, -0.02, 0.1])
    system.GetInputPort("gyro_measurement").FixValue(context, omega_m)
    q_m = np.array([0.9999, 0.01, 0.0, 0.0]) / np.linalg.norm([0.9999, 0.01, 0.0, 0.0])
    system.GetInputPort("pose_measurement").FixValue(context, np.concatenate(([1.0], q_m)))
    expected = q_mekf.QMekfEstimate(q0, np.zeros(3), P6)
    for k in range(3):
        step(system, context)
        if k == 0:
            expected, _, _ = q_mekf.update_attitude(expected, q_m, R4)
        expected = q_mekf.propagate(expected, omega_m, 0.01, Q6)
    pose = system.GetOutputPort("pose_estimate").Eval(context)
    np.testing.assert_allclose(pose, np.concatenate((expected.q_hat, np.zeros(4))), atol=1e-15)
    np.testing.assert_allclose(system.GetOutputPort("bias_estimate").Eval(context), expected.b_hat)
    assert system.GetOutputPort("innovation").size() == 4


@pytest.mark.parametrize("P_0", ["positive", "indefinite"])
def test_the_imu_filters_step_kernel_follows_the_shells_step(P_0, monkeypatch):
    # Steps with a new pose, the same pose again, none at all (unconnected inputs: zeros), and
    # an indefinite P (S not positive definite: the kernel hands the step to the shell).
    imu = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]))
    Q15 = np.diag([7e-7] * 3 + [0.0] * 3 + [2e-6] * 3 + [1.9e-5] * 3 + [1.6e-5] * 3)
    P15 = 1e-3 * np.eye(15) if P_0 == "positive" else np.diag(np.linspace(-1.0, 1.0, 15))
    q_m = dq_mul(Q_HAT_0, dq_exp(np.array([0.0, 0.01, 0.0, 0.0, 0.0, 0.02]) * 0.5))
    states = []
    for enabled in (False, True):
        monkeypatch.setattr(dqdrake.compiled, "ENABLED", enabled)
        system = DqMekfImu(Q_HAT_0, np.full(9, 0.01), P15, Q15, R, imu)
        context = system.CreateDefaultContext()
        history = []
        for k in range(6):
            if k == 4:
                context = system.CreateDefaultContext()  # nothing connected
            elif k < 4:
                system.GetInputPort("gyro_measurement").FixValue(context, [0.02, -0.01, 0.1 * k])
                system.GetInputPort("specific_force_measurement").FixValue(context, [0, 0, -1.0])
                z = np.concatenate(([1.0 + (k >= 2)], q_m))
                system.GetInputPort("pose_measurement").FixValue(context, z)
            step(system, context)
            history.append(context.get_discrete_state_vector().CopyToVector())
        states.append(np.array(history))
    scale = np.abs(states[0]).max(axis=0)
    np.testing.assert_allclose(states[1], states[0], rtol=1e-12, atol=0.0)
    assert np.all(np.abs(states[1] - states[0]) <= 1e-12 * scale)
