"""Flight computers: the on-board side of each experiment (estimator, controller,
allocation) as one subdiagram whose inputs are a station's measurement ports and the
reference, and whose outputs are the commands the station takes."""

from dqdrake.flight.chaser import (
    DqMekfEstimator,
    DqMekfFlightComputer,
    HeldPoseFlightComputer,
    TruthFlightComputer,
    connect_chaser_loop,
)
from dqdrake.flight.platform import (
    CONTROL_PERIOD,
    DqMekfImuEstimator,
    ImuDirect,
    PlatformControlLaw,
    PlatformController,
    PlatformFlightComputer,
    PlatformNavigation,
    QMekfEstimator,
    ThrusterActuation,
    VscmgActuation,
    connect_by_name,
    connect_platform_loop,
)
from dqdrake.flight.quadrotor import QuadrotorFlightComputer

__all__ = [
    "CONTROL_PERIOD",
    "DqMekfEstimator",
    "DqMekfFlightComputer",
    "DqMekfImuEstimator",
    "HeldPoseFlightComputer",
    "ImuDirect",
    "PlatformControlLaw",
    "PlatformController",
    "PlatformFlightComputer",
    "PlatformNavigation",
    "QMekfEstimator",
    "QuadrotorFlightComputer",
    "ThrusterActuation",
    "TruthFlightComputer",
    "VscmgActuation",
    "connect_by_name",
    "connect_chaser_loop",
    "connect_platform_loop",
]
