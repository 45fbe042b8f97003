"""Dual quaternion algebra of seed §2.2.

A dual quaternion q = q_r + eps q_d is an 8-array ``[q_r, q_d]``; a dual vector quaternion is
also carried as its six-vector ``[vec(q_r), vec(q_d)]`` (the bar map of Eq. 39). Array-level
functions (``dq_*``) are for hot loops; :class:`DualQuaternion` is the immutable value type.
All but the exponential, logarithm and interpolation also take object arrays of Drake's scalars
(AutoDiffXd), for systems that convert their scalar type.

Pose (Eq. 44): q_BI = q_BI + eps 1/2 r^I_{B/I} q_BI = q_BI + eps 1/2 q_BI r^B_{B/I}.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from dqdrake.algebra.any_scalar import as_array, empty, scalar, sqrt, value, zeros
from dqdrake.algebra.array_value import ArrayValue
from dqdrake.algebra.quaternion import (
    ArrayLike,
    Quaternion,
    hamilton_product,
    quat_conj,
    quat_cross,
    quat_exp,
    quat_left_matrix,
    quat_mul,
    quat_to_rotation,
    rotation_to_quat,
    skew,
)
from dqdrake.compiled import inlinable

if TYPE_CHECKING:
    from pydrake.math import RigidTransform

_SMALL_ANGLE = 1e-8

_FLOAT = np.dtype(float)


def dq_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Product ab = a_r b_r + eps (a_r b_d + a_d b_r), Eq. (28)."""
    return np.array(dq_product(*np.asarray(a).tolist(), *np.asarray(b).tolist()))


@inlinable
def dq_product(a0, a1, a2, a3, a4, a5, a6, a7, b0, b1, b2, b3, b4, b5, b6, b7) -> tuple:
    """:func:`dq_mul` on the components (scalars; a tuple of 8), also inside kernels."""
    r = hamilton_product(a0, a1, a2, a3, b0, b1, b2, b3)
    d1 = hamilton_product(a0, a1, a2, a3, b4, b5, b6, b7)
    d2 = hamilton_product(a4, a5, a6, a7, b0, b1, b2, b3)
    return (r[0], r[1], r[2], r[3], d1[0] + d2[0], d1[1] + d2[1], d1[2] + d2[2], d1[3] + d2[3])


def dq_conj(a: np.ndarray) -> np.ndarray:
    """Conjugate a* = a_r* + eps a_d*, Eq. (29)."""
    a0, a1, a2, a3, a4, a5, a6, a7 = np.asarray(a).tolist()
    return np.array((a0, -a1, -a2, -a3, a4, -a5, -a6, -a7))


def dq_swap(a: np.ndarray) -> np.ndarray:
    """Swap a^s = a_d + eps a_r, Eq. (30)."""
    return np.concatenate((a[4:], a[:4]))


def dq_dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot product a . b = a_r . b_r + eps (a_d . b_r + a_r . b_d), Eq. (31), a dual scalar."""
    out = zeros(8, a, b)
    out[0] = a[:4] @ b[:4]
    out[4] = a[4:] @ b[:4] + a[:4] @ b[4:]
    return out


def dq_cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product a x b = a_r x b_r + eps (a_d x b_r + a_r x b_d), Eq. (32)."""
    out = empty(8, a, b)
    out[:4] = quat_cross(a[:4], b[:4])
    out[4:] = quat_cross(a[4:], b[:4]) + quat_cross(a[:4], b[4:])
    return out


def dq_circle(a: np.ndarray, b: np.ndarray) -> float:
    """Circle product a o b = a_r . b_r + a_d . b_d, Eq. (37) (the inner product on R^8)."""
    return scalar(a @ b)


def dq_norm(a: np.ndarray) -> float:
    """Norm ||a|| with ||a||^2 = a o a, Eq. (36)."""
    return scalar(sqrt(a @ a))


