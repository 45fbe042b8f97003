"""The chaser in Earth orbit (seed Chapters 3-5): everything specific to it.

A free-body MultibodyPlant with dual-quaternion ports, the orbital environment, the target and
desired frames and references, the chaser station, the flight computers (truth, held pose,
DQ-MEKF) flying the control laws of :mod:`dqdrake.control`, the linear analysis of a closed
loop, and the scenario kind (:mod:`~dqdrake.orbit.scenario`, ``kind: orbit``), which also
holds the deep-space rigid body of §3.3.1."""

from dqdrake.orbit.chaser_plant import (
    BodyDualForceToSpatialForce,
    ChaserPlant,
    FreeBodyDualQuaternionState,
    RigidBody,
    dq_to_free_body_state,
    free_body_state_to_dq,
)
from dqdrake.orbit.elements import GEO, MOLNIYA, ORBITS, OrbitalElements
from dqdrake.orbit.environment_system import OrbitalEnvironment, OrbitalEnvironmentConfig
from dqdrake.orbit.flight_computer import (
    DqMekfEstimator,
    DqMekfFlightComputer,
    HeldPoseFlightComputer,
    TruthFlightComputer,
    connect_chaser_loop,
)
from dqdrake.orbit.inertial_from_relative import InertialFromRelative
from dqdrake.orbit.station import ChaserStation, RelativeInitialState
from dqdrake.orbit.target_reference import (
    ApproachCircumnavigateDock,
    Ellipse,
    OrbitalReference,
    TargetReference,
    TriangleWaveIdentification,
)

__all__ = [
    "GEO",
    "MOLNIYA",
    "ORBITS",
    "ApproachCircumnavigateDock",
    "BodyDualForceToSpatialForce",
    "ChaserPlant",
    "ChaserStation",
    "DqMekfEstimator",
    "DqMekfFlightComputer",
    "Ellipse",
    "FreeBodyDualQuaternionState",
    "HeldPoseFlightComputer",
    "InertialFromRelative",
    "OrbitalElements",
    "OrbitalEnvironment",
    "OrbitalEnvironmentConfig",
    "OrbitalReference",
    "RelativeInitialState",
    "RigidBody",
    "TargetReference",
    "TriangleWaveIdentification",
    "TruthFlightComputer",
    "connect_chaser_loop",
    "dq_to_free_body_state",
    "free_body_state_to_dq",
]
