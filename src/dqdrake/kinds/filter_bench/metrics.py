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
from dqdrake.kinds.filter_bench.schema import FilterBench


def bench_metrics(bench: FilterBench, logs: dict, times: np.ndarray) -> dict[str, float]:
    """For each filter: the RMS rows of Tables 6-7 after ``settle_time``, and the smallest
    fraction, over the six pose error components (the innovation components), of samples
    (updates) inside the 3-sigma bounds after ``settle_time`` (§4.6 Figs 21-22); adds each
    filter's ``<name>_pose_error_state`` log."""
    keep = times >= bench.settle_time
    q_true, w_true = logs["truth_pose"], logs["truth_dual_velocity"]
    metrics: dict[str, float] = {}
    for f in bench.filters:
        q_hat = logs[f"{f.name}_pose_estimate"]
        errors = estimation_errors(q_true, w_true, q_hat, logs[f"{f.name}_dual_velocity_estimate"])
        metrics.update({f"{f.name}_{k}": v for k, v in rms_table(errors, keep).items()})
        x = np.array([pose_error_state(f.kind, a, b) for a, b in zip(q_hat, q_true, strict=True)])
        variances = logs[f"{f.name}_covariance_diagonal"][:, POSE_COVARIANCE_ENTRIES[f.kind]]
        nees = inside_3sigma(x[keep], variances[keep])
        rows = update_rows(logs[f"{f.name}_innovation"])
        rows = rows[times[rows] >= bench.settle_time]
        nis = nis_fractions(
            logs[f"{f.name}_innovation"], logs[f"{f.name}_innovation_covariance"], rows
        )
        metrics[f"{f.name}_nees_3sigma_min_fraction"] = float(np.min(nees))
        metrics[f"{f.name}_nis_3sigma_min_fraction"] = float(np.min(nis))
        logs[f"{f.name}_pose_error_state"] = x
        if f.kind == "dq_mekf_imu":
            b = logs[f"{f.name}_bias_estimate"][-1]
            metrics[f"{f.name}_final_gyro_bias_error_deg_s"] = float(
                np.linalg.norm(np.degrees(b[:3]) - bench.imu.gyro_bias_deg_s)
            )
            metrics[f"{f.name}_final_accelerometer_bias_error_mg"] = float(
                1e3 * np.linalg.norm(b[6:9] - bench.imu.accel_bias)
            )
    return metrics
