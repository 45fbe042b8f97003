"""The initial error covariance of either DQ-MEKF from the covariance of its full state."""

from __future__ import annotations

import numpy as np

import dqdrake.estimation.dq_mekf as dq_mekf
import dqdrake.estimation.dq_mekf_imu as dq_mekf_imu

_FILTERS = {
    16: ("the DQ-MEKF: [q (8), b (8)] -> 12 error states", dq_mekf.initial_covariance),
    20: (
        "the DQ-MEKF with IMU: [q (8), b_omega dual (8), b_n (4)] -> 15 error states",
        dq_mekf_imu.initial_covariance,
    ),
}


def initial_covariance(q_hat: np.ndarray, P_tilde) -> np.ndarray:
    """P(t0) of the error state from P~(t0), the covariance of the full state (Eqs. 128-129
    for the DQ-MEKF, 154-155 with the IMU), given as a square matrix or its diagonal: 16
    entries for the DQ-MEKF, 20 for the DQ-MEKF with IMU."""
    P = np.asarray(P_tilde, dtype=float)
    if P.ndim == 1:
        P = np.diag(P)
    n = P.shape[0] if P.ndim == 2 and P.shape[0] == P.shape[1] else None
    if n not in _FILTERS:
        choices = "; ".join(f"{k} for {what}" for k, (what, _) in _FILTERS.items())
        raise ValueError(
            f"P_tilde must be a square matrix or a diagonal of {' or '.join(map(str, _FILTERS))} "
            f"entries ({choices}), got shape {np.shape(P_tilde)}"
        )
    return _FILTERS[n][1](np.asarray(q_hat, dtype=float), P)
