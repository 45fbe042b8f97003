"""Dual inertia matrix M^B (Eq. 63), dual momentum (Eqs. 57, 64), v(M) and h(a, b) of Eq. (160).

Tolerances: dual vectors are bounded by 10 and inertias by ~40 kg m^2 (masses by 100 kg), so
a o (M * b) is a sum of terms <= ~1e4 whose rounding error is ~1e-12; 1e-9 leaves a margin of
10^3 and is still far below any wrong coefficient (which shifts the result by O(1)).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose, assert_array_equal
from scipy.linalg import block_diag
from scipy.spatial.transform import Rotation

from dqdrake.algebra import (
    DualQuaternion,
    check_mass_properties,
    dq_circle,
    dq_swap,
    dual_inertia_from_vector,
    dual_inertia_matrix,
    h,
    vectorize_dual_inertia,
)

TOL = 1e-9  # see module docstring

SETTINGS = settings(deadline=None)  # example counts come from the profile (tests/conftest.py)

# ---------------------------------------------------------------------------- strategies

FINITE = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)
dual_vectors = arrays(np.float64, 6, elements=FINITE).map(
    lambda v: np.array([0.0, v[0], v[1], v[2], 0.0, v[3], v[4], v[5]])
)
vectors3 = arrays(np.float64, 3, elements=FINITE)
masses = st.floats(0.1, 100.0)


@st.composite
def physical_inertias(draw):
    """R diag(b + c, a + c, a + b) R^T from second moments a, b, c > 0: always physical."""
    a, b, c = (draw(st.floats(0.05, 20.0)) for _ in range(3))
    quat = draw(
        arrays(np.float64, 4, elements=st.floats(-1.0, 1.0)).filter(
            lambda v: np.linalg.norm(v) > 0.1
        )
    )
    R = Rotation.from_quat(quat).as_matrix()
    I = R @ np.diag([b + c, a + c, a + b]) @ R.T
    return 0.5 * (I + I.T)


def star(M, q):
    """M * q of §2.2 (Eq. 64) as ``M @ DualQuaternion(q)`` (numpy defers to __rmatmul__)."""
    return (M @ DualQuaternion(q)).as_array()


# ---------------------------------------------------------------------------- Eq. (63)


@SETTINGS
@given(masses, physical_inertias())
def test_eq63_structure(m, I):
    M = dual_inertia_matrix(m, I)
    expected = block_diag(1.0, m * np.eye(3), 1.0, I)  # diag(1, m I3, 1, I^B)
    assert_array_equal(M, expected)


@SETTINGS
@given(masses, physical_inertias())
def test_eq63_symmetric_positive_definite(m, I):
    M = dual_inertia_matrix(m, I)
    assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0.0
    assert_allclose(np.linalg.inv(M)[5:, 5:], np.linalg.inv(I), rtol=1e-10)  # (M^B)^-1, Eq. (66)


@SETTINGS
@given(masses, physical_inertias(), vectors3, vectors3)
def test_dual_momentum_eqs_57_64(m, I, omega, v):
    # H^B = M^B * (w^B)^s = m v + eps (I^B omega) for w^B = omega + eps v (Eqs. 52, 57, 64).
    w = np.concatenate(([0.0], omega, [0.0], v))
    H = star(dual_inertia_matrix(m, I), dq_swap(w))
    expected = np.concatenate(([0.0], m * v, [0.0], I @ omega))
    assert_allclose(H, expected, rtol=0.0, atol=TOL)


# ---------------------------------------------------------------------------- v(M) and h(a, b)


@SETTINGS
@given(masses, physical_inertias(), dual_vectors, dual_vectors)
def test_eq160_h_linearises_circle_product(m, I, a, b):
    # h(a, b)^T v(M) = a o (M * b) for dual vector quaternions a, b (Eq. 160).
    M = dual_inertia_matrix(m, I)
    lhs = h(a, b) @ vectorize_dual_inertia(M)
    assert math.isclose(lhs, dq_circle(a, star(M, b)), abs_tol=TOL)
    assert math.isclose(vectorize_dual_inertia(M) @ h(a, b), lhs, abs_tol=TOL)


@SETTINGS
@given(arrays(np.float64, 7, elements=FINITE), dual_vectors, dual_vectors)
def test_eq160_h_holds_for_any_parameter_vector(v, a, b):
    # The identity is linear in v(M), so it must hold for estimates that are not physical too.
    M = dual_inertia_from_vector(v)
    assert math.isclose(h(a, b) @ v, dq_circle(a, M @ b), abs_tol=TOL)


def test_eq160_h_explicit_components():
    a = np.array([0.0, 1.0, 2.0, 3.0, 0.0, 4.0, 5.0, 6.0])
    b = np.array([0.0, 7.0, 8.0, 9.0, 0.0, 10.0, 11.0, 12.0])
    # [ad1 bd1, ad2 bd1 + ad1 bd2, ad3 bd1 + ad1 bd3, ad2 bd2, ad3 bd2 + ad2 bd3, ad3 bd3, ar.br]
    expected = [40.0, 50 + 44, 60 + 48, 55.0, 66 + 60, 72.0, 7 + 16 + 27]
    assert_array_equal(h(a, b), expected)


def test_vectorize_order_eq160():
    I = np.array([[11.0, 12.0, 13.0], [12.0, 22.0, 23.0], [13.0, 23.0, 33.0]])
    M = block_diag(1.0, 5.0 * np.eye(3), 1.0, I)
    assert_array_equal(vectorize_dual_inertia(M), [11.0, 12.0, 13.0, 22.0, 23.0, 33.0, 5.0])


@SETTINGS
@given(masses, physical_inertias())
def test_vectorize_round_trip(m, I):
    M = dual_inertia_matrix(m, I)
    v = vectorize_dual_inertia(M)
    assert_array_equal(dual_inertia_from_vector(v), M)
    assert_array_equal(vectorize_dual_inertia(dual_inertia_from_vector(v)), v)


@SETTINGS
@given(arrays(np.float64, 7, elements=FINITE))
def test_unvectorize_round_trip_for_any_vector(v):
    assert_array_equal(vectorize_dual_inertia(dual_inertia_from_vector(v)), v)


# ---------------------------------------------------------------------------- check_mass_properties


@SETTINGS
@given(masses, physical_inertias())
def test_check_mass_properties_accepts_physical(m, I):
    out = check_mass_properties(m, I, name="inertia_B")
    assert out.shape == (3, 3)
    assert_array_equal(out, I)


def test_check_mass_properties_accepts_boundary_cases():
    check_mass_properties(1.0, [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 2.0]])  # thin plate: I3 = I1+I2
    check_mass_properties(1.0, np.eye(3).tolist())  # a nested list is accepted


@pytest.mark.parametrize("mass", [0.0, -1.0, float("nan"), float("inf")])
def test_check_mass_properties_rejects_non_positive_mass(mass):
    with pytest.raises(ValueError, match="mass"):
        check_mass_properties(mass, np.eye(3))


@pytest.mark.parametrize(
    ("inertia", "message"),
    [
        (np.eye(2), "3x3"),
        (np.ones(3), "3x3"),
        (np.eye(4), "3x3"),
        ([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "symmetric"),
        (np.diag([1.0, 1.0, -1.0]), "positive definite"),
        (np.diag([0.0, 1.0, 1.0]), "positive definite"),
        ([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "positive definite"),
        (np.diag([1.0, 1.0, 2.1]), "triangle inequality"),
        (np.diag([10.0, 1.0, 1.0]), "triangle inequality"),
    ],
)
def test_check_mass_properties_rejects_non_physical_inertia(inertia, message):
    with pytest.raises(ValueError, match=message) as info:
        check_mass_properties(2.0, inertia, name="inertia_S")
    assert "inertia_S" in str(info.value)


def test_dual_inertia_matrix_rejects_non_physical_input():
    with pytest.raises(ValueError, match="mass"):
        dual_inertia_matrix(-1.0, np.eye(3))
    with pytest.raises(ValueError, match="triangle inequality"):
        dual_inertia_matrix(1.0, np.diag([1.0, 1.0, 3.0]))
