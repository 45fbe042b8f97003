"""The DQ-UKF with the accelerometer against independent references: each sigma point moves as
the DQ-MEKF-IMU's mean does, where the models are nearly linear the steps are their
linearisations (the unscented transform of a linear map is exact: finite differences of the
mean dynamics, the DQ-MEKF-IMU's Kalman update), and its time update is the Monte Carlo
mean and covariance of the nonlinear one. Mutants of the sigma points' dynamics and of the
weights fail these checks; the platform system steps as the core functions do."""

import numpy as np
import pytest
from unscented_weight_mutants import apply_weight_mutant

import dqdrake.compiled
import dqdrake.estimation.dq_mekf_imu as dq_mekf_imu
import dqdrake.estimation.dq_ukf as dq_ukf
import dqdrake.estimation.dq_ukf_imu as dq_ukf_imu
from dqdrake.algebra import dq_from_pose, dq_mul, dq_normalize
from dqdrake.config import ConfigError
from dqdrake.estimation import DqMekfImuEstimate, DqUkfImu, ImuModel, UnscentedTransform
from dqdrake.estimation.dq_mekf import pose_error, reset_dual_quaternion
from dqdrake.scenario import load_scenario, parse_scenario

Q_HAT = dq_from_pose(
    np.array([0.8, 0.1, -0.2, 0.55]) / np.linalg.norm([0.8, 0.1, -0.2, 0.55]), r_I=[0.5, 2, -1]
)
B_HAT = np.array([0.01, -0.02, 0.015, 0.05, -0.1, 0.08, 0.004, -0.003, 0.002])
OMEGA_M = np.array([0.3, -0.2, 0.5])
IMU = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]), g_I=np.array([0.0, 0.0, 9.81]))
# About what an accelerometer at rest reads, n = -q* g_I q / c (the body's acceleration of the
# order of 0.1 m/s^2, as on the platform).
N_M = -np.array(dq_mekf_imu.gravity_in_body(*Q_HAT[:4], *IMU.g_I)) / IMU.c + [0.01, -0.02, 0.01]
TRANSFORMS = [UnscentedTransform(), UnscentedTransform(alpha=0.5, beta=2.0, kappa=1.0)]


@pytest.mark.parametrize("substeps", [1, 4])
def test_each_sigma_point_moves_as_the_dq_mekf_imu_mean(substeps):
    rng = np.random.default_rng(3)
    q = np.array([dq_normalize(Q_HAT + 0.05 * rng.normal(size=8)) for _ in range(5)])
    b = B_HAT + 0.05 * rng.normal(size=(5, 9))
    q_new, b_v = dq_ukf_imu.propagate_sigma_points(q, b, OMEGA_M, N_M, 0.02, IMU, substeps)
    for k in range(5):
        mean = dq_mekf_imu.propagate(
            DqMekfImuEstimate(q[k], b[k], np.eye(15)), OMEGA_M, N_M, 0.02, np.eye(15), IMU, substeps
        )
        np.testing.assert_array_equal(q_new[k], mean.q_hat)
        np.testing.assert_array_equal(b_v[k], mean.b_hat[3:6])


