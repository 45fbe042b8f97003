"""Tracking errors and scalar metrics from logged signals (functional core, no Drake)."""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import dq_translation_in_body
from dqdrake.dynamics import error_dual_quaternion, relative_dual_velocity


def tracking_errors(
    q_BI: np.ndarray, w_BI_B: np.ndarray, q_DI: np.ndarray, w_DI_D: np.ndarray
) -> dict[str, np.ndarray]:
    """Relative pose and velocity of B w.r.t. D along logs of shape (N, 8) and (N, 6).

    Returns q_BD (N, 8, Eq. 54), r_BD_B (N, 3, Eq. 45), attitude_error_deg (N,) - the
    rotation angle of q_BD, insensitive to its norm - and omega_BD_B, v_BD_B (N, 3, Eq. 55).
    """
    n = len(q_BI)
    q_BD = np.empty((n, 8))
    w_BD_B = np.empty((n, 6))
    r_BD_B = np.empty((n, 3))
    for k in range(n):
        q_BD[k] = error_dual_quaternion(q_BI[k], q_DI[k])
        w_BD_B[k] = relative_dual_velocity(q_BD[k], w_BI_B[k], w_DI_D[k])
        r_BD_B[k] = dq_translation_in_body(q_BD[k])
    attitude = np.degrees(
        2.0 * np.arctan2(np.linalg.norm(q_BD[:, 1:4], axis=1), np.abs(q_BD[:, 0]))
    )
    return {
        "q_BD": q_BD,
        "r_BD_B": r_BD_B,
        "attitude_error_deg": attitude,
        "omega_BD_B": w_BD_B[:, :3],
        "v_BD_B": w_BD_B[:, 3:],
    }


def pose_tracking_metrics(errors: dict[str, np.ndarray], f_B: np.ndarray) -> dict[str, float]:
    """The §3.3.1 metrics: final errors at the last sample, peak control force and torque."""
    return {
        "final_position_error_m": float(np.linalg.norm(errors["r_BD_B"][-1])),
        "final_attitude_error_deg": float(errors["attitude_error_deg"][-1]),
        "final_linear_velocity_error_m_s": float(np.linalg.norm(errors["v_BD_B"][-1])),
        "final_angular_velocity_error_deg_s": float(
            np.degrees(np.linalg.norm(errors["omega_BD_B"][-1]))
        ),
        "max_control_force_n": float(np.linalg.norm(f_B[:, :3], axis=1).max()),
        "max_control_torque_n_m": float(np.linalg.norm(f_B[:, 3:], axis=1).max()),
    }


NOISE_WINDOW_S = 10.0


def moving_mean(x: np.ndarray, window: int) -> np.ndarray:
    """Centred moving mean of each column over ``window`` samples (shrinking at the ends)."""
    kernel = np.ones(window)
    counts = np.convolve(np.ones(len(x)), kernel, mode="same")
    return np.column_stack([np.convolve(c, kernel, mode="same") / counts for c in x.T])


def steady_state_metrics(
    errors: dict[str, np.ndarray], f_c: np.ndarray, times: np.ndarray, after: float
) -> dict[str, float]:
    """§4.7 after the transient (t >= ``after``): RMS position and attitude errors; the
    standard deviation of the control force and torque, sqrt(mean |f - mean f|^2); and their
    noise, the same about a centred 10 s moving mean (what is left once the slow, lightly
    damped tracking motion is taken out: the sensor noise passed to the actuators)."""

    def rms(x):
        return float(np.sqrt(np.mean(x**2 if x.ndim == 1 else np.sum(x**2, axis=1))))

    keep = times >= after
    dt = float(np.median(np.diff(times))) if len(times) > 1 else 1.0
    slow = moving_mean(f_c, max(1, round(NOISE_WINDOW_S / dt)))
    f, fast = f_c[keep], (f_c - slow)[keep]
    return {
        "steady_state_rms_position_error_m": rms(errors["r_BD_B"][keep]),
        "steady_state_rms_attitude_error_deg": rms(errors["attitude_error_deg"][keep]),
        "steady_state_control_force_std_n": rms(f[:, :3] - f[:, :3].mean(axis=0)),
        "steady_state_control_torque_std_n_m": rms(f[:, 3:] - f[:, 3:].mean(axis=0)),
        "steady_state_control_force_noise_n": rms(fast[:, :3]),
        "steady_state_control_torque_noise_n_m": rms(fast[:, 3:]),
    }
