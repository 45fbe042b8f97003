"""A dual quaternion unscented Kalman filter (DQ-UKF) on the error state of the DQ-MEKF (seed
§4.3-§4.4), as plain functions on numpy arrays. Beyond the seed: its future work lists an
unscented filter (§7.1).

The state, the models and the tuning are the DQ-MEKF's (:mod:`dqdrake.estimation.dq_mekf`):
the pose estimate q_hat (8, unit), the dual bias estimate b_hat (6), and the covariance P
(12x12) of the error state x12 = [vec(dq), b - b_hat] with dq = q_hat* q (Eqs. 114, 123); the
dual velocity w_hat = w_m - b_hat (Eq. 116), the biases constant (Eq. 117), the same Q (12,
Eq. 127) and R, and the pose (Eq. 130) or attitude + position (Eq. 137) measurements. Only the
way the mean and covariance pass through the models differs: by the scaled unscented
transform instead of the Jacobians F, H of Eqs. (124), (131), (138).

Each sigma point chi_i of x12 (about zero, the error after the last reset) is mapped to a pose
through the unit dual quaternion of the DQ-MEKF's reset (Eqs. 135-136) composed with the mean,
q_i = q_hat reset(chi_i[:6]) (as Eq. 133), and to a bias b_i = b_hat + chi_i[6:].

- Time update: every q_i follows the exact solution of Eq. (115) with w_i = w_m - b_i held,
  q_i exp(dt/2 w_i), renormalised (Eq. 125). The propagated mean is the propagated centre,
  then re-averaged in the error space: e_i = vec(q_bar* q_i) (in q_bar's hemisphere), and
  q_bar <- q_bar reset(sum W_m e_i) until the weighted mean error is below ``mean_tolerance``
  (at most ``mean_iterations`` times). Over a 10 ms step the propagated centre is already the
  mean to 3e-13 or better in the §4.6 benches, so the loop seldom runs; over long steps it does
  (over 1 s, with the covariance of the Monte Carlo test, the centre is 8 standard errors off
  the sample mean).
  P- = sum W_c (x_i - x_bar)(x_i - x_bar)^T + Q_d, with Q_d the covariance the process noise
  alone adds over the step: Eq. (92) integrated from P = 0 by the DQ-MEKF's RK4 step
  (additive noise; the noise is not augmented into the sigma points).
- Measurement update: sigma points of P- about q_hat-, their predicted measurements z_i,
  z_bar = sum W_m z_i, S = P_zz + R, P_xz, K = P_xz S^-1, dx = K (z - z_bar),
  P+ = P- - K S K^T, and the DQ-MEKF's multiplicative reset of q_hat with dx[:6] (Eq. 133)
  and additive update of b_hat.

Weights of the scaled unscented transform (Julier 2002; van der Merwe and Wan 2001) for n = 12:
lambda = alpha^2 (n + kappa) - n, sigma points 0 and +-sqrt(n + lambda) times the columns of
the Cholesky factor of P, W_m0 = lambda / (n + lambda), W_c0 = W_m0 + 1 - alpha^2 + beta,
W_i = 1 / (2 (n + lambda)). Defaults alpha = 1, beta = 2, kappa = 0: no weight is negative
(W_m0 = 0, W_c0 = 2), so P- and S are positive semidefinite sums; the points lie at
sqrt(12) = 3.46 sigma, spanning the 3-sigma region the filter bench checks, where a small
alpha (1e-3) would shrink them to a central-difference linearisation of the DQ-MEKF's. beta = 2
is what the scaled transform's derivation gives for a Gaussian prior as alpha -> 0; at alpha = 1
it is a convention (the tests' Monte Carlo covariances come out slightly closer without it).
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

import dqdrake.compiled as compiled
from dqdrake.algebra import dq_conj, dq_left_matrix, dq_mul, dq_normalize
from dqdrake.algebra.dual_quaternion import dq_product
from dqdrake.compiled import inlinable, kernel
from dqdrake.compiled.lapack import dot, fortran, gemm, gemv, gesv, matmul_T, potrf_lower
from dqdrake.config import ConfigError, positive
from dqdrake.estimation.dq_mekf import (
    DqMekfEstimate,
    Innovation,
    aligned,
    process_jacobians,
    reset_dual_quaternion,
)
from dqdrake.estimation.kalman import noise_covariance, symmetrized

N_ERROR = 12  # x12 = [vec(dq) (6), b - b_hat (6)], Eq. (123)
_SERIES_ANGLE = 1e-2  # below it, the sin/cos ratios of the exponential by their series


@dc.dataclass(frozen=True)
class UnscentedTransform:
    """The scaled unscented transform's parameters (alpha, beta, kappa) and the mean
    iteration of the time update (see the module docstring for the defaults)."""

    alpha: float = 1.0
    beta: float = 2.0
    kappa: float = 0.0
    mean_iterations: int = 5
    mean_tolerance: float = 1e-12

    def __post_init__(self) -> None:
        if not self.alpha > 0.0:
            raise ValueError(f"alpha must be positive, got {self.alpha}")
        if not N_ERROR + self.kappa > 0.0:
            raise ValueError(f"kappa must be greater than -{N_ERROR}, got {self.kappa}")
        if self.mean_iterations < 1:
            raise ValueError(f"mean_iterations must be at least 1, got {self.mean_iterations}")
        if not self.mean_tolerance > 0.0:
            raise ValueError(f"mean_tolerance must be positive, got {self.mean_tolerance}")

    def weights(self, n: int = N_ERROR) -> tuple[np.ndarray, np.ndarray, float]:
        """(W_m (2n + 1), W_c (2n + 1), gamma = sqrt(n + lambda)) for an n-dimensional state."""
        lam = self.alpha**2 * (n + self.kappa) - n
        W_m = np.full(2 * n + 1, 0.5 / (n + lam))
        W_c = W_m.copy()
        W_m[0] = lam / (n + lam)
        W_c[0] = W_m[0] + 1.0 - self.alpha**2 + self.beta
        return W_m, W_c, math.sqrt(n + lam)


def check_transform_parameters(alpha: float | None, kappa: float | None, path: str) -> None:
    """Raise ConfigError naming ``<path>.alpha`` or ``<path>.kappa`` unless alpha > 0 and
    n + kappa > 0 (n = 12, as :class:`UnscentedTransform` requires); None: not given."""
    if alpha is not None:
        positive(alpha, f"{path}.alpha")
    if kappa is not None and not N_ERROR + kappa > 0.0:
        raise ConfigError(
            f"{path}.kappa must be greater than -{N_ERROR} (n + kappa > 0), got {kappa}"
        )


def sigma_points(P: np.ndarray, gamma: float) -> np.ndarray:
    """The 2n + 1 sigma points (rows) of a zero-mean error of covariance P: 0 and
    +-gamma times the columns of its Cholesky factor (FloatingPointError if P is not
    positive definite)."""
    n = P.shape[0]
    try:
        L = np.linalg.cholesky(P)
    except np.linalg.LinAlgError as error:
        # An arithmetic failure, so that a run ends with this reason (the filter diverged).
        raise FloatingPointError(
            f"the DQ-UKF's covariance is not positive definite: {error}"
        ) from error
    chi = np.zeros((2 * n + 1, n))
    chi[1 : n + 1] = gamma * L.T
    chi[n + 1 :] = -gamma * L.T
    return chi


# Batched dual quaternion algebra on (N, 8) arrays (the array functions of dqdrake.algebra,
# one sigma point per row).
def _quat_mul(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    a0, a1, a2, a3 = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
    b0, b1, b2, b3 = b[:, 0], b[:, 1], b[:, 2], b[:, 3]
    out[:, 0] = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3
    out[:, 1] = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2
    out[:, 2] = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1
    out[:, 3] = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0


def dq_mul_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise products a_i b_i of two (N, 8) arrays of dual quaternions (Eq. 37)."""
    out = np.empty_like(a)
    _quat_mul(a[:, :4], b[:, :4], out[:, :4])
    _quat_mul(a[:, :4], b[:, 4:], out[:, 4:])
    d = np.empty((len(a), 4))
    _quat_mul(a[:, 4:], b[:, :4], d)
    out[:, 4:] += d
    return out


