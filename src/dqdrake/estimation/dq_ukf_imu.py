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
from dqdrake.compiled.lapack import gemv, matmul_T
from dqdrake.estimation.dq_mekf import Innovation
from dqdrake.estimation.dq_mekf_imu import (
    DqMekfImuEstimate,
    gravity_in_body,
    held_inputs,
    mean_substeps,
    process_jacobians_T,
)
from dqdrake.estimation.dq_ukf import (
    UnscentedTransform,
    mean_pose_kernel,
    sigma_poses_kernel,
    update_pose_kernel,
    weighted_rows,
)
from dqdrake.estimation.kalman import noise_covariance, noise_covariance_kernel, symmetrized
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
    W_m, W_c, gamma = ut.weights(N_ERROR)
    q_hat, b_hat, P = estimate.q_hat, estimate.b_hat, estimate.P
    if compiled.ENABLED and all(a.dtype == float for a in (q_hat, b_hat, P)):
        q_bar, b_bar, P_minus, info = _propagate_kernel(
            *(np.ascontiguousarray(a) for a in (q_hat, b_hat, P)),
            np.asarray(omega_m, float), np.asarray(n_m, float), float(dt), int(substeps),
            np.ascontiguousarray(Q, dtype=float), *_imu_arrays(imu), W_m, W_c, gamma,
            ut.mean_iterations, float(ut.mean_tolerance),
        )  # fmt: skip
        if info == 0:
            return DqMekfImuEstimate(q_bar, b_bar, P_minus)
    _, q, b = dq_ukf.sigma_poses(estimate, ut)
    q, b[:, 3:6] = propagate_sigma_points(q, b, omega_m, n_m, dt, imu, substeps)
    q_bar, e, _ = dq_ukf.mean_pose(q, W_m, q[0], ut)
    b_bar = W_m @ b
    x = np.hstack((e, b - b_bar))
    dx = x - W_m @ x
    P = (dx.T * W_c) @ dx + process_noise(estimate, omega_m, dt, Q, imu, substeps)
    return DqMekfImuEstimate(q_bar, b_bar, 0.5 * (P + P.T))


def _imu_arrays(imu: ImuModel) -> tuple:
    """(r_AB_B, g_I, c) as the kernels take them."""
    return np.asarray(imu.r_AB_B, float), np.asarray(imu.g_I, float), float(imu.c)


@kernel
def _propagate_kernel(q_hat, b_hat, P, omega_m, n_m, dt, substeps, Q, r_A, g_I, c, W_m, W_c,
                      gamma, iterations, tolerance):  # fmt: skip
    """propagate's arithmetic (C-ordered arrays), the sub-steps' kernels and numpy's BLAS
    calls for the sums (dgemv for W_m @ b and W_m @ x,
    :func:`~dqdrake.compiled.lapack.matmul_T` for each product): (q_bar, b_bar, P-) and the
    LAPACK info of P's factor (> 0: P not positive definite, nothing computed; propagate's
    numpy path then raises)."""
    _, q, b, info = sigma_poses_kernel(q_hat, b_hat, P, gamma)
    if info != 0:
        return q_hat, b_hat, P, info
    q, b_v = _propagate_sigma_points(q, b, omega_m, n_m, dt, substeps, r_A, c, g_I)
    b[:, 3:6] = b_v
    q_bar, e, _ = mean_pose_kernel(q, W_m, q[0].copy(), iterations, tolerance)
    m = q.shape[0]
    b_bar = gemv(1.0, b.T, W_m, 0.0, np.empty(9), False)
    x = np.empty((m, N_ERROR))
    for i in range(m):
        for j in range(6):
            x[i, j] = e[i, j]
        for j in range(9):
            x[i, 6 + j] = b[i, j] - b_bar[j]
    dx = x - gemv(1.0, x.T, W_m, 0.0, np.empty(N_ERROR), False)
    spread = matmul_T(weighted_rows(dx, W_c).T, dx).T
    # Q_d (process_noise): F, G at the prior estimate, G Q G^T, Eq. (92) from zero.
    w1, w2, w3 = omega_m[0] - b_hat[0], omega_m[1] - b_hat[1], omega_m[2] - b_hat[2]
    g_B = gravity_in_body(q_hat[0], q_hat[1], q_hat[2], q_hat[3], g_I[0], g_I[1], g_I[2])
    FG_T = process_jacobians_T(w1, w2, w3, b_hat[3], b_hat[4], b_hat[5], g_B[0], g_B[1], g_B[2],
                               r_A[0], r_A[1], r_A[2], c)  # fmt: skip
    F, G = FG_T[0].T, FG_T[1].T
    GQG = matmul_T(matmul_T(G, Q).T, G.T).T
    return q_bar, b_bar, symmetrized(spread + noise_covariance_kernel(F, GQG, dt, substeps)), 0


def update_pose(
    estimate: DqMekfImuEstimate,
    q_m: np.ndarray,
    R: np.ndarray,
    ut: UnscentedTransform = UnscentedTransform(),
) -> tuple[DqMekfImuEstimate, Innovation]:
    """Measurement update with a measured pose q_m (8, taken in q_hat's hemisphere) of
    covariance R (8x8), Eq. (130): the DQ-UKF's unscented update on the 15-state."""
    return dq_ukf.update_pose(estimate, q_m, R, ut)


def filter_step(x, z, omega_m, n_m, dt, Q, R, imu: ImuModel, ut: UnscentedTransform, weights):
    """The filter shell's step on its state x = [q_hat (8), b_hat (9), P (225), k, nu (8),
    S (64)] (:class:`dqdrake.estimation.filter_systems.DqUkfImu`), compiled: the pose
    z = [k, q_m (8)] applied when k is new (k > 0 and not the state's) by
    :func:`update_pose`, then :func:`propagate` over dt; ``weights``: ``ut.weights(15)``.
    The new state, or None where P or S cannot be factored (the shell's numpy path then
    takes the step, and raises)."""
    W_m, W_c, gamma = weights
    x_next, solved = _filter_step_kernel(x, z, omega_m, n_m, float(dt), Q, R, *_imu_arrays(imu),
                                         W_m, W_c, gamma, ut.mean_iterations,
                                         float(ut.mean_tolerance))  # fmt: skip
    return x_next if solved else None


@kernel
def _filter_step_kernel(x, z, omega_m, n_m, dt, Q, R, r_A, g_I, c, W_m, W_c, gamma, iterations,
                        tolerance):  # fmt: skip
    out = x.copy()
    q_hat, b_hat, P = x[0:8].copy(), x[8:17].copy(), x[17:242].copy().reshape(15, 15)
    if z[0] > 0 and z[0] != x[242]:
        solved, q_hat, b_hat, P, nu, S = update_pose_kernel(q_hat, b_hat, P, z[1:9].copy(), R,
                                                            W_m, W_c, gamma)  # fmt: skip
        if not solved:
            return out, False
        out[242] = z[0]
        out[243:251] = nu
        out[251:315] = S.ravel()
    q_hat, b_hat, P, info = _propagate_kernel(
        q_hat, b_hat, P, omega_m, n_m, dt, 1, Q, r_A, g_I, c, W_m, W_c, gamma, iterations, tolerance
    )
    if info != 0:
        return out, False
    out[0:8], out[8:17], out[17:242] = q_hat, b_hat, P.ravel()
    return out, True
