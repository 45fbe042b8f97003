"""A verbatim copy of the inertia-free controller's functions as they were before they were
written out as closed forms (``git show 5ddfc47:src/dqdrake/control/inertia_free.py``): the
independent reference the closed forms are checked against. Do not speed this up.

The original module docstring:

The inertia-free adaptive pose-tracking controller of Theorem 3 (seed §5.1, Eqs. 158-162)
and its nonadaptive form (Eq. 166), as plain functions on six-vectors.

Gain matrices act on six-vectors as block diagonals: Kp = (K_r, K_q) on
vec(q*(q^s - 1^s)) = [1/2 r^B_B/D, vec(q_BD)], Kd = (K_v, K_omega) and Kj = (K_f, K_tau) on
swapped six-vectors [linear, angular]. v(M) = [I11, I12, I13, I22, I23, I33, m] (Eq. 160).
"""

from __future__ import annotations

import dataclasses as dc
from typing import NamedTuple

import numpy as np

from dqdrake.algebra import dq_conj, dq_mul, dq_swap, dq_to_six, h, quat_to_rotation, six_to_dq
from dqdrake.control.laws import pose_error_feedback
from dqdrake.dynamics import cross6, desired_velocity_in_body, swap6
from dqdrake.dynamics.environment import (
    MU_EARTH,
    _gravity,
    _gravity_gradient_dual,
    _j2,
    _norm,
)
from dqdrake.dynamics.rigid_body import _VECTOR_BLOCK