def linearised_discrepancy(ut):
    """The unscented time update (0.01 s) and pose update of a small P (sigma 1e-5) against
    their linearisations by independent means: P- against Phi P Phi^T + Q_d, Phi the central
    finite differences of the DQ-MEKF-IMU's mean propagation (one estimate at a time, Python
    floats) in the error space, and the update against the DQ-MEKF-IMU's Kalman update from the
    same prior. (The DQ-MEKF-IMU's own P- holds F over the step, which moves by omega x g_B:
    0.3% of that block per step here, so it is no reference for the time update.) Returns the
    relative differences of P-, of the updated estimate (to its correction), P+ and S."""
    rng = np.random.default_rng(11)
    P = 1e-10 * (np.eye(15) + 0.5 * np.diag(rng.uniform(size=15)))
    Q = 1e-10 * np.eye(15)
    prior = DqMekfImuEstimate(Q_HAT, B_HAT, P)
    ukf = dq_ukf_imu.propagate(prior, OMEGA_M, N_M, 0.01, Q, IMU, ut)

    def moved(chi):
        q = dq_normalize(dq_mul(Q_HAT, reset_dual_quaternion(chi[:6])))
        e = dq_mekf_imu.propagate(
            DqMekfImuEstimate(q, B_HAT + chi[6:], P), OMEGA_M, N_M, 0.01, Q, IMU
        )
        return e.q_hat, e.b_hat

    centre_q, centre_b = moved(np.zeros(15))

    def error(chi):
        q, b = moved(chi)
        return np.concatenate((pose_error(centre_q, q), b - centre_b))

    h = 1e-6
    Phi = np.column_stack([(error(h * u) - error(-h * u)) / (2.0 * h) for u in np.eye(15)])
    linear = Phi @ P @ Phi.T + dq_ukf_imu.process_noise(prior, OMEGA_M, 0.01, Q, IMU)
    d_P_time = np.abs(ukf.P - linear).max() / np.abs(linear).max()
    q_m = dq_normalize(ukf.q_hat + 1e-5 * rng.normal(size=8))
    R = 1e-10 * np.eye(8)
    kalman, a = dq_mekf_imu.update_pose(ukf, q_m, R)
    unscented, b = dq_ukf_imu.update_pose(ukf, q_m, R, ut)
    correction = np.abs(kalman.q_hat - ukf.q_hat).max()
    d_x = max(
        np.abs(kalman.q_hat - unscented.q_hat).max() / correction,
        np.abs(kalman.b_hat - unscented.b_hat).max() / np.abs(kalman.b_hat - ukf.b_hat).max(),
    )
    d_P = np.abs(kalman.P - unscented.P).max() / np.abs(kalman.P).max()
    d_S = np.abs(a.S - b.S).max() / np.abs(a.S).max()
    return d_P_time, d_x, d_P, d_S


# The unscented and the linearised steps differ by the second-order terms the transform keeps
# and the linearisation drops (relative size of the order of sigma, 1e-5 here) and by the
# finite differences' error (h = 1e-6 on a map whose second derivatives are of order 10).
# Measured (both weight sets): P- 8.9e-11, the estimate 8.9e-6 of its correction, P+ 2.5e-10,
# S 4.0e-10; the bounds are ten times those or more.
LINEAR_TOLERANCE = (1e-9, 1e-4, 3e-9, 4e-9)


@pytest.mark.parametrize("ut", TRANSFORMS, ids=["default", "alpha0.5_kappa1"])
def test_nearly_linear_steps_are_their_linearisations(ut):
    d = linearised_discrepancy(ut)
    assert np.all(np.array(d) < LINEAR_TOLERANCE), d


def frozen_velocity_bias(q, b, omega_m, n_m, dt, imu, substeps=1):
    """Mutant: the sigma points' b_v is held (Eq. 150 left out)."""
    q_new, _ = TRUE_POINTS(q, b, omega_m, n_m, dt, imu, substeps)
    return q_new, b[:, 3:6].copy()


TRUE_POINTS = dq_ukf_imu.propagate_sigma_points


@pytest.fixture
def mutate(monkeypatch):
    def apply(name):
        if name == "b_v held":  # on the numpy path (the time update's kernel is its bits)
            monkeypatch.setattr(dqdrake.compiled, "ENABLED", False)
            monkeypatch.setattr(dq_ukf_imu, "propagate_sigma_points", frozen_velocity_bias)
        else:
            apply_weight_mutant(monkeypatch, name)

    return apply


@pytest.mark.parametrize("mutant", ["b_v held", "wrong pair weights"])
def test_mutants_are_no_longer_their_linearisations(mutate, mutant):
    mutate(mutant)
    try:
        d = linearised_discrepancy(TRANSFORMS[0])
    except FloatingPointError:  # detected too: the mutant's P is no longer positive definite
        return
    assert not np.all(np.array(d) < LINEAR_TOLERANCE), d


