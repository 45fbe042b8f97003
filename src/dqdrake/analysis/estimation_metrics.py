"""Estimation errors, RMS tables and consistency fractions from logged signals (§4.6; no Drake).

Consistency is checked as in §4.6: the fraction of samples in which each error-state component
(each innovation component) lies inside its 3-sigma bound from P (from S, Eq. 102).
"""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import (
    dq_translation_in_body,
    dq_translation_in_parent,
    quat_conj,
    quat_mul,
)
from dqdrake.estimation.dq_mekf import pose_error

# Which covariance-diagonal entries are the variances of the six pose error components.
POSE_COVARIANCE_ENTRIES = {
    "dq_mekf": [0, 1, 2, 3, 4, 5],  # vec(dq) (Eq. 123)
    "dq_mekf_imu": [0, 1, 2, 3, 4, 5],  # vec(dq) (Eq. 151)
    "qv_aekf": [0, 1, 2, 3, 4, 5],  # [vec(dq_r), r^B] (Eq. 250)
    "sqv_aekf": [0, 1, 2, 6, 7, 8],  # [vec(dq_r), b_omega | r^B, b_v]
}


def pose_error_state(kind: str, q_hat: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The six pose components of the filter's error state for the true pose q (8) and the
    estimate q_hat (8): vec(q_hat* q) for the DQ-MEKF, [vec(q_hat_r* q_r), r^B - r_hat^B] for
    the additive filters (Appendices A-B)."""
    if kind in ("dq_mekf", "dq_mekf_imu"):
        return pose_error(q_hat, q)
    dq_r = quat_mul(quat_conj(q_hat[:4]), q[:4])
    dq_r = dq_r if dq_r[0] >= 0.0 else -dq_r
    return np.concatenate((dq_r[1:], dq_translation_in_body(q) - dq_translation_in_body(q_hat)))


def estimation_errors(
    q_true: np.ndarray, w_true: np.ndarray, q_hat: np.ndarray, w_hat: np.ndarray
) -> dict[str, np.ndarray]:
    """Per sample (logs of shape (N, 8) and (N, 6)): attitude error angle [rad], position
    error |r^I - r_hat^I| [m], angular and linear velocity error vectors (N, 3)."""
    n = len(q_true)
    attitude, position = np.empty(n), np.empty(n)
    for k in range(n):
        dq = quat_mul(quat_conj(q_hat[k, :4]), q_true[k, :4])
        attitude[k] = 2.0 * np.arctan2(np.linalg.norm(dq[1:]), abs(dq[0]))
        position[k] = np.linalg.norm(
            dq_translation_in_parent(q_true[k]) - dq_translation_in_parent(q_hat[k])
        )
    return {
        "attitude_error_rad": attitude,
        "position_error_m": position,
        "angular_velocity_error": w_hat[:, :3] - w_true[:, :3],
        "linear_velocity_error": w_hat[:, 3:] - w_true[:, 3:],
    }


def rms_table(errors: dict[str, np.ndarray], keep: np.ndarray) -> dict[str, float]:
    """The RMS rows of Tables 6-7 over the samples ``keep`` (a boolean mask)."""

    def rms(x):
        x = x[keep]
        if len(x) == 0:
            return float("nan")
        return float(np.sqrt(np.mean(x**2 if x.ndim == 1 else np.sum(x**2, axis=1))))

    return {
        "rms_attitude_error_deg": np.degrees(rms(errors["attitude_error_rad"])),
        "rms_position_error_mm": 1e3 * rms(errors["position_error_m"]),
        "rms_angular_velocity_error_deg_s": np.degrees(rms(errors["angular_velocity_error"])),
        "rms_linear_velocity_error_mm_s": 1e3 * rms(errors["linear_velocity_error"]),
    }


def inside_3sigma(values: np.ndarray, variances: np.ndarray) -> np.ndarray:
    """Per component, the fraction of rows with |value| <= 3 sqrt(variance)."""
    if len(values) == 0:
        return np.full(values.shape[1], np.nan)
    return np.mean(np.abs(values) <= 3.0 * np.sqrt(np.maximum(variances, 0.0)), axis=0)


def update_rows(innovation: np.ndarray) -> np.ndarray:
    """Indices of the logged rows where a new innovation appears (the filter holds the last
    one between updates; an all-zero row means none yet)."""
    new = np.any(innovation != 0.0, axis=1)
    new[1:] &= np.any(innovation[1:] != innovation[:-1], axis=1)
    return np.flatnonzero(new)


def nis_fractions(innovation: np.ndarray, S_flat: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Per innovation component, the fraction of updates ``rows`` inside 3 sqrt(S_ii)."""
    m = innovation.shape[1]
    S_diag = S_flat[:, :: m + 1][:, :m]
    return inside_3sigma(innovation[rows], S_diag[rows])