def _block(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros((6, 6))
    out[:3, :3], out[3:, 3:] = a, b
    return out


@dc.dataclass(frozen=True)
class InertiaFreeGains:
    """K_r, K_q, K_v, K_omega, K_f, K_tau (3x3, symmetric positive definite) and K_i (7x7)."""

    K_r: np.ndarray
    K_q: np.ndarray
    K_v: np.ndarray
    K_omega: np.ndarray
    K_i: np.ndarray
    K_f: np.ndarray
    K_tau: np.ndarray

    def __post_init__(self) -> None:
        for field in dc.fields(self):
            K = np.asarray(getattr(self, field.name), dtype=float)
            size = 7 if field.name == "K_i" else 3
            if K.shape != (size, size):
                raise ValueError(f"{field.name} must be {size}x{size}, got shape {K.shape}")
            if not np.allclose(K, K.T) or np.linalg.eigvalsh(K)[0] <= 0.0:
                raise ValueError(f"{field.name} must be symmetric positive definite")
            object.__setattr__(self, field.name, K)

    @property
    def Kp(self) -> np.ndarray:
        return _block(self.K_r, self.K_q)

    @property
    def Kd(self) -> np.ndarray:
        return _block(self.K_v, self.K_omega)

    @property
    def Kj(self) -> np.ndarray:
        return _block(self.K_f, self.K_tau)


_ONE_SWAP = np.array([0.0, 0, 0, 0, 1, 0, 0, 0])


def pose_error_feedback_rate(q_BD: np.ndarray, w_BD_B: np.ndarray) -> np.ndarray:
    """vec(d/dt q_BD*(q_BD^s - 1^s)) from Eq. (55): q' = 1/2 q w, (q*)' = -1/2 w q*."""
    w = six_to_dq(w_BD_B)
    q_dot = 0.5 * dq_mul(q_BD, w)
    q_conj_dot = -0.5 * dq_mul(w, dq_conj(q_BD))
    return dq_to_six(
        dq_mul(q_conj_dot, dq_swap(q_BD) - _ONE_SWAP) + dq_mul(dq_conj(q_BD), dq_swap(q_dot))
    )


@dc.dataclass(frozen=True)
class EnvironmentModel:
    """Which gravitational terms the controller models (Eq. 158's first three terms)."""

    gravity: bool = True
    j2: bool = True
    gravity_gradient: bool = True


def _gravity_acceleration(
    model: EnvironmentModel, q_BI: np.ndarray, r_I: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float]:
    """(a_g + a_J2 as the dual vector [a, 0] in body axes, r^B_B/I, |r|) for the modelled
    terms."""
    R_BI = quat_to_rotation(q_BI / np.linalg.norm(q_BI)).T
    r_B = R_BI @ r_I
    norm = _norm(r_I)
    a = np.zeros(6)
    if model.gravity:
        a[:3] += _gravity(r_B, norm)
    if model.j2:
        a[:3] += R_BI @ _j2(r_I, norm)
    return a, r_B, norm


class TrackingTerms(NamedTuple):
    """The state- and reference-dependent terms that Eqs. (158) and (160) share."""

    w_BI_B: np.ndarray
    w_DI_B: np.ndarray  # w^B_D/I
    w_BD_B: np.ndarray
    s: np.ndarray  # Eq. (159)
    wdot_DI_B: np.ndarray  # q_BD* w_dot^D_D/I q_BD
    rate: np.ndarray  # vec(d/dt q*(q^s - 1^s)), Eq. (55)
    pose_feedback: np.ndarray  # vec(q*(q^s - 1^s))
    a_B: np.ndarray  # modelled gravity + J2 acceleration [a, 0], body axes
    r_B: np.ndarray  # r^B_B/I
    r: float  # |r^B_B/I|


def tracking_terms(
    gains: InertiaFreeGains,
    model: EnvironmentModel,
    q_BD: np.ndarray,
    w_BI_B: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
    q_BI: np.ndarray,
    r_I: np.ndarray,
) -> TrackingTerms:
    """The terms of Eqs. (158)-(160) at one instant. ``q_BI`` is the 4-element attitude and
    ``r_I`` the position of B in ECI (for the gravitational terms)."""
    w_DI_B = desired_velocity_in_body(q_BD, w_DI_D)
    w_BD_B = w_BI_B - w_DI_B
    feedback = pose_error_feedback(q_BD)
    a_B, r_B, r = _gravity_acceleration(model, q_BI, r_I)
    return TrackingTerms(
        w_BI_B=w_BI_B,
        w_DI_B=w_DI_B,
        w_BD_B=w_BD_B,
        s=w_BD_B + swap6(gains.Kp @ feedback),
        wdot_DI_B=desired_velocity_in_body(q_BD, wdot_DI_D),
        rate=pose_error_feedback_rate(q_BD, w_BD_B),
        pose_feedback=feedback,
        a_B=a_B,
        r_B=r_B,
        r=r,
    )


def dual_force_from_terms(
    M_hat: np.ndarray,
    f_d_hat: np.ndarray,
    gains: InertiaFreeGains,
    model: EnvironmentModel,
    t: TrackingTerms,
) -> np.ndarray:
    """f^B_c of Eq. (158) from precomputed :class:`TrackingTerms`."""
    M6 = M_hat[_VECTOR_BLOCK]  # star6(M_hat, .) as one 6x6 product
    gravity_force = M6 @ t.a_B
    if model.gravity_gradient:
        gravity_force = gravity_force + _gravity_gradient_dual(M_hat, t.r_B, t.r)
    feedforward = M6 @ (swap6(t.wdot_DI_B) + swap6(cross6(t.w_DI_B, t.w_BD_B)) - gains.Kp @ t.rate)
    return (
        -gravity_force
        - f_d_hat
        - t.pose_feedback
        - gains.Kd @ swap6(t.s)
        + cross6(t.w_BI_B, M6 @ swap6(t.w_BI_B))
        + feedforward
    )


def adaptation_rates_from_terms(
    gains: InertiaFreeGains, model: EnvironmentModel, t: TrackingTerms
) -> tuple[np.ndarray, np.ndarray]:
    """(d v(M_hat)/dt, d f_d_hat/dt) of Eqs. (160) and (161) from :class:`TrackingTerms`.

    The gravity-gradient term is h((s x 3 mu r / |r|^5)^s, (r)^s), re-derived from Eq. (158)
    with Lemmas 37, 39 and 55 (the extracted text of Eq. 160 lost the factor and the power).
    """
    s_dq, w_dq = six_to_dq(t.s), six_to_dq(t.w_BI_B)
    driving = -swap6(t.wdot_DI_B) - swap6(cross6(t.w_DI_B, t.w_BD_B)) + gains.Kp @ t.rate + t.a_B
    rate = -h(dq_swap(six_to_dq(cross6(t.s, t.w_BI_B))), dq_swap(w_dq)) + h(
        dq_swap(s_dq), six_to_dq(driving)
    )
    if model.gravity_gradient:
        c = np.concatenate((3.0 * MU_EARTH * t.r_B / t.r**5, np.zeros(3)))
        r_dual = np.concatenate((t.r_B, np.zeros(3)))
        rate = rate + h(dq_swap(six_to_dq(cross6(t.s, c))), dq_swap(six_to_dq(r_dual)))
    return gains.K_i @ rate, gains.Kj @ swap6(t.s)


def inertia_free_dual_force(
    M_hat: np.ndarray,
    f_d_hat: np.ndarray,
    gains: InertiaFreeGains,
    model: EnvironmentModel,
    q_BD: np.ndarray,
    w_BI_B: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
    q_BI: np.ndarray,
    r_I: np.ndarray,
) -> np.ndarray:
    """The control dual force f^B_c of Eq. (158) (Eq. 166 with the true M and f_d).

    Arguments as in :func:`tracking_terms` and :mod:`dqdrake.control.laws`.
    """
    terms = tracking_terms(gains, model, q_BD, w_BI_B, w_DI_D, wdot_DI_D, q_BI, r_I)
    return dual_force_from_terms(M_hat, f_d_hat, gains, model, terms)


def adaptation_rates(
    gains: InertiaFreeGains,
    model: EnvironmentModel,
    q_BD: np.ndarray,
    w_BI_B: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
    q_BI: np.ndarray,
    r_I: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """(d v(M_hat)/dt, d f_d_hat/dt) of Eqs. (160) and (161); see
    :func:`adaptation_rates_from_terms`."""
    terms = tracking_terms(gains, model, q_BD, w_BI_B, w_DI_D, wdot_DI_D, q_BI, r_I)
    return adaptation_rates_from_terms(gains, model, terms)
