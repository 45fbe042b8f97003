"""The schema of ``kind: platform`` scenarios: the ASTROS experiments of seed §6.7.

Each section is its model's own configuration: ``platform`` (PlatformParameters),
``initial_state`` (PlatformInitialState), ``sensors`` (PlatformSensorsConfig), ``floor``
(FloorConfig), the ``reference`` profile, the ``estimator`` and ``controller`` of the flight
computer, and the ``actuators`` (VscmgAllocation or ThrusterAllocation). Every number has the
seed's value as its default; angles in the YAML are in degrees (fields ending ``_deg``,
``_deg_s``, ``_deg_s2``), wheel speeds in rpm, everything else SI. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc
from typing import Optional, Union

import numpy as np

from dqdrake.config import (
    ConfigError,
    covariance_diagonal,
    one_of,
    positive,
    unit_quaternion,
    vector,
)
from dqdrake.platform.allocation import (
    POLICIES,
    SOLVERS,
    ThrusterAllocation,
    VscmgAllocation,
    check_vscmg_allocation,
)
from dqdrake.platform.allocation.plume import validate_keep_out
from dqdrake.platform.flight_computer import PlatformController
from dqdrake.platform.floor import FloorConfig, floor_map
from dqdrake.platform.initial_state import PlatformInitialState, check_initial_state
from dqdrake.platform.multibody import CONFIGURATIONS
from dqdrake.platform.navigation import DqMekfImuEstimator, ImuDirect, QMekfEstimator
from dqdrake.platform.parameters import PlatformParameters, validate_parameters
from dqdrake.platform.plant import INTEGRATIONS
from dqdrake.platform.reference import EulerSinusoidReference, FivePhasePoseReference
from dqdrake.platform.station import PlatformSensorsConfig
from dqdrake.scenario.header import ScenarioHeader
from dqdrake.scenario.simulation_config import Simulation

REQUIRED_KEYS = ("kind", "name", "configuration", "initial_state", "reference", "estimator",
                 "controller", "actuators", "simulation")  # fmt: skip


@dc.dataclass
class PlatformScenario(ScenarioHeader):
    """A closed loop on the ASTROS platform (``kind: platform``)."""

    kind: str = "platform"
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
    transients: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    estimation_settle: float = 20.0  # RMS estimation errors from here on [s]
    plant_time_step: float = 1e-3
    # How the plant moves over each plant step: "continuous" (a continuous MultibodyPlant
    # under the simulation's integrator, fixed-step at plant_time_step) or "discrete" (Drake's
    # discrete MultibodyPlant, first order).
    plant_integration: str = "discrete"
    simulation: Simulation = dc.field(default_factory=Simulation)
    # Unused by the models; a place for the seed's reported figures next to the run's.
    notes: Optional[str] = None  # noqa: UP045


def operational_units(s: PlatformScenario) -> np.ndarray:
    """The VSCMG units that take commands (none on a thruster experiment)."""
    if isinstance(s.actuators, VscmgAllocation):
        return np.asarray(s.actuators.operational, dtype=float)
    return np.zeros(4)


def _windows(value, field: str) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.size == 0:
        return np.zeros((0, 2))
    a = a.reshape(-1, 2) if a.ndim == 1 and a.size == 2 else a
    if a.ndim != 2 or a.shape[1] != 2 or np.any(a[:, 1] <= a[:, 0]):
        raise ConfigError(f"{field} must be a list of [start, end] pairs with end > start")
    return a


def _model_check(check, *args) -> None:
    """A model's own check, its ValueError as a ConfigError."""
    try:
        check(*args)
    except ValueError as error:
        raise ConfigError(str(error)) from None


