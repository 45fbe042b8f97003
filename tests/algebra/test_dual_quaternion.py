"""Dual-quaternion algebra of seed §2.2 (Eqs. 26-78, Lemmas 23-62) and exp/log/ScLERP.

References: Eq. (28) built on Eq. (5) in vector form with ``np.cross`` (independent of the
component-coded products), Drake's ``RigidTransform``/``RotationMatrix``/``AngleAxis`` for poses
and screw motions, and the explicit formulas of Lemmas 59 and 62.

Tolerances: general inputs are bounded by 10, so entries of a product of two dual quaternions
are <= 800 and of three <= ~5e4; a few ulps of that gives 1e-11 (two factors) and 1e-9 (three).
Unit dual quaternions carry translations |r| <= 17, so pose quantities are O(10) and get 1e-12.
"""

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose, assert_array_equal
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
from pydrake.math import RigidTransform, RotationMatrix

from dqdrake.algebra import (
    DualQuaternion,
    Quaternion,
    dq_circle,
    dq_conj,
    dq_cross,
    dq_cross_matrix,
    dq_dot,
    dq_dual_norm_squared,
    dq_exp,
    dq_from_pose,
    dq_from_vector_parts,
    dq_left_matrix,
    dq_left_matrix_8x6,
    dq_log,
    dq_mul,
    dq_norm,
    dq_normalize,
    dq_sc,
    dq_sclerp,
    dq_swap,
    dq_to_six,
    dq_translation_in_body,
    dq_translation_in_parent,
    dq_unit_residual,
    dq_vec,
    dual_vector_in_child,
    dual_vector_in_parent,
    quat_left_matrix,
    quat_left_matrix_4x3,
    quat_log,
    six_to_dq,
)

TOL2 = 1e-11  # two bounded factors (see module docstring)
TOL3 = 1e-9  # three bounded factors
TOL_POSE = 1e-12  # O(10) quantities computed from unit dual quaternions

SETTINGS = settings(deadline=None)  # example counts come from the profile (tests/conftest.py)

# ---------------------------------------------------------------------------- strategies

FINITE = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def vectors(n):
    return arrays(np.float64, n, elements=FINITE)


def _embed_six(v):
    return np.array([0.0, v[0], v[1], v[2], 0.0, v[3], v[4], v[5]])


dual_quaternions = vectors(8)
dual_vectors = vectors(6).map(_embed_six)
matrices8 = arrays(np.float64, (8, 8), elements=FINITE)
unit_quaternions = (
    vectors(4).filter(lambda v: np.linalg.norm(v) > 0.1).map(lambda v: v / np.linalg.norm(v))
)
unit_axes = (
    vectors(3).filter(lambda v: np.linalg.norm(v) > 0.1).map(lambda v: v / np.linalg.norm(v))
)

# ---------------------------------------------------------------------------- references


def ref_mul(a, b):
    """Eq. (5) in vector form."""
    a0, av = a[0], np.asarray(a[1:])
    b0, bv = b[0], np.asarray(b[1:])
    return np.concatenate(([a0 * b0 - av @ bv], a0 * bv + b0 * av + np.cross(av, bv)))


def ref_conj(a):
    return np.asarray(a) * np.array([1.0, -1.0, -1.0, -1.0])


def vq(v):
    """The vector quaternion (0, v)."""
    return np.concatenate(([0.0], v))


def ref_rotate(q, v):
    """vec(q v q*), Eq. (20)."""
    return ref_mul(ref_mul(q, vq(v)), ref_conj(q))[1:]


def ref_axis_angle(n, phi):
    n = np.asarray(n, dtype=float)
    return np.concatenate(([math.cos(phi / 2)], math.sin(phi / 2) * n / np.linalg.norm(n)))


def ref_dq_mul(a, b):
    """Eq. (28): ab = a_r b_r + eps (a_r b_d + a_d b_r)."""
    return np.concatenate((ref_mul(a[:4], b[:4]), ref_mul(a[:4], b[4:]) + ref_mul(a[4:], b[:4])))


def ref_dq_conj(a):
    return np.concatenate((ref_conj(a[:4]), ref_conj(a[4:])))


def ref_swap(a):
    return np.concatenate((a[4:], a[:4]))


def ref_pose_parent(q, r_I):
    """Eq. (44): q + eps 1/2 r^I q."""
    return np.concatenate((q, 0.5 * ref_mul(vq(r_I), q)))


def ref_pose_body(q, r_B):
    """Eq. (44): q + eps 1/2 q r^B."""
    return np.concatenate((q, 0.5 * ref_mul(q, vq(r_B))))


def star(M, q):
    """M * q of §2.2 as ``M @ DualQuaternion(q)`` (numpy defers to __rmatmul__)."""
    return M @ DualQuaternion(q)


def same_up_to_sign(actual, desired, atol):
    sign = 1.0 if float(np.dot(actual, desired)) >= 0.0 else -1.0
    assert_allclose(sign * np.asarray(actual), desired, rtol=0.0, atol=atol)


def drake_transform(q, p):
    return RigidTransform(RotationMatrix(DrakeQuaternion(wxyz=q)), p)


unit_dqs = st.builds(ref_pose_parent, unit_quaternions, vectors(3))

