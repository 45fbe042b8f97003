"""The Kalman-filter steps every filter of Chapter 4 shares (§4.1)."""

from __future__ import annotations

import numpy as np

import dqdrake.compiled as compiled
from dqdrake.compiled import inlinable, kernel
from dqdrake.compiled.lapack import matmul_T


def covariance_step(P: np.ndarray, F: np.ndarray, GQG: np.ndarray, h: float) -> np.ndarray:
    """One RK4 step of P' = F P + P F^T + G Q G^T (Eq. 92), symmetrised."""

    def rate(P_: np.ndarray) -> np.ndarray:
        FP = F @ P_
        return FP + FP.T + GQG

    m1 = rate(P)
    m2 = rate(P + 0.5 * h * m1)
    m3 = rate(P + 0.5 * h * m2)
    m4 = rate(P + h * m3)
    P = P + h / 6.0 * (m1 + 2 * m2 + 2 * m3 + m4)
    return 0.5 * (P + P.T)


def noise_covariance(F: np.ndarray, GQG: np.ndarray, dt: float, substeps: int = 1) -> np.ndarray:
    """Q_d, the covariance the process noise alone adds over dt: Eq. (92) from P = 0 by
    ``substeps`` of :func:`covariance_step` (the unscented filters' additive noise); compiled
    for float F (C- or Fortran-ordered) and a C-ordered GQG."""
    if (
        compiled.ENABLED
        and F.dtype == float
        and GQG.dtype == float
        and GQG.flags.c_contiguous
        and (F.flags.c_contiguous or F.flags.f_contiguous)
    ):
        return noise_covariance_kernel(F, GQG, float(dt), int(substeps))
    h = dt / substeps
    Q_d = np.zeros_like(F)
    for _ in range(substeps):
        Q_d = covariance_step(Q_d, F, GQG, h)
    return Q_d


@kernel
def noise_covariance_kernel(F, GQG, dt, substeps):
    """noise_covariance's arithmetic: each F P the dgemm numpy's matmul makes for F's layout
    (``matmul_T``; P C-ordered), the elementwise steps of covariance_step in the same order."""
    n = F.shape[0]
    h = dt / substeps
    P = np.zeros((n, n))
    for _ in range(substeps):
        rates = []
        P_ = P
        for w in (0.0, 0.5 * h, 0.5 * h, h):
            if w > 0.0:
                P_ = P + w * rates[-1]
            FP = matmul_T(F, P_).T
            rates.append(FP + FP.T + GQG)
        m1, m2, m3, m4 = rates[0], rates[1], rates[2], rates[3]
        P = P + h / 6.0 * (m1 + 2 * m2 + 2 * m3 + m4)
        P = 0.5 * (P + P.T)
    return P


@inlinable
def symmetrized(M: np.ndarray) -> np.ndarray:
    """0.5 (M + M^T), C-ordered, in a kernel (M of either layout): the symmetric part every
    filter's covariance ends a step with, numpy's elementwise arithmetic."""
    n = M.shape[0]
    out = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            out[i, j] = 0.5 * (M[i, j] + M[j, i])
    return out


def kalman_update(
    P: np.ndarray, H: np.ndarray, R: np.ndarray, nu: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(dx, P+, S) for innovation nu: S = H P H^T + R (Eq. 102), K = P H^T S^-1 (Eq. 98),
    dx = K nu (Eq. 96), and the Joseph form (Eq. 101)."""
    S = H @ P @ H.T + R
    K = np.linalg.solve(S, H @ P).T  # S and P symmetric
    I_KH = np.eye(P.shape[0]) - K @ H
    P_plus = I_KH @ P @ I_KH.T + K @ R @ K.T
    return K @ nu, 0.5 * (P_plus + P_plus.T), S