def validate_platform(s: PlatformScenario) -> PlatformScenario:
    """Check every field; arrays become numpy; errors name the field."""
    s.check_header()
    one_of(s.configuration, CONFIGURATIONS, "configuration")
    _model_check(validate_parameters, s.platform)
    _model_check(check_initial_state, s.initial_state, s.configuration)
    _validate_reference(s.reference)
    _validate_sensors(s.sensors)
    _validate_estimator(s.estimator)
    c = s.controller
    for name in ("K_r", "K_q", "K_v", "K_omega", "K_i", "K_f", "K_tau"):
        positive(getattr(c, name), f"controller.{name}")
    c.v_M_0 = vector(c.v_M_0, 7, "controller.v_M_0")
    c.f_d_0 = vector(c.f_d_0, 6, "controller.f_d_0")
    positive(c.on_after, "controller.on_after", allow_zero=True)
    positive(c.freeze_adaptation_until, "controller.freeze_adaptation_until", allow_zero=True)
    a = s.actuators
    if isinstance(a, VscmgAllocation):
        _model_check(check_vscmg_allocation, a)
        # Compared in rad/s, as the command shaper compares the pulses it receives.
        low, high = s.platform.gimbal_rate_deadzone, s.platform.gimbal_rate_limit
        rate = a.deadzone_compensation_deg_s
        if rate != 0.0 and not low <= np.radians(rate) <= high:
            raise ConfigError(
                f"actuators.deadzone_compensation_deg_s must be 0 (off) or between the gimbal "
                f"deadzone {np.degrees(low):g} and rate limit {np.degrees(high):g} deg/s "
                f"(pulses outside are lost or clipped), got {rate}"
            )
    else:
        a.weights = vector(a.weights, 12, "actuators.weights")
        if np.any(a.weights < 0.0):
            raise ConfigError("actuators.weights must be non-negative")
        if not a.lp_margin >= 1.0:
            raise ConfigError(f"actuators.lp_margin must be at least 1, got {a.lp_margin}")
        one_of(a.policy, POLICIES, "actuators.policy")
        one_of(a.solver, SOLVERS, "actuators.solver")
        for name in ("rate_hz", "carrier_hz"):
            positive(getattr(a, name), f"actuators.{name}")
        if not 0.0 <= a.T_off <= a.T_on:
            raise ConfigError("actuators: need 0 <= T_off <= T_on")
        if a.keep_out is not None:
            try:
                validate_keep_out(a.keep_out, "actuators.keep_out")
            except ValueError as error:
                raise ConfigError(str(error)) from None
    f = s.floor
    f.slope = vector(f.slope, 2, "floor.slope")
    try:
        grid = floor_map(f)
    except ValueError as error:
        raise ConfigError(str(error)) from None
    if grid is not None:
        f.map_x, f.map_y, f.map_z = grid
    s.thruster_health = vector(s.thruster_health, 12, "thruster_health")
    if np.any(s.thruster_health < 0.0):
        raise ConfigError("thruster_health must be non-negative (0: a failed thruster)")
    s.transients = _windows(s.transients, "transients")
    positive(s.start_time, "start_time", allow_zero=True)
    positive(s.estimation_settle, "estimation_settle", allow_zero=True)
    positive(s.plant_time_step, "plant_time_step")
    one_of(s.plant_integration, INTEGRATIONS, "plant_integration")
    s.simulation.check("simulation")
    if s.plant_integration == "continuous" and not s.simulation.max_step <= s.plant_time_step:
        raise ConfigError(
            f"simulation.max_step must be at most plant_time_step ({s.plant_time_step} s) "
            f"with plant_integration: continuous, got {s.simulation.max_step}"
        )
    return s


def _validate_reference(r) -> None:
    if isinstance(r, EulerSinusoidReference):
        for name in ("amplitude_deg", "period", "hold_deg", "r_I"):
            setattr(r, name, vector(getattr(r, name), 3, f"reference.{name}"))
        if np.any(r.period < 0.0):
            raise ConfigError("reference.period must be non-negative (0: constant)")
    else:
        r.centre = vector(r.centre, 2, "reference.centre")
        for name in ("radius", "arc", "line"):
            positive(getattr(r, name), f"reference.{name}")
        for name in ("filter_only", "hold", "final_hold"):
            positive(getattr(r, name), f"reference.{name}", allow_zero=True)