# ---------------------------------------------------------------------------- operations


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_product_eq28(a, b):
    assert_allclose(dq_mul(a, b), ref_dq_mul(a, b), rtol=0.0, atol=TOL2)
    assert_allclose((DualQuaternion(a) * DualQuaternion(b)).as_array(), ref_dq_mul(a, b), atol=TOL2)


@SETTINGS
@given(dual_quaternions, dual_quaternions, dual_quaternions)
def test_product_is_associative(a, b, c):
    assert_allclose(dq_mul(dq_mul(a, b), c), dq_mul(a, dq_mul(b, c)), rtol=0.0, atol=TOL3)


def test_dual_unit_squares_to_zero():
    eps = np.array([0.0, 0, 0, 0, 1.0, 0, 0, 0])
    assert_array_equal(dq_mul(eps, eps), np.zeros(8))


@SETTINGS
@given(dual_quaternions)
def test_conj_swap_sc_vec_eqs_29_30_34_35(a):
    assert_array_equal(dq_conj(a), ref_dq_conj(a))  # Eq. (29)
    assert_array_equal(dq_swap(a), ref_swap(a))  # Eq. (30)
    assert_array_equal(dq_sc(a), [a[0], 0, 0, 0, a[4], 0, 0, 0])  # Eq. (34)
    assert_array_equal(dq_vec(a), [0, a[1], a[2], a[3], 0, a[5], a[6], a[7]])  # Eq. (35)
    assert_array_equal(dq_sc(a) + dq_vec(a), a)


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_dot_eq31(a, b):
    expected = np.zeros(8)
    expected[0] = a[:4] @ b[:4]
    expected[4] = a[4:] @ b[:4] + a[:4] @ b[4:]
    assert_allclose(dq_dot(a, b), expected, rtol=0.0, atol=TOL2)
    a_, b_ = ref_dq_conj(a), ref_dq_conj(b)
    half_sum_1 = 0.5 * (ref_dq_mul(a_, b) + ref_dq_mul(b_, a))
    half_sum_2 = 0.5 * (ref_dq_mul(a, b_) + ref_dq_mul(b, a_))
    assert_allclose(half_sum_1, expected, rtol=0.0, atol=TOL2)
    assert_allclose(half_sum_2, expected, rtol=0.0, atol=TOL2)


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_cross_eq32(a, b):
    half_difference = 0.5 * (ref_dq_mul(a, b) - ref_dq_mul(ref_dq_conj(b), ref_dq_conj(a)))
    assert_allclose(dq_cross(a, b), half_difference, rtol=0.0, atol=TOL2)


@SETTINGS
@given(dual_quaternions)
def test_dual_norm_eq33(a):
    aa = ref_dq_mul(a, ref_dq_conj(a))
    assert_allclose(dq_dual_norm_squared(a), aa, rtol=0.0, atol=TOL2)
    assert_allclose(ref_dq_mul(ref_dq_conj(a), a), aa, rtol=0.0, atol=TOL2)
    assume(np.linalg.norm(a[:4]) > 0.1)
    r, d = DualQuaternion(a).dual_norm()  # (r + eps d)^2 = r^2 + eps 2 r d
    assert math.isclose(r * r, aa[0], rel_tol=1e-14)
    assert math.isclose(2 * r * d, aa[4], rel_tol=1e-12, abs_tol=TOL2)


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_circle_product_and_norm_eqs_36_37(a, b):
    assert math.isclose(dq_circle(a, b), a[:4] @ b[:4] + a[4:] @ b[4:], abs_tol=TOL2)
    assert math.isclose(dq_norm(a) ** 2, dq_circle(a, a), rel_tol=1e-14)
    assert DualQuaternion(a).circle(DualQuaternion(b)) == dq_circle(a, b)


# ---------------------------------------------------------------------------- lemmas


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_lemma_31_conjugate_of_product(a, b):
    assert_allclose(dq_conj(dq_mul(a, b)), dq_mul(dq_conj(b), dq_conj(a)), rtol=0.0, atol=TOL2)


@SETTINGS
@given(dual_quaternions, dual_quaternions, dual_quaternions)
def test_lemma_32_dot_of_product(a, b, c):
    lhs = dq_dot(a, dq_mul(b, c))
    assert_allclose(dq_dot(b, dq_mul(a, dq_conj(c))), lhs, rtol=0.0, atol=TOL3)
    assert_allclose(dq_dot(c, dq_mul(dq_conj(b), a)), lhs, rtol=0.0, atol=TOL3)


@SETTINGS
@given(dual_quaternions, dual_quaternions, dual_quaternions)
def test_lemma_33_circle_product_of_product(a, b, c):
    lhs = dq_circle(a, dq_mul(b, c))
    assert math.isclose(dq_circle(dq_swap(b), dq_mul(dq_swap(a), dq_conj(c))), lhs, abs_tol=TOL3)
    assert math.isclose(dq_circle(dq_swap(c), dq_mul(dq_conj(b), dq_swap(a))), lhs, abs_tol=TOL3)


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_lemmas_35_36_37_conjugate_and_swap_invariance(a, b):
    assert_allclose(dq_dot(dq_conj(a), dq_conj(b)), dq_dot(a, b), rtol=0.0, atol=TOL2)  # 35
    assert math.isclose(dq_circle(dq_conj(a), dq_conj(b)), dq_circle(a, b), abs_tol=TOL2)  # 36
    assert math.isclose(dq_circle(dq_swap(a), dq_swap(b)), dq_circle(a, b), abs_tol=TOL2)  # 37


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_lemma_38_norm_of_product_bound(a, b):
    bound = math.sqrt(1.5) * dq_norm(a) * dq_norm(b)
    assert dq_norm(dq_mul(a, b)) <= bound * (1.0 + 1e-14) + 1e-300


