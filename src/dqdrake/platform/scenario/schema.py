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

from dqdrake.config import ConfigError, one_of, positive, vector, windows
from dqdrake.control import InertiaFree
from dqdrake.platform.allocation import ThrusterAllocation, VscmgAllocation
from dqdrake.platform.control_law import platform_law
from dqdrake.platform.floor import FloorConfig
from dqdrake.platform.initial_state import PlatformInitialState
from dqdrake.platform.multibody import CONFIGURATIONS
from dqdrake.platform.navigation import (
    DqMekfImuEstimator,
    DqUkfImuEstimator,
    ImuDirect,
    QMekfEstimator,
)
from dqdrake.platform.parameters import PlatformParameters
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
    estimator: Union[ImuDirect, QMekfEstimator, DqMekfImuEstimator, DqUkfImuEstimator] = dc.field(  # noqa: UP007
        default_factory=ImuDirect
    )
    controller: InertiaFree = dc.field(default_factory=platform_law)
    # When the flight computer switches the controller on [s]: no command before (the filter
    # converges first), the adaptation frozen.
    controller_on_after: float = 0.0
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


def validate_platform(s: PlatformScenario) -> PlatformScenario:
    """Check every section (each model's config checks itself), then what ties sections
    together; arrays become numpy; errors name the field."""
    s.check_header()
    one_of(s.configuration, CONFIGURATIONS, "configuration")
    s.platform.check("platform")
    s.initial_state.check(s.configuration, "initial_state")
    s.reference.check("reference")
    s.sensors.check("sensors")
    s.estimator.check("estimator")
    s.controller.check("controller")
    for name in ("model_gravity", "model_j2", "model_gravity_gradient"):
        if getattr(s.controller, name):
            raise ConfigError(
                f"controller.{name} must be false on the platform (no orbit: the floor's "
                "gravity acts through its slope, see floor)"
            )
    positive(s.controller_on_after, "controller_on_after", allow_zero=True)
    s.actuators.check("actuators")
    if isinstance(s.actuators, VscmgAllocation):
        # Compared in rad/s, as the command shaper compares the pulses it receives.
        low, high = s.platform.gimbal_rate_deadzone, s.platform.gimbal_rate_limit
        rate = s.actuators.deadzone_compensation_deg_s
        if rate != 0.0 and not low <= np.radians(rate) <= high:
            raise ConfigError(
                f"actuators.deadzone_compensation_deg_s must be 0 (off) or between the gimbal "
                f"deadzone {np.degrees(low):g} and rate limit {np.degrees(high):g} deg/s "
                f"(pulses outside are lost or clipped), got {rate}"
            )
    s.floor.check("floor")
    s.thruster_health = vector(s.thruster_health, 12, "thruster_health")
    if np.any(s.thruster_health < 0.0):
        raise ConfigError("thruster_health must be non-negative (0: a failed thruster)")
    s.transients = windows(s.transients, "transients")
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