def _validate_estimator(e) -> None:
    if isinstance(e, QMekfEstimator):
        e.q_ST_0 = unit_quaternion(e.q_ST_0, "estimator.q_ST_0")
        e.b_omega_deg_s = vector(e.b_omega_deg_s, 3, "estimator.b_omega_deg_s")
        for name, size in (("P_0", 6), ("Q", 6), ("R", 4)):
            setattr(e, name, covariance_diagonal(getattr(e, name), size, f"estimator.{name}"))
        positive(e.rate_hz, "estimator.rate_hz")
    elif isinstance(e, DqMekfImuEstimator):
        e.q_SI_0 = unit_quaternion(e.q_SI_0, "estimator.q_SI_0")
        for name in ("r_CR_OI_I_0", "b_omega_deg_s", "b_v", "b_n"):
            setattr(e, name, vector(getattr(e, name), 3, f"estimator.{name}"))
        for name, size in (("P_tilde_0", 20), ("Q", 15), ("R", 8)):
            setattr(e, name, covariance_diagonal(getattr(e, name), size, f"estimator.{name}"))
        positive(e.rate_hz, "estimator.rate_hz")


def _validate_sensors(s: PlatformSensorsConfig) -> None:
    imu = s.imu
    for name in ("rate_hz", "c", "filter_cutoff_hz"):
        positive(getattr(imu, name), f"sensors.imu.{name}")
    if not 0.0 < imu.filter_cutoff_hz < imu.rate_hz / 2.0:
        raise ConfigError("sensors.imu.filter_cutoff_hz must be below half the IMU rate")
    for name in ("gyro_bias_deg_s", "gyro_drift_deg_s2", "accel_bias", "misalignment_deg"):
        setattr(imu, name, vector(getattr(imu, name), 3, f"sensors.imu.{name}"))
    for name in ("gyro_sigma_deg_s", "attitude_sigma", "accel_sigma"):
        positive(getattr(imu, name), f"sensors.imu.{name}", allow_zero=True)
    g = s.rate_gyros
    positive(g.rate_hz, "sensors.rate_gyros.rate_hz")
    positive(g.sigma_deg_s, "sensors.rate_gyros.sigma_deg_s", allow_zero=True)
    for name in ("bias_deg_s", "drift_deg_s2"):
        setattr(g, name, vector(getattr(g, name), 3, f"sensors.rate_gyros.{name}"))
    if not 0.0 <= g.filter_cutoff_hz < g.rate_hz / 2.0:
        raise ConfigError("sensors.rate_gyros.filter_cutoff_hz must be in [0, rate_hz / 2)")
    v = s.vicon
    if not 0.0 < v.rate_hz <= 250.0:
        raise ConfigError("sensors.vicon.rate_hz must be in (0, 250]")
    positive(v.sigma_q, "sensors.vicon.sigma_q", allow_zero=True)
    positive(v.sigma_r, "sensors.vicon.sigma_r", allow_zero=True)
    v.dropout_windows = _windows(v.dropout_windows, "sensors.vicon.dropout_windows")
    if not 0.0 <= v.dropout_probability < 1.0:
        raise ConfigError("sensors.vicon.dropout_probability must be in [0, 1)")
    c = s.vision
    positive(c.rate_hz, "sensors.vision.rate_hz")
    c.target_euler_deg = vector(c.target_euler_deg, 3, "sensors.vision.target_euler_deg")
    c.r_OT_OI_I = vector(c.r_OT_OI_I, 3, "sensors.vision.r_OT_OI_I")
    c.rotation_times = np.atleast_1d(np.asarray(c.rotation_times, dtype=float))
    c.rotations_deg = np.asarray(c.rotations_deg, dtype=float).reshape(-1, 3)
    if len(c.rotation_times) != len(c.rotations_deg):
        raise ConfigError(
            "sensors.vision.rotations_deg needs one row per entry of sensors.vision.rotation_times"
        )
    positive(c.rotation_duration, "sensors.vision.rotation_duration", allow_zero=True)
    if not 0.0 <= c.latency < 1.0 / c.rate_hz:
        raise ConfigError("sensors.vision.latency must be in [0, 1 / rate_hz)")
    positive(s.encoder_sigma_deg, "sensors.encoder_sigma_deg", allow_zero=True)
    positive(s.hall_sigma_rpm, "sensors.hall_sigma_rpm", allow_zero=True)
