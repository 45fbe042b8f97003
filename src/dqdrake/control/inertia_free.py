"""The inertia-free adaptive pose-tracking controller of Theorem 3 (seed §5.1, Eqs. 158-162)
and its nonadaptive form (Eq. 166), as plain functions on six-vectors.

Gain matrices act on six-vectors as block diagonals: Kp = (K_r, K_q) on
vec(q*(q^s - 1^s)) = [1/2 r^B_B/D, vec(q_BD)], Kd = (K_v, K_omega) and Kj = (K_f, K_tau) on
swapped six-vectors [linear, angular]. v(M) = [I11, I12, I13, I22, I23, I33, m] (Eq. 160).

The law runs once per on-board cycle, so its products are written out on Python floats: the
dual-quaternion products for the unit error q_BD and for dual vectors, and M_hat of Eq. (63)
as its mass and inertia blocks (M * a^s = [M_m a_d, M_I a_r] for a dual vector a).
"""

from __future__ import annotations

import dataclasses as dc
import math
from typing import NamedTuple

import numpy as np

from dqdrake.compiled import inlinable, kernel
from dqdrake.dynamics.environment import J2_EARTH, MU_EARTH, R_EARTH


def _block(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros((6, 6))
    out[:3, :3], out[3:, 3:] = a, b
    return out


def _entries(K: np.ndarray) -> tuple[float, ...]:
    """The diagonal of a diagonal 3x3 K, else its 9 entries row by row (for :func:`_gain`)."""
    k = tuple(K.ravel().tolist())
    return k[::4] if not any(k[1:4] + k[5:8]) else k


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
        for name in ("K_r", "K_q", "K_v", "K_omega", "K_f", "K_tau"):
            object.__setattr__(self, f"_{name}", _entries(getattr(self, name)))
        diagonal = not np.any(self.K_i - np.diag(np.diag(self.K_i)))
        object.__setattr__(self, "_K_i", tuple(np.diag(self.K_i).tolist()) if diagonal else None)

    @property
    def Kp(self) -> np.ndarray:
        return _block(self.K_r, self.K_q)

    @property
    def Kd(self) -> np.ndarray:
        return _block(self.K_v, self.K_omega)

    @property
    def Kj(self) -> np.ndarray:
        return _block(self.K_f, self.K_tau)


@inlinable
def _gain(k: tuple[float, ...], x0: float, x1: float, x2: float) -> tuple[float, float, float]:
    """K x for the :func:`_entries` k of a 3x3 gain K."""
    if len(k) == 3:
        return k[0] * x0, k[1] * x1, k[2] * x2
    k0, k1, k2, k3, k4, k5, k6, k7, k8 = k
    return k0 * x0 + k1 * x1 + k2 * x2, k3 * x0 + k4 * x1 + k5 * x2, k6 * x0 + k7 * x1 + k8 * x2


@inlinable
def _mv(K, x0: float, x1: float, x2: float) -> tuple[float, float, float]:
    """K x for a 3x3 K given row by row (9 floats)."""
    k0, k1, k2, k3, k4, k5, k6, k7, k8 = K
    return k0 * x0 + k1 * x1 + k2 * x2, k3 * x0 + k4 * x1 + k5 * x2, k6 * x0 + k7 * x1 + k8 * x2


@inlinable
def _cross(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@inlinable
def _vec_conj_mul(q0, q1, q2, q3, d0, d1, d2, d3) -> tuple[float, float, float]:
    """vec(q_r* q_d) (Eqs. 5, 6), 1/2 r^B of Eq. (45) for a unit q."""
    return (
        q0 * d1 - d0 * q1 - (q2 * d3 - q3 * d2),
        q0 * d2 - d0 * q2 - (q3 * d1 - q1 * d3),
        q0 * d3 - d0 * q3 - (q1 * d2 - q2 * d1),
    )


@inlinable
def _error_rate(q0, q1, q2, q3, a1, a2, a3, wr0, wr1, wr2, wd0, wd1, wd2):
    """vec(d/dt q*(q^s - 1^s)) from Eq. (55) (q' = 1/2 q w, (q*)' = -1/2 w q*) for the dual
    vector w = w_r + eps w_d: [vec(a) x w_r + 1/2 |q_r|^2 w_d, 1/2 vec(q_r w_r)],
    a = q_r* q_d (the other terms of the products are scalars)."""
    half_n = 0.5 * (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    return (
        (a2 * wr2 - a3 * wr1) + half_n * wd0,
        (a3 * wr0 - a1 * wr2) + half_n * wd1,
        (a1 * wr1 - a2 * wr0) + half_n * wd2,
        0.5 * (q0 * wr0 + (q2 * wr2 - q3 * wr1)),
        0.5 * (q0 * wr1 + (q3 * wr0 - q1 * wr2)),
        0.5 * (q0 * wr2 + (q1 * wr1 - q2 * wr0)),
    )


def pose_error_feedback_rate(q_BD: np.ndarray, w_BD_B: np.ndarray) -> np.ndarray:
    """vec(d/dt q_BD*(q_BD^s - 1^s)) from Eq. (55): q' = 1/2 q w, (q*)' = -1/2 w q*."""
    q0, q1, q2, q3, d0, d1, d2, d3 = np.asarray(q_BD, dtype=float).tolist()
    a1, a2, a3 = _vec_conj_mul(q0, q1, q2, q3, d0, d1, d2, d3)
    w = np.asarray(w_BD_B, dtype=float).tolist()
    return np.array(_error_rate(q0, q1, q2, q3, a1, a2, a3, *w))


@dc.dataclass(frozen=True)
class EnvironmentModel:
    """Which gravitational terms the controller models (Eq. 158's first three terms)."""

    gravity: bool = True
    j2: bool = True
    gravity_gradient: bool = True


def _gravity_acceleration(model: EnvironmentModel, q_BI, r_I) -> tuple[tuple, tuple, float]:
    """(a_g + a_J2 (Eqs. 73, 75) as the dual vector [a, 0] in body axes, r^B_B/I, |r|) for the
    modelled terms; q_BI (4 floats) is normalised first, r_I is 3 floats."""
    b0, b1, b2, b3 = q_BI
    n = math.sqrt(b0 * b0 + b1 * b1 + b2 * b2 + b3 * b3)
    b0, b1, b2, b3 = b0 / n, b1 / n, b2 / n, b3 / n
    R_BI = (  # R_IB^T of Eq. (20), row by row
        1 - 2 * (b2 * b2 + b3 * b3),
        2 * (b1 * b2 + b0 * b3),
        2 * (b1 * b3 - b0 * b2),
        2 * (b1 * b2 - b0 * b3),
        1 - 2 * (b1 * b1 + b3 * b3),
        2 * (b2 * b3 + b0 * b1),
        2 * (b1 * b3 + b0 * b2),
        2 * (b2 * b3 - b0 * b1),
        1 - 2 * (b1 * b1 + b2 * b2),
    )
    x, y, z = r_I
    norm = math.sqrt(x * x + y * y + z * z)
    r_B = _mv(R_BI, x, y, z)
    a0 = a1 = a2 = 0.0
    if model.gravity:
        k = -MU_EARTH / norm**3  # Eq. (73)
        a0, a1, a2 = k * r_B[0], k * r_B[1], k * r_B[2]
    if model.j2:
        ux, uy, uz = x / norm, y / norm, z / norm  # Eq. (75)
        zz = 5.0 * uz * uz
        factor = -1.5 * MU_EARTH * J2_EARTH * R_EARTH**2 / norm**4
        j = (factor * (1.0 - zz) * ux, factor * (1.0 - zz) * uy, factor * (3.0 - zz) * uz)
        j0, j1, j2 = _mv(R_BI, *j)
        a0, a1, a2 = a0 + j0, a1 + j1, a2 + j2
    return (a0, a1, a2, 0.0, 0.0, 0.0), r_B, norm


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


class TrackingFloats(NamedTuple):
    """:class:`TrackingTerms` as tuples of floats (what one control cycle carries from the
    terms to the force and to the adaptation), with the dual vector both apply M_hat to.
    From :func:`tracking_floats`, ``a_B`` is None when neither gravity nor J2 is modelled and
    ``r_B``, ``r`` are None when no gravitational term is."""

    w_BI_B: tuple
    w_DI_B: tuple
    w_BD_B: tuple
    s: tuple
    wdot_DI_B: tuple
    rate: tuple
    pose_feedback: tuple
    a_B: tuple | None
    r_B: tuple | None
    r: float | None
    # (q_BD* w_dot^D_D/I q_BD)^s + (w^B_D/I x w^B_B/D)^s - Kp vec(d/dt q*(q^s - 1^s)): what
    # M_hat multiplies in Eq. (158); Eq. (160)'s driving term is a_B minus it.
    feedforward: tuple


@inlinable
def _feedforward(K_r, K_q, w_DI, w_BD, wdot_DI, rate) -> tuple:
    """:attr:`TrackingFloats.feedforward` (the cross product by Eq. 32 via Eq. 39), for the
    :func:`_entries` of K_r and K_q."""
    f0, f1, f2, f3, f4, f5 = w_DI
    g0, g1, g2, g3, g4, g5 = w_BD
    k0, k1, k2 = _gain(K_r, rate[0], rate[1], rate[2])
    k3, k4, k5 = _gain(K_q, rate[3], rate[4], rate[5])
    return (
        wdot_DI[3] + ((f4 * g2 - f5 * g1) + (f1 * g5 - f2 * g4)) - k0,
        wdot_DI[4] + ((f5 * g0 - f3 * g2) + (f2 * g3 - f0 * g5)) - k1,
        wdot_DI[5] + ((f3 * g1 - f4 * g0) + (f0 * g4 - f1 * g3)) - k2,
        wdot_DI[0] + (f1 * g2 - f2 * g1) - k3,
        wdot_DI[1] + (f2 * g0 - f0 * g2) - k4,
        wdot_DI[2] + (f0 * g1 - f1 * g0) - k5,
    )


def _floats(gains, model, q_BD, w_BI, w_DI_D, wdot_DI_D, q_BI, r_I, every_term: bool):
    """The terms of Eqs. (158)-(160) on floats: ``q_BD`` 8, ``w_BI``, ``w_DI_D``, ``wdot_DI_D``
    6, ``q_BI`` 4 and ``r_I`` 3 floats; with ``every_term`` False, no gravitational term that
    ``model`` leaves out."""
    w_DI, w_BD, s, wdot_DI, rate, pose_feedback, feedforward = _moved_terms(
        gains._K_q, gains._K_r, q_BD, w_BI, w_DI_D, wdot_DI_D
    )
    a_B = r_B = r = None
    if every_term or model.gravity or model.j2 or model.gravity_gradient:
        a_B, r_B, r = _gravity_acceleration(model, q_BI, r_I)
        if not (every_term or model.gravity or model.j2):
            a_B = None
    return TrackingFloats(
        w_BI, w_DI, w_BD, s, wdot_DI, rate, pose_feedback, a_B, r_B, r, feedforward
    )


@inlinable
def _moved_terms(K_q, K_r, q_BD, w_BI, w_DI_D, wdot_DI_D):
    """The terms of :func:`_floats` that no gravitational term enters: (w_DI, w_BD, s,
    wdot_DI, rate, pose_feedback, feedforward) as in :class:`TrackingFloats`."""
    q0, q1, q2, q3, d0, d1, d2, d3 = q_BD
    # q_BD* v^D q_BD by Lemma 59: v_r' = C v_r, v_d' = C v_d + v_r' x r^B_B/D, C = R_BD^T.
    s00, s11, s22, s33 = q0 * q0, q1 * q1, q2 * q2, q3 * q3
    c00, c11, c22 = s00 + s11 - s22 - s33, s00 - s11 + s22 - s33, s00 - s11 - s22 + s33
    c01, c10 = 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q2 - q0 * q3)
    c02, c20 = 2 * (q1 * q3 - q0 * q2), 2 * (q1 * q3 + q0 * q2)
    c12, c21 = 2 * (q2 * q3 + q0 * q1), 2 * (q2 * q3 - q0 * q1)
    a1, a2, a3 = _vec_conj_mul(q0, q1, q2, q3, d0, d1, d2, d3)
    t0, t1, t2 = 2 * a1, 2 * a2, 2 * a3  # r^B_B/D, Eq. (45)
    moved = []
    for x0, x1, x2, y0, y1, y2 in (w_DI_D, wdot_DI_D):
        u0 = c00 * x0 + c01 * x1 + c02 * x2
        u1 = c10 * x0 + c11 * x1 + c12 * x2
        u2 = c20 * x0 + c21 * x1 + c22 * x2
        moved.append((u0, u1, u2,
                      c00 * y0 + c01 * y1 + c02 * y2 + (u1 * t2 - u2 * t1),
                      c10 * y0 + c11 * y1 + c12 * y2 + (u2 * t0 - u0 * t2),
                      c20 * y0 + c21 * y1 + c22 * y2 + (u0 * t1 - u1 * t0)))  # fmt: skip
    w_DI, wdot_DI = moved  # w^B_D/I (§2.2.2, after Eq. 55) and q_BD* w_dot^D_D/I q_BD
    w0, w1, w2, w3, w4, w5 = w_BI
    e0, e1, e2, e3, e4, e5 = w_DI
    w_BD = (w0 - e0, w1 - e1, w2 - e2, w3 - e3, w4 - e4, w5 - e5)  # Eq. (55)
    # vec(q*(q^s - 1^s)) = [vec(q_r* q_d), vec(q_r* (q_r - 1) + q_d* q_d)] = [a, vec(q_r)]
    # (Eqs. 79, 82): q_r* q_r and q_d* q_d are scalars.
    p0, p1, p2 = _gain(K_q, q1, q2, q3)
    p3, p4, p5 = _gain(K_r, a1, a2, a3)
    rate = _error_rate(q0, q1, q2, q3, a1, a2, a3, *w_BD)
    # Eq. (159): s = w_BD + (Kp vec(q*(q^s - 1^s)))^s
    s = (w_BD[0] + p0, w_BD[1] + p1, w_BD[2] + p2, w_BD[3] + p3, w_BD[4] + p4, w_BD[5] + p5)
    return (w_DI, w_BD, s, wdot_DI, rate, (a1, a2, a3, q1, q2, q3),
            _feedforward(K_r, K_q, w_DI, w_BD, wdot_DI, rate))  # fmt: skip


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
    w_BI_B = np.asarray(w_BI_B, dtype=float)
    t = _floats(
        gains,
        model,
        np.asarray(q_BD, dtype=float).tolist(),
        w_BI_B.tolist(),
        np.asarray(w_DI_D, dtype=float).tolist(),
        np.asarray(wdot_DI_D, dtype=float).tolist(),
        np.asarray(q_BI, dtype=float).tolist(),
        np.asarray(r_I, dtype=float).tolist(),
        every_term=True,
    )
    return TrackingTerms(w_BI_B, *(np.array(x) for x in t[1:9]), t.r)


def _floats_of(gains: InertiaFreeGains, t: TrackingTerms) -> TrackingFloats:
    v = [x.tolist() for x in t[:9]]
    return TrackingFloats(*v, t.r, _feedforward(gains._K_r, gains._K_q, v[1], v[2], v[4], v[5]))


@inlinable
def _conj_mul(a0, a1, a2, a3, b0, b1, b2, b3) -> tuple[float, float, float, float]:
    """a* b (Eqs. 5, 6)."""
    return (
        a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3,
        a0 * b1 - a1 * b0 - a2 * b3 + a3 * b2,
        a0 * b2 + a1 * b3 - a2 * b0 - a3 * b1,
        a0 * b3 - a1 * b2 + a2 * b1 - a3 * b0,
    )


@inlinable
def _error_pose(b0, b1, b2, b3, c0, c1, c2, c3, p0, p1, p2, p3, e0, e1, e2, e3):
    """q_BD = q_DI* q_BI (Eq. 54) for q_BI = (b, c) and q_DI = (p, e) (real, dual parts)."""
    g0, g1, g2, g3 = _conj_mul(p0, p1, p2, p3, c0, c1, c2, c3)
    h0, h1, h2, h3 = _conj_mul(e0, e1, e2, e3, b0, b1, b2, b3)
    a0, a1, a2, a3 = _conj_mul(p0, p1, p2, p3, b0, b1, b2, b3)
    return a0, a1, a2, a3, g0 + h0, g1 + h1, g2 + h2, g3 + h3


def tracking_floats(
    gains: InertiaFreeGains,
    model: EnvironmentModel,
    q_BI: np.ndarray,
    q_DI: np.ndarray,
    w_BI_B: np.ndarray,
    w_DI_D: np.ndarray,
    wdot_DI_D: np.ndarray,
) -> TrackingFloats:
    """The terms of :func:`tracking_terms` as :class:`TrackingFloats`, from the pose q_BI (8,
    I = ECI) and the reference pose q_DI (8): q_BD = q_DI* q_BI (Eq. 54), the attitude q_BI[:4]
    and r_I = 2 vec(q_d q_r*) (Eq. 45)."""
    b0, b1, b2, b3, c0, c1, c2, c3 = np.asarray(q_BI, dtype=float).tolist()
    p0, p1, p2, p3, e0, e1, e2, e3 = np.asarray(q_DI, dtype=float).tolist()
    r_I = (
        2 * (c1 * b0 - c0 * b1 - (c2 * b3 - c3 * b2)),
        2 * (c2 * b0 - c0 * b2 - (c3 * b1 - c1 * b3)),
        2 * (c3 * b0 - c0 * b3 - (c1 * b2 - c2 * b1)),
    )
    q_BD = _error_pose(b0, b1, b2, b3, c0, c1, c2, c3, p0, p1, p2, p3, e0, e1, e2, e3)
    return _floats(
        gains, model, q_BD, np.asarray(w_BI_B, dtype=float).tolist(),
        np.asarray(w_DI_D, dtype=float).tolist(), np.asarray(wdot_DI_D, dtype=float).tolist(),
        (b0, b1, b2, b3), r_I, every_term=False,
    )  # fmt: skip


def _dual_force(m: float, M_I, f_d_hat, gains, model, t: TrackingFloats) -> np.ndarray:
    """f^B_c of Eq. (158) for M_hat = diag(1, m I3, 1, I^B) (Eq. 63), ``M_I`` = I^B (9 floats
    row by row): M_hat * a^s = [m a_d, I^B a_r] for a dual vector a."""
    f0, f1, f2, f3, f4, f5 = f_d_hat
    if model.gravity or model.j2:
        a = t.a_B
        n3, n4, n5 = _mv(M_I, a[3], a[4], a[5])
        f0, f1, f2 = m * a[0] + f0, m * a[1] + f1, m * a[2] + f2
        f3, f4, f5 = n3 + f3, n4 + f4, n5 + f5
    if model.gravity_gradient:
        # Eq. (77): (3 mu / |r|^5 r) x (M_hat * (r)^s), r = r^B_B/I + eps 0.
        x0, x1, x2 = t.r_B
        e0, e1, e2 = _mv(M_I, x0, x1, x2)
        k = 3.0 * MU_EARTH / t.r**5
        x0, x1, x2 = k * x0, k * x1, k * x2
        f3, f4, f5 = f3 + (x1 * e2 - x2 * e1), f4 + (x2 * e0 - x0 * e2), f5 + (x0 * e1 - x1 * e0)
    f = (f0, f1, f2, f3, f4, f5)
    K_v, K_omega = gains._K_v, gains._K_omega
    return np.array(_force_terms(m, M_I, f, K_v, K_omega, t.w_BI_B, t.feedforward, t.s,
                                 t.pose_feedback))  # fmt: skip


@inlinable
def _force_terms(m, M_I, f, K_v, K_omega, w_BI_B, feedforward, s, pose_feedback):
    """The six entries of :func:`_dual_force` from the disturbance with the gravitational terms
    added, ``f``."""
    w0, w1, w2, v0, v1, v2 = w_BI_B
    y0, y1, y2, y3, y4, y5 = feedforward
    s0, s1, s2, s3, s4, s5 = s
    p0, p1, p2, p3, p4, p5 = pose_feedback
    f0, f1, f2, f3, f4, f5 = f
    k0, k1, k2 = _gain(K_v, s3, s4, s5)  # Kd s^s
    k3, k4, k5 = _gain(K_omega, s0, s1, s2)
    # w^B_B/I x (M_hat * (w^B_B/I)^s) = [omega x m v, v x m v + omega x I^B omega]; v x m v
    # vanishes but for rounding, which at orbital speeds exceeds 1e-12 of the force: it is
    # kept, summed in the order of Eq. (32) via Eq. (39) so that it rounds the same.
    m0, m1, m2 = m * v0, m * v1, m * v2
    h0, h1, h2 = _mv(M_I, w0, w1, w2)
    g3, g4, g5 = _mv(M_I, y3, y4, y5)  # M_hat * feedforward
    return (
        -f0 - p0 - k0 + (w1 * m2 - w2 * m1) + m * y0,
        -f1 - p1 - k1 + (w2 * m0 - w0 * m2) + m * y1,
        -f2 - p2 - k2 + (w0 * m1 - w1 * m0) + m * y2,
        -f3 - p3 - k3 + (v1 * m2 - v2 * m1 + w1 * h2 - w2 * h1) + g3,
        -f4 - p4 - k4 + (v2 * m0 - v0 * m2 + w2 * h0 - w0 * h2) + g4,
        -f5 - p5 - k5 + (v0 * m1 - v1 * m0 + w0 * h1 - w1 * h0) + g5,
    )


_INERTIA_BLOCK = np.array([45, 46, 47, 53, 54, 55, 61, 62, 63])  # M[5:8, 5:8] of M raveled


def dual_force_from_terms(
    M_hat: np.ndarray,
    f_d_hat: np.ndarray,
    gains: InertiaFreeGains,
    model: EnvironmentModel,
    t: TrackingTerms,
) -> np.ndarray:
    """f^B_c of Eq. (158) from precomputed :class:`TrackingTerms`, for M_hat of the form of
    Eq. (63): diag(1, m I3, 1, I^B)."""
    M = np.asarray(M_hat, dtype=float).ravel()
    return _dual_force(
        float(M[9]),
        M[_INERTIA_BLOCK].tolist(),
        np.asarray(f_d_hat, dtype=float).tolist(),
        gains,
        model,
        _floats_of(gains, t),
    )


def dual_force_from_floats(
    v_M_hat: np.ndarray,
    f_d_hat: np.ndarray,
    gains: InertiaFreeGains,
    model: EnvironmentModel,
    t: TrackingFloats,
) -> np.ndarray:
    """:func:`dual_force_from_terms` of M_hat given as v(M_hat) (Eq. 160), from
    :class:`TrackingFloats`."""
    I11, I12, I13, I22, I23, I33, m = np.asarray(v_M_hat, dtype=float).tolist()
    return _dual_force(
        m,
        (I11, I12, I13, I12, I22, I23, I13, I23, I33),
        np.asarray(f_d_hat, dtype=float).tolist(),
        gains,
        model,
        t,
    )


def mass_inertia_rate_from_floats(
    gains: InertiaFreeGains, model: EnvironmentModel, t: TrackingFloats
) -> np.ndarray:
    """d v(M_hat)/dt of Eq. (160) from :class:`TrackingFloats`."""
    s0, s1, s2 = t.s[:3]
    y0, y1, y2, y3, y4, y5 = t.feedforward
    # h(s^s, driving), driving = a_B - feedforward: its dual part meets s_r, its real part s_d.
    b0, b1, b2, b3, b4, b5 = -y3, -y4, -y5, -y0, -y1, -y2
    if t.a_B is not None:
        a = t.a_B
        b0, b1, b2, b3, b4, b5 = a[3] + b0, a[4] + b1, a[5] + b2, a[0] + b3, a[1] + b4, a[2] + b5
    h0, h1, h2, h3, h4, h5, h6 = _adaptation_terms(t.s, t.w_BI_B, (b0, b1, b2, b3, b4, b5))
    if model.gravity_gradient:
        # +h((s x c)^s, (r)^s), c = 3 mu r / |r|^5 + eps 0: (s x c)_r = s_r x c, and (r)^s has
        # no dual part
        r0, r1, r2 = t.r_B
        k = 3.0 * MU_EARTH / t.r**5
        g0, g1, g2 = _cross(s0, s1, s2, k * r0, k * r1, k * r2)
        h0, h1, h2 = h0 + g0 * r0, h1 + (g1 * r0 + g0 * r1), h2 + (g2 * r0 + g0 * r2)
        h3, h4, h5 = h3 + g1 * r1, h4 + (g2 * r1 + g1 * r2), h5 + g2 * r2
    if gains._K_i is None:
        return gains.K_i @ np.array((h0, h1, h2, h3, h4, h5, h6))
    k0, k1, k2, k3, k4, k5, k6 = gains._K_i
    return np.array((k0 * h0, k1 * h1, k2 * h2, k3 * h3, k4 * h4, k5 * h5, k6 * h6))


@inlinable
def _adaptation_terms(s, w_BI_B, b):
    """h(s^s, driving) - h(x^s, (w^B_B/I)^s) of Eq. (160), x = s x w^B_B/I, for the driving
    term b (its dual part first)."""
    s0, s1, s2, s3, s4, s5 = s
    w0, w1, w2, v0, v1, v2 = w_BI_B
    b0, b1, b2, b3, b4, b5 = b
    # -h(x^s, (w^B_B/I)^s), x = s x w^B_B/I (Eq. 32 via Eq. 39)
    e0, e1, e2 = s1 * w2 - s2 * w1, s2 * w0 - s0 * w2, s0 * w1 - s1 * w0
    x0 = (s4 * w2 - s5 * w1) + (s1 * v2 - s2 * v1)
    x1 = (s5 * w0 - s3 * w2) + (s2 * v0 - s0 * v2)
    x2 = (s3 * w1 - s4 * w0) + (s0 * v1 - s1 * v0)
    return (
        s0 * b0 - e0 * w0,
        s1 * b0 + s0 * b1 - (e1 * w0 + e0 * w1),
        s2 * b0 + s0 * b2 - (e2 * w0 + e0 * w2),
        s1 * b1 - e1 * w1,
        s2 * b1 + s1 * b2 - (e2 * w1 + e1 * w2),
        s2 * b2 - e2 * w2,
        s3 * b3 + s4 * b4 + s5 * b5 - (x0 * v0 + x1 * v1 + x2 * v2),
    )


def disturbance_rate_from_floats(gains: InertiaFreeGains, t: TrackingFloats) -> np.ndarray:
    """d f_d_hat/dt = Kj s^s of Eq. (161) from :class:`TrackingFloats`."""
    s0, s1, s2, s3, s4, s5 = t.s
    return np.array((*_gain(gains._K_f, s3, s4, s5), *_gain(gains._K_tau, s0, s1, s2)))


def adaptation_rates_from_terms(
    gains: InertiaFreeGains, model: EnvironmentModel, t: TrackingTerms
) -> tuple[np.ndarray, np.ndarray]:
    """(d v(M_hat)/dt, d f_d_hat/dt) of Eqs. (160) and (161) from :class:`TrackingTerms`.

    h(a, b) of Eq. (160) is written out for a = x^s and b = y^s or y of dual vectors x, y.
    The gravity-gradient term is h((s x 3 mu r / |r|^5)^s, (r)^s), re-derived from Eq. (158)
    with Lemmas 37, 39 and 55 (the extracted text of Eq. 160 lost the factor and the power).
    """
    t = _floats_of(gains, t)
    return mass_inertia_rate_from_floats(gains, model, t), disturbance_rate_from_floats(gains, t)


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


# The platform's cycle compiled (no gravitational term modelled, a diagonal K_i): the terms as
# one vector [w_BI_B, w_DI_B, w_BD_B, s, wdot_DI_B, rate, pose_feedback, feedforward] (6 each),
# and where the force and the rates read theirs.
TERMS_SIZE = 48
_W_BI_B, _S, _POSE_FEEDBACK, _FEEDFORWARD = 0, 18, 36, 42


@kernel
def gravity_free_terms(q_BI, q_DI, w_BI_B, w_DI_D, wdot_DI_D, K_q, K_r):
    """:func:`tracking_floats` of a model without gravitational terms, as the terms vector."""
    b0, b1, b2, b3, c0, c1, c2, c3 = q_BI
    p0, p1, p2, p3, e0, e1, e2, e3 = q_DI
    q_BD = _error_pose(b0, b1, b2, b3, c0, c1, c2, c3, p0, p1, p2, p3, e0, e1, e2, e3)
    w = (w_BI_B[0], w_BI_B[1], w_BI_B[2], w_BI_B[3], w_BI_B[4], w_BI_B[5])
    w_D = (w_DI_D[0], w_DI_D[1], w_DI_D[2], w_DI_D[3], w_DI_D[4], w_DI_D[5])
    wdot_D = (wdot_DI_D[0], wdot_DI_D[1], wdot_DI_D[2], wdot_DI_D[3], wdot_DI_D[4], wdot_DI_D[5])
    w_DI, w_BD, s, wdot_DI, rate, pose_feedback, feedforward = _moved_terms(
        K_q, K_r, q_BD, w, w_D, wdot_D
    )
    out = np.empty(TERMS_SIZE)
    for j, part in enumerate((w, w_DI, w_BD, s, wdot_DI, rate, pose_feedback, feedforward)):
        for i in range(6):
            out[6 * j + i] = part[i]
    return out


@inlinable
def _six(x, start):
    """x[start : start + 6] as a tuple."""
    return x[start], x[start + 1], x[start + 2], x[start + 3], x[start + 4], x[start + 5]


@kernel
def gravity_free_dual_force(terms, v_M_hat, f_d_hat, K_v, K_omega):
    """:func:`dual_force_from_floats` of :func:`gravity_free_terms`."""
    I11, I12, I13, I22, I23, I33, m = v_M_hat
    M_I = (I11, I12, I13, I12, I22, I23, I13, I23, I33)
    w, y = _six(terms, _W_BI_B), _six(terms, _FEEDFORWARD)
    s, p = _six(terms, _S), _six(terms, _POSE_FEEDBACK)
    return np.array(_force_terms(m, M_I, _six(f_d_hat, 0), K_v, K_omega, w, y, s, p))


@kernel
def gravity_free_rates(terms, K_i, K_f, K_tau):
    """(:func:`mass_inertia_rate_from_floats`, :func:`disturbance_rate_from_floats`) of
    :func:`gravity_free_terms`, for the diagonal ``K_i`` (7 floats)."""
    s = _six(terms, _S)
    s0, s1, s2, s3, s4, s5 = s
    y0, y1, y2, y3, y4, y5 = _six(terms, _FEEDFORWARD)
    h = _adaptation_terms(s, _six(terms, _W_BI_B), (-y3, -y4, -y5, -y0, -y1, -y2))
    dv = np.empty(7)
    for i in range(7):
        dv[i] = K_i[i] * h[i]
    f0, f1, f2 = _gain(K_f, s3, s4, s5)
    t0, t1, t2 = _gain(K_tau, s0, s1, s2)
    return dv, np.array((f0, f1, f2, t0, t1, t2))
