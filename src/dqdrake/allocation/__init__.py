"""Actuator allocation (seed §6.3-§6.5): VSCMG steering, the thruster LP, PWM + Schmitt."""

from dqdrake.allocation.allocator_systems import ThrusterAllocator, VscmgAllocator
from dqdrake.allocation.pwm import PwmSchmitt
from dqdrake.allocation.thruster_lp import LpResult, ThrusterLp, allocation_matrix
from dqdrake.allocation.vscmg import Allocation, Cluster, VscmgAllocationConfig, allocate

__all__ = [
    "Allocation",
    "Cluster",
    "LpResult",
    "PwmSchmitt",
    "ThrusterAllocator",
    "ThrusterLp",
    "VscmgAllocationConfig",
    "VscmgAllocator",
    "allocate",
    "allocation_matrix",
]
