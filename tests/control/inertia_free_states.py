"""Seeded random states for the inertia-free law's tests: a 5-DOF platform near its reference
and a chaser near its desired pose in orbit. Each is (q_BI, q_DI, w_BI_B, w_DI_D, wdot_DI_D,
v(M_hat), f_d_hat)."""

import numpy as np

from dqdrake.algebra import dq_from_pose, euler321_to_quat, quat_exp, quat_mul, quat_to_rotation
from dqdrake.dynamics import desired_velocity_in_body, error_dual_quaternion
from dqdrake.dynamics.environment import MU_EARTH


def platform_state(rng):
    """A 5-DOF platform pose near its reference (cm, degrees; cm/s, deg/s), §6.7.4."""
    yaw = rng.uniform(-np.pi, np.pi)
    r_D = np.array([3.0, 2.15, -1.006]) + rng.normal(0, 0.5, 3) * [1, 1, 0.05]
    q_DI = dq_from_pose(euler321_to_quat(yaw, *rng.normal(0, 0.02, 2)), r_I=r_D)
    angles = np.array([yaw, 0.0, 0.0]) + rng.normal(0, np.radians(5.0), 3)
    q_BI = dq_from_pose(euler321_to_quat(*angles), r_I=r_D + rng.normal(0, 0.05, 3))
    w_BI = np.concatenate((rng.normal(0, np.radians(2.0), 3), rng.normal(0, 0.03, 3)))
    w_DI, wdot_DI = rng.normal(0, 0.03, 6), rng.normal(0, 1e-3, 6)
    v_M = rng.uniform(0, 1, 7) * [15, 0.5, 0.5, 15, 0.5, 20, 450] - [0, 0.25, 0.25, 0, 0.25, 0, 0]
    f_d = rng.normal(0, 0.5, 6)
    return q_BI, q_DI, w_BI, w_DI, wdot_DI, v_M, f_d


def orbit_state(rng):
    """A chaser a few m to km from its desired pose on a 7000-42000 km orbit (m/s relative
    velocity, orbital rates), as the orbit scenarios fly."""
    radius = rng.uniform(7.0e6, 4.2e7)
    u = rng.normal(size=3)
    r_D = radius * u / np.linalg.norm(u)
    v_D = np.cross(u, rng.normal(size=3))
    v_D *= np.sqrt(MU_EARTH / radius) / np.linalg.norm(v_D)
    n = np.sqrt(MU_EARTH / radius**3)
    q_D = quat_exp(rng.normal(size=3))
    q_B = quat_mul(q_D, quat_exp(rng.normal(0, 0.1, 3)))
    offset = rng.normal(size=3) * 10.0 ** rng.uniform(0, 3)
    q_DI, q_BI = dq_from_pose(q_D, r_I=r_D), dq_from_pose(q_B, r_I=r_D + offset)
    w_DI = np.concatenate((rng.normal(0, n, 3), quat_to_rotation(q_D).T @ v_D))
    w_BI = desired_velocity_in_body(error_dual_quaternion(q_BI, q_DI), w_DI) + np.concatenate(
        (rng.normal(0, 1e-3, 3), rng.normal(0, 1.0, 3))
    )
    wdot_DI = np.concatenate((rng.normal(0, n * n, 3), rng.normal(0, 10.0, 3)))
    v_M = rng.uniform(0.5, 1.5, 7) * [20, 0.2, 0.3, 22, 0.4, 23, 500]
    f_d = rng.normal(0, 0.01, 6)
    return q_BI, q_DI, w_BI, w_DI, wdot_DI, v_M, f_d
