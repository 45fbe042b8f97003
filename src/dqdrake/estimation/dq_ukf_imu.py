"""The DQ-UKF with rate-gyro and accelerometer measurements: the unscented transform of
:mod:`dqdrake.estimation.dq_ukf` on the state, models and tuning of the DQ-MEKF of seed §4.5
(:mod:`dqdrake.estimation.dq_mekf_imu`), as plain functions. Beyond the seed (its §7.1 lists
an unscented filter as future work).

State: q_hat = q_BI (8), b_hat = [b_omega, b_v, b_n] (9) and the covariance P (15x15) of the
error state x15 = [vec(dq), b_omega - b_omega_hat, b_v - b_v_hat, b_n - b_n_hat] (Eq. 151),
with b_v = -v^B_B/I (Eq. 147); the same Q15 (Eq. 153), R (8) and P15(t0) (Eqs. 154-155).

The 31 sigma points chi_i of x15 are mapped to poses q_hat reset(chi_i[:6]) (Eqs. 133-136)
and biases b_hat + chi_i[6:], as in the DQ-UKF.

- Time update: every sigma point follows the DQ-MEKF-IMU's mean dynamics with its own biases,
  omega_m and n_m held: q by Eq. (115) with w_i = [omega_m - b_omega_i, -b_v_i], b_v by
  Eq. (150), b_omega and b_n constant (Eqs. 146, 143), the same RK4 sub-steps, the pose
  renormalised after each (Eq. 125). The mean pose is re-averaged in the error space as the
  DQ-UKF's; P- = sum W_c (x_i - x_bar)(x_i - x_bar)^T + Q_d, Q_d the covariance the noise adds
  over the step: Eq. (92) from P = 0 with the F15, G15 of the DQ-MEKF-IMU at the prior mean.
- Measurement update: the DQ-UKF's pose update (Eq. 130, R 8x8) on the 15-state, the reset of
  q_hat (Eq. 133) and the additive update of b_hat.

The weights are those of :class:`~dqdrake.estimation.dq_ukf.UnscentedTransform` for n = 15:
with the defaults (alpha 1, beta 2, kappa 0) the points lie at sqrt(15) = 3.87 sigma, W_m0 = 0.
"""

from __future__ import annotations

import numpy as np

import dqdrake.compiled as compiled
import dqdrake.estimation.dq_mekf_imu as dq_mekf_imu
import dqdrake.estimation.dq_ukf as dq_ukf
from dqdrake.compiled import kernel
from dqdrake.estimation.dq_mekf import Innovation
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate, held_inputs, mean_substeps
from dqdrake.estimation.dq_ukf import UnscentedTransform
from dqdrake.estimation.kalman import noise_covariance
from dqdrake.sensors.imu_model import ImuModel

N_ERROR = 15  # x15 = [vec(dq) (6), b_omega (3), b_v (3), b_n (3)], Eq. (151)


def propagate_sigma_points(
    q: np.ndarray,
    b: np.ndarray,
    omega_m: np.ndarray,
    n_m: np.ndarray,
    dt: float,
    imu: ImuModel,
    substeps: int = 1,
) -> tuple[np.ndarray, np.ndarray]:
    """(q (N, 8), b_v (N, 3)) after dt: the poses q (N, 8) and biases b (N, 9) of N points,
    each moved by the mean dynamics of :func:`dqdrake.estimation.dq_mekf_imu.propagate` with
    its own biases (the same arithmetic, one array entry per point; compiled, one point after
    the other, on floats)."""
    if compiled.ENABLED and q.dtype == float and b.dtype == float:
        return _propagate_sigma_points(
            np.ascontiguousarray(q), np.ascontiguousarray(b), np.asarray(omega_m, float),
            np.asarray(n_m, float), float(dt), int(substeps), imu.r_AB_B, float(imu.c), imu.g_I,
        )  # fmt: skip
    w1, w2, w3 = (omega_m - b[:, 0:3]).T
    n1, n2, n3 = (n_m - b[:, 6:9]).T
    held = held_inputs(w1, w2, w3, n1, n2, n3, imu.r_AB_B.tolist(), float(imu.c),
                       imu.g_I.tolist())  # fmt: skip
    y = mean_substeps([*q.T, *b[:, 3:6].T], held, dt / substeps, substeps, np.sqrt)
    return np.column_stack(y[:8]), np.column_stack(y[8:])


