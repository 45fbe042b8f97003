"""The §4.6 comparison: the DQ-MEKF, QV-AEKF and SQV-AEKF fed identical simulated inputs.

The three filters run without velocity measurements (w_m = 0, Q_omega = Q_v = 0, as in §4.6.1),
on attitude + position measurements (Eq. 137) at ``pose_rate_hz``; their dual-bias estimates
are then minus the dual velocity.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from dqdrake.algebra import (
    dq_exp,
    dq_from_pose,
    dq_mul,
    dq_translation_in_parent,
    quat_conj,
    quat_mul,
    quat_to_rotation,
)
from dqdrake.estimation import dq_mekf, q_mekf, qv_aekf, sqv_aekf

FILTERS = ("dq_mekf", "qv_aekf", "sqv_aekf")


@dc.dataclass(frozen=True)
class ComparisonCase:
    """A 5-DOF-like tumbling and translating body and the filters' common tuning."""

    duration: float = 120.0
    filter_rate_hz: float = 100.0
    pose_rate_hz: float = 10.0
    sigma_q: float = 1e-3  # per quaternion component
    sigma_r: float = 1.58e-3  # m per axis (R = 2.5e-6 m^2, Table 5)
    q_bias: float = 1e-4  # Q_b_omega = Q_b_v (Table 5)
    settle: float = 20.0  # RMS after this time (§4.6)
    seed: int = 1


def _truth_velocity(t: float) -> np.ndarray:
    """[omega, v] in body axes: slow rotation about the vertical with wobble, and a drift."""
    return np.array(
        [
            0.02 * np.sin(0.2 * t),
            0.02 * np.cos(0.15 * t),
            0.1 + 0.05 * np.sin(0.05 * t),
            0.1 * np.cos(0.1 * t),
            0.1 * np.sin(0.07 * t),
            0.0,
        ]
    )


def run(case: ComparisonCase) -> dict[str, dict[str, float]]:
    """RMS errors after ``case.settle``: attitude [deg], position [m], angular velocity
    [deg/s], linear velocity [m/s], for each filter."""
    rng = np.random.default_rng(case.seed)
    dt = 1.0 / case.filter_rate_hz
    every = round(case.filter_rate_hz / case.pose_rate_hz)
    Q = np.diag([0.0] * 6 + [case.q_bias] * 6)
    R = np.diag([case.sigma_q**2] * 4 + [case.sigma_r**2] * 3)
    q_start = np.array([0.7071, 0.0, 0.0, 0.7071])
    truth = dq_from_pose(q_start / np.linalg.norm(q_start), r_I=[-0.5, 2.0, -1.0])
    # A common initial estimate (off by 0.05 m and about 2 deg) and covariances.
    q0 = truth[:4] + np.array([0.0, 0.01, -0.01, 0.01])
    q0 = q0 / np.linalg.norm(q0)
    r0_I = dq_translation_in_parent(truth) + 0.05
    r0_B = quat_to_rotation(q0).T @ r0_I
    p_q, p_r, p_b = 1e-3, 1e-2, 1e-2
    est = {
        "dq_mekf": dq_mekf.DqMekfEstimate(
            dq_from_pose(q0, r_I=r0_I),
            np.zeros(6),
            np.diag([p_q] * 3 + [p_r / 4] * 3 + [p_b] * 6),
        ),
        "qv_aekf": qv_aekf.QvAekfEstimate(
            q0, r0_B, np.zeros(6), np.diag([p_q] * 3 + [p_r] * 3 + [p_b] * 6)
        ),
        "sqv_aekf": sqv_aekf.SqvAekfEstimate(
            q_mekf.QMekfEstimate(q0, np.zeros(3), np.diag([p_q] * 3 + [p_b] * 3)),
            sqv_aekf.PositionEstimate(r0_B, np.zeros(3), np.diag([p_r] * 3 + [p_b] * 3)),
        ),
    }
    zero = np.zeros(6)
    errors: dict[str, list[np.ndarray]] = {name: [] for name in FILTERS}
    for k in range(int(case.duration / dt)):
        t = k * dt
        w = _truth_velocity(t + 0.5 * dt)
        truth = dq_mul(truth, dq_exp(0.5 * dt * w))
        est["dq_mekf"] = dq_mekf.propagate(est["dq_mekf"], zero, dt, Q)
        est["qv_aekf"] = qv_aekf.propagate(est["qv_aekf"], zero, dt, Q)
        est["sqv_aekf"] = sqv_aekf.propagate(est["sqv_aekf"], zero, dt, Q)
        if k % every == every - 1:
            q_m = truth[:4] + rng.normal(scale=case.sigma_q, size=4)
            r_m = dq_translation_in_parent(truth) + rng.normal(scale=case.sigma_r, size=3)
            est["dq_mekf"], _ = dq_mekf.update_pose_position(est["dq_mekf"], q_m, r_m, R)
            est["qv_aekf"], _, _ = qv_aekf.update(est["qv_aekf"], q_m, r_m, R)
            est["sqv_aekf"], _, _ = sqv_aekf.update(est["sqv_aekf"], q_m, r_m, R)
        if t + dt > case.settle:
            w_now = _truth_velocity(t + dt)
            r_true = dq_translation_in_parent(truth)
            for name in FILTERS:
                q_hat, r_hat, w_hat = _pose_and_velocity(name, est[name])
                dq = quat_mul(quat_conj(q_hat), truth[:4])
                angle = 2.0 * np.arcsin(min(1.0, np.linalg.norm(dq[1:])))
                errors[name].append(
                    np.array(
                        [
                            angle,
                            np.linalg.norm(r_hat - r_true),
                            np.linalg.norm(w_hat[:3] - w_now[:3]),
                            np.linalg.norm(w_hat[3:] - w_now[3:]),
                        ]
                    )
                )
    out = {}
    for name in FILTERS:
        rms = np.sqrt(np.mean(np.square(errors[name]), axis=0))
        out[name] = {
            "rms_attitude_error_deg": float(np.degrees(rms[0])),
            "rms_position_error_m": float(rms[1]),
            "rms_angular_velocity_error_deg_s": float(np.degrees(rms[2])),
            "rms_linear_velocity_error_m_s": float(rms[3]),
        }
    return out


def _pose_and_velocity(name: str, e) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q_hat, r^I_hat, w_hat = -b_hat) of a velocity-free filter's estimate."""
    if name == "dq_mekf":
        return e.q_hat[:4], dq_translation_in_parent(e.q_hat), -e.b_hat
    if name == "qv_aekf":
        return e.q_hat, quat_to_rotation(e.q_hat) @ e.r_hat, -e.b_hat
    q = e.attitude.q_hat
    return (
        q,
        quat_to_rotation(q) @ e.position.r_hat,
        -np.concatenate((e.attitude.b_hat, e.position.b_hat)),
    )
