"""The centre-of-mass offset of a body turning freely about a fixed point under gravity, by
linear least squares on its measured motion (no Drake).

With the wheels held (their momentum h constant in S) the upper stage obeys Euler's equation
about CR,

    I omega' + omega x (I omega + h) = m_s r x g_S,        g_S = R_S<-I [0, 0, g],

which is linear in the offset r = r^S_s/CR once the inertia I (about CR) is known. Rates are
measured, their derivative is not: each window [t_a, t_b] of the free motion is weighted by
phi(t) = sin^2(pi (t - t_a) / (t_b - t_a)), which vanishes at both ends, and integrated by
parts (a modulating function), so that no rate is differenced:

    y = int (-phi' I omega + phi omega x (I omega + h)) dt = A r,
    A = -m_s int phi [g_S]x dt.

The windows' equations are stacked and solved by least squares; their residuals give the
noise variance and so the estimate's covariance (3 sigma is what :class:`OffsetEstimate`
reports). A gravity direction that does not change leaves the offset along it unobservable,
so the windows must see at least two tilts.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from dqdrake.algebra import quat_to_rotation, skew


def modulating_weights(n: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(phi, phi') at the n samples t_a + k dt, k = 0 .. n-1, of a window of (n - 1) dt."""
    if n < 3:
        raise ValueError(f"a window needs at least 3 samples, got {n}")
    T = (n - 1) * dt
    s = np.pi * np.arange(n) / (n - 1)
    return np.sin(s) ** 2, (np.pi / T) * np.sin(2.0 * s)


@dc.dataclass(frozen=True)
class OffsetEstimate:
    """r_hat (3) [m] in S, its covariance (3x3), 3 sigma per axis [m], the residuals' RMS
    [N m s] and the number of windows."""

    r_hat: np.ndarray
    covariance: np.ndarray
    three_sigma: np.ndarray
    rms_residual: float
    windows: int


class OffsetNormalEquations:
    """The stacked windows' normal equations N = sum A^T A, b = sum A^T y, c = sum y^T y,
    accumulated one window at a time in a fixed-size vector (for a system's state)."""

    SIZE = 9 + 3 + 1 + 1

    def __init__(self, packed: np.ndarray | None = None) -> None:
        v = np.zeros(self.SIZE) if packed is None else np.asarray(packed, float)
        self.N, self.b = v[:9].reshape(3, 3).copy(), v[9:12].copy()
        self.c, self.windows = float(v[12]), round(v[13])

    def pack(self) -> np.ndarray:
        return np.concatenate((self.N.reshape(-1), self.b, [self.c, self.windows]))

    def add(self, A: np.ndarray, y: np.ndarray) -> None:
        self.N += A.T @ A
        self.b += A.T @ y
        self.c += float(y @ y)
        self.windows += 1

    def shift(self, delta: np.ndarray) -> None:
        """The same windows' equations for the offset r + delta (the balance masses moved):
        A r = y is A (r + delta) = y + A delta, so b += N delta and
        c += 2 delta . b + delta^T N delta."""
        delta = np.asarray(delta, float)
        self.c += 2.0 * delta @ self.b + delta @ self.N @ delta
        self.b += self.N @ delta

    def solve(self, prior_mean=None, prior_sigma: float | None = None) -> OffsetEstimate:
        """The least-squares offset, the noise variance from the residuals (3 K - 3 degrees
        of freedom). With ``prior_sigma`` [m], the offset is also taken to lie within
        N(prior_mean, prior_sigma^2 I) (zero mean by default): the maximum a posteriori
        estimate, which leaves a direction the windows do not observe (a gravity direction
        that has not changed) at the prior instead of amplifying noise along it."""
        dof = 3 * self.windows - 3
        if dof <= 0:
            raise ValueError(f"{self.windows} windows cannot give an offset and its variance")
        if prior_sigma is None and np.linalg.cond(self.N) > 1e12:
            raise ValueError(
                f"the offset is not observable from {self.windows} windows (the gravity "
                f"direction must change: tilt the stage two ways)"
            )
        r_ls = np.linalg.lstsq(self.N, self.b, rcond=1e-12)[0]
        variance = max(self.c - 2.0 * r_ls @ self.b + r_ls @ self.N @ r_ls, 0.0) / dof
        information = self.N / variance if variance > 0.0 else self.N * 1e30
        mean = np.zeros(3) if prior_mean is None else np.asarray(prior_mean, float)
        if prior_sigma is None:
            covariance = np.linalg.inv(information)
            r_hat = r_ls
        else:
            prior = np.eye(3) / prior_sigma**2
            covariance = np.linalg.inv(information + prior)
            r_hat = covariance @ (information @ r_ls + prior @ mean)
        return OffsetEstimate(
            r_hat,
            covariance,
            3.0 * np.sqrt(np.diag(covariance)),
            float(np.sqrt(variance * dof / (3 * self.windows))),
            self.windows,
        )


def window_terms(
    phi: float, phi_dot: float, q_SI: np.ndarray, omega: np.ndarray, h_S: np.ndarray,
    inertia: np.ndarray, m_s: float, g: float,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """One sample's integrands (dA, dy) of a window: A += dA dt, y += dy dt."""
    g_S = quat_to_rotation(q_SI).T @ np.array([0.0, 0.0, g])
    I_omega = inertia @ omega
    dy = -phi_dot * I_omega + phi * np.cross(omega, I_omega + h_S)
    return -m_s * phi * skew(g_S), dy


def estimate_offset(
    q_SI: np.ndarray, omega: np.ndarray, h_S: np.ndarray, inertia: np.ndarray, m_s: float,
    g: float, dt: float, window: int, segments=None,
) -> OffsetEstimate:  # fmt: skip
    """The offset from sampled free motion: q_SI (N, 4), omega^S_S/I (N, 3) [rad/s] and the
    wheels' momentum h (N, 3) [N m s], at the period ``dt``, in windows of ``window`` samples
    inside each [start, stop) sample range of ``segments`` (default: the whole record)."""
    q_SI, omega, h_S = (np.asarray(a, float) for a in (q_SI, omega, h_S))
    phi, phi_dot = modulating_weights(window, dt)
    normal = OffsetNormalEquations()
    for start, stop in segments or [(0, len(q_SI))]:
        for a in range(start, stop - window + 1, window):
            A, y = np.zeros((3, 3)), np.zeros(3)
            for k in range(window):
                dA, dy = window_terms(
                    phi[k], phi_dot[k], q_SI[a + k], omega[a + k], h_S[a + k], inertia, m_s, g
                )
                A += dA * dt
                y += dy * dt
            normal.add(A, y)
    return normal.solve()