@kernel
def _propagate_sigma_points(q, b, omega_m, n_m, dt, substeps, r_A, c, g_I):
    """propagate_sigma_points' arithmetic per point (q, b C-ordered): the elementwise
    operations of the numpy path in the same order, so the same bits."""
    n = q.shape[0]
    q_out, b_v = np.empty((n, 8)), np.empty((n, 3))
    r_t, g_t = (r_A[0], r_A[1], r_A[2]), (g_I[0], g_I[1], g_I[2])
    for i in range(n):
        w1, w2, w3 = omega_m[0] - b[i, 0], omega_m[1] - b[i, 1], omega_m[2] - b[i, 2]
        n1, n2, n3 = n_m[0] - b[i, 6], n_m[1] - b[i, 7], n_m[2] - b[i, 8]
        held = held_inputs(w1, w2, w3, n1, n2, n3, r_t, c, g_t)
        y = [q[i, 0], q[i, 1], q[i, 2], q[i, 3], q[i, 4], q[i, 5], q[i, 6], q[i, 7]]
        y += [b[i, 3], b[i, 4], b[i, 5]]
        y = mean_substeps(y, held, dt / substeps, substeps)
        for j in range(8):
            q_out[i, j] = y[j]
        b_v[i, 0], b_v[i, 1], b_v[i, 2] = y[8], y[9], y[10]
    return q_out, b_v


def process_noise(
    estimate: DqMekfImuEstimate,
    omega_m: np.ndarray,
    dt: float,
    Q: np.ndarray,
    imu: ImuModel,
    substeps: int = 1,
) -> np.ndarray:
    """Q_d: the covariance the noise w15 adds over dt, Eq. (92) from P = 0 by the RK4 step
    (``substeps`` of them), F15 and G15 at the estimate (omega_hat = omega_m - b_omega)."""
    b = estimate.b_hat
    F, G = dq_mekf_imu.process_jacobians(estimate.q_hat, omega_m - b[0:3], b[3:6], imu)
    return noise_covariance(F, G @ Q @ G.T, dt, substeps)


def propagate(
    estimate: DqMekfImuEstimate,
    omega_m: np.ndarray,
    n_m: np.ndarray,
    dt: float,
    Q: np.ndarray,
    imu: ImuModel,
    ut: UnscentedTransform = UnscentedTransform(),
    substeps: int = 1,
) -> DqMekfImuEstimate:
    """Time update over dt with omega_m and n_m held (the inputs and result of
    :func:`dqdrake.estimation.dq_mekf_imu.propagate`, plus the transform's parameters)."""
    W_m, W_c, _ = ut.weights(N_ERROR)
    _, q, b = dq_ukf.sigma_poses(estimate, ut)
    q, b[:, 3:6] = propagate_sigma_points(q, b, omega_m, n_m, dt, imu, substeps)
    q_bar, e, _ = dq_ukf.mean_pose(q, W_m, q[0], ut)
    b_bar = W_m @ b
    x = np.hstack((e, b - b_bar))
    dx = x - W_m @ x
    P = (dx.T * W_c) @ dx + process_noise(estimate, omega_m, dt, Q, imu, substeps)
    return DqMekfImuEstimate(q_bar, b_bar, 0.5 * (P + P.T))


def update_pose(
    estimate: DqMekfImuEstimate,
    q_m: np.ndarray,
    R: np.ndarray,
    ut: UnscentedTransform = UnscentedTransform(),
) -> tuple[DqMekfImuEstimate, Innovation]:
    """Measurement update with a measured pose q_m (8, taken in q_hat's hemisphere) of
    covariance R (8x8), Eq. (130): the DQ-UKF's unscented update on the 15-state."""
    return dq_ukf.update_pose(estimate, q_m, R, ut)
