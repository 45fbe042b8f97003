"""The schema of ``kind: balancing`` scenarios: automatic mass balancing of the ASTROS upper
stage on the 3-DOF platform (:mod:`dqdrake.platform.balancing.procedure`).

Sections: ``platform`` (PlatformParameters, with ``balance_mass`` > 0 and ``r_s_CR_S`` the
offset before balancing), ``initial_state`` (PlatformInitialState), ``sensors``
(PlatformSensorsConfig: the IMU, the rate gyros, the encoders, the Hall sensors) and
``balancing`` (BalancingProcedure). (No ``from __future__ import annotations`` here:
``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc
from typing import Optional

from dqdrake.config import ConfigError, one_of, positive
from dqdrake.platform.balancing.procedure import BalancingProcedure
from dqdrake.platform.initial_state import PlatformInitialState
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.platform.plant import INTEGRATIONS
from dqdrake.platform.station import PlatformSensorsConfig
from dqdrake.scenario.header import ScenarioHeader
from dqdrake.scenario.simulation_config import Simulation

REQUIRED_KEYS = ("kind", "name", "platform", "initial_state", "balancing", "simulation")


@dc.dataclass
class BalancingScenario(ScenarioHeader):
    """Automatic mass balancing on the 3-DOF platform (``kind: balancing``)."""

    kind: str = "balancing"
    configuration: str = "3dof"
    platform: PlatformParameters = dc.field(default_factory=PlatformParameters)
    initial_state: PlatformInitialState = dc.field(default_factory=PlatformInitialState)
    sensors: PlatformSensorsConfig = dc.field(default_factory=PlatformSensorsConfig)
    balancing: BalancingProcedure = dc.field(default_factory=BalancingProcedure)
    plant_time_step: float = 1e-3
    plant_integration: str = "discrete"
    simulation: Simulation = dc.field(default_factory=Simulation)
    notes: Optional[str] = None  # noqa: UP045


def validate_balancing(s: BalancingScenario) -> BalancingScenario:
    """Check every section (each model's config checks itself), then what ties them together;
    arrays become numpy; errors name the field."""
    s.check_header()
    if s.configuration != "3dof":
        raise ConfigError(
            f"configuration must be 3dof (balancing turns the upper stage about CR with the "
            f"lower stage fixed), got {s.configuration!r}"
        )
    s.platform.check("platform")
    if not s.platform.has_balance_masses:
        raise ConfigError("platform.balance_mass must be positive (the slides to balance with)")
    s.initial_state.check(s.configuration, "initial_state")
    s.sensors.check("sensors")
    s.balancing.check("balancing")
    positive(s.start_time, "start_time", allow_zero=True)
    positive(s.plant_time_step, "plant_time_step")
    one_of(s.plant_integration, INTEGRATIONS, "plant_integration")
    s.simulation.check("simulation")
    return s