def test_lemma_38_norm_is_not_submultiplicative():
    # With a = b = 1 + eps 1: ab = 1 + eps 2, ||ab|| = sqrt(5) > ||a|| ||b|| = 2, so the
    # sqrt(3/2) factor of Lemma 38 is needed (sqrt(5)/2 = 1.118 <= sqrt(1.5) = 1.225).
    a = np.array([1.0, 0, 0, 0, 1.0, 0, 0, 0])
    ratio = dq_norm(dq_mul(a, a)) / dq_norm(a) ** 2
    assert math.isclose(ratio, math.sqrt(5.0) / 2.0, rel_tol=1e-15)


@SETTINGS
@given(matrices8, dual_quaternions, dual_quaternions)
def test_lemma_39_star_product_adjoint(M, a, b):
    lhs = star(M, a).circle(DualQuaternion(b))
    rhs = DualQuaternion(a).circle(star(M.T, b))
    assert math.isclose(lhs, rhs, abs_tol=TOL3)


@SETTINGS
@given(dual_vectors, dual_vectors, dual_vectors)
def test_lemma_54_triple_product_cyclic(a, b, c):
    lhs = dq_dot(a, dq_cross(b, c))
    assert_allclose(dq_dot(b, dq_cross(c, a)), lhs, rtol=0.0, atol=TOL3)
    assert_allclose(dq_dot(c, dq_cross(a, b)), lhs, rtol=0.0, atol=TOL3)


@SETTINGS
@given(dual_vectors, dual_vectors, dual_vectors)
def test_lemma_55_circle_triple_product(a, b, c):
    lhs = dq_circle(a, dq_cross(b, c))
    assert math.isclose(dq_circle(dq_swap(b), dq_cross(c, dq_swap(a))), lhs, abs_tol=TOL3)
    assert math.isclose(dq_circle(dq_swap(c), dq_cross(dq_swap(a), b)), lhs, abs_tol=TOL3)


@SETTINGS
@given(dual_vectors, dual_vectors)
def test_lemmas_56_57_cross_product_antisymmetry(a, b):
    assert_allclose(dq_cross(a, a), np.zeros(8), rtol=0.0, atol=TOL2)  # Lemma 56
    assert_allclose(dq_cross(a, b), -dq_cross(b, a), rtol=0.0, atol=TOL2)  # Lemma 57


@SETTINGS
@given(unit_quaternions, vectors(3))
def test_lemma_58_pose_is_unit_eq46(q, r):
    for q_BI in (dq_from_pose(q, r_I=r), dq_from_pose(q, r_B=r)):
        residual_r, residual_d = dq_unit_residual(q_BI)
        assert abs(residual_r) < 1e-15
        assert abs(residual_d) < TOL_POSE
        assert DualQuaternion(q_BI).is_unit()
        assert_allclose(dq_mul(q_BI, dq_conj(q_BI)), [1, 0, 0, 0, 0, 0, 0, 0], atol=TOL_POSE)


@SETTINGS
@given(unit_quaternions, vectors(3), dual_vectors)
def test_lemma_59_dual_vector_in_child(q_XY, r_X, v_Y):
    # v^X = q* v^Y q = v_r^X + eps (v_d^X + v_r^X x r^X_{X/Y}), Eq. (48).
    dq_XY = ref_pose_body(q_XY, r_X)
    q_inv = ref_conj(q_XY)
    v_r_X = ref_rotate(q_inv, v_Y[1:4])
    v_d_X = ref_rotate(q_inv, v_Y[5:8])
    expected = np.concatenate((v_r_X, v_d_X + np.cross(v_r_X, r_X)))
    six_Y = np.concatenate((v_Y[1:4], v_Y[5:8]))
    assert_allclose(dual_vector_in_child(dq_XY, six_Y), expected, rtol=0.0, atol=TOL3)


@SETTINGS
@given(unit_quaternions, vectors(3), dual_vectors)
def test_lemma_59_dual_vector_in_parent(q_XY, r_Y, v_X):
    # v^Y = q v^X q* = v_r^Y + eps (v_d^Y - v_r^Y x r^Y_{X/Y}), Eq. (49).
    dq_XY = ref_pose_parent(q_XY, r_Y)
    v_r_Y = ref_rotate(q_XY, v_X[1:4])
    v_d_Y = ref_rotate(q_XY, v_X[5:8])
    expected = np.concatenate((v_r_Y, v_d_Y - np.cross(v_r_Y, r_Y)))
    six_X = np.concatenate((v_X[1:4], v_X[5:8]))
    assert_allclose(dual_vector_in_parent(dq_XY, six_X), expected, rtol=0.0, atol=TOL3)


