"""The schema of ``kind: platform`` scenarios: the ASTROS experiments of seed §6.7.

Every number has the seed's value as its default; angles in the YAML are in degrees (fields
ending ``_deg``, ``_deg_s``, ``_deg_s2``), wheel speeds in rpm, everything else SI. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc
from typing import Optional, Union

import numpy as np

from dqdrake.control.platform_reference import FivePhasePose
from dqdrake.platform.parameters import PlatformParameters, validate_parameters
from dqdrake.platform.plant import CONFIGURATIONS
from dqdrake.scenario.schema import (
    ScenarioError,
    Simulation,
    _validate_simulation,
    validate_header,
)

_FIVE_PHASES = FivePhasePose()


def _zeros(n: int):
    return dc.field(default_factory=lambda: np.zeros(n))


def _array(*values):
    return dc.field(default_factory=lambda: np.array(values, dtype=float))


@dc.dataclass
class PlatformInitialState:
    """The platform at t = 0: 3-2-1 angles [psi, theta, phi] of S relative to I, omega^S_S/I,
    r^I_CR/OI (its z fixes the height of CR above the floor: K_I is down), v^I_CR/I, gimbal
    angles and wheel speeds (units 1-4)."""

    euler_deg: np.ndarray = _zeros(3)
    omega_deg_s: np.ndarray = _zeros(3)
    r_CR_OI_I: np.ndarray = _array(0.0, 0.0, -1.2)
    v_CR_I_I: np.ndarray = _zeros(3)
    gamma_deg: np.ndarray = _zeros(4)
    Omega_rpm: np.ndarray = _zeros(4)


@dc.dataclass
class EulerSinusoidReference:
    """§6.7.1/§6.7.3: ``hold_deg`` until ``start`` [s], then each angle adds amplitude
    sin(2 pi (t - start) / period) (a zero period: no motion), at the fixed position r_I."""

    amplitude_deg: np.ndarray = _array(30.0, 0.0, 5.0)
    period: np.ndarray = _array(100.0, 0.0, 50.0)
    start: float = 0.0
    hold_deg: np.ndarray = _zeros(3)
    r_I: np.ndarray = _zeros(3)


@dc.dataclass
class FivePhasePoseReference:
    """§6.7.4 (Fig. 84): durations [s] of the five phases, the circle's centre and radius [m];
    the defaults are :class:`dqdrake.control.platform_reference.FivePhasePose`'s."""

    centre: np.ndarray = _array(*_FIVE_PHASES.centre)
    radius: float = _FIVE_PHASES.radius
    filter_only: float = _FIVE_PHASES.filter_only
    hold: float = _FIVE_PHASES.hold
    arc: float = _FIVE_PHASES.arc
    line: float = _FIVE_PHASES.line
    final_hold: float = _FIVE_PHASES.final_hold


@dc.dataclass
class ImuSensorConfig:
    """The Crossbow AHRS400CC (§6.2 items 2-3); ``misalignment_deg``: the 3-2-1 angles of
    R_I<-I_true."""

    rate_hz: float = 100.0
    gyro_sigma_deg_s: float = 0.14
    gyro_bias_deg_s: np.ndarray = _zeros(3)
    gyro_drift_deg_s2: np.ndarray = _zeros(3)
    attitude_sigma: float = 0.0
    accel_sigma: float = 4.3e-4
    accel_bias: np.ndarray = _array(0.014, 0.021, -0.0006)
    c: float = 9.8
    misalignment_deg: np.ndarray = _zeros(3)
    filter_cutoff_hz: float = 10.0
    filter_order: int = 4


@dc.dataclass
class RateGyroConfig:
    """The Humphrey RG02 rate gyros (§6.2 item 4), optionally low-pass filtered."""

    rate_hz: float = 100.0
    sigma_deg_s: float = 0.05
    bias_deg_s: np.ndarray = _array(-0.9, 1.1, 0.8)
    drift_deg_s2: np.ndarray = _array(1.2e-3, -2.3e-3, -1.0e-3)
    filter_cutoff_hz: float = 0.0  # > 0: a 4th-order Butterworth low-pass (§6.7.2); 0: none


