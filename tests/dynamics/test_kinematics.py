"""Dual-quaternion kinematics, Eqs. (50)-(55), against finite differences and rotation matrices."""

import numpy as np
import pytest

from dqdrake.algebra import (
    dq_exp,
    dq_from_pose,
    dq_mul,
    dq_translation_in_body,
    dq_translation_in_parent,
    quat_to_rotation,
)
from dqdrake.dynamics import (
    body_to_parent_dual_velocity,
    error_dual_quaternion,
    parent_to_body_dual_velocity,
    pose_derivative,
    relative_dual_velocity,
)

# Central differences of a smooth O(1) signal: truncation ~ h^2 |q'''| / 6 ~ 1e-11 for
# h = 1e-5 and rates ~ 1, round-off ~ eps / h ~ 1e-11; 1e-8 leaves a wide margin.
H = 1e-5
FD_TOL = 1e-8


def random_pose(rng):
    q = rng.normal(size=4)
    return dq_from_pose(q / np.linalg.norm(q), r_I=rng.uniform(-3.0, 3.0, 3))


def constant_velocity_pose(q0, w_B):
    """q(t) = q0 exp(t/2 w^B), the pose moving with constant body dual velocity w^B."""
    return lambda t: dq_mul(q0, dq_exp(0.5 * t * w_B))


def central_difference(f, t, h=H):
    return (f(t + h) - f(t - h)) / (2.0 * h)


@pytest.mark.parametrize("seed", range(5))
def test_pose_derivative_matches_finite_differences(seed):
    rng = np.random.default_rng(seed)
    w_B = rng.uniform(-1.0, 1.0, 6)
    q = constant_velocity_pose(random_pose(rng), w_B)
    for t in (0.0, 0.7, 2.3):
        np.testing.assert_allclose(
            pose_derivative(q(t), w_B), central_difference(q, t), rtol=0.0, atol=FD_TOL
        )


@pytest.mark.parametrize("seed", range(5))
def test_body_to_parent_dual_velocity_matches_rotation_matrices(seed):
    rng = np.random.default_rng(seed)
    q_BI = random_pose(rng)
    r_I = dq_translation_in_parent(q_BI)
    omega_B, v_B = rng.uniform(-2.0, 2.0, (2, 3))
    R_IB = quat_to_rotation(q_BI[:4])
    omega_I, v_I = R_IB @ omega_B, R_IB @ v_B
    expected = np.concatenate((omega_I, v_I - np.cross(omega_I, r_I)))  # Eq. (53)
    w_BI_B = np.concatenate((omega_B, v_B))
    w_BI_I = body_to_parent_dual_velocity(q_BI, w_BI_B)
    np.testing.assert_allclose(w_BI_I, expected, rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(parent_to_body_dual_velocity(q_BI, w_BI_I), w_BI_B, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_body_to_parent_dual_velocity_gives_inertial_form_of_eq_51(seed):
    rng = np.random.default_rng(seed)
    w_B = rng.uniform(-1.0, 1.0, 6)
    q = constant_velocity_pose(random_pose(rng), w_B)
    t = 0.4
    w_I = body_to_parent_dual_velocity(q(t), w_B)
    w_I_dq = np.concatenate(([0.0], w_I[:3], [0.0], w_I[3:]))
    np.testing.assert_allclose(  # dq/dt = 1/2 w^I q, Eq. (51)
        0.5 * dq_mul(w_I_dq, q(t)), central_difference(q, t), rtol=0.0, atol=FD_TOL
    )


@pytest.mark.parametrize("seed", range(5))
def test_error_dual_quaternion_kinematics_eq_55(seed):
    rng = np.random.default_rng(seed)
    w_BI_B, w_DI_D = rng.uniform(-1.0, 1.0, (2, 6))
    q_BI = constant_velocity_pose(random_pose(rng), w_BI_B)
    q_DI = constant_velocity_pose(random_pose(rng), w_DI_D)

    def q_BD(t):
        return error_dual_quaternion(q_BI(t), q_DI(t))

    for t in (0.0, 1.1, 2.9):
        w_BD_B = relative_dual_velocity(q_BD(t), w_BI_B, w_DI_D)
        np.testing.assert_allclose(
            pose_derivative(q_BD(t), w_BD_B), central_difference(q_BD, t), rtol=0.0, atol=FD_TOL
        )


def test_error_dual_quaternion_is_relative_pose_lemma_62():
    rng = np.random.default_rng(7)
    q_BI, q_DI = random_pose(rng), random_pose(rng)
    q_BD = error_dual_quaternion(q_BI, q_DI)
    R_IB, R_ID = quat_to_rotation(q_BI[:4]), quat_to_rotation(q_DI[:4])
    r_BD_I = dq_translation_in_parent(q_BI) - dq_translation_in_parent(q_DI)
    np.testing.assert_allclose(quat_to_rotation(q_BD[:4]), R_ID.T @ R_IB, atol=1e-12)
    np.testing.assert_allclose(dq_translation_in_body(q_BD), R_IB.T @ r_BD_I, atol=1e-12)


def test_float_lemma_59_matches_the_dual_quaternion_products():
    # six_in_child/six_in_parent evaluate Lemma 59 on floats; the reference is Eqs. (48)-(49)
    # as products. Poses 1e7 m from the origin (ECI scale): agreement to 1e-15 relative.
    from dqdrake.algebra import dual_vector_in_child, dual_vector_in_parent
    from dqdrake.dynamics import six_in_child, six_in_parent

    rng = np.random.default_rng(7)
    for _ in range(200):
        q = random_pose(rng)
        q = dq_from_pose(q[:4], r_I=1e7 * rng.normal(size=3))
        v = rng.normal(size=6) * [1, 1, 1, 1e3, 1e3, 1e3]
        scale = 1e7 * np.abs(v).max()
        np.testing.assert_allclose(
            six_in_child(q, v), dual_vector_in_child(q, v), atol=1e-15 * scale
        )
        np.testing.assert_allclose(
            six_in_parent(q, v),
            dual_vector_in_parent(q, v),
            atol=1e-15 * scale,
        )
