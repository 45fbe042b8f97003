"""Plume keep-out (the dissertation's future-work item 9): near a target, a thruster whose
exhaust would hit it must not fire.

Thruster i sits at r_i (in S, from CR) and pushes the platform along its unit direction d_i, so
its exhaust leaves along -d_i. Its plume is the cone with its apex at the nozzle,
p_i = r^I_CR/OI + R_I<-S r_i, its axis along e_i = -R_I<-S d_i and half-angle alpha, out to
``range_m``. The target, a point r^I_T, is in the plume when v = r^I_T - p_i has
|v| <= range_m and v . e_i >= |v| cos(alpha). The thruster allocation then gives that thruster
an upper bound of zero (:meth:`dqdrake.platform.allocation.ThrusterLp.solve`'s ``T_upper``).

(No ``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc

import numpy as np

from dqdrake.algebra import quat_to_rotation
from dqdrake.config import ConfigError


@dc.dataclass
class PlumeKeepOut:
    """The target the exhaust must not hit: its position ``target_r_I`` [m] in I, the plumes'
    half-angle [deg] about each exhaust axis and their reach ``range_m`` [m]. ``enforce``
    false leaves the allocation as the seed's (the hits are only measured: the comparison
    run)."""

    target_r_I: np.ndarray = dc.field(default_factory=lambda: np.array([1.8, 2.15, -1.0]))
    half_angle_deg: float = 15.0
    range_m: float = 1.5
    enforce: bool = True

    def check(self, path: str = "actuators.keep_out") -> None:
        """Checks the keep-out's fields; the error names the field."""
        target = np.asarray(self.target_r_I, dtype=float)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ConfigError(
                f"{path}.target_r_I must be 3 finite numbers [m], got {self.target_r_I}"
            )
        self.target_r_I = target
        if not 0.0 < self.half_angle_deg < 90.0:
            raise ConfigError(
                f"{path}.half_angle_deg must be in (0, 90), got {self.half_angle_deg}"
            )
        if not (np.isfinite(self.range_m) and self.range_m > 0.0):
            raise ConfigError(f"{path}.range_m must be positive [m], got {self.range_m}")


def plume_hits(
    r_CR_I: np.ndarray,
    q_SI: np.ndarray,
    positions_S: np.ndarray,
    directions_S: np.ndarray,
    keep_out: PlumeKeepOut,
) -> np.ndarray:
    """Per thruster (12 booleans): whether the target is inside its plume with the platform's
    CR at ``r_CR_I`` and its attitude ``q_SI``."""
    R_IS = quat_to_rotation(np.asarray(q_SI, float) / np.linalg.norm(q_SI))
    nozzles = np.asarray(r_CR_I, float) + np.asarray(positions_S, float) @ R_IS.T
    exhaust = -np.asarray(directions_S, float) @ R_IS.T
    v = np.asarray(keep_out.target_r_I, float) - nozzles
    distance = np.linalg.norm(v, axis=1)
    along = np.einsum("ij,ij->i", v, exhaust)
    cos_alpha = np.cos(np.radians(keep_out.half_angle_deg))
    return (distance <= keep_out.range_m) & (along >= distance * cos_alpha)
