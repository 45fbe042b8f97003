"""The mixing matrix of Eq. (16): invertible, hover, and the same wrench as the
MultibodyPlant's momentum balance."""

import numpy as np
import pytest

from dqdrake.quadrotor.mixing import inverse_mixing_matrix, mixing_matrix
from dqdrake.quadrotor.parameters import QuadrotorParameters

P = QuadrotorParameters()


def test_determinant_is_minus_8_c_l_squared_and_inverse_is_exact():
    # Factoring l, l, c out of rows 2-4 of Eq. (16) leaves the integer matrix
    # [[1, 1, 1, 1], [0, -1, 0, 1], [1, 0, -1, 0], [1, -1, 1, -1]] of determinant -8 (by cofactor
    # expansion): det = -8 c l^2, non-zero, so the matrix is invertible.
    B = mixing_matrix(P.arm_length, P.c)
    assert np.linalg.det(B) == pytest.approx(-8.0 * P.c * P.arm_length**2, rel=1e-12)
    np.testing.assert_allclose(inverse_mixing_matrix(P.arm_length, P.c) @ B, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(B @ inverse_mixing_matrix(P.arm_length, P.c), np.eye(4), atol=1e-12)


def test_hover_thrusts_map_to_weight_and_no_moment():
    T = np.full(4, P.T_0)
    wrench = mixing_matrix(P.arm_length, P.c) @ T
    np.testing.assert_allclose(wrench, [P.mass * P.g, 0.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(
        inverse_mixing_matrix(P.arm_length, P.c) @ [P.mass * P.g, 0, 0, 0], T, rtol=1e-12
    )


def test_rows_are_eq_15():
    rng = np.random.default_rng(3)
    T = rng.uniform(1.0, 5.0, 4)
    l, c = P.arm_length, P.c
    wrench = mixing_matrix(l, c) @ T
    expected = [T.sum(), l * (T[3] - T[1]), l * (T[0] - T[2]), c * (T[0] - T[1] + T[2] - T[3])]
    np.testing.assert_allclose(wrench, expected, rtol=1e-12)