def test_dual_vectors_are_six_vectors():
    with pytest.raises(ValueError, match=r"v_Y must be a six-vector \[real \(3\), dual"):
        dual_vector_in_child(np.array([1.0, 0, 0, 0, 0, 0, 0, 0]), np.zeros(8))


@SETTINGS
@given(unit_dqs, dual_vectors)
def test_lemma_59_child_and_parent_are_inverse(q_XY, v):
    six = np.concatenate((v[1:4], v[5:8]))
    assert_allclose(dual_vector_in_parent(q_XY, dual_vector_in_child(q_XY, six)), six, atol=TOL3)


@SETTINGS
@given(unit_dqs, dual_vectors)
def test_lemma_60_minus_q_same_pose(q, v):
    assert_allclose(dq_translation_in_parent(-q), dq_translation_in_parent(q), atol=TOL_POSE)
    assert_allclose(dq_translation_in_body(-q), dq_translation_in_body(q), atol=TOL_POSE)
    six = np.concatenate((v[1:4], v[5:8]))
    assert_allclose(dual_vector_in_child(-q, six), dual_vector_in_child(q, six), atol=TOL3)
    X, X_minus = DualQuaternion(q).to_rigid_transform(), DualQuaternion(-q).to_rigid_transform()
    assert_allclose(X_minus.GetAsMatrix4(), X.GetAsMatrix4(), rtol=0.0, atol=TOL_POSE)


@SETTINGS
@given(unit_quaternions, vectors(3), unit_quaternions, vectors(3))
def test_lemmas_61_62_error_dual_quaternion(q_B, r_BI_I, q_D, r_DI_I):
    dq_BI = ref_pose_parent(q_B, r_BI_I)
    dq_DI = ref_pose_parent(q_D, r_DI_I)
    dq_BD = dq_mul(dq_conj(dq_DI), dq_BI)  # Eq. (54)
    residual_r, residual_d = dq_unit_residual(dq_BD)  # Lemma 61
    assert abs(residual_r) < 1e-14
    assert abs(residual_d) < TOL_POSE
    # Lemma 62: q_BD = q_BD + eps 1/2 q_BD r^B_{B/D} with r^B_{B/D} = r^B_{B/I} - r^B_{D/I},
    # here from the inertial-frame positions: r^B_{B/D} = R_BI (r^I_{B/I} - r^I_{D/I}).
    q_BD = ref_mul(ref_conj(q_D), q_B)
    r_BI_B = ref_rotate(ref_conj(q_B), r_BI_I)
    r_DI_B = ref_rotate(ref_conj(q_B), r_DI_I)
    r_BD_B = r_BI_B - r_DI_B
    assert_allclose(r_BD_B, ref_rotate(ref_conj(q_B), r_BI_I - r_DI_I), atol=TOL_POSE)
    assert_allclose(dq_BD, ref_pose_body(q_BD, r_BD_B), rtol=0.0, atol=TOL_POSE)
    r_BD_D = ref_rotate(q_BD, r_BD_B)
    assert_allclose(dq_BD, ref_pose_parent(q_BD, r_BD_D), rtol=0.0, atol=TOL_POSE)
    assert_allclose(dq_translation_in_body(dq_BD), r_BD_B, rtol=0.0, atol=TOL_POSE)


# ---------------------------------------------------------------------------- matrix forms


@SETTINGS
@given(dual_quaternions, dual_quaternions)
def test_left_matrix_eq38_reproduces_product(a, b):
    L = dq_left_matrix(a)
    assert_allclose(L @ b, ref_dq_mul(a, b), rtol=0.0, atol=TOL2)
    assert_array_equal(L[:4, :4], quat_left_matrix(a[:4]))
    assert_array_equal(L[4:, 4:], quat_left_matrix(a[:4]))
    assert_array_equal(L[4:, :4], quat_left_matrix(a[4:]))
    assert_array_equal(L[:4, 4:], np.zeros((4, 4)))
    assert_array_equal(DualQuaternion(a).left_matrix(), L)


@SETTINGS
@given(dual_quaternions, dual_vectors)
def test_left_matrix_8x6_eq40_reproduces_product(a, b):
    L = dq_left_matrix_8x6(a)
    assert L.shape == (8, 6)
    assert_allclose(L @ dq_to_six(b), ref_dq_mul(a, b), rtol=0.0, atol=TOL2)
    assert_array_equal(L[:4, :3], quat_left_matrix_4x3(a[:4]))
    assert_array_equal(L[4:, 3:], quat_left_matrix_4x3(a[:4]))
    assert_array_equal(L[4:, :3], quat_left_matrix_4x3(a[4:]))
    assert_array_equal(L[:4, 3:], np.zeros((4, 3)))
    assert_array_equal(DualQuaternion(a).left_matrix_8x6(), L)


@SETTINGS
@given(dual_vectors, dual_vectors)
def test_cross_matrix_eq39_reproduces_cross_product(a, b):
    C = dq_cross_matrix(a)
    assert C.shape == (6, 6)
    expected = np.concatenate(
        (np.cross(a[1:4], b[1:4]), np.cross(a[5:8], b[1:4]) + np.cross(a[1:4], b[5:8]))
    )
    assert_allclose(C @ dq_to_six(b), expected, rtol=0.0, atol=TOL2)
    assert_allclose(dq_to_six(dq_cross(a, b)), expected, rtol=0.0, atol=TOL2)
    assert_array_equal(C[:3, 3:], np.zeros((3, 3)))
    assert_array_equal(DualQuaternion(a).cross_matrix(), C)