@dc.dataclass
class ViconConfig:
    """VICON (§6.2 item 5): q_SI and r^I_CR/OI; optional dropout windows [[start, end], ...]
    and a random dropout probability per sample."""

    rate_hz: float = 10.0
    sigma_q: float = 1.2e-3
    sigma_r: float = 1.5e-3
    dropout_windows: np.ndarray = _zeros(0)
    dropout_probability: float = 0.0


@dc.dataclass
class VisionConfig:
    """The camera (§6.2 item 6): the pose of S relative to a target frame T (3-2-1 angles
    ``target_euler_deg`` of T relative to I, at r^I_OT/OI), asynchronous at ``rate_hz``,
    optionally late by ``latency`` [s]. The target can be turned (§6.7.2): by the increments
    ``rotations_deg`` (one row [d psi, d theta, d phi] per entry of ``rotation_times``), each
    at a constant rate over ``rotation_duration`` [s]."""

    rate_hz: float = 10.0
    sigma_q: float = 1e-4
    sigma_r: float = 1.7e-3
    target_euler_deg: np.ndarray = _zeros(3)
    r_OT_OI_I: np.ndarray = _zeros(3)
    latency: float = 0.0
    rotation_times: np.ndarray = _zeros(0)
    rotations_deg: np.ndarray = _zeros(0)
    rotation_duration: float = 0.0


@dc.dataclass
class PlatformSensorsConfig:
    imu: ImuSensorConfig = dc.field(default_factory=ImuSensorConfig)
    rate_gyros: RateGyroConfig = dc.field(default_factory=RateGyroConfig)
    vicon: ViconConfig = dc.field(default_factory=ViconConfig)
    vision: VisionConfig = dc.field(default_factory=VisionConfig)
    encoder_sigma_deg: float = 0.3
    hall_sigma_rpm: float = 5.0


@dc.dataclass
class ImuDirect:
    """§6.7.1: the IMU's filtered attitude and rate go straight to the controller."""


@dc.dataclass
class QMekfEstimator:
    """§6.7.2: the Q-MEKF on the camera's attitude q_ST and the rate gyros (Tables 13-14): the
    initial q_ST, b_omega, and the diagonals of P (6), Q (6) and R (4, the measured quaternion).
    The controller then works in T: the reference is q_DT."""

    q_ST_0: np.ndarray = _array(1.0, 0.0, 0.0, 0.0)
    b_omega_deg_s: np.ndarray = _zeros(3)
    P_0: np.ndarray = _zeros(6)
    Q: np.ndarray = _zeros(6)
    R: np.ndarray = _zeros(4)
    rate_hz: float = 100.0


@dc.dataclass
class DqMekfImuEstimator:
    """§4.5 on VICON, the rate gyros and the IMU's accelerometer (Tables 15-17): the initial
    estimate and the diagonals of P_tilde_0 (20, Eq. 154), Q (15, Eq. 153) and R (8)."""

    q_SI_0: np.ndarray = _array(1.0, 0.0, 0.0, 0.0)
    r_CR_OI_I_0: np.ndarray = _zeros(3)
    b_omega_deg_s: np.ndarray = _zeros(3)
    b_v: np.ndarray = _zeros(3)
    b_n: np.ndarray = _zeros(3)
    P_tilde_0: np.ndarray = _zeros(20)
    Q: np.ndarray = _zeros(15)
    R: np.ndarray = _zeros(8)
    rate_hz: float = 100.0


