"""The DQ-UKF against independent references: the covariance its sigma points encode, the
DQ-MEKF where the models are nearly linear (the unscented transform of a linear map is exact),
Monte Carlo sampling of the nonlinear time update, and NEES on a short bench run. Mutants of
the weights and of the mean's re-averaging fail these checks."""

import copy

import numpy as np
import pytest
from consistency_bar import consistency, integrated_autocorrelation_time
from scipy.stats import chi2
from unscented_weight_mutants import apply_weight_mutant

import dqdrake.estimation.dq_mekf as dq_mekf
import dqdrake.estimation.dq_ukf as dq_ukf
from dqdrake.algebra import (
    dq_exp,
    dq_from_pose,
    dq_mul,
    dq_normalize,
    dq_translation_in_parent,
)
from dqdrake.config import ConfigError
from dqdrake.estimation import DqMekfEstimate, DqUkf, UnscentedTransform
from dqdrake.filter_bench.scenario.metrics import diagonal_nees, nees
from dqdrake.scenario import load_scenario, parse_scenario, simulate

RNG = np.random.default_rng(7)
Q_HAT = dq_from_pose(
    np.array([0.8, 0.1, -0.2, 0.55]) / np.linalg.norm([0.8, 0.1, -0.2, 0.55]), r_I=[0.5, 2, -1]
)
B_HAT = np.array([0.05, -0.1, 0.2, 0.1, 0.0, -0.2])
W_M = np.array([0.3, -0.2, 0.5, 0.4, 0.1, -0.3])
TRANSFORMS = [UnscentedTransform(), UnscentedTransform(alpha=0.5, beta=2.0, kappa=1.0)]


def correlated_covariance(sigma: np.ndarray, rng) -> np.ndarray:
    """diag(sigma) C diag(sigma) with C half a random correlation matrix, half the identity."""
    X = rng.normal(size=(len(sigma), len(sigma)))
    C = X @ X.T
    d = np.sqrt(np.diag(C))
    return np.outer(sigma, sigma) * (0.5 * C / np.outer(d, d) + 0.5 * np.eye(len(sigma)))


def no_reaveraging(q, W_m, q_0, ut):
    """Mutant: the propagated mean is the propagated centre sigma point."""
    return q_0, dq_ukf.pose_errors(q_0, q), 0


@pytest.fixture
def mutate(monkeypatch):
    def apply(name):
        if name == "no re-averaging":
            monkeypatch.setattr(dq_ukf, "mean_pose", no_reaveraging)
        else:
            apply_weight_mutant(monkeypatch, name)

    return apply


def test_row_algebra_equals_the_array_functions():
    for scale in (1e-5, 0.009, 0.02, 0.7):  # both sides of the series threshold of exp
        v = RNG.normal(size=(5, 6)) * scale
        for row, expected in zip(dq_ukf.dq_exp_rows(v), map(dq_exp, v), strict=True):
            np.testing.assert_allclose(row, expected, atol=1e-16)
    a = np.array([dq_normalize(RNG.normal(size=8)) for _ in range(5)])
    b = np.array([dq_normalize(RNG.normal(size=8)) for _ in range(5)])
    np.testing.assert_allclose(
        dq_ukf.dq_mul_rows(a, b), [dq_mul(x, y) for x, y in zip(a, b, strict=True)]
    )
    np.testing.assert_allclose(dq_ukf.dq_left_mul_rows(a[0], b), [dq_mul(a[0], y) for y in b])
    dx = RNG.normal(size=(6, 6)) * np.array([[0.3], [0.3], [0.3], [1.5], [1.5], [1.5]])
    np.testing.assert_allclose(
        dq_ukf.reset_dual_quaternion_rows(dx),
        [dq_mekf.reset_dual_quaternion(x) for x in dx],  # Eq. (135) and, |dx_r| > 1, (136)
        atol=1e-15,
    )
    np.testing.assert_allclose(
        dq_ukf.pose_errors(a[0], b), [dq_mekf.pose_error(a[0], y) for y in b], atol=1e-15
    )


