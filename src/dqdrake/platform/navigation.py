"""The platform's on-board navigation (seed §6.7): the estimator configurations (``ImuDirect``,
``QMekfEstimator``, ``DqMekfImuEstimator``, ``DqUkfImuEstimator``) and
:class:`PlatformNavigation`, the estimator with its 100 Hz holds and the planar view the law
reads. The rate gyros' Butterworth filter (§6.7.2) is software on this computer, so it is
navigation's; the IMU's filters are the AHRS unit's own, so they are the station's. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import (
    BasicVector,
    Context,
    Diagram,
    DiagramBuilder,
    OutputPort,
)
from pydrake.systems.primitives import Demultiplexer

from dqdrake.algebra import dq_from_pose
from dqdrake.config import ConfigError, covariance_diagonal, positive, unit_quaternion, vector
from dqdrake.estimation import DqMekfImu, DqUkfImu, QMekf
from dqdrake.estimation import dq_mekf_imu as dq_mekf_imu_core
from dqdrake.estimation.dq_mekf_imu import ImuModel
from dqdrake.estimation.dq_ukf import check_transform_parameters
from dqdrake.platform.control_interface import PlanarPoseEstimate
from dqdrake.platform.on_board import input_names, on_board_hold
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.platform.sensors import butterworth
from dqdrake.platform.station import PlatformSensorsConfig
from dqdrake.systems.lean_leaf_system import LeanLeafSystem
from dqdrake.units import DEG

ESTIMATE_OUTPUTS = ("pose_estimate", "dual_velocity_estimate", "covariance_diagonal",
                    "bias_estimate", "innovation")  # fmt: skip


@dc.dataclass
class ImuDirect:
    """§6.7.1: the IMU's filtered attitude and rate go straight to the controller."""

    def check(self, path: str = "estimator") -> None:
        """Nothing to check: the IMU's attitude is used as it comes."""


@dc.dataclass
class QMekfEstimator:
    """§6.7.2: the Q-MEKF on the camera's attitude q_ST and the rate gyros (Tables 13-14): the
    initial q_ST, b_omega [deg/s], the diagonals of P (6), Q (6) and R (4, the measured
    quaternion), and the rate [Hz]. The controller then works in T: the reference is q_DT."""

    q_ST_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    b_omega_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    P_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(4))
    rate_hz: float = 100.0

    def check(self, path: str = "estimator") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        self.q_ST_0 = unit_quaternion(self.q_ST_0, f"{path}.q_ST_0")
        self.b_omega_deg_s = vector(self.b_omega_deg_s, 3, f"{path}.b_omega_deg_s")
        for name, size in (("P_0", 6), ("Q", 6), ("R", 4)):
            setattr(self, name, covariance_diagonal(getattr(self, name), size, f"{path}.{name}"))
        positive(self.rate_hz, f"{path}.rate_hz")


@dc.dataclass
class DqMekfImuEstimator:
    """§4.5 on VICON, the rate gyros and the IMU's accelerometer (Tables 15-17): the initial
    estimate (q_SI, r^I_CR/OI, b_omega [deg/s], b_v, b_n), the diagonals of P_tilde_0 (20,
    Eq. 154), Q (15, Eq. 153) and R (8), and the rate [Hz]."""

    q_SI_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_CR_OI_I_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_omega_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_v: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_n: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    P_tilde_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(20))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(15))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(8))
    rate_hz: float = 100.0

    def check(self, path: str = "estimator") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        self.q_SI_0 = unit_quaternion(self.q_SI_0, f"{path}.q_SI_0")
        for name in ("r_CR_OI_I_0", "b_omega_deg_s", "b_v", "b_n"):
            setattr(self, name, vector(getattr(self, name), 3, f"{path}.{name}"))
        for name, size in (("P_tilde_0", 20), ("Q", 15), ("R", 8)):
            setattr(self, name, covariance_diagonal(getattr(self, name), size, f"{path}.{name}"))
        positive(self.rate_hz, f"{path}.rate_hz")


@dc.dataclass
class DqUkfImuEstimator(DqMekfImuEstimator):
    """The unscented filter on the DQ-MEKF-IMU's state (:class:`~dqdrake.estimation.DqUkfImu`):
    the fields and tuning of :class:`DqMekfImuEstimator` (P_tilde_0, Q and R in the same
    order), and the unscented transform's alpha, beta and kappa."""

    alpha: float = 1.0
    beta: float = 2.0
    kappa: float = 0.0

    def check(self, path: str = "estimator") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        super().check(path)
        check_transform_parameters(self.alpha, self.kappa, path)
        if not np.isfinite(self.beta):
            raise ConfigError(f"{path}.beta must be a finite number, got {self.beta}")