@dc.dataclass
class PlatformController:
    """The inertia-free pose tracker on the platform (Eq. 158 without gravity terms, §6.6):
    gains (scalars times identity), the initial v(M_hat) = [I11, I12, I13, I22, I23, I33, m],
    the time it is switched on (adaptation frozen before), and an extra adaptation freeze."""

    K_r: float = 0.1
    K_q: float = 0.1
    K_v: float = 15.0
    K_omega: float = 15.0
    K_i: float = 1e4
    v_M_0: np.ndarray = _zeros(7)
    on_after: float = 0.0
    freeze_adaptation_until: float = 0.0
    adaptive: bool = True


@dc.dataclass
class VscmgAllocation:
    """§6.3: mode (vscmg, rw, cmg), Eq. (223) weights, equalization gain k2 (0: off), the
    operational units, the allocator's rate, and the gimbal-rate deadzone compensation
    (``deadzone_compensation_deg_s`` > 0: pulses of that rate, not in the seed's runs; 0:
    off, as flown)."""

    mode: str = "vscmg"
    w1: float = 0.01
    w2: float = 0.01
    k2: float = 0.0
    operational: np.ndarray = _array(1.0, 1.0, 1.0, 0.0)
    rate_hz: float = 100.0
    spin_up_rpm: float = 0.0  # > 0: the wheels are driven to this speed before on_after
    spin_up_acceleration: float = 20.0  # [rad/s^2] during the spin-up
    deadzone_compensation_deg_s: float = 0.0


@dc.dataclass
class ThrusterAllocation:
    """§6.4-§6.5: LP weights w (12; default ones), T_max,LP / T_max, the infeasible-LP policy
    (stop or least_violation), the solver (clp, clarabel), the PWM carrier and the Schmitt
    thresholds."""

    weights: np.ndarray = dc.field(default_factory=lambda: np.ones(12))
    lp_margin: float = 1.5
    policy: str = "least_violation"
    solver: str = "clp"
    rate_hz: float = 100.0
    carrier_hz: float = 10.0
    T_on: float = 0.1
    T_off: float = 0.075


@dc.dataclass
class FloorConfig:
    """The floor's slope (f_x, f_y) = dz/dx, dz/dy with K_I down [rad], constant unless a map
    is given: grids x, y [m] and f_x, f_y of shape (len(y), len(x)) (§6.1.7.1)."""

    slope: np.ndarray = _zeros(2)
    map_x: np.ndarray = _zeros(0)
    map_y: np.ndarray = _zeros(0)
    map_f_x: np.ndarray = _zeros(0)
    map_f_y: np.ndarray = _zeros(0)


@dc.dataclass
class PlatformScenario:
    """A closed loop on the ASTROS platform (``kind: platform``)."""

    kind: str = "platform"
    name: str = ""
    description: str = ""
    seed: int = 1
    # The experiment's clock at the initial state [s] (the levitation instant); the run ends at
    # start_time + simulation.duration, and every time in the scenario is on this clock.
    start_time: float = 0.0
    configuration: str = "3dof"
    platform: PlatformParameters = dc.field(default_factory=PlatformParameters)
    initial_state: PlatformInitialState = dc.field(default_factory=PlatformInitialState)
    reference: Union[EulerSinusoidReference, FivePhasePoseReference] = dc.field(  # noqa: UP007
        default_factory=EulerSinusoidReference
    )
    sensors: PlatformSensorsConfig = dc.field(default_factory=PlatformSensorsConfig)
    estimator: Union[ImuDirect, QMekfEstimator, DqMekfImuEstimator] = dc.field(  # noqa: UP007
        default_factory=ImuDirect
    )
    controller: PlatformController = dc.field(default_factory=PlatformController)
    actuators: Union[VscmgAllocation, ThrusterAllocation] = dc.field(  # noqa: UP007
        default_factory=VscmgAllocation
    )
    floor: FloorConfig = dc.field(default_factory=FloorConfig)
    # Per thruster, actual thrust / nominal (1 healthy, 0 failed); the LP does not know it.
    thruster_health: np.ndarray = dc.field(default_factory=lambda: np.ones(12))
    # Metrics skip these windows [[start, end], ...] (the transients after each phase change).
    transients: np.ndarray = _zeros(0)
    estimation_settle: float = 20.0  # RMS estimation errors from here on [s]
    plant_time_step: float = 1e-3
    simulation: Simulation = dc.field(default_factory=Simulation)
    # Unused by the models; a place for the seed's reported figures next to the run's.
    notes: Optional[str] = None  # noqa: UP045


