"""The schema of a measurement-only filter bench (``kind: filter_bench``, §4.6): a truth
trajectory, its sensors and several filters fed identical measurements.

The ``truth`` section is the configuration of the sinusoidal reference
(:class:`~dqdrake.control.reference.SinusoidalReference`), ``pose_sensor`` that of the pose
sensor (:class:`~dqdrake.sensors.pose_sensor.PoseSensorConfig`).
"""

import dataclasses as dc
from typing import Optional

import numpy as np

from dqdrake.config import (
    ConfigError,
    covariance_diagonal,
    identifier,
    one_of,
    positive,
    unit_quaternion,
    vector,
)
from dqdrake.control.reference import SinusoidalReference
from dqdrake.estimation.dq_ukf import check_transform_parameters
from dqdrake.scenario.header import ScenarioHeader
from dqdrake.scenario.simulation_config import Simulation
from dqdrake.sensors.imu_model import ImuModel
from dqdrake.sensors.pose_sensor import PoseSensorConfig


@dc.dataclass
class RigidBodyImuConfig:
    """The bench's rate gyro and accelerometer (§4.6 Table 3; a
    :class:`~dqdrake.sensors.RigidBodyImu`): constant biases, white noise per sample.
    c [m/s^2], r_AB_B [m], g_I [m/s^2] (gravitational acceleration in I), the accelerometer's
    bias and noise in units of c."""

    rate_hz: float = 100.0
    c: float = 9.8
    r_AB_B: np.ndarray = dc.field(default_factory=lambda: np.array([0.113, -0.016, -0.089]))
    g_I: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 9.81]))
    gyro_sigma_deg_s: float = 0.027
    gyro_bias_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    accel_sigma: float = 1.5e-3
    accel_bias: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))

    def model(self) -> ImuModel:
        """The accelerometer model the IMU and the filters share (§4.5)."""
        return ImuModel(c=self.c, r_AB_B=self.r_AB_B, g_I=self.g_I)

    def check(self, path: str = "imu") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; makes the
        vectors numpy arrays."""
        positive(self.rate_hz, f"{path}.rate_hz")
        positive(self.c, f"{path}.c")
        positive(self.gyro_sigma_deg_s, f"{path}.gyro_sigma_deg_s", allow_zero=True)
        positive(self.accel_sigma, f"{path}.accel_sigma", allow_zero=True)
        for field in ("r_AB_B", "g_I", "gyro_bias_deg_s", "accel_bias"):
            setattr(self, field, vector(getattr(self, field), 3, f"{path}.{field}"))


@dc.dataclass
class InitialEstimate:
    """The filters' common initial estimate (Tables 4 and 8): q_BI, r^I_B/I [m], the gyro bias
    [deg/s], b_v [m/s] and the accelerometer bias (used by ``dq_mekf_imu`` only)."""

    q_BI: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_BI_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_omega_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_v: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_n: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))

    def check(self, path: str = "initial_estimate") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; makes the
        arrays numpy and q_BI unit."""
        self.q_BI = unit_quaternion(self.q_BI, f"{path}.q_BI")
        for field in ("r_BI_I", "b_omega_deg_s", "b_v", "b_n"):
            setattr(self, field, vector(getattr(self, field), 3, f"{path}.{field}"))


