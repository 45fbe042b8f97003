"""The measurement-only filter test bench (§4.6): one truth trajectory, its sensors, and several
filters fed identical measurements.

truth ─┬─► pose_sensor ─┬─► filter 1 (pose_estimate, dual_velocity_estimate, P, nu, S) ─► logs
       │                └─► filter 2 ...
       └─► imu ─────────────► (dq_mekf_imu filters)
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from dqdrake.algebra import dq_from_pose, dq_translation_in_body
from dqdrake.analysis.estimation_metrics import (
    POSE_COVARIANCE_ENTRIES,
    estimation_errors,
    inside_3sigma,
    nis_fractions,
    pose_error_state,
    rms_table,
    update_rows,
)
from dqdrake.control import DualVelocityReference
from dqdrake.estimation import DqMekf, DqMekfImu, QvAekf, SqvAekf, dq_mekf, dq_mekf_imu
from dqdrake.estimation.dq_mekf_imu import ImuModel
from dqdrake.scenario.schema import FilterBench, FilterConfig, validate_bench
from dqdrake.sensors import PoseSensor, RigidBodyImu

FILTER_LOGS = (
    "pose_estimate",
    "bias_estimate",
    "dual_velocity_estimate",
    "covariance_diagonal",
    "innovation",
    "innovation_covariance",
)
MEASUREMENT_PORTS = {
    "pose": "pose_measurement",
    "attitude_position": "attitude_position_measurement",
}


def imu_model(bench: FilterBench) -> ImuModel:
    return ImuModel(c=bench.imu.c, r_AB_B=bench.imu.r_AB_B, g_I=bench.imu.g_I)


def make_filter(bench: FilterBench, f: FilterConfig):
    """The LeafSystem of one bench filter, started from the bench's initial estimate."""
    e = bench.initial_estimate
    period = 1.0 / f.rate_hz
    q_hat_0 = dq_from_pose(e.q_BI, r_I=e.r_BI_I)
    b_omega = np.radians(e.b_omega_deg_s)
    Q, R = np.diag(f.Q), np.diag(f.R)
    if f.kind == "dq_mekf":
        P_0 = dq_mekf.initial_covariance(q_hat_0, np.diag(f.P_tilde_0))
        b_0 = np.concatenate((b_omega, e.b_v))
        return DqMekf(q_hat_0, b_0, P_0, Q, R, period, measurement=f.measurement)
    if f.kind == "dq_mekf_imu":
        P_0 = dq_mekf_imu.initial_covariance(q_hat_0, np.diag(f.P_tilde_0))
        b_0 = np.concatenate((b_omega, e.b_v, e.b_n))
        return DqMekfImu(q_hat_0, b_0, P_0, Q, R, imu_model(bench), period)
    system = QvAekf if f.kind == "qv_aekf" else SqvAekf
    r_0_B = dq_translation_in_body(q_hat_0)
    return system(e.q_BI, r_0_B, np.concatenate((b_omega, e.b_v)), np.diag(f.P_0), Q, R, period)


def build_bench_diagram(bench: FilterBench) -> Diagram:
    """The bench Diagram, with ``log_truth_*`` and ``log_<filter>_*`` loggers."""
    from dqdrake.scenario.builders import make_reference_profile

    validate_bench(bench)
    builder = DiagramBuilder()
    t = bench.truth
    truth = builder.AddNamedSystem(
        "truth",
        DualVelocityReference(make_reference_profile(t), dq_from_pose(t.q_DI_0, r_I=t.r_DI_I_0)),
    )
    p = bench.pose_sensor
    sensor = builder.AddNamedSystem(
        "pose_sensor", PoseSensor(p.rate_hz, p.sigma_q, p.sigma_r, bench.seed, stream=0)
    )
    builder.Connect(truth.GetOutputPort("pose"), sensor.get_input_port())
    imu = None
    if bench.imu is not None:
        c = bench.imu
        imu = builder.AddNamedSystem(
            "imu",
            RigidBodyImu(
                imu_model(bench),
                c.rate_hz,
                np.radians(c.gyro_sigma_deg_s),
                np.radians(c.gyro_bias_deg_s),
                c.accel_sigma,
                c.accel_bias,
                bench.seed,
                stream=1,
            ),
        )
        for port in ("pose", "dual_velocity", "dual_acceleration"):
            builder.Connect(truth.GetOutputPort(port), imu.GetInputPort(port))
    period = bench.simulation.log_period
    for port in ("pose", "dual_velocity"):
        LogVectorOutput(truth.GetOutputPort(port), builder, period).set_name(f"log_truth_{port}")
    for f in bench.filters:
        system = builder.AddNamedSystem(f.name, make_filter(bench, f))
        builder.Connect(
            sensor.GetOutputPort(MEASUREMENT_PORTS[f.measurement]),
            system.GetInputPort("pose_measurement"),
        )
        if f.kind == "dq_mekf_imu":
            for port in ("gyro_measurement", "specific_force_measurement"):
                builder.Connect(imu.GetOutputPort(port), system.GetInputPort(port))
        for port in FILTER_LOGS:
            logger = LogVectorOutput(system.GetOutputPort(port), builder, period)
            logger.set_name(f"log_{f.name}_{port}")
    diagram = builder.Build()
    diagram.set_name(bench.name)
    return diagram


def bench_metrics(bench: FilterBench, logs: dict, times: np.ndarray) -> dict[str, float]:
    """For each filter: the RMS rows of Tables 6-7 after ``settle_time``, and the smallest
    fraction, over the six pose error components (the innovation components), of samples
    (updates) inside the 3-sigma bounds after ``settle_time`` (§4.6 Figs 21-22)."""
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