def time_update_against_monte_carlo(ut, samples=100_000):
    """One 0.5 s time update (10 RK4 sub-steps, Q = 0) of a P with sigma 0.03 on vec(dq_r),
    0.2 on vec(dq_d), 0.1 rad/s on b_omega, 0.1 m/s on b_v and 0.05 on b_n: the UKF's against
    the sample mean and covariance of ``samples`` errors drawn from P, each mapped through the
    reset (Eqs. 135-136) composed with q_hat, moved by the mean dynamics and taken back to the
    error space about the UKF's mean. Returns the sample mean error in standard errors (15) and
    the largest covariance difference over sigma_i sigma_j."""
    rng = np.random.default_rng(5)
    sigma = np.array([0.03] * 3 + [0.2] * 3 + [0.1] * 6 + [0.05] * 3)
    P = np.diag(sigma**2)
    dt, substeps = 0.5, 10
    prior = DqMekfImuEstimate(Q_HAT, B_HAT, P)
    ukf = dq_ukf_imu.propagate(prior, OMEGA_M, N_M, dt, np.zeros((15, 15)), IMU, ut, substeps)
    x = rng.multivariate_normal(np.zeros(15), P, size=samples)
    q = dq_ukf.dq_left_mul_rows(Q_HAT, dq_ukf.reset_dual_quaternion_rows(x[:, :6]))
    b = B_HAT + x[:, 6:]
    q, b[:, 3:6] = dq_ukf_imu.propagate_sigma_points(q, b, OMEGA_M, N_M, dt, IMU, substeps)
    e = np.hstack((dq_ukf.pose_errors(ukf.q_hat, q), b - ukf.b_hat))
    s = e.std(axis=0)
    mean_in_standard_errors = e.mean(axis=0) / (s / np.sqrt(samples))
    return mean_in_standard_errors, (np.abs(np.cov(e.T) - ukf.P) / np.outer(s, s)).max()


# The mean is exact to second order for a Gaussian: the sample mean error is sampling noise
# (measured |z| <= 2.5 standard errors, both weight sets; bound 4). The covariance: within
# 0.027 sigma_i sigma_j (default) and 0.017 (alpha 0.5, kappa 1), most of it in b_v, which
# the attitude error moves through g (the transform's fourth moments are not a Gaussian's);
# bound 0.05.
@pytest.mark.parametrize("ut", TRANSFORMS, ids=["default", "alpha0.5_kappa1"])
def test_time_update_matches_monte_carlo(ut):
    z, covariance_error = time_update_against_monte_carlo(ut)
    assert np.abs(z).max() < 4.0, z
    assert covariance_error < 0.05, covariance_error


@pytest.mark.parametrize("mutant", ["wrong pair weights", "wrong centre weight"])
def test_mutants_fail_the_monte_carlo_check(mutate, mutant):
    mutate(mutant)
    z, covariance_error = time_update_against_monte_carlo(TRANSFORMS[0])
    assert np.abs(z).max() >= 4.0 or covariance_error >= 0.05, (z, covariance_error)


def test_system_steps_equal_the_core_functions():
    Q = dq_mekf_imu.process_noise(*(np.diag(np.full(3, v)) for v in (1e-6, 1e-8, 1e-5, 1e-9)))
    R = 1e-6 * np.eye(8)
    P_0 = np.diag(1e-3 * np.arange(1.0, 16.0))
    ut = UnscentedTransform(alpha=0.5, kappa=1.0)
    system = DqUkfImu(Q_HAT, B_HAT, P_0, Q, R, IMU, alpha=0.5, kappa=1.0)
    context = system.CreateDefaultContext()
    system.GetInputPort("gyro_measurement").FixValue(context, OMEGA_M)
    system.GetInputPort("specific_force_measurement").FixValue(context, N_M)
    q_m = dq_normalize(Q_HAT + 1e-3)
    system.GetInputPort("pose_measurement").FixValue(context, np.concatenate(([1.0], q_m)))
    expected = DqMekfImuEstimate(Q_HAT, B_HAT, P_0)
    for k in range(3):
        state = context.get_discrete_state().Clone()
        system.CalcForcedDiscreteVariableUpdate(context, state)
        context.SetDiscreteState(state)
        if k == 0:  # the sample is applied once
            expected, innovation = dq_ukf_imu.update_pose(expected, q_m, R, ut)
        expected = dq_ukf_imu.propagate(expected, OMEGA_M, N_M, 0.01, Q, IMU, ut)
    out = {p.get_name(): p.Eval(context) for p in map(system.get_output_port, range(7))}
    np.testing.assert_array_equal(out["pose_estimate"], expected.q_hat)
    np.testing.assert_array_equal(out["bias_estimate"], expected.b_hat)
    np.testing.assert_array_equal(out["covariance_diagonal"], np.diag(expected.P))
    np.testing.assert_array_equal(out["pose_covariance"], np.ravel(expected.P[:6, :6]))
    np.testing.assert_array_equal(out["innovation"], innovation.nu)
    np.testing.assert_array_equal(out["innovation_covariance"], np.ravel(innovation.S))
    np.testing.assert_array_equal(
        out["dual_velocity_estimate"],
        np.concatenate((OMEGA_M - expected.b_hat[:3], -expected.b_hat[3:6])),
    )


