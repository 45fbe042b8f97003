"""The ASTROS 5-DOF air-bearing platform (seed Chapter 6): everything specific to it.

The truth side: its parameters, the MultibodyPlant in three configurations, the actuators and
the floor around it, its sensors, and the hardware station (plant, actuators, every sensor).
The on-board side: navigation, the control law, the actuation (:mod:`~dqdrake.platform.allocation`:
VSCMG steering, thruster LP, PWM/Schmitt, plume keep-out) and the flight computer that wires
them. Its references, the mass-balancing procedure (:mod:`~dqdrake.platform.balancing`) and
its scenario kinds (:mod:`~dqdrake.platform.scenario`, ``kind: platform``; ``kind: balancing``).
"""

from dqdrake.platform.actuation import ThrusterActuation, VscmgActuation
from dqdrake.platform.actuators import ServoGains, ValveFault
from dqdrake.platform.control_interface import AllocationCommand, PlanarPoseEstimate, WheelSpinUp
from dqdrake.platform.control_law import PlatformControlLaw, platform_law
from dqdrake.platform.euler_reference import EulerAttitudeReference, EulerSinusoid
from dqdrake.platform.flight_computer import PlatformFlightComputer, connect_platform_loop
from dqdrake.platform.floor import FloorConfig
from dqdrake.platform.initial_state import PlatformInitialState
from dqdrake.platform.multibody import CONFIGURATIONS, N_VSCMG, PlatformModel, make_platform_plant
from dqdrake.platform.navigation import (
    DqMekfImuEstimator,
    DqUkfImuEstimator,
    ImuDirect,
    PlatformNavigation,
    QMekfEstimator,
)
from dqdrake.platform.on_board import CONTROL_PERIOD, connect_by_name
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.platform.plant import (
    INTEGRATIONS,
    PlatformKinematics,
    PlatformPlant,
    add_platform_visualizer,
    wheel_over_speed,
)
from dqdrake.platform.reference import (
    EulerSinusoidReference,
    FivePhasePoseReference,
    PlatformReference,
    SteppedAttitude,
)
from dqdrake.platform.sensors import (
    BiasedSensor,
    CrossbowImu,
    ImuConfig,
    butterworth,
    gimbal_encoders,
    hall_sensors,
    rate_gyros,
    vicon,
    vision,
)
from dqdrake.platform.station import (
    PlatformSensorsConfig,
    PlatformStation,
    RelativePose,
    connect_unused_commands,
)

__all__ = [
    "CONFIGURATIONS",
    "CONTROL_PERIOD",
    "INTEGRATIONS",
    "N_VSCMG",
    "AllocationCommand",
    "BiasedSensor",
    "CrossbowImu",
    "DqMekfImuEstimator",
    "DqUkfImuEstimator",
    "EulerAttitudeReference",
    "EulerSinusoid",
    "EulerSinusoidReference",
    "FivePhasePoseReference",
    "FloorConfig",
    "ImuConfig",
    "ImuDirect",
    "PlanarPoseEstimate",
    "PlatformControlLaw",
    "PlatformFlightComputer",
    "PlatformInitialState",
    "PlatformKinematics",
    "PlatformModel",
    "PlatformNavigation",
    "PlatformParameters",
    "PlatformPlant",
    "PlatformReference",
    "PlatformSensorsConfig",
    "PlatformStation",
    "QMekfEstimator",
    "RelativePose",
    "ServoGains",
    "SteppedAttitude",
    "ThrusterActuation",
    "ValveFault",
    "VscmgActuation",
    "WheelSpinUp",
    "add_platform_visualizer",
    "butterworth",
    "connect_by_name",
    "connect_platform_loop",
    "connect_unused_commands",
    "gimbal_encoders",
    "hall_sensors",
    "make_platform_plant",
    "platform_law",
    "rate_gyros",
    "vicon",
    "vision",
    "wheel_over_speed",
]
