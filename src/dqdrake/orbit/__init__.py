"""The chaser in Earth orbit: a free-body MultibodyPlant with dual-quaternion ports."""

from dqdrake.orbit.chaser_plant import (
    BodyDualForceToSpatialForce,
    ChaserPlant,
    FreeBodyDualQuaternionState,
    dq_to_free_body_state,
    free_body_state_to_dq,
)

__all__ = [
    "BodyDualForceToSpatialForce",
    "ChaserPlant",
    "FreeBodyDualQuaternionState",
    "dq_to_free_body_state",
    "free_body_state_to_dq",
]
