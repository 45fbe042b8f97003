"""A desired attitude given as aerospace 3-2-1 Euler angles that vary sinusoidally (seed
§6.7.1: psi = 30 sin(2 pi t / 100) deg, theta = 0, phi = 5 sin(2 pi t / 50) deg), with the
desired frame's angular velocity and acceleration in closed form."""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, Context

from dqdrake.algebra import dq_from_pose, euler321_to_quat
from dqdrake.compiled import inlinable
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


@dc.dataclass(frozen=True)
class EulerSinusoid:
    """Each angle x(t) = offset + amplitude sin(2 pi t / period + phase) [rad, s]; a zero
    period makes that angle constant at its offset. Order: [psi, theta, phi]."""

    amplitude: np.ndarray = dc.field(default_factory=lambda: np.radians([30.0, 0.0, 5.0]))
    period: np.ndarray = dc.field(default_factory=lambda: np.array([100.0, 0.0, 50.0]))
    phase: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    offset: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))

    def angles(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(angles, their rates, their second derivatives) at t."""
        a, T = np.asarray(self.amplitude, float), np.asarray(self.period, float)
        w = np.divide(2 * np.pi, T, out=np.zeros(3), where=T > 0)
        arg = w * t + self.phase
        x = self.offset + np.where(T > 0, a * np.sin(arg), 0.0)
        return x, a * w * np.cos(arg), -a * w**2 * np.sin(arg)


@inlinable
def body_rates(angles, rates, accelerations) -> tuple[np.ndarray, np.ndarray]:
    """omega^D_D/I and its derivative from 3-2-1 angles [psi, theta, phi] and their rates:
    omega = [phi' - psi' s_theta, theta' c_phi + psi' c_theta s_phi,
    -theta' s_phi + psi' c_theta c_phi], differentiated term by term."""
    _, theta, phi = angles  # the body rates do not depend on the yaw itself
    dpsi, dtheta, dphi = rates
    ddpsi, ddtheta, ddphi = accelerations
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    omega = np.array(
        [dphi - dpsi * st, dtheta * cp + dpsi * ct * sp, -dtheta * sp + dpsi * ct * cp]
    )
    omega_dot = np.array(
        [
            ddphi - ddpsi * st - dpsi * ct * dtheta,
            ddtheta * cp - dtheta * sp * dphi + ddpsi * ct * sp
            - dpsi * st * dtheta * sp + dpsi * ct * cp * dphi,
            -ddtheta * sp - dtheta * cp * dphi + ddpsi * ct * cp
            - dpsi * st * dtheta * cp - dpsi * ct * sp * dphi,
        ]
    )  # fmt: skip
    return omega, omega_dot


class EulerAttitudeReference(LeanLeafSystem):
    """The desired frame D at a fixed position with a 3-2-1 Euler-angle attitude profile.

    .. pydrake_system::

        name: EulerAttitudeReference
        output_ports:
        - pose
        - dual_velocity
        - dual_acceleration

    ``pose`` q_DI (8), ``dual_velocity`` w^D_D/I = [omega, 0] and ``dual_acceleration`` its
    derivative (6 each): the ports of :class:`DualVelocityReference`, in closed form.
    """

    def __init__(self, profile: EulerSinusoid, r_DI_I=(0.0, 0.0, 0.0)) -> None:
        super().__init__()
        self._profile, self._r = profile, np.asarray(r_DI_I, float)
        time = {self.time_ticket()}
        self.DeclareVectorOutputPort("pose", 8, self._calc_pose, prerequisites_of_calc=time)
        self.DeclareVectorOutputPort(
            "dual_velocity", 6, self._calc_velocity, prerequisites_of_calc=time
        )
        self.DeclareVectorOutputPort(
            "dual_acceleration", 6, self._calc_acceleration, prerequisites_of_calc=time
        )

    def _rates(self, context: Context):
        return body_rates(*self._profile.angles(context.get_time()))

    def _calc_pose(self, context: Context, out: BasicVector) -> None:
        psi, theta, phi = self._profile.angles(context.get_time())[0]
        out.SetFromVector(dq_from_pose(euler321_to_quat(psi, theta, phi), r_I=self._r))

    def _calc_velocity(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(np.concatenate((self._rates(context)[0], np.zeros(3))))

    def _calc_acceleration(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(np.concatenate((self._rates(context)[1], np.zeros(3))))
