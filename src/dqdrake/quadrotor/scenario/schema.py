"""The ``kind: quadrotor`` scenario file (the second seed): the vehicle, its initial state, a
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

from dqdrake.config import ConfigError, identifier, positive, vector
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

    def check(self, path: str = "reference.steps[0]") -> None:
        """Raise ConfigError naming ``<path>.position`` unless it is 3 finite numbers; makes
        it a numpy array."""
        self.position = vector(self.position, 3, f"{path}.position")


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

    def check(self, path: str = "reference") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid (the steps
        in increasing time, after t = 0); makes the arrays numpy."""
        self.position_0 = vector(self.position_0, 3, f"{path}.position_0")
        positive(self.tolerance_m, f"{path}.tolerance_m")
        positive(self.altitude_tolerance_m, f"{path}.altitude_tolerance_m")
        previous = 0.0
        for i, step in enumerate(self.steps):
            step.check(f"{path}.steps[{i}]")
            if not step.time > previous:
                raise ConfigError(
                    f"{path}.steps[{i}].time must be after {previous} s (steps in increasing "
                    f"time, after t = 0), got {step.time}"
                )
            previous = step.time


@dc.dataclass
class AccelerationTarget:
    """A constant target acceleration [x'', y'', z''] (m/s^2, in I) and heading: Q_d of
    Eqs. (21)-(24) is constant; no position feedback. Metrics on the error angle use
    ``threshold_deg`` (the "error < 1 deg" of the eigenaxis claim)."""

    acceleration: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    yaw_deg: float = 0.0
    threshold_deg: float = 1.0

    def check(self, path: str = "reference") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; makes the
        acceleration a numpy array."""
        self.acceleration = vector(self.acceleration, 3, f"{path}.acceleration")
        positive(self.threshold_deg, f"{path}.threshold_deg")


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


def validate(s: QuadrotorScenario) -> QuadrotorScenario:
    """Check every section (each one's ``check``) and what ties them together (ConfigError
    naming the field); arrays become numpy, quaternions unit."""
    s.check_header(start_time_allowed=False)
    s.vehicle.check("vehicle")
    s.initial_state.check("initial_state")
    try:
        initial_rotor_speed(s.vehicle, s.initial_state)
    except ValueError as error:
        raise ConfigError(str(error)) from None
    s.reference.check("reference")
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
        c.check(where)
    positive(s.control_rate_hz, "control_rate_hz", allow_zero=True)
    s.simulation.check("simulation")
    return s


def prefix(c: ControlLaw) -> str:
    """What the logs and metrics of controller ``c`` are prefixed with."""
    return f"{c.name}_" if c.name else ""
