"""The diagram of a filter bench (§4.6): one truth trajectory, its sensors, and several
filters fed identical measurements.

truth ─┬─► pose_sensor ─┬─► filter 1 (pose_estimate, dual_velocity_estimate, P, nu, S) ─► logs
       │                └─► filter 2 ... (dq_ukf filters also log their pose covariance)
       └─► imu ─────────────► (dq_mekf_imu filters)
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem

from dqdrake.algebra import dq_from_pose, dq_translation_in_body
from dqdrake.control.reference import DualVelocityReference
from dqdrake.estimation import DqMekf, DqMekfImu, DqUkf, QvAekf, SqvAekf, initial_covariance
from dqdrake.filter_bench.scenario.schema import FilterBench, FilterConfig
from dqdrake.sensors import RigidBodyImu
from dqdrake.sensors.pose_sensor import PoseSensor
from dqdrake.systems import add_log_monitor, add_logs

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
POSE_SENSOR_STREAM, IMU_STREAM = 0, 1


def make_filter(bench: FilterBench, f: FilterConfig) -> LeafSystem:
    """The LeafSystem of one bench filter, started from the bench's initial estimate."""
    e = bench.initial_estimate
    period = 1.0 / f.rate_hz
    q_hat_0 = dq_from_pose(e.q_BI, r_I=e.r_BI_I)
    b_omega = np.radians(e.b_omega_deg_s)
    Q, R = np.diag(f.Q), np.diag(f.R)
    if f.kind == "dq_mekf":
        P_0 = initial_covariance(q_hat_0, np.diag(f.P_tilde_0))
        b_0 = np.concatenate((b_omega, e.b_v))
        return DqMekf(q_hat_0, b_0, P_0, Q, R, period, measurement=f.measurement)
    if f.kind == "dq_ukf":
        P_0 = initial_covariance(q_hat_0, np.diag(f.P_tilde_0))
        b_0 = np.concatenate((b_omega, e.b_v))
        given = {p: getattr(f, p) for p in ("alpha", "beta", "kappa") if getattr(f, p) is not None}
        return DqUkf(q_hat_0, b_0, P_0, Q, R, period, measurement=f.measurement, **given)
    if f.kind == "dq_mekf_imu":
        P_0 = initial_covariance(q_hat_0, np.diag(f.P_tilde_0))
        b_0 = np.concatenate((b_omega, e.b_v, e.b_n))
        return DqMekfImu(q_hat_0, b_0, P_0, Q, R, bench.imu.model(), period)
    system = QvAekf if f.kind == "qv_aekf" else SqvAekf
    r_0_B = dq_translation_in_body(q_hat_0)
    return system(e.q_BI, r_0_B, np.concatenate((b_omega, e.b_v)), np.diag(f.P_0), Q, R, period)


def make_imu(bench: FilterBench, seed: int) -> RigidBodyImu:
    """The bench's rate gyro and accelerometer (its own noise stream)."""
    c = bench.imu
    return RigidBodyImu(
        c.model(),
        c.rate_hz,
        np.radians(c.gyro_sigma_deg_s),
        np.radians(c.gyro_bias_deg_s),
        c.accel_sigma,
        c.accel_bias,
        seed,
        stream=IMU_STREAM,
    )


def build_bench_diagram(bench: FilterBench) -> Diagram:
    """The bench Diagram, with ``log_truth_*`` and ``log_<filter>_*`` loggers and a run
    monitor (a non-finite logged signal, e.g. a diverged filter, ends the run). ``bench`` is
    checked (:func:`~dqdrake.filter_bench.scenario.schema.validate_bench`, which loading
    runs)."""
    builder = DiagramBuilder()
    truth = builder.AddNamedSystem("truth", DualVelocityReference.from_config(bench.truth))
    sensor = builder.AddNamedSystem(
        "pose_sensor", PoseSensor.from_config(bench.pose_sensor, bench.seed, POSE_SENSOR_STREAM)
    )
    builder.Connect(truth.GetOutputPort("pose"), sensor.get_input_port())
    imu = None
    if bench.imu is not None:
        imu = builder.AddNamedSystem("imu", make_imu(bench, bench.seed))
        for port in ("pose", "dual_velocity", "dual_acceleration"):
            builder.Connect(truth.GetOutputPort(port), imu.GetInputPort(port))
    signals = {f"truth_{p}": truth.GetOutputPort(p) for p in ("pose", "dual_velocity")}
    for f in bench.filters:
        system = builder.AddNamedSystem(f.name, make_filter(bench, f))
        builder.Connect(
            sensor.GetOutputPort(MEASUREMENT_PORTS[f.measurement]),
            system.GetInputPort("pose_measurement"),
        )
        if f.kind == "dq_mekf_imu":
            for port in ("gyro_measurement", "specific_force_measurement"):
                builder.Connect(imu.GetOutputPort(port), system.GetInputPort(port))
        signals |= {f"{f.name}_{port}": system.GetOutputPort(port) for port in FILTER_LOGS}
        if f.kind == "dq_ukf":  # its full pose covariance, for the NEES
            signals[f"{f.name}_pose_covariance"] = system.GetOutputPort("pose_covariance")
    logged = add_logs(builder, signals, bench.simulation.log_period)
    add_log_monitor(builder, logged, bench.simulation.log_period)
    diagram = builder.Build()
    diagram.set_name(bench.name)
    return diagram
