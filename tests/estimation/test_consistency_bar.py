"""The consistency bar of the filter tests on series with known statistics: Gaussian AR(1)
errors, whose integrated autocorrelation time is (1 + rho) / (1 - rho)."""

import math

import numpy as np
import pytest
from consistency_bar import P_INSIDE, bar, integrated_autocorrelation_time, passes


def ar1(rho, n, columns, seed):
    """(n, columns) unit-variance AR(1) series z_k = rho z_k-1 + sqrt(1 - rho^2) e_k."""
    rng = np.random.default_rng(seed)
    z = np.empty((n, columns))
    z[0] = rng.normal(size=columns)
    e = rng.normal(size=(n, columns)) * math.sqrt(1.0 - rho**2)
    for k in range(1, n):
        z[k] = rho * z[k - 1] + e[k]
    return z


def test_bar_is_the_binomial_lower_limit():
    assert P_INSIDE == pytest.approx(0.99730020, abs=1e-8)
    # 1000 independent samples: 0.9973 - 3 sqrt(0.9973 x 0.0027 / 1000) = 0.99238
    assert bar(1000.0) == pytest.approx(0.99238, abs=1e-5)
    assert bar(100.0) < bar(1000.0) < P_INSIDE


@pytest.mark.parametrize("rho", [0.0, 0.9])
def test_autocorrelation_time_of_ar1_series(rho):
    z = ar1(rho, 4000, 50, seed=1)
    taus = np.array([integrated_autocorrelation_time(c) for c in z.T])
    # The estimator's spread over 4000 samples: about 4% (white) and 30% (rho 0.9) per series.
    assert np.mean(taus) == pytest.approx((1.0 + rho) / (1.0 - rho), rel=0.1)


@pytest.mark.parametrize("rho", [0.0, 0.9])
def test_consistent_series_pass_and_sigma_1p5_too_small_fails(rho):
    # The bar's false-alarm rate is a few per thousand per component (white: the binomial's
    # upper tail of misses is heavier than the normal one); 1.5 z (sigma 1.5x too small, 95.4%
    # inside) fails with 4000 samples even at rho 0.9 (N_eff about 210).
    z = ar1(rho, 4000, 100, seed=2)
    assert np.mean(passes(z)) >= 0.98
    assert not np.any(passes(1.5 * z))
    # The former bar of 95% let most of the overconfident series through.
    assert np.mean(np.mean(np.abs(1.5 * z) <= 3.0, axis=0) >= 0.95) > 0.5