UKF_SCENARIO = "scenarios/platform_5dof_thrusters_pose_tracking_ukf.yaml"


def test_the_platform_scenario_flies_the_unscented_filter_with_the_dq_mekfs_tuning():
    ukf = load_scenario(UKF_SCENARIO)
    mekf = load_scenario("scenarios/platform_5dof_thrusters_pose_tracking.yaml")
    assert type(ukf.estimator).__name__ == "DqUkfImuEstimator"
    assert type(mekf.estimator).__name__ == "DqMekfImuEstimator"
    for name in ("q_SI_0", "r_CR_OI_I_0", "b_omega_deg_s", "b_v", "b_n", "P_tilde_0", "Q", "R"):
        np.testing.assert_array_equal(getattr(ukf.estimator, name), getattr(mekf.estimator, name))
    assert (ukf.estimator.alpha, ukf.estimator.beta, ukf.estimator.kappa) == (1.0, 2.0, 0.0)


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("alpha", "0.0", r"estimator\.alpha must be positive"),
        ("kappa", "-12.0", r"estimator\.kappa must be greater than -12"),
        ("beta", ".nan", r"estimator\.beta must be a finite number"),
    ],
)
def test_bad_transform_parameters_are_named(field, value, message):
    text = open(UKF_SCENARIO).read()
    old = {"alpha": "alpha: 1.0", "beta": "beta: 2.0", "kappa": "kappa: 0.0"}[field]
    assert old in text
    with pytest.raises(ConfigError, match=message):
        parse_scenario(text.replace(old, f"{field}: {value}"))


@pytest.mark.parametrize("substeps", [1, 3])
def test_the_sigma_points_kernel_is_the_numpy_path_bit_for_bit(substeps):
    # Random poses and biases of 31 points, the elementwise arithmetic one point at a time.
    from dqdrake.algebra import quat_exp
    from tests.kernel_paths import kernels

    rng = np.random.default_rng(substeps)
    for _ in range(50):
        q = np.array([dq_from_pose(quat_exp(rng.normal(size=3)), r_I=rng.normal(size=3))
                      for _ in range(31)])  # fmt: skip
        b = 0.1 * rng.normal(size=(31, 9))
        omega_m, n_m = rng.normal(size=3), rng.normal(size=3)
        paths = []
        for enabled in (True, False):
            with kernels(enabled):
                paths.append(
                    dq_ukf_imu.propagate_sigma_points(q, b, omega_m, n_m, 0.01, IMU, substeps)
                )
        for compiled, numpy in zip(*paths, strict=True):
            np.testing.assert_array_equal(compiled, numpy)


@pytest.mark.parametrize("substeps", [1, 2])
def test_the_noise_covariance_kernel_is_the_numpy_path_bit_for_bit(substeps):
    # Random estimates, rates and diagonal Q: each product numpy's dgemm for its layouts.
    from dqdrake.algebra import quat_exp
    from tests.kernel_paths import kernels

    rng = np.random.default_rng(10 + substeps)
    for _ in range(50):
        q_hat = dq_from_pose(quat_exp(rng.normal(size=3)), r_I=rng.normal(size=3))
        estimate = DqMekfImuEstimate(q_hat, 0.1 * rng.normal(size=9), np.eye(15))
        Q = np.diag(rng.uniform(1e-9, 1e-3, 15))
        omega_m = rng.normal(size=3)
        paths = []
        for enabled in (True, False):
            with kernels(enabled):
                paths.append(dq_ukf_imu.process_noise(estimate, omega_m, 0.01, Q, IMU, substeps))
        np.testing.assert_array_equal(*paths)
        np.testing.assert_array_equal(np.signbit(paths[0]), np.signbit(paths[1]))