def dq_dual_norm_squared(a: np.ndarray) -> np.ndarray:
    """||a||_d^2 = a a* = (a_r . a_r) + eps (2 a_r . a_d), Eq. (33), a dual scalar."""
    return dq_dot(a, a)


def dq_sc(a: np.ndarray) -> np.ndarray:
    """Scalar part sc(a) = sc(a_r) + eps sc(a_d), Eq. (34)."""
    out = zeros(8, a)
    out[0], out[4] = a[0], a[4]
    return out


def dq_vec(a: np.ndarray) -> np.ndarray:
    """Vector part vec(a) = vec(a_r) + eps vec(a_d), Eq. (35)."""
    out = np.array(as_array(a))
    out[0] = out[4] = 0.0
    return out


def dq_left_matrix(a: np.ndarray) -> np.ndarray:
    """[a]^L (8x8) with [ab] = [a]^L [b], Eq. (38)."""
    out = zeros((8, 8), a)
    Lr = quat_left_matrix(a[:4])
    out[:4, :4] = Lr
    out[4:, 4:] = Lr
    out[4:, :4] = quat_left_matrix(a[4:])
    return out


def dq_left_matrix_8x6(a: np.ndarray) -> np.ndarray:
    """[a]^L_{8x6} with [ab] = [a]^L_{8x6} b_bar for a dual vector quaternion b, Eq. (40)."""
    return dq_left_matrix(a)[:, [1, 2, 3, 5, 6, 7]]


def dq_cross_matrix(a: np.ndarray) -> np.ndarray:
    """[a]^x (6x6) of Eq. (39): (a x b)_bar = [a]^x b_bar for dual vector quaternions."""
    out = zeros((6, 6), a)
    Sr = skew(a[1:4])
    out[:3, :3] = Sr
    out[3:, 3:] = Sr
    out[3:, :3] = skew(a[5:8])
    return out


def six_to_dq(v: ArrayLike) -> np.ndarray:
    """The dual vector quaternion (0, v_r) + eps (0, v_d) of the six-vector [v_r, v_d]."""
    out = zeros(8, v)
    out[1:4] = v[0:3]
    out[5:8] = v[3:6]
    return out


def dq_to_six(a: np.ndarray) -> np.ndarray:
    """The six-vector [vec(a_r), vec(a_d)] (the bar map of Eq. 39)."""
    return np.array([a[1], a[2], a[3], a[5], a[6], a[7]])


def dq_from_vector_parts(v: ArrayLike) -> np.ndarray:
    """Unit dual quaternion from its six vector parts, scalar parts by Eq. (47)."""
    v = as_array(v)
    s = scalar(v[:3] @ v[:3])
    if s > 1.0:
        raise ValueError(
            f"vector part of the real quaternion has norm {math.sqrt(value(s)):.6g} > 1; "
            "no unit dual quaternion has it (Eq. 47)"
        )
    qr0 = sqrt(1.0 - s)
    if qr0 == 0.0:
        raise ValueError("scalar part of the real quaternion is 0: Eq. (47) is singular at 180 deg")
    qd0 = -scalar(v[:3] @ v[3:]) / qr0
    return np.array([qr0, v[0], v[1], v[2], qd0, v[3], v[4], v[5]])


def dq_from_pose(
    q: ArrayLike, r_I: ArrayLike | None = None, r_B: ArrayLike | None = None
) -> np.ndarray:
    """q_BI of Eq. (44) from q_BI and either r^I_{B/I} or r^B_{B/I}."""
    if (r_I is None) == (r_B is None):
        raise ValueError("give exactly one of r_I (parent-frame) or r_B (body-frame) position")
    q = as_array(q)
    r = as_array(r_I if r_I is not None else r_B)
    if q.dtype == _FLOAT and r.dtype == _FLOAT:
        # Floats: the same products on Python floats (Eq. 5 with r's scalar part 0.0).
        q0, q1, q2, q3 = q.tolist()
        r1, r2, r3 = r.tolist()
        if r_I is not None:
            return np.array(dq_from_parent_position(q0, q1, q2, q3, r1, r2, r3))
        d = hamilton_product(q0, q1, q2, q3, 0.0, r1, r2, r3)
        return np.array((q0, q1, q2, q3, 0.5 * d[0], 0.5 * d[1], 0.5 * d[2], 0.5 * d[3]))
    out = empty(8, q, r)
    out[:4] = q
    if r_I is not None:
        out[4:] = 0.5 * quat_mul(np.concatenate(([0.0], r)), q)
    else:
        out[4:] = 0.5 * quat_mul(q, np.concatenate(([0.0], r)))
    return out


