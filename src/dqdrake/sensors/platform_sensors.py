"""The ASTROS platform's sensors (seed §6.2 items 2-8, Table 3): the Crossbow IMU, the
Humphrey rate gyros, the gimbal encoders and the wheel Hall sensors. VICON and the vision
system are :class:`dqdrake.sensors.PoseSensor`s (see :func:`vicon` and :func:`vision`).

Each is a :class:`dqdrake.sensors.sampled_sensor.SampledSensor`: ``[k, z]`` outputs, noise of
sample k from (seed, stream, k), optional dropouts. Biases drift linearly: b(t_k) = b + d t_k.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
import scipy.signal
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LinearSystem, Multiplexer

from dqdrake.algebra import quat_to_rotation
from dqdrake.sensors.pose_sensor import PoseSensor
from dqdrake.sensors.sampled_sensor import SampledSensor
from dqdrake.sensors.sampling import sample_noise

DEG = np.pi / 180.0
RPM = 2.0 * np.pi / 60.0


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
        self._sigma = np.broadcast_to(np.asarray(sigma, float), size).copy()
        self._bias = np.broadcast_to(np.asarray(bias, float), size).copy()
        self._drift = np.broadcast_to(np.asarray(drift, float), size).copy()
        if np.any(self._sigma < 0.0):
            raise ValueError(f"sigma must be non-negative, got {self._sigma}")
        self._truth = self.DeclareVectorInputPort("truth", size)
        self.declare_measurement(size)
        self.declare_output("measurement", size)

    def measure(self, context: Context, k: int) -> np.ndarray:
        noise = sample_noise(self._seed, self._stream, k, self._sigma)
        return self._truth.Eval(context) + self._bias + self._drift * self.sample_time(k) + noise


def rate_gyros(seed: int, stream: int = 10, **config) -> BiasedSensor:
    """Humphrey RG02 rate gyros, 100 Hz (§6.2 item 4): omega^S_S/I + bias + drift + noise."""
    c = {"rate_hz": 100.0, "sigma": 0.05 * DEG, "bias": DEG * np.array([-0.9, 1.1, 0.8]),
         "drift": DEG * np.array([1.2e-3, -2.3e-3, -1.0e-3])} | config  # fmt: skip
    return BiasedSensor(3, seed=seed, stream=stream, **c)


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


def vicon(seed: int, stream: int = 13, rate_hz: float = 10.0, **config) -> PoseSensor:
    """VICON (§6.2 item 5): q_SI with sigma 1.2e-3 per component (renormalised), r^I_CR/OI
    with sigma 1.5 mm; up to 250 Hz (1 and 10 Hz in the experiments)."""
    if rate_hz > 250.0:
        raise ValueError(f"VICON runs at up to 250 Hz, got rate_hz = {rate_hz}")
    c = {"sigma_q": 1.2e-3, "sigma_r": 1.5e-3} | config
    return PoseSensor(rate_hz, seed=seed, stream=stream, **c)


def vision(target: np.ndarray, seed: int, stream: int = 14, **config) -> PoseSensor:
    """The vision system (§6.2 item 6): the pose relative to a target frame T fixed in I
    (``target`` = q_TI, a dual quaternion), q_ST with sigma 1e-4, r^T_CR/OT with sigma 1.7 mm,
    10 Hz by default, optionally with a latency."""
    c = {"rate_hz": 10.0, "sigma_q": 1e-4, "sigma_r": 1.7e-3} | config
    rate = c.pop("rate_hz")
    return PoseSensor(rate, seed=seed, stream=stream, target=target, **c)


@dc.dataclass
class ImuConfig:
    """Crossbow AHRS400CC parameters (§6.2 items 2-3, SI units) and its filters' cut-off."""

    rate_hz: float = 100.0
    gyro_sigma: float = 0.14 * DEG
    gyro_bias: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    gyro_drift: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    attitude_sigma: float = 0.0
    accel_sigma: float = 4.3e-4
    accel_bias: np.ndarray = dc.field(default_factory=lambda: np.array([0.014, 0.021, -0.0006]))
    c: float = 9.8
    g: float = 9.8
    R_I_Itrue: np.ndarray = dc.field(default_factory=lambda: np.eye(3))
    filter_cutoff_hz: float = 10.0
    filter_order: int = 4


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

    def __init__(self, config: ImuConfig, seed: int, stream: int, **sampling) -> None:
        super().__init__(config.rate_hz, seed, stream, **sampling)
        self._c = config
        self._scale = np.concatenate(
            (
                np.broadcast_to(config.gyro_sigma, 3),
                np.broadcast_to(config.attitude_sigma, 4),
                np.broadcast_to(config.accel_sigma, 3),
            )
        )
        self._gravity_I = config.R_I_Itrue @ np.array([0.0, 0.0, config.g])
        self._q = self.DeclareVectorInputPort("q_SI", 4)
        self._w = self.DeclareVectorInputPort("omega_SI_S", 3)
        self._a = self.DeclareVectorInputPort("acceleration_A_S", 3)
        self.declare_measurement(10, z_0=np.array([0, 0, 0, 1.0, 0, 0, 0, 0, 0, 0]))
        self.declare_output("measurement", 10)

    def measure(self, context: Context, k: int) -> np.ndarray:
        c = self._c
        noise = sample_noise(self._seed, self._stream, k, self._scale)
        q = self._q.Eval(context)
        omega = self._w.Eval(context) + c.gyro_bias + c.gyro_drift * self.sample_time(k)
        q_m = q + noise[3:7]
        n = (self._a.Eval(context) + quat_to_rotation(q).T @ self._gravity_I) / c.c
        return np.concatenate(
            (omega + noise[:3], q_m / np.linalg.norm(q_m), n + c.accel_bias + noise[7:])
        )


