"""VSCMG control-moment allocation (seed §6.3), as plain functions.

The VSCMG part of the upper stage's attitude equation (Eq. 215, the A_g I_cg gamma_ddot term
neglected as in §6.3.1) is linear in the commands y = [gamma_dot, Omega_dot]:

    [C D] y = L_tau,   C = -A_t I_ws diag(Omega) - [omega]^x A_g I_cg - V (I_cs - I_ct),
                       D = -A_s I_ws,   L_tau = tau_c + omega x (A_s I_ws Omega)   (Eqs. 216-220)

with V = [(J_i K_i^T + K_i J_i^T) omega]_i. The commands are the weighted minimum-norm solution
y* = W^1/2 (Q W^1/2)^+ L (Eqs. 221, 226) for the mode's W (Eqs. 223-225), or, in CMG mode, the
singularity-robust inverse of Eqs. (227)-(230). Wheel-speed equalization (Eqs. 231-234) adds
the row [0, E] y = -k2 J_w to Q y = L. Only the operational units take commands (Eq. 237); the
momentum of every wheel enters L_tau.

(No ``from __future__ import annotations`` here: ``yaml_load_typed`` reads VscmgAllocation's
real types.)
"""

import dataclasses as dc

import numpy as np

from dqdrake.algebra import cross3, skew
from dqdrake.config import ConfigError
from dqdrake.platform.parameters import vscmg_axes_at

MODES = ("vscmg", "rw", "cmg")


