"""The DQ-MEKF with rate-gyro and accelerometer measurements (seed §4.5), as plain functions.

Measurements: omega_m = omega^B_B/I + b_omega + eta_omega (rate gyro) and
n_m = n^B_A/I + b_n + eta_n (Eq. 140): the specific force at the accelerometer A, divided by the
scaling constant c. There is no velocity measurement, so b_v = -v^B_B/I (Eq. 147) and its
time derivative comes from the kinematics (Eqs. 148-150) instead of a random walk.

State: the pose estimate q_hat = q_BI (8), b_hat = [b_omega, b_v, b_n] (9) and the covariance P
(15x15) of the error state x15 = [vec(dq), b_omega, b_v, b_n] (Eq. 151).

Gravity: the body's acceleration is c n + q* g_I q minus the lever-arm terms. For a physical
accelerometer, n = (a - g)/c (the proper acceleration: at rest it reads "up", as Drake's
Accelerometer and :class:`dqdrake.sensors.RigidBodyImu` do), ``g_I`` is the gravitational
acceleration ([0, 0, +9.81] on the platform, K_I down). The seed's IMU reports n = (a + g)/c
instead (§6.2 item 3), and its Eq. (148), a = c n - q* g^I q, is written for that convention
with g^I the gravity; feed such measurements with g_I = -g. F15 below carries -2[q* g_I q]^x.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
from scipy.linalg.blas import dgemm
from scipy.linalg.lapack import dposv

import dqdrake.compiled as compiled
from dqdrake.algebra import dq_conj, dq_left_matrix
from dqdrake.compiled import inlinable, kernel
from dqdrake.compiled.lapack import dot, fortran, gemm, gemv, posv
from dqdrake.estimation.dq_mekf import Innovation, aligned
from dqdrake.estimation.kalman import symmetrized
from dqdrake.sensors.imu_model import ImuModel

_SCALAR_20 = [0, 4, 8, 12, 16]


def _gather(shape, blocks) -> tuple[np.ndarray, np.ndarray]:
    """(index, sign) with v[index] * sign the array of the given shape built from a vector v:
    ``blocks`` maps (row, column) slices to signed codes, k for v[k - 1], -k for -v[k - 1]
    and 0 for 0."""
    codes = np.zeros(shape, dtype=int)
    for where, block in blocks:
        codes[where] = block
    return np.maximum(np.abs(codes) - 1, 0), np.sign(codes).astype(float)


def _skew_codes(x1, x2, x3):
    """The codes of [x]^x (Eq. 12)."""
    return [[0, -x3, x2], [x3, 0, -x1], [-x2, x1, 0]]


def _diagonal_codes(x):
    return [[x, 0, 0], [0, x, 0], [0, 0, x]]


def _block(k, i, j):
    """Block (i, j) (3x3) of array k of a stack of 15x15 arrays."""
    return (k, slice(3 * i, 3 * i + 3), slice(3 * j, 3 * j + 3))


# The codes of the values _jacobians gathers F and G from: [1/2, 1, c, omega_hat, b_v_hat,
# 2 g_B, the 3x3 lever term by rows].
_HALF, _ONE, _C, _W, _V, _TWO_G, _LEVER = 1, 2, 3, (4, 5, 6), (7, 8, 9), (10, 11, 12), 13
_MINUS_W = _skew_codes(*(-k for k in _W))
_LEVER_CODES = np.arange(_LEVER, _LEVER + 9).reshape(3, 3)
_FG_INDEX, _FG_SIGN = _gather(
    (2, 15, 15),
    [
        (_block(0, 0, 0), _MINUS_W),
        (_block(0, 0, 2), _diagonal_codes(-_HALF)),
        (_block(0, 1, 0), _skew_codes(*_V)),  # -[v_hat]^x with v_hat = -b_v (Eq. 147)
        (_block(0, 1, 1), _MINUS_W),
        (_block(0, 1, 3), _diagonal_codes(-_HALF)),
        (_block(0, 3, 0), _skew_codes(*(-k for k in _TWO_G))),
        (_block(0, 3, 2), _LEVER_CODES),
        (_block(0, 3, 3), _MINUS_W),
        (_block(0, 3, 4), _diagonal_codes(_C)),
        (_block(1, 0, 0), _diagonal_codes(-_HALF)),
        (_block(1, 1, 1), _diagonal_codes(-_HALF)),
        (_block(1, 2, 2), _diagonal_codes(_ONE)),
        (_block(1, 3, 0), _LEVER_CODES),
        (_block(1, 3, 3), _diagonal_codes(_C)),
        (_block(1, 4, 4), _diagonal_codes(_ONE)),
    ],
)
# Transposed, so that the gathered F and G are Fortran-ordered (for BLAS).
_FG_INDEX_T = np.ascontiguousarray(_FG_INDEX.transpose(0, 2, 1))
_FG_SIGN_T = np.ascontiguousarray(_FG_SIGN.transpose(0, 2, 1))
# [q_hat]^L_8x6 (Eq. 40), the columns 1-3 and 5-7 of [q_hat]^L (Eq. 38): code k + 1 for
# q_hat[k].
_L_INDEX, _L_SIGN = _gather(
    (8, 6),
    [
        (
            slice(None),
            [
                [-2, -3, -4, 0, 0, 0],
                [1, -4, 3, 0, 0, 0],
                [4, 1, -2, 0, 0, 0],
                [-3, 2, 1, 0, 0, 0],
                [-6, -7, -8, -2, -3, -4],
                [5, -8, 7, 1, -4, 3],
                [8, 5, -6, 4, 1, -2],
                [-7, 6, 5, -3, 2, 1],
            ],
        )
    ],
)


@dc.dataclass(frozen=True)
class DqMekfImuEstimate:
    """q_hat (8), b_hat = [b_omega, b_v, b_n] (9) and P (15x15) at one instant."""

    q_hat: np.ndarray
    b_hat: np.ndarray
    P: np.ndarray


@inlinable
def gravity_in_body(q0, q1, q2, q3, g1, g2, g3):
    """R(q)^T g_I = g - 2 q0 (q_v x g) + 2 q_v x (q_v x g), the transpose of the rotation
    matrix I + 2 q0 [q_v]^x + 2 [q_v]^x^2 of Eq. (20) (the form quat_to_rotation evaluates),
    on Python floats (or on equal-length arrays, one entry per sigma point)."""
    t1, t2, t3 = q2 * g3 - q3 * g2, q3 * g1 - q1 * g3, q1 * g2 - q2 * g1
    return (
        g1 + 2.0 * (q2 * t3 - q3 * t2 - q0 * t1),
        g2 + 2.0 * (q3 * t1 - q1 * t3 - q0 * t2),
        g3 + 2.0 * (q1 * t2 - q2 * t1 - q0 * t3),
    )


@inlinable
def process_jacobians_T(w1, w2, w3, v1, v2, v3, g1, g2, g3, r1, r2, r3, c) -> np.ndarray:
    """[F^T, G^T] (2x15x15; F and G Fortran-ordered) of process_jacobians from omega_hat,
    b_v_hat, g_B = q_hat* g_I q_hat, r_A and c, on Python floats."""
    # d(b_v')/d(b_omega) (Eq. 149): the Coriolis term -[b_v]^x and the centripetal lever-arm
    # terms [omega x r]^x + [omega]^x [r]^x, with [omega]^x [r]^x = r omega^T - (omega . r) I.
    s1, s2, s3 = w2 * r3 - w3 * r2, w3 * r1 - w1 * r3, w1 * r2 - w2 * r1
    values = np.array(
        (
            0.5, 1.0, c, w1, w2, w3, v1, v2, v3, 2.0 * g1, 2.0 * g2, 2.0 * g3,
            -(w2 * r2 + w3 * r3), v3 - s3 + r1 * w2, s2 - v2 + r1 * w3,
            s3 - v3 + r2 * w1, -(w1 * r1 + w3 * r3), v1 - s1 + r2 * w3,
            v2 - s2 + r3 * w1, s1 - v1 + r3 * w2, -(w1 * r1 + w2 * r2),
        )
    )  # fmt: skip
    return values[_FG_INDEX_T] * _FG_SIGN_T


def _jacobians(*args) -> np.ndarray:
    """[F, G] (2x15x15) of process_jacobians (the arguments of :func:`process_jacobians_T`)."""
    return process_jacobians_T(*args).transpose(0, 2, 1)


def process_jacobians(
    q_hat: np.ndarray, omega_hat: np.ndarray, b_v_hat: np.ndarray, imu: ImuModel
) -> tuple[np.ndarray, np.ndarray]:
    """F_15x15 and G_15x15 (after Eq. 151) for the noise w15 = [eta_omega, eta_v, eta_b_omega,
    eta_n, eta_b_n]; eta_v has zero covariance (Q15 of Eq. 153)."""
    q0, q1, q2, q3 = np.asarray(q_hat[:4], dtype=float).tolist()
    F, G = _jacobians(
        *np.asarray(omega_hat, dtype=float).tolist(),
        *np.asarray(b_v_hat, dtype=float).tolist(),
        *gravity_in_body(q0, q1, q2, q3, *imu.g_I.tolist()),
        *imu.r_AB_B.tolist(),
        float(imu.c),
    )
    return F, G


def process_noise(
    Q_omega: np.ndarray, Q_b_omega: np.ndarray, Q_n: np.ndarray, Q_b_n: np.ndarray
) -> np.ndarray:
    """Q15 = blkdiag(Q_omega, 0, Q_b_omega, Q_n, Q_b_n) (Eq. 153), from 3x3 blocks."""
    Q = np.zeros((15, 15))
    for k, block in zip((0, 2, 3, 4), (Q_omega, Q_b_omega, Q_n, Q_b_n), strict=True):
        Q[3 * k : 3 * k + 3, 3 * k : 3 * k + 3] = block
    return Q


def initial_covariance(q_hat: np.ndarray, P20_tilde: np.ndarray) -> np.ndarray:
    """P15(t0) from the covariance of [q (8), b_omega dual (8), b_n (4)]: P20 = S P20~ S^T
    (Eqs. 154-155) without the five scalar rows and columns."""
    if np.shape(P20_tilde) != (20, 20):
        raise ValueError(f"P20_tilde must be 20x20, got shape {np.shape(P20_tilde)}")
    S = np.eye(20)
    S[:8, :8] = dq_left_matrix(dq_conj(q_hat))
    P20 = S @ P20_tilde @ S.T
    keep = [k for k in range(20) if k not in _SCALAR_20]
    return P20[np.ix_(keep, keep)]


def _covariance_step(P: np.ndarray, A: np.ndarray, D: np.ndarray) -> np.ndarray:
    """The RK4 step of P' = F P + (F P)^T + G Q G^T (Eq. 92) that kalman.covariance_step takes,
    for A = h F and D = h G Q G^T (Fortran-ordered). The equation is linear, so its four stages
    sum to P + U4: U1 = L(P) + D, U2 = U1 + L(U1)/4, U3 = U1 + L(U2)/3, U4 = U1 + L(U3)/2 with
    L(X) = A X + X^T A^T (two BLAS products each); symmetrised as there."""
    U1 = dgemm(1.0, P.T, A, 1.0, dgemm(1.0, A, P.T, 1.0, D, trans_b=1), trans_b=1, overwrite_c=1)
    U = U1
    for w in (0.25, 1.0 / 3.0, 0.5):
        AU = dgemm(w, A, U, 1.0, U1)
        U = dgemm(w, U, A, 1.0, AU, trans_a=1, trans_b=1, overwrite_c=1)
    U += P
    return 0.5 * (U + U.T)


@inlinable
def state_rates(y, k, s, held):
    """d/dt [q_hat (8), b_v (3)] at y + s k, on Python floats (or on equal-length arrays: one
    entry per sigma point), for held = [u, omega, e, g_I]:
    1/2 q_hat w_hat = q_hat [0, u, 0, -b_v/2] (Eqs. 115, 28) with u = omega/2, and Eq. (150)
    -omega x b_v + e - q_hat* g_I q_hat with e = -c n_hat + omega x (omega x r_A)."""
    u1, u2, u3, w1, w2, w3, e1, e2, e3, g1, g2, g3 = held
    a0, a1, a2, a3, a4, a5, a6, a7, v1, v2, v3 = y
    k0, k1, k2, k3, k4, k5, k6, k7, k8, k9, k10 = k
    a0, a1, a2, a3 = a0 + s * k0, a1 + s * k1, a2 + s * k2, a3 + s * k3
    a4, a5, a6, a7 = a4 + s * k4, a5 + s * k5, a6 + s * k6, a7 + s * k7
    v1, v2, v3 = v1 + s * k8, v2 + s * k9, v3 + s * k10
    p1, p2, p3 = -0.5 * v1, -0.5 * v2, -0.5 * v3
    g_B1, g_B2, g_B3 = gravity_in_body(a0, a1, a2, a3, g1, g2, g3)
    return (
        -a1 * u1 - a2 * u2 - a3 * u3,
        a0 * u1 + a2 * u3 - a3 * u2,
        a0 * u2 - a1 * u3 + a3 * u1,
        a0 * u3 + a1 * u2 - a2 * u1,
        -a1 * p1 - a2 * p2 - a3 * p3 - a5 * u1 - a6 * u2 - a7 * u3,
        a0 * p1 + a2 * p3 - a3 * p2 + a4 * u1 + a6 * u3 - a7 * u2,
        a0 * p2 - a1 * p3 + a3 * p1 + a4 * u2 - a5 * u3 + a7 * u1,
        a0 * p3 + a1 * p2 - a2 * p1 + a4 * u3 + a5 * u2 - a6 * u1,
        e1 - (w2 * v3 - w3 * v2) - g_B1,
        e2 - (w3 * v1 - w1 * v3) - g_B2,
        e3 - (w1 * v2 - w2 * v1) - g_B3,
    )


@inlinable
def held_inputs(w1, w2, w3, n1, n2, n3, r_A, c: float, g_I) -> tuple:
    """The ``held`` of :func:`state_rates` over a step, [u = omega/2, omega, e, g_I], from
    omega_hat = (w1, w2, w3) and n_hat = (n1, n2, n3) (Python floats, or equal-length arrays:
    one entry per sigma point): d/dt b_v = -d/dt v^B with v = -b_v and the angular acceleration
    neglected (Eq. 150), -omega x b_v - c n_hat - q* g_I q + omega x (omega x r_A), the last two
    held over the step, e = -c n_hat + omega x (omega x r_A)."""
    r1, r2, r3 = r_A
    s1, s2, s3 = w2 * r3 - w3 * r2, w3 * r1 - w1 * r3, w1 * r2 - w2 * r1
    e1 = w2 * s3 - w3 * s2 - c * n1
    e2 = w3 * s1 - w1 * s3 - c * n2
    e3 = w1 * s2 - w2 * s1 - c * n3
    return (0.5 * w1, 0.5 * w2, 0.5 * w3, w1, w2, w3, e1, e2, e3, *g_I)


@inlinable
def mean_substeps(y: list, held: tuple, h: float, substeps: int, sqrt=math.sqrt) -> list:
    """[q_hat (8), b_v (3)] (a list of Python floats, or of equal-length arrays with ``sqrt``
    np.sqrt) after ``substeps`` RK4 steps of h of :func:`state_rates`, the pose renormalised
    after each (Eq. 125, as dq_normalize)."""
    half, sixth = 0.5 * h, h / 6.0
    for _ in range(substeps):
        k1 = state_rates(y, y, 0.0, held)
        k2 = state_rates(y, k1, half, held)
        k3 = state_rates(y, k2, half, held)
        k4 = state_rates(y, k3, h, held)
        a0, a1, a2, a3, a4, a5, a6, a7, v1, v2, v3 = [
            y[i] + sixth * (k1[i] + k4[i] + 2.0 * (k2[i] + k3[i])) for i in range(11)
        ]
        n2 = a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3
        norm, d = sqrt(n2), (a0 * a4 + a1 * a5 + a2 * a6 + a3 * a7) / n2
        y = [a0 / norm, a1 / norm, a2 / norm, a3 / norm]
        y += [a4 - a0 * d, a5 - a1 * d, a6 - a2 * d, a7 - a3 * d, v1, v2, v3]
    return y


def propagate(
    estimate: DqMekfImuEstimate,
    omega_m: np.ndarray,
    n_m: np.ndarray,
    dt: float,
    Q: np.ndarray,
    imu: ImuModel,
    substeps: int = 1,
) -> DqMekfImuEstimate:
    """Time update over dt with omega_m and n_m held (§4.5.1): q_hat by Eq. (115) with
    w_hat = [omega_m - b_omega, -b_v], b_v by Eq. (150), b_omega and b_n constant (Eqs. 146,
    143); RK4 sub-steps, the pose renormalised after each (Eq. 125); P by Eq. (92)."""
    if compiled.ENABLED:
        q, b, P = _propagate_kernel(
            *(np.ascontiguousarray(a, dtype=float) for a in (estimate.q_hat, estimate.b_hat)),
            np.ascontiguousarray(estimate.P, dtype=float),
            *(np.ascontiguousarray(a, dtype=float) for a in (omega_m, n_m)),
            float(dt),
            int(substeps),
            np.ascontiguousarray(Q, dtype=float),
            imu.r_AB_B,
            imu.g_I,
            float(imu.c),
        )
        return DqMekfImuEstimate(q, b, P)
    y = np.asarray(estimate.q_hat, dtype=float).tolist()
    b = np.asarray(estimate.b_hat, dtype=float).tolist()
    o1, o2, o3 = np.asarray(omega_m, dtype=float).tolist()
    m1, m2, m3 = np.asarray(n_m, dtype=float).tolist()
    r1, r2, r3 = imu.r_AB_B.tolist()
    g_I = imu.g_I.tolist()
    c = float(imu.c)
    w1, w2, w3 = o1 - b[0], o2 - b[1], o3 - b[2]
    y += b[3:6]
    g_B = gravity_in_body(*y[:4], *g_I)
    h = dt / substeps
    F, G = _jacobians(w1, w2, w3, *b[3:6], *g_B, r1, r2, r3, c)
    Q_T = np.asarray(Q, dtype=float).T
    A, D = h * F, dgemm(h, dgemm(1.0, G, Q_T, trans_b=1), G, trans_b=1)  # h G Q G^T
    held = held_inputs(w1, w2, w3, m1 - b[6], m2 - b[7], m3 - b[8], (r1, r2, r3), c, g_I)
    y = mean_substeps(y, held, h, substeps)
    P = np.asarray(estimate.P, dtype=float)
    for _ in range(substeps):
        P = _covariance_step(P, A, D)
    b[3:6] = y[8:]
    return DqMekfImuEstimate(np.array(y[:8]), np.array(b), P)


@inlinable
def _covariance_step_compiled(P: np.ndarray, A: np.ndarray, D: np.ndarray) -> np.ndarray:
    """:func:`_covariance_step` in a kernel (P C-ordered, A and D Fortran-ordered): the same
    dgemm calls on the same operands; the result C-ordered."""
    P_T = P.T
    U1 = gemm(1.0, A, P_T, 1.0, D.T.copy().T, trans_b=True)
    gemm(1.0, P_T, A, 1.0, U1, trans_b=True)
    U = U1
    for w in (0.25, 1.0 / 3.0, 0.5):
        AU = gemm(w, A, U, 1.0, U1.T.copy().T)
        U = gemm(w, U, A, 1.0, AU, trans_a=True, trans_b=True)
    U += P
    return symmetrized(U)


@kernel
def _propagate_kernel(q_hat, b_hat, P, omega_m, n_m, dt, substeps, Q, r_A, g_I, c):
    """:func:`propagate`'s arithmetic on arrays (q_hat, b_hat, P, omega_m, n_m, Q
    C-ordered): (q_hat, b_hat, P) after dt."""
    b = b_hat.copy()
    w1, w2, w3 = omega_m[0] - b[0], omega_m[1] - b[1], omega_m[2] - b[2]
    y = [q_hat[0], q_hat[1], q_hat[2], q_hat[3], q_hat[4], q_hat[5], q_hat[6], q_hat[7]]
    y += [b[3], b[4], b[5]]
    g1, g2, g3 = g_I[0], g_I[1], g_I[2]
    r1, r2, r3 = r_A[0], r_A[1], r_A[2]
    g_B1, g_B2, g_B3 = gravity_in_body(y[0], y[1], y[2], y[3], g1, g2, g3)
    h = dt / substeps
    FG_T = process_jacobians_T(w1, w2, w3, b[3], b[4], b[5], g_B1, g_B2, g_B3, r1, r2, r3, c)
    A, G = (h * FG_T[0]).T, FG_T[1].T
    D = gemm(h, gemm(1.0, G, Q.T, 0.0, fortran(15, 15), trans_b=True), G, 0.0,
             fortran(15, 15), trans_b=True)  # fmt: skip
    n1, n2, n3 = n_m[0] - b[6], n_m[1] - b[7], n_m[2] - b[8]
    held = held_inputs(w1, w2, w3, n1, n2, n3, (r1, r2, r3), c, (g1, g2, g3))
    y = mean_substeps(y, held, h, substeps)
    for _ in range(substeps):
        P = _covariance_step_compiled(P, A, D)
    b[3], b[4], b[5] = y[8], y[9], y[10]
    return np.array((y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7])), b, P


def _left_matrix_8x6(q_hat: np.ndarray) -> np.ndarray:
    """[q_hat]^L_8x6 (Eq. 40)."""
    return np.asarray(q_hat, dtype=float)[_L_INDEX] * _L_SIGN


def pose_measurement_jacobian(q_hat: np.ndarray) -> np.ndarray:
    """H_8x15 = [[q_hat]^L_8x6, 0_8x9] (Eq. 156)."""
    H = np.zeros((8, 15))
    H[:, :6] = _left_matrix_8x6(q_hat)
    return H


@inlinable
def _reset(q, dx):
    """q_hat+ = q_hat dq (Eq. 133), renormalised (Eq. 125), with dq the unit dual quaternion
    of vector parts dx (6) by Eq. (135), or (136) when |dx_r| > 1: dq_mekf.apply_update's
    reset_dual_quaternion, dq_mul and dq_normalize on Python floats."""
    a0, a1, a2, a3, a4, a5, a6, a7 = q
    x1, x2, x3, d1, d2, d3 = dx
    s2 = x1 * x1 + x2 * x2 + x3 * x3
    if s2 <= 1.0:
        r0, r1, r2, r3 = math.sqrt(1.0 - s2), x1, x2, x3
    else:
        s = math.sqrt(1.0 + s2)
        r0, r1, r2, r3 = 1.0 / s, x1 / s, x2 / s, x3 / s
    d0 = -(r1 * d1 + r2 * d2 + r3 * d3) / r0  # q_r . q_d = 0 (Eq. 46)
    # Eq. (28): real part a_r r, dual part a_r d + a_d r.
    b0 = a0 * r0 - a1 * r1 - a2 * r2 - a3 * r3
    b1 = a0 * r1 + a1 * r0 + a2 * r3 - a3 * r2
    b2 = a0 * r2 - a1 * r3 + a2 * r0 + a3 * r1
    b3 = a0 * r3 + a1 * r2 - a2 * r1 + a3 * r0
    b4 = a0 * d0 - a1 * d1 - a2 * d2 - a3 * d3 + a4 * r0 - a5 * r1 - a6 * r2 - a7 * r3
    b5 = a0 * d1 + a1 * d0 + a2 * d3 - a3 * d2 + a4 * r1 + a5 * r0 + a6 * r3 - a7 * r2
    b6 = a0 * d2 - a1 * d3 + a2 * d0 + a3 * d1 + a4 * r2 - a5 * r3 + a6 * r0 + a7 * r1
    b7 = a0 * d3 + a1 * d2 - a2 * d1 + a3 * d0 + a4 * r3 + a5 * r2 - a6 * r1 + a7 * r0
    n2 = b0 * b0 + b1 * b1 + b2 * b2 + b3 * b3
    norm, d = math.sqrt(n2), (b0 * b4 + b1 * b5 + b2 * b6 + b3 * b7) / n2
    return np.array(
        (
            b0 / norm,
            b1 / norm,
            b2 / norm,
            b3 / norm,
            b4 - b0 * d,
            b5 - b1 * d,
            b6 - b2 * d,
            b7 - b3 * d,
        )
    )


def update_pose(
    estimate: DqMekfImuEstimate, q_m: np.ndarray, R: np.ndarray
) -> tuple[DqMekfImuEstimate, Innovation]:
    """Measurement update with a measured pose q_m (8, taken in q_hat's hemisphere) of
    covariance R (8x8): Eqs. (130), (156)-(157), the reset (133)-(136) and b_n+ = b_n- + db_n.

    The steps of kalman.kalman_update and dq_mekf.apply_update, on the nonzero columns
    L = [q_hat]^L_8x6 of H: H P = L P[:6], S = (H P)[:, :6] L^T + R (Eq. 102),
    K^T = S^-1 H P (Eq. 98; S is symmetric positive definite: Cholesky), and the Joseph form
    (Eq. 101) (I - K H) P (I - K H)^T + K R K^T = M + (K R - M[:, :6] L^T) K^T with
    M = P - K H P."""
    if compiled.ENABLED:
        solved, q_plus, b_plus, P_plus, nu, S = _update_kernel(
            *(np.ascontiguousarray(a, dtype=float) for a in (estimate.q_hat, estimate.b_hat)),
            np.ascontiguousarray(estimate.P, dtype=float),
            np.ascontiguousarray(q_m, dtype=float),
            np.ascontiguousarray(R, dtype=float),
        )
        if solved:
            return DqMekfImuEstimate(q_plus, b_plus, P_plus), Innovation(nu, S)
    q, P = estimate.q_hat, np.asarray(estimate.P, dtype=float)
    # z_hat = q_hat dq with dq = 1.
    nu = aligned(q_m, q) - q
    L = _left_matrix_8x6(q)
    HP = L @ P[:6]
    S = HP[:, :6] @ L.T + R
    _, K_T, info = dposv(S, HP)
    if info != 0:  # S not positive definite: LU, as kalman_update
        K_T = np.linalg.solve(S, HP)
    K = K_T.T
    M = P - K @ HP
    P_plus = M + (K @ R - M[:, :6] @ L.T) @ K_T
    dx = (K @ nu).tolist()  # Eq. (132)
    b_plus = [b + db for b, db in zip(np.asarray(estimate.b_hat).tolist(), dx[6:], strict=True)]
    return (
        DqMekfImuEstimate(
            _reset(np.asarray(q, dtype=float).tolist(), dx[:6]),
            np.array(b_plus),
            0.5 * (P_plus + P_plus.T),
        ),
        Innovation(nu, S),
    )


def filter_step(x, z, omega_m, n_m, dt, Q, R, r_A, g_I, c):
    """The filter shell's step on its state x = [q_hat (8), b_hat (9), P (225), k, nu (8),
    S (64)] (:class:`dqdrake.estimation.filter_systems.DqMekfImu`), compiled: the pose
    z = [k, q_m (8)] applied when k is new (k > 0 and not the state's), then the propagation
    over dt; the new state, or None where S is not positive definite (the shell's numpy path
    then takes the step)."""
    x_next, solved = _filter_step_kernel(x, z, omega_m, n_m, dt, Q, R, r_A, g_I, c)
    return x_next if solved else None


@kernel
def _filter_step_kernel(x, z, omega_m, n_m, dt, Q, R, r_A, g_I, c):
    out = x.copy()
    q_hat, b_hat, P = x[0:8].copy(), x[8:17].copy(), x[17:242].copy().reshape(15, 15)
    if z[0] > 0 and z[0] != x[242]:
        solved, q_hat, b_hat, P, nu, S = _update_kernel(q_hat, b_hat, P, z[1:9].copy(), R)
        if not solved:
            return out, False
        out[242] = z[0]
        out[243:251] = nu
        out[251:315] = S.ravel()
    q_hat, b_hat, P = _propagate_kernel(q_hat, b_hat, P, omega_m, n_m, dt, 1, Q, r_A, g_I, c)
    out[0:8], out[8:17], out[17:242] = q_hat, b_hat, P.ravel()
    return out, True


@kernel
def _update_kernel(q, b_hat, P, q_m, R):
    """:func:`update_pose`'s arithmetic on C-ordered arrays, with numpy's BLAS calls (each
    product below is the dgemm numpy's matmul makes of its operands' layout): (solved,
    q_hat+, b_hat+, P+, nu, S); not solved when S is not positive definite (update_pose
    then solves by LU)."""
    nu = (-q_m if dot(q_m[:4], q[:4]) < 0.0 else q_m) - q
    L = q[_L_INDEX] * _L_SIGN
    HP = gemm(1.0, P[:6].T, L.T, 0.0, fortran(15, 8)).T  # L @ P[:6]
    HP_6 = np.ascontiguousarray(HP[:, :6])
    S = gemm(1.0, L.T, HP_6.T, 0.0, fortran(8, 8), trans_a=True).T + R  # HP[:, :6] @ L.T + R
    factor, K_T = S.T.copy().T, HP.T.copy().T
    if posv(factor, K_T) != 0:
        return False, q, b_hat, P, nu, S
    M = P - gemm(1.0, HP.T, K_T, 0.0, fortran(15, 15)).T  # P - K @ HP
    KR = gemm(1.0, R.T, K_T, 0.0, fortran(8, 15)).T  # K @ R
    M_6 = np.ascontiguousarray(M[:, :6])
    ML = gemm(1.0, L.T, M_6.T, 0.0, fortran(8, 15), trans_a=True).T  # M[:, :6] @ L.T
    D = np.ascontiguousarray(KR - ML)
    P_plus = M + gemm(1.0, K_T, D.T, 0.0, fortran(15, 15), trans_a=True).T  # ... @ K_T
    dx = gemv(1.0, K_T, nu, 0.0, np.empty(15), True)  # K @ nu, Eq. (132)
    q_plus = _reset([q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7]],
                    [dx[0], dx[1], dx[2], dx[3], dx[4], dx[5]])  # fmt: skip
    return True, q_plus, b_hat + dx[6:], symmetrized(P_plus), nu, S


def dual_velocity(estimate: DqMekfImuEstimate, omega_m: np.ndarray) -> np.ndarray:
    """[omega_hat, v_hat] = [omega_m - b_omega, -b_v] (Eqs. 116, 147)."""
    return np.concatenate((omega_m - estimate.b_hat[0:3], -estimate.b_hat[3:6]))
