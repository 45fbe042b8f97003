"""Metrics of a filter bench: per filter, the RMS rows of Tables 6-7 and the consistency
fractions of §4.6 after the settle time, and the final IMU bias errors."""

from __future__ import annotations

import numpy as np

from dqdrake.analysis.estimation_metrics import (
    POSE_COVARIANCE_ENTRIES,
    estimation_errors,
    inside_3sigma,
    nis_fractions,
    pose_error_state,
    rms_table,
    update_rows,
)
from dqdrake.filter_bench.scenario.schema import FilterBench

# The filter kind whose error state a kind estimates (the DQ-UKF's is the DQ-MEKF's, Eq. 123).
ERROR_STATE_OF = {"dq_ukf": "dq_mekf"}


def error_state_kind(kind: str) -> str:
    """The kind whose pose error state (and covariance entries) ``kind`` shares."""
    return ERROR_STATE_OF.get(kind, kind)


def nees(x: np.ndarray, pose_covariance: np.ndarray) -> np.ndarray:
    """e^T P^-1 e per sample of the pose error states x (N, 6) and the row-major pose blocks of
    P (N, 36): chi-square with 6 degrees of freedom for a consistent filter."""
    P = pose_covariance.reshape(-1, 6, 6)
    return np.einsum("ni,ni->n", x, np.linalg.solve(P, x[..., None])[..., 0])


def diagonal_nees(x: np.ndarray, variances: np.ndarray) -> np.ndarray:
    """sum_i e_i^2 / P_ii per sample: the NEES without the pose block's off-diagonal terms
    (for filters that output only diag(P)); its mean is 6 for a consistent filter whatever the
    correlations, but it is not chi-square distributed."""
    return np.sum(x**2 / variances, axis=1)


def convergence_time(times, attitude_deg, position_mm, attitude_max, position_max) -> float:
    """The first time after which both errors stay below their limits to the end (NaN if
    the last sample is above either)."""
    above = (attitude_deg >= attitude_max) | (position_mm >= position_max)
    if above[-1]:
        return float("nan")
    last = np.flatnonzero(above)
    return float(times[0] if last.size == 0 else times[last[-1] + 1])


def bench_metrics(bench: FilterBench, logs: dict, times: np.ndarray) -> dict[str, float]:
    """For each filter: the RMS rows of Tables 6-7 after ``settle_time``, and the smallest
    fraction, over the six pose error components (the innovation components), of samples
    (updates) inside the 3-sigma bounds after ``settle_time`` (§4.6 Figs 21-22), the mean
    NEES after ``settle_time`` (from diag(P); and from the full pose block for the filters
    that log it), and with ``convergence`` the convergence time; adds each filter's
    ``<name>_pose_error_state`` and ``<name>_nees`` logs (the full NEES where the pose block is
    logged, else the diagonal one)."""
    keep = times >= bench.settle_time
    q_true, w_true = logs["truth_pose"], logs["truth_dual_velocity"]
    metrics: dict[str, float] = {}
    for f in bench.filters:
        q_hat = logs[f"{f.name}_pose_estimate"]
        errors = estimation_errors(q_true, w_true, q_hat, logs[f"{f.name}_dual_velocity_estimate"])
        metrics.update({f"{f.name}_{k}": v for k, v in rms_table(errors, keep).items()})
        kind = error_state_kind(f.kind)
        x = np.array([pose_error_state(kind, a, b) for a, b in zip(q_hat, q_true, strict=True)])
        variances = logs[f"{f.name}_covariance_diagonal"][:, POSE_COVARIANCE_ENTRIES[kind]]
        inside = inside_3sigma(x[keep], variances[keep])
        rows = update_rows(logs[f"{f.name}_innovation"])
        rows = rows[times[rows] >= bench.settle_time]
        nis = nis_fractions(
            logs[f"{f.name}_innovation"], logs[f"{f.name}_innovation_covariance"], rows
        )
        metrics[f"{f.name}_nees_3sigma_min_fraction"] = float(np.min(inside))
        metrics[f"{f.name}_nis_3sigma_min_fraction"] = float(np.min(nis))
        logs[f"{f.name}_pose_error_state"] = x
        series = diagonal_nees(x, variances)
        metrics[f"{f.name}_mean_diagonal_nees"] = _mean(series[keep])
        if f"{f.name}_pose_covariance" in logs:
            series = nees(x, logs[f"{f.name}_pose_covariance"])
            metrics[f"{f.name}_mean_nees"] = _mean(series[keep])
        logs[f"{f.name}_nees"] = series
        if bench.convergence is not None:
            metrics[f"{f.name}_convergence_time_s"] = convergence_time(
                times,
                np.degrees(errors["attitude_error_rad"]),
                1e3 * errors["position_error_m"],
                bench.convergence.attitude_deg,
                bench.convergence.position_mm,
            )
        if f.kind == "dq_mekf_imu":
            b = logs[f"{f.name}_bias_estimate"][-1]
            metrics[f"{f.name}_final_gyro_bias_error_deg_s"] = float(
                np.linalg.norm(np.degrees(b[:3]) - bench.imu.gyro_bias_deg_s)
            )
            metrics[f"{f.name}_final_accelerometer_bias_error_mg"] = float(
                1e3 * np.linalg.norm(b[6:9] - bench.imu.accel_bias)
            )
    return metrics


def _mean(values: np.ndarray) -> float:
    return float(np.mean(values)) if values.size else float("nan")
