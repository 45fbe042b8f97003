"""The ``kind: quadrotor`` scenario file (seed 001): the vehicle, its initial state, a
reference and the controllers flown on it, and their validation.

The vehicle is a :class:`~dqdrake.quadrotor.QuadrotorParameters`, the initial state a
:class:`~dqdrake.quadrotor.QuadrotorInitialState` and each controller a
:class:`~dqdrake.quadrotor.ControlLaw`: the models' own configurations. The reference is
``!PositionSteps`` (hover set points, position loop closed) or ``!AccelerationTarget`` (a
constant target acceleration and heading, i.e. a constant Q_d from Eqs. 21-24, without
position feedback). Each controller flies its own quadrotor from the same initial state on the
same reference; its logs and metrics are prefixed with its name (none for a single unnamed
one).
"""

import dataclasses as dc
from typing import Union

import numpy as np

from dqdrake.algebra import check_mass_properties
from dqdrake.config import (
    ConfigError,
    identifier,
    one_of,
    positive,
    unit_quaternion,
    vector,
)
from dqdrake.quadrotor.control_law import ATTITUDE_ERRORS, COMPOSITIONS, THRUST_LAWS
from dqdrake.quadrotor.controller import ControlLaw
from dqdrake.quadrotor.parameters import QuadrotorParameters
from dqdrake.quadrotor.station import QuadrotorInitialState, initial_rotor_speed
from dqdrake.scenario.header import ScenarioHeader
from dqdrake.scenario.simulation_config import Simulation


@dc.dataclass
class PositionStep:
    """From ``time`` [s] on, hold ``position`` [m] in I at heading ``yaw_deg``."""

    time: float = 0.0
    position: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    yaw_deg: float = 0.0


@dc.dataclass
class PositionSteps:
    """Hover set points: ``position_0`` / ``yaw_0_deg`` until the first step, then each step.
    A step settles when |r - r_ref| stays within ``tolerance_m`` before the next one; the
    altitude is held when |z - z_ref| stays within ``altitude_tolerance_m`` throughout."""

    position_0: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    yaw_0_deg: float = 0.0
    steps: list[PositionStep] = dc.field(default_factory=list)
    tolerance_m: float = 0.05
    altitude_tolerance_m: float = 0.05


@dc.dataclass
class AccelerationTarget:
    """A constant target acceleration [x'', y'', z''] (m/s^2, in I) and heading: Q_d of
    Eqs. (21)-(24) is constant; no position feedback. Metrics on the error angle use
    ``threshold_deg`` (the "error < 1 deg" of the eigenaxis claim)."""

    acceleration: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    yaw_deg: float = 0.0
    threshold_deg: float = 1.0


@dc.dataclass
class QuadrotorScenario(ScenarioHeader):
    kind: str = "quadrotor"
    vehicle: QuadrotorParameters = dc.field(default_factory=QuadrotorParameters)
    initial_state: QuadrotorInitialState = dc.field(default_factory=QuadrotorInitialState)
    reference: Union[PositionSteps, AccelerationTarget] = dc.field(  # noqa: UP007
        default_factory=PositionSteps
    )
    controllers: list[ControlLaw] = dc.field(default_factory=list)
    control_rate_hz: float = 0.0  # > 0: duties held at this rate
    simulation: Simulation = dc.field(default_factory=Simulation)


REQUIRED_KEYS = (
    "kind",
    "name",
    "vehicle",
    "initial_state",
    "reference",
    "controllers",
    "simulation",
)


