"""The 3-sigma consistency bar of the filter tests (NEES and NIS, per component).

For a consistent filter each normalised error component z = x / sigma (state error over the
square root of its P entry, or innovation over the square root of its S entry) is N(0, 1), so
it lies inside 3 sigma with probability P_INSIDE = erf(3 / sqrt 2) = 0.9973. Over N samples
the fraction inside is binomial, with the standard error sqrt(P (1 - P) / N_eff); the bar is
its 3-sigma lower limit, P - 3 sqrt(P (1 - P) / N_eff) (the normal approximation).

The samples of a filter's error are correlated in time (the error decays over several filter
steps), so N_eff = N / tau with tau the integrated autocorrelation time of z, estimated from the
series itself with Sokal's automatic window (the first lag M with M >= 5 tau(M)) and at least 1
(white or anticorrelated samples count as N). The exceedances 1{|z| > 3} of a Gaussian series
are less correlated than z itself, so N / tau(z) underestimates their effective count: the bar
errs on the lenient side, and a filter that fails it is inconsistent, not unlucky.

A filter whose sigma is 1.5 times too small has 1.5 z, inside 3 of its sigma only when
|z| < 2: 95.4% of the time, which the former bar of 95% let pass.
"""

import math

import numpy as np

P_INSIDE = math.erf(3.0 / math.sqrt(2.0))


def integrated_autocorrelation_time(z: np.ndarray, window: float = 5.0) -> float:
    """tau = 1 + 2 sum_{k=1..M} rho_k of one series, M the first lag with M >= window * tau;
    at least 1."""
    z = np.asarray(z, float) - np.mean(z)
    n = len(z)
    spectrum = np.fft.rfft(z, 2 * n)
    rho = np.fft.irfft(spectrum * np.conj(spectrum))[:n]
    if rho[0] == 0.0:
        return 1.0
    rho = rho / rho[0]
    tau = 1.0
    for lag in range(1, n):
        tau = 1.0 + 2.0 * float(np.sum(rho[1 : lag + 1]))
        if lag >= window * tau:
            break
    return max(tau, 1.0)


def bar(n_eff: float) -> float:
    """The 3-sigma lower limit of the fraction inside 3 sigma over n_eff independent samples."""
    return P_INSIDE - 3.0 * math.sqrt(P_INSIDE * (1.0 - P_INSIDE) / n_eff)


def consistency(z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per column of the (N, m) normalised errors z: the fraction inside 3 sigma, the bar, and
    the effective sample count."""
    z = np.asarray(z, float)
    n_eff = np.array([len(z) / integrated_autocorrelation_time(c) for c in z.T])
    return np.mean(np.abs(z) <= 3.0, axis=0), np.array([bar(n) for n in n_eff]), n_eff


def passes(z: np.ndarray) -> np.ndarray:
    """Per column: the fraction inside 3 sigma is at or above the bar."""
    inside, bars, _ = consistency(z)
    return inside >= bars
