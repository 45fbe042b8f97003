"""The DQ-MEKF (seed §4.3-§4.4) as a discrete Drake system at the filter rate."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from dqdrake.estimation.dq_mekf import DqMekfEstimate, propagate, update_pose

POSE_MEASUREMENT_SIZE = 9


class DqMekf(LeafSystem):
    """Continuous-discrete DQ-MEKF: a periodic update every ``period`` seconds.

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

    def __init__(
        self,
        q_hat_0: np.ndarray,
        b_hat_0: np.ndarray,
        P_0: np.ndarray,
        Q: np.ndarray,
        R: np.ndarray,
        period: float = 0.01,
    ) -> None:
        super().__init__()
        if not period > 0.0:
            raise ValueError(f"period must be positive, got {period}")
        self._Q, self._R, self._period = np.asarray(Q, float), np.asarray(R, float), period
        self._w_m = self.DeclareVectorInputPort("dual_velocity_measurement", 6)
        self._pose = self.DeclareVectorInputPort("pose_measurement", POSE_MEASUREMENT_SIZE)
        # [q_hat (8), b_hat (6), P (144), last k (1), nu (8), S (64)]
        x0 = np.concatenate(
            (q_hat_0, b_hat_0, np.asarray(P_0, float).ravel(), [0.0], np.zeros(8 + 64))
        )
        self._x = self.DeclareDiscreteState(BasicVector(x0))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._step)
        state = {self.discrete_state_ticket(self._x)}

        def output(name: str, size: int, pick) -> None:
            self.DeclareVectorOutputPort(
                name,
                size,
                lambda context, out: out.SetFromVector(pick(self._state(context))),
                prerequisites_of_calc=state,
            )

        output("pose_estimate", 8, lambda x: x[0:8])
        output("bias_estimate", 6, lambda x: x[8:14])
        output("covariance_diagonal", 12, lambda x: np.diag(x[14:158].reshape(12, 12)))
        output("innovation", 8, lambda x: x[159:167])
        output("innovation_covariance", 64, lambda x: x[167:231])
        self.DeclareVectorOutputPort(
            "dual_velocity_estimate",
            6,
            self._calc_velocity,
            prerequisites_of_calc=state | {self._w_m.ticket()},
        )

    def _state(self, context: Context) -> np.ndarray:
        return context.get_discrete_state(self._x).get_value()

    def _measured_velocity(self, context: Context) -> np.ndarray:
        return self._w_m.Eval(context) if self._w_m.HasValue(context) else np.zeros(6)

    def _calc_velocity(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._measured_velocity(context) - self._state(context)[8:14])

    def _step(self, context: Context, discrete_state) -> None:
        x = self._state(context)
        estimate = DqMekfEstimate(x[0:8], x[8:14], x[14:158].reshape(12, 12))
        estimate = propagate(estimate, self._measured_velocity(context), self._period, self._Q)
        out = x.copy()
        pose = self._pose.Eval(context) if self._pose.HasValue(context) else None
        if pose is not None and pose[0] != x[158] and pose[0] > 0:
            estimate, innovation = update_pose(estimate, pose[1:], self._R)
            out[158] = pose[0]
            out[159:167] = innovation.nu
            out[167:231] = innovation.S.ravel()
        out[0:8], out[8:14], out[14:158] = estimate.q_hat, estimate.b_hat, estimate.P.ravel()
        discrete_state.get_mutable_vector(self._x).SetFromVector(out)