class AttitudeMeasurementToPose(LeanLeafSystem):
    """[k, q_SI] and [k, omega] measurements as the controller's pose and dual velocity (the
    translation zero: the 3-DOF stage turns about CR).

    .. pydrake_system::

        name: AttitudeMeasurementToPose
        input_ports:
        - attitude_measurement
        - angular_velocity_measurement
        output_ports:
        - pose
        - dual_velocity
    """

    def __init__(self) -> None:
        super().__init__()
        self._q = self.DeclareVectorInputPort("attitude_measurement", 5)
        self._w = self.DeclareVectorInputPort("angular_velocity_measurement", 4)
        self.DeclareVectorOutputPort(
            "pose", 8, self._calc_pose, prerequisites_of_calc={self._q.ticket()}
        )
        self.DeclareVectorOutputPort(
            "dual_velocity", 6, self._calc_velocity, prerequisites_of_calc={self._w.ticket()}
        )

    def _calc_pose(self, context: Context, out: BasicVector) -> None:
        q = self._q.Eval(context)[1:]
        out.SetFromVector(np.concatenate((q / np.linalg.norm(q), np.zeros(4))))

    def _calc_velocity(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(np.concatenate((self._w.Eval(context)[1:], np.zeros(3))))


def make_dq_mekf_imu(
    e: DqMekfImuEstimator, sensors: PlatformSensorsConfig, parameters: PlatformParameters
) -> DqMekfImu:
    """§4.5's filter (or, for a :class:`DqUkfImuEstimator`, its unscented variant) with the
    seed's IMU sign convention, n = (a + R g)/c: g_I = -[0, 0, g]."""
    q_hat_0 = dq_from_pose(e.q_SI_0, r_I=e.r_CR_OI_I_0)
    P_0 = dq_mekf_imu_core.initial_covariance(q_hat_0, np.diag(e.P_tilde_0))
    b_0 = np.concatenate((e.b_omega_deg_s * DEG, e.b_v, e.b_n))
    imu = ImuModel(c=sensors.imu.c, r_AB_B=np.array(parameters.r_A_CR_S, float),
                   g_I=[0.0, 0.0, -parameters.g])  # fmt: skip
    tuning = (q_hat_0, b_0, P_0, np.diag(e.Q), np.diag(e.R), imu, 1.0 / e.rate_hz)
    if isinstance(e, DqUkfImuEstimator):
        return DqUkfImu(*tuning, alpha=e.alpha, beta=e.beta, kappa=e.kappa)
    return DqMekfImu(*tuning)


def make_q_mekf(e: QMekfEstimator) -> QMekf:
    """§6.7.2's Q-MEKF (Tables 13-14)."""
    return QMekf(e.q_ST_0, e.b_omega_deg_s * DEG, np.diag(e.P_0), np.diag(e.Q), np.diag(e.R),
                 1.0 / e.rate_hz)  # fmt: skip


class PlatformNavigation(Diagram):
    """The on-board estimate of the platform's pose and velocity, as the controller reads it.

    .. pydrake_system::

        name: PlatformNavigation
        input_ports:
        - <the station's measurement ports the estimator reads>
        output_ports:
        - pose
        - dual_velocity
        - q_SI
        - omega_SI_S
        - <the estimator's outputs>

    Inputs, by ``estimator``: :class:`ImuDirect` reads ``imu_attitude_measurement`` and
    ``imu_angular_velocity_measurement``; :class:`DqMekfImuEstimator` (the DQ-MEKF of §4.5)
    and :class:`DqUkfImuEstimator` (its unscented variant) read ``vicon_pose_measurement``,
    ``gyro_measurement`` and ``imu_specific_force_measurement``; :class:`QMekfEstimator` reads
    ``vision_attitude_position_measurement`` and ``gyro_measurement`` (and estimates q_ST:
    the pose relative to the target). The gyro samples pass the on-board Butterworth filter
    when ``sensors.rate_gyros.filter_cutoff_hz`` > 0.

    Outputs: ``pose`` (8) and ``dual_velocity`` (6), the estimate read once per 100 Hz cycle
    (the filter's a priori estimate for that instant, with the gyro sample of that instant)
    with the third coordinates of r^I_CR/OI and v^I_CR/I zeroed (§6.6); ``q_SI`` (4), the
    estimate's attitude, and ``omega_SI_S`` (3), the on-board angular velocity, for the
    allocators. With a filter, also its ``pose_estimate``, ``dual_velocity_estimate``,
    ``covariance_diagonal``, ``bias_estimate``, ``innovation`` and, for the DQ-MEKF and the
    DQ-UKF, ``pose_covariance``.

    Attribute ``measurements``: the names of its input ports, which are the station's output
    ports it reads (a builder connects them by name: :func:`~dqdrake.platform.connect_by_name`).
    """

    def __init__(
        self,
        estimator,
        sensors: PlatformSensorsConfig | None = None,
        parameters: PlatformParameters | None = None,
    ) -> None:
        super().__init__()
        sensors = sensors or PlatformSensorsConfig()
        parameters = parameters or PlatformParameters()
        builder = DiagramBuilder()
        if isinstance(estimator, ImuDirect):
            measured = builder.AddNamedSystem("measured_pose", AttitudeMeasurementToPose())
            for port in ("attitude_measurement", "angular_velocity_measurement"):
                builder.ExportInput(measured.GetInputPort(port), f"imu_{port}")
            pose, velocity = measured.GetOutputPort("pose"), measured.GetOutputPort("dual_velocity")
            rate = builder.AddNamedSystem("imu_rate_value", Demultiplexer([1, 3]))
            builder.ConnectInput("imu_angular_velocity_measurement", rate.get_input_port())
            omega = rate.get_output_port(1)
            filter_ = None
        else:
            omega = self._gyros(builder, sensors)
            if isinstance(estimator, DqMekfImuEstimator):
                filter_ = builder.AddNamedSystem(
                    "estimator", make_dq_mekf_imu(estimator, sensors, parameters)
                )
                builder.ExportInput(filter_.GetInputPort("pose_measurement"),
                                    "vicon_pose_measurement")  # fmt: skip
                force = builder.AddNamedSystem("specific_force_value", Demultiplexer([1, 3]))
                builder.ExportInput(force.get_input_port(), "imu_specific_force_measurement")
                builder.Connect(
                    force.get_output_port(1), filter_.GetInputPort("specific_force_measurement")
                )
            elif isinstance(estimator, QMekfEstimator):
                filter_ = builder.AddNamedSystem("estimator", make_q_mekf(estimator))
                split = builder.AddNamedSystem("vision_split", Demultiplexer([5, 3]))
                builder.ExportInput(split.get_input_port(), "vision_attitude_position_measurement")
                builder.Connect(split.get_output_port(0), filter_.GetInputPort("pose_measurement"))
            else:
                raise TypeError(f"unknown estimator {type(estimator).__name__}")
            builder.Connect(omega, filter_.GetInputPort("gyro_measurement"))
            pose = filter_.GetOutputPort("pose_estimate")
            velocity = filter_.GetOutputPort("dual_velocity_estimate")
        planar = builder.AddNamedSystem("planar_view", PlanarPoseEstimate())
        for port, source in (("pose", pose), ("dual_velocity", velocity)):
            on_board_hold(builder, f"estimate_{port}", source, planar.GetInputPort(port))
            builder.ExportOutput(planar.GetOutputPort(port), port)
        attitude = builder.AddNamedSystem("onboard_attitude", Demultiplexer([4, 4]))
        builder.Connect(pose, attitude.get_input_port())
        builder.ExportOutput(attitude.get_output_port(0), "q_SI")
        builder.ExportOutput(omega, "omega_SI_S")
        if filter_ is not None:
            for port in ESTIMATE_OUTPUTS:
                builder.ExportOutput(filter_.GetOutputPort(port), port)
            if filter_.HasOutputPort("pose_covariance"):
                builder.ExportOutput(filter_.GetOutputPort("pose_covariance"), "pose_covariance")
        builder.BuildInto(self)
        self.measurements = input_names(self)

    @staticmethod
    def _gyros(builder: DiagramBuilder, sensors: PlatformSensorsConfig) -> OutputPort:
        """The ``gyro_measurement`` input's omega_m, through the on-board Butterworth filter
        when the configuration has one."""
        g = sensors.rate_gyros
        split = builder.AddNamedSystem("gyro_value", Demultiplexer([1, 3]))
        builder.ExportInput(split.get_input_port(), "gyro_measurement")
        omega = split.get_output_port(1)
        if g.filter_cutoff_hz > 0.0:
            low_pass = builder.AddNamedSystem(
                "gyro_filter", butterworth(4, g.filter_cutoff_hz, g.rate_hz, 3)
            )
            builder.Connect(omega, low_pass.get_input_port())
            omega = low_pass.get_output_port()
        return omega