@inlinable
def dq_from_parent_position(q0, q1, q2, q3, r1, r2, r3):
    """dq_from_pose(q, r_I=r) on Python floats: [q, 1/2 r q] (Eq. 44, r's scalar part 0.0)."""
    d = hamilton_product(0.0, r1, r2, r3, q0, q1, q2, q3)
    return q0, q1, q2, q3, 0.5 * d[0], 0.5 * d[1], 0.5 * d[2], 0.5 * d[3]


def dq_translation_in_parent(a: np.ndarray) -> np.ndarray:
    """r^I_{B/I} = 2 q_d q_r*, Eq. (45)."""
    return 2.0 * quat_mul(a[4:], quat_conj(a[:4]))[1:]


def dq_translation_in_body(a: np.ndarray) -> np.ndarray:
    """r^B_{B/I} = 2 q_r* q_d, Eq. (45)."""
    return 2.0 * quat_mul(quat_conj(a[:4]), a[4:])[1:]


def dq_unit_residual(a: np.ndarray) -> tuple[float, float]:
    """(q_r . q_r - 1, q_r . q_d): both zero for a unit dual quaternion, Eq. (46)."""
    return scalar(a[:4] @ a[:4] - 1.0), scalar(a[:4] @ a[4:])


def dq_normalize(a: np.ndarray) -> np.ndarray:
    """Enforce the unit constraints (46) by Eq. (125)."""
    qr = a[:4]
    n2 = scalar(qr @ qr)
    out = empty(8, a)
    out[:4] = qr / sqrt(n2)
    out[4:] = a[4:] - qr * (scalar(qr @ a[4:]) / n2)
    return out


def _six(v, name: str):
    """A dual vector given as its six-vector [real (3), dual (3)] (its vector parts)."""
    if len(v) != 6:
        raise ValueError(
            f"{name} must be a six-vector [real (3), dual (3)], the vector parts of a dual "
            f"vector quaternion (the conventions' form), got {len(v)} entries"
        )
    return six_to_dq(v)


def dual_vector_in_child(q_XY: np.ndarray, v_Y: np.ndarray) -> np.ndarray:
    """v^X = q_XY* v^Y q_XY = v_r^X + eps (v_d^X + v_r^X x r^X_{X/Y}), Eq. (48) (Lemma 59), on
    six-vectors: v^Y and v^X are [real (3), dual (3)]."""
    return dq_to_six(dq_mul(dq_conj(q_XY), dq_mul(_six(v_Y, "v_Y"), q_XY)))


def dual_vector_in_parent(q_XY: np.ndarray, v_X: np.ndarray) -> np.ndarray:
    """v^Y = q_XY v^X q_XY* = v_r^Y + eps (v_d^Y - v_r^Y x r^Y_{X/Y}), Eq. (49) (Lemma 59), on
    six-vectors: v^X and v^Y are [real (3), dual (3)]."""
    return dq_to_six(dq_mul(q_XY, dq_mul(_six(v_X, "v_X"), dq_conj(q_XY))))