def _vec(value, size: int, where: str) -> np.ndarray:
    a = np.asarray(value, dtype=float).reshape(-1) if np.size(value) else np.zeros(0)
    if a.shape != (size,) or not np.all(np.isfinite(a)):
        raise ScenarioError(f"{where} must be {size} finite numbers, got {value!r}")
    return a


def _nonneg(value: float, where: str, positive: bool = False) -> None:
    if not (np.isfinite(value) and (value > 0.0 if positive else value >= 0.0)):
        raise ScenarioError(f"{where} must be {'positive' if positive else 'non-negative'}")


def _windows(value, where: str) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.size == 0:
        return np.zeros((0, 2))
    a = a.reshape(-1, 2) if a.ndim == 1 and a.size == 2 else a
    if a.ndim != 2 or a.shape[1] != 2 or np.any(a[:, 1] <= a[:, 0]):
        raise ScenarioError(f"{where} must be a list of [start, end] pairs with end > start")
    return a


def validate_platform(s: PlatformScenario) -> PlatformScenario:
    """Check every field; arrays become numpy; errors name the field."""
    validate_header(s, "platform")
    if s.configuration not in CONFIGURATIONS:
        raise ScenarioError(
            f"configuration must be one of {', '.join(CONFIGURATIONS)}, got {s.configuration!r}"
        )
    try:
        validate_parameters(s.platform)
    except ValueError as error:
        raise ScenarioError(str(error)) from None
    i = s.initial_state
    for name, size in (("euler_deg", 3), ("omega_deg_s", 3), ("r_CR_OI_I", 3),
                       ("v_CR_I_I", 3), ("gamma_deg", 4), ("Omega_rpm", 4)):  # fmt: skip
        setattr(i, name, _vec(getattr(i, name), size, f"initial_state.{name}"))
    r = s.reference
    if isinstance(r, EulerSinusoidReference):
        for name in ("amplitude_deg", "period", "hold_deg", "r_I"):
            setattr(r, name, _vec(getattr(r, name), 3, f"reference.{name}"))
        if np.any(r.period < 0.0):
            raise ScenarioError("reference.period must be non-negative (0: constant)")
    else:
        r.centre = _vec(r.centre, 2, "reference.centre")
        for name in ("radius", "arc", "line"):
            _nonneg(getattr(r, name), f"reference.{name}", positive=True)
        for name in ("filter_only", "hold", "final_hold"):
            _nonneg(getattr(r, name), f"reference.{name}")
    _validate_sensors(s.sensors)
    e = s.estimator
    if isinstance(e, QMekfEstimator):
        e.q_ST_0 = _unit(e.q_ST_0, "estimator.q_ST_0")
        e.b_omega_deg_s = _vec(e.b_omega_deg_s, 3, "estimator.b_omega_deg_s")
        for name, size in (("P_0", 6), ("Q", 6), ("R", 4)):
            setattr(e, name, _diag(getattr(e, name), size, f"estimator.{name}"))
        _nonneg(e.rate_hz, "estimator.rate_hz", positive=True)
    elif isinstance(e, DqMekfImuEstimator):
        e.q_SI_0 = _unit(e.q_SI_0, "estimator.q_SI_0")
        for name in ("r_CR_OI_I_0", "b_omega_deg_s", "b_v", "b_n"):
            setattr(e, name, _vec(getattr(e, name), 3, f"estimator.{name}"))
        for name, size in (("P_tilde_0", 20), ("Q", 15), ("R", 8)):
            setattr(e, name, _diag(getattr(e, name), size, f"estimator.{name}"))
        _nonneg(e.rate_hz, "estimator.rate_hz", positive=True)
    c = s.controller
    for name in ("K_r", "K_q", "K_v", "K_omega", "K_i"):
        _nonneg(getattr(c, name), f"controller.{name}", positive=True)
    c.v_M_0 = _vec(c.v_M_0, 7, "controller.v_M_0")
    _nonneg(c.on_after, "controller.on_after")
    a = s.actuators
    if isinstance(a, VscmgAllocation):
        if a.mode not in ("vscmg", "rw", "cmg"):
            raise ScenarioError(f"actuators.mode must be vscmg, rw or cmg, got {a.mode!r}")
        a.operational = _vec(a.operational, 4, "actuators.operational")
        if not np.all(np.isin(a.operational, (0.0, 1.0))) or not a.operational.any():
            raise ScenarioError("actuators.operational must be four 0/1 flags, at least one 1")
        for name in ("w1", "w2", "k2", "spin_up_rpm", "deadzone_compensation_deg_s"):
            _nonneg(getattr(a, name), f"actuators.{name}")
        _nonneg(a.rate_hz, "actuators.rate_hz", positive=True)
        _nonneg(a.spin_up_acceleration, "actuators.spin_up_acceleration", positive=True)
        # Compared in rad/s, as the command shaper compares the pulses it receives.
        low, high = s.platform.gimbal_rate_deadzone, s.platform.gimbal_rate_limit
        rate = a.deadzone_compensation_deg_s
        if rate != 0.0 and not low <= np.radians(rate) <= high:
            raise ScenarioError(
                f"actuators.deadzone_compensation_deg_s must be 0 (off) or between the gimbal "
                f"deadzone {np.degrees(low):g} and rate limit {np.degrees(high):g} deg/s "
                f"(pulses outside are lost or clipped), got {rate}"
            )
    else:
        a.weights = _vec(a.weights, 12, "actuators.weights")
        if np.any(a.weights < 0.0):
            raise ScenarioError("actuators.weights must be non-negative")
        if not a.lp_margin >= 1.0:
            raise ScenarioError(f"actuators.lp_margin must be at least 1, got {a.lp_margin}")
        if a.policy not in ("stop", "least_violation"):
            raise ScenarioError(
                f"actuators.policy must be stop or least_violation, got {a.policy!r}"
            )
        if a.solver not in ("clp", "clarabel"):
            raise ScenarioError(f"actuators.solver must be clp or clarabel, got {a.solver!r}")
        for name in ("rate_hz", "carrier_hz"):
            _nonneg(getattr(a, name), f"actuators.{name}", positive=True)
        if not 0.0 <= a.T_off <= a.T_on:
            raise ScenarioError("actuators: need 0 <= T_off <= T_on")
    f = s.floor
    f.slope = _vec(f.slope, 2, "floor.slope")
    if np.size(f.map_x):
        f.map_x, f.map_y = (np.asarray(v, float).reshape(-1) for v in (f.map_x, f.map_y))
        f.map_f_x, f.map_f_y = (np.asarray(v, float) for v in (f.map_f_x, f.map_f_y))
        shape = (len(f.map_y), len(f.map_x))
        if f.map_f_x.shape != shape or f.map_f_y.shape != shape:
            raise ScenarioError(f"floor.map_f_x and floor.map_f_y must have shape {shape}")
    s.thruster_health = _vec(s.thruster_health, 12, "thruster_health")
    if np.any(s.thruster_health < 0.0):
        raise ScenarioError("thruster_health must be non-negative (0: a failed thruster)")
    s.transients = _windows(s.transients, "transients")
    _nonneg(s.start_time, "start_time")
    _nonneg(s.estimation_settle, "estimation_settle")
    _nonneg(s.plant_time_step, "plant_time_step", positive=True)
    _validate_simulation(s.simulation)
    return s