@dc.dataclass
class VscmgAllocation:
    """The VSCMG steering of §6.3 as the on-board computer runs it: the mode (vscmg, rw, cmg)
    and Eq. (223)'s weights (§6.7.1 used VSCMG mode with w1 = w2 = 0.01), the equalization gain
    k2 (0: off), the operational units (four 0/1 flags, §6.3.5), the allocator's rate [Hz],
    the gimbal-rate deadzone compensation [deg/s] (0: off, as flown; > 0:
    :func:`deadzone_pulses` at that rate, the seed's future-work item 10.2), the wheel spin-up
    before the controller starts (to ``spin_up_rpm`` at ``spin_up_acceleration`` [rad/s^2];
    0 rpm: none, §6.7.2), and the CMG mode's singularity-robust parameters (Eqs. 228-230; not
    given by the seed: Wie's usual values). Check it with :meth:`VscmgAllocation.check`."""

    mode: str = "vscmg"
    w1: float = 0.01
    w2: float = 0.01
    k2: float = 0.0
    operational: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 1.0, 1.0, 0.0]))
    rate_hz: float = 100.0
    spin_up_rpm: float = 0.0
    spin_up_acceleration: float = 20.0
    deadzone_compensation_deg_s: float = 0.0
    alpha_0: float = 0.01
    mu: float = 10.0
    epsilon_0: float = 0.01
    dither_rate: float = np.pi / 2
    dither_phases: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, np.pi / 2, np.pi]))

    def check(self, path: str = "actuators") -> None:
        """The mode, the flags and the non-negative entries (arrays become numpy); the ValueError
        names the field."""
        if self.mode not in MODES:
            raise ConfigError(f"{path}.mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        self.operational = np.asarray(self.operational, dtype=float)
        if (
            self.operational.shape != (4,)
            or not np.all(np.isin(self.operational, (0.0, 1.0)))
            or not self.operational.any()
        ):
            raise ConfigError(
                f"{path}.operational must be four 0/1 flags, at least one 1, got "
                f"{self.operational.tolist()}"
            )
        self.dither_phases = np.asarray(self.dither_phases, dtype=float)
        if self.dither_phases.shape != (3,):
            raise ConfigError(f"{path}.dither_phases must be 3 phases [rad]")
        for name in ("w1", "w2", "k2", "spin_up_rpm", "deadzone_compensation_deg_s", "alpha_0",
                     "mu", "epsilon_0"):  # fmt: skip
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ConfigError(f"{path}.{name} must be non-negative, got {value}")
        for name in ("rate_hz", "spin_up_acceleration"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ConfigError(f"{path}.{name} must be positive, got {value}")


@dc.dataclass(frozen=True)
class Cluster:
    """The cluster's geometry and inertias (from PlatformParameters)."""

    axes_0: tuple
    I_ws: np.ndarray
    I_cs: np.ndarray
    I_cg: np.ndarray
    I_ct: np.ndarray

    @classmethod
    def from_parameters(cls, p) -> "Cluster":
        return cls(p.vscmg_axes(), p.I_ws, p.I_cs, p.I_cg, p.I_ct)


@dc.dataclass(frozen=True)
class Allocation:
    """gamma_dot and Omega_dot commands (4 each, zero for non-operational units), the
    condition numbers of C and D (operational columns), and Q, L actually solved."""

    gamma_dot: np.ndarray
    Omega_dot: np.ndarray
    sigma_c: float
    cond_D: float
    Q: np.ndarray
    L: np.ndarray


def steering_terms(cluster: Cluster, gamma, Omega, omega_S, tau_c):
    """(C, D, L_tau) of Eqs. (216)-(220) for all four units."""
    A_g, A_s, A_t = vscmg_axes_at(cluster.axes_0, np.asarray(gamma, float))
    omega = np.asarray(omega_S, float)
    Omega = np.asarray(Omega, float)
    # Column i of V is (a_s a_t^T + a_t a_s^T) omega = a_s (a_t . omega) + a_t (a_s . omega);
    # products with diagonal matrices are column scalings.
    V = A_s * (omega @ A_t) + A_t * (omega @ A_s)
    C = (
        -A_t * (cluster.I_ws * Omega)
        - skew(omega) @ (A_g * cluster.I_cg)
        - V * (cluster.I_cs - cluster.I_ct)
    )
    D = -A_s * cluster.I_ws
    L_tau = np.asarray(tau_c, float) + cross3(omega, A_s @ (cluster.I_ws * Omega))
    return C, D, L_tau


def condition_number(A: np.ndarray) -> float:
    """The 2-norm condition number from the singular values (inf when rank deficient)."""
    s = np.linalg.svd(A, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0.0 else float("inf")


def weighted_minimum_norm(Q: np.ndarray, L: np.ndarray, W_diag: np.ndarray) -> np.ndarray:
    """y* = W^1/2 (Q W^1/2)^+ L (Eq. 226) for a diagonal W >= 0: with Q W^1/2 of full row
    rank this is W Q^T (Q W Q^T)^-1 L (a small solve), else the pseudo-inverse."""
    QW = Q * W_diag
    G = QW @ Q.T
    if condition_number(G) < 1e10:
        return QW.T @ np.linalg.solve(G, L)
    W_half = np.sqrt(W_diag)
    return W_half * (np.linalg.pinv(Q * W_half) @ L)


def allocate(
    cluster: Cluster, config: VscmgAllocation, gamma, Omega, omega_S, tau_c, t: float = 0.0
) -> Allocation:
    """The gimbal-rate and wheel-acceleration commands for the control torque tau_c (in S)."""
    on = np.flatnonzero(config.operational)
    C_all, D_all, L_tau = steering_terms(cluster, gamma, Omega, omega_S, tau_c)
    C, D = C_all[:, on], D_all[:, on]
    sigma_c = condition_number(C)
    cond_D = condition_number(D)
    n = len(on)
    Q = np.hstack((C, D))
    L = L_tau
    if config.k2 > 0.0:
        # Eqs. (231)-(234): J_w = 1/2 |P Omega|^2 with P = I - 1 1^T / n; dJ_w/dt = -k2 J_w.
        P = np.eye(n) - np.ones((n, n)) / n
        Omega_e = P @ np.asarray(Omega, float)[on]
        Q = np.vstack((Q, np.concatenate((np.zeros(n), Omega_e @ P))))
        L = np.concatenate((L, [-config.k2 * 0.5 * Omega_e @ Omega_e]))
    if config.mode == "cmg":
        gamma_dot, Omega_dot = _singularity_robust(C, L_tau, config, t), np.zeros(n)
    else:
        if config.mode == "rw":
            W = np.concatenate((np.zeros(n), np.ones(n)))  # Eq. (224)
        else:
            W = np.concatenate((np.full(n, config.w1 * np.exp(-config.w2 * sigma_c)), np.ones(n)))
        y = weighted_minimum_norm(Q, L, W)
        gamma_dot, Omega_dot = y[:n], y[n:]
    full_rate, full_accel = np.zeros(4), np.zeros(4)
    full_rate[on], full_accel[on] = gamma_dot, Omega_dot
    return Allocation(full_rate, full_accel, sigma_c, cond_D, Q, L)


def deadzone_pulses(
    gamma_dot: np.ndarray, owed: np.ndarray, rate: float, period: float
) -> tuple[np.ndarray, np.ndarray]:
    """Gimbal-rate deadzone compensation by pulses (the seed's future-work item, §10.2).

    ``owed`` is the gimbal angle commanded but not yet executed. A command at least ``rate``
    in magnitude passes; a smaller one is added to ``owed``, and once ``owed`` reaches one
    cycle's worth (``rate * period``) a pulse of ``rate`` with its sign is issued instead. The
    issued angle then follows the commanded one to within ``rate * period`` (|owed| stays
    below it), and every issued rate is 0 or at least ``rate``: outside a deadzone of that
    size. Returns (issued gamma_dot, owed after this cycle).
    """
    owed = owed + gamma_dot * period
    step = rate * period
    pulse = np.where(np.abs(owed) >= step, np.sign(owed) * rate, 0.0)
    issued = np.where(np.abs(gamma_dot) >= rate, gamma_dot, pulse)
    return issued, owed - issued * period


def _singularity_robust(C, L_tau, config: VscmgAllocation, t: float) -> np.ndarray:
    """gamma_dot = W C^T (C W C^T + V)^-1 L_tau with the dithered V of Eq. (228) and the
    weight W of Eq. (230) (diagonal 1, off-diagonal alpha)."""
    alpha = config.alpha_0 * np.exp(-config.mu * np.linalg.det(C @ C.T))
    e1, e2, e3 = (
        config.epsilon_0 * np.sin(config.dither_rate * t + phi) for phi in config.dither_phases
    )
    V = alpha * np.array([[1.0, e3, e2], [e3, 1.0, e1], [e2, e1, 1.0]])
    n = C.shape[1]
    W = np.full((n, n), alpha) + (1.0 - alpha) * np.eye(n)
    return W @ C.T @ np.linalg.solve(C @ W @ C.T + V, L_tau)


def torque_for_two_plus_one(tau_S: np.ndarray, R_IS: np.ndarray) -> np.ndarray:
    """§6.3.4: the first two inertial torque coordinates zeroed (the floor takes them)."""
    tau_I = R_IS @ tau_S
    tau_I[:2] = 0.0
    return R_IS.T @ tau_I
