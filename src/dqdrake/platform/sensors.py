"""The ASTROS platform's sensors (seed §6.2 items 2-8, Table 3): the Crossbow IMU, the
Humphrey rate gyros, the gimbal encoders and the wheel Hall sensors; VICON and the vision
system are pose sensors, :class:`dqdrake.sensors.PoseSensor` (see :func:`vicon` and
:func:`vision`).

Each is a :class:`dqdrake.sensors.sampled_sensor.SampledSensor`: ``[k, z]`` outputs, noise of
sample k from (seed, stream, k), optional dropouts. Biases drift linearly: b(t_k) = b + d t_k.
The configurations (``ImuConfig``, ``RateGyroConfig``, ``ViconConfig``, ``VisionConfig``) are
what a platform scenario's ``sensors`` section holds: angles in degrees, as in the seed. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LinearSystem, Multiplexer

import dqdrake.compiled as compiled
from dqdrake.algebra import euler321_to_quat, quat_to_rotation
from dqdrake.algebra.quaternion import rotation_rows
from dqdrake.compiled import kernel
from dqdrake.compiled.lapack import dot, gemv
from dqdrake.config import ConfigError, positive, vector, windows
from dqdrake.sensors.pose_sensor import PoseSensor
from dqdrake.sensors.sampled_sensor import SampledSensor
from dqdrake.units import DEG, RPM


@dc.dataclass
class RateGyroConfig:
    """The Humphrey RG02 rate gyros (§6.2 item 4) at ``rate_hz``: noise sigma, bias and its
    drift per axis [deg/s, deg/s, deg/s^2]. ``filter_cutoff_hz`` > 0: the on-board computer
    low-passes the samples with a 4th-order Butterworth filter of that cut-off (§6.7.2; part
    of the flight computer, not of the sensor); 0: no filter."""

    rate_hz: float = 100.0
    sigma_deg_s: float = 0.05
    bias_deg_s: np.ndarray = dc.field(default_factory=lambda: np.array([-0.9, 1.1, 0.8]))
    drift_deg_s2: np.ndarray = dc.field(
        default_factory=lambda: np.array([1.2e-3, -2.3e-3, -1.0e-3])
    )
    filter_cutoff_hz: float = 0.0

    def check(self, path: str = "sensors.rate_gyros") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        positive(self.rate_hz, f"{path}.rate_hz")
        positive(self.sigma_deg_s, f"{path}.sigma_deg_s", allow_zero=True)
        for name in ("bias_deg_s", "drift_deg_s2"):
            setattr(self, name, vector(getattr(self, name), 3, f"{path}.{name}"))
        if not 0.0 <= self.filter_cutoff_hz < self.rate_hz / 2.0:
            raise ConfigError(f"{path}.filter_cutoff_hz must be in [0, rate_hz / 2)")


@dc.dataclass
class ViconConfig:
    """VICON (§6.2 item 5): q_SI and r^I_CR/OI at ``rate_hz`` (up to 250 Hz) with noise sigma
    per quaternion component and per position component [m]; optional dropout windows
    [[start, end], ...] [s] and a random dropout probability per sample."""

    rate_hz: float = 10.0
    sigma_q: float = 1.2e-3
    sigma_r: float = 1.5e-3
    dropout_windows: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    dropout_probability: float = 0.0

    def check(self, path: str = "sensors.vicon") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        if not 0.0 < self.rate_hz <= 250.0:
            raise ConfigError(f"{path}.rate_hz must be in (0, 250]")
        positive(self.sigma_q, f"{path}.sigma_q", allow_zero=True)
        positive(self.sigma_r, f"{path}.sigma_r", allow_zero=True)
        self.dropout_windows = windows(self.dropout_windows, f"{path}.dropout_windows")
        if not 0.0 <= self.dropout_probability < 1.0:
            raise ConfigError(f"{path}.dropout_probability must be in [0, 1)")


@dc.dataclass
class VisionConfig:
    """The camera (§6.2 item 6): the pose of S relative to a target frame T, at ``rate_hz``
    with noise sigma per quaternion component and per position component [m], optionally
    late by ``latency`` [s]. The target: 3-2-1 angles ``target_euler_deg`` of T relative to I
    at r^I_OT/OI, turned (§6.7.2) by the increments ``rotations_deg`` (one row [d psi,
    d theta, d phi] per entry of ``rotation_times`` [s]), each at a constant rate over
    ``rotation_duration`` [s]."""

    rate_hz: float = 10.0
    sigma_q: float = 1e-4
    sigma_r: float = 1.7e-3
    target_euler_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    r_OT_OI_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    latency: float = 0.0
    rotation_times: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    rotations_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    rotation_duration: float = 0.0

    def check(self, path: str = "sensors.vision") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        positive(self.rate_hz, f"{path}.rate_hz")
        self.target_euler_deg = vector(self.target_euler_deg, 3, f"{path}.target_euler_deg")
        self.r_OT_OI_I = vector(self.r_OT_OI_I, 3, f"{path}.r_OT_OI_I")
        self.rotation_times = np.atleast_1d(np.asarray(self.rotation_times, dtype=float))
        self.rotations_deg = np.asarray(self.rotations_deg, dtype=float).reshape(-1, 3)
        if len(self.rotation_times) != len(self.rotations_deg):
            raise ConfigError(
                f"{path}.rotations_deg needs one row per entry of {path}.rotation_times"
            )
        positive(self.rotation_duration, f"{path}.rotation_duration", allow_zero=True)
        if not 0.0 <= self.latency < 1.0 / self.rate_hz:
            raise ConfigError(f"{path}.latency must be in [0, 1 / rate_hz)")


@dc.dataclass
class ImuConfig:
    """The Crossbow AHRS400CC (§6.2 items 2-3): its rate, gyro noise sigma, bias and drift
    [deg/s, deg/s, deg/s^2], attitude noise sigma per quaternion component, accelerometer
    noise sigma and bias (of the non-dimensional specific force), its scale c [m/s^2], the
    3-2-1 angles ``misalignment_deg`` of R_I<-I_true, and its low-pass filters' cut-off and
    order."""

    rate_hz: float = 100.0
    gyro_sigma_deg_s: float = 0.14
    gyro_bias_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    gyro_drift_deg_s2: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    attitude_sigma: float = 0.0
    accel_sigma: float = 4.3e-4
    accel_bias: np.ndarray = dc.field(default_factory=lambda: np.array([0.014, 0.021, -0.0006]))
    c: float = 9.8
    misalignment_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    filter_cutoff_hz: float = 10.0
    filter_order: int = 4

    def check(self, path: str = "sensors.imu") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        for name in ("rate_hz", "c", "filter_cutoff_hz"):
            positive(getattr(self, name), f"{path}.{name}")
        if not 0.0 < self.filter_cutoff_hz < self.rate_hz / 2.0:
            raise ConfigError(f"{path}.filter_cutoff_hz must be below half the IMU rate")
        for name in ("gyro_bias_deg_s", "gyro_drift_deg_s2", "accel_bias", "misalignment_deg"):
            setattr(self, name, vector(getattr(self, name), 3, f"{path}.{name}"))
        for name in ("gyro_sigma_deg_s", "attitude_sigma", "accel_sigma"):
            positive(getattr(self, name), f"{path}.{name}", allow_zero=True)


class BiasedSensor(SampledSensor):
    """z = truth + b + d t_k + N(0, sigma^2), per component, for a truth input of ``size``.

    .. pydrake_system::

        name: BiasedSensor
        input_ports:
        - truth
        output_ports:
        - measurement
    """

    def __init__(self, size, rate_hz, sigma, bias, drift, seed, stream, **sampling) -> None:
        super().__init__(rate_hz, seed, stream, **sampling)
        sigma = np.broadcast_to(np.asarray(sigma, float), size).copy()
        self._bias = np.broadcast_to(np.asarray(bias, float), size).copy()
        self._drift = np.broadcast_to(np.asarray(drift, float), size).copy()
        if np.any(sigma < 0.0):
            raise ValueError(f"sigma must be non-negative, got {sigma}")
        self._truth = self.DeclareVectorInputPort("truth", size)
        self.declare_measurement(sigma)
        self.declare_output("measurement", size)

    def measure_with(self, context: Context, k: int, eta: np.ndarray) -> np.ndarray:
        return self._truth.Eval(context) + self._bias + self._drift * self.sample_time(k) + eta


def rate_gyros(
    seed: int, config: RateGyroConfig | None = None, stream: int = 10, **sampling
) -> BiasedSensor:
    """Humphrey RG02 rate gyros (§6.2 item 4): omega^S_S/I + bias + drift + noise (the
    sensor alone: ``config.filter_cutoff_hz`` is the on-board filter's)."""
    c = config or RateGyroConfig()
    return BiasedSensor(3, c.rate_hz, c.sigma_deg_s * DEG, c.bias_deg_s * DEG,
                        c.drift_deg_s2 * DEG, seed=seed, stream=stream, **sampling)  # fmt: skip


def gimbal_encoders(seed: int, stream: int = 11, **config) -> BiasedSensor:
    """US Digital MA3 encoders (§6.2 item 7): gamma + N(0, (0.3 deg)^2); unit 4 (off) exact."""
    c = {"rate_hz": 100.0, "sigma": DEG * np.array([0.3, 0.3, 0.3, 0.0]), "bias": 0.0,
         "drift": 0.0} | config  # fmt: skip
    return BiasedSensor(4, seed=seed, stream=stream, **c)


def hall_sensors(seed: int, stream: int = 12, **config) -> BiasedSensor:
    """Wheel Hall sensors (§6.2 item 8): Omega + N(0, (5 rpm)^2); unit 4 (off) exact."""
    c = {"rate_hz": 100.0, "sigma": RPM * np.array([5.0, 5.0, 5.0, 0.0]), "bias": 0.0,
         "drift": 0.0} | config  # fmt: skip
    return BiasedSensor(4, seed=seed, stream=stream, **c)


def vicon(seed: int, config: ViconConfig | None = None, stream: int = 13) -> PoseSensor:
    """VICON (§6.2 item 5): q_SI with sigma 1.2e-3 per component (renormalised), r^I_CR/OI
    with sigma 1.5 mm; up to 250 Hz (1 and 10 Hz in the experiments)."""
    c = config or ViconConfig()
    if c.rate_hz > 250.0:
        raise ValueError(f"VICON runs at up to 250 Hz, got rate_hz = {c.rate_hz}")
    return PoseSensor(
        c.rate_hz,
        sigma_q=c.sigma_q,
        sigma_r=c.sigma_r,
        seed=seed,
        stream=stream,
        dropout_windows=[tuple(w) for w in np.reshape(c.dropout_windows, (-1, 2))],
        dropout_probability=c.dropout_probability,
    )


def vision(
    seed: int, config: VisionConfig | None = None, target=None, stream: int = 14
) -> PoseSensor:
    """The vision system (§6.2 item 6): q_ST with sigma 1e-4, r^T_CR/OT with sigma 1.7 mm,
    10 Hz by default, optionally with a latency. Its input is the pose relative to the target
    (the target's motion is the station's); with ``target`` = q_TI (a dual quaternion of a
    frame fixed in I) it takes q_SI and forms the relative pose itself."""
    c = config or VisionConfig()
    return PoseSensor(c.rate_hz, sigma_q=c.sigma_q, sigma_r=c.sigma_r, seed=seed, stream=stream,
                      target=target, latency=c.latency)  # fmt: skip


class ImuSamples(SampledSensor):
    """The Crossbow AHRS400CC's raw samples (§6.2 items 2-3) before its low-pass filters.

    .. pydrake_system::

        name: ImuSamples
        input_ports:
        - q_SI
        - omega_SI_S
        - acceleration_A_S
        output_ports:
        - measurement

    z = [omega_m (3), q_m (4), n_m (3)]: omega^S_S/I + bias + drift t + noise; q_SI + noise,
    renormalised; n = (a^S_A/I + R_S<-I R_I<-I_true [0, 0, g]) / c + bias + noise, with
    ``acceleration_A_S`` the kinematic acceleration of the IMU point in S (item 3; the seed's
    sign convention: at rest on a level floor n = [0, 0, g / c]).
    """

    def __init__(self, config: ImuConfig, g: float, seed: int, stream: int, **sampling) -> None:
        super().__init__(config.rate_hz, seed, stream, **sampling)
        self._c = config.c
        # The gyro biases and their drifts [rad/s, rad/s^2], the accelerometer biases.
        self._terms = (
            np.asarray(config.gyro_bias_deg_s, float) * DEG,
            np.asarray(config.gyro_drift_deg_s2, float) * DEG,
            np.array(config.accel_bias, float),
        )
        sigma = np.concatenate(
            (
                np.broadcast_to(config.gyro_sigma_deg_s * DEG, 3),
                np.broadcast_to(config.attitude_sigma, 4),
                np.broadcast_to(config.accel_sigma, 3),
            )
        )
        R_I_Itrue = quat_to_rotation(
            euler321_to_quat(*(np.asarray(config.misalignment_deg, float) * DEG))
        )
        self._gravity_I = R_I_Itrue @ np.array([0.0, 0.0, g])
        self._q = self.DeclareVectorInputPort("q_SI", 4)
        self._w = self.DeclareVectorInputPort("omega_SI_S", 3)
        self._a = self.DeclareVectorInputPort("acceleration_A_S", 3)
        self.declare_measurement(sigma, z_0=np.array([0, 0, 0, 1.0, 0, 0, 0, 0, 0, 0]))
        self.declare_output("measurement", 10)

    def measure_with(self, context: Context, k: int, eta: np.ndarray) -> np.ndarray:
        # Per component on Python floats, each sum in numpy's order; R^T g and |q_m| as numpy
        # forms them (a BLAS product and dot).
        q = self._q.Eval(context)
        t, c = self.sample_time(k), self._c
        if compiled.ENABLED:
            w, a = self._w.Eval(context), self._a.Eval(context)
            return _imu_sample(q, w, a, eta, t, c, *self._terms, self._gravity_I)
        w, a, e = self._w.Eval(context).tolist(), self._a.Eval(context).tolist(), eta.tolist()
        bias, drift, accel_bias = (x.tolist() for x in self._terms)
        g_S = (quat_to_rotation(q).T @ self._gravity_I).tolist()
        q_m = q + eta[3:7]
        z = [w[i] + bias[i] + drift[i] * t + e[i] for i in range(3)]
        z += (q_m / math.sqrt(q_m.dot(q_m))).tolist()
        z += [(a[i] + g_S[i]) / c + accel_bias[i] + e[7 + i] for i in range(3)]
        return np.array(z)


@kernel
def _imu_sample(q, w, a, eta, t, c, gyro_bias, gyro_drift, accel_bias, gravity_I):
    """ImuSamples.measure_with's arithmetic, compiled (R^T g and |q_m| by numpy's dgemv and
    ddot)."""
    R = np.array(rotation_rows(q[0], q[1], q[2], q[3]))
    g_S = gemv(1.0, R.T, gravity_I, 0.0, np.empty(3))
    q_m = q + eta[3:7]
    norm = math.sqrt(dot(q_m, q_m))
    z = np.empty(10)
    for i in range(3):
        z[i] = w[i] + gyro_bias[i] + gyro_drift[i] * t + eta[i]
        z[7 + i] = (a[i] + g_S[i]) / c + accel_bias[i] + eta[7 + i]
    for j in range(4):
        z[3 + j] = q_m[j] / norm
    return z


def butterworth_coefficients(order: int, cutoff_hz: float, rate_hz: float):
    """(b, a): the digital Butterworth low-pass filter of ``order`` with its -3 dB point at
    ``cutoff_hz``, by the bilinear transform of the analog prototype with the cutoff
    prewarped (DC gain 1), as ``scipy.signal.butter(order, cutoff_hz, fs=rate_hz)`` designs it
    (the test checks that it does)."""
    if not 0.0 < cutoff_hz < rate_hz / 2.0:
        raise ValueError(f"cutoff_hz must be in (0, {rate_hz / 2}) (Nyquist), got {cutoff_hz}")
    m = np.arange(1 - order, order, 2)
    p = -np.exp(1j * np.pi * m / (2 * order))  # the analog prototype's poles
    warped = 4.0 * np.tan(np.pi * (2.0 * cutoff_hz / rate_hz) / 2.0)  # prewarped, sample rate 2
    p = warped * p
    p_d = (4.0 + p) / (4.0 - p)  # the bilinear transform; every zero at z = -1
    gain = warped**order * np.real(1.0 / np.prod(4.0 - p))
    return gain * np.poly(-np.ones(order)), np.real(np.poly(p_d))


def butterworth(order: int, cutoff_hz: float, rate_hz: float, channels: int) -> LinearSystem:
    """A discrete Butterworth low-pass filter (:func:`butterworth_coefficients`) on each of
    ``channels`` signals, in controllable canonical form, run as a Drake LinearSystem at
    ``rate_hz`` (y = C x + D u)."""
    b, a = butterworth_coefficients(order, cutoff_hz, rate_hz)
    A = np.vstack((-a[1:], np.eye(order - 1, order)))
    B = np.eye(order, 1)
    C = (b[1:] - a[1:] * b[0]).reshape(1, order)
    D = np.array([[b[0]]])
    I = np.eye(channels)
    return LinearSystem(
        np.kron(I, A), np.kron(I, B), np.kron(I, C), np.kron(I, D), time_period=1.0 / rate_hz
    )


def steady_state(system: LinearSystem, u: np.ndarray) -> np.ndarray:
    """x with x = A x + B u: the filter state after a long constant input."""
    A, B = system.A(), system.B()
    return np.linalg.solve(np.eye(A.shape[0]) - A, B @ u)


IMU_OUTPUTS = (
    "angular_velocity_measurement",
    "attitude_measurement",
    "specific_force_measurement",
)


class CrossbowImu(Diagram):
    """The IMU: raw samples, then Butterworth low-pass filters on the angular velocity and the
    attitude (§6.2 item 2; the AHRS filters on board the unit); the specific force unfiltered.

    .. pydrake_system::

        name: CrossbowImu
        input_ports:
        - q_SI
        - omega_SI_S
        - acceleration_A_S
        output_ports:
        - angular_velocity_measurement
        - attitude_measurement
        - specific_force_measurement

    Outputs [k, omega_f (3)], [k, q_f (4)] (filtered component-wise; renormalise before use)
    and [k, n_m (3)]; ``outputs`` names those to build (None: all three), so a consumer of the
    specific force alone runs no filters. ``g`` [m/s^2]: gravity's magnitude. The filters start
    from zero, or, after :meth:`start_filters_at`, in the steady state of a raw sample (their
    default state).
    """

    def __init__(
        self,
        config: ImuConfig | None = None,
        g: float = 9.8,
        seed: int = 1,
        stream: int = 15,
        outputs=None,
    ) -> None:
        super().__init__()
        c = config or ImuConfig()
        outputs = IMU_OUTPUTS if outputs is None else tuple(outputs)
        unknown = sorted(set(outputs) - set(IMU_OUTPUTS))
        if unknown:
            raise ValueError(f"unknown IMU outputs {unknown}; the IMU has {IMU_OUTPUTS}")
        builder = DiagramBuilder()
        raw = builder.AddNamedSystem("samples", ImuSamples(c, g, seed, stream))
        split = builder.AddNamedSystem("split", Demultiplexer([1, 3, 4, 3]))
        builder.Connect(raw.get_output_port(), split.get_input_port())
        self._raw, self._filters = raw, {}
        sources = {"specific_force_measurement": (split.get_output_port(3), 3)}
        for name, filter_name, part, size in (("angular_velocity", "rate_filter", 1, 3),
                                              ("attitude", "attitude_filter", 2, 4)):  # fmt: skip
            if f"{name}_measurement" not in outputs:
                continue
            lti = builder.AddNamedSystem(
                filter_name, butterworth(c.filter_order, c.filter_cutoff_hz, c.rate_hz, size)
            )
            builder.Connect(split.get_output_port(part), lti.get_input_port())
            self._filters[name] = lti
            sources[f"{name}_measurement"] = (lti.get_output_port(), size)
        for name in (n for n in IMU_OUTPUTS if n in outputs):
            source, size = sources[name]
            mux = builder.AddNamedSystem(f"{name}_mux", Multiplexer([1, size]))
            builder.Connect(split.get_output_port(0), mux.get_input_port(0))
            builder.Connect(source, mux.get_input_port(1))
            builder.ExportOutput(mux.get_output_port(), name)
        for port in ("q_SI", "omega_SI_S", "acceleration_A_S"):
            builder.ExportInput(raw.GetInputPort(port), port)
        builder.BuildInto(self)

    def raw_sample(self, context: Context, k: int) -> np.ndarray:
        """The raw sample k [omega_m, q_m, n_m] (10) from the inputs in ``context`` (this
        diagram's context, its inputs connected or fixed)."""
        return self._raw.measure(self.GetSubsystemContext(self._raw, context), k)

    def start_filters_at(self, z: np.ndarray) -> None:
        """Make the steady state of the raw sample ``z`` (10) both filters' default state: a
        run then starts as if that sample had been read for a long time."""
        omega, q, _ = np.split(np.asarray(z, float), [3, 7])
        for name, part in (("angular_velocity", omega), ("attitude", q)):
            if name in self._filters:
                system = self._filters[name]
                system.configure_default_state(steady_state(system, part))
