"""Flight computers: the on-board side of each experiment (estimator, controller,
allocation) as one subdiagram whose inputs are a station's measurement ports and the
reference, and whose outputs are the commands the station takes."""

from dqdrake.flight.chaser import (
    DqMekfEstimator,
    DqMekfFlightComputer,
    HeldPoseFlightComputer,
    TruthFlightComputer,
)
from dqdrake.flight.quadrotor import QuadrotorFlightComputer

__all__ = [
    "DqMekfEstimator",
    "DqMekfFlightComputer",
    "HeldPoseFlightComputer",
    "QuadrotorFlightComputer",
    "TruthFlightComputer",
]