def dq_exp(v: ArrayLike) -> np.ndarray:
    """exp of the dual vector quaternion with six-vector v = [a, b] (a screw motion).

    With a = phi n (|n| = 1), d = n . b and m = (b - d n) / phi, exp is
    cos(phi_hat) + sin(phi_hat) n_hat for the dual angle phi_hat = phi + eps d and the dual unit
    vector n_hat = n + eps m; :func:`dq_log` is its inverse.
    """
    v = np.asarray(v, dtype=float)
    a, b = v[:3], v[3:]
    phi = float(np.linalg.norm(a))
    out = np.empty(8)
    if phi < _SMALL_ANGLE:
        out[:4] = quat_exp(a)
        out[4:] = quat_mul(np.concatenate(([0.0], b)), out[:4])
        out[4:] = 0.5 * (out[4:] + quat_mul(out[:4], np.concatenate(([0.0], b))))
        return out
    n = a / phi
    d = float(n @ b)
    m = (b - d * n) / phi
    c, s = math.cos(phi), math.sin(phi)
    out[0] = c
    out[1:4] = s * n
    out[4] = -d * s
    out[5:8] = d * c * n + s * m
    return out


def dq_log(q: np.ndarray) -> np.ndarray:
    """Six-vector of log q for a unit dual quaternion (inverse of :func:`dq_exp`).

    For the screw q = cos(phi_hat) + sin(phi_hat) n_hat (phi_hat = phi + eps d, half the rotation
    angle and half the slide along the axis; n_hat = n + eps m the axis line), log q is the
    six-vector of phi_hat n_hat = [phi n, d n + phi m].
    """
    qr, qd = q[:4], q[4:]
    s = float(np.linalg.norm(qr[1:]))
    if s == 0.0:
        t_half = quat_mul(qd, quat_conj(qr))[1:]
        if qr[0] > 0.0:
            return np.concatenate((np.zeros(3), t_half))
        # q_r = -1: a full turn about the translation direction, exp([pi n, d n]) = -(1 - eps d n).
        length = float(np.linalg.norm(t_half))
        n = t_half / length if length > 0.0 else np.array([1.0, 0.0, 0.0])
        return np.concatenate((math.pi * n, length * n))
    # No small-angle series: phi m = (phi / sin phi) (vec q_d - d cos phi n) stays accurate as
    # s -> 0, where a series truncated at first order would lose phi |b| (found by hypothesis).
    phi = math.atan2(s, qr[0])
    n = qr[1:] / s
    c, sn = math.cos(phi), math.sin(phi)
    d = -qd[0] * sn + float(n @ qd[1:]) * c
    m = (qd[1:] - d * c * n) / sn
    return np.concatenate((phi * n, d * n + phi * m))


