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

import numpy as np

from dqdrake.algebra import (
    cross3,
    dq_conj,
    dq_left_matrix,
    dq_left_matrix_8x6,
    dq_mul,
    dq_normalize,
    quat_to_rotation,
    skew,
)
from dqdrake.estimation.dq_mekf import Innovation, aligned, apply_update
from dqdrake.estimation.kalman import covariance_step
from dqdrake.sensors.imu_model import ImuModel

_SCALAR_20 = [0, 4, 8, 12, 16]


@dc.dataclass(frozen=True)
class DqMekfImuEstimate:
    """q_hat (8), b_hat = [b_omega, b_v, b_n] (9) and P (15x15) at one instant."""

    q_hat: np.ndarray
    b_hat: np.ndarray
    P: np.ndarray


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


def dual_velocity(estimate: DqMekfImuEstimate, omega_m: np.ndarray) -> np.ndarray:
    """[omega_hat, v_hat] = [omega_m - b_omega, -b_v] (Eqs. 116, 147)."""
    return np.concatenate((omega_m - estimate.b_hat[0:3], -estimate.b_hat[3:6]))
