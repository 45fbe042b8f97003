"""The dual inertia matrix M^B (Eq. 63), its vectorisation v(M) and the function h of Eq. (160)."""

from __future__ import annotations

import numpy as np

from dqdrake.algebra.quaternion import ArrayLike


def check_mass_properties(mass: float, inertia: ArrayLike, name: str = "inertia") -> np.ndarray:
    """The inertia as a 3x3 array, or ValueError naming ``name`` if it is not physical.

    Physical means: mass > 0, the matrix symmetric, positive definite, and its principal moments
    satisfy the triangle inequality (no rigid body has I1 > I2 + I3).
    """
    if not np.isfinite(mass) or mass <= 0.0:
        raise ValueError(f"mass must be a positive number of kg, got {mass}")
    I = np.asarray(inertia, dtype=float)
    if I.shape != (3, 3):
        raise ValueError(f"{name} must be a 3x3 matrix in kg m^2, got shape {I.shape}")
    if not np.allclose(I, I.T, rtol=0.0, atol=1e-12 * max(1.0, np.abs(I).max())):
        raise ValueError(f"{name} must be symmetric, got {I.tolist()}")
    moments = np.linalg.eigvalsh(I)
    if moments[0] <= 0.0:
        raise ValueError(
            f"{name} must be positive definite, got principal moments {moments.tolist()}"
        )
    if moments[2] > moments[0] + moments[1] + 1e-12 * moments[2]:
        raise ValueError(
            f"{name} is not physical: principal moments {moments.tolist()} violate "
            "the triangle inequality I3 <= I1 + I2"
        )
    return I


def dual_inertia_matrix(mass: float, inertia: ArrayLike) -> np.ndarray:
    """M^B of Eq. (63): diag(1, m I3, 1, I^B), so that H^B = M^B * (w^B)^s (Eq. 64)."""
    I = check_mass_properties(mass, inertia)
    M = np.zeros((8, 8))
    M[0, 0] = 1.0
    M[1:4, 1:4] = mass * np.eye(3)
    M[4, 4] = 1.0
    M[5:8, 5:8] = I
    return M


def vectorize_dual_inertia(M: np.ndarray) -> np.ndarray:
    """v(M) = [I11, I12, I13, I22, I23, I33, m], Eq. (160)."""
    return np.array([M[5, 5], M[5, 6], M[5, 7], M[6, 6], M[6, 7], M[7, 7], M[1, 1]])


def dual_inertia_from_vector(v: ArrayLike) -> np.ndarray:
    """The inverse of :func:`vectorize_dual_inertia` (no physical check: v may be an estimate)."""
    I11, I12, I13, I22, I23, I33, m = v
    M = np.zeros((8, 8))
    M[0, 0] = M[4, 4] = 1.0
    M[1:4, 1:4] = m * np.eye(3)
    M[5:8, 5:8] = [[I11, I12, I13], [I12, I22, I23], [I13, I23, I33]]
    return M


def h(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """h(a, b) of Eq. (160), defined by a o (M * b) = h(a, b)^T v(M) for dual vector a, b."""
    ar, ad = a[1:4], a[5:8]
    br, bd = b[1:4], b[5:8]
    return np.array(
        [
            ad[0] * bd[0],
            ad[1] * bd[0] + ad[0] * bd[1],
            ad[2] * bd[0] + ad[0] * bd[2],
            ad[1] * bd[1],
            ad[2] * bd[1] + ad[1] * bd[2],
            ad[2] * bd[2],
            ar @ br,
        ]
    )
