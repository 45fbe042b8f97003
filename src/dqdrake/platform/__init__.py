"""The ASTROS 5-DOF air-bearing platform (seed §6.1-§6.2): its parameters, the MultibodyPlant
in three configurations, the actuators around it, and the hardware station (plant, actuators,
every sensor) an on-board computer (:mod:`dqdrake.flight`) drives."""

from dqdrake.platform.actuators import FloorConfig, ServoGains, ValveFault
from dqdrake.platform.initial_state import PlatformInitialState, check_initial_state
from dqdrake.platform.parameters import PlatformParameters, validate_parameters
from dqdrake.platform.plant import CONFIGURATIONS, N_VSCMG, PlatformModel, make_platform_plant
from dqdrake.platform.platform_system import (
    INTEGRATIONS,
    PlatformKinematics,
    PlatformPlant,
    add_platform_visualizer,
    wheel_over_speed,
)
from dqdrake.platform.station import (
    PlatformSensorsConfig,
    PlatformStation,
    RelativePose,
    connect_unused_commands,
)

__all__ = [
    "CONFIGURATIONS",
    "INTEGRATIONS",
    "N_VSCMG",
    "FloorConfig",
    "PlatformInitialState",
    "PlatformKinematics",
    "PlatformModel",
    "PlatformParameters",
    "PlatformPlant",
    "PlatformSensorsConfig",
    "PlatformStation",
    "RelativePose",
    "ServoGains",
    "ValveFault",
    "add_platform_visualizer",
    "check_initial_state",
    "connect_unused_commands",
    "make_platform_plant",
    "validate_parameters",
    "wheel_over_speed",
]
