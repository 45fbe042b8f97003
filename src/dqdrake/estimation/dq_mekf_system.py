"""The DQ-MEKF (seed §4.3-§4.5) as discrete Drake systems at the filter rate."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from dqdrake.estimation import dq_mekf, dq_mekf_imu
from dqdrake.estimation.dq_mekf import DqMekfEstimate
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate, ImuModel

POSE_MEASUREMENT_SIZE = 9


class _PoseFilter(LeafSystem):
    """A continuous-discrete filter on [q_hat (8), b_hat (n_b)] with an n x n covariance and
    [k, q_m] pose measurements; the discrete state is
    [q_hat (8), b_hat (n_b), P (n*n), last k (1), nu (8), S (64)]."""

    def __init__(self, q_hat_0, b_hat_0, P_0, R, period: float) -> None:
        super().__init__()
        if not period > 0.0:
            raise ValueError(f"period must be positive, got {period}")
        self._R, self._period = np.asarray(R, float), period
        n_b, n = len(b_hat_0), np.shape(P_0)[0]
        self._b = slice(8, 8 + n_b)
        self._P = slice(8 + n_b, 8 + n_b + n * n)
        self._k = self._P.stop
        self._nu = slice(self._k + 1, self._k + 9)
        self._S = slice(self._k + 9, self._k + 73)
        self._n = n
        x0 = np.concatenate(
            (q_hat_0, b_hat_0, np.asarray(P_0, float).ravel(), [0.0], np.zeros(8 + 64))
        )
        self._x = self.DeclareDiscreteState(BasicVector(x0))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._step)
        self._state_ticket = {self.discrete_state_ticket(self._x)}

    def _declare_outputs(self) -> None:
        def output(name: str, size: int, pick) -> None:
            self.DeclareVectorOutputPort(
                name,
                size,
                lambda context, out: out.SetFromVector(pick(self._state(context))),
                prerequisites_of_calc=self._state_ticket,
            )

        n = self._n
        output("pose_estimate", 8, lambda x: x[0:8])
        output("bias_estimate", self._b.stop - 8, lambda x: x[self._b])
        output("covariance_diagonal", n, lambda x: np.diag(x[self._P].reshape(n, n)))
        output("innovation", 8, lambda x: x[self._nu])
        output("innovation_covariance", 64, lambda x: x[self._S])

    def _state(self, context: Context) -> np.ndarray:
        return context.get_discrete_state(self._x).get_value()

    def _estimate(self, x: np.ndarray):
        raise NotImplementedError

    def _propagate(self, context: Context, estimate):
        raise NotImplementedError

    def _update(self, estimate, q_m: np.ndarray):
        raise NotImplementedError

    def _step(self, context: Context, discrete_state) -> None:
        x = self._state(context)
        n = self._n
        estimate = self._propagate(context, self._estimate(x))
        out = x.copy()
        pose = self._pose.Eval(context) if self._pose.HasValue(context) else None
        if pose is not None and pose[0] != x[self._k] and pose[0] > 0:
            estimate, innovation = self._update(estimate, pose[1:])
            out[self._k] = pose[0]
            out[self._nu] = innovation.nu
            out[self._S] = innovation.S.ravel()
        out[0:8], out[self._b] = estimate.q_hat, estimate.b_hat
        out[self._P] = estimate.P.reshape(n * n)
        discrete_state.get_mutable_vector(self._x).SetFromVector(out)


class DqMekf(_PoseFilter):
    """Continuous-discrete DQ-MEKF (§4.3-§4.4): a periodic update every ``period`` seconds.

    @system
    name: DqMekf
    input_ports:
    - dual_velocity_measurement
    - pose_measurement
    output_ports:
    - pose_estimate
    - dual_velocity_estimate
    - bias_estimate
    - covariance_diagonal
    - innovation
    - innovation_covariance
    @endsystem

    ``dual_velocity_measurement`` is w_m = [omega_m, v_m] in body axes (6; Eq. 103);
    velocity-free (§4.4): leave it unconnected and give Q a zero Q_omega block, then
    ``dual_velocity_estimate`` is -b_hat.

    ``pose_measurement`` is [k, q_m] (1 + 8): k counts the measurements produced so far and
    q_m is the latest (Eq. 130). Measurements arrive at their own times; at each filter step
    the estimate is propagated over the period (Eqs. 115-117, 92) and, if k has changed since
    the last step, updated once with q_m (Eqs. 132-136, 101). k = 0 means none yet. Sensor
    systems hold [k, z] between samples, so a measurement is used exactly once however the
    rates relate.

    Outputs: q_hat (8), w_m - b_hat (6), b_hat (6), diag(P) (12), and the innovation nu (8)
    with its covariance S (8x8, row-major 64) of the last update (Eq. 102; zero before one).
    """

    def __init__(self, q_hat_0, b_hat_0, P_0, Q, R, period: float = 0.01) -> None:
        super().__init__(q_hat_0, b_hat_0, P_0, R, period)
        self._Q = np.asarray(Q, float)
        self._w_m = self.DeclareVectorInputPort("dual_velocity_measurement", 6)
        self._pose = self.DeclareVectorInputPort("pose_measurement", POSE_MEASUREMENT_SIZE)
        self._declare_outputs()
        self.DeclareVectorOutputPort(
            "dual_velocity_estimate",
            6,
            self._calc_velocity,
            prerequisites_of_calc=self._state_ticket | {self._w_m.ticket()},
        )

    def _measured_velocity(self, context: Context) -> np.ndarray:
        return self._w_m.Eval(context) if self._w_m.HasValue(context) else np.zeros(6)

    def _calc_velocity(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._measured_velocity(context) - self._state(context)[8:14])

    def _estimate(self, x: np.ndarray) -> DqMekfEstimate:
        return DqMekfEstimate(x[0:8], x[8:14], x[self._P].reshape(12, 12))

    def _propagate(self, context: Context, estimate: DqMekfEstimate) -> DqMekfEstimate:
        return dq_mekf.propagate(estimate, self._measured_velocity(context), self._period, self._Q)

    def _update(self, estimate: DqMekfEstimate, q_m: np.ndarray):
        return dq_mekf.update_pose(estimate, q_m, self._R)


class DqMekfImu(_PoseFilter):
    """Continuous-discrete DQ-MEKF with rate-gyro and accelerometer measurements (§4.5).

    @system
    name: DqMekfImu
    input_ports:
    - gyro_measurement
    - specific_force_measurement
    - pose_measurement
    output_ports:
    - pose_estimate
    - dual_velocity_estimate
    - bias_estimate
    - covariance_diagonal
    - innovation
    - innovation_covariance
    @endsystem

    ``gyro_measurement`` is omega_m (3, body axes) and ``specific_force_measurement`` is n_m
    (3, the accelerometer's non-dimensional specific force, Eq. 140), both read at each filter
    step and held over it. ``pose_measurement`` is [k, q_m] as for :class:`DqMekf`.

    Outputs: q_hat (8), [omega_m - b_omega, -b_v] (6), b_hat = [b_omega, b_v, b_n] (9),
    diag(P15) (15), and the innovation nu (8) with its covariance S (64) of the last update.
    """

    def __init__(self, q_hat_0, b_hat_0, P_0, Q, R, imu: ImuModel, period: float = 0.01) -> None:
        super().__init__(q_hat_0, b_hat_0, P_0, R, period)
        self._Q, self._imu = np.asarray(Q, float), imu
        self._omega_m = self.DeclareVectorInputPort("gyro_measurement", 3)
        self._n_m = self.DeclareVectorInputPort("specific_force_measurement", 3)
        self._pose = self.DeclareVectorInputPort("pose_measurement", POSE_MEASUREMENT_SIZE)
        self._declare_outputs()
        self.DeclareVectorOutputPort(
            "dual_velocity_estimate",
            6,
            self._calc_velocity,
            prerequisites_of_calc=self._state_ticket | {self._omega_m.ticket()},
        )

    def _calc_velocity(self, context: Context, output: BasicVector) -> None:
        x = self._state(context)
        output.SetFromVector(np.concatenate((self._omega_m.Eval(context) - x[8:11], -x[11:14])))

    def _estimate(self, x: np.ndarray) -> DqMekfImuEstimate:
        return DqMekfImuEstimate(x[0:8], x[8:17], x[self._P].reshape(15, 15))

    def _propagate(self, context: Context, estimate: DqMekfImuEstimate) -> DqMekfImuEstimate:
        return dq_mekf_imu.propagate(
            estimate,
            self._omega_m.Eval(context),
            self._n_m.Eval(context),
            self._period,
            self._Q,
            self._imu,
        )

    def _update(self, estimate: DqMekfImuEstimate, q_m: np.ndarray):
        return dq_mekf_imu.update_pose(estimate, q_m, self._R)
