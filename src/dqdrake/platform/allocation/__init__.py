"""Actuator allocation (seed §6.3-§6.5): VSCMG steering, the thruster LP, PWM + Schmitt."""

from dqdrake.platform.allocation.allocators import ThrusterAllocator, VscmgAllocator, lp_stop_reason
from dqdrake.platform.allocation.pwm import N_THRUSTERS, PwmSchmitt
from dqdrake.platform.allocation.thruster_lp import (
    POLICIES,
    SOLVERS,
    LpResult,
    ThrusterAllocation,
    ThrusterLp,
    allocation_matrix,
)
from dqdrake.platform.allocation.vscmg import (
    MODES,
    Allocation,
    Cluster,
    VscmgAllocation,
    allocate,
)

__all__ = [
    "MODES",
    "N_THRUSTERS",
    "POLICIES",
    "SOLVERS",
    "Allocation",
    "Cluster",
    "LpResult",
    "PwmSchmitt",
    "ThrusterAllocation",
    "ThrusterAllocator",
    "ThrusterLp",
    "VscmgAllocation",
    "VscmgAllocator",
    "allocate",
    "allocation_matrix",
    "lp_stop_reason",
]
