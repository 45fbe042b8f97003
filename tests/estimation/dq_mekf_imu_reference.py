"""Today's (commit 5ddfc47) DQ-MEKF-IMU propagation and pose update, frozen: the functions of
``dqdrake.estimation.dq_mekf_imu`` and the shared steps they called (``kalman.covariance_step``,
``kalman.kalman_update``, ``dq_mekf.apply_update`` and its helpers), copied verbatim so the
faster implementation is checked against the algorithm it replaces, not against itself."""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

from dqdrake.algebra import (
    cross3,
    dq_left_matrix,
    dq_mul,
    dq_normalize,
    quat_to_rotation,
    skew,
)
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate
from dqdrake.sensors.imu_model import ImuModel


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


@dc.dataclass(frozen=True)
class Innovation:
    """nu = z - z_hat (8) and its covariance S = H P H^T + R (Eq. 102)."""

    nu: np.ndarray
    S: np.ndarray


def reset_quaternion(dx: np.ndarray) -> np.ndarray:
    """The unit quaternion with vector part dx (3): the real part of Eq. (135), or of (136)
    when |dx| > 1."""
    s2 = float(dx @ dx)
    if s2 <= 1.0:
        return np.array([math.sqrt(1.0 - s2), *dx])
    return np.array([1.0, *dx]) / math.sqrt(1.0 + s2)


def reset_dual_quaternion(dx: np.ndarray) -> np.ndarray:
    """The unit dual quaternion with vector parts dx (6): Eq. (135), or Eq. (136) when
    |dx_r| > 1 (the scalar part of Eq. 135 would be complex)."""
    q_r, d = reset_quaternion(dx[:3]), dx[3:]
    # The dual scalar part enforces q_r . q_d = 0 (Eq. 46) for the dual vector part d.
    return np.array([*q_r, -float(q_r[1:] @ d) / q_r[0], *d])


def aligned(z_q: np.ndarray, q_hat: np.ndarray) -> np.ndarray:
    """A measured (dual) quaternion in the sign closest to q_hat: q and -q are the same pose."""
    z_q = np.asarray(z_q, dtype=float)
    return -z_q if z_q[:4] @ q_hat[:4] < 0.0 else z_q


def apply_update(estimate, nu: np.ndarray, H: np.ndarray, R: np.ndarray):
    """The Kalman update for innovation nu (Eqs. 96-101, Joseph form), then the multiplicative
    reset of q_hat (Eqs. 133-136) and the additive update of the biases, for any estimate
    with fields q_hat (8), b_hat and P whose error state starts with vec(dq) (6)."""
    q = estimate.q_hat
    dx, P_plus, S = kalman_update(estimate.P, H, R, nu)  # dx of Eq. (132)
    q_plus = dq_normalize(dq_mul(q, reset_dual_quaternion(dx[:6])))  # Eq. (133)
    return (
        dc.replace(estimate, q_hat=q_plus, b_hat=estimate.b_hat + dx[6:], P=P_plus),
        Innovation(nu, S),
    )


def dq_left_matrix_8x6(a: np.ndarray) -> np.ndarray:
    """[a]^L_{8x6} with [ab] = [a]^L_{8x6} b_bar for a dual vector quaternion b, Eq. (40)."""
    return dq_left_matrix(a)[:, [1, 2, 3, 5, 6, 7]]


def process_jacobians(
    q_hat: np.ndarray, omega_hat: np.ndarray, b_v_hat: np.ndarray, imu: ImuModel
) -> tuple[np.ndarray, np.ndarray]:
    """F_15x15 and G_15x15 (after Eq. 151) for the noise w15 = [eta_omega, eta_v, eta_b_omega,
    eta_n, eta_b_n]; eta_v has zero covariance (Q15 of Eq. 153)."""
    I3 = np.eye(3)
    r = imu.r_AB_B
    g_B = quat_to_rotation(q_hat[:4]).T @ imu.g_I
    # d(b_v')/d(b_omega): the Coriolis term and the centripetal lever-arm term (Eq. 149).
    lever = -skew(b_v_hat) + skew(cross3(omega_hat, r)) + skew(omega_hat) @ skew(r)
    W = skew(omega_hat)
    F = np.zeros((15, 15))
    F[0:3, 0:3] = -W
    F[0:3, 6:9] = -0.5 * I3
    F[3:6, 0:3] = skew(b_v_hat)  # -[v_hat]^x with v_hat = -b_v (Eq. 147)
    F[3:6, 3:6] = -W
    F[3:6, 9:12] = -0.5 * I3
    F[9:12, 0:3] = -2.0 * skew(g_B)
    F[9:12, 6:9] = lever
    F[9:12, 9:12] = -W
    F[9:12, 12:15] = imu.c * I3
    G = np.zeros((15, 15))
    G[0:3, 0:3] = -0.5 * I3
    G[3:6, 3:6] = -0.5 * I3
    G[6:9, 6:9] = I3
    G[9:12, 0:3] = lever
    G[9:12, 9:12] = imu.c * I3
    G[12:15, 12:15] = I3
    return F, G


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
    q, b, P = estimate.q_hat, estimate.b_hat, estimate.P
    omega = omega_m - b[0:3]
    F, G = process_jacobians(q, omega, b[3:6], imu)
    GQG = G @ Q @ G.T
    W = skew(omega)
    # d/dt b_v = -d/dt v^B with v = -b_v and the angular acceleration neglected (Eq. 150):
    # -omega x b_v - c n_hat - q* g_I q + omega x (omega x r_A), the last two held over dt
    # with omega_m and n_m.
    held = -imu.c * (n_m - b[6:9]) + W @ (W @ imu.r_AB_B)

    def rates(q_, b_v):
        w = np.array([0.0, *omega, 0.0, *(-b_v)])
        g_B = quat_to_rotation(q_[:4]).T @ imu.g_I
        return 0.5 * dq_mul(q_, w), held - W @ b_v - g_B

    b_v = b[3:6]
    h = dt / substeps
    for _ in range(substeps):
        k1 = rates(q, b_v)
        k2 = rates(q + 0.5 * h * k1[0], b_v + 0.5 * h * k1[1])
        k3 = rates(q + 0.5 * h * k2[0], b_v + 0.5 * h * k2[1])
        k4 = rates(q + h * k3[0], b_v + h * k3[1])
        q = dq_normalize(q + h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]))
        b_v = b_v + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        P = covariance_step(P, F, GQG, h)
    return DqMekfImuEstimate(q, np.concatenate((b[0:3], b_v, b[6:9])), P)


def pose_measurement_jacobian(q_hat: np.ndarray) -> np.ndarray:
    """H_8x15 = [[q_hat]^L_8x6, 0_8x9] (Eq. 156)."""
    return np.hstack((dq_left_matrix_8x6(q_hat), np.zeros((8, 9))))


def update_pose(
    estimate: DqMekfImuEstimate, q_m: np.ndarray, R: np.ndarray
) -> tuple[DqMekfImuEstimate, Innovation]:
    """Measurement update with a measured pose q_m (8, taken in q_hat's hemisphere) of
    covariance R (8x8): Eqs. (130), (156)-(157), the reset (133)-(136) and b_n+ = b_n- + db_n."""
    q = estimate.q_hat
    # z_hat = q_hat dq with dq = 1.
    return apply_update(estimate, aligned(q_m, q) - q, pose_measurement_jacobian(q), R)
