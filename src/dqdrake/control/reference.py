"""Reference motions: a desired frame D whose pose q_DI integrates a dual velocity profile.

:class:`SinusoidalReference` is the configuration of the sinusoidal reference (a scenario's
``reference: !SinusoidalReference`` or a filter bench's ``truth:`` section); this module is
loaded by ``yaml_load_typed``, so its annotations are real types (no postponed evaluation).
"""

import dataclasses as dc
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, ContinuousStateIndex, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from dqdrake.algebra import dq_from_pose
from dqdrake.config import ConfigError, unit_quaternion, vector
from dqdrake.dynamics import pose_derivative
from dqdrake.systems.lean_leaf_system import LeanLeafSystem_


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


def _zeros3() -> np.ndarray:
    return np.zeros(3)


@dc.dataclass
class SinusoidalReference:
    """Desired frame D: q_DI(0), r^I_{D/I}(0) [m] and w^D_{D/I}(t) = A cos(2 pi f t + phase)
    per component (amplitudes in rad/s and m/s, frequencies in Hz, phases in degrees)."""

    q_DI_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_DI_I_0: np.ndarray = dc.field(default_factory=_zeros3)
    omega_amplitude: np.ndarray = dc.field(default_factory=_zeros3)
    omega_frequency_hz: np.ndarray = dc.field(default_factory=_zeros3)
    omega_phase_deg: np.ndarray = dc.field(default_factory=_zeros3)
    v_amplitude: np.ndarray = dc.field(default_factory=_zeros3)
    v_frequency_hz: np.ndarray = dc.field(default_factory=_zeros3)
    v_phase_deg: np.ndarray = dc.field(default_factory=_zeros3)

    def profile(self) -> SinusoidalDualVelocity:
        """The dual velocity profile w^D_{D/I}(t) (phases in radians)."""
        return SinusoidalDualVelocity(
            omega_amplitude=self.omega_amplitude,
            omega_frequency=self.omega_frequency_hz,
            omega_phase=np.radians(self.omega_phase_deg),
            v_amplitude=self.v_amplitude,
            v_frequency=self.v_frequency_hz,
            v_phase=np.radians(self.v_phase_deg),
        )

    def initial_pose(self) -> np.ndarray:
        """q_DI(0) (8, Eq. 44)."""
        return dq_from_pose(self.q_DI_0, r_I=self.r_DI_I_0)

    def check(self, path: str = "reference") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid (arrays of
        3, frequencies non-negative, q_DI_0 unit); makes the arrays numpy and q_DI_0 unit."""
        self.q_DI_0 = unit_quaternion(self.q_DI_0, f"{path}.q_DI_0")
        for field in dc.fields(self):
            if field.name != "q_DI_0":
                value = vector(getattr(self, field.name), 3, f"{path}.{field.name}")
                setattr(self, field.name, value)
        for field in ("omega_frequency_hz", "v_frequency_hz"):
            if np.any(getattr(self, field) < 0.0):
                raise ConfigError(f"{path}.{field} must be non-negative")


@TemplateSystem.define("DualVelocityReference_", T_list=(float, AutoDiffXd))
def DualVelocityReference_(T):
    class Impl(LeanLeafSystem_[T]):
        """Integrates dq_DI/dt = 1/2 q_DI w^D_{D/I}(t) (Eq. 51) for a given dual velocity
        profile.

        .. pydrake_system::

            name: DualVelocityReference
            output_ports:
            - pose
            - dual_velocity
            - dual_acceleration

        ``pose`` is q_DI (8, continuous state), ``dual_velocity`` is w^D_{D/I} (6) and
        ``dual_acceleration`` its time derivative (6); the last two depend on time only.
        ``profile`` is any :class:`DualVelocityProfile`; scalar types float and AutoDiffXd
        (the profile is then evaluated at an AutoDiffXd time, which
        :class:`SinusoidalDualVelocity` takes).
        """

        def _construct(
            self, profile: DualVelocityProfile, q_DI_0: np.ndarray, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._profile = profile
            self._q_DI_0 = np.asarray(q_DI_0, dtype=float)
            self.DeclareContinuousState(BasicVector_[T](self._q_DI_0))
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
                lambda context, out: out.SetFromVector(
                    profile.dual_acceleration(context.get_time())
                ),
                prerequisites_of_calc={self.time_ticket()},
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(self, other._profile, other._q_DI_0, converter=converter)

        def DoCalcTimeDerivatives(self, context, derivatives) -> None:
            q_DI = context.get_continuous_state_vector().CopyToVector()
            w_DI_D = self._profile.dual_velocity(context.get_time())
            derivatives.get_mutable_vector().SetFromVector(pose_derivative(q_DI, w_DI_D))

        @classmethod
        def from_config(cls, config: SinusoidalReference):
            """The sinusoidal reference of a checked :class:`SinusoidalReference`."""
            return cls(config.profile(), config.initial_pose())

    return Impl


DualVelocityReference = DualVelocityReference_[None]
DualVelocityReference.__qualname__ = "DualVelocityReference"  # as graphs show it