def dq_sclerp(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    """Screw linear interpolation a (a* b)^t along the shorter screw, t in [0, 1]."""
    delta = dq_mul(dq_conj(a), b)
    if delta[0] < 0.0:
        delta = -delta
    return dq_mul(a, dq_exp(t * dq_log(delta)))


class DualQuaternion(ArrayValue):
    """An immutable dual quaternion q = q_r + eps q_d stored as ``[q_r, q_d]``."""

    __slots__ = ()
    SIZE = 8
    LAYOUT = "[q_r, q_d]"
    PRODUCT = staticmethod(dq_mul)

    @classmethod
    def from_parts(cls, real: Quaternion | ArrayLike, dual: Quaternion | ArrayLike):
        return cls(np.concatenate((np.asarray(real, dtype=float), np.asarray(dual, dtype=float))))

    @classmethod
    def identity(cls) -> DualQuaternion:
        return cls([1.0, 0, 0, 0, 0, 0, 0, 0])

    @classmethod
    def from_pose(
        cls,
        q: Quaternion | ArrayLike,
        r_I: ArrayLike | None = None,
        r_B: ArrayLike | None = None,
    ) -> DualQuaternion:
        """Eq. (44) from the attitude and one of r^I_{B/I} (``r_I``) or r^B_{B/I} (``r_B``)."""
        return cls(dq_from_pose(np.asarray(q, dtype=float), r_I=r_I, r_B=r_B))

    @classmethod
    def from_six(cls, v: ArrayLike) -> DualQuaternion:
        """The dual vector quaternion of the six-vector [v_r, v_d] (e.g. a dual velocity)."""
        return cls(six_to_dq(np.asarray(v, dtype=float)))

    @classmethod
    def from_vector_parts(cls, v: ArrayLike) -> DualQuaternion:
        """The unit dual quaternion with these six vector parts, Eq. (47)."""
        return cls(dq_from_vector_parts(v))

    @classmethod
    def exp(cls, v: ArrayLike) -> DualQuaternion:
        return cls(dq_exp(v))

    @classmethod
    def from_rigid_transform(cls, X_IB: RigidTransform) -> DualQuaternion:
        """q_BI from Drake's ``RigidTransform`` X_IB (R_IB and p_IB expressed in I)."""
        q = rotation_to_quat(X_IB.rotation().matrix())
        return cls(dq_from_pose(q, r_I=X_IB.translation()))

    def to_rigid_transform(self) -> RigidTransform:
        """Drake's ``RigidTransform`` X_IB of the unit dual quaternion q_BI."""
        from pydrake.math import RigidTransform, RotationMatrix

        R = quat_to_rotation(self._a[:4] / np.linalg.norm(self._a[:4]))
        return RigidTransform(RotationMatrix(R), dq_translation_in_parent(self._a))

    @property
    def real(self) -> Quaternion:
        return Quaternion(self._a[:4])

    @property
    def dual(self) -> Quaternion:
        return Quaternion(self._a[4:])

    def conj(self) -> DualQuaternion:
        return DualQuaternion(dq_conj(self._a))

    def swap(self) -> DualQuaternion:
        return DualQuaternion(dq_swap(self._a))

    def dot(self, other: DualQuaternion) -> DualQuaternion:
        return DualQuaternion(dq_dot(self._a, other._a))

    def cross(self, other: DualQuaternion) -> DualQuaternion:
        return DualQuaternion(dq_cross(self._a, other._a))

    def circle(self, other: DualQuaternion) -> float:
        return dq_circle(self._a, other._a)

    def norm(self) -> float:
        return dq_norm(self._a)

    def dual_norm(self) -> tuple[float, float]:
        """||a||_d as the dual number (real, dual): the square root of Eq. (33)."""
        d = dq_dual_norm_squared(self._a)
        r = math.sqrt(d[0])
        return r, d[4] / (2.0 * r)

    def sc(self) -> DualQuaternion:
        return DualQuaternion(dq_sc(self._a))

    def vec(self) -> DualQuaternion:
        return DualQuaternion(dq_vec(self._a))

    def six(self) -> np.ndarray:
        """The six-vector [vec(q_r), vec(q_d)]."""
        return dq_to_six(self._a)

    def left_matrix(self) -> np.ndarray:
        return dq_left_matrix(self._a)

    def left_matrix_8x6(self) -> np.ndarray:
        return dq_left_matrix_8x6(self._a)

    def cross_matrix(self) -> np.ndarray:
        return dq_cross_matrix(self._a)

    def translation_in_parent(self) -> np.ndarray:
        return dq_translation_in_parent(self._a)

    def translation_in_body(self) -> np.ndarray:
        return dq_translation_in_body(self._a)

    def unit_residual(self) -> tuple[float, float]:
        return dq_unit_residual(self._a)

    def is_unit(self, tol: float = 1e-9) -> bool:
        return all(abs(r) <= tol for r in dq_unit_residual(self._a))

    def normalized(self) -> DualQuaternion:
        return DualQuaternion(dq_normalize(self._a))

    def log(self) -> np.ndarray:
        return dq_log(self._a)

    def sclerp(self, other: DualQuaternion, t: float) -> DualQuaternion:
        return DualQuaternion(dq_sclerp(self._a, other._a, t))
