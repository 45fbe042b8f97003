"""Reference motions: a desired frame D whose pose q_DI integrates a dual velocity profile."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from dqdrake.dynamics import pose_derivative


class DualVelocityProfile(Protocol):
    """w^D_{D/I}(t) and its time derivative, six-vectors [omega, v] in D coordinates."""

    def dual_velocity(self, t: float) -> np.ndarray: ...

    def dual_acceleration(self, t: float) -> np.ndarray: ...


@dataclass(frozen=True)
class SinusoidalDualVelocity:
    """w^D_{D/I}(t): omega_i = A_i cos(2 pi f_i t + phi_i), v_i likewise (§3.3.1).

    Amplitudes in rad/s and m/s, frequencies in Hz, phases in radians; each a 3-vector.
    """

    omega_amplitude: np.ndarray
    omega_frequency: np.ndarray
    omega_phase: np.ndarray
    v_amplitude: np.ndarray
    v_frequency: np.ndarray
    v_phase: np.ndarray

    def _parts(self):
        amplitude = np.concatenate((self.omega_amplitude, self.v_amplitude))
        rate = 2.0 * np.pi * np.concatenate((self.omega_frequency, self.v_frequency))
        phase = np.concatenate((self.omega_phase, self.v_phase))
        return amplitude, rate, phase

    def dual_velocity(self, t: float) -> np.ndarray:
        """w^D_{D/I}(t) = [omega^D_{D/I}, v^D_{D/I}]."""
        amplitude, rate, phase = self._parts()
        return amplitude * np.cos(rate * t + phase)

    def dual_acceleration(self, t: float) -> np.ndarray:
        """d/dt w^D_{D/I}(t), the derivative of the D-frame components."""
        amplitude, rate, phase = self._parts()
        return -amplitude * rate * np.sin(rate * t + phase)


class DualVelocityReference(LeafSystem):
    """Integrates dq_DI/dt = 1/2 q_DI w^D_{D/I}(t) (Eq. 51) for a given dual velocity profile.

    .. pydrake_system::

        name: DualVelocityReference
        output_ports:
        - pose
        - dual_velocity
        - dual_acceleration

    ``pose`` is q_DI (8, continuous state), ``dual_velocity`` is w^D_{D/I} (6) and
    ``dual_acceleration`` its time derivative (6); the last two depend on time only. ``profile``
    is any :class:`DualVelocityProfile`.
    """

    def __init__(self, profile: DualVelocityProfile, q_DI_0: np.ndarray) -> None:
        super().__init__()
        self._profile = profile
        self.DeclareContinuousState(BasicVector(np.asarray(q_DI_0, dtype=float)))
        self.DeclareStateOutputPort("pose", ContinuousStateIndex(0))
        self.DeclareVectorOutputPort(
            "dual_velocity",
            6,
            lambda context, out: out.SetFromVector(profile.dual_velocity(context.get_time())),
            prerequisites_of_calc={self.time_ticket()},
        )
        self.DeclareVectorOutputPort(
            "dual_acceleration",
            6,
            lambda context, out: out.SetFromVector(profile.dual_acceleration(context.get_time())),
            prerequisites_of_calc={self.time_ticket()},
        )

    def DoCalcTimeDerivatives(self, context, derivatives) -> None:
        q_DI = context.get_continuous_state_vector().CopyToVector()
        w_DI_D = self._profile.dual_velocity(context.get_time())
        derivatives.get_mutable_vector().SetFromVector(pose_derivative(q_DI, w_DI_D))
