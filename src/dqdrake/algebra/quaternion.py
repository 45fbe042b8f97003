"""Quaternion algebra of seed §2.1 (Hamilton, scalar first).

Array-level functions (``quat_*``) act on length-4 numpy arrays ``[q0, q1, q2, q3]`` and are the
ones hot loops call; :class:`Quaternion` is the immutable value type built on them. Those a
Drake system calls (products, conjugate, dot and cross products, norm, parts, matrices,
rotation matrix) also take object arrays of Drake's scalars (AutoDiffXd): see
:mod:`~dqdrake.algebra.any_scalar`.

Convention (the guide's conventions page): ``q_BI`` rotates I onto B; vectors transform as
v^B = q_BI* v^I q_BI (Eq. 20), so ``quat_to_rotation(q_BI)`` is R_IB (B coordinates to I
coordinates).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from dqdrake.algebra.any_scalar import as_array, scalar, sqrt, zeros
from dqdrake.algebra.array_value import ArrayValue
from dqdrake.compiled import inlinable

if TYPE_CHECKING:
    from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
    from pydrake.math import RotationMatrix

ArrayLike = Sequence[float] | np.ndarray

_SMALL_ANGLE = 1e-8


def skew(v: ArrayLike) -> np.ndarray:
    """The 3x3 cross-product matrix [v]^x of Eq. (12)."""
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def cross3(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """The 3-vector cross product a x b (numpy's np.cross costs ~10x more for one pair)."""
    a0, a1, a2 = as_array(a).tolist()
    b0, b1, b2 = as_array(b).tolist()
    return np.array((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0))


@inlinable
def hamilton_product(a0, a1, a2, a3, b0, b1, b2, b3) -> tuple[float, float, float, float]:
    """Eq. (5) on Python floats (the hot loops unpack arrays with ``tolist``: ~3x faster)."""
    return (
        a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
        a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
        a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
        a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
    )


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Product ab, Eq. (5)."""
    return np.array(hamilton_product(*np.asarray(a).tolist(), *np.asarray(b).tolist()))


def quat_conj(a: np.ndarray) -> np.ndarray:
    """Conjugate a*, Eq. (6)."""
    a0, a1, a2, a3 = np.asarray(a).tolist()
    return np.array((a0, -a1, -a2, -a3))


def quat_dot(a: np.ndarray, b: np.ndarray) -> float:
    """Scalar value of the dot product a . b, Eq. (7) (a scalar quaternion (a0 b0 + a.b, 0))."""
    return scalar(a @ b)


def quat_cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product a x b = (0, b0 a + a0 b + a x b), Eq. (8)."""
    a0, a1, a2, a3 = np.asarray(a).tolist()
    b0, b1, b2, b3 = np.asarray(b).tolist()
    return np.array(
        [
            0.0,
            b0 * a1 + a0 * b1 + a2 * b3 - a3 * b2,
            b0 * a2 + a0 * b2 + a3 * b1 - a1 * b3,
            b0 * a3 + a0 * b3 + a1 * b2 - a2 * b1,
        ]
    )


def quat_norm(a: np.ndarray) -> float:
    """Norm ||a||, Eq. (9)."""
    return scalar(sqrt(a @ a))


def quat_sc(a: np.ndarray) -> np.ndarray:
    """Scalar part sc(a) = (a0, 0), Eq. (10)."""
    return np.array([a[0], 0.0, 0.0, 0.0])


def quat_vec(a: np.ndarray) -> np.ndarray:
    """Vector part vec(a) = (0, a_bar), Eq. (11)."""
    return np.array([0.0, a[1], a[2], a[3]])


def quat_left_matrix(a: np.ndarray) -> np.ndarray:
    """[a]^L with [ab] = [a]^L [b], Eq. (13)."""
    a0, a1, a2, a3 = a
    return np.array(
        [
            [a0, -a1, -a2, -a3],
            [a1, a0, -a3, a2],
            [a2, a3, a0, -a1],
            [a3, -a2, a1, a0],
        ]
    )


def quat_left_matrix_4x3(a: np.ndarray) -> np.ndarray:
    """[a]^L_{4x3}, the last three columns of [a]^L (Eq. 13): [a v] = [a]^L_{4x3} v_bar."""
    return quat_left_matrix(a)[:, 1:]


def quat_cross_matrix(a: np.ndarray) -> np.ndarray:
    """[a]^x of Eq. (12) for a vector quaternion: [a x b] = [a]^x [b] for a, b in H^v."""
    out = zeros((4, 4), a)
    out[1:, 1:] = skew(a[1:])
    return out


def quat_to_rotation(q: np.ndarray) -> np.ndarray:
    """Rotation matrix R_IB of the unit quaternion q_BI: v^I = R_IB v^B (Eq. 20)."""
    q0, q1, q2, q3 = np.asarray(q).tolist()  # Python scalars: the same products, faster
    return np.array(rotation_rows(q0, q1, q2, q3))


@inlinable
def rotation_rows(q0, q1, q2, q3):
    """The rows of quat_to_rotation's R_IB (Eq. 20) on Python scalars."""
    return (
        (1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)),
        (2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)),
        (2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)),
    )


