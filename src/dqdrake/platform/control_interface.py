"""The inertia-free controller's interface to the platform (seed §6.6).

The 6-DOF law of Eq. (158) sees a platform that cannot leave the floor: the third coordinates of
r^I_CR/OI and v^I_CR/I (here; the references are planar already) are zeroed before the law, and
its force is turned into the allocators' command u = [f^I_c,1, f^I_c,2, tau^S_c] (Eq. 240) with
the third inertial force coordinate zeroed (5-DOF, (2+1)-DOF) or the whole force zeroed
(3-DOF). Before ``on_after`` the controller is off: the command is zero.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context

import dqdrake.compiled as compiled
from dqdrake.algebra import (
    dq_from_pose,
    dq_translation_in_parent,
    quat_to_rotation,
)
from dqdrake.algebra.any_scalar import clip_float
from dqdrake.algebra.dual_quaternion import dq_from_parent_position
from dqdrake.algebra.quaternion import hamilton_product, rotation_rows
from dqdrake.compiled import kernel
from dqdrake.compiled.lapack import gemv
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

PLANAR = np.diag([1.0, 1.0, 0.0])


def planar_pose(q_SI: np.ndarray) -> np.ndarray:
    """§6.6: the pose with the third coordinate of r^I_CR/OI zeroed."""
    if compiled.ENABLED and q_SI.dtype == float:
        return _planar_pose(q_SI)
    q = q_SI[:4]
    return dq_from_pose(q, r_I=PLANAR @ dq_translation_in_parent(q_SI))


def planar_dual_velocity(q_SI: np.ndarray, w_S: np.ndarray) -> np.ndarray:
    """§6.6: the dual velocity with the third coordinate of v^I_CR/I zeroed
    (v^S = R_S<-I diag(1, 1, 0) R_I<-S v^S)."""
    if compiled.ENABLED and q_SI.dtype == float and w_S.dtype == float:
        return _planar_dual_velocity(q_SI, w_S)
    R_IS = quat_to_rotation(q_SI[:4])
    return np.concatenate((w_S[:3], R_IS.T @ (PLANAR @ (R_IS @ w_S[3:]))))


@kernel
def _planar_pose(q_SI):
    """planar_pose's arithmetic, compiled (PLANAR r by numpy's dgemv)."""
    a0, a1, a2, a3, b0, b1, b2, b3 = q_SI
    d = hamilton_product(b0, b1, b2, b3, a0, -a1, -a2, -a3)  # dq_translation_in_parent
    r = gemv(1.0, PLANAR.T, np.array((2.0 * d[1], 2.0 * d[2], 2.0 * d[3])), 0.0, np.empty(3),
             True)  # fmt: skip
    return np.array(dq_from_parent_position(a0, a1, a2, a3, r[0], r[1], r[2]))


@kernel
def _planar_dual_velocity(q_SI, w_S):
    """planar_dual_velocity's arithmetic, compiled (numpy's dgemv for each product)."""
    R_IS = np.array(rotation_rows(q_SI[0], q_SI[1], q_SI[2], q_SI[3]))
    v_I = gemv(1.0, R_IS.T, w_S[3:].copy(), 0.0, np.empty(3), True)
    v_I = gemv(1.0, PLANAR.T, v_I, 0.0, np.empty(3), True)
    out = np.empty(6)
    out[:3] = w_S[:3]
    gemv(1.0, R_IS.T, v_I, 0.0, out[3:])
    return out


def allocation_command(
    f_c: np.ndarray, q_SI: np.ndarray, configuration: str, on: bool
) -> np.ndarray:
    """u = [f^I_c,1, f^I_c,2, tau^S_c] (5) from the law's f^S_c = [f^S, tau^S] (6) (§6.6)."""
    if not on:
        return np.zeros(5)
    if configuration == "3dof":
        return np.concatenate((np.zeros(2), f_c[3:]))
    if compiled.ENABLED and f_c.dtype == float and q_SI.dtype == float:
        return _allocation_command(f_c, q_SI)
    f_I = quat_to_rotation(q_SI[:4]) @ f_c[:3]
    return np.concatenate((f_I[:2], f_c[3:]))


@kernel
def _allocation_command(f_c, q_SI):
    """allocation_command's arithmetic when on and not 3-DOF, compiled (numpy's dgemv)."""
    R_IS = np.array(rotation_rows(q_SI[0], q_SI[1], q_SI[2], q_SI[3]))
    f_I = gemv(1.0, R_IS.T, f_c[:3].copy(), 0.0, np.empty(3), True)
    u = np.empty(5)
    u[:2], u[2:] = f_I[:2], f_c[3:]
    return u


