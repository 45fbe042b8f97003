"""The DQ-UKF against independent references: the covariance its sigma points encode, the
DQ-MEKF where the models are nearly linear (the unscented transform of a linear map is exact),
Monte Carlo sampling of the nonlinear time update, and NEES on a short bench run. Mutants of
the weights and of the mean's re-averaging fail these checks."""

import copy

import numpy as np
import pytest
from consistency_bar import consistency, integrated_autocorrelation_time
from scipy.stats import chi2

import dqdrake.estimation.dq_mekf as dq_mekf
import dqdrake.estimation.dq_ukf as dq_ukf
from dqdrake.algebra import (
    dq_exp,
    dq_from_pose,
    dq_mul,
    dq_normalize,
    dq_translation_in_parent,
)
from dqdrake.estimation import DqMekfEstimate, DqUkf, UnscentedTransform
from dqdrake.scenario import ScenarioError, load_scenario, parse_scenario, simulate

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


TRUE_WEIGHTS = UnscentedTransform.weights


def wrong_pair_weights(self, n=dq_ukf.N_ERROR):
    """Mutant: W_i = 1 / (n + lambda) instead of 1 / (2 (n + lambda))."""
    W_m, W_c, gamma = TRUE_WEIGHTS(self, n)
    W_m[1:] *= 2.0
    W_c[1:] *= 2.0
    return W_m, W_c, gamma


def wrong_centre_weight(self, n=dq_ukf.N_ERROR):
    """Mutant: W_m0 = W_c0 (the beta term in the mean weight too)."""
    W_m, W_c, gamma = TRUE_WEIGHTS(self, n)
    W_m[0] = W_c[0]
    return W_m, W_c, gamma


def no_reaveraging(q, W_m, q_0, ut):
    """Mutant: the propagated mean is the propagated centre sigma point."""
    return q_0, dq_ukf.pose_errors(q_0, q), 0


@pytest.fixture
def mutate(monkeypatch):
    def apply(name):
        if name == "no re-averaging":
            monkeypatch.setattr(dq_ukf, "mean_pose", no_reaveraging)
        else:
            mutant = wrong_pair_weights if name == "wrong pair weights" else wrong_centre_weight
            monkeypatch.setattr(UnscentedTransform, "weights", mutant)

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
# 11-20 standard errors off.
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
    with pytest.raises(ScenarioError, match="takes no alpha"):
        parse_scenario(text.replace("kind: dq_mekf\n", "kind: dq_mekf\n    alpha: 0.5\n", 1))
    with pytest.raises(ScenarioError, match="kappa must be greater than -12"):
        parse_scenario(text.replace("kind: dq_ukf\n", "kind: dq_ukf\n    kappa: -12\n", 1))
    with pytest.raises(ScenarioError, match="alpha must be positive"):
        parse_scenario(text.replace("kind: dq_ukf\n", "kind: dq_ukf\n    alpha: 0\n", 1))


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
    nees = result.logs["dq_ukf_nees"][keep]
    n_eff = len(nees) / integrated_autocorrelation_time(nees)
    lower, upper = (chi2.ppf(p, 6 * n_eff) / n_eff for p in (0.005, 0.995))
    assert lower <= nees.mean() <= upper, (nees.mean(), lower, upper, n_eff)
    assert m["dq_ukf_mean_nees"] == pytest.approx(nees.mean(), rel=1e-12)
    x = result.logs["dq_ukf_pose_error_state"][keep]
    sigma = np.sqrt(result.logs["dq_ukf_covariance_diagonal"][keep][:, :6])
    inside, bars, n = consistency(x / sigma)
    assert np.all(inside >= bars), (inside, bars, n)