@dc.dataclass
class FilterConfig:
    """One filter of the bench. ``kind``: dq_mekf (§4.3-4.4, velocity-free), dq_mekf_imu
    (§4.5), dq_ukf (the unscented filter on the DQ-MEKF's error state, velocity-free),
    qv_aekf (Appendix A) or sqv_aekf (Appendix B, both velocity-free). ``measurement``:
    attitude_position (Eq. 137, R 7x7) or pose (Eq. 130, R 8x8; the dq_mekf kinds and
    dq_ukf only).

    Covariances are given by their diagonals: ``P_tilde_0`` of [q, b] (16, Eq. 128; 20 for
    dq_mekf_imu, Eq. 154) for the DQ-MEKF kinds and dq_ukf, ``P_0`` of the error state (12)
    for the others; ``Q`` (12, Eq. 127; 15, Eq. 153) and ``R``. ``name`` prefixes its
    metrics. ``alpha``, ``beta``, ``kappa``: the unscented transform's parameters (dq_ukf
    only; unset: 1, 2, 0, see :mod:`dqdrake.estimation.dq_ukf`).
    """

    name: str = ""
    kind: str = "dq_mekf"
    measurement: str = "attitude_position"
    P_tilde_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    P_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    rate_hz: float = 100.0
    alpha: Optional[float] = None  # noqa: UP045
    beta: Optional[float] = None  # noqa: UP045
    kappa: Optional[float] = None  # noqa: UP045

    def check(self, path: str = "filter") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid for the
        filter's kind (its covariance diagonals of their sizes, the unscented transform's
        parameters for a dq_ukf only); makes the diagonals numpy arrays."""
        identifier(self.name, f"{path}.name")
        one_of(self.kind, FILTER_KINDS, f"{path}.kind")
        p_field, p_size, q_size, measurements = FILTER_KINDS[self.kind]
        if self.measurement not in measurements:
            raise ConfigError(
                f"{path}.measurement must be one of {', '.join(measurements)} for a "
                f"{self.kind}, got {self.measurement!r}"
            )
        other = "P_0" if p_field == "P_tilde_0" else "P_tilde_0"
        if np.size(getattr(self, other)):
            raise ConfigError(f"{path}: a {self.kind} takes {p_field}, not {other}")
        P = covariance_diagonal(getattr(self, p_field), p_size, f"{path}.{p_field}")
        setattr(self, p_field, P)
        self.Q = covariance_diagonal(self.Q, q_size, f"{path}.Q")
        self.R = covariance_diagonal(self.R, MEASUREMENT_SIZES[self.measurement], f"{path}.R")
        positive(self.rate_hz, f"{path}.rate_hz")
        self._check_unscented(path)

    def _check_unscented(self, path: str) -> None:
        """alpha, beta, kappa: given for a dq_ukf only; alpha > 0, n + kappa > 0 (n = 12)."""
        given = [p for p in ("alpha", "beta", "kappa") if getattr(self, p) is not None]
        if self.kind != "dq_ukf":
            if given:
                raise ConfigError(
                    f"{path}: a {self.kind} takes no {', '.join(given)} (dq_ukf only)"
                )
            return
        check_transform_parameters(self.alpha, self.kappa, path)


@dc.dataclass
class Convergence:
    """When a filter has converged: from the first time after which its attitude error stays
    below ``attitude_deg`` and its position error below ``position_mm`` to the end of the
    run (the ``<filter>_convergence_time_s`` metric; NaN if it never does)."""

    attitude_deg: float = 1.0
    position_mm: float = 10.0

    def check(self, path: str = "convergence") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless both thresholds are positive."""
        positive(self.attitude_deg, f"{path}.attitude_deg")
        positive(self.position_mm, f"{path}.position_mm")


@dc.dataclass
class FilterBench(ScenarioHeader):
    """A measurement-only scenario (``kind: filter_bench``): a truth trajectory (a body whose
    dual velocity w^B_B/I(t) is the sinusoidal profile, from q_DI_0, r_DI_I_0), its simulated
    sensors, and several filters fed identical measurements; errors are reported side by side
    after ``settle_time`` [s] (§4.6), and, with ``convergence``, when each has converged."""

    kind: str = "filter_bench"
    truth: SinusoidalReference = dc.field(default_factory=SinusoidalReference)
    pose_sensor: PoseSensorConfig = dc.field(default_factory=PoseSensorConfig)
    imu: Optional[RigidBodyImuConfig] = None  # noqa: UP045
    initial_estimate: InitialEstimate = dc.field(default_factory=InitialEstimate)
    filters: list[FilterConfig] = dc.field(default_factory=list)
    settle_time: float = 20.0
    convergence: Optional[Convergence] = None  # noqa: UP045
    simulation: Simulation = dc.field(default_factory=Simulation)


REQUIRED_KEYS = ("kind", "name", "truth", "pose_sensor", "filters", "simulation")
FILTER_KINDS = {  # kind: (P_tilde_0 or P_0, its size, Q size, measurements)
    "dq_mekf": ("P_tilde_0", 16, 12, ("attitude_position", "pose")),
    "dq_mekf_imu": ("P_tilde_0", 20, 15, ("pose",)),
    "dq_ukf": ("P_tilde_0", 16, 12, ("attitude_position", "pose")),
    "qv_aekf": ("P_0", 12, 12, ("attitude_position",)),
    "sqv_aekf": ("P_0", 12, 12, ("attitude_position",)),
}
MEASUREMENT_SIZES = {"attitude_position": 7, "pose": 8}


def validate_bench(bench: FilterBench) -> FilterBench:
    """Check every section of a filter bench (each one's ``check``) and what ties them
    together; arrays become numpy, quaternions unit."""
    bench.check_header(start_time_allowed=False)
    bench.truth.check("truth")
    bench.pose_sensor.check("pose_sensor")
    if bench.pose_sensor.position_frame != "parent":
        raise ConfigError("pose_sensor.position_frame must be parent in a filter bench")
    if bench.imu is not None:
        bench.imu.check("imu")
    bench.initial_estimate.check("initial_estimate")
    if not bench.filters:
        raise ConfigError("filters must list at least one filter")
    names = [f.name for f in bench.filters]
    for i, f in enumerate(bench.filters):
        where = f"filters[{i}]"
        f.check(where)
        if names.count(f.name) > 1:
            raise ConfigError(f"{where}.name {f.name!r} is used by more than one filter")
        if f.kind == "dq_mekf_imu" and bench.imu is None:
            raise ConfigError(f"{where}: a dq_mekf_imu needs the bench's imu")
    positive(bench.settle_time, "settle_time", allow_zero=True)
    if bench.convergence is not None:
        bench.convergence.check("convergence")
    bench.simulation.check("simulation")
    return bench