def random_estimate(rng) -> DqMekfImuEstimate:
    """A random pose and biases, a random P over seven decades plus a small diagonal."""
    from dqdrake.algebra import quat_exp

    A = rng.normal(size=(15, 15))
    P = A @ A.T * 10 ** rng.uniform(-8, -1) + np.diag(rng.uniform(1e-12, 1e-4, 15))
    q_hat = dq_from_pose(quat_exp(rng.normal(size=3)), r_I=rng.normal(size=3))
    return DqMekfImuEstimate(q_hat, 0.1 * rng.normal(size=9), 0.5 * (P + P.T))


@pytest.mark.parametrize("substeps", [1, 2])
def test_the_time_update_kernel_is_the_numpy_path_bit_for_bit(substeps):
    # Random estimates, rates, Q and steps up to 1 s (where the mean iterates), both
    # transforms: q_bar, b_bar and P- with their zeros' signs; a P that is not positive
    # definite takes the numpy path's error.
    from tests.kernel_paths import kernels

    rng = np.random.default_rng(30 + substeps)
    for k in range(60):
        estimate = random_estimate(rng)
        Q = np.diag(rng.uniform(1e-9, 1e-3, 15))
        args = (rng.normal(size=3), rng.normal(size=3), (0.01, 0.1, 1.0)[k % 3], Q, IMU)
        paths = []
        for enabled in (True, False):
            with kernels(enabled):
                e = dq_ukf_imu.propagate(estimate, *args, TRANSFORMS[k % 2], substeps)
                paths.append((e.q_hat, e.b_hat, e.P))
        for compiled, numpy in zip(*paths, strict=True):
            np.testing.assert_array_equal(compiled, numpy)
            np.testing.assert_array_equal(np.signbit(compiled), np.signbit(numpy))
    indefinite = DqMekfImuEstimate(estimate.q_hat, np.zeros(9), -np.eye(15))
    with kernels(True), pytest.raises(FloatingPointError, match="not positive definite"):
        dq_ukf_imu.propagate(indefinite, *args)


def test_the_systems_step_kernel_is_the_shells_step_bit_for_bit():
    # 40 steps of the system from a random estimate, a new pose (in either hemisphere) at
    # every fourth, with the kernels on and off: the state after each step.
    from tests.kernel_paths import kernels

    rng = np.random.default_rng(40)
    e = random_estimate(rng)
    Q = np.diag(rng.uniform(1e-9, 1e-5, 15))
    R = np.diag(rng.uniform(1e-9, 1e-6, 8))
    poses = [dq_normalize(e.q_hat + 1e-3 * rng.normal(size=8)) * (-1) ** k for k in range(10)]
    system = DqUkfImu(e.q_hat, e.b_hat, e.P, Q, R, IMU, alpha=0.5, kappa=1.0)
    states = {}
    for enabled in (True, False):
        context = system.CreateDefaultContext()
        system.GetInputPort("gyro_measurement").FixValue(context, OMEGA_M)
        system.GetInputPort("specific_force_measurement").FixValue(context, N_M)
        states[enabled] = []
        with kernels(enabled):
            for k in range(40):
                z = np.concatenate(([1.0 + k // 4], poses[k // 4]))
                system.GetInputPort("pose_measurement").FixValue(context, z)
                state = context.get_discrete_state().Clone()
                system.CalcForcedDiscreteVariableUpdate(context, state)
                context.SetDiscreteState(state)
                states[enabled].append(context.get_discrete_state(0).get_value().copy())
    for compiled, numpy in zip(states[True], states[False], strict=True):
        np.testing.assert_array_equal(compiled, numpy)
        np.testing.assert_array_equal(np.signbit(compiled), np.signbit(numpy))