@pytest.mark.parametrize("ut", TRANSFORMS, ids=["default", "alpha0.5_kappa1"])
def test_sigma_points_carry_the_mean_and_covariance(ut):
    # The weighted sample mean and covariance of the sigma points are 0 and P exactly: the
    # unscented transform of the identity (and so of any linear map) is exact.
    P = correlated_covariance(np.linspace(0.01, 1.0, 12), RNG)
    W_m, W_c, gamma = ut.weights()
    chi = dq_ukf.sigma_points(P, gamma)
    assert W_m.sum() == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(W_m @ chi, 0.0, atol=1e-15)
    np.testing.assert_allclose((chi.T * W_c) @ chi, P, rtol=1e-12, atol=1e-16)


# The weights by hand (module docstring of dq_ukf): lambda = alpha^2 (n + kappa) - n,
# W_m0 = lambda / (n + lambda), W_c0 = W_m0 + 1 - alpha^2 + beta, W_i = 1 / (2 (n + lambda)),
# gamma = sqrt(n + lambda). (alpha, beta, kappa, n): (W_m0, W_c0, W_i, gamma).
HAND_WEIGHTS = {
    # Defaults, n = 12: lambda = 0, W_m0 = 0, W_c0 = 0 + 1 - 1 + 2 = 2, W_i = 1/24.
    (1.0, 2.0, 0.0, 12): (0.0, 2.0, 1.0 / 24.0, np.sqrt(12.0)),
    # n = 12: lambda = 0.25 * 13 - 12 = -8.75, n + lambda = 3.25 = 13/4, W_m0 = -35/13,
    # W_c0 = -35/13 + 1 - 0.25 + 2 = 3/52, W_i = 2/13.
    (0.5, 2.0, 1.0, 12): (-35.0 / 13.0, 3.0 / 52.0, 2.0 / 13.0, np.sqrt(13.0) / 2.0),
    # n = 2: lambda = 0.25 * 2 - 2 = -1.5, n + lambda = 0.5, W_m0 = -3,
    # W_c0 = -3 + 0.75 + 2 = -0.25, W_i = 1.
    (0.5, 2.0, 0.0, 2): (-3.0, -0.25, 1.0, np.sqrt(0.5)),
    # n = 3, alpha = 1, beta = 0, kappa = 0.5 (the unscaled transform): lambda = 0.5,
    # W_m0 = W_c0 = W_i = 1/7.
    (1.0, 0.0, 0.5, 3): (1.0 / 7.0, 1.0 / 7.0, 1.0 / 7.0, np.sqrt(3.5)),
}