def butterworth(order: int, cutoff_hz: float, rate_hz: float, channels: int) -> LinearSystem:
    """A discrete Butterworth low-pass filter on each of ``channels`` signals, designed with
    scipy.signal and run as a Drake LinearSystem at ``rate_hz`` (y = C x + D u)."""
    if not 0.0 < cutoff_hz < rate_hz / 2.0:
        raise ValueError(f"cutoff_hz must be in (0, {rate_hz / 2}) (Nyquist), got {cutoff_hz}")
    b, a = scipy.signal.butter(order, cutoff_hz, fs=rate_hz)  # digital, normalised to DC gain 1
    A, B, C, D = scipy.signal.tf2ss(b, a)
    I = np.eye(channels)
    return LinearSystem(
        np.kron(I, A), np.kron(I, B), np.kron(I, C), np.kron(I, D), time_period=1.0 / rate_hz
    )


def steady_state(system: LinearSystem, u: np.ndarray) -> np.ndarray:
    """x with x = A x + B u: the filter state after a long constant input."""
    A, B = system.A(), system.B()
    return np.linalg.solve(np.eye(A.shape[0]) - A, B @ u)


class CrossbowImu(Diagram):
    """The IMU: raw samples, then 4th-order Butterworth low-pass filters on the angular
    velocity and the attitude (§6.2 item 2); the specific force unfiltered.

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
    and [k, n_m (3)]. Call :meth:`initialize` with the context to start the filters in their
    steady state for the t = 0 sample (otherwise they start from zero).
    """

    def __init__(self, config: ImuConfig | None = None, seed: int = 1, stream: int = 15) -> None:
        super().__init__()
        c = config or ImuConfig()
        builder = DiagramBuilder()
        raw = builder.AddNamedSystem("samples", ImuSamples(c, seed, stream))
        split = builder.AddNamedSystem("split", Demultiplexer([1, 3, 4, 3]))
        builder.Connect(raw.get_output_port(), split.get_input_port())
        rate = builder.AddNamedSystem(
            "rate_filter", butterworth(c.filter_order, c.filter_cutoff_hz, c.rate_hz, 3)
        )
        attitude = builder.AddNamedSystem(
            "attitude_filter", butterworth(c.filter_order, c.filter_cutoff_hz, c.rate_hz, 4)
        )
        self._raw, self._filters = raw, ((rate, 1), (attitude, 2))
        builder.Connect(split.get_output_port(1), rate.get_input_port())
        builder.Connect(split.get_output_port(2), attitude.get_input_port())
        for name, source, size in (
            ("angular_velocity_measurement", rate.get_output_port(), 3),
            ("attitude_measurement", attitude.get_output_port(), 4),
            ("specific_force_measurement", split.get_output_port(3), 3),
        ):
            mux = builder.AddNamedSystem(f"{name}_mux", Multiplexer([1, size]))
            builder.Connect(split.get_output_port(0), mux.get_input_port(0))
            builder.Connect(source, mux.get_input_port(1))
            builder.ExportOutput(mux.get_output_port(), name)
        for port in ("q_SI", "omega_SI_S", "acceleration_A_S"):
            builder.ExportInput(raw.GetInputPort(port), port)
        builder.BuildInto(self)

    def initialize(self, context: Context) -> None:
        """Start both filters in the steady state of the t = 0 sample (``context`` is this
        diagram's context, with its inputs connected or fixed)."""
        raw_context = self.GetSubsystemContext(self._raw, context)
        z = self._raw.measure(raw_context, 1)
        parts = np.split(z, [3, 7])
        for system, index in self._filters:
            self.GetMutableSubsystemContext(system, context).SetDiscreteState(
                steady_state(system, parts[index - 1])
            )