def dq_left_mul_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The products a b_i of one dual quaternion a (8) and the rows b_i of b (N, 8), as
    b [a]^L^T (Eq. 38)."""
    return b @ dq_left_matrix(a).T


def dq_normalize_rows(a: np.ndarray) -> np.ndarray:
    """Row-wise Eq. (125). (Each row's sums in order, as numpy sums a short row; einsum's
    order would depend on the rows' alignment in memory.)"""
    q_r = a[:, :4]
    n2 = np.sum(q_r * q_r, axis=1)[:, None]
    return np.hstack(
        (q_r / np.sqrt(n2), a[:, 4:] - q_r * (np.sum(q_r * a[:, 4:], 1)[:, None] / n2))
    )


def dq_exp_rows(v: np.ndarray) -> np.ndarray:
    """Row-wise exp of the dual vector quaternions of six-vectors v = [a, b] (N, 6):
    [cos phi, sinc(phi) a] + eps [-sinc(phi) a.b, sinc(phi) b + c(phi) (a.b) a], phi = |a|,
    c = (phi cos phi - sin phi) / phi^3 (the derivative of the real part along b; as
    :func:`dqdrake.algebra.dq_exp`)."""
    a, b = v[:, :3], v[:, 3:]
    phi2 = np.sum(a * a, axis=1)
    phi = np.sqrt(phi2)
    small = phi < _SERIES_ANGLE
    safe = np.where(small, 1.0, phi)
    sinc = np.where(small, 1.0 - phi2 / 6.0 + phi2**2 / 120.0, np.sin(safe) / safe)
    c = np.where(
        small,
        -1.0 / 3.0 + phi2 / 30.0 - phi2**2 / 840.0,
        (safe * np.cos(safe) - np.sin(safe)) / safe**3,
    )
    ab = np.sum(a * b, axis=1)
    out = np.empty((len(v), 8))
    out[:, 0] = np.cos(phi)
    out[:, 1:4] = sinc[:, None] * a
    out[:, 4] = -sinc * ab
    out[:, 5:8] = sinc[:, None] * b + (c * ab)[:, None] * a
    return out


def reset_dual_quaternion_rows(dx: np.ndarray) -> np.ndarray:
    """Row-wise :func:`dqdrake.estimation.dq_mekf.reset_dual_quaternion` of six-vectors
    (N, 6): Eq. (135), or Eq. (136) for a row with |dx_r| > 1."""
    r, d = dx[:, :3], dx[:, 3:]
    s2 = np.sum(r * r, axis=1)
    inside = s2 <= 1.0
    scale = np.where(inside, 1.0, 1.0 / np.sqrt(1.0 + s2))
    q0 = np.where(inside, np.sqrt(np.maximum(1.0 - s2, 0.0)), scale)
    r = r * scale[:, None]
    # The dual scalar part enforces q_r . q_d = 0 (Eq. 46).
    return np.hstack((q0[:, None], r, (-np.sum(r * d, axis=1) / q0)[:, None], d))


def pose_errors(q_bar: np.ndarray, q: np.ndarray) -> np.ndarray:
    """vec(q_bar* q_i) (N, 6) for the rows q_i of q, each in the hemisphere of q_bar (the
    error of :func:`dqdrake.estimation.dq_mekf.pose_error`)."""
    dq = dq_left_mul_rows(dq_conj(q_bar), q)
    dq = np.where(dq[:, :1] < 0.0, -dq, dq)
    return dq[:, [1, 2, 3, 5, 6, 7]]


def sigma_poses(estimate, ut: UnscentedTransform) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(chi (2n + 1, n), q_i (2n + 1, 8), b_i (2n + 1, n - 6)): the sigma points of the
    n x n P of an estimate whose error state starts with the pose error vec(dq) and goes on
    with the biases (a DqMekfEstimate, n = 12, or a DqMekfImuEstimate, n = 15), their poses
    q_hat reset(chi_i[:6]) (Eqs. 133-136) and biases b_hat + chi_i[6:]."""
    _, _, gamma = ut.weights(len(estimate.P))
    q_hat, P = estimate.q_hat, estimate.P
    if compiled.ENABLED and q_hat.dtype == float and P.dtype == float:
        chi, q, b, info = sigma_poses_kernel(
            np.ascontiguousarray(q_hat), np.asarray(estimate.b_hat), np.ascontiguousarray(P), gamma
        )
        if info == 0:
            return chi, q, b
    chi = sigma_points(estimate.P, gamma)
    q = dq_normalize_rows(dq_left_mul_rows(estimate.q_hat, reset_dual_quaternion_rows(chi[:, :6])))
    return chi, q, estimate.b_hat + chi[:, 6:]


@kernel
def sigma_poses_kernel(q_hat, b_hat, P, gamma):
    """sigma_poses' arithmetic, compiled: numpy's Cholesky (dpotrf), its sums of a row's
    three or four products from the first, the product with [q_hat]^L^T as numpy's dgemm; and
    the LAPACK info (> 0: P not positive definite, nothing computed)."""
    n = P.shape[0]
    L = np.empty((n, n)).T  # Fortran-ordered, as numpy hands its copy to dpotrf
    L[:, :] = P
    info = potrf_lower(L)
    m = 2 * n + 1
    chi, q, b = np.zeros((m, n)), np.empty((m, 8)), np.empty((m, n - 6))
    if info != 0:
        return chi, q, b, info
    for i in range(n):
        for j in range(n):
            l_ji = L[j, i] if j >= i else 0.0  # numpy's factor has its upper triangle zeroed
            chi[1 + i, j] = gamma * l_ji
            chi[n + 1 + i, j] = -gamma * l_ji
    X = np.empty((m, 8))  # reset_dual_quaternion_rows of chi[:, :6]
    for i in range(m):
        r0, r1, r2 = chi[i, 0], chi[i, 1], chi[i, 2]
        s2 = (r0 * r0 + r1 * r1) + r2 * r2
        if s2 <= 1.0:
            scale, q0 = 1.0, math.sqrt(max(1.0 - s2, 0.0))
        else:
            scale = 1.0 / math.sqrt(1.0 + s2)
            q0 = scale
        r0, r1, r2 = r0 * scale, r1 * scale, r2 * scale
        d0, d1, d2 = chi[i, 3], chi[i, 4], chi[i, 5]
        X[i, 0], X[i, 1], X[i, 2], X[i, 3] = q0, r0, r1, r2
        X[i, 4] = -((r0 * d0 + r1 * d1) + r2 * d2) / q0
        X[i, 5], X[i, 6], X[i, 7] = d0, d1, d2
    Y = gemm(1.0, _left_matrix_F(q_hat), X.T, 0.0, np.empty((m, 8)).T).T  # X [q_hat]^L^T
    for i in range(m):  # dq_normalize_rows
        p0, p1, p2, p3 = Y[i, 0], Y[i, 1], Y[i, 2], Y[i, 3]
        n2 = ((p0 * p0 + p1 * p1) + p2 * p2) + p3 * p3
        norm = math.sqrt(n2)
        d = (((p0 * Y[i, 4] + p1 * Y[i, 5]) + p2 * Y[i, 6]) + p3 * Y[i, 7]) / n2
        q[i, 0], q[i, 1], q[i, 2], q[i, 3] = p0 / norm, p1 / norm, p2 / norm, p3 / norm
        q[i, 4], q[i, 5] = Y[i, 4] - p0 * d, Y[i, 5] - p1 * d
        q[i, 6], q[i, 7] = Y[i, 6] - p2 * d, Y[i, 7] - p3 * d
        for j in range(n - 6):
            b[i, j] = b_hat[j] + chi[i, 6 + j]
    return chi, q, b, info


def mean_pose(
    q: np.ndarray, W_m: np.ndarray, q_0: np.ndarray, ut: UnscentedTransform
) -> tuple[np.ndarray, np.ndarray, int]:
    """The weighted mean of the poses q (rows) in the error space, from the guess q_0:
    q_bar <- q_bar reset(sum W_m vec(q_bar* q_i)) until that mean error is below
    ``ut.mean_tolerance``. Returns (q_bar, the errors vec(q_bar* q_i), the iterations)."""
    if compiled.ENABLED and q.dtype == float and W_m.dtype == float and q_0.dtype == float:
        return mean_pose_kernel(np.ascontiguousarray(q), np.ascontiguousarray(W_m),
                                np.array(q_0, dtype=float), ut.mean_iterations,
                                float(ut.mean_tolerance))  # fmt: skip
    q_bar = q_0
    for k in range(1, ut.mean_iterations + 1):
        e = pose_errors(q_bar, q)
        e_bar = W_m @ e
        if float(np.max(np.abs(e_bar))) < ut.mean_tolerance:
            return q_bar, e, k - 1
        q_bar = dq_normalize(dq_mul(q_bar, reset_dual_quaternion(e_bar)))
    return q_bar, pose_errors(q_bar, q), ut.mean_iterations


@kernel
def _left_matrix_F(a):
    """[a]^L (Eq. 38) of a dual quaternion, Fortran-ordered (as dgemm takes it)."""
    M = np.zeros((8, 8)).T
    for k in range(2):
        a0, a1, a2, a3 = a[4 * k], a[4 * k + 1], a[4 * k + 2], a[4 * k + 3]
        rows = ((a0, -a1, -a2, -a3), (a1, a0, -a3, a2), (a2, a3, a0, -a1), (a3, -a2, a1, a0))
        for i in range(4):
            for j in range(4):
                M[4 * k + i, j] = rows[i][j]
                if k == 0:
                    M[4 + i, 4 + j] = rows[i][j]
    return M


@kernel
def _pose_errors(q_bar, q):
    """pose_errors' arithmetic: q [q_bar*]^L^T as numpy's dgemm, each row in q_bar's
    hemisphere, its vector parts."""
    m = q.shape[0]
    conj = np.empty(8)
    conj[0], conj[4] = q_bar[0], q_bar[4]
    for j in (1, 2, 3, 5, 6, 7):
        conj[j] = -q_bar[j]
    Y = gemm(1.0, _left_matrix_F(conj), q.T, 0.0, np.empty((m, 8)).T).T
    e = np.empty((6, m)).T  # Fortran-ordered, as numpy's column selection gives it
    for i in range(m):
        sign = -1.0 if Y[i, 0] < 0.0 else 1.0
        for j, c in enumerate((1, 2, 3, 5, 6, 7)):
            e[i, j] = -Y[i, c] if sign < 0.0 else Y[i, c]
    return e


@inlinable
def _times_reset(a, v):
    """dq_normalize(dq_mul(a, reset_dual_quaternion(v))) of a pose a (8) and vector parts v
    (6), in a kernel: the reset (Eqs. 135, 136) and the normalisation (Eq. 125) with numpy's
    ddot, the products of dq_mul."""
    r, d = v[:3].copy(), v[3:].copy()
    s2 = dot(r, r)
    if s2 <= 1.0:
        q_r = np.array((math.sqrt(1.0 - s2), r[0], r[1], r[2]))
    else:
        root = math.sqrt(1.0 + s2)
        q_r = np.array((1.0 / root, r[0] / root, r[1] / root, r[2] / root))
    d_0 = -dot(q_r[1:].copy(), d) / q_r[0]
    p = dq_product(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7],
                   q_r[0], q_r[1], q_r[2], q_r[3], d_0, d[0], d[1], d[2])  # fmt: skip
    qr, qd = np.array((p[0], p[1], p[2], p[3])), np.array((p[4], p[5], p[6], p[7]))
    n2 = dot(qr, qr)
    norm, t = math.sqrt(n2), dot(qr, qd) / n2
    out = np.empty(8)
    for j in range(4):
        out[j] = qr[j] / norm
        out[4 + j] = qd[j] - qr[j] * t
    return out


@kernel
def mean_pose_kernel(q, W_m, q_0, iterations, tolerance):
    """mean_pose's arithmetic, compiled: numpy's dgemv for W_m e (e Fortran-ordered, as
    numpy's), its ddot in the reset and the normalisation, the products of dq_mul."""
    q_bar = q_0.copy()
    for k in range(1, iterations + 1):
        e = _pose_errors(q_bar, q)
        e_bar = gemv(1.0, e, W_m, 0.0, np.empty(6), True)
        largest = 0.0
        for v in e_bar:
            if v != v:
                largest = v
                break
            largest = max(largest, abs(v))
        if largest < tolerance:
            return q_bar, e, k - 1
        q_bar = _times_reset(q_bar, e_bar)
    return q_bar, _pose_errors(q_bar, q), iterations


def process_noise(w_hat: np.ndarray, dt: float, Q: np.ndarray, substeps: int = 1) -> np.ndarray:
    """Q_d: the covariance the process noise adds over dt, Eq. (92) from P = 0 with the
    DQ-MEKF's RK4 step (``substeps`` of them) at the mean dual velocity w_hat."""
    F, G = process_jacobians(w_hat)
    return noise_covariance(F, G @ Q @ G.T, dt, substeps)


def propagate(
    estimate: DqMekfEstimate,
    w_m: np.ndarray,
    dt: float,
    Q: np.ndarray,
    ut: UnscentedTransform = UnscentedTransform(),
    substeps: int = 1,
) -> DqMekfEstimate:
    """Time update over dt with w_m held (the inputs and result of
    :func:`dqdrake.estimation.dq_mekf.propagate`; velocity-free with w_m = 0 and a zero
    Q_omega block, §4.4)."""
    W_m, W_c, _ = ut.weights()
    _, q, b = sigma_poses(estimate, ut)
    q = dq_normalize_rows(dq_mul_rows(q, dq_exp_rows(0.5 * dt * (w_m - b))))  # Eq. (115)
    q_bar, e, _ = mean_pose(q, W_m, q[0], ut)
    b_bar = W_m @ b
    x = np.hstack((e, b - b_bar))
    dx = x - W_m @ x
    P = (dx.T * W_c) @ dx + process_noise(w_m - estimate.b_hat, dt, Q, substeps)
    return DqMekfEstimate(q_bar, b_bar, 0.5 * (P + P.T))


def _pose_measurement(q: np.ndarray) -> np.ndarray:
    return q  # z = q (Eq. 130)


def _pose_position_measurement(q: np.ndarray) -> np.ndarray:
    """z7 = [q_r (4), r^I_B/I = 2 q_d q_r* (3)] (Eqs. 45, 137) per row."""
    z = np.empty((len(q), 8))
    z[:, :4] = q[:, :4]
    _quat_mul(2.0 * q[:, 4:], q[:, :4] * np.array([1.0, -1.0, -1.0, -1.0]), z[:, 4:])
    return np.delete(z, 4, axis=1)  # the scalar part of 2 q_d q_r* is q_r . q_d = 0


def apply_update(
    estimate, z: np.ndarray, h, R: np.ndarray, ut: UnscentedTransform
) -> tuple[DqMekfEstimate, Innovation]:
    """The unscented measurement update for a measurement z of model h (rows of poses to
    rows of predicted measurements) and noise covariance R, then the DQ-MEKF's reset of q_hat
    (Eq. 133) and additive update of b_hat; the estimate as in :func:`sigma_poses`, the
    result of its type."""
    W_m, W_c, _ = ut.weights(len(estimate.P))
    chi, q, _ = sigma_poses(estimate, ut)
    Z = h(q)
    dz = Z - W_m @ Z
    S = (dz.T * W_c) @ dz + R
    P_xz = ((chi - W_m @ chi).T * W_c) @ dz
    K = np.linalg.solve(S, P_xz.T).T  # S symmetric
    nu = z - W_m @ Z
    dx = K @ nu
    P = estimate.P - K @ S @ K.T
    q_plus = dq_normalize(dq_mul(estimate.q_hat, reset_dual_quaternion(dx[:6])))  # Eq. (133)
    return (
        type(estimate)(q_plus, estimate.b_hat + dx[6:], 0.5 * (P + P.T)),
        Innovation(nu, 0.5 * (S + S.T)),
    )


def update_pose(
    estimate,
    q_m: np.ndarray,
    R: np.ndarray,
    ut: UnscentedTransform = UnscentedTransform(),
) -> tuple[DqMekfEstimate, Innovation]:
    """Measurement update with a measured pose q_m (8) of covariance R (8x8), Eq. (130); q_m
    is taken in the sign closest to q_hat. The estimate as in :func:`sigma_poses` (the
    DQ-UKF's, or the IMU variant's of :mod:`dqdrake.estimation.dq_ukf_imu`)."""
    q_hat, b_hat, P = estimate.q_hat, estimate.b_hat, estimate.P
    if compiled.ENABLED and all(a.dtype == float for a in (q_hat, b_hat, P)):
        W_m, W_c, gamma = ut.weights(len(P))
        solved, q_plus, b_plus, P_plus, nu, S = update_pose_kernel(
            *(np.ascontiguousarray(a) for a in (q_hat, b_hat, P)),
            np.ascontiguousarray(q_m, dtype=float), np.ascontiguousarray(R, dtype=float),
            W_m, W_c, gamma,
        )  # fmt: skip
        if solved:
            return type(estimate)(q_plus, b_plus, P_plus), Innovation(nu, S)
    return apply_update(estimate, aligned(q_m, q_hat), _pose_measurement, R, ut)


@inlinable
def weighted_rows(d, W):
    """d with row i times W[i] (the transpose of numpy's d.T * W)."""
    out = np.empty(d.shape)
    for i in range(d.shape[0]):
        for j in range(d.shape[1]):
            out[i, j] = d[i, j] * W[i]
    return out


@kernel
def update_pose_kernel(q_hat, b_hat, P, q_m, R, W_m, W_c, gamma):
    """update_pose's arithmetic (C-ordered arrays), with the BLAS and LAPACK calls numpy's
    products and solve make (:func:`~dqdrake.compiled.lapack.matmul_T`, dgemv, dgesv):
    (solved, q_hat+, b_hat+, P+, nu, S); not solved, nothing computed, when P is not
    positive definite or S is singular (update_pose's numpy path then raises)."""
    n = P.shape[0]
    z = -q_m if dot(q_m[:4], q_hat[:4]) < 0.0 else q_m.copy()  # aligned
    chi, q, _, info = sigma_poses_kernel(q_hat, b_hat, P, gamma)
    if info != 0:
        return False, q_hat, b_hat, P, z, R
    z_bar = gemv(1.0, q.T, W_m, 0.0, np.empty(8), False)  # W_m @ Z, Z = q (Eq. 130)
    dz = q - z_bar
    S = matmul_T(weighted_rows(dz, W_c).T, dz).T
    S += R
    chi_bar = gemv(1.0, chi.T, W_m, 0.0, np.empty(n), False)
    X = matmul_T(weighted_rows(chi - chi_bar, W_c).T, dz)  # P_xz^T, Fortran-ordered
    factor = fortran(8, 8)
    factor[:, :] = S
    if gesv(factor, X, np.empty(8, np.int32)) != 0:  # X = S^-1 P_xz^T = K^T
        return False, q_hat, b_hat, P, z, R
    K = fortran(n, 8)  # the layout of numpy's K, the transpose of its solve's result
    K[:, :] = X.T
    nu = z - z_bar
    dx = gemv(1.0, K, nu, 0.0, np.empty(n), False)
    KSK = matmul_T(matmul_T(K, S).T, K.T).T
    q_plus = _times_reset(q_hat, dx[:6].copy())
    return True, q_plus, b_hat + dx[6:], symmetrized(P - KSK), nu, symmetrized(S)


def update_pose_position(
    estimate: DqMekfEstimate,
    q_m: np.ndarray,
    r_m_I: np.ndarray,
    R: np.ndarray,
    ut: UnscentedTransform = UnscentedTransform(),
) -> tuple[DqMekfEstimate, Innovation]:
    """Measurement update with a measured attitude q_m (4) and position r^I_B/I (3) of
    covariance R (7x7), Eq. (137); q_m is taken in the sign closest to q_hat."""
    z = np.concatenate((aligned(q_m, estimate.q_hat), r_m_I))
    return apply_update(estimate, z, _pose_position_measurement, R, ut)
