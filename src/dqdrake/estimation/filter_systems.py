"""The Chapter 4 filters as discrete Drake systems at the filter rate (default 100 Hz).

Every filter is the same shell around a core (``dq_mekf``, ``dq_mekf_imu``, ``dq_ukf``,
``dq_ukf_imu``, ``qv_aekf``, ``sqv_aekf``): at each step t_j it first applies a pose measurement
if one arrived since the last step (sample counter k changed), then propagates over the period
with the velocity or IMU inputs read at t_j. The discrete state after the step is the a priori
estimate for t_j + period, so the outputs at any time t are the estimate for the last step time
at or before t, never one from the future or a stale one: the seed's real-time arrangement of
§4.1.

Measurement ports carry ``[k, z]`` (the guide's measurement ports); ``z`` is either a pose dual
quaternion (8; Eq. 130), an attitude quaternion and a position in I (4 + 3; Eq. 137), or an
attitude quaternion alone (4; the Q-MEKF).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context

import dqdrake.compiled as compiled
import dqdrake.estimation.dq_mekf as dq_mekf
import dqdrake.estimation.dq_mekf_imu as dq_mekf_imu
import dqdrake.estimation.dq_ukf as dq_ukf
import dqdrake.estimation.dq_ukf_imu as dq_ukf_imu
import dqdrake.estimation.q_mekf as q_mekf
import dqdrake.estimation.qv_aekf as qv_aekf
import dqdrake.estimation.sqv_aekf as sqv_aekf
from dqdrake.algebra import dq_from_pose
from dqdrake.estimation.dq_mekf import DqMekfEstimate
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate, ImuModel
from dqdrake.estimation.q_mekf import QMekfEstimate
from dqdrake.estimation.qv_aekf import QvAekfEstimate
from dqdrake.estimation.sqv_aekf import PositionEstimate, SqvAekfEstimate
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

MEASUREMENTS = {"pose": 8, "attitude_position": 7, "attitude": 4}
POSE_MEASUREMENT_SIZE = 1 + MEASUREMENTS["pose"]
_NO_MEASUREMENT = np.zeros(POSE_MEASUREMENT_SIZE)  # k = 0: no pose yet


class _PoseFilter(LeanLeafSystem):
    """The shell: discrete state [core estimate (n_x), last k (1), nu (m), S (m*m)].

    Subclasses give the core through ``_unpack``, ``_propagate`` and ``_update``; ``_pack`` and
    the output maps ``_pose``, ``_bias``, ``_covariance_diagonal``, ``_velocity`` default to an
    estimate with q_hat (8), b_hat and P measured with a dual velocity; ``_velocity`` reads the
    inputs named in ``velocity_from`` only (its output depends on no other input).
    """

    velocity_from = ("dual_velocity_measurement",)

    def __init__(self, estimate_0, measurement: str, period: float, velocity_inputs) -> None:
        super().__init__()
        if not period > 0.0:
            raise ValueError(f"period must be positive, got {period}")
        if measurement not in MEASUREMENTS:
            raise ValueError(
                f"measurement must be one of {', '.join(MEASUREMENTS)}, got {measurement!r}"
            )
        self._period, self._measurement = period, measurement
        m = MEASUREMENTS[measurement]
        core = self._pack(estimate_0)
        self._n_x, self._m = len(core), m
        self._inputs = {
            name: self.DeclareVectorInputPort(name, size) for name, size in velocity_inputs
        }
        self._z = self.DeclareVectorInputPort("pose_measurement", 1 + m)
        x0 = np.concatenate((core, [0.0], np.zeros(m + m * m)))
        index = self.DeclareDiscreteState(BasicVector(x0))
        # The group as an int: pydrake's int overloads of the state accessors are the fast ones.
        self._x, self._x_ticket = int(index), self.discrete_state_ticket(index)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._step)
        self.DeclareForcedDiscreteUpdateEvent(self._step)  # a test steps it alone
        state = {self._x_ticket}

        def output(name: str, size: int, pick) -> None:
            self.DeclareVectorOutputPort(
                name,
                size,
                lambda context, out: out.SetFromVector(pick(self._state(context))),
                prerequisites_of_calc=state,
            )

        n_x = self._n_x
        self._layout = self._default_layout(estimate_0)
        if self._layout is None:
            pose, bias, diagonal = (
                lambda x, f=f: f(self._unpack(x[:n_x]))
                for f in (self._pose, self._bias, self._covariance_diagonal)
            )
        else:  # slices of [q_hat (8), b_hat, P (n x n)]: the same values, no estimate built
            p0, n = self._layout
            pose, bias, diagonal = (
                (lambda x: x[0:8]),
                (lambda x: x[8:p0]),
                (lambda x: x[p0 : n_x : n + 1]),
            )
        output("pose_estimate", 8, pose)
        output("bias_estimate", len(self._bias(estimate_0)), bias)
        output("covariance_diagonal", len(self._covariance_diagonal(estimate_0)), diagonal)
        output("innovation", m, lambda x: x[n_x + 1 : n_x + 1 + m])
        output("innovation_covariance", m * m, lambda x: x[n_x + 1 + m :])
        velocity_ports = {name: self._inputs[name] for name in self.velocity_from}
        self.DeclareVectorOutputPort(
            "dual_velocity_estimate",
            6,
            lambda context, out: out.SetFromVector(
                self._velocity(
                    self._unpack(self._state(context)[:n_x]), self._read(context, velocity_ports)
                )
            ),
            prerequisites_of_calc=state | {p.ticket() for p in velocity_ports.values()},
        )

    def declare_pose_covariance_output(self) -> None:
        """An output ``pose_covariance``: the 6x6 block of P of the pose error vec(dq) (the
        filters whose error state starts with it, Eqs. 123 and 151), row-major (36), for NEES
        with its off-diagonal terms."""
        n_x = self._n_x
        if self._layout is None:
            block = lambda x: self._unpack(x[:n_x]).P[:6, :6]  # noqa: E731
        else:
            p0, n = self._layout
            block = lambda x: x[p0:n_x].reshape(n, n)[:6, :6]  # noqa: E731
        self.DeclareVectorOutputPort(
            "pose_covariance",
            36,
            lambda context, out: out.SetFromVector(np.ravel(block(self._state(context)))),
            prerequisites_of_calc={self._x_ticket},
        )

    def _default_layout(self, estimate_0) -> tuple[int, int] | None:
        """(where P starts, n) when the core is the default [q_hat (8), b_hat, P (n x n)] and
        the outputs are the defaults (their values are then slices of the state); None
        otherwise."""
        names = ("_pack", "_pose", "_bias", "_covariance_diagonal")
        if any(getattr(type(self), f) is not getattr(_PoseFilter, f) for f in names):
            return None
        return 8 + len(estimate_0.b_hat), len(estimate_0.P)

    def _state(self, context: Context) -> np.ndarray:
        return context.get_discrete_state(self._x).get_value()

    # Defaults for estimates with q_hat (8), b_hat and P, measured with a dual velocity.
    def _pack(self, e) -> np.ndarray:
        return np.concatenate((e.q_hat, e.b_hat, np.ravel(e.P)))

    def _pose(self, e) -> np.ndarray:
        return e.q_hat

    def _bias(self, e) -> np.ndarray:
        return e.b_hat

    def _covariance_diagonal(self, e) -> np.ndarray:
        return np.diag(e.P)

    def _velocity(self, e, inputs) -> np.ndarray:
        return inputs["dual_velocity_measurement"] - self._bias(e)

    def _read(self, context: Context, ports=None) -> dict[str, np.ndarray]:
        """The velocity/IMU inputs (or those of ``ports``); an unconnected one reads as zero
        (§4.4)."""
        return {
            name: port.Eval(context) if port.HasValue(context) else np.zeros(port.size())
            for name, port in (self._inputs if ports is None else ports).items()
        }

    def _step(self, context: Context, discrete_state) -> None:
        x = self._state(context)
        n_x, m = self._n_x, self._m
        estimate = self._unpack(x[:n_x])
        out = x.copy()
        z = self._z.Eval(context) if self._z.HasValue(context) else None
        if z is not None and z[0] > 0 and z[0] != x[n_x]:
            if self._measurement == "attitude_position":
                estimate, nu, S = self._update(estimate, z[1:5], z[5:8])
            else:
                estimate, nu, S = self._update(estimate, z[1:], None)
            out[n_x] = z[0]
            out[n_x + 1 : n_x + 1 + m] = nu
            out[n_x + 1 + m :] = S.ravel()
        out[:n_x] = self._pack(self._propagate(estimate, self._read(context), self._period))
        discrete_state.get_mutable_vector(self._x).SetFromVector(out)

    def last_measurement_count(self, context: Context) -> int:
        """k of the last pose measurement applied (0: none yet)."""
        return int(self._state(context)[self._n_x])


class DqMekf(_PoseFilter):
    """The DQ-MEKF of §4.3-§4.4.

    .. pydrake_system::

        name: DqMekf
        input_ports:
        - dual_velocity_measurement (optional)
        - pose_measurement
        output_ports:
        - pose_estimate
        - bias_estimate
        - covariance_diagonal
        - innovation
        - innovation_covariance
        - dual_velocity_estimate

    ``dual_velocity_measurement``: w_m = [omega_m, v_m] in body axes (6; Eq. 103). Velocity-free
    (§4.4): leave it unconnected and give Q a zero Q_omega block; ``dual_velocity_estimate``
    is then -b_hat. ``pose_measurement``: [k, q_m (8)] (Eq. 130, R 8x8) or, with
    ``measurement="attitude_position"``, [k, q_m (4), r^I_m (3)] (Eq. 137, R 7x7).

    Outputs: q_hat (8), b_hat (6), diag(P12) (12), the innovation nu and S (Eq. 102) of the last
    update (zero before one), and w_m - b_hat (6).
    """

    def __init__(
        self, q_hat_0, b_hat_0, P_0, Q, R, period: float = 0.01, measurement: str = "pose"
    ) -> None:
        self._Q, self._R = np.asarray(Q, float), np.asarray(R, float)
        estimate = DqMekfEstimate(np.asarray(q_hat_0, float), np.asarray(b_hat_0, float), P_0)
        super().__init__(estimate, measurement, period, [("dual_velocity_measurement", 6)])

    def _unpack(self, x: np.ndarray) -> DqMekfEstimate:
        return DqMekfEstimate(x[0:8], x[8:14], x[14:158].reshape(12, 12))

    def _propagate(self, e, inputs, dt):
        return dq_mekf.propagate(e, inputs["dual_velocity_measurement"], dt, self._Q)

    def _update(self, e, q_m, r_m):
        if r_m is None:
            e, innovation = dq_mekf.update_pose(e, q_m, self._R)
        else:
            e, innovation = dq_mekf.update_pose_position(e, q_m, r_m, self._R)
        return e, innovation.nu, innovation.S


class DqUkf(DqMekf):
    """The dual quaternion unscented filter (:mod:`dqdrake.estimation.dq_ukf`): the DQ-MEKF's
    state, models and tuning, the mean and covariance carried by the scaled unscented
    transform.

    .. pydrake_system::

        name: DqUkf
        input_ports:
        - dual_velocity_measurement (optional)
        - pose_measurement
        output_ports:
        - pose_estimate
        - bias_estimate
        - covariance_diagonal
        - innovation
        - innovation_covariance
        - dual_velocity_estimate
        - pose_covariance

    Inputs, outputs and state as :class:`DqMekf` (velocity-free with the velocity input
    unconnected and a zero Q_omega block, §4.4), plus the pose block of P (36).
    ``alpha``, ``beta``, ``kappa``: the unscented transform's parameters (defaults 1, 2, 0).
    """

    def __init__(
        self,
        q_hat_0,
        b_hat_0,
        P_0,
        Q,
        R,
        period: float = 0.01,
        measurement: str = "pose",
        alpha: float = 1.0,
        beta: float = 2.0,
        kappa: float = 0.0,
    ) -> None:
        self._ut = dq_ukf.UnscentedTransform(alpha, beta, kappa)
        super().__init__(q_hat_0, b_hat_0, P_0, Q, R, period, measurement)
        self.declare_pose_covariance_output()

    def _propagate(self, e, inputs, dt):
        return dq_ukf.propagate(e, inputs["dual_velocity_measurement"], dt, self._Q, self._ut)

    def _update(self, e, q_m, r_m):
        if r_m is None:
            e, innovation = dq_ukf.update_pose(e, q_m, self._R, self._ut)
        else:
            e, innovation = dq_ukf.update_pose_position(e, q_m, r_m, self._R, self._ut)
        return e, innovation.nu, innovation.S


class DqMekfImu(_PoseFilter):
    """The DQ-MEKF with rate-gyro and accelerometer measurements (§4.5).

    .. pydrake_system::

        name: DqMekfImu
        input_ports:
        - gyro_measurement
        - specific_force_measurement
        - pose_measurement
        output_ports:
        - pose_estimate
        - bias_estimate
        - covariance_diagonal
        - innovation
        - innovation_covariance
        - dual_velocity_estimate
        - pose_covariance

    ``gyro_measurement``: omega_m (3, body axes); ``specific_force_measurement``: n_m (3, the
    accelerometer's non-dimensional specific force, Eq. 140); both read at each step and held
    over it. ``pose_measurement``: [k, q_m (8)] (Eq. 130).

    Outputs: q_hat (8), b_hat = [b_omega, b_v, b_n] (9), diag(P15) (15), nu (8) and S (64) of
    the last update, [omega_m - b_omega, -b_v] (6), and the pose block of P (36).
    """

    velocity_from = ("gyro_measurement",)

    def __init__(self, q_hat_0, b_hat_0, P_0, Q, R, imu: ImuModel, period: float = 0.01) -> None:
        self._Q, self._R = (np.ascontiguousarray(a, dtype=float) for a in (Q, R))
        self._imu = imu
        estimate = DqMekfImuEstimate(np.asarray(q_hat_0, float), np.asarray(b_hat_0, float), P_0)
        inputs = [("gyro_measurement", 3), ("specific_force_measurement", 3)]
        super().__init__(estimate, "pose", period, inputs)
        self.declare_pose_covariance_output()

    def _unpack(self, x: np.ndarray) -> DqMekfImuEstimate:
        return DqMekfImuEstimate(x[0:8], x[8:17], x[17:242].reshape(15, 15))

    def _propagate(self, e, inputs, dt):
        return dq_mekf_imu.propagate(
            e,
            inputs["gyro_measurement"],
            inputs["specific_force_measurement"],
            dt,
            self._Q,
            self._imu,
        )

    def _update(self, e, q_m, r_m):
        e, innovation = dq_mekf_imu.update_pose(e, q_m, self._R)
        return e, innovation.nu, innovation.S

    def _velocity(self, e, inputs):
        return dq_mekf_imu.dual_velocity(e, inputs["gyro_measurement"])

    def _step(self, context: Context, discrete_state) -> None:
        """The shell's step in one kernel (:meth:`_kernel_step`) on the float path; the shell's
        own where the kernels are off or a covariance cannot be factored."""
        if compiled.ENABLED:
            z = self._z.Eval(context) if self._z.HasValue(context) else _NO_MEASUREMENT
            inputs = self._read(context)
            x = self._kernel_step(self._state(context), z, inputs["gyro_measurement"],
                                  inputs["specific_force_measurement"])  # fmt: skip
            if x is not None:
                discrete_state.get_mutable_vector(self._x).SetFromVector(x)
                return
        super()._step(context, discrete_state)

    def _kernel_step(self, x, z, omega_m, n_m):
        """:func:`dqdrake.estimation.dq_mekf_imu.filter_step` on the state x."""
        imu = self._imu
        return dq_mekf_imu.filter_step(x, z, omega_m, n_m, self._period, self._Q, self._R,
                                       imu.r_AB_B, imu.g_I, float(imu.c))  # fmt: skip


class DqUkfImu(DqMekfImu):
    """The unscented filter with rate-gyro and accelerometer measurements
    (:mod:`dqdrake.estimation.dq_ukf_imu`): the DQ-MEKF-IMU's state, models, tuning and
    ports, the mean and covariance carried by the scaled unscented transform.

    .. pydrake_system::

        name: DqUkfImu
        input_ports:
        - gyro_measurement
        - specific_force_measurement
        - pose_measurement
        output_ports:
        - pose_estimate
        - bias_estimate
        - covariance_diagonal
        - innovation
        - innovation_covariance
        - dual_velocity_estimate
        - pose_covariance

    Inputs, outputs and state as :class:`DqMekfImu`; ``alpha``, ``beta``, ``kappa``: the
    unscented transform's parameters (defaults 1, 2, 0).
    """

    def __init__(
        self,
        q_hat_0,
        b_hat_0,
        P_0,
        Q,
        R,
        imu: ImuModel,
        period: float = 0.01,
        alpha: float = 1.0,
        beta: float = 2.0,
        kappa: float = 0.0,
    ) -> None:
        self._ut = dq_ukf.UnscentedTransform(alpha, beta, kappa)
        self._weights = self._ut.weights(dq_ukf_imu.N_ERROR)
        super().__init__(q_hat_0, b_hat_0, P_0, Q, R, imu, period)

    def _kernel_step(self, x, z, omega_m, n_m):
        """:func:`dqdrake.estimation.dq_ukf_imu.filter_step` on the state x."""
        return dq_ukf_imu.filter_step(x, z, omega_m, n_m, self._period, self._Q, self._R,
                                      self._imu, self._ut, self._weights)  # fmt: skip

    def _propagate(self, e, inputs, dt):
        return dq_ukf_imu.propagate(
            e,
            inputs["gyro_measurement"],
            inputs["specific_force_measurement"],
            dt,
            self._Q,
            self._imu,
            self._ut,
        )

    def _update(self, e, q_m, r_m):
        e, innovation = dq_ukf_imu.update_pose(e, q_m, self._R, self._ut)
        return e, innovation.nu, innovation.S


class QvAekf(_PoseFilter):
    """The QV-AEKF of Appendix A, for comparison.

    .. pydrake_system::

        name: QvAekf
        input_ports:
        - dual_velocity_measurement (optional)
        - pose_measurement
        output_ports:
        - pose_estimate
        - bias_estimate
        - covariance_diagonal
        - innovation
        - innovation_covariance
        - dual_velocity_estimate

    As :class:`DqMekf` with ``measurement="attitude_position"`` ([k, q_m (4), r^I_m (3)],
    Eq. 254); the state is [q_hat (4), r^B_hat (3), b_hat (6)] with P12 of Eq. (250), and
    ``pose_estimate`` the dual quaternion of (q_hat, r^B_hat).
    """

    def __init__(self, q_hat_0, r_hat_0_B, b_hat_0, P_0, Q, R, period: float = 0.01) -> None:
        self._Q, self._R = np.asarray(Q, float), np.asarray(R, float)
        estimate = QvAekfEstimate(
            np.asarray(q_hat_0, float),
            np.asarray(r_hat_0_B, float),
            np.asarray(b_hat_0, float),
            P_0,
        )
        super().__init__(estimate, "attitude_position", period, [("dual_velocity_measurement", 6)])

    def _pack(self, e: QvAekfEstimate) -> np.ndarray:
        return np.concatenate((e.q_hat, e.r_hat, e.b_hat, np.ravel(e.P)))

    def _unpack(self, x: np.ndarray) -> QvAekfEstimate:
        return QvAekfEstimate(x[0:4], x[4:7], x[7:13], x[13:157].reshape(12, 12))

    def _propagate(self, e, inputs, dt):
        return qv_aekf.propagate(e, inputs["dual_velocity_measurement"], dt, self._Q)

    def _update(self, e, q_m, r_m):
        return qv_aekf.update(e, q_m, r_m, self._R)

    def _pose(self, e):
        return dq_from_pose(e.q_hat, r_B=e.r_hat)


class SqvAekf(_PoseFilter):
    """The SQV-AEKF of Appendix B, for comparison: an attitude Q-MEKF and a position filter.

    .. pydrake_system::

        name: SqvAekf
        input_ports:
        - dual_velocity_measurement (optional)
        - pose_measurement
        output_ports:
        - pose_estimate
        - bias_estimate
        - covariance_diagonal
        - innovation
        - innovation_covariance
        - dual_velocity_estimate

    As :class:`QvAekf`; ``covariance_diagonal`` is [diag(P_attitude) (6), diag(P_position) (6)]
    ([vec(dq), b_omega, r^B, b_v]).
    """

    def __init__(self, q_hat_0, r_hat_0_B, b_hat_0, P_0, Q, R, period: float = 0.01) -> None:
        self._Q, self._R = np.asarray(Q, float), np.asarray(R, float)
        P_0 = np.asarray(P_0, float)
        attitude, position = [0, 1, 2, 6, 7, 8], [3, 4, 5, 9, 10, 11]
        b = np.asarray(b_hat_0, float)
        estimate = SqvAekfEstimate(
            QMekfEstimate(np.asarray(q_hat_0, float), b[:3], P_0[np.ix_(attitude, attitude)]),
            PositionEstimate(np.asarray(r_hat_0_B, float), b[3:], P_0[np.ix_(position, position)]),
        )
        super().__init__(estimate, "attitude_position", period, [("dual_velocity_measurement", 6)])

    def _pack(self, e: SqvAekfEstimate) -> np.ndarray:
        a, p = e.attitude, e.position
        return np.concatenate((a.q_hat, a.b_hat, np.ravel(a.P), p.r_hat, p.b_hat, np.ravel(p.P)))

    def _unpack(self, x: np.ndarray) -> SqvAekfEstimate:
        return SqvAekfEstimate(
            QMekfEstimate(x[0:4], x[4:7], x[7:43].reshape(6, 6)),
            PositionEstimate(x[43:46], x[46:49], x[49:85].reshape(6, 6)),
        )

    def _propagate(self, e, inputs, dt):
        return sqv_aekf.propagate(e, inputs["dual_velocity_measurement"], dt, self._Q)

    def _update(self, e, q_m, r_m):
        return sqv_aekf.update(e, q_m, r_m, self._R)

    def _pose(self, e):
        return dq_from_pose(e.attitude.q_hat, r_B=e.position.r_hat)

    def _bias(self, e):
        return np.concatenate((e.attitude.b_hat, e.position.b_hat))

    def _covariance_diagonal(self, e):
        return np.concatenate((np.diag(e.attitude.P), np.diag(e.position.P)))


class QMekf(_PoseFilter):
    """The Q-MEKF (the real part of §4.3): attitude and gyro bias from a rate gyro and attitude
    measurements (the camera of §6.7.2).

    .. pydrake_system::

        name: QMekf
        input_ports:
        - gyro_measurement
        - pose_measurement
        output_ports:
        - pose_estimate
        - bias_estimate
        - covariance_diagonal
        - innovation
        - innovation_covariance
        - dual_velocity_estimate

    ``gyro_measurement``: omega_m (3); ``pose_measurement``: [k, q_m (4)]. Outputs: the attitude
    as a pose with zero translation (8), b_omega (3), diag(P6) (6), nu (4) and S (16), and
    [omega_m - b_omega, 0] (6; no linear velocity is estimated).
    """

    velocity_from = ("gyro_measurement",)

    def __init__(self, q_hat_0, b_hat_0, P_0, Q, R, period: float = 0.01) -> None:
        self._Q, self._R = np.asarray(Q, float), np.asarray(R, float)
        estimate = QMekfEstimate(np.asarray(q_hat_0, float), np.asarray(b_hat_0, float), P_0)
        super().__init__(estimate, "attitude", period, [("gyro_measurement", 3)])

    def _unpack(self, x: np.ndarray) -> QMekfEstimate:
        return QMekfEstimate(x[0:4], x[4:7], x[7:43].reshape(6, 6))

    def _propagate(self, e, inputs, dt):
        return q_mekf.propagate(e, inputs["gyro_measurement"], dt, self._Q)

    def _update(self, e, q_m, r_m):
        return q_mekf.update_attitude(e, q_m, self._R)

    def _pose(self, e):
        return np.concatenate((e.q_hat, np.zeros(4)))

    def _velocity(self, e, inputs):
        return np.concatenate((inputs["gyro_measurement"] - e.b_hat, np.zeros(3)))
