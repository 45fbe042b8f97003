"""Mass and inertia identifiability along a reference (Proposition 4, Eqs. 167-168)."""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import dq_translation_in_body, dual_inertia_from_vector, quat_to_rotation
from dqdrake.dynamics import cross6, star6, swap6
from dqdrake.dynamics.environment import MU_EARTH, gravity_acceleration, j2_acceleration


def identification_matrix(
    q_DI: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
    gravity: bool = True,
    j2: bool = True,
    gravity_gradient: bool = True,
) -> np.ndarray:
    """W(t) of Eq. (167) as a 6x7 matrix (the two zero scalar rows dropped).

    W v(dM) = w x (dM * w^s) + dM * (w_dot)^s - dM * a_g - (3 mu r / |r|^5) x (dM * r^s)
    - dM * a_J2, all along the desired frame D; column k is that expression for dM with
    v(dM) = e_k.
    """
    r_D = dq_translation_in_body(q_DI)
    R_DI = quat_to_rotation(q_DI[:4] / np.linalg.norm(q_DI[:4])).T
    a = np.zeros(6)
    if gravity:
        a[:3] += gravity_acceleration(r_D)
    if j2:
        a[:3] += R_DI @ j2_acceleration(R_DI.T @ r_D)
    c = np.concatenate((3.0 * MU_EARTH * r_D / np.linalg.norm(r_D) ** 5, np.zeros(3)))
    r6 = np.concatenate((r_D, np.zeros(3)))
    W = np.empty((6, 7))
    for k in range(7):
        dM = dual_inertia_from_vector(np.eye(7)[k])
        column = (
            cross6(w_DI_D, star6(dM, swap6(w_DI_D))) + star6(dM, swap6(wdot_DI_D)) - star6(dM, a)
        )
        if gravity_gradient:
            column = column - cross6(c, star6(dM, swap6(r6)))
        W[:, k] = column
    return W


def min_singular_value(
    q_DI: np.ndarray, w_DI_D: np.ndarray, wdot_DI_D: np.ndarray, **model: bool
) -> float:
    """The smallest singular value of [W(t_1); ...; W(t_N)] over the samples (Eq. 168).

    It is zero when the reference cannot identify all seven entries of v(M). It grows like
    sqrt(N) with the number of samples of a persistently exciting reference, so compare runs
    logged at the same rate.
    """
    samples = zip(q_DI, w_DI_D, wdot_DI_D, strict=True)
    stacked = np.vstack([identification_matrix(q, w, wd, **model) for q, w, wd in samples])
    return float(np.linalg.svd(stacked, compute_uv=False)[-1])
