"""The chaser in Earth orbit: a free-body MultibodyPlant with dual-quaternion ports, the
orbital environment, the target and desired frames, and the chaser station."""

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
    "Ellipse",
    "FreeBodyDualQuaternionState",
    "OrbitalElements",
    "OrbitalEnvironment",
    "OrbitalEnvironmentConfig",
    "OrbitalReference",
    "RelativeInitialState",
    "RigidBody",
    "TargetReference",
    "TriangleWaveIdentification",
    "dq_to_free_body_state",
    "free_body_state_to_dq",
]