def _unit(value, where: str) -> np.ndarray:
    q = _vec(value, 4, where)
    n = np.linalg.norm(q)
    if not n > 0.0:
        raise ScenarioError(f"{where} must be a non-zero quaternion")
    return q / n


def _diag(value, size: int, where: str) -> np.ndarray:
    d = _vec(value, size, where)
    if np.any(d < 0.0):
        raise ScenarioError(f"{where} must be non-negative (a covariance diagonal)")
    return d


def _validate_sensors(s: PlatformSensorsConfig) -> None:
    imu = s.imu
    for name in ("rate_hz", "c", "filter_cutoff_hz"):
        _nonneg(getattr(imu, name), f"sensors.imu.{name}", positive=True)
    if not 0.0 < imu.filter_cutoff_hz < imu.rate_hz / 2.0:
        raise ScenarioError("sensors.imu.filter_cutoff_hz must be below half the IMU rate")
    for name in ("gyro_bias_deg_s", "gyro_drift_deg_s2", "accel_bias", "misalignment_deg"):
        setattr(imu, name, _vec(getattr(imu, name), 3, f"sensors.imu.{name}"))
    for name in ("gyro_sigma_deg_s", "attitude_sigma", "accel_sigma"):
        _nonneg(getattr(imu, name), f"sensors.imu.{name}")
    g = s.rate_gyros
    _nonneg(g.rate_hz, "sensors.rate_gyros.rate_hz", positive=True)
    _nonneg(g.sigma_deg_s, "sensors.rate_gyros.sigma_deg_s")
    for name in ("bias_deg_s", "drift_deg_s2"):
        setattr(g, name, _vec(getattr(g, name), 3, f"sensors.rate_gyros.{name}"))
    if not 0.0 <= g.filter_cutoff_hz < g.rate_hz / 2.0:
        raise ScenarioError("sensors.rate_gyros.filter_cutoff_hz must be in [0, rate_hz / 2)")
    v = s.vicon
    if not 0.0 < v.rate_hz <= 250.0:
        raise ScenarioError("sensors.vicon.rate_hz must be in (0, 250]")
    _nonneg(v.sigma_q, "sensors.vicon.sigma_q")
    _nonneg(v.sigma_r, "sensors.vicon.sigma_r")
    v.dropout_windows = _windows(v.dropout_windows, "sensors.vicon.dropout_windows")
    if not 0.0 <= v.dropout_probability < 1.0:
        raise ScenarioError("sensors.vicon.dropout_probability must be in [0, 1)")
    c = s.vision
    _nonneg(c.rate_hz, "sensors.vision.rate_hz", positive=True)
    c.target_euler_deg = _vec(c.target_euler_deg, 3, "sensors.vision.target_euler_deg")
    c.r_OT_OI_I = _vec(c.r_OT_OI_I, 3, "sensors.vision.r_OT_OI_I")
    c.rotation_times = np.atleast_1d(np.asarray(c.rotation_times, dtype=float))
    c.rotations_deg = np.asarray(c.rotations_deg, dtype=float).reshape(-1, 3)
    if len(c.rotation_times) != len(c.rotations_deg):
        raise ScenarioError(
            "sensors.vision.rotations_deg needs one row per entry of sensors.vision.rotation_times"
        )
    _nonneg(c.rotation_duration, "sensors.vision.rotation_duration")
    if not 0.0 <= c.latency < 1.0 / c.rate_hz:
        raise ScenarioError("sensors.vision.latency must be in [0, 1 / rate_hz)")
    _nonneg(s.encoder_sigma_deg, "sensors.encoder_sigma_deg")
    _nonneg(s.hall_sigma_rpm, "sensors.hall_sigma_rpm")