class PlanarPoseEstimate(LeanLeafSystem):
    """The controller's view of the platform's pose and velocity (§6.6).

    .. pydrake_system::

        name: PlanarPoseEstimate
        input_ports:
        - pose
        - dual_velocity
        output_ports:
        - pose
        - dual_velocity

    ``pose`` q_SI (8) and ``dual_velocity`` w^S_S/I (6) in; the same with the third
    coordinates of r^I_CR/OI and v^I_CR/I zeroed out.
    """

    def __init__(self) -> None:
        super().__init__()
        self._q = self.DeclareVectorInputPort("pose", 8)
        self._w = self.DeclareVectorInputPort("dual_velocity", 6)
        inputs = {self._q.ticket(), self._w.ticket()}
        self.DeclareVectorOutputPort(
            "pose",
            8,
            lambda context, out: out.SetFromVector(planar_pose(self._q.Eval(context))),
            prerequisites_of_calc={self._q.ticket()},
        )
        self.DeclareVectorOutputPort(
            "dual_velocity",
            6,
            lambda context, out: out.SetFromVector(
                planar_dual_velocity(self._q.Eval(context), self._w.Eval(context))
            ),
            prerequisites_of_calc=inputs,
        )


class AllocationCommand(LeanLeafSystem):
    """The law's dual force as the allocators' command (§6.6, Eq. 240).

    .. pydrake_system::

        name: AllocationCommand
        input_ports:
        - dual_force
        - q_SI
        output_ports:
        - force_torque_command
        - torque_command

    ``dual_force`` f^S_c = [f, tau] (6), ``q_SI`` the on-board attitude estimate (4).
    ``force_torque_command`` u = [f^I_c,1, f^I_c,2, tau^S_c] (5) for the thruster LP,
    ``torque_command`` tau^S_c (3) for the VSCMGs; both zero before ``on_after`` [s].
    ``configuration``: "3dof" (f_c = 0), "5dof" or "2+1dof" (the third coordinate of f^I_c
    zeroed; the (2+1)-DOF torque rule is the allocators').
    """

    def __init__(self, configuration: str, on_after: float = 0.0) -> None:
        super().__init__()
        self._configuration, self._on_after = configuration, float(on_after)
        self._f = self.DeclareVectorInputPort("dual_force", 6)
        self._q = self.DeclareVectorInputPort("q_SI", 4)
        depends = {self._f.ticket(), self._q.ticket(), self.time_ticket()}
        self.DeclareVectorOutputPort(
            "force_torque_command", 5, self._calc_u, prerequisites_of_calc=depends
        )
        self.DeclareVectorOutputPort(
            "torque_command",
            3,
            lambda context, out: out.SetFromVector(self._u(context)[2:]),
            prerequisites_of_calc=depends,
        )

    def _u(self, context: Context) -> np.ndarray:
        on = context.get_time() >= self._on_after
        if not on:
            return np.zeros(5)
        return allocation_command(self._f.Eval(context), self._q.Eval(context),
                                  self._configuration, on)  # fmt: skip

    def _calc_u(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(self._u(context))


def spin_up_acceleration(Omega: np.ndarray, target: np.ndarray, a_max: float, tau: float):
    """Wheel accelerations that bring Omega to ``target`` at up to ``a_max`` [rad/s^2], the
    last stretch as a first-order approach of time constant ``tau`` (no overshoot): numpy's
    clip of (target - Omega) / tau, on Python floats (a continuous plant evaluates it at every
    derivative evaluation)."""
    Omega, target = np.asarray(Omega, float).tolist(), np.asarray(target, float).tolist()
    return np.array(
        [clip_float((w_t - w) / tau, -a_max, a_max) for w, w_t in zip(Omega, target, strict=True)]
    )


class WheelSpinUp(LeanLeafSystem):
    """§6.7.2: before ``until`` [s] the gimbals hold still and the wheels spin up to
    ``Omega_target`` (rad/s per unit; 0 for a unit that is off); afterwards the steering
    commands pass through.

    .. pydrake_system::

        name: WheelSpinUp
        input_ports:
        - gimbal_rate_command
        - wheel_acceleration_command
        - Omega
        output_ports:
        - gimbal_rate_command
        - wheel_acceleration_command

    ``Omega``: the measured wheel speeds (4). ``acceleration``: the spin-up rate [rad/s^2].
    """

    def __init__(self, until: float, Omega_target, acceleration: float, tau: float = 0.5):
        super().__init__()
        self._until, self._target = float(until), np.asarray(Omega_target, float)
        self._a, self._tau = float(acceleration), float(tau)
        self._rate = self.DeclareVectorInputPort("gimbal_rate_command", 4)
        self._accel = self.DeclareVectorInputPort("wheel_acceleration_command", 4)
        self._Omega = self.DeclareVectorInputPort("Omega", 4)
        self.DeclareVectorOutputPort(
            "gimbal_rate_command",
            4,
            self._calc_rate,
            prerequisites_of_calc={self.time_ticket(), self._rate.ticket()},
        )
        self.DeclareVectorOutputPort(
            "wheel_acceleration_command",
            4,
            self._calc_accel,
            prerequisites_of_calc={self.time_ticket(), self._accel.ticket(), self._Omega.ticket()},
        )

    def _spinning_up(self, context: Context) -> bool:
        return context.get_time() < self._until

    def _calc_rate(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(np.zeros(4) if self._spinning_up(context) else self._rate.Eval(context))

    def _calc_accel(self, context: Context, out: BasicVector) -> None:
        if self._spinning_up(context):
            a = spin_up_acceleration(self._Omega.Eval(context), self._target, self._a, self._tau)
        else:
            a = self._accel.Eval(context)
        out.SetFromVector(a)