def _validate_vehicle(p: QuadrotorParameters) -> None:
    for field in dc.fields(p):
        if field.name != "inertia":
            positive(getattr(p, field.name), f"vehicle.{field.name}")
    p.inertia = vector(p.inertia, 3, "vehicle.inertia")
    try:
        check_mass_properties(p.mass, p.J, name="vehicle.inertia")
    except ValueError as error:
        raise ConfigError(str(error)) from None
    if not p.omega_max > p.omega_0:
        raise ConfigError(
            f"vehicle.omega_max must exceed the hover speed omega_0 = {p.omega_0} rad/s, "
            f"got {p.omega_max}"
        )
    if p.omega_min < 0.0:
        raise ConfigError(
            f"vehicle.n must be at least T_0 / omega_0 = {p.T_0 / p.omega_0:.4g} N s/rad (the "
            f"linearised thrust of Eq. 8 must vanish at a non-negative speed), got {p.n}"
        )
    m_a, J_a = p.airframe_mass_properties()
    if m_a <= 0.0:
        raise ConfigError(
            f"vehicle.rotor_mass: four rotors of {p.rotor_mass} kg leave no mass for the "
            f"airframe of a {p.mass} kg vehicle"
        )
    try:
        check_mass_properties(m_a, J_a, name="vehicle.inertia minus the rotors")
    except ValueError as error:
        raise ConfigError(
            f"{error} (vehicle.inertia is the whole vehicle's; it must exceed the rotors' "
            "contribution)"
        ) from None


def _validate_initial_state(x: QuadrotorInitialState, vehicle: QuadrotorParameters) -> None:
    x.r_BI_I = vector(x.r_BI_I, 3, "initial_state.r_BI_I")
    x.q_BI = unit_quaternion(x.q_BI, "initial_state.q_BI")
    x.omega_BI_B = vector(x.omega_BI_B, 3, "initial_state.omega_BI_B")
    x.v_BI_I = vector(x.v_BI_I, 3, "initial_state.v_BI_I")
    if x.rotor_speed is not None:
        x.rotor_speed = vector(x.rotor_speed, 4, "initial_state.rotor_speed")
    try:
        initial_rotor_speed(vehicle, x)
    except ValueError as error:
        raise ConfigError(str(error)) from None


def _validate_reference(r) -> None:
    if isinstance(r, PositionSteps):
        r.position_0 = vector(r.position_0, 3, "reference.position_0")
        positive(r.tolerance_m, "reference.tolerance_m")
        positive(r.altitude_tolerance_m, "reference.altitude_tolerance_m")
        previous = 0.0
        for i, step in enumerate(r.steps):
            step.position = vector(step.position, 3, f"reference.steps[{i}].position")
            if not step.time > previous:
                raise ConfigError(
                    f"reference.steps[{i}].time must be after {previous} s (steps in "
                    f"increasing time, after t = 0), got {step.time}"
                )
            previous = step.time
    else:
        r.acceleration = vector(r.acceleration, 3, "reference.acceleration")
        positive(r.threshold_deg, "reference.threshold_deg")


def _validate_controller(c: ControlLaw, where: str) -> None:
    one_of(c.attitude_error, ATTITUDE_ERRORS, f"{where}.attitude_error")
    one_of(c.composition, COMPOSITIONS, f"{where}.composition")
    one_of(c.thrust_law, THRUST_LAWS, f"{where}.thrust_law")
    for field in ("kp_position", "kd_position", "kp_attitude", "kd_attitude"):
        gain = vector(getattr(c, field), 3, f"{where}.{field}")
        if np.any(gain <= 0.0):
            raise ConfigError(f"{where}.{field} must be three positive gains, got {gain.tolist()}")
        setattr(c, field, gain)


def validate(s: QuadrotorScenario) -> QuadrotorScenario:
    """Check every field (ConfigError naming it); arrays become numpy, quaternions unit."""
    s.check_header(start_time_allowed=False)
    _validate_vehicle(s.vehicle)
    _validate_initial_state(s.initial_state, s.vehicle)
    _validate_reference(s.reference)
    if not s.controllers:
        raise ConfigError("controllers must list at least one controller")
    names = [c.name for c in s.controllers]
    for i, c in enumerate(s.controllers):
        where = f"controllers[{i}]"
        # A name prefixes its logs and metrics: only a single controller may go without one.
        if c.name or len(s.controllers) > 1:
            identifier(c.name, f"{where}.name")
        if c.name in names[:i]:
            raise ConfigError(f"{where}.name {c.name!r} is used twice")
        _validate_controller(c, where)
    positive(s.control_rate_hz, "control_rate_hz", allow_zero=True)
    s.simulation.check("simulation")
    return s


def prefix(c: ControlLaw) -> str:
    """What the logs and metrics of controller ``c`` are prefixed with."""
    return f"{c.name}_" if c.name else ""