@SETTINGS
@given(matrices8, dual_quaternions)
def test_rmatmul_is_star_product(M, q):
    # M * q of §2.2 (an 8x8 matrix times [q]); a nested list reaches __rmatmul__.
    result = M.tolist() @ DualQuaternion(q)
    assert isinstance(result, DualQuaternion)
    assert_allclose(result.as_array(), M @ q, rtol=0.0, atol=0.0)


def test_ndarray_matmul_dual_quaternion_returns_dual_quaternion():
    # BUG: as for Quaternion, ndarray @ DualQuaternion returns an ndarray because
    # DualQuaternion defines __array__ without __array_ufunc__ = None; __rmatmul__ is bypassed.
    result = np.eye(8) @ DualQuaternion.identity()
    assert isinstance(result, DualQuaternion), f"M @ q returned {type(result).__name__}"


@SETTINGS
@given(vectors(6))
def test_six_vector_bar_map_round_trip(v):
    q = six_to_dq(v)
    assert_array_equal(q, _embed_six(v))
    assert_array_equal(dq_to_six(q), v)
    assert_array_equal(DualQuaternion.from_six(v).six(), v)


# ---------------------------------------------------------------------------- pose


@SETTINGS
@given(unit_quaternions, vectors(3))
def test_pose_eq44_parent_and_body_forms_agree(q, r_B):
    r_I = ref_rotate(q, r_B)  # r^I = R_IB r^B
    from_I = dq_from_pose(q, r_I=r_I)
    from_B = dq_from_pose(q, r_B=r_B)
    assert_allclose(from_I, from_B, rtol=0.0, atol=TOL_POSE)
    assert_allclose(from_I, ref_pose_parent(q, r_I), rtol=0.0, atol=TOL_POSE)
    assert_allclose(from_B, ref_pose_body(q, r_B), rtol=0.0, atol=TOL_POSE)
    assert_allclose(DualQuaternion.from_pose(Quaternion(q), r_B=r_B).as_array(), from_B)


def test_pose_eq44_needs_exactly_one_position():
    q = [1.0, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="exactly one"):
        dq_from_pose(q)
    with pytest.raises(ValueError, match="exactly one"):
        DualQuaternion.from_pose(q, r_I=[1.0, 2.0, 3.0], r_B=[1.0, 2.0, 3.0])


@SETTINGS
@given(unit_quaternions, vectors(3))
def test_translation_recovery_eq45(q, r_I):
    q_BI = ref_pose_parent(q, r_I)
    assert_allclose(dq_translation_in_parent(q_BI), r_I, rtol=0.0, atol=TOL_POSE)
    assert_allclose(dq_translation_in_body(q_BI), ref_rotate(ref_conj(q), r_I), atol=TOL_POSE)
    assert_allclose(DualQuaternion(q_BI).translation_in_parent(), r_I, rtol=0.0, atol=TOL_POSE)
    assert_allclose(
        DualQuaternion(q_BI).translation_in_body(), dq_translation_in_body(q_BI), atol=0.0
    )


