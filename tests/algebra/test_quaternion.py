"""Quaternion algebra of seed §2.1 (Eqs. 3-25, Lemmas 1-22) against independent references.

References used here: Eq. (5) written in vector form with ``np.cross`` (independent of the
component-coded ``quat_mul``), Eigen's Hamilton product through pydrake, Drake's rotation
matrices / roll-pitch-yaw, and the Rodrigues formula.

Tolerances: inputs are bounded by 10, so an entry of a product of k quaternions is at most
about 4^(k-1) 10^k and carries a rounding error of a few ulps of that: 1e-11 covers two factors
(<= 400), 1e-9 three factors (<= 1.6e4). Computations on unit quaternions are O(1) and get
1e-12 (a few hundred ulps), unless stated otherwise.
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose, assert_array_equal
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
from pydrake.math import RollPitchYaw, RotationMatrix

from dqdrake.algebra import (
    Quaternion,
    euler321_to_quat,
    quat_conj,
    quat_cross,
    quat_cross_matrix,
    quat_dot,
    quat_exp,
    quat_left_matrix,
    quat_left_matrix_4x3,
    quat_log,
    quat_mul,
    quat_norm,
    quat_sc,
    quat_to_euler321,
    quat_to_rotation,
    quat_vec,
    rotation_to_quat,
    skew,
)

TOL2 = 1e-11  # expressions with two bounded factors (see module docstring)
TOL3 = 1e-9  # expressions with three bounded factors
TOL_UNIT = 1e-12  # O(1) computations on unit quaternions

SETTINGS = settings(deadline=None)  # example counts come from the profile (tests/conftest.py)

# ---------------------------------------------------------------------------- strategies

FINITE = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def vectors(n):
    return arrays(np.float64, n, elements=FINITE)


quaternions = vectors(4)
vector_quaternions = vectors(3).map(lambda v: np.concatenate(([0.0], v)))
unit_quaternions = (
    vectors(4).filter(lambda v: np.linalg.norm(v) > 0.1).map(lambda v: v / np.linalg.norm(v))
)
unit_axes = (
    vectors(3).filter(lambda v: np.linalg.norm(v) > 0.1).map(lambda v: v / np.linalg.norm(v))
)
angles = st.floats(-math.pi, math.pi, allow_nan=False)
matrices4 = arrays(np.float64, (4, 4), elements=FINITE)

# ---------------------------------------------------------------------------- references


def ref_mul(a, b):
    """Eq. (5): ab = (a0 b0 - a.b, a0 b + b0 a + a x b), in vector form."""
    a0, av = a[0], np.asarray(a[1:])
    b0, bv = b[0], np.asarray(b[1:])
    return np.concatenate(([a0 * b0 - av @ bv], a0 * bv + b0 * av + np.cross(av, bv)))


def ref_conj(a):
    return np.asarray(a) * np.array([1.0, -1.0, -1.0, -1.0])


def ref_rotate(q, v):
    """vec(q v q*) of Eq. (20): the inertial coordinates of the body vector v."""
    return ref_mul(ref_mul(q, np.concatenate(([0.0], v))), ref_conj(q))[1:]


def ref_axis_angle(n, phi):
    n = np.asarray(n, dtype=float)
    return np.concatenate(([math.cos(phi / 2)], math.sin(phi / 2) * n / np.linalg.norm(n)))


def ref_rodrigues(n, phi):
    K = np.array([[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]])
    return np.eye(3) + math.sin(phi) * K + (1.0 - math.cos(phi)) * K @ K


def star(M, q):
    """M * q of §2.1 through Quaternion.__rmatmul__.

    Called directly because ``ndarray @ Quaternion`` never reaches ``__rmatmul__`` (see
    test_ndarray_matmul_quaternion_returns_quaternion).
    """
    return Quaternion(q).__rmatmul__(M)


def same_up_to_sign(actual, desired, atol):
    sign = 1.0 if float(np.dot(actual, desired)) >= 0.0 else -1.0
    assert_allclose(sign * np.asarray(actual), desired, rtol=0.0, atol=atol)


# ---------------------------------------------------------------------------- basic operations


def test_basis_multiplication_table():
    # i^2 = j^2 = k^2 = -1, ij = k = -ji, jk = i = -kj, ki = j = -ik (Hamilton, §2.1).
    one, i, j, k = np.eye(4)
    for u in (i, j, k):
        assert_array_equal(quat_mul(u, u), -one)
    assert_array_equal(quat_mul(i, j), k)
    assert_array_equal(quat_mul(j, i), -k)
    assert_array_equal(quat_mul(j, k), i)
    assert_array_equal(quat_mul(k, j), -i)
    assert_array_equal(quat_mul(k, i), j)
    assert_array_equal(quat_mul(i, k), -j)


@SETTINGS
@given(quaternions, quaternions)
def test_product_eq5_vector_form(a, b):
    assert_allclose(quat_mul(a, b), ref_mul(a, b), rtol=0.0, atol=TOL2)


@SETTINGS
@given(unit_quaternions, unit_quaternions)
def test_product_matches_drake_hamilton_product(a, b):
    expected = DrakeQuaternion(wxyz=a).multiply(DrakeQuaternion(wxyz=b)).wxyz()
    assert_allclose(quat_mul(a, b), expected, rtol=0.0, atol=TOL_UNIT)


@SETTINGS
@given(quaternions, quaternions, quaternions)
def test_product_is_associative(a, b, c):
    assert_allclose(quat_mul(quat_mul(a, b), c), quat_mul(a, quat_mul(b, c)), rtol=0.0, atol=TOL3)


@SETTINGS
@given(quaternions)
def test_conj_sc_vec_norm_eqs_6_9_10_11(a):
    assert_array_equal(quat_conj(a), [a[0], -a[1], -a[2], -a[3]])  # Eq. (6)
    assert_array_equal(quat_sc(a), [a[0], 0.0, 0.0, 0.0])  # Eq. (10)
    assert_array_equal(quat_vec(a), [0.0, a[1], a[2], a[3]])  # Eq. (11)
    assert_array_equal(quat_sc(a) + quat_vec(a), a)
    # Eq. (9): ||a||^2 = a a* = a* a, a scalar quaternion.
    n2 = quat_norm(a) ** 2
    assert_allclose(quat_mul(a, quat_conj(a)), [n2, 0, 0, 0], rtol=0.0, atol=TOL2)
    assert_allclose(quat_mul(quat_conj(a), a), [n2, 0, 0, 0], rtol=0.0, atol=TOL2)
    assert math.isclose(quat_norm(a), float(np.linalg.norm(a)), rel_tol=1e-15, abs_tol=0.0)


@SETTINGS
@given(quaternions, quaternions)
def test_dot_eq7(a, b):
    expected = a[0] * b[0] + a[1:] @ b[1:]
    assert math.isclose(quat_dot(a, b), expected, rel_tol=0.0, abs_tol=TOL2)
    # a . b = 1/2 (a* b + b* a) = 1/2 (a b* + b a*), a scalar quaternion.
    for half_sum in (
        0.5 * (ref_mul(ref_conj(a), b) + ref_mul(ref_conj(b), a)),
        0.5 * (ref_mul(a, ref_conj(b)) + ref_mul(b, ref_conj(a))),
    ):
        assert_allclose(half_sum, [quat_dot(a, b), 0, 0, 0], rtol=0.0, atol=TOL2)
    assert_allclose(
        Quaternion(a).dot(Quaternion(b)).as_array(), [expected, 0, 0, 0], rtol=0, atol=TOL2
    )


@SETTINGS
@given(quaternions, quaternions)
def test_cross_eq8_definition(a, b):
    # Eq. (8): a x b = (0, b0 a + a0 b + a x b) = 1/2 (ab - b* a*).
    explicit = np.concatenate(([0.0], b[0] * a[1:] + a[0] * b[1:] + np.cross(a[1:], b[1:])))
    assert_allclose(quat_cross(a, b), explicit, rtol=0.0, atol=TOL2)
    half_difference = 0.5 * (ref_mul(a, b) - ref_mul(ref_conj(b), ref_conj(a)))
    assert_allclose(quat_cross(a, b), half_difference, rtol=0.0, atol=TOL2)
    assert_allclose(Quaternion(a).cross(Quaternion(b)).as_array(), explicit, rtol=0, atol=TOL2)


def test_cross_eq8_is_not_the_vector_cross_product_for_general_quaternions():
    # 1 x i = (0, 1 i + 0 + 0) = i, whereas the R^3 cross product of the vector parts is 0.
    one, i = np.eye(4)[0], np.eye(4)[1]
    assert_array_equal(quat_cross(one, i), i)
    assert_array_equal(quat_cross(i, i), np.zeros(4))


@SETTINGS
@given(vector_quaternions, vector_quaternions, vector_quaternions)
def test_vector_quaternion_cross_properties_eqs_16_17_18(a, b, c):
    # For a, b in H^v the cross product is (0, a_bar x b_bar).
    assert_allclose(
        quat_cross(a, b), np.concatenate(([0.0], np.cross(a[1:], b[1:]))), rtol=0, atol=TOL2
    )
    triple = quat_dot(a, quat_cross(b, c))  # Eq. (16)
    assert math.isclose(triple, quat_dot(b, quat_cross(c, a)), abs_tol=TOL3)
    assert math.isclose(triple, quat_dot(c, quat_cross(a, b)), abs_tol=TOL3)
    assert_allclose(quat_cross(a, a), np.zeros(4), rtol=0.0, atol=TOL2)  # Eq. (17)
    assert_allclose(quat_cross(a, b), -quat_cross(b, a), rtol=0.0, atol=TOL2)  # Eq. (18)


# ---------------------------------------------------------------------------- lemmas


@SETTINGS
@given(quaternions, quaternions)
def test_lemma_6_conjugate_of_product(a, b):
    assert_allclose(
        quat_conj(quat_mul(a, b)), quat_mul(quat_conj(b), quat_conj(a)), rtol=0.0, atol=TOL2
    )


@SETTINGS
@given(quaternions, quaternions, quaternions)
def test_lemma_7_dot_of_product(a, b, c):
    lhs = quat_dot(a, quat_mul(b, c))
    assert math.isclose(lhs, quat_dot(b, quat_mul(a, quat_conj(c))), abs_tol=TOL3)
    assert math.isclose(lhs, quat_dot(c, quat_mul(quat_conj(b), a)), abs_tol=TOL3)


@SETTINGS
@given(quaternions, quaternions)
def test_lemma_10_norm_of_product(a, b):
    assert math.isclose(
        quat_norm(quat_mul(a, b)), quat_norm(a) * quat_norm(b), rel_tol=1e-13, abs_tol=1e-13
    )


@SETTINGS
@given(matrices4, quaternions, quaternions)
def test_lemma_11_matrix_adjoint(M, a, b):
    lhs = star(M, a).dot(Quaternion(b)).scalar
    rhs = Quaternion(a).dot(star(M.T, b)).scalar
    assert math.isclose(lhs, rhs, abs_tol=TOL3)


@SETTINGS
@given(unit_quaternions, vectors(3))
def test_lemma_22_q_and_minus_q_same_rotation(q, v):
    assert_allclose(quat_to_rotation(-q), quat_to_rotation(q), rtol=0.0, atol=0.0)
    assert_allclose(ref_rotate(-q, v), ref_rotate(q, v), rtol=0.0, atol=TOL2)


# ---------------------------------------------------------------------------- matrix forms


@SETTINGS
@given(vectors(3), vectors(3))
def test_skew_eq12_is_cross_product(a, b):
    assert_allclose(skew(a) @ b, np.cross(a, b), rtol=0.0, atol=TOL2)
    assert_array_equal(skew(a), -skew(a).T)


@SETTINGS
@given(vector_quaternions, vector_quaternions)
def test_cross_matrix_eq12_reproduces_cross_product(a, b):
    M = quat_cross_matrix(a)
    assert M.shape == (4, 4)
    assert_array_equal(M[0, :], np.zeros(4))
    assert_array_equal(M[:, 0], np.zeros(4))
    assert_allclose(M @ b, quat_cross(a, b), rtol=0.0, atol=TOL2)
    assert_array_equal(Quaternion(a).cross_matrix(), M)


@SETTINGS
@given(quaternions, quaternions)
def test_left_matrix_eq13_reproduces_product(a, b):
    assert_allclose(quat_left_matrix(a) @ b, ref_mul(a, b), rtol=0.0, atol=TOL2)
    assert_array_equal(Quaternion(a).left_matrix(), quat_left_matrix(a))


@SETTINGS
@given(quaternions)
def test_left_matrix_eq13_block_structure(a):
    L = quat_left_matrix(a)
    assert_array_equal(L[:, 0], a)  # [a]^L_{4x1} = [a0; a_bar]
    a0, av = a[0], a[1:]
    cross = np.column_stack([np.cross(av, e) for e in np.eye(3)])  # [a_bar]^x built from np.cross
    assert_allclose(L[0, 1:], -av, rtol=0.0, atol=0.0)
    assert_allclose(L[1:, 1:], a0 * np.eye(3) + cross, rtol=0.0, atol=1e-15)
    assert_array_equal(quat_left_matrix_4x3(a), L[:, 1:])


@SETTINGS
@given(quaternions, vectors(3))
def test_left_matrix_4x3_acts_on_vector_part(a, v):
    assert_allclose(
        quat_left_matrix_4x3(a) @ v, ref_mul(a, np.concatenate(([0.0], v))), rtol=0, atol=TOL2
    )


@SETTINGS
@given(matrices4, quaternions)
def test_rmatmul_is_matrix_times_quaternion(M, q):
    # M * q of §2.1 (analogous to a 4x4 matrix times [q]); a nested list reaches __rmatmul__.
    result = M.tolist() @ Quaternion(q)
    assert isinstance(result, Quaternion)
    assert_allclose(result.as_array(), M @ q, rtol=0.0, atol=0.0)
    assert_allclose(star(M, q).as_array(), M @ q, rtol=0.0, atol=0.0)


def test_ndarray_matmul_quaternion_returns_quaternion():
    # BUG: Quaternion defines __array__ but neither __array_ufunc__ = None nor
    # __array_priority__, so ndarray.__matmul__ converts q to an array and returns a plain
    # ndarray; Quaternion.__rmatmul__ ("M * q of §2.1") is never called for an ndarray M.
    M = np.diag([1.0, 2.0, 3.0, 4.0])
    result = M @ Quaternion([1.0, 1.0, 1.0, 1.0])
    assert isinstance(result, Quaternion), f"M @ q returned {type(result).__name__}"


def test_numpy_scalar_times_quaternion_returns_quaternion():
    # BUG (same cause): a numpy scalar on the left (e.g. dt taken from an array) turns the
    # Quaternion into an ndarray instead of calling Quaternion.__rmul__.
    result = np.float64(2.0) * Quaternion([1.0, 0.0, 0.0, 0.0])
    assert isinstance(result, Quaternion), f"np.float64 * q returned {type(result).__name__}"


# ---------------------------------------------------------------------------- rotations


@SETTINGS
@given(unit_quaternions, vectors(3))
def test_rotation_maps_body_to_inertial_eq20(q, v_B):
    # v^I = q v^B q*  <=>  v^I = R_IB v^B, and v^B = q* v^I q  <=>  v^B = R_IB^T v^I.
    R = quat_to_rotation(q)
    assert_allclose(R @ v_B, ref_rotate(q, v_B), rtol=0.0, atol=TOL2)
    assert_allclose(R.T @ v_B, ref_rotate(ref_conj(q), v_B), rtol=0.0, atol=TOL2)
    assert_array_equal(Quaternion(q).rotation_matrix(), R)


@SETTINGS
@given(unit_quaternions)
def test_rotation_matrix_is_proper_orthogonal(q):
    R = quat_to_rotation(q)
    assert_allclose(R @ R.T, np.eye(3), rtol=0.0, atol=TOL_UNIT)
    assert math.isclose(np.linalg.det(R), 1.0, abs_tol=TOL_UNIT)


@SETTINGS
@given(unit_axes, angles)
def test_axis_angle_rotation_matches_rodrigues(n, phi):
    q = Quaternion.from_axis_angle(n, phi)
    assert_allclose(q.rotation_matrix(), ref_rodrigues(n, phi), rtol=0.0, atol=TOL_UNIT)
    assert_allclose(q.as_array(), ref_axis_angle(n, phi), rtol=0.0, atol=1e-15)


@SETTINGS
@given(unit_quaternions)
def test_rotation_to_quat_round_trip(q):
    q2 = rotation_to_quat(quat_to_rotation(q))
    assert q2[0] >= 0.0
    assert math.isclose(np.linalg.norm(q2), 1.0, abs_tol=1e-15)
    same_up_to_sign(q2, q, atol=TOL_UNIT)
    assert_allclose(Quaternion.from_rotation_matrix(quat_to_rotation(q)).as_array(), q2)


@pytest.mark.parametrize(
    ("axis", "angle"),
    [
        ([0.3, -0.2, 0.9], 0.4),  # trace largest: branch 0
        ([1.0, 0.0, 0.0], math.pi),  # exactly 180 deg, R00 largest: branch 1
        ([1.0, 0.1, -0.05], math.pi - 1e-7),  # R00 largest: branch 1
        ([0.05, 1.0, 0.1], math.pi - 1e-7),  # R11 largest: branch 2
        ([0.0, 1.0, 0.0], math.pi),
        ([-0.1, 0.05, 1.0], math.pi - 1e-7),  # R22 largest: branch 3
        ([0.0, 0.0, 1.0], math.pi),
        ([1.0, 1.0, 1.0], math.pi - 1e-9),  # ties between R00, R11, R22
        ([1.0, -2.0, 0.5], -(math.pi - 1e-8)),
    ],
)
def test_rotation_to_quat_each_shepperd_branch(axis, angle):
    # Drake builds R independently. Near 180 deg q0 ~ 1e-8, where the trace branch alone would
    # lose ~8 digits; the 1e-13 tolerance therefore also checks that the right branch is used.
    n = np.asarray(axis) / np.linalg.norm(axis)
    R = RotationMatrix(AngleAxis(angle, n)).matrix()
    q = rotation_to_quat(R)
    assert q[0] >= 0.0
    same_up_to_sign(q, ref_axis_angle(n, angle), atol=1e-13)
    assert_allclose(quat_to_rotation(q), R, rtol=0.0, atol=1e-13)


euler_psi = st.floats(-3.1, 3.1)
euler_theta = st.floats(-1.55, 1.55)
euler_phi = st.floats(-3.1, 3.1)


@SETTINGS
@given(euler_psi, euler_theta, euler_phi)
def test_euler321_round_trip(psi, theta, phi):
    q = euler321_to_quat(psi, theta, phi)
    assert math.isclose(np.linalg.norm(q), 1.0, abs_tol=1e-15)
    # Away from gimbal lock (|theta| <= 1.55, cos theta >= 0.02) the angles are recovered to
    # ~1e-14 / cos(theta).
    assert_allclose(quat_to_euler321(q), [psi, theta, phi], rtol=0.0, atol=1e-11)
    from_class = Quaternion.from_euler321(psi, theta, phi).to_euler321()
    assert_allclose(from_class, [psi, theta, phi], rtol=0.0, atol=1e-11)


@SETTINGS
@given(euler_psi, euler_theta, euler_phi)
def test_euler321_is_yaw_then_pitch_then_roll(psi, theta, phi):
    # q_BI = q_z(psi) q_y(theta) q_x(phi): yaw about K, pitch about J', roll about I''.
    expected = ref_mul(
        ref_mul(ref_axis_angle([0, 0, 1], psi), ref_axis_angle([0, 1, 0], theta)),
        ref_axis_angle([1, 0, 0], phi),
    )
    assert_allclose(euler321_to_quat(psi, theta, phi), expected, rtol=0.0, atol=TOL_UNIT)


@SETTINGS
@given(euler_psi, euler_theta, euler_phi)
def test_euler321_matches_drake_roll_pitch_yaw(psi, theta, phi):
    R_drake = RollPitchYaw(phi, theta, psi).ToRotationMatrix().matrix()
    assert_allclose(
        quat_to_rotation(euler321_to_quat(psi, theta, phi)), R_drake, rtol=0.0, atol=TOL_UNIT
    )


@SETTINGS
@given(unit_quaternions)
def test_quat_to_euler321_matches_drake(q):
    rpy = RollPitchYaw(RotationMatrix(quat_to_rotation(q)))
    assume(abs(rpy.pitch_angle()) < 1.5)  # near gimbal lock the yaw/roll split is ill-posed
    difference = quat_to_euler321(q) - rpy.vector()[::-1]
    wrapped = np.angle(np.exp(1j * difference))  # +pi and -pi are the same yaw/roll
    assert_allclose(wrapped, np.zeros(3), rtol=0.0, atol=1e-10)


# ---------------------------------------------------------------------------- Drake conversions


@SETTINGS
@given(unit_quaternions)
def test_drake_quaternion_round_trip(q):
    dq = Quaternion(q).to_drake()
    assert isinstance(dq, DrakeQuaternion)
    assert_allclose(dq.wxyz(), q, rtol=0.0, atol=1e-15)
    assert_allclose(Quaternion.from_drake(dq).as_array(), dq.wxyz(), rtol=0.0, atol=0.0)


@SETTINGS
@given(unit_quaternions)
def test_drake_rotation_matrix_round_trip(q):
    R = RotationMatrix(DrakeQuaternion(wxyz=q))
    back = Quaternion.from_drake(R).as_array()
    same_up_to_sign(back, q, atol=TOL_UNIT)
    assert_allclose(Quaternion(back).to_drake_rotation_matrix().matrix(), R.matrix(), atol=TOL_UNIT)


@SETTINGS
@given(unit_quaternions, vectors(3))
def test_drake_rotation_matrix_maps_body_to_inertial(q_BI, v_B):
    # Conventions: RotationMatrix(Quaternion(q_BI)) maps B coordinates to I coordinates (Eq. 20).
    R_IB = RotationMatrix(Quaternion(q_BI).to_drake())
    assert_allclose(R_IB.multiply(v_B), ref_rotate(q_BI, v_B), rtol=0.0, atol=TOL2)
    assert_allclose(R_IB.matrix(), quat_to_rotation(q_BI), rtol=0.0, atol=TOL_UNIT)
    assert_allclose(Quaternion(q_BI).to_drake_rotation_matrix().matrix(), R_IB.matrix(), atol=1e-15)


# ---------------------------------------------------------------------------- exp / log


@SETTINGS
@given(arrays(np.float64, 3, elements=st.floats(-1.8, 1.8)))  # |v| <= 3.12 < pi
def test_log_inverts_exp(v):
    # log returns the half-angle vector with half angle in [0, pi], so |v| < pi is recovered.
    q = quat_exp(v)
    assert math.isclose(np.linalg.norm(q), 1.0, abs_tol=1e-15)
    assert_allclose(quat_log(q), v, rtol=0.0, atol=TOL_UNIT)
    assert_allclose(Quaternion.exp(v).log(), v, rtol=0.0, atol=TOL_UNIT)


@SETTINGS
@given(unit_quaternions)
def test_exp_inverts_log(q):
    # q ~ -1 is left to test_exp_inverts_log_near_minus_one (a known failure).
    assume(q[0] > 0.0 or np.linalg.norm(q[1:]) > 1e-6)
    assert_allclose(quat_exp(quat_log(q)), q, rtol=0.0, atol=TOL_UNIT)


@SETTINGS
@given(unit_axes, angles)
def test_from_axis_angle_is_exp_of_half_angle_vector(n, phi):
    assert_allclose(
        Quaternion.from_axis_angle(n, phi).as_array(), quat_exp(phi / 2 * n), rtol=0, atol=1e-15
    )
    # and rotates by phi about n (Rodrigues), §2.1.1.
    assert_allclose(quat_to_rotation(quat_exp(phi / 2 * n)), ref_rodrigues(n, phi), atol=1e-12)


@pytest.mark.parametrize("scale", [0.0, 1e-20, 1e-12, 0.9e-8, 1.1e-8, 1e-6])
def test_exp_log_small_angle_branch(scale):
    # Below |v| = 1e-8 exp/log switch to series; the series error is O(|v|^3) < 1e-24.
    v = scale * np.array([0.6, -0.8, 0.0])
    q = quat_exp(v)
    expected = np.concatenate(([math.cos(scale)], math.sin(scale) * np.array([0.6, -0.8, 0.0])))
    assert_allclose(q, expected, rtol=0.0, atol=1e-16)
    assert_allclose(quat_log(q), v, rtol=1e-12, atol=1e-30)


@pytest.mark.parametrize("delta", [0.0, 1e-9])
def test_exp_inverts_log_near_minus_one(delta):
    # BUG: quat_log's small-angle branch (|q_bar| < 1e-8) returns q_bar / q0 without looking at
    # the sign of q0, so for q ~ -1 (rotation ~ 360 deg, documented range phi in [0, 2 pi]) it
    # returns ~0 instead of ~pi n, and exp(log q) = -q instead of q.
    q = np.array([-math.cos(delta), math.sin(delta), 0.0, 0.0])
    assert_allclose(quat_exp(quat_log(q)), q, rtol=0.0, atol=1e-12)


def test_from_axis_angle_rejects_zero_axis():
    # BUG (bad input gets a clear error, nothing silently guessed): a zero
    # axis gives a NaN quaternion with only a RuntimeWarning.
    with pytest.raises(ValueError, match="axis"):
        Quaternion.from_axis_angle([0.0, 0.0, 0.0], 1.0)


# ---------------------------------------------------------------------------- value type


def test_as_array_returns_copy():
    q = Quaternion([1.0, 2.0, 3.0, 4.0])
    a = q.as_array()
    a[0] = 99.0
    assert_array_equal(q.as_array(), [1.0, 2.0, 3.0, 4.0])
    v = q.vector
    v[0] = 99.0
    assert_array_equal(q.vector, [2.0, 3.0, 4.0])
    np.asarray(q)[0] = 99.0
    assert q.scalar == 1.0


def test_internal_array_is_read_only():
    q = Quaternion([1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError):
        q._a[0] = 5.0
    with pytest.raises(AttributeError):
        q.other = 1.0  # __slots__: no new attributes


def test_constructor_copies_its_input():
    source = np.array([1.0, 2.0, 3.0, 4.0])
    q = Quaternion(source)
    source[0] = 99.0
    assert q.scalar == 1.0
    assert source.flags.writeable


@pytest.mark.parametrize("bad", [[1.0, 2.0, 3.0], [1.0] * 5, [1.0] * 8, []])
def test_wrong_length_raises(bad):
    with pytest.raises(ValueError, match="4 elements"):
        Quaternion(bad)


def test_operators():
    a = Quaternion([1.0, 2.0, 3.0, 4.0])
    b = Quaternion([0.5, -1.0, 0.0, 2.0])
    assert a + b == Quaternion([1.5, 1.0, 3.0, 6.0])
    assert a - b == Quaternion([0.5, 3.0, 3.0, 2.0])
    assert -a == Quaternion([-1.0, -2.0, -3.0, -4.0])
    assert 2.0 * a == Quaternion([2.0, 4.0, 6.0, 8.0])
    assert a * 2.0 == Quaternion([2.0, 4.0, 6.0, 8.0])
    assert a * b == Quaternion(ref_mul(a.as_array(), b.as_array()))
    assert a.conj() == Quaternion([1.0, -2.0, -3.0, -4.0])
    assert a.sc() == Quaternion([1.0, 0.0, 0.0, 0.0])
    assert a.vec() == Quaternion([0.0, 2.0, 3.0, 4.0])
    assert a.norm() == math.sqrt(30.0)
    assert a.normalized().isclose(Quaternion(np.array([1.0, 2.0, 3.0, 4.0]) / math.sqrt(30.0)))
    assert Quaternion.identity() == Quaternion([1.0, 0.0, 0.0, 0.0])
    assert Quaternion.from_vector([1.0, 2.0, 3.0]) == Quaternion([0.0, 1.0, 2.0, 3.0])


def test_equality_and_isclose():
    a = Quaternion([1.0, 2.0, 3.0, 4.0])
    assert a == Quaternion([1.0, 2.0, 3.0, 4.0])
    assert a != Quaternion([1.0, 2.0, 3.0, 4.0 + 1e-9])
    assert a.isclose(Quaternion([1.0, 2.0, 3.0, 4.0 + 1e-13]))
    assert not a.isclose(Quaternion([1.0, 2.0, 3.0, 4.0 + 1e-9]))
    assert a != [1.0, 2.0, 3.0, 4.0]  # not equal to non-Quaternions


def test_equal_quaternions_have_equal_hashes():
    # BUG: __eq__ uses np.array_equal (0.0 == -0.0) but __hash__ hashes the raw bytes, so equal
    # values hash differently; e.g. identity().conj() is [1, -0, -0, -0].
    q = Quaternion.identity()
    assert q.conj() == q
    assert hash(q.conj()) == hash(q)
    assert len({q, q.conj()}) == 1


def test_repr_is_informative():
    text = repr(Quaternion([1.0, 0.25, -2.5, 3.0]))
    assert text.startswith("Quaternion(")
    for number in ("1.", "0.25", "-2.5", "3."):
        assert number in text
