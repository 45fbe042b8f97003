"""Mutants of the scaled unscented transform's weights, shared by the DQ-UKF tests (with and
without the IMU): each replaces ``UnscentedTransform.weights``."""

import dqdrake.estimation.dq_ukf as dq_ukf
from dqdrake.estimation import UnscentedTransform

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


WEIGHT_MUTANTS = {
    "wrong pair weights": wrong_pair_weights,
    "wrong centre weight": wrong_centre_weight,
}


def apply_weight_mutant(monkeypatch, name: str) -> None:
    """Replace ``UnscentedTransform.weights`` by the mutant called ``name``."""
    monkeypatch.setattr(UnscentedTransform, "weights", WEIGHT_MUTANTS[name])