def test_unit_residual_eq46_detects_non_unit():
    q = np.array([2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert dq_unit_residual(q) == (3.0, 0.0)
    q = np.array([1.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0])
    assert dq_unit_residual(q) == (0.0, 0.5)
    assert not DualQuaternion(q).is_unit()


@SETTINGS
@given(unit_dqs)
def test_vector_parts_eq47_inverts_six(q):
    q = q if q[0] >= 0.0 else -q  # Eq. (47) takes q_r0 >= 0 (-180 < phi < 180 deg, Lemma 60)
    # q_r0 = sqrt(1 - |q_r|^2) loses digits as q_r0 -> 0: error ~ eps |q_d| / q_r0 <= 2e-13.
    assume(q[0] > 0.05)
    assert_allclose(dq_from_vector_parts(dq_to_six(q)), q, rtol=0.0, atol=1e-11)
    assert_allclose(DualQuaternion.from_vector_parts(dq_to_six(q)).as_array(), q, atol=1e-11)


@pytest.mark.parametrize("scale", [1.0 + 1e-9, 1.5, 10.0])
def test_vector_parts_eq47_rejects_real_vector_longer_than_one(scale):
    v = np.array([0.6, 0.0, 0.8, 1.0, 2.0, 3.0]) * np.array([scale] * 3 + [1.0] * 3)
    with pytest.raises(ValueError, match=r"Eq\. 47"):
        dq_from_vector_parts(v)


def test_vector_parts_eq47_rejects_180_degrees():
    with pytest.raises(ValueError, match="180"):
        dq_from_vector_parts([1.0, 0.0, 0.0, 0.0, 1.0, 0.0])


@SETTINGS
@given(unit_dqs)
def test_normalize_eq125_leaves_unit_dq_unchanged(q):
    assert_allclose(dq_normalize(q), q, rtol=0.0, atol=1e-14)
    assert_allclose(DualQuaternion(q).normalized().as_array(), q, rtol=0.0, atol=1e-14)


@SETTINGS
@given(unit_dqs, arrays(np.float64, 8, elements=st.floats(-0.1, 0.1)))
def test_normalize_eq125_projects_perturbed_dq(q, perturbation):
    a = q + perturbation
    out = dq_normalize(a)
    residual_r, residual_d = dq_unit_residual(out)
    assert abs(residual_r) < 1e-14
    assert abs(residual_d) < 1e-14
    # Eq. (125): the real part is a / |a_r|, and the dual part the orthogonal projection of a_d
    # onto the complement of a_r: (a_d - out_d) is parallel to a_r, so no other q_d with
    # q_r . q_d = 0 is closer to a_d.
    assert_allclose(out[:4], a[:4] / np.linalg.norm(a[:4]), rtol=0.0, atol=1e-15)
    removed = a[4:] - out[4:]
    assert_allclose(removed, (removed @ out[:4]) * out[:4], rtol=0.0, atol=1e-14)
    projection = np.eye(4) - np.outer(a[:4], a[:4]) / (a[:4] @ a[:4])
    assert_allclose(out[4:], projection @ a[4:], rtol=0.0, atol=1e-14)
    assert_allclose(dq_normalize(out), out, rtol=0.0, atol=1e-14)  # a projection is idempotent


# ---------------------------------------------------------------------------- Drake RigidTransform


@SETTINGS
@given(unit_quaternions, vectors(3))
def test_from_rigid_transform_is_pose_eq44(q, p):
    X_IB = drake_transform(q, p)
    same_up_to_sign(
        DualQuaternion.from_rigid_transform(X_IB).as_array(), ref_pose_parent(q, p), TOL_POSE
    )


@SETTINGS
@given(unit_dqs)
def test_rigid_transform_round_trips(q):
    X = DualQuaternion(q).to_rigid_transform()
    assert isinstance(X, RigidTransform)
    back = DualQuaternion.from_rigid_transform(X).as_array()
    same_up_to_sign(back, q, TOL_POSE)
    X_again = DualQuaternion(back).to_rigid_transform()
    assert_allclose(X_again.GetAsMatrix4(), X.GetAsMatrix4(), rtol=0.0, atol=TOL_POSE)


@SETTINGS
@given(unit_quaternions, vectors(3), vectors(3))
def test_to_rigid_transform_rotation_and_translation(q, r_I, p_B):
    X_IB = DualQuaternion(ref_pose_parent(q, r_I)).to_rigid_transform()
    assert_allclose(X_IB.translation(), r_I, rtol=0.0, atol=TOL_POSE)
    # X_IB maps a point given in B to I: p_I = r^I_{B/I} + vec(q p_B q*).
    assert_allclose(X_IB.multiply(p_B), r_I + ref_rotate(q, p_B), rtol=0.0, atol=TOL_POSE)


@SETTINGS
@given(unit_quaternions, vectors(3), unit_quaternions, vectors(3))
def test_composition_matches_drake(q_AB, p_AB, q_BC, p_BC):
    # X_AC = X_AB X_BC  <=>  q_C/A = q_B/A q_C/B, the order of Eq. (54) (q_B/I = q_D/I q_B/D).
    X_AB, X_BC = drake_transform(q_AB, p_AB), drake_transform(q_BC, p_BC)
    dq_BA = DualQuaternion.from_rigid_transform(X_AB)
    dq_CB = DualQuaternion.from_rigid_transform(X_BC)
    dq_CA = DualQuaternion.from_rigid_transform(X_AB @ X_BC)
    # Composed translations reach ~30, hence 1e-11.
    same_up_to_sign((dq_BA * dq_CB).as_array(), dq_CA.as_array(), atol=1e-11)


def test_composition_in_the_other_order_differs():
    # Makes the previous test order-sensitive: for these two poses q_CB q_BA != +-q_CA.
    X_AB = RigidTransform(RotationMatrix.MakeZRotation(math.pi / 2), [1.0, 0.0, 0.0])
    X_BC = RigidTransform(RotationMatrix.MakeXRotation(math.pi / 2), [0.0, 2.0, 0.0])
    dq_BA = DualQuaternion.from_rigid_transform(X_AB)
    dq_CB = DualQuaternion.from_rigid_transform(X_BC)
    dq_CA = DualQuaternion.from_rigid_transform(X_AB @ X_BC).as_array()
    wrong = (dq_CB * dq_BA).as_array()
    assert min(np.abs(wrong - dq_CA).max(), np.abs(wrong + dq_CA).max()) > 0.1


# ---------------------------------------------------------------------------- exp / log


def screw_six(n, theta, p, d):
    """log of the screw (rotation theta about the line through p along n, slide d along n)."""
    return 0.5 * np.concatenate((theta * n, d * n + theta * np.cross(p, n)))


def screw_transform(n, theta, p, d):
    """The same screw built from Drake: x -> R (x - p) + p + d n."""
    R = RotationMatrix(AngleAxis(theta, n))
    return RigidTransform(R, p - R.multiply(p) + d * n)


@SETTINGS
@given(unit_axes, st.floats(0.1, 3.1), vectors(3), st.floats(-10.0, 10.0))
def test_exp_of_screw_motion(n, theta, p, d):
    q = dq_exp(screw_six(n, theta, p, d))
    X_expected = screw_transform(n, theta, p, d)
    X = DualQuaternion(q).to_rigid_transform()
    # Translations reach |p - R p + d n| <= ~45, hence 1e-11.
    assert_allclose(X.GetAsMatrix4(), X_expected.GetAsMatrix4(), rtol=0.0, atol=1e-11)
    same_up_to_sign(q, DualQuaternion.from_rigid_transform(X_expected).as_array(), atol=1e-11)
    assert_allclose(DualQuaternion.exp(screw_six(n, theta, p, d)).as_array(), q, atol=0.0)


@pytest.mark.parametrize("theta", [0.0, 1e-12, 1.8e-8, 2.2e-8, 1e-6, 1.0, 3.0])
def test_exp_log_of_screw_across_small_angle_branch(theta):
    # exp switches to a series below a half angle of 1e-8 (theta = 2e-8), with errors
    # O(theta^2 |b|) < 1e-15 here; log has no series. Both sides agree with the screw to 1e-12.
    n = np.array([2.0, -1.0, 2.0]) / 3.0
    p, d = np.array([0.5, 1.0, -1.5]), 0.7
    expected = DualQuaternion.from_rigid_transform(screw_transform(n, theta, p, d)).as_array()
    six = screw_six(n, theta, p, d)
    assert_allclose(dq_exp(six), expected, rtol=0.0, atol=1e-12)
    assert_allclose(dq_log(expected), six, rtol=0.0, atol=1e-12)


@SETTINGS
@given(unit_dqs)
def test_exp_inverts_log(q):
    q = q if q[0] >= 0.0 else -q  # rotation angle < 180 deg
    assume(q[0] > 1e-3)
    log = dq_log(q)
    assert_allclose(log[:3], quat_log(q[:4]), rtol=0.0, atol=1e-12)  # real part: half-angle vector
    assert_allclose(dq_exp(log), q, rtol=0.0, atol=1e-11)
    assert_allclose(DualQuaternion(q).log(), log, rtol=0.0, atol=0.0)
    # -q (rotation angle > 180 deg, the same pose by Lemma 60) is also recovered.
    assume(np.linalg.norm(q[1:4]) > 1e-6)
    assert_allclose(dq_exp(dq_log(-q)), -q, rtol=0.0, atol=1e-11)


@pytest.mark.parametrize("delta", [0.0, 1e-9])
def test_exp_inverts_log_near_minus_one(delta):
    # BUG: dq_log's small-angle branch (|vec q_r| < 1e-8) ignores the sign of q_r0, so for
    # q_r ~ -1 it returns a real part ~0 and exp(log q) = -q (same pose, not the same q).
    q_r = np.array([-math.cos(delta), math.sin(delta), 0.0, 0.0])
    q = ref_pose_parent(q_r, np.array([1.0, 2.0, 3.0]))
    assert_allclose(dq_exp(dq_log(q)), q, rtol=0.0, atol=1e-12)


@SETTINGS
@given(arrays(np.float64, 3, elements=st.floats(-1.8, 1.8)), vectors(3))
def test_log_inverts_exp(a, b):
    v = np.concatenate((a, b))  # |a| <= 3.12 < pi: the half angle returned by log
    q = dq_exp(v)
    residual_r, residual_d = dq_unit_residual(q)
    assert abs(residual_r) < 1e-14
    assert abs(residual_d) < 1e-13
    # |b| <= 17 and the dual part is recovered through divisions by sin(|a|); 1e-10 is ~1e5 ulps.
    assert_allclose(dq_log(q), v, rtol=0.0, atol=1e-10)


@SETTINGS
@given(vectors(3))
def test_log_of_pure_translation(t):
    q = np.concatenate(([1.0, 0.0, 0.0, 0.0], 0.5 * vq(t)))  # 1 + eps 1/2 t
    assert_allclose(dq_log(q), np.concatenate((np.zeros(3), t / 2)), rtol=0.0, atol=1e-15)
    assert_allclose(dq_exp(np.concatenate((np.zeros(3), t / 2))), q, rtol=0.0, atol=1e-15)


# ---------------------------------------------------------------------------- ScLERP


@SETTINGS
@given(unit_dqs, unit_dqs)
def test_sclerp_endpoints(a, b):
    assert_allclose(dq_sclerp(a, b, 0.0), a, rtol=0.0, atol=TOL_POSE)
    same_up_to_sign(dq_sclerp(a, b, 1.0), b, atol=1e-11)


@SETTINGS
@given(unit_axes, st.floats(0.01, 3.1))
def test_sclerp_midpoint_of_pure_rotation(n, phi):
    a = DualQuaternion.identity()
    b = DualQuaternion.from_pose(ref_axis_angle(n, phi), r_I=np.zeros(3))
    expected = np.concatenate((ref_axis_angle(n, phi / 2), np.zeros(4)))
    assert_allclose(a.sclerp(b, 0.5).as_array(), expected, rtol=0.0, atol=1e-14)


def test_sclerp_takes_the_shorter_screw():
    # A +270 deg rotation is a -90 deg one: the midpoint is a -45 deg rotation.
    n = np.array([0.0, 0.0, 1.0])
    b = np.concatenate((ref_axis_angle(n, 1.5 * math.pi), np.zeros(4)))
    mid = dq_sclerp(DualQuaternion.identity().as_array(), b, 0.5)
    same_up_to_sign(mid, np.concatenate((ref_axis_angle(n, -math.pi / 4), np.zeros(4))), 1e-14)


@SETTINGS
@given(vectors(3))
def test_sclerp_midpoint_of_pure_translation(t):
    b = DualQuaternion.from_pose([1.0, 0.0, 0.0, 0.0], r_I=t)
    mid = DualQuaternion.identity().sclerp(b, 0.5)
    assert_allclose(mid.real.as_array(), [1.0, 0.0, 0.0, 0.0], rtol=0.0, atol=0.0)
    assert_allclose(mid.translation_in_parent(), t / 2, rtol=0.0, atol=1e-14)


@SETTINGS
@given(unit_dqs, unit_dqs)
def test_sclerp_constant_screw_speed(a, b):
    steps = 4
    poses = [dq_sclerp(a, b, k / steps) for k in range(steps + 1)]
    increments = [dq_mul(dq_conj(p), p_next) for p, p_next in itertools.pairwise(poses)]
    increments = [inc if inc[0] >= 0.0 else -inc for inc in increments]
    logs = [dq_log(inc) for inc in increments]
    for log in logs[1:]:
        assert_allclose(log, logs[0], rtol=0.0, atol=1e-10)
    delta = dq_mul(dq_conj(a), b)
    delta = delta if delta[0] >= 0.0 else -delta
    assert_allclose(steps * logs[0], dq_log(delta), rtol=0.0, atol=1e-10)


@SETTINGS
@given(unit_dqs, unit_dqs, st.floats(0.0, 1.0))
def test_sclerp_is_unit(a, b, t):
    residual_r, residual_d = dq_unit_residual(dq_sclerp(a, b, t))
    assert abs(residual_r) < 1e-13
    assert abs(residual_d) < 1e-12


# ---------------------------------------------------------------------------- value type


def test_as_array_returns_copy_and_parts_are_quaternions():
    q = DualQuaternion(np.arange(8.0))
    a = q.as_array()
    a[0] = 99.0
    assert_array_equal(q.as_array(), np.arange(8.0))
    assert q.real == Quaternion([0.0, 1.0, 2.0, 3.0])
    assert q.dual == Quaternion([4.0, 5.0, 6.0, 7.0])
    assert DualQuaternion.from_parts(q.real, q.dual) == q
    assert DualQuaternion.from_parts([0.0, 1.0, 2.0, 3.0], [4.0, 5.0, 6.0, 7.0]) == q


def test_internal_array_is_read_only():
    q = DualQuaternion(np.arange(8.0))
    with pytest.raises(ValueError):
        q._a[0] = 5.0
    source = np.arange(8.0)
    q = DualQuaternion(source)
    source[0] = 99.0
    assert q.as_array()[0] == 0.0


@pytest.mark.parametrize("bad", [[1.0] * 4, [1.0] * 7, [1.0] * 9, np.zeros((2, 3))])
def test_wrong_length_raises(bad):
    with pytest.raises(ValueError, match="8 elements"):
        DualQuaternion(bad)


def test_operators():
    a = DualQuaternion(np.arange(8.0))
    b = DualQuaternion(np.ones(8))
    assert a + b == DualQuaternion(np.arange(8.0) + 1.0)
    assert a - b == DualQuaternion(np.arange(8.0) - 1.0)
    assert -a == DualQuaternion(-np.arange(8.0))
    assert 2.0 * a == DualQuaternion(2.0 * np.arange(8.0))
    assert a * 2.0 == DualQuaternion(2.0 * np.arange(8.0))
    assert a * b == DualQuaternion(ref_dq_mul(np.arange(8.0), np.ones(8)))
    assert a.conj() == DualQuaternion(ref_dq_conj(np.arange(8.0)))
    assert a.swap() == DualQuaternion(ref_swap(np.arange(8.0)))
    assert a.sc() == DualQuaternion([0.0, 0, 0, 0, 4.0, 0, 0, 0])
    assert a.vec() == DualQuaternion([0.0, 1, 2, 3, 0, 5, 6, 7])
    assert a.dot(b) == DualQuaternion(dq_dot(np.arange(8.0), np.ones(8)))
    assert a.cross(b) == DualQuaternion(dq_cross(np.arange(8.0), np.ones(8)))
    assert a.norm() == math.sqrt(140.0)
    assert a != np.arange(8.0)
    assert a.isclose(DualQuaternion(np.arange(8.0) + 1e-13))
    assert not a.isclose(DualQuaternion(np.arange(8.0) + 1e-9))


def test_equal_dual_quaternions_have_equal_hashes():
    # BUG: as for Quaternion, __hash__ hashes raw bytes while __eq__ treats 0.0 == -0.0.
    q = DualQuaternion.identity()
    assert q.conj() == q
    assert hash(q.conj()) == hash(q)


def test_repr_is_informative():
    text = repr(DualQuaternion([1.0, 0.0, 0.0, 0.0, 0.0, 0.25, -1.5, 2.0]))
    assert text.startswith("DualQuaternion(")
    for number in ("0.25", "-1.5", "2."):
        assert number in text