def rotation_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion q_BI (with q0 >= 0) of the rotation matrix R_IB (Shepperd's method)."""
    q = np.array(shepperd(*np.asarray(R, dtype=float).ravel().tolist()))
    if q[0] < 0.0:
        q = -q
    return q / math.sqrt(q.dot(q))  # np.linalg.norm(q)'s dot and square root, without its checks


@inlinable
def shepperd(r00, r01, r02, r10, r11, r12, r20, r21, r22) -> tuple[float, float, float, float]:
    """The quaternion of rotation_to_quat before its sign and norm are fixed, from the rows
    of R_IB (Python floats)."""
    trace = r00 + r11 + r22
    k, largest = 0, trace  # the first largest of (trace, r00, r11, r22), as np.argmax
    if r00 > largest:
        k, largest = 1, r00
    if r11 > largest:
        k, largest = 2, r11
    if r22 > largest:
        k = 3
    if k == 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        return 0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s
    if k == 1:
        s = 2.0 * math.sqrt(1.0 + r00 - r11 - r22)
        return (r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s
    if k == 2:
        s = 2.0 * math.sqrt(1.0 - r00 + r11 - r22)
        return (r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s
    s = 2.0 * math.sqrt(1.0 - r00 - r11 + r22)
    return (r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s


@inlinable
def euler321_to_quat(psi: float, theta: float, phi: float) -> np.ndarray:
    """q_BI of the 3-2-1 sequence: yaw psi about K, pitch theta about J', roll phi about I''."""
    cz, sz = math.cos(psi / 2), math.sin(psi / 2)
    cy, sy = math.cos(theta / 2), math.sin(theta / 2)
    cx, sx = math.cos(phi / 2), math.sin(phi / 2)
    return np.array(
        [
            cz * cy * cx + sz * sy * sx,
            cz * cy * sx - sz * sy * cx,
            cz * sy * cx + sz * cy * sx,
            sz * cy * cx - cz * sy * sx,
        ]
    )


def quat_to_euler321(q: np.ndarray) -> np.ndarray:
    """[psi, theta, phi] (yaw, pitch, roll) of q_BI, pitch in [-pi/2, pi/2]."""
    q0, q1, q2, q3 = q
    psi = math.atan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 * q2 + q3 * q3))
    theta = math.asin(max(-1.0, min(1.0, 2 * (q0 * q2 - q3 * q1))))
    phi = math.atan2(2 * (q0 * q1 + q2 * q3), 1 - 2 * (q1 * q1 + q2 * q2))
    return np.array([psi, theta, phi])


def quat_exp(v: ArrayLike) -> np.ndarray:
    """exp of the vector quaternion (0, v): (cos|v|, sin|v| v/|v|); exp(phi/2 n) rotates by phi."""
    v = np.asarray(v, dtype=float)
    angle = float(np.linalg.norm(v))
    if angle < _SMALL_ANGLE:
        return np.concatenate(([1.0 - 0.5 * angle * angle], v))
    return np.concatenate(([math.cos(angle)], math.sin(angle) / angle * v))


def quat_log(q: np.ndarray) -> np.ndarray:
    """Vector part of log q for a unit quaternion: phi/2 n, with phi in [0, 2 pi]."""
    s = float(np.linalg.norm(q[1:]))
    if s == 0.0:
        return np.zeros(3) if q[0] > 0.0 else np.array([math.pi, 0.0, 0.0])
    return math.atan2(s, q[0]) / s * q[1:]


class Quaternion(ArrayValue):
    """An immutable quaternion q = (q0, q_bar), stored as ``[q0, q1, q2, q3]``."""

    __slots__ = ()
    SIZE = 4
    LAYOUT = "[q0, q1, q2, q3]"
    PRODUCT = staticmethod(quat_mul)

    @classmethod
    def identity(cls) -> Quaternion:
        return cls([1.0, 0.0, 0.0, 0.0])

    @classmethod
    def from_vector(cls, v: ArrayLike) -> Quaternion:
        """The vector quaternion (0, v)."""
        return cls(np.concatenate(([0.0], np.asarray(v, dtype=float))))

    @classmethod
    def from_axis_angle(cls, axis: ArrayLike, angle: float) -> Quaternion:
        """(cos(phi/2), sin(phi/2) n), §2.1.1."""
        n = np.asarray(axis, dtype=float)
        length = float(np.linalg.norm(n)) if n.shape == (3,) else 0.0
        if not length > 0.0:
            raise ValueError(f"axis must be a non-zero 3-vector, got {np.asarray(axis).tolist()}")
        n = n / length
        return cls(np.concatenate(([math.cos(angle / 2)], math.sin(angle / 2) * n)))

    @classmethod
    def from_rotation_matrix(cls, R_IB: np.ndarray) -> Quaternion:
        return cls(rotation_to_quat(R_IB))

    @classmethod
    def from_euler321(cls, psi: float, theta: float, phi: float) -> Quaternion:
        return cls(euler321_to_quat(psi, theta, phi))

    @classmethod
    def exp(cls, v: ArrayLike) -> Quaternion:
        return cls(quat_exp(v))

    @classmethod
    def from_drake(cls, q: DrakeQuaternion | RotationMatrix) -> Quaternion:
        """From a pydrake ``Quaternion`` or ``RotationMatrix`` (R_IB gives q_BI)."""
        from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion

        if isinstance(q, DrakeQuaternion):
            return cls(q.wxyz())
        return cls(rotation_to_quat(q.matrix()))

    def to_drake(self) -> DrakeQuaternion:
        """pydrake ``Quaternion`` with the same [w, x, y, z]."""
        from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion

        return DrakeQuaternion(wxyz=self._a)

    def to_drake_rotation_matrix(self) -> RotationMatrix:
        """pydrake ``RotationMatrix`` R_IB of q_BI."""
        from pydrake.math import RotationMatrix

        return RotationMatrix(self.to_drake())

    @property
    def scalar(self) -> float:
        return float(self._a[0])

    @property
    def vector(self) -> np.ndarray:
        return self._a[1:].copy()

    def conj(self) -> Quaternion:
        return Quaternion(quat_conj(self._a))

    def dot(self, other: Quaternion) -> Quaternion:
        """a . b as the scalar quaternion of Eq. (7)."""
        return Quaternion([quat_dot(self._a, other._a), 0.0, 0.0, 0.0])

    def cross(self, other: Quaternion) -> Quaternion:
        return Quaternion(quat_cross(self._a, other._a))

    def norm(self) -> float:
        return quat_norm(self._a)

    def sc(self) -> Quaternion:
        return Quaternion(quat_sc(self._a))

    def vec(self) -> Quaternion:
        return Quaternion(quat_vec(self._a))

    def left_matrix(self) -> np.ndarray:
        return quat_left_matrix(self._a)

    def cross_matrix(self) -> np.ndarray:
        return quat_cross_matrix(self._a)

    def rotation_matrix(self) -> np.ndarray:
        """R_IB as a numpy array (see :func:`quat_to_rotation`)."""
        return quat_to_rotation(self._a)

    def to_euler321(self) -> np.ndarray:
        return quat_to_euler321(self._a)

    def log(self) -> np.ndarray:
        return quat_log(self._a)

    def normalized(self) -> Quaternion:
        return Quaternion(self._a / quat_norm(self._a))
