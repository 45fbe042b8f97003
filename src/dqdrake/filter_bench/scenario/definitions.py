"""The metrics and logged signals of ``kind: filter_bench`` (computed in
:mod:`dqdrake.filter_bench.scenario.metrics`, logged by
:mod:`dqdrake.filter_bench.scenario.build`).

B is the body frame, I the inertial frame. Every filter's logs and metrics are prefixed with
its name.
"""

from __future__ import annotations

from dqdrake.analysis.definitions import (
    FINAL,
    Definitions,
    MetricDefinition,
    Placeholder,
    SignalDefinition,
)

SETTLED = "the samples at t >= settle_time"
UPDATES = "the filter's measurement updates at t >= settle_time (rows of a new innovation)"
IMU = "a dq_mekf_imu filter"
POSE_UNIT = "1 [0:4], m [4:8]"
DUAL_VELOCITY_UNIT = "rad/s [0:3], m/s [3:6]"
ERROR_STATE = (
    "the six pose components of the filter's error state: vec(q_hat* q) (DQ-MEKF, DQ-UKF, "
    "DQ-MEKF with the IMU), [vec(q_hat_r* q_r), r^B - r_hat^B] (QV-AEKF, SQV-AEKF)"
)

PLACEHOLDERS = (Placeholder("filter", r"[A-Za-z0-9_]+", "the filter's name"),)

METRICS = (
    MetricDefinition(
        "{filter}_rms_attitude_error_deg",
        "sqrt(mean alpha^2), alpha the rotation angle of q_hat_r* q_r (Tables 6-7)",
        "B relative to its estimate", SETTLED, "deg",
    ),
    MetricDefinition(
        "{filter}_rms_position_error_mm", "sqrt(mean |r^I - r_hat^I|^2) (Tables 6-7)", "I",
        SETTLED, "mm",
    ),
    MetricDefinition(
        "{filter}_rms_angular_velocity_error_deg_s",
        "sqrt(mean |omega_hat - omega|^2) of the dual velocities (Tables 6-7)", "B", SETTLED,
        "deg/s",
    ),
    MetricDefinition(
        "{filter}_rms_linear_velocity_error_mm_s",
        "sqrt(mean |v_hat - v|^2) of the dual velocities (Tables 6-7)", "B", SETTLED, "mm/s",
    ),
    MetricDefinition(
        "{filter}_nees_3sigma_min_fraction",
        "min over the six pose error components of the fraction of samples with |e_i| <= "
        "3 sqrt(P_ii) (§4.6)", "B", SETTLED, "1",
    ),
    MetricDefinition(
        "{filter}_nis_3sigma_min_fraction",
        "min over the innovation components of the fraction of updates with |nu_i| <= "
        "3 sqrt(S_ii) (Eq. 102)", "the measurement's", UPDATES, "1",
    ),
    MetricDefinition(
        "{filter}_mean_diagonal_nees",
        "mean of sum_i e_i^2 / P_ii over the six pose error components (6 if consistent)",
        "B", SETTLED, "1",
    ),
    MetricDefinition(
        "{filter}_mean_nees",
        "mean of e^T P^-1 e with the full 6 x 6 pose block of P (chi-square with 6 degrees of "
        "freedom if consistent)", "B", SETTLED, "1",
        "filters that log their pose covariance (dq_ukf)",
    ),
    MetricDefinition(
        "{filter}_convergence_time_s",
        "the first time after which the attitude error (deg) and the position error (mm) both "
        "stay below convergence.attitude_deg and convergence.position_mm to the end (NaN, "
        "reported null, if the last sample is above either)", "B, I", "every logged sample",
        "s", "a convergence section",
    ),
    MetricDefinition(
        "{filter}_final_gyro_bias_error_deg_s", "|b_hat_omega - imu.gyro_bias_deg_s|", "B",
        FINAL, "deg/s", IMU,
    ),
    MetricDefinition(
        "{filter}_final_accelerometer_bias_error_mg", "10^3 |b_hat_n - imu.accel_bias|",
        "B", FINAL, "10^-3 c (c the accelerometer's scaling constant)", IMU,
    ),
)  # fmt: skip

SIGNALS = (
    SignalDefinition("truth_pose", "the true pose q_BI", POSE_UNIT, "B relative to I"),
    SignalDefinition("truth_dual_velocity", "the true w^B_B/I", DUAL_VELOCITY_UNIT, "B"),
    SignalDefinition(
        "{filter}_pose_estimate", "the estimate of q_BI", POSE_UNIT, "B relative to I",
    ),
    SignalDefinition(
        "{filter}_dual_velocity_estimate", "the estimate of w^B_B/I", DUAL_VELOCITY_UNIT, "B",
    ),
    SignalDefinition(
        "{filter}_bias_estimate", "[b_omega, b_v] (dq_mekf_imu: [b_omega, b_v, b_n])",
        "rad/s [0:3], m/s [3:6], c [6:9]", "B",
    ),
    SignalDefinition(
        "{filter}_covariance_diagonal",
        "diag(P) of the error state (DQ-MEKF, DQ-UKF: [vec(dq) (6), b_omega, b_v], Eq. 123; "
        "with the IMU also b_n, Eq. 151; QV-AEKF, SQV-AEKF: Eq. 250 in the filter's order)",
        "squares of the error state's units: 1 (vec(dq_r)), m^2 (vec(dq_d), r^B), (rad/s)^2 "
        "(b_omega), (m/s)^2 (b_v), c^2 (b_n)", "B",
    ),
    SignalDefinition(
        "{filter}_innovation", "the last update's innovation nu: pose [q_r, q_d] (8) or "
        "attitude_position [q, r^I] (7)", "1 [0:4], m [4:]", "the measurement's",
    ),
    SignalDefinition(
        "{filter}_innovation_covariance", "S of the last update (row-major)",
        "products of the innovation's units: 1, m, m^2", "the measurement's",
    ),
    SignalDefinition(
        "{filter}_pose_covariance", "the pose block of P (6 x 6, row-major)",
        "1 (rotation-rotation), m (rotation-translation), m^2 (translation-translation)", "B",
        "dq_ukf filters",
    ),
    SignalDefinition(
        "{filter}_pose_error_state", ERROR_STATE, "1 [0:3], m [3:6]", "B",
    ),
    SignalDefinition(
        "{filter}_nees", "the NEES per sample: e^T P^-1 e with the pose block where it is "
        "logged, else sum_i e_i^2 / P_ii", "1", "B",
    ),
)  # fmt: skip


def filter_names(bench) -> dict[str, tuple[str, ...]]:
    """The ``{filter}`` values of ``bench``: its filters' names."""
    return {"filter": tuple(f.name for f in bench.filters)}


DEFINITIONS = Definitions(PLACEHOLDERS, METRICS, SIGNALS, filter_names)