@pytest.mark.parametrize("params", sorted(HAND_WEIGHTS), ids=str)
def test_weights_equal_the_hand_computed_values(params):
    alpha, beta, kappa, n = params
    W_m0, W_c0, W_i, gamma = HAND_WEIGHTS[params]
    W_m, W_c, found_gamma = UnscentedTransform(alpha=alpha, beta=beta, kappa=kappa).weights(n)
    np.testing.assert_allclose(W_m, [W_m0] + [W_i] * (2 * n), rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(W_c, [W_c0] + [W_i] * (2 * n), rtol=1e-14, atol=1e-15)
    assert found_gamma == pytest.approx(gamma, rel=1e-14)
    if params[:3] == (1.0, 2.0, 0.0):
        assert UnscentedTransform().weights(n)[1][0] == W_c0  # the shipped defaults


def update_by_hand(estimate, z, R, measurement, weights):
    """The unscented measurement update written out from its definition, sigma point by sigma
    point, with the scalar functions and the hand-computed weights (W_m0, W_c0, W_i, gamma):
    chi_i = 0, +-gamma L e_j (P = L L^T), q_i = q_hat reset(chi_i[:6]), z_i = h(q_i),
    z_bar = sum W_m z_i, S = sum W_c (z_i - z_bar)(z_i - z_bar)^T + R,
    P_xz = sum W_c chi_i (z_i - z_bar)^T, K = P_xz S^-1, P+ = P - K S K^T. Returns
    (z_bar, S, dx = K (z - z_bar), P+)."""
    W_m0, W_c0, W_i, gamma = weights
    L = np.linalg.cholesky(estimate.P)
    chi = [np.zeros(12)] + [gamma * c for c in L.T] + [-gamma * c for c in L.T]
    W_m = np.array([W_m0] + [W_i] * 24)
    W_c = np.array([W_c0] + [W_i] * 24)
    Z = []
    for x in chi:
        q = dq_normalize(dq_mul(estimate.q_hat, dq_mekf.reset_dual_quaternion(x[:6])))
        Z.append(
            q if measurement == "pose" else np.concatenate((q[:4], dq_translation_in_parent(q)))
        )
    Z = np.array(Z)
    z_bar = sum(w * z_i for w, z_i in zip(W_m, Z, strict=True))
    S = R + sum(w * np.outer(z_i - z_bar, z_i - z_bar) for w, z_i in zip(W_c, Z, strict=True))
    P_xz = sum(w * np.outer(x, z_i - z_bar) for w, x, z_i in zip(W_c, chi, Z, strict=True))
    K = P_xz @ np.linalg.inv(S)
    return z_bar, S, K @ (z - z_bar), estimate.P - K @ S @ K.T


@pytest.mark.parametrize("measurement", ["pose", "attitude_position"])
@pytest.mark.parametrize("params", [(1.0, 2.0, 0.0, 12), (0.5, 2.0, 1.0, 12)], ids=str)
def test_measurement_update_equals_its_definition_with_w_c(params, measurement):
    # A wide correlated P (sigma 0.075 on vec(dq_r), 0.15 on the rest), where the centre
    # point's predicted measurement is off the weighted mean at second order, so S and P_xz
    # depend on W_c0: with W_m0 in its place S changes by (W_c0 - W_m0) dz_0 dz_0^T, 1e-3 to
    # 4e-3 of S's largest entry here (the tolerance is 1e-10).
    alpha, beta, kappa, _ = params
    ut = UnscentedTransform(alpha=alpha, beta=beta, kappa=kappa)
    rng = np.random.default_rng(8)
    P = correlated_covariance(0.5 * np.array([0.15] * 3 + [0.3] * 9), rng)
    estimate = DqMekfEstimate(Q_HAT, B_HAT, P)
    q_m = dq_normalize(Q_HAT + 0.02 * rng.normal(size=8))
    if measurement == "pose":
        R, z = 1e-4 * np.eye(8), q_m
        new, innovation = dq_ukf.update_pose(estimate, q_m, R, ut)
    else:
        R = 1e-4 * np.eye(7)
        z = np.concatenate((q_m[:4], dq_translation_in_parent(q_m)))
        new, innovation = dq_ukf.update_pose_position(estimate, z[:4], z[4:], R, ut)
    z_bar, S, dx, P_plus = update_by_hand(estimate, z, R, measurement, HAND_WEIGHTS[params])
    np.testing.assert_allclose(innovation.nu, z - z_bar, rtol=0, atol=1e-14)
    np.testing.assert_allclose(innovation.S, S, rtol=1e-10, atol=0)
    np.testing.assert_allclose(new.b_hat, B_HAT + dx[6:], rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        new.q_hat, dq_normalize(dq_mul(Q_HAT, dq_mekf.reset_dual_quaternion(dx[:6]))), atol=1e-12
    )
    np.testing.assert_allclose(new.P, P_plus, rtol=0, atol=1e-10 * np.abs(P).max())


def test_an_indefinite_covariance_is_an_arithmetic_failure():
    with pytest.raises(FloatingPointError, match="not positive definite"):
        dq_ukf.sigma_points(-np.eye(12), 1.0)


def mekf_discrepancy(ut, measurement):
    """The largest relative differences between the DQ-UKF and the DQ-MEKF over 200 steps of
    100 Hz with a measurement every 10 steps, in a nearly linear case: P(0) = 1e-10 I
    (sigma 1e-5), Q with sigma 1e-5 per sqrt(s), R with sigma 1e-3. Returns the differences of
    the estimate (pose and bias, relative to the largest correction), of P and of S (relative
    to their largest entry)."""
    rng = np.random.default_rng(11)
    Q, m = 1e-10 * np.eye(12), 8 if measurement == "pose" else 7
    R = 1e-6 * np.eye(m)
    mekf = ukf = DqMekfEstimate(Q_HAT, B_HAT, 1e-10 * np.eye(12))
    d_x, d_P, d_S, correction = 0.0, 0.0, 0.0, 0.0
    for k in range(200):
        if k % 10 == 0:
            q_m = dq_normalize(mekf.q_hat + 1e-3 * rng.normal(size=8))
            r_m = dq_translation_in_parent(q_m) + 1e-3 * rng.normal(size=3)
            if measurement == "pose":
                new, a = dq_mekf.update_pose(mekf, q_m, R)
                ukf, b = dq_ukf.update_pose(ukf, q_m, R, ut)
            else:
                new, a = dq_mekf.update_pose_position(mekf, q_m[:4], r_m, R)
                ukf, b = dq_ukf.update_pose_position(ukf, q_m[:4], r_m, R, ut)
            correction = max(correction, np.abs(new.q_hat - mekf.q_hat).max())
            mekf = new
            d_S = max(d_S, np.abs(a.S - b.S).max() / np.abs(a.S).max())
        mekf = dq_mekf.propagate(mekf, W_M, 0.01, Q)
        ukf = dq_ukf.propagate(ukf, W_M, 0.01, Q, ut)
        d_x = max(
            d_x,
            np.abs(mekf.q_hat - ukf.q_hat).max() / correction,
            np.abs(mekf.b_hat - ukf.b_hat).max() / correction,
        )
        d_P = max(d_P, np.abs(mekf.P - ukf.P).max() / np.abs(mekf.P).max())
    return d_x, d_P, d_S


# The DQ-UKF and the DQ-MEKF differ by the second-order terms the unscented transform keeps
# and the linearisation drops: relative size of the order of sigma (1e-5 to 3e-5 here), and by
# the RK4 error of the DQ-MEKF's P step, whose noise part the UKF shares. Measured (both
# weight sets, both measurements): estimate <= 9.5e-7 of the largest correction, P <= 6.4e-10,
# S <= 8.7e-13; the bounds are ten times those or more.
MEKF_TOLERANCE = (1e-5, 1e-8, 1e-10)


@pytest.mark.parametrize("measurement", ["pose", "attitude_position"])
@pytest.mark.parametrize("ut", TRANSFORMS, ids=["default", "alpha0.5_kappa1"])
def test_nearly_linear_case_matches_the_dq_mekf(ut, measurement):
    d = mekf_discrepancy(ut, measurement)
    assert np.all(np.array(d) < MEKF_TOLERANCE), d


@pytest.mark.parametrize("mutant", ["wrong pair weights", "wrong centre weight"])
def test_wrong_weights_no_longer_match_the_dq_mekf(mutate, mutant):
    mutate(mutant)
    try:
        d = mekf_discrepancy(TRANSFORMS[1], "pose")
    except FloatingPointError:  # detected too: the mutant's P is no longer positive definite
        return
    assert not np.all(np.array(d) < MEKF_TOLERANCE), d


def time_update_against_monte_carlo(ut, samples=200_000):
    """One 1 s time update with Q = 0 of a correlated P (sigma 0.075 on vec(dq_r), 0.15 on
    the rest), the UKF's against the sample mean and covariance of ``samples`` draws of the
    error, each mapped through reset (Eqs. 135-136) composed with q_hat, propagated exactly
    (Eq. 115) and taken back to the error space about the UKF's mean. Returns the sample mean
    error in standard errors (12) and the largest covariance difference over sigma_i sigma_j."""
    rng = np.random.default_rng(5)
    P = correlated_covariance(0.5 * np.array([0.15] * 3 + [0.3] * 9), rng)
    dt = 1.0
    ukf = dq_ukf.propagate(DqMekfEstimate(Q_HAT, B_HAT, P), W_M, dt, np.zeros((12, 12)), ut)
    x = rng.multivariate_normal(np.zeros(12), P, size=samples)
    q = dq_ukf.dq_left_mul_rows(Q_HAT, dq_ukf.reset_dual_quaternion_rows(x[:, :6]))
    b = B_HAT + x[:, 6:]
    q = dq_ukf.dq_mul_rows(q, dq_ukf.dq_exp_rows(0.5 * dt * (W_M - b)))
    e = np.hstack((dq_ukf.pose_errors(ukf.q_hat, q), b - ukf.b_hat))
    sigma = e.std(axis=0)
    mean_in_standard_errors = e.mean(axis=0) / (sigma / np.sqrt(samples))
    covariance_error = np.abs(np.cov(e.T) - ukf.P) / np.outer(sigma, sigma)
    return mean_in_standard_errors, covariance_error.max()


# The mean: the unscented transform is exact to second order for a Gaussian, so the sample
# mean error is sampling noise (measured |z| <= 1.7 standard errors; bound 4). The covariance:
# the unscented transform misses the variance of products of two error components (it samples
# along the Cholesky axes only), measured 0.010 sigma_i sigma_j (default weights) and 0.015
# (alpha 0.5, kappa 1); bound 0.03. The propagated centre as the mean (no re-averaging) is
# up to 7.8 standard errors off (measured, both weight sets: the centre sigma point is the same).
@pytest.mark.parametrize("ut", TRANSFORMS, ids=["default", "alpha0.5_kappa1"])
def test_time_update_matches_monte_carlo(ut):
    z, covariance_error = time_update_against_monte_carlo(ut)
    assert np.abs(z).max() < 4.0, z
    assert covariance_error < 0.03, covariance_error


@pytest.mark.parametrize("mutant", ["no re-averaging", "wrong pair weights", "wrong centre weight"])
def test_mutants_fail_the_monte_carlo_check(mutate, mutant):
    mutate(mutant)
    z, covariance_error = time_update_against_monte_carlo(TRANSFORMS[0])
    assert np.abs(z).max() >= 4.0 or covariance_error >= 0.03, (z, covariance_error)


def measurement_prediction_against_monte_carlo(ut, samples=200_000):
    """The attitude + position measurement z7 = [q_r, 2 q_d q_r*] (Eq. 137) of the poses
    q_hat reset(dx), dx ~ N(0, P) with the P of the time-update check: the UKF's predicted
    measurement z_bar = z - nu and S - R against the sample mean (in standard errors) and
    covariance (the largest difference over sigma_i sigma_j)."""
    rng = np.random.default_rng(6)
    P = correlated_covariance(0.5 * np.array([0.15] * 3 + [0.3] * 9), rng)
    R = 1e-6 * np.eye(7)
    z = np.concatenate((Q_HAT[:4], dq_translation_in_parent(Q_HAT)))
    _, innovation = dq_ukf.update_pose_position(
        DqMekfEstimate(Q_HAT, B_HAT, P), z[:4], z[4:], R, ut
    )
    x = rng.multivariate_normal(np.zeros(12), P, size=samples)
    q = dq_ukf.dq_left_mul_rows(Q_HAT, dq_ukf.reset_dual_quaternion_rows(x[:, :6]))
    Z = np.hstack((q[:, :4], [dq_translation_in_parent(row) for row in q]))
    sigma = Z.std(axis=0)
    z_bar = z - innovation.nu
    mean_in_standard_errors = (Z.mean(axis=0) - z_bar) / (sigma / np.sqrt(samples))
    # Without the scalar part of q_r, whose variance is of fourth order (|q_r| = 1).
    covariance_error = np.abs(np.cov(Z.T) - (innovation.S - R))[1:, 1:] / np.outer(
        sigma[1:], sigma[1:]
    )
    return mean_in_standard_errors, covariance_error.max()


# As for the time update: the mean exact to second order (measured |z| <= 1.3 standard
# errors; bound 4), the covariance within 0.026 sigma_i sigma_j (default weights; 0.013 with
# alpha 0.5, kappa 1; bound 0.05). The centre sigma point's measurement as z_bar (no average)
# is 71 standard errors off.
@pytest.mark.parametrize("ut", TRANSFORMS, ids=["default", "alpha0.5_kappa1"])
def test_measurement_prediction_matches_monte_carlo(ut):
    z, covariance_error = measurement_prediction_against_monte_carlo(ut)
    assert np.abs(z).max() < 4.0, z
    assert covariance_error < 0.05, covariance_error


def test_system_steps_equal_the_core_functions():
    R7 = np.diag([1e-6] * 4 + [2.5e-6] * 3)
    Q = np.diag([1e-6] * 6 + [1e-4] * 6)
    P_0 = np.diag(1e-3 * np.arange(1.0, 13.0))
    ut = UnscentedTransform(alpha=0.5, kappa=1.0)
    system = DqUkf(Q_HAT, B_HAT, P_0, Q, R7, measurement="attitude_position", alpha=0.5, kappa=1)
    context = system.CreateDefaultContext()
    system.GetInputPort("dual_velocity_measurement").FixValue(context, W_M)
    q_m = dq_normalize(Q_HAT + 1e-3)
    r_m = dq_translation_in_parent(Q_HAT) + 0.01
    system.GetInputPort("pose_measurement").FixValue(context, np.concatenate(([1.0], q_m[:4], r_m)))
    expected = DqMekfEstimate(Q_HAT, B_HAT, P_0)
    for k in range(3):
        update = system.EvalUniquePeriodicDiscreteUpdate(context)
        context.SetDiscreteState(update.get_vector(0).CopyToVector())
        if k == 0:  # the sample is applied once
            expected, innovation = dq_ukf.update_pose_position(expected, q_m[:4], r_m, R7, ut)
        expected = dq_ukf.propagate(expected, W_M, 0.01, Q, ut)
    out = {p.get_name(): p.Eval(context) for p in map(system.get_output_port, range(7))}
    np.testing.assert_allclose(out["pose_estimate"], expected.q_hat, atol=1e-15)
    np.testing.assert_allclose(out["bias_estimate"], expected.b_hat, atol=1e-15)
    np.testing.assert_allclose(out["covariance_diagonal"], np.diag(expected.P), rtol=1e-12)
    np.testing.assert_allclose(out["pose_covariance"], np.ravel(expected.P[:6, :6]), rtol=1e-12)
    np.testing.assert_allclose(out["innovation"], innovation.nu)
    np.testing.assert_allclose(out["innovation_covariance"], np.ravel(innovation.S))
    np.testing.assert_allclose(out["dual_velocity_estimate"], W_M - expected.b_hat)


def test_unscented_parameters_belong_to_the_ukf_only():
    text = open("scenarios/filter_bench_case1_10hz_ukf.yaml").read()
    with pytest.raises(ConfigError, match="takes no alpha"):
        parse_scenario(text.replace("kind: dq_mekf\n", "kind: dq_mekf\n    alpha: 0.5\n", 1))
    with pytest.raises(ConfigError, match="kappa must be greater than -12"):
        parse_scenario(text.replace("kind: dq_ukf\n", "kind: dq_ukf\n    kappa: -12\n", 1))
    with pytest.raises(ConfigError, match="alpha must be positive"):
        parse_scenario(text.replace("kind: dq_ukf\n", "kind: dq_ukf\n    alpha: 0\n", 1))


def test_full_nees_of_correlated_gaussian_errors():
    # By hand: three 2x2 blocks sigma^2 [[1, rho], [rho, 1]], rho = 0.9. Along (1, 1) sigma,
    # e^T P^-1 e = 2 / (1 + rho) per block, along (1, -1) sigma 2 / (1 - rho); diag(P) gives
    # 2 per block either way.
    rho, sigma = 0.9, np.array([0.01, 0.01, 0.3, 0.3, 2.0, 2.0])
    P = np.outer(sigma, sigma) * np.kron(np.eye(3), [[1.0, rho], [rho, 1.0]])
    e = sigma * np.array([[1.0, 1.0, 1.0, 1.0, 1.0, 1.0], [1.0, -1.0, 1.0, 1.0, 1.0, 1.0]])
    covariances = np.tile(P.ravel(), (2, 1))
    np.testing.assert_allclose(
        nees(e, covariances), [6.0 / (1.0 + rho), 4.0 / (1.0 + rho) + 2.0 / (1.0 - rho)]
    )
    np.testing.assert_allclose(diagonal_nees(e, np.tile(np.diag(P), (2, 1))), [6.0, 6.0])
    # Samples of N(0, P) for a strongly correlated P, correlations +-0.9 between all six
    # components (C = s s^T * (0.9 + 0.1 I), s = +-1): the full NEES is chi-square(6), mean 6
    # and variance 12 (standard errors 0.017 and 0.12 over 40000 samples); the diagonal one
    # has mean 6 too, but variance 2 tr(C^2) = 60.6, and differs sample by sample.
    rng = np.random.default_rng(12)
    s = np.array([1.0, -1.0, 1.0, 1.0, -1.0, 1.0])
    P = np.outer(sigma * s, sigma * s) * (np.full((6, 6), 0.9) + 0.1 * np.eye(6))
    x = rng.multivariate_normal(np.zeros(6), P, size=40_000)
    full = nees(x, np.broadcast_to(P.ravel(), (len(x), 36)))
    diagonal = diagonal_nees(x, np.broadcast_to(np.diag(P), x.shape))
    np.testing.assert_allclose(full, np.einsum("ni,ij,nj->n", x, np.linalg.inv(P), x), rtol=1e-9)
    assert full.mean() == pytest.approx(6.0, abs=0.07)
    assert full.var() == pytest.approx(12.0, abs=0.5)
    assert chi2.sf(full, 6).mean() == pytest.approx(0.5, abs=0.01)  # uniform p-values
    assert diagonal.mean() == pytest.approx(6.0, abs=0.2)
    assert diagonal.var() > 3.0 * full.var()
    assert np.median(np.abs(full - diagonal)) > 1.0


def test_short_bench_run_converges_and_is_consistent():
    # The §4.6.1 bench at 10 Hz, 30 s, the UKF alone (the DQ-MEKF's run is in the filter-bench
    # tests). Converged: after 10 s the errors are those of the 120 s run (0.16 deg, 2.1 mm).
    # Consistent: the time mean of the NEES e^T P^-1 e (chi-square, 6 dof) after 10 s lies in
    # the two-sided 99% band of a mean of N_eff independent chi-square(6) samples, N_eff the
    # sample count over the NEES series' integrated autocorrelation time (consistency_bar);
    # and every pose component is inside 3 sigma at least as often as the binomial bar.
    # Measured: mean NEES 5.99 in [5.19, 6.88] (N_eff 112); 99.5-100% inside (bars 95.8-98.5%);
    # 0.16 deg, 2.1 mm; converged at 0.91 s.
    bench = copy.deepcopy(load_scenario("scenarios/filter_bench_case1_10hz_ukf.yaml"))
    bench.filters = [f for f in bench.filters if f.kind == "dq_ukf"]
    bench.settle_time = 10.0
    result = simulate(bench, duration=30.0)
    m = result.metrics
    assert result.status == "completed"
    assert m["dq_ukf_rms_attitude_error_deg"] < 0.3
    assert m["dq_ukf_rms_position_error_mm"] < 4.0
    assert m["dq_ukf_convergence_time_s"] < 5.0
    keep = result.times >= bench.settle_time
    # The NEES from its definition: the logged error state vec(q_hat* q) (checked against the
    # logged estimate and truth) and the logged 6x6 pose block of P, solved sample by sample.
    logs = result.logs
    x = logs["dq_ukf_pose_error_state"]
    pairs = zip(logs["dq_ukf_pose_estimate"], logs["truth_pose"], strict=True)
    np.testing.assert_array_equal(x, [dq_mekf.pose_error(a, b) for a, b in pairs])
    P = logs["dq_ukf_pose_covariance"].reshape(-1, 6, 6)
    direct = np.array([e @ np.linalg.solve(P_k, e) for e, P_k in zip(x, P, strict=True)])
    np.testing.assert_allclose(logs["dq_ukf_nees"], direct, rtol=1e-9)
    assert m["dq_ukf_mean_nees"] == pytest.approx(direct[keep].mean(), rel=1e-9)
    series = direct[keep]
    n_eff = len(series) / integrated_autocorrelation_time(series)
    lower, upper = (chi2.ppf(p, 6 * n_eff) / n_eff for p in (0.005, 0.995))
    assert lower <= series.mean() <= upper, (series.mean(), lower, upper, n_eff)
    x = x[keep]
    sigma = np.sqrt(result.logs["dq_ukf_covariance_diagonal"][keep][:, :6])
    inside, bars, n = consistency(x / sigma)
    assert np.all(inside >= bars), (inside, bars, n)


def random_estimate(rng, make, n, decades, diagonal):
    """An estimate (``make``: a DqMekfEstimate or a DqMekfImuEstimate) at a random pose, with
    random biases and a random n x n covariance of a scale 10^u, u uniform over ``decades``,
    plus a random diagonal up to ``diagonal``."""
    from dqdrake.algebra import quat_exp

    A = rng.normal(size=(n, n))
    P = A @ A.T * 10 ** rng.uniform(*decades) + np.diag(rng.uniform(1e-12, diagonal, n))
    q_hat = dq_from_pose(quat_exp(rng.normal(size=3)), r_I=rng.normal(size=3))
    return make(q_hat, rng.normal(size=n - 6), 0.5 * (P + P.T))


@pytest.mark.parametrize("n", [12, 15])
def test_the_sigma_poses_kernel_is_the_numpy_path_bit_for_bit(n):
    # Random covariances over six decades (points inside and beyond |dx_r| = 1), every
    # output with the signs of its zeros; a covariance that is not positive definite takes
    # the numpy path's error.
    from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate
    from tests.kernel_paths import kernels

    rng = np.random.default_rng(n)
    ut = UnscentedTransform()
    make = DqMekfEstimate if n == 12 else DqMekfImuEstimate
    for _ in range(200):
        estimate = random_estimate(rng, make, n, (-6, 0), 1e-2)
        paths = []
        for enabled in (True, False):
            with kernels(enabled):
                paths.append(dq_ukf.sigma_poses(estimate, ut))
        for compiled, numpy in zip(*paths, strict=True):
            np.testing.assert_array_equal(compiled, numpy)
            np.testing.assert_array_equal(np.signbit(compiled), np.signbit(numpy))
    indefinite = make(estimate.q_hat, np.zeros(n - 6), -np.eye(n))
    with kernels(True), pytest.raises(FloatingPointError, match="not positive definite"):
        dq_ukf.sigma_poses(indefinite, ut)


def test_the_mean_pose_kernel_is_the_numpy_path_bit_for_bit():
    # The sigma poses of random estimates, spread, averaged from the first: the mean, the
    # errors (with their zeros' signs) and the iteration count on both paths.
    from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate
    from tests.kernel_paths import kernels

    rng = np.random.default_rng(5)
    ut = UnscentedTransform()
    W_m, _, _ = ut.weights(15)
    counts = set()
    for _ in range(200):
        estimate = random_estimate(rng, DqMekfImuEstimate, 15, (-8, -1), 1e-3)
        _, q, _ = dq_ukf.sigma_poses(estimate, ut)
        q = q + 1e-4 * rng.normal(size=q.shape)
        paths = []
        for enabled in (True, False):
            with kernels(enabled):
                paths.append(dq_ukf.mean_pose(q, W_m, q[0], ut))
        (q_c, e_c, k_c), (q_n, e_n, k_n) = paths
        np.testing.assert_array_equal(q_c, q_n)
        np.testing.assert_array_equal(e_c, e_n)
        np.testing.assert_array_equal(np.signbit(e_c), np.signbit(e_n))
        assert k_c == k_n
        counts.add(k_n)
    assert len(counts) > 1


@pytest.mark.parametrize("n", [12, 15])
def test_the_update_kernel_is_the_numpy_path_bit_for_bit(n):
    # Random estimates over seven decades of P, measurements in both hemispheres of q_hat and
    # random R: the updated estimate and the innovation (with their zeros' signs) on both
    # paths; a P that is not positive definite takes the numpy path's error.
    from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate
    from tests.kernel_paths import kernels

    rng = np.random.default_rng(20 + n)
    make = DqMekfEstimate if n == 12 else DqMekfImuEstimate
    for k in range(100):
        ut = TRANSFORMS[k % 2]
        estimate = random_estimate(rng, make, n, (-8, -1), 1e-4)
        q_m = dq_normalize(estimate.q_hat + rng.normal(scale=1e-2, size=8))
        R = np.diag(rng.uniform(1e-9, 1e-4, 8))
        paths = []
        for enabled in (True, False):
            with kernels(enabled):
                e, innovation = dq_ukf.update_pose(estimate, q_m if k % 2 else -q_m, R, ut)
                paths.append((e.q_hat, e.b_hat, e.P, innovation.nu, innovation.S))
        for compiled, numpy in zip(*paths, strict=True):
            np.testing.assert_array_equal(compiled, numpy)
            np.testing.assert_array_equal(np.signbit(compiled), np.signbit(numpy))
    indefinite = make(estimate.q_hat, np.zeros(n - 6), -np.eye(n))
    with kernels(True), pytest.raises(FloatingPointError, match="not positive definite"):
        dq_ukf.update_pose(indefinite, q_m, R)
